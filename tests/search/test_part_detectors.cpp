// Limb-rectangle sums (eq. 4.8, 4.11, P_limb) against direct summation over pixel centres.
#include <articulate/core/random.hpp>
#include <articulate/core/simd_dispatch.hpp>
#include <articulate/search/part_cost.hpp>
#include <articulate/search/part_detectors.hpp>

#include "test_support.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

using namespace articulate;
using namespace articulate::search;

namespace {
// Direct oracle: every pixel centre c with 0 <= (c-a).e <= L and |(c-a).n| <= w/2.
double direct_sum(const image<float>& img, const point2d& a, const point2d& b, double w,
                  index_t* count = nullptr) {
  const point2d d = b - a;
  const double len = d.norm();
  const point2d e = len > 1e-12 ? point2d(d / len) : point2d(1.0, 0.0);
  const point2d n(-e.y(), e.x());
  double s = 0.0;
  index_t k = 0;
  for (index_t y = 0; y < img.rows(); ++y)
    for (index_t x = 0; x < img.cols(); ++x) {
      const point2d c = point2d(static_cast<double>(x), static_cast<double>(y)) - a;
      const double u = c.dot(e), v = c.dot(n);
      if (u >= -1e-9 && u <= len + 1e-9 && std::abs(v) <= w / 2 + 1e-9) {
        s += static_cast<double>(img(y, x));
        ++k;
      }
    }
  if (count) *count = k;
  return s;
}
}  // namespace

TEST_CASE("limb rectangle sums equal direct summation (rows, columns, borders, templates)") {
  random_engine g(5);
  image<float> img(37, 41);
  for (index_t y = 0; y < img.rows(); ++y)
    for (index_t x = 0; x < img.cols(); ++x) img(y, x) = static_cast<float>(uniform(g, -1.0, 1.0));
  const row_prefix_sums sums{image_view<const float>(img)};
  const rectangle_colour_cost detector(img);
  for (int trial = 0; trial < 300; ++trial) {
    // Parents anywhere (also near borders, so rectangles get clipped), random offsets.
    const point2i p(static_cast<index_t>(uniform_index(g, 41)),
                    static_cast<index_t>(uniform_index(g, 37)));
    const point2i o(static_cast<index_t>(uniform_index(g, 41)) - 20,
                    static_cast<index_t>(uniform_index(g, 41)) - 20);
    const float w = static_cast<float>(uniform(g, 1.0, 12.0));
    const double ref =
        direct_sum(img, p.cast<double>(), (p + o).cast<double>(), static_cast<double>(w));
    CHECK(sums.limb_sum(p.cast<double>(), (p + o).cast<double>(), static_cast<double>(w)).first ==
          doctest::Approx(ref).epsilon(1e-9));
    CHECK(static_cast<double>(detector(p, point2i(p + o), w)) ==
          doctest::Approx(ref).epsilon(1e-4).scale(1.0));
    const auto t = make_limb_template(o, static_cast<double>(w));
    CHECK(sums.template_sum(t, p) == doctest::Approx(ref).epsilon(1e-9).scale(1.0));
    const auto bound = detector.bind({o}, w);
    CHECK(static_cast<double>(bound(p, 0)) == doctest::Approx(ref).epsilon(1e-4).scale(1.0));
  }
}

