// Fuzz harness: the range tracker (estimators/range_tracker.hpp) on random small frames.
// The first bytes choose the frame size (8-40 x 6-32) and the focal length, the rest are
// depth samples in millimetres; two frames are tracked (an initialisation, then tracking).
// Any frame must give a result (a pose or no pose), never a crash or a non-finite pose.
#include <articulate/estimators/range_tracker.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>

using namespace articulate;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 4) return 0;
  const index_t width = 8 + data[0] % 33, height = 6 + data[1] % 27;
  const double focal = 4.0 + static_cast<double>(data[2]);
  const pinhole_camera camera{
      focal, focal, 0.5 * static_cast<double>(width - 1), 0.5 * static_cast<double>(height - 1),
      width, height};
  image<std::uint16_t> frame = image<std::uint16_t>::Zero(height, width);
  std::size_t at = 3;
  for (index_t i = 0; i < frame.size() && at + 1 < size; ++i, at += 2)
    frame.data()[i] = static_cast<std::uint16_t>((data[at] << 8) | data[at + 1]);
  range_tracker_options options;
  options.iteration_scale = 0.02;
  options.initial_iteration_scale = 1.0;
  options.seed = data[3];
  try {
    range_tracker<> tracker(camera, options);
    for (int f = 0; f < 2; ++f) {
      const range_frame_result r = tracker.track(image_view<const std::uint16_t>(frame));
      if (r.status == range_status::tracking)
        for (const auto& j : r.joints())
          if (!j.allFinite()) __builtin_trap();
    }
  } catch (const std::invalid_argument&) {
    // A documented rejection of the camera (e.g. too small for the body model) is fine.
  }
  return 0;
}
