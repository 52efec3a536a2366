#pragma once
// Removing the hips and legs from a depth frame, for trackers whose model is the upper
// body only (the cylinders of sec. 7.2 end at the bottom of the torso). Reason: every leg
// pixel is a silhouette pixel no upper-body pose explains (eq. 7.4-7.5), and a torso
// stretched over the legs explains them best. Not in the thesis, whose subjects are
// framed to the waist.
//
// Distances are measured in the image from the projected lower neck, along the
// projected neck -> pelvis axis of the given pose. A pixel is cut when it is
//  - past the torso's end (the model's torso length plus `margin`) and nearer the axis
//    than the band's half width (lower_body_band): the hips and the legs under them,
//    while hands hanging beside the hips stay; or
//  - past the arms' reach (shoulder drop + upper arm + forearm + `margin`), at any
//    distance from the axis: no hand can be there, and legs spread by walking are. The
//    reach is the larger of its projection along the torso axis and its length at the
//    neck's depth: a torso leaning towards or away from the camera projects short, the
//    arms hanging from it (picking something up) do not.

#include <articulate/body/upper_body.hpp>
#include <articulate/core/camera.hpp>
#include <articulate/core/image.hpp>

#include <algorithm>
#include <cmath>

namespace articulate {

/// The half width of the band cut under the torso, in metres at the torso end's depth.
enum class lower_body_band : unsigned char {
  /// Half the torso's width: the whole hip width.
  torso_width,
  /// The smaller of half the torso's width and the distance from the axis at which a
  /// forearm hanging straight from its shoulder begins (half the shoulder width less
  /// half the forearm's width). Reason: for a broad subject the torso's half width
  /// reaches the hanging hands, which must stay.
  spare_hanging_hands,
};

/// `depth` (metres, `camera`'s size) with the region below `pose`'s torso set to "no
/// measurement" (0). `margin`: metres beyond the model's torso length and the arms'
/// reach (range_tracker_options::lower_body_margin, default 0.04); < 0 disables the cut.
/// Returns an empty image when nothing is cut: the cut is disabled, no pixel is in the
/// region, or the pose's neck or torso end is not in front of the camera.
[[nodiscard]] inline image<float> cut_lower_body(
    image_view<const float> depth, const pinhole_camera& camera, const upper_body_pose& pose,
    const body_shape& shape, double margin,
    lower_body_band band_kind = lower_body_band::spare_hanging_hands) {
  if (margin < 0) return {};
  const point3d neck = pose.lower_neck;
  const point3d axis =
      pose.pelvis_offset.norm() > 0 ? point3d(pose.pelvis_offset.normalized()) : point3d::UnitY();
  const point3d end = neck + (shape.torso_length + margin) * axis;
  const double reach =
      std::max(0.0, pose.shoulder_drop) + shape.upper_arm_length + shape.forearm_length + margin;
  const point3d reach_end = neck + std::max(reach, shape.torso_length + margin) * axis;
  if (!(neck.z() > 0 && end.z() > 0 && reach_end.z() > 0)) return {};
  const point2d a = camera.project(neck), b = camera.project(end);
  const point2d dir = (b - a).norm() > 0 ? point2d((b - a).normalized()) : point2d(0, 1);
  const point2d across(-dir.y(), dir.x());
  const double limit = (b - a).norm();
  const double reach_limit =
      std::max((camera.project(reach_end) - a).dot(dir), camera.fy * reach / neck.z());
  const double band =
      band_kind == lower_body_band::torso_width
          ? 0.5 * shape.torso_width
          : std::min(0.5 * shape.torso_width, 0.5 * (shape.shoulder_width - shape.forearm_width));
  const double half_width = camera.fx * std::max(0.0, band) / end.z();
  image<float> out = to_image(depth);
  bool cut = false;
  for (index_t y = 0; y < depth.height(); ++y)
    for (index_t x = 0; x < depth.width(); ++x) {
      const point2d q = point2d(static_cast<double>(x), static_cast<double>(y)) - a;
      const double along = q.dot(dir);
      if ((along > limit && std::abs(q.dot(across)) < half_width) || along > reach_limit) {
        out(y, x) = 0.0f;
        cut = true;
      }
    }
  if (!cut) return {};
  return out;
}

}  // namespace articulate
