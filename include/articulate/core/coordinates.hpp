#pragma once
// The pixel coordinate convention, stated once for the whole library.
//
//  - x is the column, y is the row; image(x, y) and view(x, y) take them in that order.
//  - Images are stored row-major: rows = height, the pixel (x, y) is at row y,
//    column x, so an Eigen array `a` holds it as a(y, x).
//  - The centre of pixel (x, y) has continuous coordinates (x, y): pixel (0, 0)
//    covers [-0.5, 0.5) x [-0.5, 0.5). Rasterisers sample at pixel centres.
//  - The camera looks down +z; +x is right and +y is down in the image, so camera
//    coordinates are right-handed with y down (as in OpenCV).
//  - Depth is in metres (float); a depth of 0 or NaN means "no measurement".
//  - Angles are in radians.

#include <Eigen/Core>

#include <cmath>
#include <limits>

namespace articulate {

using index_t = Eigen::Index;

using point2i = Eigen::Matrix<index_t, 2, 1>;  ///< integer pixel (x, y)
using point2f = Eigen::Vector2f;               ///< continuous image point (x, y)
using point2d = Eigen::Vector2d;
using point3d = Eigen::Vector3d;  ///< camera coordinates in metres

/// True when a depth sample is a measurement: finite and positive.
/// Every algorithm treats 0 and NaN (and negative values) as "no return".
template <class Real>
constexpr bool has_depth(Real depth) noexcept {
  return std::isfinite(depth) && depth > Real(0);
}

/// The first row a row sample of spacing `step` keeps: the middle of the first `step`
/// rows, so each kept row stands for the rows around it (image_view::sampled_rows,
/// pinhole_camera::sampled_rows).
[[nodiscard]] constexpr index_t sampled_row_offset(index_t step) noexcept { return (step - 1) / 2; }
/// How many of `height` rows that sample keeps (1 <= step <= height).
[[nodiscard]] constexpr index_t sampled_row_count(index_t height, index_t step) noexcept {
  return (height - 1 - sampled_row_offset(step)) / step + 1;
}

/// The pixel index nearest to the coordinate v (halves away from zero): std::lround(v),
/// computed inline (lround is a library call, and the detectors round every sample of
/// their templates). A NaN or |v| >= 2^62 gives the lowest index_t, which no image holds
/// (what lround returns for them on x86-64).
[[nodiscard]] constexpr index_t nearest_index(double v) noexcept {
  if (!(v < 0x1p62 && v > -0x1p62)) return std::numeric_limits<index_t>::min();
  const auto t = static_cast<index_t>(v);          // towards zero, exact
  const double rest = v - static_cast<double>(t);  // exact, in (-1, 1)
  return t + (rest >= 0.5 ? 1 : 0) - (rest <= -0.5 ? 1 : 0);
}

}  // namespace articulate
