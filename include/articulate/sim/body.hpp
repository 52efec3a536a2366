#pragma once
// The synthetic person: a subject's shape (limb lengths and widths, head and torso size),
// a pose given as joint angles, forward kinematics to the nine joints of core/joints.hpp
// (those of joints.csv), and the smooth solids (primitives.hpp) that make up the visible
// body.
//
// Shape. Chapter 8 estimates per-subject lengths L and widths W (Fig. 8.1) and shows that
// tracking depends on them (Fig. 8.4: subjects D and E differ most from the others). The
// five presets A-E below span that range: A average, B and C close to it, D very slender
// and tall, E broad and heavy. Lengths follow anthropometric proportions and the range of
// limb lengths of the UTKinect-Action3D skeletons (Xia, Chen and Aggarwal, CVPR
// Workshops 2012).
//
// Frames. The body frame has x toward the subject's left, y up and z toward the
// subject's front, origin at the pelvis joint. A subject facing the camera (yaw 0) has
// body x = camera x, body y = -camera y, body z = -camera z (camera.hpp: +y down, +z
// forward), so the subject's left hand appears on the right of the image.

#include <articulate/core/error.hpp>
#include <articulate/core/joints.hpp>
#include <articulate/sim/primitives.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <cstdint>
#include <string_view>
#include <vector>

namespace articulate::sim {

/// A subject's body dimensions in metres. Radii are half widths. Every field is in metres
/// with range (0, 3), except shoulder_drop, in [0, torso_length) (validate() checks
/// both); the defaults are subject A, an average adult.
struct subject_shape {
  double torso_length = 0.50;      ///< pelvis joint to lower neck
  double shoulder_width = 0.36;    ///< between the shoulder joints
  double shoulder_drop = 0.04;     ///< shoulders below the lower neck
  double torso_half_width = 0.16;  ///< chest half width (x)
  double torso_half_depth = 0.10;  ///< chest half depth (z)
  double neck_length = 0.08;       ///< lower neck to the base of the head
  double neck_radius = 0.05;
  double head_height = 0.23;  ///< base of the head to the top of the head
  double head_half_width = 0.08;
  double head_half_depth = 0.10;
  double upper_arm_length = 0.29;   ///< shoulder to elbow
  double upper_arm_radius = 0.050;  ///< at the shoulder
  double elbow_radius = 0.040;
  double forearm_length = 0.26;  ///< elbow to wrist
  double wrist_radius = 0.030;
  double hand_length = 0.18;  ///< wrist to finger tips
  double hand_half_width = 0.045;
  double hand_half_thickness = 0.02;
  double hip_half_width = 0.15;
  double leg_length = 0.90;  ///< hip to sole
  double thigh_radius = 0.075;
  double ankle_radius = 0.045;

