#pragma once
// 16-bit millimetre depth buffers (as Kinect / RealSense and the sequences' 16-bit depth
// frames deliver them) into the float-metre frames the library uses.
// 0 mm stays 0 (no measurement). The input is read through a view: wrap the sensor's
// buffer with image_view<const std::uint16_t>(data, width, height, stride), no copy.

#include <articulate/core/error.hpp>
#include <articulate/core/image.hpp>

#include <cstdint>

namespace articulate {

/// out(x, y) = mm(x, y) / 1000 (metres); out must have mm's size. Allocates nothing.
inline void depth_from_millimetres(image_view<const std::uint16_t> mm, image_view<float> out) {
  constexpr std::string_view where = "articulate::depth_from_millimetres";
  require_same_size(mm, image_view<const float>(out), where, "out");
  for (index_t y = 0; y < mm.height(); ++y) {
    const std::uint16_t* in = mm.row(y);
    float* o = out.row(y);
    for (index_t x = 0; x < mm.width(); ++x) o[x] = static_cast<float>(in[x]) * 0.001f;
  }
}

/// The same into a new image.
[[nodiscard]] inline image<float> depth_from_millimetres(image_view<const std::uint16_t> mm) {
  image<float> out(mm.height(), mm.width());
  depth_from_millimetres(mm, view(out));
  return out;
}

}  // namespace articulate
