// Moves of range_moves.hpp: the limb swing (invariants, group, symmetry, reach), the
// elbow of snap to forearm's inverse-kinematics variant, and snap to
// depth (where it puts a joint behind the measured surface).
#include <articulate/body/upper_body.hpp>
#include <articulate/core/random.hpp>
#include <articulate/detect/depth_features.hpp>
#include <articulate/estimators/range_moves.hpp>
#include <articulate/stochastic/schedule.hpp>

#include "test_support.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

using namespace articulate;

namespace {
std::vector<index_t> range_of(index_t first, index_t n) {
  std::vector<index_t> v;
  for (index_t i = first; i < first + n; ++i) v.push_back(i);
  return v;
}
}  // namespace

TEST_CASE(
    "swing_limb rotates a forearm about its elbow or an arm about its shoulder, lengths kept") {
  using namespace body_blocks;
  const body_shape shape;
  upper_body_pose pose = neutral_pose(shape, 2.0);
  pose.hand_l = pose.elbow_l + Eigen::Vector3d(0.05, 0.2, -0.15);
  const Eigen::VectorXd x = Eigen::VectorXd(to_parameters(pose));
  const range_swing_limb move;
  const parameter_group left = make_parameter_group(left_arm);
  const parameter_group torso = make_parameter_group(head_torso);
  random_engine g(21);
  int flipped = 0, forearm_only = 0, whole_arm = 0;
  for (int k = 0; k < 4000; ++k) {
    const auto p = move(x, move_context{&left, 0, 0}, g);
    CHECK(p.log_hastings == 0.0);
    const upper_body_pose q = from_parameters(upper_body_parameters(p.state));
    // Only the left arm moves; the shoulder (its pivot) and both lengths stay.
    CHECK((p.state.head(elbow_l) - x.head(elbow_l)).norm() == 0.0);
    CHECK((p.state.tail(6) - x.tail(6)).norm() == 0.0);
    CHECK((q.hand_l - q.elbow_l).norm() ==
          doctest::Approx((pose.hand_l - pose.elbow_l).norm()).epsilon(1e-12));
    CHECK((q.elbow_l - q.shoulder_l()).norm() ==
          doctest::Approx((pose.elbow_l - pose.shoulder_l()).norm()).epsilon(1e-12));
    // The reported changes: the hand always, the elbow exactly when it moved (whole arm).
    const bool arm = (q.elbow_l - pose.elbow_l).norm() > 0;
    CHECK(p.changed ==
          (arm ? change_set::of(range_of(elbow_l, 6)) : change_set::of(range_of(hand_l, 3))));
    if (arm)
      ++whole_arm;
    else
      ++forearm_only;
    // How far the forearm direction turned: the move reaches an unfolded (reversed) forearm.
    const double c =
        (q.hand_l - q.elbow_l).normalized().dot((pose.hand_l - pose.elbow_l).normalized());
    if (c < std::cos(150.0 * std::numbers::pi / 180.0)) ++flipped;
  }
  // Forearm and whole arm each picked about half the time (binomial, 4000 draws: sd 32).
  CHECK(std::abs(forearm_only - 2000) < 200);
  CHECK(std::abs(whole_arm - 2000) < 200);
  // Uniform axis and angle: the forearm turns by more than 150 degrees in a known share
  // of the draws (> 2% by a wide margin; it would be ~0 for a local random walk).
  CHECK(flipped > 80);
  // Outside the arm groups it proposes nothing.
  const auto none = move(x, move_context{&torso, 0, 0}, g);
  CHECK(none.state == x);
  CHECK(none.changed == change_set::nothing());
}

