// Training-set construction and bootstrapping (sec. 5.4.1, 5.5, Fig. 5.2).
#include <articulate/core/random.hpp>
#include <articulate/learn/bootstrap.hpp>
#include <articulate/learn/training_set.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <vector>

#include "test_support.hpp"

using namespace articulate;

namespace {

constexpr index_t side = 64;

// One image with a bright bar from a to b (4 px half-width) and its foreground.
feature_maps bar_maps(const point2d& a, const point2d& b) {
  image<std::uint8_t> grey = image<std::uint8_t>::Constant(side, side, 40);
  image<std::uint8_t> fg = image<std::uint8_t>::Zero(side, side);
  const point2d d = b - a;
  for (index_t y = 0; y < side; ++y)
    for (index_t x = 0; x < side; ++x) {
      const point2d p(static_cast<double>(x), static_cast<double>(y));
      const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
      if ((a + t * d - p).norm() < 4.0) {
        grey(y, x) = 190;
        fg(y, x) = 1;
      }
    }
  const image<std::uint8_t> none;
  return make_feature_maps(grey, fg, none);
}

template <class G>
std::vector<point2d> random_limb(G& g) {
  // One draw per statement: the order of a call's arguments is unspecified (GCC draws
  // the last first, Clang the first), so point2d(uniform(g, ...), uniform(g, ...)) would
  // place the limbs differently per compiler. y first, as GCC always has.
  const double y = uniform(g, 14, 50);
  const double x = uniform(g, 14, 50);
  const point2d a(x, y);
  const double t = uniform(g, 0, 2 * std::numbers::pi);
  return {a, a + 24.0 * point2d(std::cos(t), std::sin(t))};
}

struct world {
  std::vector<std::vector<point2d>> truths;
  std::vector<feature_maps> images;
};
world make_world(std::size_t n, std::uint64_t seed) {
  random_engine g(seed);
  world w;
  for (std::size_t k = 0; k < n; ++k) {
    w.truths.push_back(random_limb(g));
    w.images.push_back(bar_maps(w.truths.back()[0], w.truths.back()[1]));
  }
  return w;
}

// FNV-1a over 64-bit words: a digest of seeded draws, to pin them bit for bit.
struct digest {
  std::uint64_t h = 14695981039346656037ULL;
  void add(std::uint64_t word) {
    for (int k = 0; k < 8; ++k) {
      h ^= (word >> (8 * k)) & 0xffU;
      h *= 1099511628211ULL;
    }
  }
  void add(double v) { add(std::bit_cast<std::uint64_t>(v)); }
  void add(const point2d& p) {
    add(p.x());
    add(p.y());
  }
  void add(const pose_feature& f) {
    add(static_cast<std::uint64_t>(f.kind));
    add(f.point);
    add(f.point2);
    add(f.angle);
    add(f.threshold);
    add(f.radius);
  }
};

}  // namespace

// The seeded draws of this file's scenes and of the learn layer are the same on every
// compiler. Constants from GCC 12; every value below is a sum or product of uniform draws
// (no libm call), so a difference means a compiler-dependent order of draws (e.g. two
// draws as the arguments of one call, whose order C++ leaves unspecified).
TEST_CASE("seeded scenes, feature pool and training set do not depend on the compiler") {
  const world w = make_world(8, 1);
  CHECK(w.truths[0][0].x() == 0x1.05e2c049101d1p+5);
  CHECK(w.truths[0][0].y() == 0x1.3a71055ab1bffp+5);
  CHECK(w.truths[7][0].x() == 0x1.1fe87bc640d56p+5);
  CHECK(w.truths[7][0].y() == 0x1.fdf80949930fep+4);
  const std::vector<joint_pair> pairs = {{0, 1}};
  random_engine g(7);
  pose_feature_pool_options po;
  po.positions = 25;
  po.skin = false;
  const auto pool = generate_pose_features(pairs, po, g);
  digest pool_digest;
  for (const auto& f : pool) pool_digest.add(f.feature);
  CHECK(pool.size() == 350);
  CHECK(pool_digest.h == 15418788484028399341ULL);
  // One-joint poses (the limbs' first ends: uniform draws only), each image's candidate
  // the next image's truth; jittered and balanced.
  std::vector<std::vector<point2d>> starts;
  std::vector<pose_sample> xi;
  for (std::size_t k = 0; k < w.truths.size(); ++k) {
    starts.push_back({w.truths[k][0]});
    xi.push_back({k, {w.truths[(k + 1) % w.truths.size()][0]}});
  }
  const auto s = build_training_set(starts, xi, {}, {}, g);
  digest set_digest;
  for (const auto& sample : s.samples)
    for (const auto& j : sample.joints) set_digest.add(j);
  CHECK(s.samples.size() == 32);
  CHECK(set_digest.h == 18331819118827467360ULL);
}

