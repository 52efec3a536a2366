#pragma once
// Head candidates in a depth image (sec. 7.3.3.1, eq. 7.12).
//
// At every position (on a grid) and tilt, the outline of a fronto-parallel head is
// placed at the distance given by the depth under it, so its size in pixels follows
// from the camera: f * head size / z. If the head's interior overlaps the foreground
// enough, it is graded by eq. 7.12,
//
//   s = 1/|BP| sum_{x in BP} D_dist(x),
//
// the mean distance from the outline points BP to the nearest Canny edge of the depth
// image (lower is better). The bottom arc of the outline, where the neck joins and no
// depth edge exists, is left out of BP. Candidates are then taken greedily, best
// first, each at least `min_separation` pixels from those kept (the thesis asks for 20
// pixels and 10 degrees; with one tilt kept per position, 20 pixels implies distinct
// candidates, and the best tilt of each is reported).
//
// Pixel-valued options are for the SR3000's 176-pixel-wide image and scale with the
// image width, so the same options serve a 640x480 Kinect.

#include <articulate/core/coordinates.hpp>
#include <articulate/core/error.hpp>
#include <articulate/detect/depth_features.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string_view>
#include <vector>

namespace articulate {

struct head_detector_options {
  /// The head outline's width: metres, default 0.18 (body_shape's head cylinder width),
  /// range (0, inf).
  double head_width = 0.18;
  /// The head outline's height, chin to crown: metres, default 0.24, range (0, inf).
  double head_height = 0.24;
  /// Tilts searched: [-max_tilt, max_tilt] in steps of tilt_step. Radians, default 30
  /// degrees, range [0, pi/2).
  double max_tilt = 30.0 * std::numbers::pi / 180.0;
  /// Spacing of the tilts searched: radians, default 10 degrees (the thesis' 10-degree
  /// separation of candidates), range (0, inf).
  double tilt_step = 10.0 * std::numbers::pi / 180.0;
  /// Grid step of the positions searched: pixels at 176 wide (scaled with the image
  /// width, at least 1), default 2, range (0, inf).
  double position_step = 2.0;
  /// Samples of the whole ellipse (the neck arc's are then left out of BP): count,
  /// default 32, range [8, inf).
  int outline_points = 32;
  /// Least fraction of interior samples that must be foreground: default 0.75, range
  /// [0, 1]. Keeps outlines that merely ring an edge off the body.
  double min_foreground = 0.75;
  /// Least distance between kept candidates: pixels at 176 wide (scaled), default 20
  /// (sec. 7.3.3.1: "at least 20 pixels"), range (0, inf).
  double min_separation = 20.0;
  /// Candidates returned at most: count, default 5, range [1, inf).
  std::size_t max_candidates = 5;
  /// Candidates scoring worse (eq. 7.12's mean edge distance) are dropped: pixels at 176
  /// wide (scaled), default 4, range (0, inf).
  double max_score = 4.0;
  /// Candidates with less than this fraction of foreground where the chest lies under a
  /// head (ten samples, 1.5 and 2 head heights below its centre in image axes, across
  /// one head width) are dropped: default 0.2, range [0, 1]; 0 keeps every candidate.
  /// Reason: a head sits on a torso. A round shape elsewhere (a fist at the end of a
  /// hanging arm, a raised hand) has background or a thin arm under it; without the
  /// check, a subject whose head is smaller than head_width can lose their head to such
  /// a shape, and the tracker is initialised under it. Not in the thesis.
  double min_foreground_below = 0.2;
  /// Candidates with more than this fraction of foreground just above the crown (nine
  /// samples up to 3/8 of a head height above the upright outline's top, in image axes,
  /// across the middle 0.6 of the width) are dropped: default 0.5, range [0, 1]; 1 keeps every
  /// candidate. Reason: a head is the top of the body; a round shape inside the silhouette (a hip,
  /// the crotch between the legs, a fist against the chest) has the body above it. Not
  /// in the thesis.
  double max_foreground_above = 0.5;