TEST_CASE("swing_limb turns the forearm by a rotation law that does not depend on the start") {
  // A uniform axis and an angle a uniform in [-pi, pi] (a law equal to its inverse's, so
  // the move is symmetric) turn a direction v into R v with E[v . R v] = (1 + 2 E[cos a]) / 3
  // = 1/3, from any start.
  using namespace body_blocks;
  const body_shape shape;
  upper_body_pose pose = neutral_pose(shape, 2.0);
  const range_swing_limb move;
  const parameter_group hand_only{"hand", range_of(hand_r, 3)};
  random_engine g(4);
  for (const Eigen::Vector3d& d :
       {Eigen::Vector3d(0, 0.27, 0), Eigen::Vector3d(0.1, -0.1, -0.23)}) {
    pose.hand_r = pose.elbow_r + d;
    const Eigen::VectorXd x = Eigen::VectorXd(to_parameters(pose));
    double sum = 0;
    const int n = 20000;
    for (int k = 0; k < n; ++k) {
      const auto p = move(x, move_context{&hand_only, 0, 0}, g);
      CHECK((p.state.segment<3>(elbow_r) - x.segment<3>(elbow_r)).norm() ==
            0.0);  // hand only: the elbow is out of the group
      sum += (p.state.segment<3>(hand_r) - p.state.segment<3>(elbow_r))
                 .normalized()
                 .dot(d.normalized());
    }
    // sd of the mean < 0.6 / sqrt(n) ~ 0.004.
    CHECK(std::abs(sum / n - 1.0 / 3.0) < 0.02);  // 5 sd
  }
}

TEST_CASE("snap_to_depth puts a joint its section's depth behind the surface under it") {
  // A wall at 2.0 m fills the frame. A joint snapped to it lands behind the wall by the
  // part's front-to-axis distance: a forearm's radius for a hand, the torso section's
  // half depth towards the camera (half the chest's depth when it faces the camera,
  // half its width when turned sideways) for the lower neck and pelvis.
  using namespace body_blocks;
  const pinhole_camera camera =
      pinhole_camera::from_horizontal_fov(176, 144, 47.0 * std::numbers::pi / 180.0);
  image<float> wall(camera.height, camera.width);
  wall.setConstant(2.0f);
  const depth_features features = compute_depth_features(wall, camera);
  auto data = std::make_shared<range_move_data>();
  data->features = &features;
  const body_shape shape;  // torso 0.32 wide, 0.20 deep; forearm 0.08
  data->shape = shape;
  const range_snap_to_depth move{data};
  const parameter_group torso = make_parameter_group(head_torso);
  const parameter_group left = make_parameter_group(left_arm);
  random_engine g(5);
  for (const double phi : {0.0, std::numbers::pi / 2}) {
    upper_body_pose pose = neutral_pose(shape, 2.4);
    pose.lower_neck.x() = 0;
    pose.shoulder_phi = phi;
    const Eigen::VectorXd x = Eigen::VectorXd(to_parameters(pose));
    const double half_depth = phi == 0 ? 0.5 * shape.torso_depth : 0.5 * shape.torso_width;
    int neck = 0;
    for (int k = 0; k < 300; ++k) {
      const auto p = move(x, move_context{&torso, 0, 0}, g);
      if (p.state[lower_neck + 2] != x[lower_neck + 2]) {
        ++neck;
        CHECK(p.state[lower_neck + 2] == doctest::Approx(2.0 + half_depth).epsilon(1e-6));
      }
    }
    CHECK(neck > 20);  // the neck is one of the three torso-group joints
  }
  const Eigen::VectorXd x = Eigen::VectorXd(to_parameters(neutral_pose(shape, 2.4)));
  int hands = 0;
  for (int k = 0; k < 300; ++k) {
    const auto p = move(x, move_context{&left, 0, 0}, g);
    if (p.state[hand_l + 2] != x[hand_l + 2]) {
      ++hands;
      CHECK(p.state[hand_l + 2] == doctest::Approx(2.0 + 0.5 * shape.forearm_width).epsilon(1e-6));
    }
  }
  CHECK(hands > 20);
}

