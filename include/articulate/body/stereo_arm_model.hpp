#pragma once
// The 11-degree-of-freedom upper-body model of the stereo arm tracker (thesis sec. 6.3.2,
// Fig. 6.5): two arms hanging from shoulders anchored at the 3-D head, parameterised by
// three lengths (upper arm, forearm, shoulder width) and two directions per limb
// (upper arm and forearm of each arm, two angles each): 3 + 4 x 2 = 11 numbers.
//
// The subject is assumed upright and facing the camera (sec. 6.1), so the torso is not
// part of the state: the lower neck sits a fixed distance below the head centre, the
// shoulders a fixed drop below it, half the shoulder width to each side along the
// camera's x axis. Camera coordinates: +x right, +y down, +z forward (core/camera.hpp);
// the subject's left arm is on the camera's +x side.
//
// A limb direction is (elevation e, azimuth a) with side s = +1 (left) or -1 (right):
//   d = (s sin e cos a, cos e, -sin e sin a)
// e = 0 hangs straight down, pi/2 is horizontal, pi straight up; a = 0 points outward in
// the image plane, pi/2 toward the camera, pi across the body. The forearm's direction
// is absolute (not relative to the upper arm), so each limb has its own two angles.
//
// The fixtures of sec. 6.3.2 are points spaced evenly along each limb; the objective
// (estimators/stereo_arm_tracker_policies.hpp) counts the non-torso points near them.

#include <articulate/core/coordinates.hpp>
#include <articulate/core/error.hpp>
#include <articulate/core/joints.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <span>
#include <string_view>
#include <vector>

namespace articulate {

/// The number of model parameters (Fig. 6.5).
inline constexpr Eigen::Index stereo_arm_dof = 11;

/// The model state: lengths in metres, angles in radians, indexed by stereo_arm_parameter.
using stereo_arm_state = Eigen::Matrix<double, stereo_arm_dof, 1>;

/// Indices into stereo_arm_state. The left arm's four angles, then the right arm's.
enum stereo_arm_parameter : Eigen::Index {
  upper_arm_length = 0,  ///< shoulder to elbow, metres
  forearm_length = 1,    ///< elbow to the hand joint (the middle of the hand), metres
  shoulder_width = 2,    ///< between the shoulder joints, metres
  left_upper_elevation = 3,
  left_upper_azimuth = 4,
  left_fore_elevation = 5,
  left_fore_azimuth = 6,
  right_upper_elevation = 7,
  right_upper_azimuth = 8,
  right_fore_elevation = 9,
  right_fore_azimuth = 10,
};

/// The fixed proportions that place the model at the head. Metres; defaults are an
/// average adult (the simulator's subject A: a 0.23 m head on a 0.08 m neck, shoulders
/// 0.04 m below the lower neck); each in [0, 1].
struct stereo_arm_geometry {
  /// top_head above the head centre: default 0.115 (half a 0.23 m head).
  double head_centre_to_top = 0.115;
  /// lower_neck below the head centre: default 0.195 (half the head plus the neck).
  double head_centre_to_neck = 0.195;
  /// The shoulder joints below the lower neck: default 0.04.
  double shoulder_drop = 0.04;

  void validate(std::string_view where = "articulate::stereo_arm_geometry") const {
    for (const auto& [name, v] : {std::pair{"head_centre_to_top", head_centre_to_top},
                                  std::pair{"head_centre_to_neck", head_centre_to_neck},
                                  std::pair{"shoulder_drop", shoulder_drop}})
      require(std::isfinite(v) && v >= 0 && v <= 1, where, name, "must be in [0, 1] m", v);
  }
};

/// The box of valid states. Lengths: an adult population (upper arm 0.22-0.38 m, elbow
/// to mid-hand 0.28-0.48 m, shoulders 0.26-0.46 m apart). Elevations [0, pi]; azimuths
/// [-pi/4, pi] (an arm reaches behind the body only a little).
struct stereo_arm_bounds {
  stereo_arm_state lo = make_lo();
  stereo_arm_state hi = make_hi();

