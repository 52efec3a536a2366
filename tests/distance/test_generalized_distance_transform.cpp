#include <articulate/core/random.hpp>
#include <articulate/distance/euclidean_distance_transform.hpp>
#include <articulate/distance/generalized_distance_transform.hpp>

#include "test_support.hpp"

#include <cmath>
#include <cstdint>
#include <limits>

using namespace articulate;

namespace {

constexpr float inf = std::numeric_limits<float>::infinity();

double deformation(const gdt_options& o, index_t px, index_t py, index_t qx, index_t qy) {
  const double dx = static_cast<double>(px - qx), dy = static_cast<double>(py - qy);
  return o.a_x * dx * dx + o.b_x * dx + o.a_y * dy * dy + o.b_y * dy;
}

// Random costs in [0, 100), a fraction of them +infinity.
image<float> random_cost(index_t w, index_t h, double inf_fraction, random_engine& engine) {
  image<float> c(h, w);
  for (index_t i = 0; i < c.size(); ++i)
    c.data()[i] =
        uniform01(engine) < inf_fraction ? inf : static_cast<float>(100.0 * uniform01(engine));
  return c;
}

// O(n^2) oracle; checks the value and that the arg-min achieves it.
void check_gdt(const image<float>& cost, const gdt_options& o) {
  const gdt_result r = generalized_distance_transform(cost, o);
  const index_t w = cost.cols(), h = cost.rows();
  int bad_value = 0, bad_arg = 0;
  for (index_t py = 0; py < h; ++py)
    for (index_t px = 0; px < w; ++px) {
      double best = std::numeric_limits<double>::infinity();
      for (index_t qy = 0; qy < h; ++qy)
        for (index_t qx = 0; qx < w; ++qx)
          if (std::isfinite(cost(qy, qx)))
            best =
                std::min(best, static_cast<double>(cost(qy, qx)) + deformation(o, px, py, qx, qy));
      const double got = r.value(py, px);
      const std::int32_t a = r.arg_min(py, px);
      if (std::isinf(best)) {
        if (!(std::isinf(got) && got > 0)) ++bad_value;
        if (a != -1) ++bad_arg;
        continue;
      }
      const double tol = 1e-5 * (1.0 + std::abs(best));
      if (std::abs(got - best) > tol) ++bad_value;
      if (a < 0 || a >= cost.size()) {
        ++bad_arg;
        continue;
      }
      const index_t qx = a % w, qy = a / w;
      const double via = static_cast<double>(cost(qy, qx)) + deformation(o, px, py, qx, qy);
      if (std::abs(via - best) > tol) ++bad_arg;
    }
  INFO("size ", w, "x", h, " a_x ", o.a_x, " b_x ", o.b_x, " a_y ", o.a_y, " b_y ", o.b_y);
  CHECK(bad_value == 0);
  CHECK(bad_arg == 0);
  // The overload without arg-min gives the same values.
  image<float> alone(h, w);
  generalized_distance_transform(cost, view(alone), o);
  CHECK((alone == r.value).all());
}

}  // namespace

TEST_CASE("2-D generalized DT equals brute force, with +infinity entries and linear terms") {
  random_engine engine(42);
  const index_t sizes[] = {1, 2, 3, 7, 16, 29};
  for (index_t w : sizes)
    for (index_t h : sizes)
      for (double inf_fraction : {0.0, 0.5, 0.97, 1.0}) {
        gdt_options o;
        o.a_x = static_cast<float>(uniform(engine, 0.05, 3.0));
        o.a_y = static_cast<float>(uniform(engine, 0.05, 3.0));
        o.b_x = static_cast<float>(uniform(engine, -4.0, 4.0));
        o.b_y = static_cast<float>(uniform(engine, -4.0, 4.0));
        check_gdt(random_cost(w, h, inf_fraction, engine), o);
      }
  for (int seed = 0; seed < 3; ++seed) check_gdt(random_cost(48, 40, 0.9, engine), gdt_options{});
  // a = 0: free movement along that axis up to the linear term.
  check_gdt(random_cost(13, 9, 0.3, engine), gdt_options{0.0f, 0.5f, 1.0f, 0.0f});
  check_gdt(random_cost(13, 9, 0.3, engine), gdt_options{2.0f, 0.0f, 0.0f, -1.5f});
  check_gdt(random_cost(13, 9, 0.3, engine), gdt_options{0.0f, 0.0f, 0.0f, 0.0f});
}

