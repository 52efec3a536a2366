#pragma once
// Retargeting a recorded skeleton (e.g. Kinect v1 tracker output such as the
// UTKinect-Action3D recordings, Xia, Chen and Aggarwal, CVPR Workshops 2012) onto a
// subject: the recorded limb *directions* and torso orientation drive the generator's
// joint angles, while the lengths and widths stay the subject's own, so real human motion
// can be rendered for any of the subjects A-E without the recording's proportions.
//
// The torso's twist about its own axis and the head nod are not observable from the
// nine joints used here and are set to zero.

#include <articulate/core/error.hpp>
#include <articulate/sim/body.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>

namespace articulate::sim {

/// A recorded upper-body skeleton in camera coordinates (metres; x right, y down, z forward).
struct recorded_skeleton {
  Eigen::Vector3d pelvis, neck;
  std::array<Eigen::Vector3d, 2> shoulder, elbow, hand;  ///< [0] subject's left, [1] right
};

/// Kinect SDK v1 skeleton space (x toward the sensor's left, y up, z away from the sensor)
/// to the camera frame of camera.hpp (x right, y down, z forward).
[[nodiscard]] inline Eigen::Vector3d from_kinect_skeleton_space(const Eigen::Vector3d& k) {
  return Eigen::Vector3d(-k.x(), -k.y(), k.z());
}

namespace detail {
inline limb_direction direction_in(const Eigen::Matrix3d& torso_to_camera, const Eigen::Vector3d& v,
                                   double side) {
  const Eigen::Vector3d d = torso_to_camera.transpose() * v.normalized();
  limb_direction out;
  out.elevation = std::acos(std::clamp(-d.y(), -1.0, 1.0));
  out.azimuth = std::atan2(d.z(), side * d.x());
  return out;
}
}  // namespace detail

/// The pose whose limb directions and torso orientation are those of `r`, with the
/// pelvis at r.pelvis. Throws naming `r` when a limb has zero length or a value is not finite.
[[nodiscard]] inline body_pose pose_from_skeleton(const recorded_skeleton& r) {
  constexpr std::string_view where = "articulate::sim::pose_from_skeleton";
  bool finite = r.pelvis.allFinite() && r.neck.allFinite();
  for (int i = 0; i < 2; ++i) {
    const auto k = static_cast<std::size_t>(i);
    finite = finite && r.shoulder[k].allFinite() && r.elbow[k].allFinite() && r.hand[k].allFinite();
  }
  require(finite, where, "r", "must hold finite joint positions", "non-finite");
  const Eigen::Vector3d up = r.neck - r.pelvis;
  const Eigen::Vector3d across = r.shoulder[0] - r.shoulder[1];
  bool degenerate = up.norm() < 1e-6 || across.norm() < 1e-6;
  for (std::size_t k = 0; k < 2; ++k)
    degenerate = degenerate || (r.elbow[k] - r.shoulder[k]).norm() < 1e-6 ||
                 (r.hand[k] - r.elbow[k]).norm() < 1e-6;
  require(!degenerate, where, "r", "must not have zero-length limbs", "zero length");
  body_pose p;
  p.pelvis = r.pelvis;
  // Body x (the subject's left) in the camera frame is (cos yaw, 0, sin yaw) (body.hpp).
  p.yaw = std::atan2(across.z(), across.x());
  const Eigen::Matrix3d body_to_camera = Eigen::Vector3d(1, -1, -1).asDiagonal();
  const Eigen::Matrix3d hips =
      body_to_camera * Eigen::AngleAxisd(p.yaw, Eigen::Vector3d::UnitY()).toRotationMatrix();
  // The torso's up axis in the hips frame is (cos l sin b, cos l cos b, sin l) for lean l, side
  // bend b.
  const Eigen::Vector3d u = hips.transpose() * up.normalized();
  p.lean = std::asin(std::clamp(u.z(), -1.0, 1.0));
  p.side_bend = std::atan2(u.x(), u.y());
  const Eigen::Matrix3d torso = hips * (Eigen::AngleAxisd(p.side_bend, -Eigen::Vector3d::UnitZ()) *
                                        Eigen::AngleAxisd(p.lean, Eigen::Vector3d::UnitX()))
                                           .toRotationMatrix();
  arm_angles* arms[2] = {&p.left, &p.right};
  for (std::size_t k = 0; k < 2; ++k) {
    const double side = k == 0 ? 1.0 : -1.0;
    arms[k]->upper = detail::direction_in(torso, r.elbow[k] - r.shoulder[k], side);
    arms[k]->fore = detail::direction_in(torso, r.hand[k] - r.elbow[k], side);
  }
  return p;
}

}  // namespace articulate::sim