  [[nodiscard]] static stereo_arm_state make_lo() {
    stereo_arm_state s;
    s << 0.22, 0.28, 0.26, 0, -std::numbers::pi / 4, 0, -std::numbers::pi / 4, 0,
        -std::numbers::pi / 4, 0, -std::numbers::pi / 4;
    return s;
  }
  [[nodiscard]] static stereo_arm_state make_hi() {
    stereo_arm_state s;
    const double pi = std::numbers::pi;
    s << 0.38, 0.48, 0.46, pi, pi, pi, pi, pi, pi, pi, pi;
    return s;
  }

  /// Throws naming "bounds" unless every lo <= hi, finite, and lengths > 0.
  void validate(std::string_view where = "articulate::stereo_arm_bounds") const {
    for (Eigen::Index i = 0; i < stereo_arm_dof; ++i)
      require(std::isfinite(lo[i]) && std::isfinite(hi[i]) && lo[i] <= hi[i], where, "bounds",
              "must be finite with lo <= hi in every coordinate", i);
    for (Eigen::Index i = 0; i < 3; ++i)
      require(lo[i] > 0, where, "bounds", "must keep lengths > 0", lo[i]);
  }

  /// The state moved into the box (each coordinate clamped).
  [[nodiscard]] stereo_arm_state clamp(const stereo_arm_state& s) const {
    return s.cwiseMax(lo).cwiseMin(hi);
  }
  [[nodiscard]] bool contains(const stereo_arm_state& s) const {
    return (s.array() >= lo.array()).all() && (s.array() <= hi.array()).all();
  }
  /// The middle of the box: the starting lengths of generated postures.
  [[nodiscard]] stereo_arm_state centre() const { return 0.5 * (lo + hi); }
};

/// The unit direction of a limb (see the header comment). side: +1 left, -1 right.
[[nodiscard]] inline Eigen::Vector3d stereo_limb_direction(double elevation, double azimuth,
                                                           double side) noexcept {
  const double se = std::sin(elevation);
  return {side * se * std::cos(azimuth), std::cos(elevation), -se * std::sin(azimuth)};
}

/// The model's joints in camera coordinates (metres) for a head centre (the head's
/// axis, camera coordinates). The shoulders lie on a line through the lower neck turned
/// by torso_yaw radians about the vertical axis (0: parallel to the image plane, the
/// thesis's upright user facing the camera; positive: the left shoulder, +x, farther).
/// Pelvis is NaN: the model has none. Throws invalid_argument naming torso_yaw when it
/// is not finite.
[[nodiscard]] inline joint_positions stereo_arm_joints(const stereo_arm_state& s,
                                                       const point3d& head_centre,
                                                       const stereo_arm_geometry& g = {},
                                                       double torso_yaw = 0) {
  require(std::isfinite(torso_yaw), "articulate::stereo_arm_joints", "torso_yaw", "must be finite",
          torso_yaw);
  joint_positions j;
  const Eigen::Vector3d down(0, 1, 0);
  j[index_of(joint::top_head)] = head_centre - g.head_centre_to_top * down;
  const Eigen::Vector3d neck = head_centre + g.head_centre_to_neck * down;
  j[index_of(joint::lower_neck)] = neck;
  j[index_of(joint::pelvis)] = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  const joint shoulders[2] = {joint::shoulder_l, joint::shoulder_r};
  const joint elbows[2] = {joint::elbow_l, joint::elbow_r};
  const joint hands[2] = {joint::hand_l, joint::hand_r};
  for (int arm = 0; arm < 2; ++arm) {
    const double side = arm == 0 ? 1.0 : -1.0;
    const Eigen::Index base = arm == 0 ? left_upper_elevation : right_upper_elevation;
    const double half = side * 0.5 * s[shoulder_width];
    const Eigen::Vector3d shoulder =
        neck +
        Eigen::Vector3d(half * std::cos(torso_yaw), g.shoulder_drop, half * std::sin(torso_yaw));
    const Eigen::Vector3d elbow =
        shoulder + s[upper_arm_length] * stereo_limb_direction(s[base], s[base + 1], side);
    const Eigen::Vector3d hand =
        elbow + s[forearm_length] * stereo_limb_direction(s[base + 2], s[base + 3], side);
    j[index_of(shoulders[arm])] = shoulder;
    j[index_of(elbows[arm])] = elbow;
    j[index_of(hands[arm])] = hand;
  }
  return j;
}

/// Fills `out` (size 4 * per_limb) with the fixtures: per_limb points on each limb at
/// t = k / per_limb, k = 1 .. per_limb, of the way from its proximal joint (so the elbow
/// and the hand are fixtures, the shoulder, inside the torso box, is not). Order: left
/// upper arm, left forearm, right upper arm, right forearm. Throws naming "out" for a
/// wrong size or per_limb == 0.
inline void stereo_arm_fixtures(const joint_positions& j, std::size_t per_limb,
                                std::span<point3d> out) {
  require(per_limb >= 1 && out.size() == 4 * per_limb, "articulate::stereo_arm_fixtures", "out",
          "must hold 4 * per_limb points, per_limb >= 1", out.size());
  const std::array<std::pair<joint, joint>, 4> limbs = {
      std::pair{joint::shoulder_l, joint::elbow_l}, std::pair{joint::elbow_l, joint::hand_l},
      std::pair{joint::shoulder_r, joint::elbow_r}, std::pair{joint::elbow_r, joint::hand_r}};
  std::size_t i = 0;
  for (const auto& [from, to] : limbs) {
    const point3d a = j[index_of(from)], b = j[index_of(to)];
    for (std::size_t k = 1; k <= per_limb; ++k)
      out[i++] = a + (static_cast<double>(k) / static_cast<double>(per_limb)) * (b - a);
  }
}

namespace detail {
/// The radical inverse of i in a prime base (the Halton sequence's coordinate).
[[nodiscard]] inline double radical_inverse(std::size_t i, std::size_t base) noexcept {
  double f = 1.0, r = 0.0;
  while (i > 0) {
    f /= static_cast<double>(base);
    r += f * static_cast<double>(i % base);
    i /= base;
  }
  return r;
}
}  // namespace detail

/// The predefined postures of sec. 6.3.3 (Fig. 6.6; the thesis uses 200): posture 0 has
/// both arms hanging (every elevation 0.15 rad, azimuth 0); posture k >= 1 takes its
/// eight angles from point k of the 8-dimensional Halton sequence (bases 2, 3, 5, 7, 11,
/// 13, 17, 19) scaled to the bounds, so both arms sweep the whole range of shoulder and
/// elbow angles evenly and each arm alone sees `count` distinct postures. Lengths are
/// the middle of the bounds. Deterministic. Throws naming "count" for 0.
[[nodiscard]] inline std::vector<stereo_arm_state> stereo_arm_postures(
    std::size_t count = 200, const stereo_arm_bounds& bounds = {}) {
  require(count >= 1, "articulate::stereo_arm_postures", "count", "must be >= 1", count);
  bounds.validate("articulate::stereo_arm_postures");
  constexpr std::array<std::size_t, 8> primes = {2, 3, 5, 7, 11, 13, 17, 19};
  std::vector<stereo_arm_state> out;
  out.reserve(count);
  stereo_arm_state rest = bounds.centre();
  for (Eigen::Index i = left_upper_elevation; i < stereo_arm_dof; ++i)
    rest[i] = (i - left_upper_elevation) % 2 == 0 ? 0.15 : 0.0;
  out.push_back(bounds.clamp(rest));
  for (std::size_t k = 1; k < count; ++k) {
    stereo_arm_state s = bounds.centre();
    for (std::size_t d = 0; d < primes.size(); ++d) {
      const auto i = static_cast<Eigen::Index>(d) + left_upper_elevation;
      s[i] = bounds.lo[i] + detail::radical_inverse(k, primes[d]) * (bounds.hi[i] - bounds.lo[i]);
    }
    out.push_back(s);
  }
  return out;
}

}  // namespace articulate
