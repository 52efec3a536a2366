#pragma once
// Stereo input processing of the stereo arm tracker (thesis sec. 6.3.1, Fig. 6.4):
//  1. depth from disparity, z = f b / d (a rectified pair, the left camera the reference);
//  2. the head's 3-D position from the depth map under the head found in the image;
//  3. the head/torso box: a 3-D box about the head centre whose size is proportional to
//     the head's, every point inside it taken as head or torso and removed. The points
//     that remain are the non-torso points I_nt the arm model is scored on.
// The non-torso points are kept in a grid of buckets one search radius wide, so the
// objective's question "which points lie within r pixels and t metres of this fixture"
// reads at most 3 x 3 buckets, and each point is claimed at most once per evaluation
// (sec. 6.3.2: "points are removed as they are assigned").

#include <articulate/core/camera.hpp>
#include <articulate/core/coordinates.hpp>
#include <articulate/core/error.hpp>
#include <articulate/core/image.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace articulate {

/// Depth in metres from a disparity map in pixels: z = fx * baseline / d; 0 (a hole)
/// where d is not finite and > 0. baseline in metres, finite and > 0 (else throws naming
/// "baseline"); the disparity must have the camera's size (else throws naming
/// "disparity").
template <image_like Disparity>
[[nodiscard]] image<float> depth_from_disparity(const Disparity& disparity_px,
                                                const pinhole_camera& camera, double baseline) {
  constexpr std::string_view where = "articulate::depth_from_disparity";
  camera.validate(where);
  require_positive(baseline, where, "baseline");
  const auto in = as_const_view(disparity_px);
  require(in.width() == camera.width && in.height() == camera.height, where, "disparity",
          "must have the camera's size " + std::to_string(camera.width) + "x" +
              std::to_string(camera.height),
          std::to_string(in.width()) + "x" + std::to_string(in.height()));
  image<float> z(in.height(), in.width());
  const double fb = camera.fx * baseline;
  for (index_t y = 0; y < in.height(); ++y)
    for (index_t x = 0; x < in.width(); ++x) {
      const double d = static_cast<double>(in(x, y));
      z(y, x) = std::isfinite(d) && d > 0 ? static_cast<float>(fb / d) : 0.0f;
    }
  return z;
}

/// A head found in the image: where, how large.
struct head_observation {
  point2d centre{0, 0};  ///< pixels, the head's centre in the image
  double radius_px = 0;  ///< half the head's width in the image, pixels, > 0
};

/// The head anchored in 3-D (sec. 6.3.1: "the location of the head in the world can then
/// be computed from the depth map").
struct head_anchor {
  head_observation image;
  double surface_depth = 0;  ///< median depth of the head's visible surface, metres
  point3d centre{0, 0, 0};   ///< the head's axis, camera coordinates, metres
  double width = 0;          ///< the head's width, metres (2 radius_px z / fx)
  /// The chest's turn about the vertical axis, radians (measure_torso_yaw): 0 when the
  /// chest faces the camera, positive when its +x side (the subject's left) is farther.
  /// The arm model's shoulders follow it (stereo_arm_joints).
  double torso_yaw = 0;
};

struct head_anchor_options {
  /// The disc sampled for the head's depth: this fraction of the head's image radius;
  /// default 0.6 (the face and forehead, not the hair's edge), range (0, 1].
  double sample_fraction = 0.6;
  /// The head's axis behind its visible surface: metres, default 0.10 (half a head's
  /// depth), range [0, 1].
  double axis_offset = 0.10;
  /// Least valid depth samples in the disc: default 5, range >= 1. Fewer gives no anchor.
  std::size_t min_samples = 5;

  void validate(std::string_view where = "articulate::anchor_head") const {
    require(std::isfinite(sample_fraction) && sample_fraction > 0 && sample_fraction <= 1, where,
            "sample_fraction", "must be in (0, 1]", sample_fraction);
    require(std::isfinite(axis_offset) && axis_offset >= 0 && axis_offset <= 1, where,
            "axis_offset", "must be in [0, 1] m", axis_offset);
    require(min_samples >= 1, where, "min_samples", "must be >= 1", min_samples);
  }
};

