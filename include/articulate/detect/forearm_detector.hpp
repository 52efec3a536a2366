#pragma once
// Forearm candidates in a depth image (sec. 7.3.3.2).
//
// From a hand candidate: the forearm's image orientation theta is that of a rectangle
// (the forearm's projected length and width) with one end anchored at the hand tip that
// lies on the foreground and minimises the mean distance from its long sides to the
// nearest depth edge. With the depth at the hand, x_hand, and at a point x' along theta,
// eq. 7.13 places the elbow a forearm length from the hand:
//
//   x_elbow = x_hand + l_forearm * d,   d = (x' - x_hand) / |x' - x_hand|
//
// (the thesis writes the sign with d pointing from x' to the hand).
//
// Fitted cylinders: with the head and torso pixels removed (torso_mask), every position
// and orientation is tried as a forearm axis whose two end points take their depths
// from the image; the 3-D cylinder of the known length and width is projected and, if
// enough of its outline is foreground, graded by the mean distance between the depths
// inside it and the depth along the axis (the plane through the occluding segments).
// Candidates are kept greedily, best first, differing from the kept ones by at least 20
// pixels or 30 degrees.

#include <articulate/core/camera.hpp>
#include <articulate/core/coordinates.hpp>
#include <articulate/core/error.hpp>
#include <articulate/detect/depth_features.hpp>
#include <articulate/detect/hand_detector.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string_view>
#include <vector>

namespace articulate {

struct forearm_detector_options {
  /// Hand tip to elbow (l_forearm of eq. 7.13): metres, default 0.28 (body_shape's),
  /// range (0, inf). Set it to the subject's.
  double forearm_length = 0.28;
  /// The forearm cylinder's diameter: metres, default 0.08 (body_shape's), range (0, inf).
  double forearm_width = 0.08;
  /// Spacing of the orientations searched (over 2 pi from a hand, pi for fitted axes):
  /// radians, default 10 degrees, range (0, inf).
  double angle_step = 10.0 * std::numbers::pi / 180.0;
  /// Least fraction of the axis samples (from a hand) or of the outline (fitted) that
  /// must be foreground: default 0.7, range [0, 1]. Rejects rectangles that leave the arm.
  double min_foreground = 0.7;
  // Fitted cylinders:
  /// Spacing of the axis positions tried: pixels at 176 wide (scaled with the image
  /// width, at least 1), default 3, range (0, inf).
  double position_step = 3.0;
  /// Kept candidates differ by at least this distance: pixels at 176 wide (scaled),
  /// default 20, range (0, inf) ...
  double min_separation = 20.0;
  /// ... or by at least this orientation: radians, default 30 degrees, range (0, inf).
  double min_angle_separation = 30.0 * std::numbers::pi / 180.0;
  /// Fitted candidates returned at most: count, default 6, range [1, inf).
  std::size_t max_candidates = 6;
  /// Fits whose mean depth residual exceeds this are left out: metres, default 0.05,
  /// range (0, inf).
  double max_residual = 0.05;

