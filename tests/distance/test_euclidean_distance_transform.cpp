#include <articulate/core/random.hpp>
#include <articulate/distance/euclidean_distance_transform.hpp>

#include "test_support.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

using namespace articulate;

namespace {

constexpr float inf = std::numeric_limits<float>::infinity();

image<std::uint8_t> random_mask(index_t w, index_t h, double density, random_engine& engine) {
  image<std::uint8_t> m(h, w);
  for (index_t i = 0; i < m.size(); ++i) m.data()[i] = uniform01(engine) < density ? 1 : 0;
  return m;
}

// Brute force: squared distance to every feature pixel (exact integers in double).
image<double> brute_force(const image<std::uint8_t>& m) {
  std::vector<std::pair<index_t, index_t>> features;
  for (index_t y = 0; y < m.rows(); ++y)
    for (index_t x = 0; x < m.cols(); ++x)
      if (m(y, x) != 0) features.emplace_back(x, y);
  image<double> d(m.rows(), m.cols());
  for (index_t y = 0; y < m.rows(); ++y)
    for (index_t x = 0; x < m.cols(); ++x) {
      double best = std::numeric_limits<double>::infinity();
      for (const auto& [fx, fy] : features) {
        const double dx = static_cast<double>(x - fx), dy = static_cast<double>(y - fy);
        best = std::min(best, dx * dx + dy * dy);
      }
      d(y, x) = best;
    }
  return d;
}

// Checks distances against the oracle and that `nearest` names *a* nearest feature.
void check_against_oracle(const image<std::uint8_t>& m) {
  const image<double> expected = brute_force(m);
  const edt_result r = nearest_feature_transform(m);
  const index_t w = m.cols();
  int bad_distance = 0, bad_nearest = 0;
  for (index_t y = 0; y < m.rows(); ++y)
    for (index_t x = 0; x < w; ++x) {
      const double e = expected(y, x);
      if (static_cast<double>(r.squared_distance(y, x)) != e) ++bad_distance;
      const std::int32_t n = r.nearest(y, x);
      if (std::isinf(e)) {
        if (n != -1) ++bad_nearest;
        continue;
      }
      if (n < 0 || n >= m.size()) {
        ++bad_nearest;
        continue;
      }
      const point2i p = nearest_point(n, w);
      const double dx = static_cast<double>(p.x() - x), dy = static_cast<double>(p.y() - y);
      if (m(p.y(), p.x()) == 0 || dx * dx + dy * dy != e) ++bad_nearest;
    }
  INFO("size ", m.cols(), "x", m.rows(), " features ", static_cast<int>(m.cast<int>().sum()));
  CHECK(bad_distance == 0);
  CHECK(bad_nearest == 0);
  // The distance-only overload agrees with the one that also fills `nearest`.
  const image<float> alone = squared_distance_transform(m);
  CHECK((alone == r.squared_distance).all());
}

}  // namespace

TEST_CASE("exact EDT equals brute force over sizes, densities and seeds") {
  // Both instances of the transform (AVX2 where the CPU has it, and the baseline one).
  for (const bool avx2 : {true, false}) {
    CAPTURE(avx2);
    allow_avx2(avx2);
    random_engine engine(20261214);
    const index_t sizes[] = {1, 2, 3, 5, 8, 17, 40};
    const double densities[] = {0.0, 0.002, 0.02, 0.1, 0.4, 0.8, 1.0};
    for (index_t w : sizes)
      for (index_t h : sizes)
        for (double density : densities) check_against_oracle(random_mask(w, h, density, engine));
    for (int seed = 0; seed < 6; ++seed)
      for (double density : {0.0005, 0.01, 0.3})
        check_against_oracle(random_mask(64, 64, density, engine));
  }
  allow_avx2(true);
}

// The nearest feature the transform promises: the smallest squared distance, then the
// smallest column, then the smallest row (linear index y * width + x).
image<std::int32_t> lexicographic_nearest(const image<std::uint8_t>& m) {
  std::vector<std::pair<index_t, index_t>> features;  // (x, y), in x then y order
  for (index_t x = 0; x < m.cols(); ++x)
    for (index_t y = 0; y < m.rows(); ++y)
      if (m(y, x) != 0) features.emplace_back(x, y);
  image<std::int32_t> n(m.rows(), m.cols());
  for (index_t y = 0; y < m.rows(); ++y)
    for (index_t x = 0; x < m.cols(); ++x) {
      index_t best = std::numeric_limits<index_t>::max();
      std::int32_t who = -1;
      for (const auto& [fx, fy] : features) {
        const index_t d2 = (x - fx) * (x - fx) + (y - fy) * (y - fy);
        if (d2 < best) {
          best = d2;
          who = static_cast<std::int32_t>(fy * m.cols() + fx);
        }
      }
      n(y, x) = who;
    }
  return n;
}