/// The 3-D head from the depth (metres, 0 or NaN = hole) under `head`: the median of
/// the valid depths in a disc about its centre. Nothing when the disc holds fewer than
/// min_samples valid depths or the head lies outside the image. Throws naming "depth"
/// for a size other than the camera's and "head" for a radius that is not finite and > 0.
template <image_like Depth>
[[nodiscard]] std::optional<head_anchor> anchor_head(const Depth& depth_m,
                                                     const pinhole_camera& camera,
                                                     const head_observation& head,
                                                     const head_anchor_options& o = {}) {
  constexpr std::string_view where = "articulate::anchor_head";
  o.validate(where);
  const auto d = as_const_view(depth_m);
  require(d.width() == camera.width && d.height() == camera.height, where, "depth",
          "must have the camera's size",
          std::to_string(d.width()) + "x" + std::to_string(d.height()));
  require(std::isfinite(head.radius_px) && head.radius_px > 0 && std::isfinite(head.centre.x()) &&
              std::isfinite(head.centre.y()),
          where, "head", "must have a finite centre and a radius > 0", head.radius_px);
  const double r = std::max(1.0, o.sample_fraction * head.radius_px);
  const auto x0 = static_cast<index_t>(std::max(0.0, std::floor(head.centre.x() - r)));
  const auto x1 = static_cast<index_t>(
      std::min(static_cast<double>(camera.width - 1), std::ceil(head.centre.x() + r)));
  const auto y0 = static_cast<index_t>(std::max(0.0, std::floor(head.centre.y() - r)));
  const auto y1 = static_cast<index_t>(
      std::min(static_cast<double>(camera.height - 1), std::ceil(head.centre.y() + r)));
  std::vector<float> samples;
  for (index_t y = y0; y <= y1; ++y)
    for (index_t x = x0; x <= x1; ++x) {
      const double dx = static_cast<double>(x) - head.centre.x();
      const double dy = static_cast<double>(y) - head.centre.y();
      const float z = d(x, y);
      if (dx * dx + dy * dy <= r * r && std::isfinite(z) && z > 0) samples.push_back(z);
    }
  if (samples.size() < o.min_samples) return std::nullopt;
  const auto mid = samples.begin() + static_cast<std::ptrdiff_t>(samples.size() / 2);
  std::nth_element(samples.begin(), mid, samples.end());
  head_anchor a;
  a.image = head;
  a.surface_depth = static_cast<double>(*mid);
  a.centre = camera.back_project(head.centre.x(), head.centre.y(), a.surface_depth + o.axis_offset);
  a.width = 2.0 * head.radius_px * a.surface_depth / camera.fx;
  return a;
}

/// The head/torso box of sec. 6.3.1 in head widths about the head's axis (the unit is
/// head_width below, or the head's measured width), and the depth band that keeps only
/// the subject. Defaults are for an upright adult facing the camera (a 0.18 m head):
struct torso_box_options {
  /// The box's unit, metres: default 0.18 (the depth head detector's head width, an
  /// adult's), range [0, 1]; 0 takes the head's measured width (head_anchor::width; the
  /// thesis: the box proportional to the head's size). Not in the thesis: a fixed unit,
  /// because a colour head finder's box width jumps between frames (its boxes come in a
  /// few scales) and the box with it, leaving the torso's sides in or removing hanging
  /// arms, while adults' head widths differ little.
  double head_width = 0.18;
  /// Half the box's width (x): head widths, default 1.2 (0.22 m for a 0.18 m head: the
  /// chest's half width of a broad adult, so the torso's sides go; arms hanging beside the
  /// torso keep their outer part), range (0, 10].
  double half_width = 1.2;
  /// The box's top above the head centre: head widths, default 1.0 (above the crown),
  /// range [0, 10].
  double above = 1.0;
  /// The box's bottom below the head centre: head widths, default 12 (to the floor: the
  /// legs go too), range (0, 50].
  double below = 12.0;
  /// The box's front before the head's visible surface: head widths, default 0.5
  /// (0.09 m: the chest; an arm held farther forward stays), range [0, 10].
  double front = 0.5;
  /// The box's back behind the head's visible surface: head widths, default 3, range
  /// (0, 20].
  double back = 3.0;
  /// Points farther than this from the head's surface depth in z, in front or behind,
  /// are not the subject (the room): metres, default 0.9 (an arm's reach), range (0, 10].
  double depth_band = 0.9;
  /// Keep one pixel in step x step (rows and columns): pixels, default 0 = automatic,
  /// max(1, round(width / 160)), so the point count is about that of a 160x120 image;
  /// range [0, 16].
  int step = 0;

  /// The box's unit for `head`: head_width, or the head's measured width when 0.
  [[nodiscard]] double unit(const head_anchor& head) const noexcept {
    return head_width > 0 ? head_width : head.width;
  }

