// Per-joint errors, frame metrics and the success threshold against hand-computed values.
#include <articulate/eval/frame_error_metric.hpp>
#include <articulate/eval/joint_error.hpp>
#include <articulate/eval/joint_rows.hpp>
#include <articulate/eval/success.hpp>

#include "eval_fixtures.hpp"
#include "test_support.hpp"

#include <vector>

using namespace eval_test;

namespace {
struct not_a_metric {};
struct returns_string {
  const char* operator()(const frame_joints&, const frame_joints&) const { return ""; }
};
struct good_row {
  int frame;
  joint which;
  double u, v, z;
};
struct row_without_z {
  int frame;
  joint which;
  double u, v;
};
}  // namespace

static_assert(frame_error_metric<mean_image_error>);
static_assert(frame_error_metric<mean_world_error>);
static_assert(!frame_error_metric<not_a_metric>);
static_assert(!frame_error_metric<returns_string>);
static_assert(joint_row_like<good_row>);
static_assert(!joint_row_like<row_without_z>);

TEST_CASE("joint errors: image, depth and 3-D against hand-computed values") {
  const joint_observation t{10, 20, 2.0};
  CHECK(image_error(joint_observation{13, 24, 2.0}, t) == doctest::Approx(5.0));
  CHECK(depth_error(joint_observation{13, 24, 2.5}, t) == doctest::Approx(0.5));
  CHECK(depth_error(joint_observation{13, 24, 1.75}, t) == doctest::Approx(0.25));

  // fx = fy = 100, principal point (0, 0): (u, v, z) -> (u z / 100, v z / 100, z).
  const pinhole_camera camera{100, 100, 0, 0, 176, 144};
  const joint_observation origin{0, 0, 2.0};
  CHECK(world_error(joint_observation{50, 0, 2.0}, origin, camera) == doctest::Approx(1.0));
  // (50, 0, 4) -> (2, 0, 4); distance to (0, 0, 2) is sqrt(8).
  CHECK(world_error(joint_observation{50, 0, 4.0}, origin, camera) ==
        doctest::Approx(std::sqrt(8.0)));
  // Depth only: same pixel at the principal point, 0.3 m further.
  CHECK(world_error(joint_observation{0, 0, 2.3}, origin, camera) == doctest::Approx(0.3));
  // A non-centred principal point shifts both the same way: the error is unchanged
  // for equal depths only when expressed relative to it.
  const pinhole_camera shifted{100, 100, 88, 72, 176, 144};
  CHECK(world_error(joint_observation{138, 72, 2.0}, joint_observation{88, 72, 2.0}, shifted) ==
        doctest::Approx(1.0));
}

TEST_CASE("joint errors are NaN when something is missing, never a number") {
  const joint_observation t{10, 20, 2.0};
  const pinhole_camera camera{100, 100, 0, 0, 176, 144};
  CHECK(std::isnan(image_error(joint_observation{}, t)));
  CHECK(std::isnan(image_error(joint_observation{qnan, 3, 2}, t)));
  CHECK(
      std::isnan(image_error(joint_observation{std::numeric_limits<double>::infinity(), 3, 2}, t)));
  CHECK(std::isnan(depth_error(joint_observation{10, 20, qnan}, t)));
  CHECK(std::isnan(depth_error(joint_observation{10, 20, 0.0}, t)));      // 0 = no measurement
  CHECK(std::isnan(depth_error(joint_observation{qnan, qnan, 2.0}, t)));  // no pose: no depth error
  CHECK(std::isnan(world_error(joint_observation{10, 20, qnan}, t, camera)));
  CHECK(std::isnan(
      world_error(joint_observation{10, 20, 2}, joint_observation{10, 20, qnan}, camera)));
  // A 2-D estimate keeps its image error.
  CHECK(image_error(joint_observation{10, 23, qnan}, t) == doctest::Approx(3.0));
}

TEST_CASE("success threshold: 15 px at 176 wide, scaled with the image width") {
  CHECK(success_threshold(176) == doctest::Approx(15.0));
  CHECK(success_threshold(352) == doctest::Approx(30.0));
  CHECK(success_threshold(88) == doctest::Approx(7.5));
  CHECK(success_threshold(640) == doctest::Approx(15.0 * 640.0 / 176.0));
  success_options o;
  o.threshold_px = 10;
  o.reference_width = 320;
  CHECK(success_threshold(640, o) == doctest::Approx(20.0));
}

TEST_CASE("success: the largest image error must be strictly under the threshold") {
  const frame_joints t = truth_pose();
  CHECK(max_image_error(t, t) == 0.0);
  CHECK(is_success(t, t, 15.0));
  frame_joints e = t;
  e[index_of(joint::hand_r)].u += 14.9;
  e[index_of(joint::elbow_l)].v += 3.0;
  CHECK(max_image_error(e, t) == doctest::Approx(14.9));
  CHECK(is_success(e, t, 15.0));
  e[index_of(joint::hand_r)].u =
      t[index_of(joint::hand_r)].u + 15.0;  // exactly 15: not "less than"
  CHECK_FALSE(is_success(e, t, 15.0));
  // The same 20 px error fails at 176 wide and succeeds at 640 wide (threshold 54.5 px).
  e[index_of(joint::hand_r)].u = t[index_of(joint::hand_r)].u + 20.0;
  CHECK_FALSE(is_success(e, t, success_threshold(176)));
  CHECK(is_success(e, t, success_threshold(640)));
}

