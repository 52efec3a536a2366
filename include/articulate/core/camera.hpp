#pragma once
// Pinhole camera: projection of camera-frame points and back-projection of depth pixels.
// Camera frame: +z forward, +x right, +y down (coordinates.hpp). Depth is the z
// coordinate in metres (not the ray length), as depth sensors report it.

#include <articulate/core/coordinates.hpp>
#include <articulate/core/error.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>

namespace articulate {

struct pinhole_camera {
  /// The longest side scaled() will make, 2^20 pixels: a million pixels a side leaves
  /// every pixel count (side^2 < 2^40) and offset far inside index_t.
  static constexpr index_t max_side = index_t{1} << 20;

  double fx = 0;       ///< focal length in pixels along x
  double fy = 0;       ///< focal length in pixels along y
  double cx = 0;       ///< principal point, x (pixels)
  double cy = 0;       ///< principal point, y (pixels)
  index_t width = 0;   ///< image width in pixels
  index_t height = 0;  ///< image height in pixels

  /// Throws articulate::invalid_argument naming the first bad field.
  void validate(std::string_view where = "articulate::pinhole_camera") const {
    require(std::isfinite(fx) && fx > 0, where, "fx", "must be finite and > 0", fx);
    require(std::isfinite(fy) && fy > 0, where, "fy", "must be finite and > 0", fy);
    require(std::isfinite(cx), where, "cx", "must be finite", cx);
    require(std::isfinite(cy), where, "cy", "must be finite", cy);
    require(width > 0, where, "width", "must be > 0", width);
    require(height > 0, where, "height", "must be > 0", height);
  }

  /// Image point (x, y) of a camera-frame point with p.z() > 0. Unchecked: a point
  /// behind the camera gives a meaningless result; test in_front() first.
  [[nodiscard]] point2d project(const point3d& p) const noexcept {
    return point2d(fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy);
  }

  /// True when p is in front of the camera (z > 0).
  [[nodiscard]] static bool in_front(const point3d& p) noexcept { return p.z() > 0; }

  /// The camera-frame point seen at image point (x, y) with depth z (metres).
  [[nodiscard]] point3d back_project(double x, double y, double z) const noexcept {
    return point3d((x - cx) * z / fx, (y - cy) * z / fy, z);
  }

  /// True when the continuous point (x, y) falls on a pixel of the image.
  [[nodiscard]] bool in_image(const point2d& p) const noexcept {
    return p.x() >= -0.5 && p.y() >= -0.5 && p.x() < static_cast<double>(width) - 0.5 &&
           p.y() < static_cast<double>(height) - 0.5;
  }

  /// The same camera for an image resized by `factor` (0.5 = half resolution), keeping
  /// the pixel-centre convention of coordinates.hpp. Throws articulate::invalid_argument
  /// naming `factor` unless it is finite, > 0 and keeps both sides at most max_side
  /// pixels (larger sides would overflow the pixel counts built from them).
  [[nodiscard]] pinhole_camera scaled(double factor) const {
    constexpr std::string_view where = "articulate::pinhole_camera::scaled";
    require(std::isfinite(factor) && factor > 0, where, "factor", "must be finite and > 0", factor);
    const double longest = static_cast<double>(std::max(width, height)) * factor;
    require(longest <= static_cast<double>(max_side), where, "factor",
            "must keep the scaled sides at most 2^20 pixels", factor);
    pinhole_camera c;
    c.fx = fx * factor;
    c.fy = fy * factor;
    c.cx = (cx + 0.5) * factor - 0.5;
    c.cy = (cy + 0.5) * factor - 0.5;
    c.width = static_cast<index_t>(std::lround(static_cast<double>(width) * factor));
    c.height = static_cast<index_t>(std::lround(static_cast<double>(height) * factor));
    return c;
  }

  /// The camera of a row-sampled image of this one (image_view::sampled_rows: every
  /// `step`-th row from row sampled_row_offset(step)): the same rays, so a point
  /// projects to column x and to row (y - offset) / step. Throws naming `step` unless
  /// 1 <= step <= height.
  [[nodiscard]] pinhole_camera sampled_rows(index_t step) const {
    require(step >= 1 && step <= std::max<index_t>(1, height),
            "articulate::pinhole_camera::sampled_rows", "step", "must be in [1, height]", step);
    pinhole_camera c = *this;
    if (step == 1) return c;
    const auto s = static_cast<double>(step);
    c.fy = fy / s;
    c.cy = (cy - static_cast<double>(sampled_row_offset(step))) / s;
    c.height = sampled_row_count(height, step);
    return c;
  }

  /// A camera with the given horizontal field of view (radians), square pixels and the
  /// principal point at the image centre.
  [[nodiscard]] static pinhole_camera from_horizontal_fov(index_t width, index_t height,
                                                          double fov) {
    constexpr std::string_view where = "articulate::pinhole_camera::from_horizontal_fov";
    require(std::isfinite(fov) && fov > 0 && fov < 3.14159, where, "fov",
            "must be in (0, pi) radians", fov);
    require(width > 0, where, "width", "must be > 0", width);
    require(height > 0, where, "height", "must be > 0", height);
    const double f = 0.5 * static_cast<double>(width) / std::tan(0.5 * fov);
    return pinhole_camera{
        f,     f,     0.5 * static_cast<double>(width - 1), 0.5 * static_cast<double>(height - 1),
        width, height};
  }

  friend bool operator==(const pinhole_camera&, const pinhole_camera&) = default;
};

}  // namespace articulate