  void validate(std::string_view where = "articulate::non_torso_points") const {
    require(std::isfinite(head_width) && head_width >= 0 && head_width <= 1, where, "head_width",
            "must be in [0, 1] m", head_width);
    require(std::isfinite(half_width) && half_width > 0 && half_width <= 10, where, "half_width",
            "must be in (0, 10]", half_width);
    require(std::isfinite(above) && above >= 0 && above <= 10, where, "above", "must be in [0, 10]",
            above);
    require(std::isfinite(below) && below > 0 && below <= 50, where, "below", "must be in (0, 50]",
            below);
    require(std::isfinite(front) && front >= 0 && front <= 10, where, "front", "must be in [0, 10]",
            front);
    require(std::isfinite(back) && back > 0 && back <= 20, where, "back", "must be in (0, 20]",
            back);
    require(std::isfinite(depth_band) && depth_band > 0 && depth_band <= 10, where, "depth_band",
            "must be in (0, 10] m", depth_band);
    require(step >= 0 && step <= 16, where, "step", "must be in [0, 16]", step);
  }
};

/// One non-torso point: image position (pixels) and depth (metres).
struct image_point {
  float u = 0, v = 0, z = 0;
};

/// The non-torso points I_nt of a frame, bucketed on a grid of `cell` pixels, with the
/// unique-count query of the objective.
class non_torso_points {
 public:
  non_torso_points() = default;

  /// Buckets `points` (image positions in a width x height image) in cells of `cell`
  /// pixels. Throws naming "cell" unless finite and >= 1, "width"/"height" unless >= 1.
  non_torso_points(std::vector<image_point> points, index_t width, index_t height, double cell)
      : cell_(cell) {
    constexpr std::string_view where = "articulate::non_torso_points";
    require(std::isfinite(cell) && cell >= 1, where, "cell", "must be finite and >= 1", cell);
    require(width >= 1 && height >= 1, where, "width", "must be >= 1 (and height)", width);
    cols_ = static_cast<index_t>(std::ceil(static_cast<double>(width) / cell)) + 1;
    rows_ = static_cast<index_t>(std::ceil(static_cast<double>(height) / cell)) + 1;
    start_.assign(static_cast<std::size_t>(cols_ * rows_ + 1), 0);
    std::vector<std::size_t> bucket(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      bucket[i] = bucket_of(points[i].u, points[i].v);
      ++start_[bucket[i] + 1];
    }
    for (std::size_t b = 1; b < start_.size(); ++b) start_[b] += start_[b - 1];
    points_.resize(points.size());
    std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < points.size(); ++i) points_[fill[bucket[i]]++] = points[i];
  }

  [[nodiscard]] std::size_t size() const noexcept { return points_.size(); }
  [[nodiscard]] bool empty() const noexcept { return points_.empty(); }
  /// The points, in bucket order.
  [[nodiscard]] std::span<const image_point> points() const noexcept { return points_; }
  [[nodiscard]] double cell() const noexcept { return cell_; }

  /// The number of distinct points within `radius` pixels (radius <= cell) in the image
  /// and `tolerance` metres in depth of at least one of the `fixtures` (image u, v in
  /// pixels; z = the depth a point on the surface there would have, metres). Fixtures
  /// are taken in order and each point is counted by the first that reaches it, then
  /// removed (sec. 6.3.2), so the count is that of the union of the fixtures'
  /// neighbourhoods. Fixtures with a non-finite coordinate reach nothing. Safe to call
  /// concurrently (its scratch space is per thread); no allocation after a thread's
  /// first call on a set this large.
  [[nodiscard]] std::size_t count_unique(std::span<const image_point> fixtures, double radius,
                                         double tolerance) const {
    if (points_.empty()) return 0;
    thread_local std::vector<std::uint32_t> stamps;
    thread_local std::uint32_t generation = 0;
    if (stamps.size() < points_.size()) stamps.assign(points_.size(), 0), generation = 0;
    if (++generation == 0) {  // wrapped: forget every stamp
      std::fill(stamps.begin(), stamps.end(), 0);
      generation = 1;
    }
    const double r = std::min(radius, cell_);
    const auto r2 = static_cast<float>(r * r);
    const auto tol = static_cast<float>(tolerance);
    std::size_t count = 0;
    for (const image_point& f : fixtures) {
      if (!std::isfinite(f.u) || !std::isfinite(f.v) || !std::isfinite(f.z)) continue;
      const auto c0 = static_cast<index_t>(std::floor((f.u - r) / cell_));
      const auto c1 = static_cast<index_t>(std::floor((f.u + r) / cell_));
      const auto q0 = static_cast<index_t>(std::floor((f.v - r) / cell_));
      const auto q1 = static_cast<index_t>(std::floor((f.v + r) / cell_));
      for (index_t q = std::max<index_t>(q0, 0); q <= std::min<index_t>(q1, rows_ - 1); ++q)
        for (index_t c = std::max<index_t>(c0, 0); c <= std::min<index_t>(c1, cols_ - 1); ++c) {
          const auto b = static_cast<std::size_t>(q * cols_ + c);
          for (std::uint32_t i = start_[b]; i < start_[b + 1]; ++i) {
            const image_point& p = points_[i];
            const float du = p.u - f.u, dv = p.v - f.v;
            if (du * du + dv * dv > r2 || std::abs(p.z - f.z) > tol || stamps[i] == generation)
              continue;
            stamps[i] = generation;
            ++count;
          }
        }
    }
    return count;
  }

 private:
  [[nodiscard]] std::size_t bucket_of(float u, float v) const {
    const auto c = std::clamp<index_t>(static_cast<index_t>(std::floor(u / cell_)), 0, cols_ - 1);
    const auto q = std::clamp<index_t>(static_cast<index_t>(std::floor(v / cell_)), 0, rows_ - 1);
    return static_cast<std::size_t>(q * cols_ + c);
  }

  double cell_ = 1;
  index_t cols_ = 0, rows_ = 0;
  std::vector<image_point> points_;
  std::vector<std::uint32_t> start_;
};

