#pragma once
// The per-frame measurements the bottom-up detectors of sec. 7.3.3 share, computed
// once per depth frame: the foreground mask (a measurement nearer than D_max, sec.
// 7.3.1), Canny edges of the depth image and their Euclidean distance transform
// (D_dist of eq. 7.12), and the depth itself with holes marked.

#include <articulate/core/camera.hpp>
#include <articulate/core/error.hpp>
#include <articulate/core/image.hpp>
#include <articulate/distance/euclidean_distance_transform.hpp>
#include <articulate/imgproc/canny.hpp>

#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

namespace articulate {

struct depth_features_options {
  /// Foreground: a measured depth nearer than this, D_max of eq. 7.5. Metres, default
  /// 2.6, range (0, inf). The thesis gives no value; it must lie behind the subject and
  /// before the wall.
  double max_depth = 2.6;
  /// Canny on depth in metres (imgproc/canny.hpp; thresholds in Sobel units of the
  /// depth in metres, sigma in pixels). Default low 0.25, high 0.6, sigma 1 (ranges:
  /// canny_options). A 10 cm step gives a
  /// gradient of about 0.3 after sigma = 1 smoothing; body outlines are steps of a
  /// metre or more, arms in front of the torso steps of 0.15-0.4 m.
  canny_options canny{.low_threshold = 0.25, .high_threshold = 0.6, .sigma = 1.0};

  void validate(std::string_view where) const {
    require(std::isfinite(max_depth) && max_depth > 0, where, "max_depth", "must be finite and > 0",
            max_depth);
  }
};

/// What the detectors read. All images have the camera's size.
struct depth_features {
  pinhole_camera camera;
  image<float> depth;              ///< metres; 0 where there is no measurement
  image<std::uint8_t> foreground;  ///< 255 where 0 < depth < max_depth
  image<std::uint8_t> edges;       ///< Canny edges of the depth image (255)
  image<float> edge_distance;      ///< Euclidean distance to the nearest edge (pixels)
  index_t foreground_pixels = 0;
  double max_depth = 0;

  [[nodiscard]] bool is_foreground(index_t x, index_t y) const noexcept {
    return x >= 0 && y >= 0 && x < depth.cols() && y < depth.rows() && foreground(y, x) != 0;
  }
};

/// Computes the detectors' measurements of one depth frame (metres; 0 or NaN = no
/// measurement). Throws naming `depth` when its size is not the camera's.
template <image_like Depth>
[[nodiscard]] depth_features compute_depth_features(const Depth& depth_input,
                                                    const pinhole_camera& camera,
                                                    const depth_features_options& options = {}) {
  constexpr std::string_view where = "articulate::compute_depth_features";
  camera.validate(where);
  options.validate(where);
  const auto in = as_const_view(depth_input);
  require(in.width() == camera.width && in.height() == camera.height, where, "depth",
          "must have the camera's size " + std::to_string(camera.width) + "x" +
              std::to_string(camera.height),
          std::to_string(in.width()) + "x" + std::to_string(in.height()));
  depth_features f;
  f.camera = camera;
  f.max_depth = options.max_depth;
  f.depth.resize(in.height(), in.width());
  f.foreground.resize(in.height(), in.width());
  for (index_t y = 0; y < in.height(); ++y)
    for (index_t x = 0; x < in.width(); ++x) {
      const double d = static_cast<double>(in(x, y));
      const bool valid = has_depth(d);
      f.depth(y, x) = valid ? static_cast<float>(d) : 0.0f;
      const bool fg = valid && d < options.max_depth;
      f.foreground(y, x) = fg ? 255 : 0;
      f.foreground_pixels += fg ? 1 : 0;
    }
  // Beyond D_max is background to every detector: clamp it so clutter behind the
  // subject does not produce edges of its own.
  image<float> clamped = f.depth;
  const float far = static_cast<float>(options.max_depth);
  for (index_t i = 0; i < clamped.size(); ++i)
    if (!(clamped.data()[i] > 0.0f) || clamped.data()[i] > far) clamped.data()[i] = far;
  f.edges = canny(clamped, options.canny);
  f.edge_distance.resize(in.height(), in.width());
  distance_transform(f.edges, view(f.edge_distance), euclidean_output{});
  return f;
}

}  // namespace articulate