TEST_CASE("fixed_row_prefix_sums: exact sums of the rounded pixels; the quantum; SSE2 = AVX2") {
  random_engine g(9);
  // |values| <= 10 at 640x480: quantum 2^-9 (the largest k with w h 10 2^k < 2^31).
  image<float> big = image<float>::Zero(480, 640);
  big(7, 3) = -10.0f;
  CHECK(fixed_row_prefix_sums(image_view<const float>(big)).quantum() == std::ldexp(1.0, -9));
  image<float> img(37, 41);
  for (index_t y = 0; y < img.rows(); ++y)
    for (index_t x = 0; x < img.cols(); ++x)
      img(y, x) = static_cast<float>(uniform(g, -300.0, 300.0));
  const fixed_row_prefix_sums fixed{image_view<const float>(img)};
  const double q = fixed.quantum();
  CHECK(300.0 * static_cast<double>(img.size()) / q <
        std::ldexp(1.0, 31));  // the bound that makes sums exact
  CHECK(600.0 * static_cast<double>(img.size()) / q >=
        std::ldexp(1.0, 31) / 2);  // and the finest quantum that keeps it
  // Oracle: each pixel rounded to the quantum (half away from zero), summed in 64 bits.
  const auto rounded = [&](const point2d& a, const point2d& b, double w) {
    const point2d d = b - a;
    const double len = d.norm();
    const point2d e = len > 1e-12 ? point2d(d / len) : point2d(1.0, 0.0);
    const point2d n(-e.y(), e.x());
    std::int64_t s = 0;
    for (index_t y = 0; y < img.rows(); ++y)
      for (index_t x = 0; x < img.cols(); ++x) {
        const point2d c = point2d(static_cast<double>(x), static_cast<double>(y)) - a;
        if (c.dot(e) >= -1e-9 && c.dot(e) <= len + 1e-9 && std::abs(c.dot(n)) <= w / 2 + 1e-9)
          s += std::llround(static_cast<double>(img(y, x)) / q);
      }
    return static_cast<double>(s) * q;
  };
  const row_prefix_sums exact{image_view<const float>(img)};
  for (int trial = 0; trial < 200; ++trial) {
    const point2i p(static_cast<index_t>(uniform_index(g, 41)),
                    static_cast<index_t>(uniform_index(g, 37)));
    const point2i o(static_cast<index_t>(uniform_index(g, 41)) - 20,
                    static_cast<index_t>(uniform_index(g, 41)) - 20);
    const double w = uniform(g, 1.0, 12.0);
    const auto t = make_limb_template(o, w);
    const double s = fixed.template_sum(t, p);
    CHECK(s == rounded(p.cast<double>(), (p + o).cast<double>(), w));
    const auto [sd, n] = exact.template_sum(t.by_columns ? limb_span_template(o, w) : t.runs, p);
    CHECK(std::fabs(s - sd) <= static_cast<double>(n) * q / 2 + 1e-9);
    CHECK(fixed.limb_sum(p.cast<double>(), (p + o).cast<double>(), w).first == s);
  }
  // The AVX2 and SSE2 kernels give the same rows, for both storages.
  const auto t = make_limb_template(point2i(9, 14), 5.0);
  const auto cf = fixed.compile(t);
  const auto ce = exact.compile(t);
  std::vector<double> f_avx(41), f_sse(41), e_avx(41), e_sse(41);
  fixed.template_row_sums(t, cf, point2i(0, 3), 41, f_avx.data());
  exact.template_row_sums(t, ce, point2i(0, 3), 41, e_avx.data());
  allow_avx2(false);
  fixed.template_row_sums(t, cf, point2i(0, 3), 41, f_sse.data());
  exact.template_row_sums(t, ce, point2i(0, 3), 41, e_sse.data());
  allow_avx2(true);
  CHECK(f_avx == f_sse);
  CHECK(e_avx == e_sse);
  for (index_t k = 0; k < 41; ++k)
    CHECK(f_avx[static_cast<std::size_t>(k)] == fixed.template_sum(t, point2i(k, 3)));
  img(5, 5) = std::numeric_limits<float>::quiet_NaN();
  CHECK_THROWS_NAMING(fixed_row_prefix_sums(image_view<const float>(img)), "in");
  CHECK_THROWS_NAMING(rectangle_colour_cost(img), "pixel_cost");
}

TEST_CASE(
    "fixed_row_prefix_sums of integer pixels (the integer-scale path) equal those of the same "
    "values as floats") {
  random_engine g(11);
  image<std::uint8_t> mask(29, 33);
  image<std::int16_t> signed_img(29, 33);
  image<float> mask_f(29, 33), signed_f(29, 33);
  for (index_t y = 0; y < mask.rows(); ++y)
    for (index_t x = 0; x < mask.cols(); ++x) {
      mask(y, x) = static_cast<std::uint8_t>(uniform_index(g, 256));
      signed_img(y, x) = static_cast<std::int16_t>(static_cast<int>(uniform_index(g, 2001)) - 1000);
      mask_f(y, x) = mask(y, x);
      signed_f(y, x) = signed_img(y, x);
    }
  const fixed_row_prefix_sums a{image_view<const std::uint8_t>(mask)},
      af{image_view<const float>(mask_f)};
  const fixed_row_prefix_sums b{image_view<const std::int16_t>(signed_img)},
      bf{image_view<const float>(signed_f)};
  CHECK(a.quantum() == af.quantum());
  CHECK(a.quantum() < 1.0);  // an integer scale: the integer path is the one taken
  CHECK(b.quantum() == bf.quantum());
  for (int trial = 0; trial < 200; ++trial) {
    const point2i p(static_cast<index_t>(uniform_index(g, 33)),
                    static_cast<index_t>(uniform_index(g, 29)));
    const point2i o(static_cast<index_t>(uniform_index(g, 31)) - 15,
                    static_cast<index_t>(uniform_index(g, 31)) - 15);
    const auto t = make_limb_template(o, uniform(g, 1.0, 9.0));
    CHECK(a.template_sum(t, p) == af.template_sum(t, p));
    CHECK(b.template_sum(t, p) == bf.template_sum(t, p));
    const index_t y = static_cast<index_t>(uniform_index(g, 29)),
                  x0 = static_cast<index_t>(uniform_index(g, 33));
    const index_t x1 =
        x0 + static_cast<index_t>(uniform_index(g, static_cast<std::uint64_t>(33 - x0)));
    CHECK(a.span(y, x0, x1) == af.span(y, x0, x1));
    CHECK(b.span(y, x0, x1) == bf.span(y, x0, x1));
  }
}

