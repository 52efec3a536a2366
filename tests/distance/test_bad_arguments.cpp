// Bad arguments at the distance layer's entry points: an exception naming the parameter,
// never a read outside the buffers.
#include <articulate/distance/euclidean_distance_transform.hpp>
#include <articulate/distance/generalized_distance_transform.hpp>

#include "test_support.hpp"

#include <cmath>
#include <limits>

using namespace articulate;

TEST_CASE("generalized_distance_transform: coefficients that drive a pass to -inf are rejected") {
  const image<float> cost = image<float>::Constant(4, 4, 1.0f);
  // Valid coefficients each (finite, a >= 0), but b_x * 3 px is below -FLT_MAX.
  const gdt_options steep{1e-30f, 3e38f, 1.0f, 0.0f};
  CHECK_THROWS_NAMING(generalized_distance_transform(cost, steep), "options");
  image<float> out(4, 4);
  CHECK_THROWS_NAMING(generalized_distance_transform(cost, view(out), steep), "options");
  const gdt_options steep_y{1.0f, 0.0f, 0.0f, -3e38f};
  CHECK_THROWS_NAMING(generalized_distance_transform(cost, steep_y), "options");
  // A very low cost plus an ordinary pull also leaves the float range.
  image<float> low = image<float>::Constant(4, 4, 1.0f);
  low(0, 0) = -3.3e38f;
  CHECK_THROWS_NAMING(generalized_distance_transform(low, gdt_options{0.0f, 1e37f, 1.0f, 0.0f}),
                      "options");
  const image<float> row = image<float>::Constant(1, 4, 1.0f);
  image<float> row_out(1, 4);
  CHECK_THROWS_NAMING(generalized_distance_transform_1d(row, view(row_out), 1e-30f, 3e38f),
                      "options");
  // -infinity is still named as the cost; +infinity everywhere stays allowed.
  image<float> minus = image<float>::Constant(4, 4, 1.0f);
  minus(1, 2) = -std::numeric_limits<float>::infinity();
  CHECK_THROWS_NAMING(generalized_distance_transform(minus), "cost");
  const image<float> impossible =
      image<float>::Constant(4, 4, std::numeric_limits<float>::infinity());
  const auto r = generalized_distance_transform(impossible, steep);
  CHECK(r.arg_min(0, 0) == -1);
  // Large but representable: the analytic minimum 1 + min_d (1e-30 d^2 + 1e30 d) at d = -3.
  const auto ok = generalized_distance_transform(cost, gdt_options{1e-30f, 1e30f, 1.0f, 0.0f});
  CHECK(ok.value(0, 0) == doctest::Approx(-3e30).epsilon(1e-6));
}

TEST_CASE("nearest_point: a width of 0 and the no-feature index are named, not divided by") {
  CHECK(nearest_point(7, 3) == point2i(1, 2));
  CHECK_THROWS_NAMING(nearest_point(7, 0), "width");
  CHECK_THROWS_NAMING(nearest_point(7, -2), "width");
  CHECK_THROWS_NAMING(nearest_point(-1, 4), "index");
}
