#pragma once
// The chapter-7 upper-body model (sec. 7.2, Fig. 7.1): a skeleton of 3-D joints in
// camera coordinates with fixed-width cylinders attached.
//
//  - hands, elbows, lower neck: 3-D positions in the camera frame;
//  - top of head and bottom of torso (pelvis): 3-D offsets from the lower neck
//    ("defined relative to the lower neck position", sec. 7.2);
//  - shoulders: relative to the lower neck through four numbers,
//      w      their separation (metres),
//      theta  the image-plane angle of the line through them (0 = along +x),
//      phi    its elevation out of the image plane (towards +z = away from camera),
//      d      the position of the line's midpoint along the neck -> pelvis line
//             (metres from the lower neck);
//    the left shoulder (subject's left, image right for a subject facing the camera)
//    is at mid + w/2 u, the right one at mid - w/2 u, u = (cos phi cos theta,
//    cos phi sin theta, sin phi).
//  - cylinders for head (top_head-lower_neck), torso (lower_neck-pelvis), upper arms
//    (shoulder-elbow) and forearms (elbow-hand) have fixed widths (body_shape) and
//    lengths that follow the joints.
//  - the torso, unlike the thesis' round one, is an elliptic cylinder: torso_width across
//    the shoulder line, torso_depth front to back, so a subject turned sideways shows its
//    narrow side (torso_section_seen). torso_depth = torso_width is the thesis' model.
//
// The flat parameter vector (25 numbers) is ordered by the parameter groups of the
// MCMC schedule of sec. 7.3.5: head/torso/shoulders, left arm, right arm. Chapter 8
// adds the widths to the state; body_shape::widths_vector gives them as a vector.

#include <articulate/core/error.hpp>
#include <articulate/core/joints.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>

namespace articulate {

/// Limb lengths and cylinder widths (diameters) of one subject, in metres (Fig. 8.1).
/// Widths are what the renderer draws; lengths are what the limb-length prior
/// (eq. 7.11) and chapter 8's shape estimation use. Defaults: an average adult.
/// Every field is in metres with range (0, inf), except shoulder_drop, in
/// [0, torso_length) (validate() checks both).
struct body_shape {
  double head_width = 0.18;
  double torso_width = 0.32;
  /// Chest depth, front to back: the torso's width seen in profile. Not a cylinder
  /// width of the thesis (its torso is round, torso_depth = torso_width).
  double torso_depth = 0.20;
  double upper_arm_width = 0.10;
  double forearm_width = 0.08;

  double head_length = 0.26;       ///< top_head - lower_neck
  double torso_length = 0.55;      ///< lower_neck - pelvis
  double shoulder_width = 0.36;    ///< shoulder_l - shoulder_r (w)
  double upper_arm_length = 0.29;  ///< shoulder - elbow
  double forearm_length = 0.28;    ///< elbow - hand
  /// d: the shoulder line's distance below the lower neck, along the torso. Not a length
  /// of the thesis's eq. 7.11; the prior holds d to it like a limb length (pose_prior.hpp).
  double shoulder_drop = 0.05;

  static constexpr std::size_t width_count = 4;

  /// The widths as a vector (head, torso, upper arm, forearm): chapter 8's state part.
  [[nodiscard]] Eigen::Vector4d widths_vector() const {
    return Eigen::Vector4d(head_width, torso_width, upper_arm_width, forearm_width);
  }
  void set_widths(const Eigen::Vector4d& v) {
    head_width = v[0];
    torso_width = v[1];
    upper_arm_width = v[2];
    forearm_width = v[3];
  }

