#include <articulate/core/random.hpp>
#include <articulate/imgproc/integral_image.hpp>

#include "test_support.hpp"

#include <cstdint>
#include <limits>

using namespace articulate;

namespace {
template <class T>
image<T> random_image(random_engine& g, index_t w, index_t h, int levels) {
  image<T> img(h, w);
  for (index_t i = 0; i < img.size(); ++i)
    img.data()[i] = static_cast<T>(uniform_index(g, static_cast<std::uint64_t>(levels)));
  return img;
}
// Oracles: direct summation over the clipped region.
template <class T>
double direct_rect(const image<T>& img, const rect& r, bool squared, index_t* count) {
  double s = 0;
  index_t n = 0;
  for (index_t y = r.y; y < r.bottom(); ++y)
    for (index_t x = r.x; x < r.right(); ++x)
      if (x >= 0 && y >= 0 && x < img.cols() && y < img.rows()) {
        const double v = static_cast<double>(img(y, x));
        s += squared ? v * v : v;
        ++n;
      }
  *count = n;
  return s;
}
template <class T>
double direct_disc(const image<T>& img, double cx, double cy, double r, index_t* count) {
  double s = 0;
  index_t n = 0;
  for (index_t y = 0; y < img.rows(); ++y)
    for (index_t x = 0; x < img.cols(); ++x) {
      const double dx = double(x) - cx, dy = double(y) - cy;
      if (dx * dx + dy * dy < r * r) {
        s += static_cast<double>(img(y, x));
        ++n;
      }
    }
  *count = n;
  return s;
}
}  // namespace

TEST_CASE("rectangle sums equal direct summation, including rectangles over the borders") {
  random_engine g(11);
  for (const auto& [w, h] : {std::pair{1, 1}, {1, 7}, {9, 1}, {2, 3}, {17, 13}, {40, 31}}) {
    const image<std::uint8_t> img = random_image<std::uint8_t>(g, w, h, 256);
    const integral_image<> sum(img);
    const squared_integral_image<std::int64_t> sq(img);
    CHECK(sum.width() == w);
    CHECK(sum.height() == h);
    for (int trial = 0; trial < 200; ++trial) {
      const rect r{static_cast<index_t>(uniform_index(g, static_cast<std::uint64_t>(w + 6))) - 3,
                   static_cast<index_t>(uniform_index(g, static_cast<std::uint64_t>(h + 6))) - 3,
                   static_cast<index_t>(uniform_index(g, static_cast<std::uint64_t>(w + 4))),
                   static_cast<index_t>(uniform_index(g, static_cast<std::uint64_t>(h + 4)))};
      index_t n = 0, n2 = 0;
      const double expected = direct_rect(img, r, false, &n);
      const double expected_sq = direct_rect(img, r, true, &n2);
      CHECK(sum.sum(r) == expected);
      CHECK(static_cast<double>(sq.sum(r)) == expected_sq);
      CHECK(sum.count(r) == n);
      CHECK(sum.mean(r) == doctest::Approx(n == 0 ? 0.0 : expected / double(n)));
    }
    // The whole image, and rectangles touching each border exactly.
    index_t n = 0;
    CHECK(sum.sum(rect{0, 0, w, h}) == direct_rect(img, rect{0, 0, w, h}, false, &n));
    CHECK(sum.sum(rect{w - 1, 0, 1, h}) == direct_rect(img, rect{w - 1, 0, 1, h}, false, &n));
    CHECK(sum.sum(rect{0, h - 1, w, 1}) == direct_rect(img, rect{0, h - 1, w, 1}, false, &n));
    CHECK(sum.sum(rect{-5, -5, 5, 5}) == 0.0);  // entirely outside
    CHECK(sum.sum(rect{w, 0, 3, h}) == 0.0);
  }
}

TEST_CASE("disc sums equal direct summation, for discs partly or wholly outside") {
  random_engine g(12);
  const image<std::uint8_t> img = random_image<std::uint8_t>(g, 23, 17, 2);  // a 0/1 mask
  const integral_image<> sum(img);
  for (int trial = 0; trial < 400; ++trial) {
    const double cx = uniform(g, -8.0, 31.0), cy = uniform(g, -8.0, 25.0);
    const double r = trial % 4 == 0 ? double(uniform_index(g, 12)) : uniform(g, 0.0, 14.0);
    index_t n = 0;
    const double expected = direct_disc(img, cx, cy, r, &n);
    CHECK(sum.disc_sum(cx, cy, r) == expected);
    CHECK(sum.disc_count(cx, cy, r) == n);
    CHECK(sum.disc_mean(cx, cy, r) == doctest::Approx(n == 0 ? 0.0 : expected / double(n)));
  }
  // Integer centres and radii: |p - c| < r is strict, so r = 1 is one pixel.
  index_t n = 0;
  CHECK(sum.disc_count(5, 5, 1) == 1);
  CHECK(sum.disc_count(5, 5, 0) == 0);
  CHECK(sum.disc_count(5, 5, 2) == 9);                            // (0,0), 4 at 1, 4 at sqrt 2
  CHECK(sum.disc_sum(0, 0, 3) == direct_disc(img, 0, 0, 3, &n));  // a quarter inside
  CHECK(sum.disc_count(0, 0, 3) == n);
  CHECK(sum.disc_count(-100, 5, 50) == 0);
  CHECK(sum.disc_count(11, 8, 1e6) == 23 * 17);  // covers all
}