  /// Throws articulate::invalid_argument naming the first field that is not finite and > 0,
  /// or an impossible combination (limbs thinner at the shoulder than the elbow is fine;
  /// a torso narrower than the shoulders' radius is not).
  void validate(std::string_view where = "articulate::sim::subject_shape") const {
    const std::pair<const char*, double> fields[] = {{"torso_length", torso_length},
                                                     {"shoulder_width", shoulder_width},
                                                     {"torso_half_width", torso_half_width},
                                                     {"torso_half_depth", torso_half_depth},
                                                     {"neck_length", neck_length},
                                                     {"neck_radius", neck_radius},
                                                     {"head_height", head_height},
                                                     {"head_half_width", head_half_width},
                                                     {"head_half_depth", head_half_depth},
                                                     {"upper_arm_length", upper_arm_length},
                                                     {"upper_arm_radius", upper_arm_radius},
                                                     {"elbow_radius", elbow_radius},
                                                     {"forearm_length", forearm_length},
                                                     {"wrist_radius", wrist_radius},
                                                     {"hand_length", hand_length},
                                                     {"hand_half_width", hand_half_width},
                                                     {"hand_half_thickness", hand_half_thickness},
                                                     {"hip_half_width", hip_half_width},
                                                     {"leg_length", leg_length},
                                                     {"thigh_radius", thigh_radius},
                                                     {"ankle_radius", ankle_radius}};
    for (const auto& [name, value] : fields)
      require(std::isfinite(value) && value > 0 && value < 3, where, name,
              "must be finite, > 0 and < 3 m", value);
    require(std::isfinite(shoulder_drop) && shoulder_drop >= 0 && shoulder_drop < torso_length,
            where, "shoulder_drop", "must be in [0, torso_length)", shoulder_drop);
  }
};

/// The five subjects of the bundled data, shaped like the thesis's A-E (sec. 8.3).
/// 'A' average, 'B' slightly smaller, 'C' slightly taller, 'D' very slender and tall,
/// 'E' broad and heavy. Throws naming `name` for any other letter.
[[nodiscard]] inline subject_shape subject(char name) {
  subject_shape s;  // A: the defaults
  switch (name) {
    case 'A':
      break;
    case 'B':
      s.torso_length = 0.47;
      s.shoulder_width = 0.33;
      s.torso_half_width = 0.15;
      s.torso_half_depth = 0.095;
      s.upper_arm_length = 0.27;
      s.forearm_length = 0.245;
      s.hand_length = 0.17;
      s.head_height = 0.22;
      s.leg_length = 0.85;
      break;
    case 'C':
      s.torso_length = 0.53;
      s.shoulder_width = 0.38;
      s.torso_half_width = 0.165;
      s.upper_arm_length = 0.31;
      s.forearm_length = 0.27;
      s.upper_arm_radius = 0.052;
      s.hand_length = 0.19;
      s.leg_length = 0.95;
      break;
    case 'D':  // very slender and tall
      s.torso_length = 0.56;
      s.shoulder_width = 0.31;
      s.torso_half_width = 0.12;
      s.torso_half_depth = 0.075;
      s.neck_radius = 0.04;
      s.head_half_width = 0.072;
      s.head_half_depth = 0.092;
      s.upper_arm_length = 0.33;
      s.upper_arm_radius = 0.034;
      s.elbow_radius = 0.028;
      s.forearm_length = 0.29;
      s.wrist_radius = 0.022;
      s.hand_length = 0.19;
      s.hand_half_width = 0.038;
      s.hip_half_width = 0.12;
      s.leg_length = 1.0;
      s.thigh_radius = 0.055;
      s.ankle_radius = 0.035;
      break;
    case 'E':  // broad and heavy
      s.torso_length = 0.48;
      s.shoulder_width = 0.42;
      s.torso_half_width = 0.22;
      s.torso_half_depth = 0.15;
      s.neck_radius = 0.065;
      s.head_half_width = 0.09;
      s.head_half_depth = 0.11;
      s.upper_arm_length = 0.28;
      s.upper_arm_radius = 0.070;
      s.elbow_radius = 0.055;
      s.forearm_length = 0.25;
      s.wrist_radius = 0.040;
      s.hand_half_width = 0.05;
      s.hand_half_thickness = 0.025;
      s.hip_half_width = 0.19;
      s.leg_length = 0.86;
      s.thigh_radius = 0.10;
      s.ankle_radius = 0.055;
      break;
    default:
      throw_invalid_argument("articulate::sim::subject", "name", "must be one of A, B, C, D, E",
                             name);
  }
  return s;
}

/// The direction of a limb segment relative to the torso, as two angles: `elevation`
/// from hanging straight down (0) through horizontal (pi/2) to straight up (pi), and
/// `azimuth` from pointing out to the side (0) to pointing forward (pi/2) or across
/// the body (> pi/2).
struct limb_direction {
  double elevation = 0;
  double azimuth = 0;
};

/// One arm's joint angles: the upper arm's and the forearm's directions (the hand
/// continues the forearm).
struct arm_angles {
  limb_direction upper;
  limb_direction fore;
};

/// The whole body's pose. Angles in radians.
struct body_pose {
  Eigen::Vector3d pelvis = Eigen::Vector3d(0, 0.2, 2.5);  ///< pelvis joint, camera frame
  double yaw = 0;        ///< turn about the vertical axis (positive: the left shoulder moves back)
  double lean = 0;       ///< torso bend forward (toward the camera when facing it)
  double side_bend = 0;  ///< torso bend toward the subject's left
  double twist = 0;      ///< torso rotation about its own axis relative to the hips
  double head_tilt = 0;  ///< head nod forward
  arm_angles left, right;
  double leg_swing = 0;  ///< left thigh forward by this angle, right thigh backward (walking)
};

/// Unit direction in the torso frame of a limb on side +1 (left) or -1 (right).
[[nodiscard]] inline Eigen::Vector3d limb_vector(const limb_direction& d, double side) {
  const double s = std::sin(d.elevation);
  return Eigen::Vector3d(side * s * std::cos(d.azimuth), -std::cos(d.elevation),
                         s * std::sin(d.azimuth));
}

/// Joint positions and the frames the solids are attached to.
struct body_skeleton {
  joint_positions joints{};         ///< camera frame, metres
  Eigen::Matrix3d torso_to_camera;  ///< torso frame -> camera frame rotation
  Eigen::Matrix3d hips_to_camera;   ///< hips frame -> camera frame rotation
  Eigen::Matrix3d head_to_camera;
  std::array<Eigen::Vector3d, 2> wrist{};  ///< left, right
  std::array<Eigen::Vector3d, 2> hip{};    ///< left, right hip joints
  std::array<Eigen::Vector3d, 2> knee{};
  std::array<Eigen::Vector3d, 2> ankle{};
};

/// Forward kinematics. The hand joint is the centre of the hand (half a hand length
/// beyond the wrist), where a detector of hand blobs would put it.
[[nodiscard]] inline body_skeleton pose_skeleton(const subject_shape& s, const body_pose& p) {
  using Eigen::AngleAxisd;
  using Eigen::Vector3d;
  // body frame (x left, y up, z front) -> camera frame (x right, y down, z forward)
  const Eigen::Matrix3d body_to_camera = Eigen::Vector3d(1, -1, -1).asDiagonal();
  const Eigen::Matrix3d hips =
      body_to_camera * AngleAxisd(p.yaw, Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Matrix3d torso =
      hips * (AngleAxisd(p.side_bend, -Vector3d::UnitZ()) * AngleAxisd(p.lean, Vector3d::UnitX()) *
              AngleAxisd(p.twist, Vector3d::UnitY()))
                 .toRotationMatrix();
  const Eigen::Matrix3d head =
      torso * AngleAxisd(p.head_tilt, Vector3d::UnitX()).toRotationMatrix();
  body_skeleton k;
  k.torso_to_camera = torso;
  k.hips_to_camera = hips;
  k.head_to_camera = head;
  auto& j = k.joints;
  j[index_of(joint::pelvis)] = p.pelvis;
  const Vector3d neck = p.pelvis + torso * Vector3d(0, s.torso_length, 0);
  j[index_of(joint::lower_neck)] = neck;
  j[index_of(joint::top_head)] = neck + head * Vector3d(0, s.neck_length + s.head_height, 0);
  const arm_angles* arms[2] = {&p.left, &p.right};
  const joint shoulders[2] = {joint::shoulder_l, joint::shoulder_r};
  const joint elbows[2] = {joint::elbow_l, joint::elbow_r};
  const joint hands[2] = {joint::hand_l, joint::hand_r};
  for (int i = 0; i < 2; ++i) {
    const double side = i == 0 ? 1.0 : -1.0;
    const Vector3d shoulder = p.pelvis + torso * Vector3d(side * 0.5 * s.shoulder_width,
                                                          s.torso_length - s.shoulder_drop, 0);
    const Vector3d elbow =
        shoulder + s.upper_arm_length * (torso * limb_vector(arms[i]->upper, side));
    const Vector3d fore = torso * limb_vector(arms[i]->fore, side);
    const auto ui = static_cast<std::size_t>(i);
    k.wrist[ui] = elbow + s.forearm_length * fore;
    j[index_of(shoulders[i])] = shoulder;
    j[index_of(elbows[i])] = elbow;
    j[index_of(hands[i])] = k.wrist[ui] + 0.5 * s.hand_length * fore;
    // Legs hang from the hips and swing for walking; the knee bends a little on the back swing.
    const double swing = side * p.leg_swing;
    const Vector3d hip = p.pelvis + hips * Vector3d(side * s.hip_half_width * 0.6, -0.05, 0);
    const Vector3d thigh(0, -std::cos(swing), std::sin(swing));
    const double knee_bend = std::max(0.0, -swing) * 0.8;
    const Vector3d shank(0, -std::cos(swing - knee_bend), std::sin(swing - knee_bend));
    k.hip[ui] = hip;
    k.knee[ui] = hip + 0.5 * s.leg_length * (hips * thigh);
    k.ankle[ui] = k.knee[ui] + 0.45 * s.leg_length * (hips * shank);
  }
  return k;
}

/// What a surface is made of; the sensors map it to reflectivity and colour.
enum class material : std::uint8_t {
  none,
  skin,
  shirt,
  trousers,
  hair,
  wall,
  floor,
  furniture,
  clutter
};

/// Body part labels (0 = not the body) for ideal label images and tests.
enum class body_part : std::uint8_t {
  none,
  head,
  neck,
  torso,
  upper_arm_l,
  upper_arm_r,
  forearm_l,
  forearm_r,
  hand_l,
  hand_r,
  hips,
  leg_l,
  leg_r
};

/// A ball containing a solid, for rejecting rays cheaply before the exact test.
[[nodiscard]] inline sphere bounding_sphere(const round_cone& c) {
  const double half = 0.5 * (c.b - c.a).norm();
  return sphere{0.5 * (c.a + c.b), half + std::max(c.radius_a, c.radius_b)};
}
[[nodiscard]] inline sphere bounding_sphere(const ellipsoid& e) {
  return sphere{e.centre, e.radii.maxCoeff()};
}
[[nodiscard]] inline sphere bounding_sphere(const oriented_box& b) {
  return sphere{b.centre, b.half.norm()};
}

/// True when the ray's line misses the ball (no square root: the discriminant's sign).
[[nodiscard]] inline bool line_misses(const sphere& s, const ray& r) {
  const Eigen::Vector3d m = r.origin - s.centre;
  const double h = m.dot(r.direction);
  return h * h - r.direction.squaredNorm() * (m.squaredNorm() - s.radius * s.radius) < 0;
}

/// A solid of the scene with its surface description and bounding ball.
template <class Solid>
struct tagged {
  Solid solid;
  material what = material::none;
  body_part part = body_part::none;
  sphere bound = bounding_sphere(solid);
};

/// The solids of a posed body.
struct body_solids {
  std::vector<tagged<round_cone>> cones;
  std::vector<tagged<ellipsoid>> ellipsoids;
  sphere bound;  ///< contains every solid (for quick rejection)
  Eigen::Matrix3d head_axes = Eigen::Matrix3d::Identity();  ///< head frame (x left, y up, z front)
};

/// The body as smooth solids: tapered capsules for the limbs and neck, ellipsoids for the
/// head, chest, hips and hands. `long_sleeves` decides whether forearms are shirt or skin.
[[nodiscard]] inline body_solids pose_solids(const subject_shape& s, const body_skeleton& k,
                                             bool long_sleeves = false) {
  using Eigen::Vector3d;
  body_solids b;
  b.head_axes = k.head_to_camera;
  const auto& j = k.joints;
  const Vector3d pelvis = j[index_of(joint::pelvis)], neck = j[index_of(joint::lower_neck)];
  // Chest: an ellipsoid from just above the pelvis to the shoulders.
  const Vector3d up = k.torso_to_camera.col(1);
  b.ellipsoids.push_back(
      {{0.5 * (pelvis + neck) + 0.02 * up, k.torso_to_camera,
        Vector3d(s.torso_half_width, 0.5 * s.torso_length + 0.04, s.torso_half_depth)},
       material::shirt,
       body_part::torso});
  // Shoulder girdle: a capsule between the shoulders gives the torso square shoulders.
  const Vector3d sl = j[index_of(joint::shoulder_l)], sr = j[index_of(joint::shoulder_r)];
  b.cones.push_back(
      {{sl - 0.01 * up, sr - 0.01 * up, s.upper_arm_radius * 1.05, s.upper_arm_radius * 1.05},
       material::shirt,
       body_part::torso});
  // Hips: a flatter ellipsoid around the pelvis joint.
  b.ellipsoids.push_back({{pelvis - 0.03 * k.hips_to_camera.col(1), k.hips_to_camera,
                           Vector3d(s.hip_half_width, 0.12, 0.85 * s.torso_half_depth + 0.01)},
                          material::trousers,
                          body_part::hips});
  // Neck and head (the head ellipsoid spans the base to the top of the head).
  const Vector3d head_up = k.head_to_camera.col(1);
  const Vector3d head_base = neck + s.neck_length * head_up;
  b.cones.push_back(
      {{neck - 0.02 * head_up, head_base + 0.03 * head_up, s.neck_radius, s.neck_radius * 0.95},
       material::skin,
       body_part::neck});
  b.ellipsoids.push_back({{head_base + 0.5 * s.head_height * head_up, k.head_to_camera,
                           Vector3d(s.head_half_width, 0.5 * s.head_height, s.head_half_depth)},
                          material::skin,
                          body_part::head});
  const joint shoulders[2] = {joint::shoulder_l, joint::shoulder_r};
  const joint elbows[2] = {joint::elbow_l, joint::elbow_r};
  const joint hands[2] = {joint::hand_l, joint::hand_r};
  const body_part uppers[2] = {body_part::upper_arm_l, body_part::upper_arm_r};
  const body_part fores[2] = {body_part::forearm_l, body_part::forearm_r};
  const body_part hand_parts[2] = {body_part::hand_l, body_part::hand_r};
  const body_part legs[2] = {body_part::leg_l, body_part::leg_r};
  for (std::size_t i = 0; i < 2; ++i) {
    const Vector3d sh = j[index_of(shoulders[i])], el = j[index_of(elbows[i])];
    const Vector3d hand = j[index_of(hands[i])];
    b.cones.push_back({{sh, el, s.upper_arm_radius, s.elbow_radius}, material::shirt, uppers[i]});
    b.cones.push_back({{el, k.wrist[i], s.elbow_radius * 0.95, s.wrist_radius},
                       long_sleeves ? material::shirt : material::skin,
                       fores[i]});
    // Hand: a flat ellipsoid along the forearm, palm facing the body's midline.
    Eigen::Matrix3d frame;
    Vector3d along = hand - k.wrist[i];
    along = along.norm() > 0 ? Vector3d(along.normalized()) : Vector3d(0, 1, 0);
    Vector3d across = along.cross(k.torso_to_camera.col(2));
    if (across.norm() < 1e-6) across = along.cross(k.torso_to_camera.col(0));
    across.normalize();
    frame.col(0) = along.cross(across);  // thickness
    frame.col(1) = along;
    frame.col(2) = across;
    b.ellipsoids.push_back(
        {{hand, frame, Vector3d(s.hand_half_thickness, 0.5 * s.hand_length, s.hand_half_width)},
         material::skin,
         hand_parts[i]});
    b.cones.push_back(
        {{k.hip[i], k.knee[i], s.thigh_radius, 0.7 * s.thigh_radius}, material::trousers, legs[i]});
    b.cones.push_back({{k.knee[i], k.ankle[i], 0.68 * s.thigh_radius, s.ankle_radius},
                       material::trousers,
                       legs[i]});
  }
  // Bounding ball around all joints and limb ends, padded by the largest radius.
  Vector3d lo = pelvis, hi = pelvis;
  auto grow = [&](const Vector3d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  for (const auto& p : j) grow(p);
  for (std::size_t i = 0; i < 2; ++i) {
    grow(k.ankle[i]);
    grow(k.wrist[i]);
  }
  const double pad = std::max({s.torso_half_width, s.torso_half_depth, s.hip_half_width,
                               s.head_half_depth, s.hand_length, s.thigh_radius}) +
                     0.05;
  b.bound = sphere{0.5 * (lo + hi), 0.5 * (hi - lo).norm() + pad};
  return b;
}

}  // namespace articulate::sim