  /// Throws articulate::invalid_argument naming the first width or length that is not
  /// finite and > 0, or shoulder_drop outside [0, torso_length).
  void validate(std::string_view where = "articulate::body_shape") const {
    const std::array<std::pair<std::string_view, double>, 10> fields = {{
        {"head_width", head_width},
        {"torso_width", torso_width},
        {"torso_depth", torso_depth},
        {"upper_arm_width", upper_arm_width},
        {"forearm_width", forearm_width},
        {"head_length", head_length},
        {"torso_length", torso_length},
        {"shoulder_width", shoulder_width},
        {"upper_arm_length", upper_arm_length},
        {"forearm_length", forearm_length},
    }};
    for (const auto& [name, value] : fields)
      require(std::isfinite(value) && value > 0, where, name, "must be finite and > 0", value);
    require(std::isfinite(shoulder_drop) && shoulder_drop >= 0 && shoulder_drop < torso_length,
            where, "shoulder_drop", "must be in [0, torso_length)", shoulder_drop);
  }
  friend bool operator==(const body_shape&, const body_shape&) = default;
};

/// The pose of sec. 7.2 (see the header comment for the parameterisation). Positions and
/// offsets are in metres in the camera frame, angles in radians; the defaults are a
/// subject 2 m in front of the camera, facing it, arms hanging slightly out. validate()
/// requires every parameter finite and shoulder_separation >= 0.
struct upper_body_pose {
  Eigen::Vector3d lower_neck{0, -0.3, 2.0};
  Eigen::Vector3d head_offset{0, -0.26, 0};   ///< top_head - lower_neck
  Eigen::Vector3d pelvis_offset{0, 0.55, 0};  ///< pelvis - lower_neck
  double shoulder_separation = 0.36;          ///< w
  double shoulder_theta = 0;                  ///< theta (radians)
  double shoulder_phi = 0;                    ///< phi (radians)
  double shoulder_drop = 0.05;                ///< d, metres from the neck towards the pelvis
  Eigen::Vector3d elbow_l{0.22, -0.02, 2.0};
  Eigen::Vector3d hand_l{0.25, 0.25, 1.95};
  Eigen::Vector3d elbow_r{-0.22, -0.02, 2.0};
  Eigen::Vector3d hand_r{-0.25, 0.25, 1.95};

  [[nodiscard]] Eigen::Vector3d top_head() const { return lower_neck + head_offset; }
  [[nodiscard]] Eigen::Vector3d pelvis() const { return lower_neck + pelvis_offset; }

  /// Unit direction from the right to the left shoulder.
  [[nodiscard]] Eigen::Vector3d shoulder_direction() const {
    const double cp = std::cos(shoulder_phi);
    return Eigen::Vector3d(cp * std::cos(shoulder_theta), cp * std::sin(shoulder_theta),
                           std::sin(shoulder_phi));
  }
  /// Midpoint of the shoulders: d along the neck -> pelvis line. A zero-length torso
  /// has no direction; the midpoint is then the lower neck.
  [[nodiscard]] Eigen::Vector3d shoulder_centre() const {
    const double n = pelvis_offset.norm();
    if (!(n > 0)) return lower_neck;
    return lower_neck + (shoulder_drop / n) * pelvis_offset;
  }
  [[nodiscard]] Eigen::Vector3d shoulder_l() const { return shoulders().first; }
  [[nodiscard]] Eigen::Vector3d shoulder_r() const { return shoulders().second; }
  /// (shoulder_l(), shoulder_r()), the line's trigonometry done once.
  [[nodiscard]] std::pair<Eigen::Vector3d, Eigen::Vector3d> shoulders() const {
    const Eigen::Vector3d centre = shoulder_centre(),
                          half = 0.5 * shoulder_separation * shoulder_direction();
    return {centre + half, centre - half};
  }

  /// The nine joints of core/joints.hpp.
  [[nodiscard]] joint_positions joints() const {
    joint_positions j;
    j[index_of(joint::top_head)] = top_head();
    j[index_of(joint::lower_neck)] = lower_neck;
    j[index_of(joint::pelvis)] = pelvis();
    std::tie(j[index_of(joint::shoulder_l)], j[index_of(joint::shoulder_r)]) = shoulders();
    j[index_of(joint::elbow_l)] = elbow_l;
    j[index_of(joint::elbow_r)] = elbow_r;
    j[index_of(joint::hand_l)] = hand_l;
    j[index_of(joint::hand_r)] = hand_r;
    return j;
  }

