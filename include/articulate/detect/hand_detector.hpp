#pragma once
// Hand candidates in a depth image (sec. 7.3.3.2):
//  - the end points of the foreground's skeleton, which finds arms held out in profile
//    (ref. [17] of the thesis), taken longest branch first;
//  - points close to the camera, at least `min_separation` pixels apart, which finds an
//    arm pointing at the camera while the user faces it.
// An optional exclusion mask (e.g. the torso pixels of torso_mask()) removes pixels
// before either search; the skeleton is taken after the mask's small holes (sensor
// dropouts) are filled.

#include <articulate/core/coordinates.hpp>
#include <articulate/core/error.hpp>
#include <articulate/detect/depth_features.hpp>
#include <articulate/imgproc/fill_holes.hpp>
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
  /// Least distance between two candidates of one hand: pixels at 176 wide (scaled with
  /// the image width), default 20 (sec. 7.3.3.2: "at least 20 pixels apart"), range
  /// (0, inf).
  double min_separation = 20.0;
  /// Slots of max_candidates reserved for "close to the camera" candidates when the frame
  /// has them: count, default 4, range [0, inf) (more than max_candidates acts as
  /// max_candidates). Keeps a pointing hand from being crowded out by skeleton ends.
  std::size_t max_closest = 4;
  /// A close candidate must be this much nearer than the median foreground depth: the
  /// hand held out in front of the body. Metres, default 0.12, range [0, inf).
  double min_advance = 0.12;
  /// Candidates returned at most: count, default 8, range [1, inf); bounds the proposals
  /// the tracker's hand moves choose from.
  std::size_t max_candidates = 8;
  /// Holes of the foreground up to this many pixels are filled before thinning: pixels
  /// at 176 wide (scaled with the image's area), default 9, range [0, inf); 0 fills
  /// nothing. A sensor's dropouts would otherwise ring the
  /// skeleton, and an arm with a missing pixel at its hand would end in a loop, not an end
  /// point (imgproc/fill_holes.hpp).
  double max_hole_area = 9.0;
  /// A close point and a skeleton end within min_separation of each other are one hand
  /// only if their depths differ by less than this (metres). A hand pointing at the
  /// camera lies a few pixels from its own arm's end in the image but half a metre
  /// nearer: it is a hand of its own. Default 0.15, range [0, inf).
  double same_hand_depth = 0.15;

  void validate(std::string_view where = "articulate::detect_hands") const {
    require(std::isfinite(min_separation) && min_separation > 0, where, "min_separation",
            "must be finite and > 0", min_separation);
    require(std::isfinite(min_advance) && min_advance >= 0, where, "min_advance",
            "must be finite and >= 0", min_advance);
    require(max_candidates >= 1, where, "max_candidates", "must be >= 1", max_candidates);
    require(std::isfinite(max_hole_area) && max_hole_area >= 0, where, "max_hole_area",
            "must be finite and >= 0", max_hole_area);
    require(std::isfinite(same_hand_depth) && same_hand_depth >= 0, where, "same_hand_depth",
            "must be finite and >= 0", same_hand_depth);
  }
};

enum class hand_source : unsigned char { skeleton_end, closest_point };

struct hand_candidate {
  point2d pixel;     ///< image position of the hand tip
  double depth = 0;  ///< metres
  hand_source source = hand_source::skeleton_end;
  [[nodiscard]] point3d position(const pinhole_camera& c) const {
    return c.back_project(pixel.x(), pixel.y(), depth);
  }
};

