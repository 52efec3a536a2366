#include <articulate/core/camera.hpp>
#include <articulate/core/random.hpp>

#include "test_support.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

using namespace articulate;

TEST_CASE("project and back-project are inverse") {
  const pinhole_camera cam{594.21, 591.04, 339.31, 242.74, 640, 480};
  random_engine engine(3);
  for (int i = 0; i < 1000; ++i) {
    // One draw per statement (argument order is unspecified): z, y, x, as GCC drew them.
    const double pz = uniform(engine, 0.3, 5);
    const double py = uniform(engine, -1, 1);
    const double px = uniform(engine, -1, 1);
    const point3d p(px, py, pz);
    const point2d uv = cam.project(p);
    const point3d q = cam.back_project(uv.x(), uv.y(), p.z());
    CHECK((p - q).norm() < 1e-12);
    const double u = uniform(engine, 0, 640), v = uniform(engine, 0, 480),
                 z = uniform(engine, 0.5, 4);
    const point2d back = cam.project(cam.back_project(u, v, z));
    CHECK(std::abs(back.x() - u) < 1e-9);
    CHECK(std::abs(back.y() - v) < 1e-9);
  }
}

TEST_CASE("hand-computed projections") {
  const pinhole_camera cam{100, 200, 50, 40, 101, 81};
  const point2d uv = cam.project(point3d(0.5, -0.2, 2.0));
  CHECK(uv.x() == doctest::Approx(75.0));                   // 100 * 0.25 + 50
  CHECK(uv.y() == doctest::Approx(20.0));                   // 200 * -0.1 + 40
  CHECK(cam.project(point3d(0, 0, 1)) == point2d(50, 40));  // the principal point
  CHECK(cam.in_image(point2d(-0.5, -0.5)));
  CHECK_FALSE(cam.in_image(point2d(100.5, 0)));
  CHECK(pinhole_camera::in_front(point3d(0, 0, 0.1)));
  CHECK_FALSE(pinhole_camera::in_front(point3d(0, 0, -0.1)));
}

TEST_CASE("field of view and scaling") {
  const double fov = 47.0 * std::numbers::pi / 180.0;
  const auto cam = pinhole_camera::from_horizontal_fov(176, 144, fov);
  // The left and right image edges (x = -0.5 and 175.5) subtend the field of view.
  const point3d left = cam.back_project(-0.5, cam.cy, 1.0),
                right = cam.back_project(175.5, cam.cy, 1.0);
  CHECK(std::atan(right.x()) - std::atan(left.x()) == doctest::Approx(fov));
  const auto half = pinhole_camera{100, 100, 63.5, 47.5, 128, 96}.scaled(0.5);
  CHECK(half.width == 64);
  CHECK(half.height == 48);
  CHECK(half.fx == doctest::Approx(50));
  CHECK(half.cx == doctest::Approx(31.5));  // the image centre stays the image centre
  CHECK(half.cy == doctest::Approx(23.5));
}

TEST_CASE("a row-sampled camera sees the same rays: row (y - offset) / step") {
  random_engine engine(5);
  const pinhole_camera full{210.5, 198.0, 87.5, 71.25, 176, 144};
  for (const index_t step : {1, 2, 3, 4, 7, 144}) {
    const pinhole_camera c = full.sampled_rows(step);
    const index_t first = sampled_row_offset(step);
    // The kept rows are first, first + step, ... while inside the image.
    CHECK(c.height == (143 - first) / step + 1);
    CHECK(first + (c.height - 1) * step <= 143);
    CHECK(first + c.height * step > 143);
    CHECK(c.width == full.width);
    CHECK(c.fx == full.fx);
    CHECK(c.cx == full.cx);
    for (int i = 0; i < 50; ++i) {
      const double pz = 1.0 + uniform01(engine) * 3.0;  // one draw per statement: z, y, x
      const double py = uniform01(engine) - 0.5;
      const double px = uniform01(engine) - 0.5;
      const point3d p(px, py, pz);
      const point2d a = full.project(p), b = c.project(p);
      CHECK(b.x() == doctest::Approx(a.x()).epsilon(1e-12));
      CHECK(b.y() ==
            doctest::Approx((a.y() - static_cast<double>(first)) / static_cast<double>(step))
                .epsilon(1e-12));
    }
  }
  CHECK(sampled_row_offset(1) == 0);
  CHECK(sampled_row_offset(2) == 0);
  CHECK(sampled_row_offset(3) == 1);
  CHECK_THROWS_NAMING(full.sampled_rows(0), "step");
  CHECK_THROWS_NAMING(full.sampled_rows(145), "step");
  CHECK_THROWS_NAMING(full.sampled_rows(-2), "step");
}

TEST_CASE("bad cameras throw naming the field") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_NAMING((pinhole_camera{0, 1, 0, 0, 10, 10}.validate()), "fx");
  CHECK_THROWS_NAMING((pinhole_camera{1, -1, 0, 0, 10, 10}.validate()), "fy");
  CHECK_THROWS_NAMING((pinhole_camera{1, 1, nan, 0, 10, 10}.validate()), "cx");
  CHECK_THROWS_NAMING((pinhole_camera{1, 1, 0, nan, 10, 10}.validate()), "cy");
  CHECK_THROWS_NAMING((pinhole_camera{1, 1, 0, 0, 0, 10}.validate()), "width");
  CHECK_THROWS_NAMING((pinhole_camera{1, 1, 0, 0, 10, -1}.validate()), "height");
  CHECK_NOTHROW((pinhole_camera{1, 1, 0, 0, 10, 10}.validate()));
  CHECK_THROWS_NAMING(pinhole_camera::from_horizontal_fov(10, 10, 0.0), "fov");
  CHECK_THROWS_NAMING(pinhole_camera::from_horizontal_fov(0, 10, 1.0), "width");
  CHECK_THROWS_NAMING(pinhole_camera::from_horizontal_fov(10, 0, 1.0), "height");
  CHECK_THROWS_NAMING((pinhole_camera{1, 1, 0, 0, 10, 10}.scaled(0)), "factor");
}

TEST_CASE("nearest_index is std::lround, inline") {
  random_engine engine(11);
  std::vector<double> values = {0.0,
                                -0.0,
                                0.5,
                                -0.5,
                                1.5,
                                -1.5,
                                2.5,
                                -2.5,
                                0.49999999999999994,
                                -0.49999999999999994,
                                std::nextafter(0.5, 1.0),
                                std::nextafter(-0.5, -1.0),
                                4503599627370495.5,
                                -4503599627370495.5,
                                9007199254740993.0,
                                1e18,
                                -1e18};
  for (int i = 0; i < 20000; ++i) {
    // The operands of * are unsequenced too: the mantissa draw first, then the exponent.
    const double mantissa = uniform01(engine) - 0.5;
    const double v = mantissa * std::pow(2.0, static_cast<double>(uniform_index(engine, 60)));
    values.push_back(v);
    values.push_back(std::floor(v) + 0.5);  // exact halves
  }
  for (const double v : values) REQUIRE(nearest_index(v) == std::lround(v));
  // Outside the range (and NaN): below every pixel index, so no image holds it.
  for (const double v : {std::numeric_limits<double>::quiet_NaN(),
                         std::numeric_limits<double>::infinity(), -1e300, 1e300})
    CHECK(nearest_index(v) == std::numeric_limits<index_t>::min());
}