TEST_CASE("success: a pose with a missing joint fails, whatever the threshold") {
  const frame_joints t = truth_pose();
  frame_joints e = t;
  e[index_of(joint::top_head)].u = qnan;
  CHECK(max_image_error(e, t) == std::numeric_limits<double>::infinity());
  CHECK_FALSE(is_success(e, t, 1e9));
  CHECK_FALSE(is_success(frame_joints{}, t, 1e9));  // no pose at all
  CHECK_FALSE(has_pose(e));
  CHECK(estimated_joints(e) == joint_count - 1);
  CHECK(estimated_joints(frame_joints{}) == 0);
}

TEST_CASE("frame metrics: mean image and mean 3-D error") {
  const frame_joints t = truth_pose();
  // Every joint 3 px right and 4 px down: mean 5 px.
  CHECK(mean_image_error{}(moved(t, 3, 4), t) == doctest::Approx(5.0));
  // One joint 9 px off, others exact: mean 1 px.
  frame_joints e = t;
  e[4].u += 9;
  CHECK(mean_image_error{}(e, t) == doctest::Approx(1.0));
  e[4].u = qnan;
  CHECK(mean_image_error{}(e, t) == std::numeric_limits<double>::infinity());
  // Same pixels, 0.2 m deeper: each joint's 3-D error is the ray length ratio times depth.
  const pinhole_camera camera{100, 100, 0, 0, 176, 144};
  const frame_joints deeper = moved(t, 0, 0, 0.2);
  double expected = 0;
  for (std::size_t j = 0; j < joint_count; ++j) {
    const double u = t[j].u, v = t[j].v;
    expected += 0.2 * std::sqrt(1 + (u / 100) * (u / 100) + (v / 100) * (v / 100));
  }
  CHECK(mean_world_error{camera}(deeper, t) == doctest::Approx(expected / joint_count));
  frame_joints no_depth = t;
  no_depth[2].z = qnan;
  CHECK(mean_world_error{camera}(no_depth, t) == std::numeric_limits<double>::infinity());
}

TEST_CASE("bad options name the parameter") {
  success_options o;
  o.threshold_px = 0;
  CHECK_THROWS_NAMING(success_threshold(176, o), "threshold_px");
  o = {};
  o.threshold_px = qnan;
  CHECK_THROWS_NAMING(success_threshold(176, o), "threshold_px");
  o = {};
  o.reference_width = 0;
  CHECK_THROWS_NAMING(success_threshold(176, o), "reference_width");
  o = {};
  o.within_m = -1;
  CHECK_THROWS_NAMING(success_threshold(176, o), "within_m");
  CHECK_THROWS_NAMING(success_threshold(0), "image_width");
  CHECK_THROWS_NAMING(success_threshold(-5), "image_width");
}

TEST_CASE("to_pose_sequence: rows become frames, absent joints stay NaN") {
  const std::vector<good_row> rows = {
      {0, joint::top_head, 1, 2, 3}, {0, joint::hand_r, 4, 5, qnan}, {7, joint::pelvis, 6, 7, 8}};
  const pose_sequence s = to_pose_sequence(std::span<const good_row>(rows));
  REQUIRE(s.size() == 2);
  CHECK(s.at(0)[index_of(joint::top_head)].u == 1);
  CHECK(s.at(0)[index_of(joint::hand_r)].v == 5);
  CHECK(std::isnan(s.at(0)[index_of(joint::hand_r)].z));
  CHECK_FALSE(s.at(0)[index_of(joint::elbow_l)].has_image());
  CHECK(s.at(7)[index_of(joint::pelvis)].z == 8);
  CHECK(estimated_joints(s.at(7)) == 1);
  CHECK(to_pose_sequence(std::span<const good_row>()).empty());
}

TEST_CASE("to_pose_sequence: duplicate (frame, joint) and negative frames are errors") {
  const std::vector<good_row> dup = {{3, joint::elbow_l, 1, 2, 3}, {3, joint::elbow_l, 1, 2, 3}};
  CHECK_THROWS_NAMING(to_pose_sequence(std::span<const good_row>(dup)), "rows");
  const std::vector<good_row> negative = {{-1, joint::elbow_l, 1, 2, 3}};
  CHECK_THROWS_NAMING(to_pose_sequence(std::span<const good_row>(negative)), "rows");
  const std::vector<good_row> bad_joint = {{0, static_cast<joint>(200), 1, 2, 3}};
  CHECK_THROWS_NAMING(to_pose_sequence(std::span<const good_row>(bad_joint)), "rows");
}

TEST_CASE(
    "in_image and out_of_view: the rounded point inside the image; no point is never inside") {
  CHECK(in_image(joint_observation{0.0, 0.0, 2.0}, 176, 144));
  CHECK(in_image(joint_observation{175.4, 143.4, 2.0}, 176, 144));
  CHECK_FALSE(in_image(joint_observation{175.5, 10.0, 2.0}, 176, 144));  // rounds to column 176
  CHECK_FALSE(in_image(joint_observation{10.0, -0.6, 2.0}, 176, 144));
  CHECK(in_image(joint_observation{10.0, -0.4, 2.0}, 176, 144));
  CHECK_FALSE(in_image(joint_observation{}, 176, 144));  // NaN: not estimated
  CHECK_FALSE(
      in_image(joint_observation{std::numeric_limits<double>::infinity(), 5.0, 2.0}, 176, 144));
  CHECK_FALSE(in_image(joint_observation{5.0, 5.0, 2.0}, 0, 0));  // an empty image holds nothing
  frame_joints f;
  CHECK(out_of_view(f, 176, 144));  // no pose at all
  for (auto& j : f) j = joint_observation{200.0, 50.0, 2.0};
  CHECK(out_of_view(f, 176, 144));
  f[3].u = 170.0;
  CHECK_FALSE(out_of_view(f, 176, 144));  // one joint back in view
}