TEST_CASE("sign convention of the linear term: d = p - q") {
  // One finite source at q = (5, 2): D(p) = a d^2 + b d with d = p - q exactly.
  image<float> cost = make_image<float>(11, 6, inf);
  cost(2, 5) = 1.0f;
  const gdt_options o{0.5f, 2.0f, 1.0f, -1.0f};
  const gdt_result r = generalized_distance_transform(cost, o);
  for (index_t y = 0; y < 6; ++y)
    for (index_t x = 0; x < 11; ++x) {
      const double dx = static_cast<double>(x - 5), dy = static_cast<double>(y - 2);
      CHECK(r.value(y, x) == doctest::Approx(1.0 + 0.5 * dx * dx + 2.0 * dx + dy * dy - dy));
      CHECK(r.arg_min(y, x) == 2 * 11 + 5);
    }
  // Two equal sources left and right of p: a positive b_x prefers the one to the right.
  image<float> two = make_image<float>(9, 1, inf);
  two(0, 2) = 0.0f;
  two(0, 6) = 0.0f;
  const gdt_result r2 = generalized_distance_transform(two, gdt_options{1.0f, 1.0f, 1.0f, 0.0f});
  CHECK(r2.arg_min(0, 4) == 6);
  CHECK(r2.value(0, 4) == doctest::Approx(4.0 - 2.0));
}

TEST_CASE("1-D generalized DT equals brute force") {
  random_engine engine(9);
  for (index_t n : {1, 2, 5, 33, 200}) {
    for (double inf_fraction : {0.0, 0.6, 1.0}) {
      const image<float> f = random_cost(n, 1, inf_fraction, engine);
      const float a = static_cast<float>(uniform(engine, 0.01, 2.0)),
                  b = static_cast<float>(uniform(engine, -3.0, 3.0));
      image<float> d(1, n);
      image<std::int32_t> arg(1, n);
      generalized_distance_transform_1d(f, view(d), view(arg), a, b);
      for (index_t p = 0; p < n; ++p) {
        double best = std::numeric_limits<double>::infinity();
        for (index_t q = 0; q < n; ++q) {
          const double dq = static_cast<double>(p - q);
          if (std::isfinite(f(0, q)))
            best = std::min(best, static_cast<double>(f(0, q)) + a * dq * dq + b * dq);
        }
        if (std::isinf(best)) {
          CHECK(d(0, p) == inf);
          CHECK(arg(0, p) == -1);
        } else {
          CHECK(d(0, p) == doctest::Approx(best).epsilon(1e-5));
          const double dq = static_cast<double>(p - arg(0, p));
          CHECK(static_cast<double>(f(0, arg(0, p))) + a * dq * dq + b * dq ==
                doctest::Approx(best).epsilon(1e-5));
        }
      }
      image<float> d2(1, n);
      generalized_distance_transform_1d(f, view(d2), a, b);
      CHECK((d2 == d).all());
    }
  }
}

TEST_CASE("GDT of a 0 / +infinity cost image is the exact squared EDT") {
  random_engine engine(17);
  for (const auto& [w, h] :
       {std::pair<index_t, index_t>{1, 1}, {2, 2}, {37, 23}, {64, 64}, {5000, 2}}) {
    image<std::uint8_t> m(h, w);
    for (index_t i = 0; i < m.size(); ++i) m.data()[i] = uniform01(engine) < 0.02 ? 1 : 0;
    m(h - 1, 0) = 1;
    const image<float> cost =
        (m == 0).select(image<float>::Constant(h, w, inf), image<float>::Zero(h, w));
    const gdt_result g = generalized_distance_transform(cost);
    const image<float> e = squared_distance_transform(m);
    CHECK((g.value == e).all());
  }
}