TEST_CASE("float images, squared sums for variances, and the empty image") {
  random_engine g(13);
  image<float> img(9, 12);
  for (index_t i = 0; i < img.size(); ++i)
    img.data()[i] = static_cast<float>(uniform(g, -2.0, 3.0));
  const integral_image<> sum(img);
  const squared_integral_image<> sq(img);
  const rect r{2, 1, 7, 5};
  double s = 0, s2 = 0;
  for (index_t y = r.y; y < r.bottom(); ++y)
    for (index_t x = r.x; x < r.right(); ++x) {
      s += double(img(y, x));
      s2 += double(img(y, x)) * double(img(y, x));
    }
  CHECK(sum.sum(r) == doctest::Approx(s).epsilon(1e-12));
  CHECK(sq.sum(r) == doctest::Approx(s2).epsilon(1e-12));
  // A strided sub-view is summed as an image of its own.
  const integral_image<> roi(view(img).sub(r));
  CHECK(roi.sum(rect{0, 0, 7, 5}) == doctest::Approx(s).epsilon(1e-12));

  const integral_image<> empty(image<float>(0, 0));
  CHECK(empty.sum(rect{0, 0, 5, 5}) == 0.0);
  CHECK(empty.disc_sum(0, 0, 3) == 0.0);
  CHECK(integral_image<>().count(rect{0, 0, 2, 2}) == 0);
}

TEST_CASE("a 4K frame of 255s cannot overflow") {
  const image<std::uint8_t> img = make_image<std::uint8_t>(3840, 2160, 255);
  const squared_integral_image<> sq(img);
  CHECK(sq.sum(rect{0, 0, 3840, 2160}) == 3840.0 * 2160.0 * 65025.0);
  const integral_image<std::int64_t> sum(img);
  CHECK(sum.sum(rect{0, 0, 3840, 2160}) == std::int64_t{3840} * 2160 * 255);
}

TEST_CASE("disc queries reject a negative or non-finite radius or centre") {
  const integral_image<> sum(make_image<std::uint8_t>(4, 4, 1));
  CHECK_THROWS_NAMING(sum.disc_sum(1, 1, -1), "radius");
  CHECK_THROWS_NAMING(sum.disc_count(1, 1, std::nan("")), "radius");
  CHECK_THROWS_NAMING(sum.disc_mean(std::nan(""), 1, 1), "centre_x");
  CHECK_THROWS_NAMING(sum.disc_sum(1, HUGE_VAL, 1), "centre_y");
}

TEST_CASE("8-bit tables (double, int32, plain and squared) equal a direct prefix sum") {
  // Widths on both sides of the 16-pixel blocks of the vector build, strided views, and
  // the same tables with the vector kernels off (bit-identical by contract).
  random_engine g(17);
  for (const index_t w : {1, 15, 16, 17, 31, 32, 33, 47, 64, 101}) {
    const index_t h = 1 + w % 7;
    const image<std::uint8_t> big = random_image<std::uint8_t>(g, w + 3, h + 2, 256);
    const auto in = view(big).sub(rect{2, 1, w, h});
    image<double> direct = image<double>::Zero(h + 1, w + 1), direct_sq = direct;
    for (index_t y = 0; y < h; ++y)
      for (index_t x = 0; x < w; ++x) {
        const double v = in(x, y);
        direct(y + 1, x + 1) = v + direct(y, x + 1) + direct(y + 1, x) - direct(y, x);
        direct_sq(y + 1, x + 1) =
            v * v + direct_sq(y, x + 1) + direct_sq(y + 1, x) - direct_sq(y, x);
      }
    CAPTURE(w);
    for (const int kernel : {0, 1, 2}) {  // widest available, AVX2 at most, scalar
      CAPTURE(kernel);
      allow_avx512(kernel == 0);
      allow_avx2(kernel < 2);
      const integral_image<double> d(in);
      const integral_image<std::int32_t> i32(in);
      const squared_integral_image<double> sq(in);
      const squared_integral_image<std::int32_t> sq32(in);
      CHECK((d.table().array() == direct.array()).all());
      CHECK((i32.table().cast<double>().array() == direct.array()).all());
      CHECK((sq.table().array() == direct_sq.array()).all());
      CHECK((sq32.table().cast<double>().array() == direct_sq.array()).all());
    }
    allow_avx2(true);
    allow_avx512(true);
  }
}

TEST_CASE("rectangle queries clip huge rectangles without overflow") {
  random_engine g(19);
  const image<std::uint8_t> img = random_image<std::uint8_t>(g, 6, 4, 256);
  const integral_image<> sum(img);
  constexpr index_t big = std::numeric_limits<index_t>::max();
  constexpr index_t small = std::numeric_limits<index_t>::min();
  index_t n = 0;
  // x + width overflows: clipped to columns [2, 6) of row 0.
  CHECK(sum.sum(rect{2, 0, big, 1}) == direct_rect(img, rect{2, 0, 4, 1}, false, &n));
  CHECK(sum.count(rect{2, 0, big, 1}) == 4);
  CHECK(sum.sum(rect{0, 1, 3, big}) == direct_rect(img, rect{0, 1, 3, 3}, false, &n));
  // From far left / above with the largest size: the whole image.
  CHECK(sum.sum(rect{small, small, big, big}) == 0.0);  // ends at -1: nothing inside
  CHECK(sum.sum(rect{-5, -5, big, big}) == direct_rect(img, rect{0, 0, 6, 4}, false, &n));
  CHECK(sum.count(rect{-5, -5, big, big}) == 24);
  CHECK(sum.mean(rect{big, 0, big, 1}) == 0.0);
  CHECK(sum.sum(rect{1, 1, small, 2}) == 0.0);  // negative size: empty
}