  void validate(std::string_view where = "articulate::detect_heads") const {
    require_positive(head_width, where, "head_width");
    require_positive(head_height, where, "head_height");
    require_positive(tilt_step, where, "tilt_step");
    require_positive(position_step, where, "position_step");
    require_positive(min_separation, where, "min_separation");
    require_positive(max_score, where, "max_score");
    require(std::isfinite(max_tilt) && max_tilt >= 0 && max_tilt < std::numbers::pi / 2, where,
            "max_tilt", "must be in [0, pi/2)", max_tilt);
    require(outline_points >= 8, where, "outline_points", "must be >= 8", outline_points);
    require(min_foreground >= 0 && min_foreground <= 1, where, "min_foreground",
            "must be in [0, 1]", min_foreground);
    require(max_candidates >= 1, where, "max_candidates", "must be >= 1", max_candidates);
    require(min_foreground_below >= 0 && min_foreground_below <= 1, where, "min_foreground_below",
            "must be in [0, 1]", min_foreground_below);
    require(max_foreground_above >= 0 && max_foreground_above <= 1, where, "max_foreground_above",
            "must be in [0, 1]", max_foreground_above);
  }
};

struct head_candidate {
  point2d centre;    ///< image position of the head's centre
  point2d top;       ///< image position of the top of the head
  double tilt = 0;   ///< radians, 0 = upright, positive = crown towards +x
  double depth = 0;  ///< metres, the measurement under the centre
  double score = 0;  ///< eq. 7.12, pixels (lower is better), in this image's pixels
  /// The top of the head in camera coordinates (at the measured depth).
  [[nodiscard]] point3d top_3d(const pinhole_camera& c) const {
    return c.back_project(top.x(), top.y(), depth);
  }
  [[nodiscard]] point3d centre_3d(const pinhole_camera& c) const {
    return c.back_project(centre.x(), centre.y(), depth);
  }
};

/// Head candidates, best first (at most options.max_candidates; none in a frame with
/// no foreground or no edges).
[[nodiscard]] inline std::vector<head_candidate> detect_heads(
    const depth_features& f, const head_detector_options& options = {}) {
  options.validate();
  std::vector<head_candidate> all;
  const index_t w = f.depth.cols(), h = f.depth.rows();
  if (f.foreground_pixels == 0 || w == 0) return {};
  const double scale = static_cast<double>(w) / 176.0;
  const double step = std::max(1.0, options.position_step * scale);
  const int tilts = static_cast<int>(std::floor(options.max_tilt / options.tilt_step + 1e-9));
  // Unit-circle samples of the outline, the neck arc (bottom 90 degrees) left out, and
  // interior samples at half the radius.
  std::vector<Eigen::Vector2d> outline, interior;
  for (int i = 0; i < options.outline_points; ++i) {
    const double phi = 2.0 * std::numbers::pi * i / options.outline_points;  // 0 = +x, y down
    const Eigen::Vector2d u(std::cos(phi), std::sin(phi));
    if (u.y() > std::cos(std::numbers::pi / 4)) continue;  // within 45 degrees of straight down
    outline.push_back(u);
  }
  for (int i = 0; i < 8; ++i) {
    const double phi = 2.0 * std::numbers::pi * i / 8;
    interior.emplace_back(0.5 * std::cos(phi), 0.5 * std::sin(phi));
  }
  interior.emplace_back(0.0, 0.0);
  // Under the head, in image axes whatever the tilt (a leaning torso still lies below
  // the head), from its centre, in units of the half-axes: two rows, 3 and 4 half
  // heights down, five columns across one head width.
  std::vector<Eigen::Vector2d> below;
  for (const double dy : {3.0, 4.0})
    for (const double dx : {-1.0, -0.5, 0.0, 0.5, 1.0}) below.emplace_back(dx, dy);
  // Above the crown, from the centre the same way (a tilt cannot move the samples off
  // an arm above): three rows, 1/8, 1/4 and 3/8 of the height above the upright
  // outline's top, three columns across the middle 0.6 of the width.
  std::vector<Eigen::Vector2d> above;
  for (const double dy : {1.25, 1.5, 1.75})
    for (const double dx : {-0.3, 0.0, 0.3}) above.emplace_back(dx, -dy);
  const double outside_penalty = 10.0 * scale;
  std::vector<double> tilt_cos, tilt_sin;  // per tilt, computed once (not per position)
  for (int t = -tilts; t <= tilts; ++t) {
    tilt_cos.push_back(std::cos(t * options.tilt_step));
    tilt_sin.push_back(std::sin(t * options.tilt_step));
  }
  for (double yc = 0; yc < static_cast<double>(h); yc += step) {
    for (double xc = 0; xc < static_cast<double>(w); xc += step) {
      const auto xi = static_cast<index_t>(xc), yi = static_cast<index_t>(yc);
      if (!f.is_foreground(xi, yi)) continue;
      const double z = f.depth(yi, xi);
      const double a = f.camera.fx * 0.5 * options.head_width / z;   // half width, pixels
      const double b = f.camera.fy * 0.5 * options.head_height / z;  // half height, pixels
      head_candidate best;
      best.score = std::numeric_limits<double>::infinity();
      for (int t = -tilts; t <= tilts; ++t) {
        const double tilt = t * options.tilt_step;
        const double c = tilt_cos[static_cast<std::size_t>(t + tilts)],
                     s = tilt_sin[static_cast<std::size_t>(t + tilts)];
        // Ellipse axes: "right" (c, s) scaled by a, "down" (-s, c) scaled by b.
        auto place = [&](const Eigen::Vector2d& u) {
          return Eigen::Vector2d(xc + a * u.x() * c - b * u.y() * s,
                                 yc + a * u.x() * s + b * u.y() * c);
        };
        int inside = 0;
        for (const auto& u : interior) {
          const Eigen::Vector2d p = place(u);
          inside += f.is_foreground(nearest_index(p.x()), nearest_index(p.y()));
        }
        if (inside < options.min_foreground * static_cast<double>(interior.size())) continue;
        // Every term is >= 0, so once the running sum passes what the best tilt so far
        // (or the acceptance threshold) allows, this tilt can be neither: stop. The margin
        // keeps rounding from ever cutting a tilt that would have won.
        const double enough = std::min(best.score, options.max_score * scale) *
                              static_cast<double>(outline.size()) * (1.0 + 1e-9);
        double sum = 0;
        for (const auto& u : outline) {
          const Eigen::Vector2d p = place(u);
          const index_t px = nearest_index(p.x()), py = nearest_index(p.y());
          const bool in_image = px >= 0 && py >= 0 && px < w && py < h;
          sum += in_image ? std::min<double>(f.edge_distance(py, px), outside_penalty)
                          : outside_penalty;
          if (sum > enough) break;
        }
        if (sum > enough) continue;
        const double score = sum / static_cast<double>(outline.size());
        if (score < best.score) {
          best.score = score;
          best.tilt = tilt;
          best.centre = point2d(xc, yc);
          best.top = place(Eigen::Vector2d(0.0, -1.0));
          best.depth = z;
        }
      }
      if (!(best.score <= options.max_score * scale)) continue;
      if (options.min_foreground_below > 0) {
        int covered = 0;
        for (const auto& u : below)
          covered += f.is_foreground(nearest_index(xc + a * u.x()), nearest_index(yc + b * u.y()));
        if (covered < options.min_foreground_below * static_cast<double>(below.size())) continue;
      }
      if (options.max_foreground_above < 1) {
        int covered = 0;
        for (const auto& u : above)
          covered += f.is_foreground(nearest_index(xc + a * u.x()), nearest_index(yc + b * u.y()));
        if (covered > options.max_foreground_above * static_cast<double>(above.size())) continue;
      }
      all.push_back(best);
    }
  }
  std::sort(all.begin(), all.end(), [](const head_candidate& p, const head_candidate& q) {
    return p.score < q.score ||
           (p.score == q.score && (p.centre.y() < q.centre.y() ||
                                   (p.centre.y() == q.centre.y() && p.centre.x() < q.centre.x())));
  });
  std::vector<head_candidate> kept;
  const double separation = options.min_separation * scale;
  for (const auto& c : all) {
    if (kept.size() >= options.max_candidates) break;
    bool distinct = true;
    for (const auto& k : kept) distinct = distinct && (c.centre - k.centre).norm() >= separation;
    if (distinct) kept.push_back(c);
  }
  return kept;
}

}  // namespace articulate