/// Hand candidates: skeleton end points, longest branch first, then close points; none
/// closer than min_separation to an earlier one of its source, nor to an earlier one of
/// the other source at a depth within same_hand_depth. Up to max_closest slots of the
/// max_candidates are kept for close points when the frame has them, so a pointing hand
/// is not crowded out by end points. `exclude` (optional, the frame's size, non-zero =
/// removed) is applied before either search.
[[nodiscard]] inline std::vector<hand_candidate> detect_hands(
    const depth_features& f, const hand_detector_options& options = {},
    const image<std::uint8_t>* exclude = nullptr) {
  constexpr std::string_view where = "articulate::detect_hands";
  options.validate(where);
  const index_t w = f.depth.cols(), h = f.depth.rows();
  if (exclude)
    require(exclude->cols() == w && exclude->rows() == h, where, "exclude",
            "must have the frame's size",
            std::to_string(exclude->cols()) + "x" + std::to_string(exclude->rows()));
  image<std::uint8_t> mask = f.foreground;
  if (exclude) mask = (exclude->cast<int>() != 0).select(std::uint8_t{0}, mask);
  const double separation = options.min_separation * static_cast<double>(w) / 176.0;
  // Candidates of one source are one hand within min_separation (sec. 7.3.3.2); a close
  // point and an end also need depths within same_hand_depth.
  const auto same_hand = [&](const hand_candidate& a, const hand_candidate& b) {
    if (!((a.pixel - b.pixel).norm() < separation)) return false;
    return a.source == b.source || std::abs(a.depth - b.depth) < options.same_hand_depth;
  };
  const auto distinct = [&](const std::vector<hand_candidate>& kept, const hand_candidate& c) {
    return std::none_of(kept.begin(), kept.end(),
                        [&](const hand_candidate& k) { return same_hand(k, c); });
  };

  // Close points: in (depth, index) order, those at least min_advance closer than the
  // median foreground depth (the points a full sort would visit).
  std::vector<hand_candidate> close;
  std::vector<std::pair<float, index_t>> depths;
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x)
      if (mask(y, x) != 0) depths.emplace_back(f.depth(y, x), y * w + x);
  if (!depths.empty()) {
    const auto middle = depths.begin() + static_cast<std::ptrdiff_t>(depths.size() / 2);
    std::nth_element(depths.begin(), middle, depths.end());
    const double median = middle->first;
    const auto close_end =
        std::partition(depths.begin(), depths.end(), [&](const std::pair<float, index_t>& e) {
          return !(e.first > median - options.min_advance);
        });
    std::sort(depths.begin(), close_end);
    const std::size_t max_close = std::min(options.max_closest, options.max_candidates);
    for (auto it = depths.begin(); it != close_end && close.size() < max_close; ++it) {
      const hand_candidate c{
          point2d(static_cast<double>(it->second % w), static_cast<double>(it->second / w)),
          it->first, hand_source::closest_point};
      if (distinct(close, c)) close.push_back(c);
    }
  }

  // Skeleton end points, longest branch first (raster order among equals), in the slots
  // the close points leave.
  std::vector<hand_candidate> out;
  const double area_scale = (static_cast<double>(w) / 176.0) * (static_cast<double>(w) / 176.0);
  (void)fill_small_holes(view(mask),
                         static_cast<index_t>(std::floor(options.max_hole_area * area_scale)));
  const image<std::uint8_t> skeleton = thin(mask);
  std::vector<point2i> ends;
  for (const point2i& e : skeleton_end_points(skeleton))
    if (e.y() < h - 2)
      ends.push_back(e);  // the body is cut by the bottom of the image: that end is the torso
  const std::vector<index_t> length = skeleton_branch_lengths(skeleton, ends);
  // An end may lie on a filled hole: its depth is then the first measurement around it
  // (foreground pixels are measured ones).
  const auto measured_near = [&](const point2i& e) {
    for (index_t r = 0; r <= 2; ++r)
      for (index_t y = e.y() - r; y <= e.y() + r; ++y)
        for (index_t x = e.x() - r; x <= e.x() + r; ++x)
          if (f.is_foreground(x, y)) return static_cast<double>(f.depth(y, x));
    return 0.0;  // none near: the forearm detectors skip a hand without depth
  };
  std::vector<std::size_t> order(ends.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return length[a] > length[b]; });
  // A close point that is a kept end's hand gives its slot back to the ends.
  std::size_t next = 0;
  const auto add_ends = [&](std::size_t slots) {
    for (; next < order.size() && out.size() < slots; ++next) {
      const point2i& e = ends[order[next]];
      const hand_candidate c{point2d(static_cast<double>(e.x()), static_cast<double>(e.y())),
                             measured_near(e), hand_source::skeleton_end};
      if (distinct(out, c)) out.push_back(c);
    }
  };
  add_ends(options.max_candidates - close.size());
  for (const hand_candidate& c : close)
    if (distinct(out, c)) out.push_back(c);
  add_ends(options.max_candidates);
  return out;
}

}  // namespace articulate