TEST_CASE("is_positive and jitter_pose (sec. 5.4.1, eq. 5.11)") {
  const std::vector<point2d> truth = {point2d(0, 0), point2d(10, 0), point2d(20, 0)};
  std::vector<point2d> c = truth;
  c[2] += point2d(8, 6);  // exactly 10 px away: still positive
  CHECK(is_positive(c, truth, {}, 10.0));
  c[2] += point2d(0.1, 0);
  CHECK_FALSE(is_positive(c, truth, {}, 10.0));
  const std::vector<index_t> first_two = {0, 1};
  CHECK(is_positive(c, truth, first_two, 10.0));  // joint 2 does not matter for this part
  random_engine g(1);
  double max_dx = 0;
  for (int i = 0; i < 200; ++i) {
    const auto j = jitter_pose(std::span<const point2d>(truth), 10.0, g);
    for (std::size_t k = 0; k < 3; ++k) {
      max_dx =
          std::max({max_dx, std::abs(j[k].x() - truth[k].x()), std::abs(j[k].y() - truth[k].y())});
    }
  }
  CHECK(max_dx <= 10.0);
  CHECK(max_dx > 9.0);  // uses the whole range
}

TEST_CASE("build_training_set: labels, jitter and balancing") {
  const std::vector<std::vector<point2d>> truths = {{point2d(10, 10), point2d(30, 10)},
                                                    {point2d(20, 20), point2d(20, 40)}};
  std::vector<pose_sample> xi;
  xi.push_back({0, {point2d(12, 11), point2d(31, 8)}});  // positive
  for (int i = 0; i < 9; ++i) xi.push_back({1, {point2d(50, 5.0 * i), point2d(60, 5.0 * i)}});
  random_engine g(2);
  training_set_options o;
  const auto s = build_training_set(truths, xi, {}, o, g);
  // 2 truths + 10 candidates, one jittered copy each = 24; 3 + 3 positives vs 18
  // negatives -> 12 more jittered positives.
  CHECK(s.samples.size() == 36);
  CHECK(s.positives() == 18);
  CHECK(s.labels[0] == 1);
  CHECK(s.labels[1] == 1);
  CHECK(s.labels[2] == 1);
  CHECK(s.labels[3] == -1);
  for (std::size_t i = 0; i < s.samples.size(); ++i) {
    CHECK(s.samples[i].image < 2);
    if (s.labels[i] > 0)  // within tolerance + jitter of its truth
      for (std::size_t j = 0; j < 2; ++j)
        CHECK((s.samples[i].joints[j] - truths[s.samples[i].image][j]).lpNorm<Eigen::Infinity>() <=
              10.0 + 3.0);
  }
  training_set_options plain = o;
  plain.jitter_copies = 0;
  plain.balance = false;
  CHECK(build_training_set(truths, xi, {}, plain, g).samples.size() == 12);
  // Bad input.
  CHECK_THROWS_NAMING(build_training_set({}, xi, {}, o, g), "truths");
  auto bad = xi;
  bad[0].image = 5;
  CHECK_THROWS_NAMING(build_training_set(truths, bad, {}, o, g), "xi");
  bad = xi;
  bad[0].joints.pop_back();
  CHECK_THROWS_NAMING(build_training_set(truths, bad, {}, o, g), "xi");
  const std::vector<index_t> bad_joints = {7};
  CHECK_THROWS_NAMING(build_training_set(truths, xi, bad_joints, o, g), "joints");
  training_set_options neg = o;
  neg.jitter = -1;
  CHECK_THROWS_NAMING(build_training_set(truths, xi, {}, neg, g), "options");
  auto nan_truths = truths;
  nan_truths[0][0].x() = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_NAMING(build_training_set(nan_truths, xi, {}, o, g), "truths");
}