TEST_CASE("ties go to the smallest column, then the smallest row, near and far") {
  // Near features (a few pixels: the block search) and far ones (more than 128 pixels
  // away: the lower envelope), with many equidistant pairs: a regular lattice of
  // features plus random ones, with empty bands wider than 256 columns and rows.
  for (const bool avx2 : {true, false}) {
    CAPTURE(avx2);
    allow_avx2(avx2);
    random_engine engine(31);
    for (int trial = 0; trial < 4; ++trial) {
      const index_t w = trial < 2 ? 45 : 420, h = trial < 2 ? 38 : 300;
      image<std::uint8_t> m = make_image<std::uint8_t>(w, h, 0);
      const index_t step = 2 + trial % 3;
      for (index_t y = 0; y < h; y += step)
        for (index_t x = 0; x < w; x += step)
          if (trial < 2 || (x < 30 && y < 20) || (x > 390 && y > 280)) m(y, x) = 1;
      for (int i = 0; i < 10; ++i) {
        const auto x = static_cast<index_t>(uniform_index(engine, static_cast<std::size_t>(w)));
        const auto y = static_cast<index_t>(uniform_index(engine, static_cast<std::size_t>(h)));
        m(y, x) = 1;
      }
      const edt_result r = nearest_feature_transform(m);
      const image<std::int32_t> expected = lexicographic_nearest(m);
      CAPTURE(trial);
      // The large masks must reach past the block search (64 px) and its int16 range
      // (128 px), so the envelope finishes some of their blocks.
      if (trial >= 2) REQUIRE(r.squared_distance.maxCoeff() > 128.0f * 128.0f);
      CHECK((r.nearest == expected).all());
      check_against_oracle(m);
    }
  }
  allow_avx2(true);
}

TEST_CASE("EDT of the smallest images and the degenerate inputs") {
  image<std::uint8_t> one = make_image<std::uint8_t>(1, 1, 0);
  edt_result r = nearest_feature_transform(one);
  CHECK(r.squared_distance(0, 0) == inf);
  CHECK(r.nearest(0, 0) == -1);
  one(0, 0) = 1;
  r = nearest_feature_transform(one);
  CHECK(r.squared_distance(0, 0) == 0.0f);
  CHECK(r.nearest(0, 0) == 0);

  image<std::uint8_t> two = make_image<std::uint8_t>(2, 2, 0);
  two(1, 0) = 1;  // pixel (x=0, y=1)
  r = nearest_feature_transform(two);
  CHECK(r.squared_distance(0, 0) == 1.0f);
  CHECK(r.squared_distance(0, 1) == 2.0f);
  CHECK(r.squared_distance(1, 1) == 1.0f);
  CHECK((r.nearest == 2).all());

  // All features: zero everywhere, each pixel its own nearest (opencv#4696, seung-lab/edt#41).
  const image<std::uint8_t> all = make_image<std::uint8_t>(7, 5, 255);
  r = nearest_feature_transform(all);
  CHECK((r.squared_distance == 0.0f).all());
  for (index_t i = 0; i < r.nearest.size(); ++i) CHECK(r.nearest.data()[i] == i);
  // No feature: +infinity and -1 everywhere.
  r = nearest_feature_transform(make_image<std::uint8_t>(9, 4, 0));
  CHECK((r.squared_distance == inf).all());
  CHECK((r.nearest == -1).all());
}

TEST_CASE("transposing or flipping the input transposes or flips the distances") {
  random_engine engine(7);
  for (int trial = 0; trial < 8; ++trial) {
    const index_t w = 1 + static_cast<index_t>(uniform_index(engine, 50));
    const index_t h = 1 + static_cast<index_t>(uniform_index(engine, 50));
    const image<std::uint8_t> m = random_mask(w, h, 0.03, engine);
    const image<float> d = squared_distance_transform(m);
    const image<std::uint8_t> mt = m.transpose();
    const image<float> dt = squared_distance_transform(mt);
    CHECK((dt == d.transpose()).all());
    const image<std::uint8_t> mf = m.rowwise().reverse();
    CHECK((squared_distance_transform(mf) == d.rowwise().reverse()).all());
    const image<std::uint8_t> mv = m.colwise().reverse();
    CHECK((squared_distance_transform(mv) == d.colwise().reverse()).all());
  }
}

