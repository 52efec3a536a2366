// Retargeting recorded skeletons: a round trip through the generator's own skeleton.
#include "test_support.hpp"

#include <articulate/core/random.hpp>
#include <articulate/sim/motion.hpp>
#include <articulate/sim/retarget.hpp>

#include <cmath>

using namespace articulate;
using namespace articulate::sim;

namespace {
recorded_skeleton record(const joint_positions& j) {
  recorded_skeleton r;
  r.pelvis = j[index_of(joint::pelvis)];
  r.neck = j[index_of(joint::lower_neck)];
  r.shoulder = {j[index_of(joint::shoulder_l)], j[index_of(joint::shoulder_r)]};
  r.elbow = {j[index_of(joint::elbow_l)], j[index_of(joint::elbow_r)]};
  r.hand = {j[index_of(joint::hand_l)], j[index_of(joint::hand_r)]};
  return r;
}
}  // namespace

TEST_CASE("retarget: the generator's own skeleton comes back joint for joint") {
  random_engine e(8);
  const subject_shape s = subject('C');
  for (const motion_kind kind : {motion_kind::single_arm_profile, motion_kind::single_arm_pointing,
                                 motion_kind::two_arm, motion_kind::walk_across}) {
    motion_options o;
    o.kind = kind;
    const motion m(o, s, e);
    for (const double t : {0.0, 0.4, 1.1}) {
      body_pose p = m.pose_at(t);
      p.lean = 0.2 * std::sin(3 * t);  // lean, bend and turn: observable from the joints
      p.side_bend = 0.15 * std::cos(2 * t);
      p.yaw = 0.3 * std::sin(t + 0.5);
      const joint_positions original = pose_skeleton(s, p).joints;
      const joint_positions again = pose_skeleton(s, pose_from_skeleton(record(original))).joints;
      for (std::size_t k = 0; k < joint_count; ++k) {
        if (all_joints[k] == joint::top_head) continue;  // the head nod is not recorded
        CHECK((again[k] - original[k]).norm() < 1e-9);
      }
    }
  }
}

TEST_CASE("retarget: a recording's proportions are replaced by the subject's") {
  const subject_shape s = subject('D');
  recorded_skeleton r;  // a short-armed recording, arms straight out to the sides
  r.pelvis = Eigen::Vector3d(0, 0.2, 2.5);
  r.neck = Eigen::Vector3d(0, -0.25, 2.5);
  r.shoulder = {Eigen::Vector3d(0.15, -0.2, 2.5), Eigen::Vector3d(-0.15, -0.2, 2.5)};
  r.elbow = {Eigen::Vector3d(0.35, -0.2, 2.5), Eigen::Vector3d(-0.35, -0.2, 2.5)};
  r.hand = {Eigen::Vector3d(0.55, -0.2, 2.5), Eigen::Vector3d(-0.55, -0.2, 2.5)};
  const joint_positions j = pose_skeleton(s, pose_from_skeleton(r)).joints;
  CHECK((j[index_of(joint::elbow_l)] - j[index_of(joint::shoulder_l)]).norm() ==
        doctest::Approx(s.upper_arm_length));
  CHECK(j[index_of(joint::hand_l)].x() >
        j[index_of(joint::elbow_l)].x());  // still straight out, left on +x
  CHECK(j[index_of(joint::hand_r)].x() < j[index_of(joint::elbow_r)].x());
  CHECK(std::abs(j[index_of(joint::hand_l)].y() - j[index_of(joint::shoulder_l)].y()) < 1e-9);
  // Kinect skeleton space: the sensor's left is -x in the camera frame, up is -y.
  CHECK(from_kinect_skeleton_space(Eigen::Vector3d(1, 2, 3)) == Eigen::Vector3d(-1, -2, 3));
}

TEST_CASE("retarget: degenerate or non-finite recordings throw naming the parameter") {
  recorded_skeleton r;
  r.pelvis = r.neck = Eigen::Vector3d(0, 0, 2);
  r.shoulder = r.elbow = r.hand = {Eigen::Vector3d(0.1, 0, 2), Eigen::Vector3d(-0.1, 0, 2)};
  CHECK_THROWS_NAMING(pose_from_skeleton(r), "r");
  r.neck = Eigen::Vector3d(0, std::nan(""), 2);
  CHECK_THROWS_NAMING(pose_from_skeleton(r), "r");
}