/// True when the camera-coordinate point p lies in the head/torso box of `head`.
[[nodiscard]] inline bool in_torso_box(const point3d& p, const head_anchor& head,
                                       const torso_box_options& o) noexcept {
  const double w = o.unit(head);
  return std::abs(p.x() - head.centre.x()) <= o.half_width * w &&
         p.y() >= head.centre.y() - o.above * w && p.y() <= head.centre.y() + o.below * w &&
         p.z() >= head.surface_depth - o.front * w && p.z() <= head.surface_depth + o.back * w;
}

/// The non-torso points of a depth frame (metres, 0 or NaN = hole): every step-th pixel
/// with depth within depth_band of the head's surface depth and outside the head/torso
/// box, bucketed in cells of `cell` pixels (the objective's search radius). Throws naming
/// "depth" for a size other than the camera's.
template <image_like Depth>
[[nodiscard]] non_torso_points remove_torso(const Depth& depth_m, const pinhole_camera& camera,
                                            const head_anchor& head, double cell,
                                            const torso_box_options& o = {}) {
  constexpr std::string_view where = "articulate::remove_torso";
  o.validate(where);
  const auto d = as_const_view(depth_m);
  require(d.width() == camera.width && d.height() == camera.height, where, "depth",
          "must have the camera's size",
          std::to_string(d.width()) + "x" + std::to_string(d.height()));
  const index_t step =
      o.step > 0
          ? o.step
          : std::max<index_t>(
                1, static_cast<index_t>(std::lround(static_cast<double>(camera.width) / 160.0)));
  std::vector<image_point> points;
  for (index_t y = 0; y < camera.height; y += step)
    for (index_t x = 0; x < camera.width; x += step) {
      const float z = d(x, y);
      if (!(std::isfinite(z) && z > 0)) continue;
      if (std::abs(static_cast<double>(z) - head.surface_depth) > o.depth_band) continue;
      const point3d p = camera.back_project(static_cast<double>(x), static_cast<double>(y),
                                            static_cast<double>(z));
      if (in_torso_box(p, head, o)) continue;
      points.push_back(image_point{static_cast<float>(x), static_cast<float>(y), z});
    }
  return non_torso_points(std::move(points), camera.width, camera.height, cell);
}

/// How the chest's turn is measured (measure_torso_yaw). Not in the thesis, whose user
/// faces the camera (sec. 6.1): a user with 0.35 m shoulders turned by 25 degrees has
/// one shoulder 0.15 m nearer than the other, more than the objective's depth tolerance
/// (default 0.08 m), so shoulders kept
/// in the head's plane put one arm's fixtures in front of or behind its points.
struct torso_yaw_options {
  /// Largest measured turn, radians; default 0.8 (46 degrees), range [0, 1.5]; 0 turns
  /// the measurement off (the chest is taken to face the camera).
  double max_yaw = 0.8;
  /// Smaller measured turns are taken as 0: radians, default 0.15 (9 degrees: it moves a
  /// shoulder 0.03 m in depth, within the objective's default 0.08 m tolerance, while an arm
  /// beside or before the chest biases the measurement by as much), range [0, max_yaw].
  double min_yaw = 0.15;
  /// The chest rows: from `top` to `bottom` head widths below the head centre; defaults
  /// 1.5 and 3.5 (below the shoulders, above the waist), range [0, 20], top < bottom.
  double top = 1.5;
  double bottom = 3.5;
  /// The chest's points lie within this many head widths of the head's axis in x:
  /// default 2.0 (wider than the box, so a broad or turned chest's sides are in), range
  /// (0, 10].
  double half_width = 2.0;
  /// Least points on each side of the head's axis: default 8, range >= 1. Fewer gives 0.
  std::size_t min_points = 8;

