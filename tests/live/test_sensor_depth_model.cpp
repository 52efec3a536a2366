// The Kinect v1 11-bit depth model of examples/common/sensor_depth_model.hpp, which
// track_kinect and fakenect_convert share, against the formula and brute force.
#include "common/sensor_depth_model.hpp"

#include "test_support.hpp"

#include <cmath>
#include <cstdint>
#include <cstdlib>

using namespace articulate::sensor;

namespace {

// The documented model, evaluated independently: millimetres as a real number.
double model_mm(int raw) { return 123.6 * std::tan(raw / 2842.5 + 1.1863); }

}  // namespace

TEST_CASE("kinect_raw_to_mm follows the OpenKinect model and marks no return") {
  CHECK(kinect_raw_to_mm(0) == std::lround(model_mm(0)));  // the nearest the model reaches
  CHECK(kinect_raw_to_mm(0) == 305);
  CHECK(kinect_raw_to_mm(600) == std::lround(model_mm(600)));
  CHECK(kinect_raw_to_mm(1000) == std::lround(model_mm(1000)));
  CHECK(kinect_raw_to_mm(kinect_no_return) == 0);
  CHECK(kinect_raw_to_mm(2046) == 0);  // past the tan's pole: no finite depth
  CHECK(kinect_raw_to_mm(0xffff) == 0);
  // Increasing over the raw values that have a depth, then 0 for the rest.
  int last_valid = -1;
  for (int r = 0; r < 2048; ++r) {
    const std::uint16_t mm = kinect_raw_to_mm(static_cast<std::uint16_t>(r));
    if (mm == 0) continue;
    if (last_valid >= 0) CHECK(mm >= kinect_raw_to_mm(static_cast<std::uint16_t>(last_valid)));
    CHECK(last_valid == r - 1);  // the valid raw values are one run from 0
    last_valid = r;
  }
  CHECK(last_valid > 1000);
  CHECK(last_valid < 1100);
}

TEST_CASE("kinect_mm_to_raw is the nearest raw value (brute force) and 0 is no return") {
  CHECK(kinect_mm_to_raw(0) == kinect_no_return);
  CHECK(kinect_mm_to_raw(100) == kinect_no_return);  // nearer than the sensor model reaches
  for (int mm = 310; mm <= 12000; mm += 7) {
    const std::uint16_t raw = kinect_mm_to_raw(static_cast<std::uint16_t>(mm));
    REQUIRE(raw < kinect_no_return);
    double best = 1e300;
    for (int r = 0; r < 2047; ++r) {
      const std::uint16_t back = kinect_raw_to_mm(static_cast<std::uint16_t>(r));
      if (back > 0) best = std::min(best, std::abs(model_mm(r) - mm));
    }
    // Nearest in raw disparity is nearest in depth up to the curvature within one step.
    const double step = model_mm(raw + 1) - model_mm(raw);
    CHECK(std::abs(model_mm(raw) - mm) <= best + 0.5 * step + 1e-9);
    // The round trip stays within half a step (plus the millimetre rounding).
    const double back = kinect_raw_to_mm(raw);
    CHECK(std::abs(back - mm) <=
          0.5 * (model_mm(raw + 1) - model_mm(raw - 1 < 0 ? 0 : raw - 1)) + 1);
  }
  // At 2.2 m a raw step is about 14 mm: the round trip is within 8 mm.
  const std::uint16_t at = kinect_raw_to_mm(kinect_mm_to_raw(2200));
  CHECK(std::abs(static_cast<int>(at) - 2200) <= 8);
}

TEST_CASE("kinect_depth_table equals kinect_raw_to_mm and ignores bits above the 11") {
  const kinect_depth_table table;
  for (int r = 0; r < 2048; ++r) {
    const auto raw = static_cast<std::uint16_t>(r);
    CHECK(table(raw) == kinect_raw_to_mm(raw));
    CHECK(table(static_cast<std::uint16_t>(raw | 0xf800u)) == kinect_raw_to_mm(raw));
  }
}
