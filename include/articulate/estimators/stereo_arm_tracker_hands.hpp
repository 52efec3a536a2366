#pragma once
// Data-driven arm proposals for the chapter-6 stereo arm tracker (not in the thesis): the
// non-torso points farthest from a shoulder are taken as hand candidates, and inverse
// kinematics of the arm model (body/stereo_arm_model.hpp) turns each into arm angles the
// tracker adds to the APF's initial particles (stereo_hand_proposal_options).
//
// Why: the count of sec. 6.3.2 rewards a limb only for the points its fixtures reach, so
// a forearm that moved farther between frames than the APF's diffusion follows (waving)
// is found again only when a posture or a random jump happens to lie near it. An arm's
// hand is, far more often than not, the arm's point farthest from its shoulder, and the
// points say where that is on every frame.
//
//   std::vector<point3d> hands =
//       extremal_hand_points(points, camera, shoulder, midline_x, side, o);
//   for (const point3d& h : hands)
//     for (std::size_t k = 0; k < o.swivels; ++k)
//       arms.push_back(stereo_arm_ik(shoulder, h, upper, fore, side, k, o.swivels));

#include <articulate/body/stereo_arm_model.hpp>
#include <articulate/core/camera.hpp>
#include <articulate/core/error.hpp>
#include <articulate/detect/non_torso_points.hpp>
#include <articulate/estimators/stereo_arm_tracker_options.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <string_view>
#include <utility>
#include <vector>

