#pragma once
// Kinect v1 raw depth (FREENECT_DEPTH_11BIT: 11-bit disparity values, 2047 = no return) to
// and from millimetres, with the model documented by the OpenKinect project ("Imaging
// Information", S. Magnenat's fit):
//
//   depth [m] = 0.1236 * tan(raw / 2842.5 + 1.1863)
//
// It holds for raw values whose tan argument stays under pi/2 (raw <= 1083, about 35 m;
// real Kinects return about 0.4-8 m); larger values, 2047 included, mean "no return" (0 mm).
// The inverse rounds to the nearest raw value, so a millimetre value survives the round
// trip to within half a raw step: about 0.3 mm at 0.5 m, 7 mm at 2.2 m, 20 mm at 4 m (the
// sensor's own quantisation). Millimetre values under the model's 305 mm minimum (raw 0)
// become "no return", as on the sensor.

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>

namespace articulate::sensor {

inline constexpr std::uint16_t kinect_no_return = 2047;  ///< FREENECT_DEPTH_11BIT's "no data"

/// Millimetres of one raw 11-bit value by the model above (0 = no return).
inline std::uint16_t kinect_raw_to_mm(std::uint16_t raw) {
  if (raw >= kinect_no_return) return 0;
  const double angle = static_cast<double>(raw) / 2842.5 + 1.1863;
  if (angle >= std::numbers::pi / 2) return 0;
  const double mm = 1000.0 * 0.1236 * std::tan(angle);
  return mm >= 0 && mm <= 65535 ? static_cast<std::uint16_t>(std::lround(mm)) : 0;
}

/// The nearest raw 11-bit value for millimetres `mm` (0 = no return -> 2047).
inline std::uint16_t kinect_mm_to_raw(std::uint16_t mm) {
  if (mm == 0) return kinect_no_return;
  const double raw = 2842.5 * (std::atan(static_cast<double>(mm) / (1000.0 * 0.1236)) - 1.1863);
  if (raw < -0.5) return kinect_no_return;  // nearer than the model reaches
  const long r = std::lround(raw);
  return r >= 0 && r < kinect_no_return && kinect_raw_to_mm(static_cast<std::uint16_t>(r)) > 0
             ? static_cast<std::uint16_t>(r)
             : kinect_no_return;
}

/// kinect_raw_to_mm as a table over all 2048 raw values, built once: the per-frame
/// conversion is one lookup per pixel.
class kinect_depth_table {
 public:
  kinect_depth_table() {
    for (std::size_t r = 0; r < mm_.size(); ++r)
      mm_[r] = kinect_raw_to_mm(static_cast<std::uint16_t>(r));
  }
  /// Millimetres of a raw value; bits above the 11 are ignored.
  [[nodiscard]] std::uint16_t operator()(std::uint16_t raw) const noexcept {
    return mm_[raw & 0x7ffu];
  }

 private:
  std::array<std::uint16_t, 2048> mm_{};
};

}  // namespace articulate::sensor