TEST_CASE(
    "elbow_between: the model's lengths from shoulder and hand, on the circle; straight out of "
    "reach") {
  const body_shape s;  // upper arm 0.29, forearm 0.28
  const Eigen::Vector3d shoulder(0.1, -0.2, 2.0);
  random_engine g(5);
  for (int k = 0; k < 200; ++k) {
    // A hand within reach, anywhere around the shoulder.
    // One draw per statement: argument order differs between compilers.
    const double dx = normal(g);
    const double dy = normal(g);
    const double dz = normal(g);
    const Eigen::Vector3d dir = Eigen::Vector3d(dx, dy, dz).normalized();
    const double reach = uniform(g, 0.05, 0.55);
    const Eigen::Vector3d hand = shoulder + reach * dir;
    const double angle = uniform(g, -std::numbers::pi, std::numbers::pi);
    const Eigen::Vector3d e = detail::elbow_between(shoulder, hand, s, angle);
    INFO("k=", k, " reach=", reach);
    CHECK((e - shoulder).norm() == doctest::Approx(s.upper_arm_length).epsilon(1e-9));
    CHECK((e - hand).norm() == doctest::Approx(s.forearm_length).epsilon(1e-9));
    // Turning by pi mirrors the elbow through the shoulder-hand axis.
    const Eigen::Vector3d m = detail::elbow_between(shoulder, hand, s, angle + std::numbers::pi);
    const Eigen::Vector3d centre = 0.5 * (e + m);
    CHECK(((centre - shoulder).cross(dir)).norm() < 1e-9);
  }
  // elbow_towards: of the elbows on the circle, the one whose image is nearest the target.
  {
    const pinhole_camera cam{200, 200, 88, 72, 176, 144};
    const Eigen::Vector3d hand = shoulder + Eigen::Vector3d(0.1, 0.25, -0.3);
    for (int k = 0; k < detail::elbow_angles; ++k) {
      const double angle = 2.0 * std::numbers::pi * k / detail::elbow_angles;
      const Eigen::Vector3d want = detail::elbow_between(shoulder, hand, s, angle);
      const Eigen::Vector3d got = detail::elbow_towards(shoulder, hand, s, cam, cam.project(want));
      CHECK((got - want).norm() < 1e-12);
      CHECK((got - shoulder).norm() == doctest::Approx(s.upper_arm_length).epsilon(1e-9));
    }
  }
  // Angle 0 bends the elbow up in the image (-y) for a level arm along +x.
  const Eigen::Vector3d level = shoulder + Eigen::Vector3d(0.4, 0, 0);
  CHECK(detail::elbow_between(shoulder, level, s, 0.0).y() < shoulder.y() - 0.1);
  // Out of reach: straight, the elbow at 0.29 / 0.57 of the way; too near: folded.
  const Eigen::Vector3d far = shoulder + Eigen::Vector3d(0, 1.0, 0);
  const Eigen::Vector3d straight = detail::elbow_between(shoulder, far, s, 1.0);
  CHECK((straight - (shoulder + Eigen::Vector3d(0, 1.0 * 0.29 / 0.57, 0))).norm() < 1e-12);
  const Eigen::Vector3d near = shoulder + Eigen::Vector3d(0.005, 0, 0);
  CHECK((detail::elbow_between(shoulder, near, s, 1.0) - (shoulder + Eigen::Vector3d(0.29, 0, 0)))
            .norm() < 1e-12);
  // A hand on the shoulder has no axis: the elbow hangs an upper arm below, finite.
  CHECK(detail::elbow_between(shoulder, shoulder, s, 0.3).allFinite());
  // Straight up the image (the axis along the fallback's up): still on the circle.
  const Eigen::Vector3d up = shoulder + Eigen::Vector3d(0, -0.4, 0);
  const Eigen::Vector3d e_up = detail::elbow_between(shoulder, up, s, 0.7);
  CHECK((e_up - shoulder).norm() == doctest::Approx(s.upper_arm_length));
  CHECK((e_up - up).norm() == doctest::Approx(s.forearm_length));
}

TEST_CASE("the schedule's groups come from body_blocks and partition the body vector") {
  using namespace body_blocks;
  const parameter_group groups[] = {make_parameter_group(head_torso),
                                    make_parameter_group(left_arm),
                                    make_parameter_group(right_arm)};
  CHECK(groups[0].name == "head_torso");
  CHECK(groups[1].name == "left_arm");
  CHECK(groups[2].name == "right_arm");
  CHECK(groups[0].parameters == range_of(lower_neck, elbow_l));  // lower neck to shoulder line
  CHECK(groups[1].parameters == range_of(elbow_l, 6));           // left elbow and hand
  CHECK(groups[2].parameters == range_of(elbow_r, 6));           // right elbow and hand
  std::vector<int> seen(static_cast<std::size_t>(parameter_count), 0);
  for (const auto& g : groups)
    for (const index_t i : g.parameters) ++seen[static_cast<std::size_t>(i)];
  for (const int n : seen) CHECK(n == 1);
  // The default move set names the groups the tracker's schedule has.
  const mh_schedule schedule = range_tracker_schedule(groups[0], groups[1], groups[2]);
  for (const auto& name : range_default_moves::arm_groups()) {
    CAPTURE(name);
    CHECK(std::any_of(schedule.groups.begin(), schedule.groups.end(),
                      [&](const parameter_group& g) { return g.name == name; }));
  }
}
