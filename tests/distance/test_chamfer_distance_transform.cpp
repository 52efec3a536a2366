#include <articulate/core/random.hpp>
#include <articulate/distance/chamfer_distance_transform.hpp>

#include "test_support.hpp"

#include <cmath>
#include <cstdlib>
#include <limits>

using namespace articulate;

namespace {

constexpr float inf = std::numeric_limits<float>::infinity();
constexpr chamfer_metric all_metrics[] = {chamfer_metric::l1, chamfer_metric::chamfer_3_4,
                                          chamfer_metric::chamfer_5_7_11};

// The mask's path metric in closed form (independent of the raster passes).
double metric_distance(chamfer_metric m, index_t dx_signed, index_t dy_signed) {
  double dx = static_cast<double>(std::abs(dx_signed)),
         dy = static_cast<double>(std::abs(dy_signed));
  if (dy > dx) std::swap(dx, dy);
  switch (m) {
    case chamfer_metric::l1:
      return dx + dy;
    case chamfer_metric::chamfer_3_4:
      return dx + dy / 3.0;
    case chamfer_metric::chamfer_5_7_11:
      return 2 * dy <= dx ? dx + dy / 5.0 : (4.0 * dx + 3.0 * dy) / 5.0;
  }
  return 0;
}

// Brute force F(y) = min_x d(x, y) + f(x) with d the metric (Euclidean when euclid).
image<double> brute_force(const image<float>& f, chamfer_metric m, bool euclid) {
  image<double> out(f.rows(), f.cols());
  for (index_t y = 0; y < f.rows(); ++y)
    for (index_t x = 0; x < f.cols(); ++x) {
      double best = std::numeric_limits<double>::infinity();
      for (index_t qy = 0; qy < f.rows(); ++qy)
        for (index_t qx = 0; qx < f.cols(); ++qx) {
          if (!(f(qy, qx) < inf)) continue;
          const double d =
              euclid ? std::hypot(static_cast<double>(x - qx), static_cast<double>(y - qy))
                     : metric_distance(m, x - qx, y - qy);
          best = std::min(best, d + static_cast<double>(f(qy, qx)));
        }
      out(y, x) = best;
    }
  return out;
}

image<float> random_cost(index_t w, index_t h, double inf_fraction, random_engine& engine) {
  image<float> c(h, w);
  for (index_t i = 0; i < c.size(); ++i)
    c.data()[i] =
        uniform01(engine) < inf_fraction ? inf : static_cast<float>(20.0 * uniform01(engine));
  return c;
}

bool close(double got, double expected) {
  if (std::isinf(expected)) return std::isinf(got) && got > 0;
  return std::abs(got - expected) <= 1e-4 * (1.0 + std::abs(expected));
}

}  // namespace

TEST_CASE("L1 and chamfer cost transforms equal their brute-force path metric") {
  random_engine engine(99);
  const index_t sizes[] = {1, 2, 3, 6, 19};
  for (chamfer_metric m : all_metrics)
    for (index_t w : sizes)
      for (index_t h : sizes)
        for (double inf_fraction : {0.0, 0.9, 1.0}) {
          const image<float> f = random_cost(w, h, inf_fraction, engine);
          const image<double> e = brute_force(f, m, false);
          const image<float> got = cost_distance_transform(f, cost_transform_options{m});
          int bad = 0;
          for (index_t i = 0; i < f.size(); ++i) bad += close(got.data()[i], e.data()[i]) ? 0 : 1;
          INFO("metric ", static_cast<int>(m), " size ", w, "x", h, " inf fraction ", inf_fraction);
          CHECK(bad == 0);
        }
  // Binary map (0 on features, +inf elsewhere) at 64x64 with sparse features.
  for (chamfer_metric m : all_metrics) {
    image<float> f = make_image<float>(64, 64, inf);
    for (int i = 0; i < 6; ++i) {
      // One draw per statement (argument order is unspecified): the column first, as GCC.
      const auto x = static_cast<index_t>(uniform_index(engine, 64));
      const auto y = static_cast<index_t>(uniform_index(engine, 64));
      f(y, x) = 0.0f;
    }
    const image<double> e = brute_force(f, m, false);
    const image<float> got = cost_distance_transform(f, cost_transform_options{m});
    int bad = 0;
    for (index_t i = 0; i < f.size(); ++i) bad += close(got.data()[i], e.data()[i]) ? 0 : 1;
    CHECK(bad == 0);
  }
}