TEST_CASE("region_cost (eq. 4.11) is the sum of its regions, limb_occupancy is a fraction") {
  image<float> fg = image<float>::Constant(40, 40, 1.0f),
               bkg = image<float>::Constant(40, 40, 10.0f),
               skin = image<float>::Constant(40, 40, 100.0f);
  const region_cost rc(fg, bkg, skin, forearm_limb_layout());
  // A horizontal limb from (10, 20) to (30, 20), width 4: core 0..0.7 fg, 0.7..1 skin, two
  // flanks of width 2 background; compare with direct sums of each region.
  const point2i p(10, 20), q(30, 20);
  const double fg_n = direct_sum(fg, point2d(10, 20), point2d(24, 20), 4.0);
  const double skin_n = direct_sum(skin, point2d(24, 20), point2d(30, 20), 4.0);
  const double bkg_n = direct_sum(bkg, point2d(10, 17), point2d(30, 17), 2.0) +
                       direct_sum(bkg, point2d(10, 23), point2d(30, 23), 2.0);
  CHECK(static_cast<double>(rc(p, q, 4.0f)) == doctest::Approx(fg_n + skin_n + bkg_n));
  image<std::uint8_t> mask = image<std::uint8_t>::Zero(40, 40);
  mask.block(0, 0, 40, 20).setOnes();  // left half moving
  const limb_occupancy occ(mask);
  CHECK(occ(point2i(2, 20), point2i(12, 20), 3.0f) == doctest::Approx(1.0));
  CHECK(occ(point2i(25, 20), point2i(35, 20), 3.0f) == doctest::Approx(0.0));
  CHECK(occ(point2i(15, 20), point2i(24, 20), 3.0f) == doctest::Approx(0.5));
  CHECK(occ.occupancy(make_limb_template(point2i(9, 0), 3.0), point2i(15, 20)) ==
        doctest::Approx(0.5));
  CHECK(occ.occupancy(make_limb_template(point2i(9, 0), 3.0), point2i(-3, 20)) ==
        doctest::Approx(1.0));
  CHECK_THROWS_NAMING(region_cost(fg, image<float>(image<float>::Zero(3, 3)), skin), "bkg_cost");
  CHECK_THROWS_NAMING(rectangle_colour_cost(image<float>()), "pixel_cost");
  CHECK_THROWS_NAMING(limb_occupancy(image<std::uint8_t>()), "motion_mask");
}

// A learned detector's signature (ch. 5) — continuous points — plugs in unchanged.
struct learned_like {
  float operator()(const point2f& a, const point2f& b, float w) const { return (a - b).norm() * w; }
};
static_assert(part_cost<learned_like>);
static_assert(part_cost<rectangle_colour_cost>);
static_assert(bindable_part_cost<rectangle_colour_cost>);
static_assert(!bindable_part_cost<learned_like>);
static_assert(part_cost<region_cost>);
static_assert(!part_cost<int>);
static_assert(part_cost_set<per_edge_part_costs<learned_like>>);
static_assert(part_cost_set<same_part_cost<region_cost>>);

TEST_CASE("part costs: a point2f callable gives the same Psi through the generic path") {
  const same_part_cost c{learned_like{}};
  CHECK(c(1, point2i(0, 0), point2i(3, 4), 2.0f) == doctest::Approx(10.0f));
  const std::vector<point2i> offs{point2i(3, 4)};
  const auto b = bind_edge(c, 1, offs, 2.0f);
  CHECK(b(point2i(5, 5), 0) == doctest::Approx(10.0f));
}