TEST_CASE("an image wider than 4096 columns (opencv#22732)") {
  random_engine engine(11);
  const index_t w = 5000, h = 3;
  image<std::uint8_t> m = make_image<std::uint8_t>(w, h, 0);
  m(0, 0) = 1;
  m(2, 4999) = 1;
  m(1, 2600) = 1;
  for (int i = 0; i < 20; ++i) {
    // One draw per statement (argument order is unspecified): the column first, as GCC.
    const auto x = static_cast<index_t>(uniform_index(engine, 5000));
    const auto y = static_cast<index_t>(uniform_index(engine, 3));
    m(y, x) = 1;
  }
  check_against_oracle(m);
  // A tall one too.
  const image<std::uint8_t> tall = m.transpose();
  const image<float> dt = squared_distance_transform(tall);
  CHECK((dt == squared_distance_transform(m).transpose()).all());
}

TEST_CASE("output policies: Euclidean and the truncation of eq. 5.6") {
  random_engine engine(3);
  const image<std::uint8_t> m = random_mask(30, 20, 0.01, engine);
  const image<float> d2 = squared_distance_transform(m);
  image<float> d(20, 30), t(20, 30), t2(20, 30);
  image<std::int32_t> n(20, 30);
  distance_transform(m, view(d), euclidean_output{});
  CHECK((d == d2.sqrt()).all());
  distance_transform(m, view(t), view(n), truncated_output{3.5f});
  CHECK((t == d2.sqrt().min(3.5f)).all());
  distance_transform(m, view(t2), truncated_squared_output{3.5f});
  CHECK((t2 == d2.min(3.5f * 3.5f)).all());
  // Truncating a featureless image gives d_thresh everywhere.
  distance_transform(make_image<std::uint8_t>(30, 20, 0), view(t), truncated_output{2.0f});
  CHECK((t == 2.0f).all());
}

TEST_CASE("EDT works on other mask types and on strided sub-views") {
  random_engine engine(5);
  const image<std::uint8_t> m = random_mask(40, 30, 0.02, engine);
  const image<float> expected = squared_distance_transform(m);
  const image<bool> mb = m.cast<bool>();
  CHECK((squared_distance_transform(mb) == expected).all());
  const image<float> mf = m.cast<float>();
  CHECK((squared_distance_transform(view(mf)) == expected).all());
  // A region of interest: sub-view in, sub-view out; nearest indices are in ROI coordinates.
  const rect roi{5, 4, 20, 17};
  image<float> big = make_image<float>(40, 30, -1.0f);
  image<std::int32_t> big_n = make_image<std::int32_t>(40, 30, -7);
  const image<std::uint8_t> sub_copy = to_image(view(m).sub(roi));
  squared_distance_transform(view(m).sub(roi), view(big).sub(roi), view(big_n).sub(roi));
  const edt_result r = nearest_feature_transform(sub_copy);
  CHECK((to_image(view(big).sub(roi)) == r.squared_distance).all());
  CHECK((to_image(view(big_n).sub(roi)) == r.nearest).all());
  CHECK(big(0, 0) == -1.0f);  // outside the ROI untouched
  CHECK(big_n(29, 39) == -7);
}

TEST_CASE("EDT bad input throws naming the parameter") {
  image<float> d(4, 5);
  image<std::int32_t> n(4, 5);
  const image<std::uint8_t> m = make_image<std::uint8_t>(5, 4, 1);
  const image<std::uint8_t> empty;
  CHECK_THROWS_NAMING(squared_distance_transform(empty, view(d)), "features");
  CHECK_THROWS_NAMING(squared_distance_transform(empty), "features");
  image<float> wrong(5, 4);
  CHECK_THROWS_NAMING(squared_distance_transform(m, view(wrong)), "squared_distance");
  image<std::int32_t> wrong_n(3, 5);
  CHECK_THROWS_NAMING(squared_distance_transform(m, view(d), view(wrong_n)), "nearest");
  CHECK_THROWS_NAMING(distance_transform(m, view(d), truncated_output{-1.0f}), "d_thresh");
  CHECK_THROWS_NAMING(distance_transform(m, view(d), view(n), truncated_output{std::nanf("")}),
                      "d_thresh");
  CHECK_NOTHROW(squared_distance_transform(m, view(d), view(n)));
}
