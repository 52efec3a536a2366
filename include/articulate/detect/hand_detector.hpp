#pragma once
// Hand candidates in a depth image (sec. 7.3.3.2):
//  - the end points of the foreground's skeleton, which finds arms held out in profile
//    (ref. [17] of the thesis);
//  - points close to the camera, at least `min_separation` pixels apart, which finds an
//    arm pointing at the camera while the user faces it.
// An optional exclusion mask (e.g. the torso pixels of torso_mask()) removes pixels
// before either search.

#include <articulate/core/coordinates.hpp>
#include <articulate/core/error.hpp>
#include <articulate/detect/depth_features.hpp>
#include <articulate/imgproc/thinning.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <utility>
#include <vector>

namespace articulate {

struct hand_detector_options {
  double min_separation = 20.0;       ///< pixels between candidates (at 176 wide)
  std::size_t max_closest = 4;        ///< "close to the camera" candidates kept
  /// A close candidate must be this much nearer (metres) than the median foreground
  /// depth: the hand held out in front of the body.
  double min_advance = 0.12;
  std::size_t max_candidates = 8;

  void validate(std::string_view where = "articulate::detect_hands") const {
    require(std::isfinite(min_separation) && min_separation > 0, where, "min_separation",
            "must be finite and > 0", min_separation);
    require(std::isfinite(min_advance) && min_advance >= 0, where, "min_advance", "must be finite and >= 0",
            min_advance);
    require(max_candidates >= 1, where, "max_candidates", "must be >= 1", max_candidates);
  }
};

enum class hand_source : unsigned char { skeleton_end, closest_point };

struct hand_candidate {
  point2d pixel;      ///< image position of the hand tip
  double depth = 0;   ///< metres
  hand_source source = hand_source::skeleton_end;
  [[nodiscard]] point3d position(const pinhole_camera& c) const {
    return c.back_project(pixel.x(), pixel.y(), depth);
  }
};

/// Hand candidates: skeleton end points first, then close points, none closer than
/// min_separation to an earlier one. `exclude` (optional, the frame's size, non-zero =
/// removed) masks pixels out, e.g. the torso.
[[nodiscard]] inline std::vector<hand_candidate> detect_hands(const depth_features& f,
                                                              const hand_detector_options& options = {},
                                                              const image<std::uint8_t>* exclude = nullptr) {
  constexpr std::string_view where = "articulate::detect_hands";
  options.validate(where);
  const index_t w = f.depth.cols(), h = f.depth.rows();
  if (exclude)
    require(exclude->cols() == w && exclude->rows() == h, where, "exclude", "must have the frame's size",
            std::to_string(exclude->cols()) + "x" + std::to_string(exclude->rows()));
  image<std::uint8_t> mask = f.foreground;
  if (exclude) mask = (exclude->cast<int>() != 0).select(std::uint8_t{0}, mask);
  std::vector<hand_candidate> out;
  const double separation = options.min_separation * static_cast<double>(w) / 176.0;
  auto far_from_kept = [&](const point2d& p) {
    for (const auto& c : out)
      if ((c.pixel - p).norm() < separation) return false;
    return true;
  };
  const image<std::uint8_t> skeleton = thin(mask);
  for (const point2i& e : skeleton_end_points(skeleton)) {
    if (out.size() >= options.max_candidates) break;
    // The body is cut by the bottom of the image: an end point there is the torso.
    if (e.y() >= h - 2) continue;
    const point2d p(static_cast<double>(e.x()), static_cast<double>(e.y()));
    if (far_from_kept(p)) out.push_back({p, f.depth(e.y(), e.x()), hand_source::skeleton_end});
  }
  std::vector<std::pair<float, index_t>> depths;
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x)
      if (mask(y, x) != 0) depths.emplace_back(f.depth(y, x), y * w + x);
  if (depths.empty()) return out;
  // The median (the middle of the (depth, index) order), then in that order only the
  // pixels at least min_advance closer than it: the points a full sort would visit.
  const auto middle = depths.begin() + static_cast<std::ptrdiff_t>(depths.size() / 2);
  std::nth_element(depths.begin(), middle, depths.end());
  const double median = middle->first;
  const auto close_end = std::partition(depths.begin(), depths.end(), [&](const std::pair<float, index_t>& e) {
    return !(e.first > median - options.min_advance);
  });
  std::sort(depths.begin(), close_end);
  std::size_t closest = 0;
  for (auto it = depths.begin(); it != close_end; ++it) {
    const auto [d, i] = *it;
    if (closest >= options.max_closest || out.size() >= options.max_candidates) break;
    const point2d p(static_cast<double>(i % w), static_cast<double>(i / w));
    if (far_from_kept(p)) {
      out.push_back({p, d, hand_source::closest_point});
      ++closest;
    }
  }
  return out;
}

}  // namespace articulate