TEST_CASE("chamfer error bounds hold against the exact Euclidean cost transform and are tight") {
  random_engine engine(5);
  for (chamfer_metric m : all_metrics) {
    const metric_bounds_t bounds = metric_bounds(m);
    double lowest = 10, highest = 0;
    for (int trial = 0; trial < 8; ++trial) {
      const image<float> f = random_cost(24, 20, trial % 2 == 0 ? 0.99 : 0.8, engine);
      const image<double> exact = brute_force(f, m, true);
      const image<float> got = cost_distance_transform(f, cost_transform_options{m});
      for (index_t i = 0; i < f.size(); ++i) {
        const double e = exact.data()[i];
        if (std::isinf(e)) {
          CHECK(std::isinf(got.data()[i]));
          continue;
        }
        if (e == 0) continue;
        const double ratio = got.data()[i] / e;
        lowest = std::min(lowest, ratio);
        highest = std::max(highest, ratio);
      }
    }
    INFO("metric ", static_cast<int>(m), " ratios ", lowest, " .. ", highest);
    CHECK(lowest >= bounds.lower - 1e-6);
    CHECK(highest <= bounds.upper + 1e-6);
  }
  // The bounds are attained: displacements (1,1), (3,1) for 3-4 and (2,1), (5,1) for 5-7-11.
  auto ratio_at = [](chamfer_metric m, index_t dx, index_t dy) {
    image<float> f = make_image<float>(8, 8, inf);
    f(0, 0) = 0.0f;
    return cost_distance_transform(f, cost_transform_options{m})(dy, dx) /
           std::hypot(double(dx), double(dy));
  };
  CHECK(ratio_at(chamfer_metric::chamfer_3_4, 1, 1) ==
        doctest::Approx(metric_bounds(chamfer_metric::chamfer_3_4).lower));
  CHECK(ratio_at(chamfer_metric::chamfer_3_4, 3, 1) ==
        doctest::Approx(metric_bounds(chamfer_metric::chamfer_3_4).upper));
  CHECK(ratio_at(chamfer_metric::chamfer_5_7_11, 2, 1) ==
        doctest::Approx(metric_bounds(chamfer_metric::chamfer_5_7_11).lower));
  CHECK(ratio_at(chamfer_metric::chamfer_5_7_11, 5, 1) ==
        doctest::Approx(metric_bounds(chamfer_metric::chamfer_5_7_11).upper));
  CHECK(ratio_at(chamfer_metric::l1, 4, 4) ==
        doctest::Approx(metric_bounds(chamfer_metric::l1).upper));
  CHECK(ratio_at(chamfer_metric::l1, 7, 0) == doctest::Approx(1.0));
}

TEST_CASE("cost transforms: truncation, metamorphic flips, wide images, aliasing") {
  random_engine engine(31);
  const image<float> f = random_cost(33, 21, 0.95, engine);
  for (chamfer_metric m : all_metrics) {
    const image<float> full = cost_distance_transform(f, cost_transform_options{m});
    const image<float> cut = cost_distance_transform(f, cost_transform_options{m, 4.0f});
    CHECK((cut == full.min(4.0f)).all());
    const image<float> ft = f.transpose();
    const image<float> t = cost_distance_transform(ft, cost_transform_options{m});
    CHECK(((t.transpose() - full).abs() <= 1e-4f).all());
    const image<float> fl = f.rowwise().reverse();
    const image<float> flipped = cost_distance_transform(fl, cost_transform_options{m});
    CHECK(((flipped.rowwise().reverse() - full).abs() <= 1e-4f).all());
    // In place.
    image<float> inplace = f;
    cost_distance_transform(inplace, view(inplace), cost_transform_options{m});
    CHECK((inplace == full).all());
  }
  // Wider than 4096 columns: a single source, axial distances are exact.
  image<float> wide = make_image<float>(5000, 2, inf);
  wide(0, 10) = 1.0f;
  const image<float> wd = cost_distance_transform(wide);
  CHECK(wd(0, 4999) == doctest::Approx(1.0 + 4989.0));
  CHECK(wd(1, 10) == doctest::Approx(2.0));
  // Everything +inf stays +inf (never NaN); NaN counts as +inf.
  image<float> nan_cost = make_image<float>(4, 3, inf);
  nan_cost(1, 1) = std::nanf("");
  CHECK((cost_distance_transform(nan_cost) == inf).all());
  nan_cost(0, 0) = 0.0f;
  CHECK(cost_distance_transform(nan_cost).isFinite().all());
}

TEST_CASE("cost transform bad input throws naming the parameter") {
  const image<float> c = make_image<float>(4, 3, 1.0f);
  const image<float> empty;
  image<float> wrong(4, 3);
  CHECK_THROWS_NAMING(cost_distance_transform(empty), "cost");
  CHECK_THROWS_NAMING(cost_distance_transform(c, view(wrong)), "out");
  CHECK_THROWS_NAMING(cost_distance_transform(c, cost_transform_options{chamfer_metric::l1, -1.0f}),
                      "d_thresh");
  CHECK_THROWS_NAMING(
      cost_distance_transform(c, cost_transform_options{chamfer_metric::l1, std::nanf("")}),
      "d_thresh");
  CHECK_THROWS_NAMING(
      cost_distance_transform(c, cost_transform_options{static_cast<chamfer_metric>(7)}), "metric");
}