namespace articulate {

/// One arm's four angles (upper-arm elevation and azimuth, forearm elevation and azimuth,
/// the order of stereo_arm_state's arm segment).
using stereo_arm_angles = Eigen::Matrix<double, 4, 1>;

/// The (elevation, azimuth) of a unit limb direction d on side `side` (+1 left, -1 right),
/// the inverse of stereo_limb_direction: elevation acos(d.y) in [0, pi], azimuth
/// atan2(-d.z, side d.x) in (-pi, pi] (0 for a vertical limb, whose azimuth is free).
[[nodiscard]] inline Eigen::Vector2d stereo_limb_angles(const Eigen::Vector3d& d,
                                                        double side) noexcept {
  const double elevation = std::acos(std::clamp(d.y(), -1.0, 1.0));
  const double horizontal = std::hypot(d.x(), d.z());
  const double azimuth = horizontal > 1e-12 ? std::atan2(-d.z(), side * d.x()) : 0.0;
  return {elevation, azimuth};
}

/// The arm angles that put the hand of an arm with limbs `upper` and `fore` (metres, > 0)
/// hanging from `shoulder` at `hand` (camera coordinates), with the elbow at swivel
/// position k of `swivels` on the circle of elbows that reach it: the angle 2 pi k /
/// swivels about the shoulder-hand axis, k = 0 the elbow below the axis (gravity's
/// direction perpendicular to it), k increasing toward the arm's outer side. A hand
/// beyond reach is moved along the axis to the reachable range [|upper - fore|, upper +
/// fore] less 0.1 % (its middle when the limbs' lengths are so unequal that no such range
/// is left), so the arm points at it. The angles are not clamped into bounds. Throws
/// invalid_argument naming the parameter for a non-finite shoulder or hand, a length not
/// finite and > 0, a side other than +-1, no swivels or k >= swivels.
[[nodiscard]] inline stereo_arm_angles stereo_arm_ik(const point3d& shoulder, const point3d& hand,
                                                     double upper, double fore, double side,
                                                     std::size_t k, std::size_t swivels) {
  constexpr std::string_view where = "articulate::stereo_arm_ik";
  require(shoulder.allFinite(), where, "shoulder", "must be finite", shoulder.norm());
  require(hand.allFinite(), where, "hand", "must be finite", hand.norm());
  require_positive(upper, where, "upper");
  require_positive(fore, where, "fore");
  require(side == 1.0 || side == -1.0, where, "side", "must be +1 (left) or -1 (right)", side);
  require(swivels >= 1, where, "swivels", "must be >= 1", swivels);
  require(k < swivels, where, "k", "must be < swivels", k);
  const Eigen::Vector3d to_hand = hand - shoulder;
  const double length = to_hand.norm();
  const Eigen::Vector3d axis =
      length > 1e-9 ? Eigen::Vector3d(to_hand / length) : Eigen::Vector3d(0, 1, 0);
  const double shortest = std::abs(upper - fore), longest = upper + fore;
  const double lo = shortest + 1e-3 * longest, hi = longest - 1e-3 * longest;
  const double d = lo <= hi ? std::clamp(length, lo, hi) : 0.5 * (shortest + longest);
  // The elbow's circle: centre at distance a along the axis, radius r.
  const double a = (upper * upper - fore * fore + d * d) / (2 * d);
  const double r = std::sqrt(std::max(0.0, upper * upper - a * a));
  // Gravity perpendicular to the axis (or the arm's outward side for a vertical axis).
  Eigen::Vector3d down = Eigen::Vector3d(0, 1, 0) - axis.y() * axis;
  if (down.norm() < 1e-6) down = Eigen::Vector3d(side, 0, 0) - side * axis.x() * axis;
  down.normalize();
  Eigen::Vector3d out = axis.cross(down);
  if (out.x() * side < 0) out = -out;
  const double theta = 2 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(swivels);
  const Eigen::Vector3d elbow =
      shoulder + a * axis + r * (std::cos(theta) * down + std::sin(theta) * out);
  const Eigen::Vector3d target = shoulder + d * axis;
  const Eigen::Vector2d u = stereo_limb_angles((elbow - shoulder).normalized(), side);
  const Eigen::Vector3d forearm = target - elbow;
  const Eigen::Vector2d f = stereo_limb_angles(
      forearm.norm() > 1e-12 ? Eigen::Vector3d(forearm.normalized()) : Eigen::Vector3d(axis), side);
  stereo_arm_angles out_angles;
  out_angles << u.x(), u.y(), f.x(), f.y();
  return out_angles;
}

/// Hand candidates for the arm on side `side` (+1 left, -1 right) hanging from `shoulder`
/// (camera coordinates): the non-torso points (back-projected with `camera`) at least
/// o.min_reach and at most o.max_reach metres from the shoulder, no more than o.cross
/// metres across the body's midline (x of `midline_x`, toward the other arm), taken
/// greedily farthest from the shoulder first, each at least o.spacing metres from those
/// taken, at most o.candidates of them. Ties by the points' order. Empty when none
/// qualifies. Throws invalid_argument naming the parameter for invalid options
/// (stereo_hand_proposal_options::validate), a non-finite shoulder or midline_x, or a side
/// other than +-1.
[[nodiscard]] inline std::vector<point3d> extremal_hand_points(
    const non_torso_points& points, const pinhole_camera& camera, const point3d& shoulder,
    double midline_x, double side, const stereo_hand_proposal_options& o) {
  constexpr std::string_view where = "articulate::extremal_hand_points";
  o.validate(where);
  camera.validate(where);
  require(shoulder.allFinite(), where, "shoulder", "must be finite", shoulder.norm());
  require_finite(midline_x, where, "midline_x");
  require(side == 1.0 || side == -1.0, where, "side", "must be +1 (left) or -1 (right)", side);
  std::vector<std::pair<double, point3d>> reach;
  reach.reserve(points.size());
  for (const image_point& p : points.points()) {
    const point3d x = camera.back_project(p.u, p.v, p.z);
    if (side * (x.x() - midline_x) < -o.cross) continue;
    const double distance = (x - shoulder).norm();
    if (distance < o.min_reach || distance > o.max_reach) continue;
    reach.emplace_back(distance, x);
  }
  std::stable_sort(reach.begin(), reach.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<point3d> taken;
  for (const auto& [distance, x] : reach) {
    if (taken.size() >= o.candidates) break;
    const bool apart = std::all_of(taken.begin(), taken.end(),
                                   [&](const point3d& t) { return (t - x).norm() >= o.spacing; });
    if (apart) taken.push_back(x);
  }
  return taken;
}

}  // namespace articulate
