#include <articulate/body/upper_body.hpp>
#include <articulate/core/camera.hpp>
#include <articulate/core/image.hpp>
#include <articulate/estimators/lower_body_cut.hpp>

#include "test_support.hpp"

using namespace articulate;

namespace {
constexpr double pi = 3.14159265358979323846;

// A flat frame at the body's depth, so every pixel is "something"; the cut decides
// which ones survive.
struct cut_scene {
  pinhole_camera camera = pinhole_camera::from_horizontal_fov(176, 144, 47.5 * pi / 180);
  body_shape shape;
  upper_body_pose pose;
  image<float> depth;
  cut_scene() {
    pose = neutral_pose(shape, 2.5);
    depth = make_image<float>(camera.width, camera.height, 2.5f);
  }
  // The image point at `along` metres down the torso axis from the lower neck and
  // `across` metres to the side, at the neck's depth.
  [[nodiscard]] point2i at(double along, double across) const {
    const point3d p =
        pose.lower_neck + along * point3d(pose.pelvis_offset.normalized()) + point3d(across, 0, 0);
    const point2d uv = camera.project(p);
    return point2i(static_cast<int>(std::lround(uv.x())), static_cast<int>(std::lround(uv.y())));
  }
  [[nodiscard]] bool kept(const image<float>& cut, const point2i& q) const {
    return cut(q.y(), q.x()) > 0;
  }
};
}  // namespace

TEST_CASE("cut_lower_body: removes the legs, keeps the torso and hands beside the hips") {
  const cut_scene s;
  const double margin = 0.04;
  const image<float> cut = cut_lower_body(view(s.depth), s.camera, s.pose, s.shape, margin);
  REQUIRE(cut.size() == s.depth.size());
  const double torso_end = s.shape.torso_length + margin;
  const double reach =
      s.pose.shoulder_drop + s.shape.upper_arm_length + s.shape.forearm_length + margin;
  // Torso and chest stay.
  CHECK(s.kept(cut, s.at(0.1, 0.0)));
  CHECK(s.kept(cut, s.at(torso_end - 0.05, 0.0)));
  // Under the torso (hips, legs between them): cut.
  CHECK(!s.kept(cut, s.at(torso_end + 0.03, 0.0)));
  CHECK(!s.kept(cut, s.at(torso_end + 0.03, 0.4 * s.shape.torso_width)));
  // Beside the hips, within the arms' reach: a hanging hand can be there, kept.
  CHECK(s.kept(cut, s.at(0.5 * (torso_end + reach), 0.5 * s.shape.torso_width + 0.1)));
  // Past the arms' reach at any distance from the axis (legs spread by walking): cut.
  CHECK(!s.kept(cut, s.at(reach + 0.03, 0.5 * s.shape.torso_width + 0.1)));
  CHECK(!s.kept(cut, s.at(reach + 0.03, -0.35)));
  // Nothing else changes: every kept pixel has its input depth.
  for (index_t i = 0; i < cut.size(); ++i) REQUIRE((cut(i) == 0.0f || cut(i) == s.depth(i)));
}