  void validate(std::string_view where = "articulate::forearm_detector") const {
    require_positive(forearm_length, where, "forearm_length");
    require_positive(forearm_width, where, "forearm_width");
    require_positive(angle_step, where, "angle_step");
    require_positive(position_step, where, "position_step");
    require_positive(min_separation, where, "min_separation");
    require_positive(min_angle_separation, where, "min_angle_separation");
    require_positive(max_residual, where, "max_residual");
    require(min_foreground >= 0 && min_foreground <= 1, where, "min_foreground",
            "must be in [0, 1]", min_foreground);
    require(max_candidates >= 1, where, "max_candidates", "must be >= 1", max_candidates);
  }
};

enum class forearm_source : unsigned char { from_hand, fitted_cylinder };

struct forearm_candidate {
  point3d hand;  ///< camera coordinates, metres
  point3d elbow;
  point2d hand_pixel;
  point2d elbow_pixel;
  double angle = 0;  ///< image orientation, radians, from the hand towards the elbow
  double score = 0;  ///< from_hand: mean edge distance (px); fitted: mean depth residual (m)
  forearm_source source = forearm_source::from_hand;
};

namespace detail {

/// Depth at the rounded pixel, or 0 outside the image / without a measurement.
inline double depth_at(const depth_features& f, const point2d& p) {
  const index_t x = nearest_index(p.x()), y = nearest_index(p.y());
  if (x < 0 || y < 0 || x >= f.depth.cols() || y >= f.depth.rows()) return 0.0;
  return f.depth(y, x);
}

inline bool foreground_at(const depth_features& f, const point2d& p,
                          const image<std::uint8_t>* exclude) {
  const index_t x = nearest_index(p.x()), y = nearest_index(p.y());
  if (!f.is_foreground(x, y)) return false;
  return exclude == nullptr || (*exclude)(y, x) == 0;
}

}  // namespace detail

/// The forearm ending at `hand` (orientation by edge fit, elbow by eq. 7.13); false when
/// no orientation keeps the rectangle on the foreground.
[[nodiscard]] inline bool forearm_from_hand(const depth_features& f, const hand_candidate& hand,
                                            const forearm_detector_options& options,
                                            forearm_candidate& out) {
  const double z = hand.depth;
  if (!(z > 0)) return false;
  const double length_px = f.camera.fx * options.forearm_length / z;
  const double half_width_px = 0.5 * f.camera.fx * options.forearm_width / z;
  const int samples = 8;
  double best = std::numeric_limits<double>::infinity();
  double best_angle = 0;
  for (double a = 0; a < 2.0 * std::numbers::pi - 1e-9; a += options.angle_step) {
    const Eigen::Vector2d dir(std::cos(a), std::sin(a)), normal(-dir.y(), dir.x());
    int on = 0;
    double sum = 0;
    for (int i = 1; i <= samples; ++i) {
      const Eigen::Vector2d axis = hand.pixel + (length_px * i / samples) * dir;
      on += detail::foreground_at(f, axis, nullptr);
      for (const double side : {-1.0, 1.0}) {
        const Eigen::Vector2d p = axis + side * half_width_px * normal;
        const index_t x = nearest_index(p.x()), y = nearest_index(p.y());
        sum += (x >= 0 && y >= 0 && x < f.depth.cols() && y < f.depth.rows())
                   ? std::min<double>(f.edge_distance(y, x), length_px)
                   : length_px;
      }
    }
    if (on < options.min_foreground * samples) continue;
    const double score = sum / (2.0 * samples);
    if (score < best) {
      best = score;
      best_angle = a;
    }
  }
  if (!std::isfinite(best)) return false;
  const Eigen::Vector2d dir(std::cos(best_angle), std::sin(best_angle));
  const point3d x_hand = f.camera.back_project(hand.pixel.x(), hand.pixel.y(), z);
  const point2d probe = hand.pixel + 0.5 * length_px * dir;
  double probe_depth = detail::depth_at(f, probe);
  if (!(probe_depth > 0) || std::abs(probe_depth - z) > options.forearm_length) probe_depth = z;
  const point3d x_probe = f.camera.back_project(probe.x(), probe.y(), probe_depth);
  const point3d d = (x_probe - x_hand).normalized();
  out.hand = x_hand;
  out.elbow = x_hand + options.forearm_length * d;  // eq. 7.13
  out.hand_pixel = hand.pixel;
  out.elbow_pixel = f.camera.project(out.elbow);
  out.angle = best_angle;
  out.score = best;
  out.source = forearm_source::from_hand;
  return true;
}

/// Forearms from the hand candidates (eq. 7.13), one per hand that admits one.
[[nodiscard]] inline std::vector<forearm_candidate> forearms_from_hands(
    const depth_features& f, const std::vector<hand_candidate>& hands,
    const forearm_detector_options& options = {}) {
  options.validate("articulate::forearms_from_hands");
  std::vector<forearm_candidate> out;
  for (const auto& h : hands) {
    forearm_candidate c;
    if (forearm_from_hand(f, h, options, c)) out.push_back(c);
  }
  return out;
}

/// Pixels whose 3-D point lies within `margin` metres of the surface of a cylinder of
/// radius `radius` around the segment a-b (255), e.g. the head and torso of the current
/// estimate, so that forearms in front of the body can be told from it.
inline void mark_cylinder_pixels(const depth_features& f, const point3d& a, const point3d& b,
                                 double radius, double margin, image<std::uint8_t>& mask) {
  constexpr std::string_view where = "articulate::mark_cylinder_pixels";
  require(mask.cols() == f.depth.cols() && mask.rows() == f.depth.rows(), where, "mask",
          "must have the frame's size",
          [&] { return std::to_string(mask.cols()) + "x" + std::to_string(mask.rows()); });
  require(a.allFinite() && b.allFinite(), where, "a, b", "must be finite points", "non-finite");
  require(std::isfinite(radius) && radius >= 0, where, "radius", "must be finite and >= 0", radius);
  require(std::isfinite(margin), where, "margin", "must be finite", margin);
  const point3d ab = b - a;
  const double len2 = ab.squaredNorm();
  for (index_t y = 0; y < f.depth.rows(); ++y)
    for (index_t x = 0; x < f.depth.cols(); ++x) {
      if (f.foreground(y, x) == 0) continue;
      const point3d p =
          f.camera.back_project(static_cast<double>(x), static_cast<double>(y), f.depth(y, x));
      const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
      if ((p - (a + t * ab)).norm() < radius + margin) mask(y, x) = 255;
    }
}

/// Forearm cylinders fitted to the depth at all positions and orientations, with the
/// pixels of `exclude` (e.g. head and torso) removed first.
[[nodiscard]] inline std::vector<forearm_candidate> fit_forearm_cylinders(
    const depth_features& f, const forearm_detector_options& options = {},
    const image<std::uint8_t>* exclude = nullptr) {
  constexpr std::string_view where = "articulate::fit_forearm_cylinders";
  options.validate(where);
  const index_t w = f.depth.cols(), h = f.depth.rows();
  if (exclude)
    require(exclude->cols() == w && exclude->rows() == h, where, "exclude",
            "must have the frame's size",
            std::to_string(exclude->cols()) + "x" + std::to_string(exclude->rows()));
  const double scale = static_cast<double>(w) / 176.0;
  const double step = std::max(1.0, options.position_step * scale);
  std::vector<Eigen::Vector2d> directions;  // the orientations, computed once (not per position)
  for (double a = 0; a < std::numbers::pi - 1e-9; a += options.angle_step)
    directions.emplace_back(std::cos(a), std::sin(a));
  std::vector<forearm_candidate> all;
  for (double yc = 0; yc < static_cast<double>(h); yc += step)
    for (double xc = 0; xc < static_cast<double>(w); xc += step) {
      const point2d centre(xc, yc);
      if (!detail::foreground_at(f, centre, exclude)) continue;
      const double zc = detail::depth_at(f, centre);
      for (const Eigen::Vector2d& dir : directions) {
        const double half_px = 0.5 * f.camera.fx * options.forearm_length / zc;
        const point2d e0 = centre - half_px * dir, e1 = centre + half_px * dir;
        if (!detail::foreground_at(f, e0, exclude) || !detail::foreground_at(f, e1, exclude))
          continue;
        const point3d p0 = f.camera.back_project(e0.x(), e0.y(), detail::depth_at(f, e0));
        const point3d p1 = f.camera.back_project(e1.x(), e1.y(), detail::depth_at(f, e1));
        // The hypothesised cylinder: the known length along the measured direction.
        const point3d mid = 0.5 * (p0 + p1);
        const point3d axis = (p1 - p0).normalized();
        const point3d a0 = mid - 0.5 * options.forearm_length * axis,
                      a1 = mid + 0.5 * options.forearm_length * axis;
        if (!(a0.z() > 0 && a1.z() > 0)) continue;
        const point2d q0 = f.camera.project(a0), q1 = f.camera.project(a1);
        const Eigen::Vector2d along = q1 - q0;
        const double length = along.norm();
        if (!(length > 1.0)) continue;
        const Eigen::Vector2d u = along / length, n(-u.y(), u.x());
        const double half_width = 0.5 * f.camera.fx * options.forearm_width / mid.z();
        int inside = 0, total = 0;
        double residual = 0;
        const int along_samples = 7, across_samples = 3;
        for (int i = 0; i < along_samples; ++i) {
          const double t = (i + 0.5) / along_samples;
          const double axis_depth = a0.z() + t * (a1.z() - a0.z());
          for (int j = 0; j < across_samples; ++j) {
            const double s = (2.0 * (j + 0.5) / across_samples - 1.0) * half_width;
            const point2d p = q0 + t * along + s * n;
            ++total;
            if (!detail::foreground_at(f, p, exclude)) continue;
            ++inside;
            residual += std::min(std::abs(detail::depth_at(f, p) - axis_depth), 0.2);
          }
        }
        if (inside < options.min_foreground * total) continue;
        residual /= inside;
        if (residual > options.max_residual) continue;
        forearm_candidate c;
        // Which end is the hand is unknown: call the one nearer the camera the hand (a
        // reaching hand is in front of its elbow); the tracker's swap move undoes it.
        const bool first_is_hand = a0.z() <= a1.z();
        c.hand = first_is_hand ? a0 : a1;
        c.elbow = first_is_hand ? a1 : a0;
        c.hand_pixel = f.camera.project(c.hand);
        c.elbow_pixel = f.camera.project(c.elbow);
        c.angle =
            std::atan2(c.elbow_pixel.y() - c.hand_pixel.y(), c.elbow_pixel.x() - c.hand_pixel.x());
        c.score = residual;
        c.source = forearm_source::fitted_cylinder;
        all.push_back(c);
      }
    }
  std::sort(all.begin(), all.end(), [](const forearm_candidate& p, const forearm_candidate& q) {
    return p.score < q.score;
  });
  std::vector<forearm_candidate> kept;
  const double separation = options.min_separation * scale;
  for (const auto& c : all) {
    if (kept.size() >= options.max_candidates) break;
    bool distinct = true;
    for (const auto& k : kept) {
      const point2d dc =
          0.5 * (c.hand_pixel + c.elbow_pixel) - 0.5 * (k.hand_pixel + k.elbow_pixel);
      double da = std::fmod(std::abs(c.angle - k.angle), std::numbers::pi);
      da = std::min(da, std::numbers::pi - da);
      distinct = distinct && (dc.norm() >= separation || da >= options.min_angle_separation);
    }
    if (distinct) kept.push_back(c);
  }
  return kept;
}

}  // namespace articulate