  void validate(std::string_view where = "articulate::measure_torso_yaw") const {
    require(std::isfinite(max_yaw) && max_yaw >= 0 && max_yaw <= 1.5, where, "max_yaw",
            "must be in [0, 1.5] rad", max_yaw);
    require(std::isfinite(min_yaw) && min_yaw >= 0 && min_yaw <= max_yaw, where, "min_yaw",
            "must be in [0, max_yaw] rad", min_yaw);
    require(std::isfinite(top) && std::isfinite(bottom) && top >= 0 && bottom <= 20 && top < bottom,
            where, "top", "must satisfy 0 <= top < bottom <= 20 (head widths)", top);
    require(std::isfinite(half_width) && half_width > 0 && half_width <= 10, where, "half_width",
            "must be in (0, 10]", half_width);
    require(min_points >= 1, where, "min_points", "must be >= 1", min_points);
  }
};

/// The chest's turn about the vertical axis (head_anchor::torso_yaw), radians, from the
/// depth (metres, 0 or NaN = hole): the points in the chest rows of `o`, within
/// o.half_width head widths of the head's axis and the depths of the head/torso box `box`,
/// split at the head's axis; atan2 of the difference of the two halves'
/// median depths over the difference of their median x, 0 below min_yaw in magnitude,
/// clamped to [-max_yaw, max_yaw].
/// Medians, so an arm held in front of the chest moves it little. 0 when either half has
/// fewer than min_points points or the halves' medians lie less than half a head width
/// apart.
/// Throws naming "depth" for a size other than the camera's.
template <image_like Depth>
[[nodiscard]] double measure_torso_yaw(const Depth& depth_m, const pinhole_camera& camera,
                                       const head_anchor& head, const torso_box_options& box,
                                       const torso_yaw_options& o = {}) {
  constexpr std::string_view where = "articulate::measure_torso_yaw";
  o.validate(where);
  box.validate(where);
  const auto d = as_const_view(depth_m);
  require(d.width() == camera.width && d.height() == camera.height, where, "depth",
          "must have the camera's size",
          std::to_string(d.width()) + "x" + std::to_string(d.height()));
  if (o.max_yaw <= 0 || !(head.width > 0)) return 0.0;
  const double w = head.width;
  const index_t step =
      box.step > 0
          ? box.step
          : std::max<index_t>(
                1, static_cast<index_t>(std::lround(static_cast<double>(camera.width) / 160.0)));
  std::vector<double> xs[2], zs[2];
  for (index_t y = 0; y < camera.height; y += step)
    for (index_t x = 0; x < camera.width; x += step) {
      const float z = d(x, y);
      if (!(std::isfinite(z) && z > 0)) continue;
      const point3d p = camera.back_project(static_cast<double>(x), static_cast<double>(y),
                                            static_cast<double>(z));
      const double below = (p.y() - head.centre.y()) / w;
      if (below < o.top || below > o.bottom ||
          std::abs(p.x() - head.centre.x()) > o.half_width * w ||
          p.z() < head.surface_depth - box.front * w || p.z() > head.surface_depth + box.back * w)
        continue;
      const int half = p.x() >= head.centre.x() ? 1 : 0;
      xs[half].push_back(p.x());
      zs[half].push_back(p.z());
    }
  if (xs[0].size() < o.min_points || xs[1].size() < o.min_points) return 0.0;
  const auto median = [](std::vector<double>& v) {
    const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
    std::nth_element(v.begin(), mid, v.end());
    return *mid;
  };
  const double dx = median(xs[1]) - median(xs[0]);
  const double dz = median(zs[1]) - median(zs[0]);
  if (dx < 0.5 * w) return 0.0;
  const double yaw = std::atan2(dz, dx);
  return std::abs(yaw) < o.min_yaw ? 0.0 : std::clamp(yaw, -o.max_yaw, o.max_yaw);
}

}  // namespace articulate