TEST_CASE("GDT metamorphic: transposing the input and swapping the axes transposes the output") {
  random_engine engine(23);
  const image<float> c = random_cost(31, 17, 0.5, engine);
  const gdt_options o{0.7f, 0.3f, 1.9f, -0.8f};
  const gdt_options swapped{o.a_y, o.b_y, o.a_x, o.b_x};
  const image<float> ct = c.transpose();
  const gdt_result r = generalized_distance_transform(c, o);
  const gdt_result rt = generalized_distance_transform(ct, swapped);
  const image<float> back = rt.value.transpose();
  CHECK(((back - r.value).abs() <= 1e-4f * (1.0f + r.value.abs())).all());
  // Flipping x negates d_x: flip the input and negate b_x.
  const image<float> cf = c.rowwise().reverse();
  const gdt_result rf =
      generalized_distance_transform(cf, gdt_options{o.a_x, -o.b_x, o.a_y, o.b_y});
  const image<float> unflipped = rf.value.rowwise().reverse();
  CHECK(((unflipped - r.value).abs() <= 1e-4f * (1.0f + r.value.abs())).all());
}

TEST_CASE("GDT bad input throws naming the parameter") {
  const image<float> c = make_image<float>(6, 4, 1.0f);
  image<float> out(4, 6);
  image<std::int32_t> arg(4, 6);
  const image<float> empty;
  CHECK_THROWS_NAMING(generalized_distance_transform(empty), "cost");
  CHECK_THROWS_NAMING(generalized_distance_transform(empty, view(out)), "cost");
  image<float> wrong(6, 4);
  CHECK_THROWS_NAMING(generalized_distance_transform(c, view(wrong)), "out");
  image<std::int32_t> wrong_arg(4, 5);
  CHECK_THROWS_NAMING(generalized_distance_transform(c, view(out), view(wrong_arg)), "arg_min");
  CHECK_THROWS_NAMING(generalized_distance_transform(c, gdt_options{-1.0f, 0.0f, 1.0f, 0.0f}),
                      "a_x");
  CHECK_THROWS_NAMING(
      generalized_distance_transform(c, gdt_options{1.0f, 0.0f, std::nanf(""), 0.0f}), "a_y");
  CHECK_THROWS_NAMING(generalized_distance_transform(c, gdt_options{inf, 0.0f, 1.0f, 0.0f}), "a_x");
  CHECK_THROWS_NAMING(
      generalized_distance_transform(c, view(out), gdt_options{1.0f, std::nanf(""), 1.0f, 0.0f}),
      "b_x");
  CHECK_THROWS_NAMING(generalized_distance_transform(c, gdt_options{1.0f, 0.0f, 1.0f, inf}), "b_y");
  image<float> minus_inf = c;
  minus_inf(1, 1) = -inf;
  CHECK_THROWS_NAMING(generalized_distance_transform(minus_inf), "cost");
  image<float> row(1, 6), row_out(1, 6), col(3, 1);
  row.setZero();
  CHECK_THROWS_NAMING(generalized_distance_transform_1d(col, view(row_out)), "f");
  CHECK_THROWS_NAMING(generalized_distance_transform_1d(empty, view(row_out)), "f");
  image<float> short_out(1, 5);
  CHECK_THROWS_NAMING(generalized_distance_transform_1d(row, view(short_out)), "out");
  CHECK_THROWS_NAMING(generalized_distance_transform_1d(row, view(row_out), -0.5f, 0.0f), "a");
  CHECK_THROWS_NAMING(generalized_distance_transform_1d(row, view(row_out), 1.0f, std::nanf("")),
                      "b");
  // NaN costs are treated as +infinity, never returned.
  image<float> with_nan = c;
  with_nan(2, 3) = std::nanf("");
  const gdt_result r = generalized_distance_transform(with_nan);
  CHECK(r.value.isFinite().all());
  CHECK(r.arg_min(2, 3) != 2 * 6 + 3);
}