TEST_CASE(
    "cut_lower_body: a broad subject's hanging hand stays, where the torso's half width reaches "
    "it") {
  // Subject E of the synthetic data (its model.txt through track_depth's conversion):
  // torso half width 0.22 m, shoulders 0.42 m apart, forearm 0.095 m wide. A forearm
  // hanging straight from its shoulder lies between 0.1625 and 0.2575 m from the axis,
  // inside the torso's half width.
  cut_scene s;
  s.shape.torso_width = 0.44;
  s.shape.shoulder_width = 0.42;
  s.shape.forearm_width = 0.095;
  s.shape.torso_length = 0.48;
  s.shape.upper_arm_length = 0.28;
  s.shape.forearm_length = 0.34;
  const double margin = 0.04;
  const image<float> cut = cut_lower_body(view(s.depth), s.camera, s.pose, s.shape, margin);
  REQUIRE(cut.size() == s.depth.size());
  const double below =
      s.shape.torso_length + margin + 0.1;  // beside the thighs, within the arm's reach
  const double hand_inner_edge = 0.5 * (s.shape.shoulder_width - s.shape.forearm_width);
  for (const double side : {-1.0, 1.0}) {
    CHECK(s.kept(cut, s.at(below, side * (hand_inner_edge + 0.01))));  // the hand's inner half
    CHECK(s.kept(cut, s.at(below, side * 0.21)));  // inside the torso's half width
    CHECK(!s.kept(cut, s.at(below, side * (hand_inner_edge - 0.03))));  // the legs
  }
  // The torso-wide band (the ICP baseline's) cuts the hand's inner half.
  const image<float> wide = cut_lower_body(view(s.depth), s.camera, s.pose, s.shape, margin,
                                           lower_body_band::torso_width);
  CHECK(!s.kept(wide, s.at(below, hand_inner_edge + 0.01)));
  CHECK(s.kept(wide, s.at(below, 0.5 * s.shape.torso_width + 0.02)));
}

TEST_CASE("cut_lower_body: disabled, nothing to cut, body behind the camera") {
  cut_scene s;
  CHECK(cut_lower_body(view(s.depth), s.camera, s.pose, s.shape, -1.0).size() == 0);  // disabled
  // A body far above the frame: every pixel is past its arms' reach, all cut.
  upper_body_pose high = s.pose;
  high.lower_neck.y() -= 10.0;
  const image<float> all = cut_lower_body(view(s.depth), s.camera, high, s.shape, 0.04);
  REQUIRE(all.size() == s.depth.size());
  CHECK((all == 0.0f).all());
  // A body entirely below the frame: nothing to cut, an empty image.
  upper_body_pose low = s.pose;
  low.lower_neck.y() += 10.0;
  CHECK(cut_lower_body(view(s.depth), s.camera, low, s.shape, 0.04).size() == 0);
  upper_body_pose behind = s.pose;
  behind.lower_neck.z() = -2.0;
  CHECK(cut_lower_body(view(s.depth), s.camera, behind, s.shape, 0.04).size() == 0);
}

TEST_CASE("cut_lower_body: a torso leaning towards the camera keeps the hands hanging from it") {
  // Bent 60 degrees forward, towards the camera (picking something up): the torso axis
  // projects at half its length, the arms hang straight down from the shoulders at
  // their full length. A hand at the end of a hanging arm must survive the cut; the legs
  // under the leaning torso, past the reach, are still cut.
  cut_scene s;
  const double lean = 60.0 * pi / 180.0;
  // The pelvis below the neck and behind it (+z is away from the camera).
  s.pose.pelvis_offset = s.shape.torso_length * point3d(0.0, std::cos(lean), std::sin(lean));
  const double margin = 0.04;
  const image<float> cut = cut_lower_body(view(s.depth), s.camera, s.pose, s.shape, margin);
  REQUIRE(cut.size() == s.depth.size());
  const double side = 0.5 * s.shape.shoulder_width;
  const double hang = s.pose.shoulder_drop + s.shape.upper_arm_length + s.shape.forearm_length;
  // A hand hanging straight down from the shoulder, at the neck's depth.
  const point2d hand = s.camera.project(s.pose.lower_neck + point3d(side, hang - 0.02, 0.0));
  CHECK(cut(static_cast<index_t>(std::lround(hand.y())),
            static_cast<index_t>(std::lround(hand.x()))) > 0);
  // Far below the reach (a foot): cut.
  const point2d foot = s.camera.project(s.pose.lower_neck + point3d(0.0, hang + 0.3, 0.0));
  if (foot.y() < static_cast<double>(s.camera.height))
    CHECK(cut(static_cast<index_t>(std::lround(foot.y())),
              static_cast<index_t>(std::lround(foot.x()))) == 0);
}