  /// d of the joints `j`: the projection of the shoulders' midpoint on the neck -> pelvis
  /// line, measured from the lower neck (0 for a torso without length).
  [[nodiscard]] static double shoulder_drop_of(const joint_positions& j) {
    const Eigen::Vector3d neck = j[index_of(joint::lower_neck)],
                          axis = j[index_of(joint::pelvis)] - neck;
    const double n = axis.norm();
    const Eigen::Vector3d mid =
        0.5 * (j[index_of(joint::shoulder_l)] + j[index_of(joint::shoulder_r)]);
    return n > 0 ? (mid - neck).dot(axis) / n : 0.0;
  }

  /// The pose whose joints are `j` (shoulders fitted: w = |l - r|, theta/phi from the
  /// direction r -> l, d = projection of their midpoint on the neck -> pelvis line).
  /// Exact inverse of joints() when the shoulder midpoint lies on that line.
  [[nodiscard]] static upper_body_pose from_joints(const joint_positions& j) {
    upper_body_pose p;
    p.lower_neck = j[index_of(joint::lower_neck)];
    p.head_offset = j[index_of(joint::top_head)] - p.lower_neck;
    p.pelvis_offset = j[index_of(joint::pelvis)] - p.lower_neck;
    const Eigen::Vector3d sl = j[index_of(joint::shoulder_l)], sr = j[index_of(joint::shoulder_r)];
    const Eigen::Vector3d u = sl - sr;
    p.shoulder_separation = u.norm();
    p.shoulder_theta = std::atan2(u.y(), u.x());
    p.shoulder_phi = std::atan2(u.z(), std::hypot(u.x(), u.y()));
    p.shoulder_drop = shoulder_drop_of(j);
    p.elbow_l = j[index_of(joint::elbow_l)];
    p.elbow_r = j[index_of(joint::elbow_r)];
    p.hand_l = j[index_of(joint::hand_l)];
    p.hand_r = j[index_of(joint::hand_r)];
    return p;
  }

  /// Throws articulate::invalid_argument naming the first non-finite parameter (or a
  /// negative shoulder separation).
  void validate(std::string_view where = "articulate::upper_body_pose") const {
    const std::array<std::pair<std::string_view, const Eigen::Vector3d*>, 7> points = {{
        {"lower_neck", &lower_neck},
        {"head_offset", &head_offset},
        {"pelvis_offset", &pelvis_offset},
        {"elbow_l", &elbow_l},
        {"hand_l", &hand_l},
        {"elbow_r", &elbow_r},
        {"hand_r", &hand_r},
    }};
    for (const auto& [name, p] : points)
      if (!p->allFinite())  // build the message only on failure: this runs per proposal
        throw_invalid_argument(
            where, name, "must be finite",
            std::to_string(p->x()) + "," + std::to_string(p->y()) + "," + std::to_string(p->z()));
    require(std::isfinite(shoulder_separation) && shoulder_separation >= 0, where,
            "shoulder_separation", "must be finite and >= 0", shoulder_separation);
    require_finite(shoulder_theta, where, "shoulder_theta");
    require_finite(shoulder_phi, where, "shoulder_phi");
    require_finite(shoulder_drop, where, "shoulder_drop");
  }
  friend bool operator==(const upper_body_pose&, const upper_body_pose&) = default;
};

/// A pose with the shape it is drawn with: what the renderer and likelihood consume.
struct upper_body {
  upper_body_pose pose;
  body_shape shape;