TEST_CASE("bootstrapping learns a limb detector that ranks the truth first") {
  const world train = make_world(8, 1);
  const joint_pair pair{0, 1};
  const std::vector<joint_pair> pairs = {pair};
  random_engine g(7);
  pose_feature_pool_options po;
  po.positions = 25;
  po.skin = false;
  const auto pool = generate_pose_features(pairs, po, g);
  std::size_t calls_without = 0, calls_with = 0, produced = 0, produced_first = 0;
  // A stand-in for the ch. 4 search: 20 random limbs at least 30 px apart (by their
  // midpoints) without detectors; with detectors, the 20 cheapest of 200 random limbs.
  const auto generate = [&](std::size_t image, const training_unit& unit,
                            std::span<const part_detector> detectors) {
    random_engine s = make_stream(99, image + 1000 * (calls_with + calls_without));
    std::vector<std::vector<point2d>> out;
    if (detectors.empty() || detectors[0].model.weak.empty()) {
      ++calls_without;
      for (int tries = 0; out.size() < 20 && tries < 2000; ++tries) {
        auto c = random_limb(s);
        const point2d mid = 0.5 * (c[0] + c[1]);
        bool far = true;
        for (const auto& o : out) far = far && (0.5 * (o[0] + o[1]) - mid).norm() >= 30.0 * 0.5;
        if (far) out.push_back(c);
      }
      produced += out.size();
      produced_first += out.size();
      return out;
    }
    ++calls_with;
    CHECK(unit.pairs.size() == detectors.size());
    const learned_part_cost cost(detectors[0], train.images[image]);
    std::vector<std::pair<float, std::vector<point2d>>> scored;
    for (int i = 0; i < 200; ++i) {
      auto c = random_limb(s);
      scored.emplace_back(cost(c[0].cast<float>(), c[1].cast<float>(), 8.0f), c);
    }
    std::sort(scored.begin(), scored.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    for (std::size_t i = 0; i < 20; ++i) out.push_back(scored[i].second);
    produced += out.size();
    return out;
  };
  bootstrap_options o;
  o.boost.rounds = 30;
  const auto units = part_units(pairs);
  std::size_t steps = 0;
  const auto r = bootstrap_train(std::span<const std::vector<point2d>>(train.truths),
                                 std::span<const feature_maps>(train.images), units, pool, generate,
                                 o, g, [&](const progress&) { ++steps; });
  CHECK(steps == 2);
  CHECK(calls_without == 8);  // iteration 1: a joint tree without detectors
  CHECK(calls_with == 8);     // iteration 2: the learned detector's optima
  REQUIRE(r.rounds.size() == 2);
  CHECK(r.rounds[0].candidates == produced_first);
  CHECK(r.rounds[1].candidates == produced);  // xi accumulates
  CHECK(produced == produced_first + 8 * 20);
  CHECK(r.rounds[1].samples > r.rounds[0].samples);
  REQUIRE(r.detectors.size() == 1);
  CHECK(r.detectors[0].pair == pair);
  CHECK(r.detectors[0].model.weak.size() == 30);
  // Held-out images: the annotated limb is cheaper than nearly all wrong random limbs.
  const world test = make_world(10, 2);
  random_engine h(3);
  std::size_t wrong = 0, beaten = 0, first = 0;
  for (std::size_t k = 0; k < test.truths.size(); ++k) {
    const learned_part_cost cost(r.detectors[0], test.images[k]);
    const float truth =
        cost(test.truths[k][0].cast<float>(), test.truths[k][1].cast<float>(), 8.0f);
    std::size_t better = 0;
    for (int i = 0; i < 50; ++i) {
      const auto c = random_limb(h);
      if (is_positive(c, test.truths[k], {}, 10.0)) continue;
      better += cost(c[0].cast<float>(), c[1].cast<float>(), 8.0f) < truth ? 1u : 0u;
      ++wrong;
    }
    beaten += better;
    first += better == 0 ? 1u : 0u;
  }
  INFO("truth ranked first in ", first, " of 10 held-out images; beaten by ", beaten, " of ",
       wrong);
  CHECK(first >= 6);
  CHECK(static_cast<double>(beaten) <= 0.03 * static_cast<double>(wrong));
  // The whole seeded run, pinned to its result with GCC 12 (and glibc's libm, which the
  // scenes' cos/sin and the weak outputs' log use): the same with every compiler.
  CHECK(r.rounds[0].samples == 396);
  CHECK(r.rounds[1].samples == 884);
  CHECK(r.rounds[1].positives == 442);
  digest chosen;
  for (const auto& f : r.detectors[0].features) chosen.add(f);
  CHECK(chosen.h == 16000430959551248127ULL);
  CHECK(first == 7);
  CHECK(beaten == 5);
  CHECK(wrong == 486);
}

TEST_CASE("branch-based units and bad input") {
  const world w = make_world(3, 4);
  const std::vector<joint_pair> pairs = {{0, 1}};
  random_engine g(1);
  pose_feature_pool_options po;
  po.positions = 5;
  const auto pool = generate_pose_features(pairs, po, g);
  const auto none = [](std::size_t, const training_unit&, std::span<const part_detector>) {
    return std::vector<std::vector<point2d>>{};
  };
  static_assert(candidate_generator<decltype(none)>);
  static_assert(!candidate_generator<int>);
  const training_unit branch{{{0, 1}, {1, 2}}};
  CHECK(branch.joints() == std::vector<index_t>{0, 1, 2});
  CHECK(part_units(pairs).size() == 1);
  const bootstrap_options o;
  const auto units = part_units(pairs);
  const std::span<const std::vector<point2d>> truths(w.truths);
  const std::span<const feature_maps> images(w.images);
  CHECK_THROWS_NAMING(bootstrap_train(truths, images.first(2), units, pool, none, o, g), "images");
  CHECK_THROWS_NAMING(
      bootstrap_train(truths, images, std::span<const training_unit>{}, pool, none, o, g), "units");
  const std::vector<training_unit> empty_unit(1);
  CHECK_THROWS_NAMING(bootstrap_train(truths, images, empty_unit, pool, none, o, g), "units");
  bootstrap_options zero = o;
  zero.iterations = 0;
  CHECK_THROWS_NAMING(bootstrap_train(truths, images, units, pool, none, zero, g), "options");
  const std::vector<training_unit> other = {training_unit{{{3, 4}}}};
  CHECK_THROWS_NAMING(bootstrap_train(truths, images, other, pool, none, o, g), "pool");
  // No candidates at all: only (jittered) truths, nothing to separate -> empty detectors,
  // reported as converged, not an exception.
  const auto r = bootstrap_train(truths, images, units, pool, none, o, g);
  REQUIRE(r.detectors.size() == 1);
  CHECK(r.detectors[0].model.weak.empty());
  CHECK(r.rounds[0].status == boost_status::converged);
}