  void validate(std::string_view where = "articulate::upper_body") const {
    pose.validate(where);
    shape.validate(where);
  }
  friend bool operator==(const upper_body&, const upper_body&) = default;
};

// ---- flat parameter vector and the groups of the MCMC schedule (sec. 7.3.5) ----

inline constexpr std::size_t upper_body_parameter_count = 25;
using upper_body_parameters = Eigen::Matrix<double, 25, 1>;

/// The parameter groups searched separately (sec. 7.3.5).
enum class body_group : unsigned char { head_torso_shoulders, left_arm, right_arm };

/// A contiguous block [offset, offset + count) of the parameter vector.
struct parameter_range {
  std::size_t offset = 0;
  std::size_t count = 0;
  friend constexpr bool operator==(const parameter_range&, const parameter_range&) = default;
};

/// Layout: [0,3) lower_neck, [3,6) head_offset, [6,9) pelvis_offset, 9 w, 10 theta,
/// 11 phi, 12 d | [13,16) elbow_l, [16,19) hand_l | [19,22) elbow_r, [22,25) hand_r.
[[nodiscard]] constexpr parameter_range range_of(body_group g) noexcept {
  switch (g) {
    case body_group::head_torso_shoulders:
      return {0, 13};
    case body_group::left_arm:
      return {13, 6};
    case body_group::right_arm:
      return {19, 6};
  }
  return {};
}

[[nodiscard]] inline upper_body_parameters to_parameters(const upper_body_pose& p) {
  upper_body_parameters v;
  v.segment<3>(0) = p.lower_neck;
  v.segment<3>(3) = p.head_offset;
  v.segment<3>(6) = p.pelvis_offset;
  v[9] = p.shoulder_separation;
  v[10] = p.shoulder_theta;
  v[11] = p.shoulder_phi;
  v[12] = p.shoulder_drop;
  v.segment<3>(13) = p.elbow_l;
  v.segment<3>(16) = p.hand_l;
  v.segment<3>(19) = p.elbow_r;
  v.segment<3>(22) = p.hand_r;
  return v;
}

[[nodiscard]] inline upper_body_pose from_parameters(const upper_body_parameters& v) {
  upper_body_pose p;
  p.lower_neck = v.segment<3>(0);
  p.head_offset = v.segment<3>(3);
  p.pelvis_offset = v.segment<3>(6);
  p.shoulder_separation = v[9];
  p.shoulder_theta = v[10];
  p.shoulder_phi = v[11];
  p.shoulder_drop = v[12];
  p.elbow_l = v.segment<3>(13);
  p.hand_l = v.segment<3>(16);
  p.elbow_r = v.segment<3>(19);
  p.hand_r = v.segment<3>(22);
  return p;
}

/// The body's frontal plane: the unit torso axis (lower neck -> pelvis) and the unit
/// shoulder line (right -> left shoulder) made perpendicular to it.
struct frontal_axes {
  Eigen::Vector3d down;
  Eigen::Vector3d across;
};

/// frontal_axes of a torso and shoulders; none when the torso has no length or the
/// shoulder line runs along it (no frontal plane).
[[nodiscard]] inline std::optional<frontal_axes> frontal_axes_of(
    const Eigen::Vector3d& lower_neck, const Eigen::Vector3d& pelvis,
    const Eigen::Vector3d& shoulder_l, const Eigen::Vector3d& shoulder_r) {
  const Eigen::Vector3d axis = pelvis - lower_neck;
  const double length = axis.norm();
  if (!(length > 1e-9)) return std::nullopt;
  const Eigen::Vector3d down = axis / length;
  Eigen::Vector3d across = shoulder_l - shoulder_r;
  across -= across.dot(down) * down;
  const double width = across.norm();
  if (!(width > 1e-9)) return std::nullopt;
  return frontal_axes{down, across / width};
}

/// The torso's elliptic section as the camera centre (the origin) sees it: half its
/// silhouette's width and how far its front lies before the axis.
struct torso_section {
  double half_width = 0;  ///< support in the image's sideways direction
  double half_depth = 0;  ///< support towards the camera
};

/// The supports of the torso's elliptic cross-section (half axes a = torso_width / 2
/// along the shoulder line, b = torso_depth / 2 front to back) in the image's sideways
/// direction n = axis x (view ray to the torso's middle) and towards the camera:
///   half_width = sqrt(a^2 cos^2 alpha + b^2 sin^2 alpha),
///   half_depth = sqrt(a^2 sin^2 alpha + b^2 cos^2 alpha),  cos alpha = n . shoulder line,
/// the shoulder line taken perpendicular to the torso axis. A pose without a torso axis,
/// with the axis along the view ray or with the shoulder line along the axis has no
/// such direction: its torso counts as facing the camera (a, b). Throws naming the
/// parameter for a torso width or depth that is not finite and > 0, or a non-finite
/// torso or shoulder parameter.
[[nodiscard]] inline torso_section torso_section_seen(const upper_body_pose& p,
                                                      const body_shape& s) {
  constexpr std::string_view where = "articulate::torso_section_seen";
  const double a = 0.5 * s.torso_width, b = 0.5 * s.torso_depth;
  require(std::isfinite(a) && a > 0, where, "torso_width", "must be finite and > 0", s.torso_width);
  require(std::isfinite(b) && b > 0, where, "torso_depth", "must be finite and > 0", s.torso_depth);
  if (!(p.lower_neck.allFinite() && p.pelvis_offset.allFinite() &&
        std::isfinite(p.shoulder_separation) && std::isfinite(p.shoulder_theta) &&
        std::isfinite(p.shoulder_phi) && std::isfinite(p.shoulder_drop)))
    p.validate(where);  // names the first non-finite one
  if (a == b) return {a, b};
  const auto [sl, sr] = p.shoulders();
  const auto frame = frontal_axes_of(p.lower_neck, p.pelvis(), sl, sr);
  if (!frame) return {a, b};
  const Eigen::Vector3d sideways = frame->down.cross(p.lower_neck + 0.5 * p.pelvis_offset);
  const double ns = sideways.norm();
  if (!(ns > 1e-9)) return {a, b};
  const double c = sideways.dot(frame->across) / ns, c2 = c * c, s2 = std::max(0.0, 1.0 - c2);
  return {std::sqrt(a * a * c2 + b * b * s2), std::sqrt(a * a * s2 + b * b * c2)};
}

/// A pose at distance `z` metres, facing the camera, arms hanging slightly out, with the
/// shape's lengths: a neutral start and test fixture. Throws articulate::invalid_argument
/// for a non-finite `z` or a shape that fails body_shape::validate (either would make a
/// NaN pose).
[[nodiscard]] inline upper_body_pose neutral_pose(const body_shape& s, double z) {
  constexpr std::string_view where = "articulate::neutral_pose";
  require_finite(z, where, "z");
  s.validate(where);
  upper_body_pose p;
  p.lower_neck = Eigen::Vector3d(0, -0.25, z);
  p.head_offset = Eigen::Vector3d(0, -s.head_length, 0);
  p.pelvis_offset = Eigen::Vector3d(0, s.torso_length, 0);
  p.shoulder_separation = s.shoulder_width;
  p.shoulder_theta = 0;
  p.shoulder_phi = 0;
  p.shoulder_drop = s.shoulder_drop;
  const auto [sl, sr] = p.shoulders();
  const double a = 0.35;  // arm angle from the vertical, radians
  const Eigen::Vector3d down_l(std::sin(a), std::cos(a), 0), down_r(-std::sin(a), std::cos(a), 0);
  p.elbow_l = sl + s.upper_arm_length * down_l;
  p.hand_l = p.elbow_l + s.forearm_length * Eigen::Vector3d(std::sin(0.2), std::cos(0.2), -0.0);
  p.elbow_r = sr + s.upper_arm_length * down_r;
  p.hand_r = p.elbow_r + s.forearm_length * Eigen::Vector3d(-std::sin(0.2), std::cos(0.2), 0.0);
  return p;
}

/// `pose` with both arms straight, the model's lengths long, swung `angle` radians up
/// from hanging along the torso (0) through out to the side (pi/2) to overhead (pi), in
/// the body's frontal plane (the torso axis and the shoulder line). A pose without a
/// torso axis or shoulder line is returned as it is.
/// Throws naming the parameter for a non-finite pose, shape or angle.
[[nodiscard]] inline upper_body_pose with_arms_swung(upper_body_pose pose, const body_shape& s,
                                                     double angle) {
  constexpr std::string_view where = "articulate::with_arms_swung";
  pose.validate(where);
  s.validate(where);
  require_finite(angle, where, "angle");
  const auto [sl, sr] = pose.shoulders();
  const auto frame = frontal_axes_of(pose.lower_neck, pose.pelvis(), sl, sr);
  if (!frame) return pose;
  const double c = std::cos(angle), si = std::sin(angle);
  const Eigen::Vector3d left = c * frame->down + si * frame->across,
                        right = c * frame->down - si * frame->across;
  pose.elbow_l = sl + s.upper_arm_length * left;
  pose.hand_l = pose.elbow_l + s.forearm_length * left;
  pose.elbow_r = sr + s.upper_arm_length * right;
  pose.hand_r = pose.elbow_r + s.forearm_length * right;
  return pose;
}

}  // namespace articulate
