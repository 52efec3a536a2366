// The bottom-up detectors of sec. 7.3.3 on depth frames rendered from known poses.
#include <articulate/detect/forearm_detector.hpp>
#include <articulate/detect/hand_detector.hpp>
#include <articulate/detect/head_detector.hpp>
#include <articulate/imgproc/thinning.hpp>
#include <articulate/render/cylinder_renderer.hpp>
#include <articulate/render/depth_renderer.hpp>

#include "test_support.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

using namespace articulate;

namespace {
const pinhole_camera sr3000 =
    pinhole_camera::from_horizontal_fov(176, 144, 47.0 * std::numbers::pi / 180.0);

// A frame of `pose` in front of a wall at 3.2 m (beyond D_max: background).
image<float> render_frame(const upper_body_pose& pose, const body_shape& shape,
                          const pinhole_camera& camera = sr3000) {
  image<float> depth(camera.height, camera.width);
  render_depth(cylinder_renderer{}, upper_body{pose, shape}, camera, view(depth));
  for (index_t i = 0; i < depth.size(); ++i)
    if (!std::isfinite(depth.data()[i])) depth.data()[i] = 3.2f;
  return depth;
}

// Arms held out sideways in profile (the left one raised a little), at 2 m.
upper_body_pose arms_out(const body_shape& s) {
  upper_body_pose p = neutral_pose(s, 2.0);
  p.elbow_l = p.shoulder_l() + Eigen::Vector3d(s.upper_arm_length, -0.03, 0);
  p.hand_l = p.elbow_l + Eigen::Vector3d(s.forearm_length * std::cos(0.3),
                                         -s.forearm_length * std::sin(0.3), 0);
  p.elbow_r = p.shoulder_r() + Eigen::Vector3d(-s.upper_arm_length, 0.05, 0);
  p.hand_r = p.elbow_r + Eigen::Vector3d(-s.forearm_length, 0.0, 0);
  return p;
}

double pixel_distance(const point2d& a, const point3d& b) { return (a - sr3000.project(b)).norm(); }
}  // namespace

TEST_CASE("head detector finds the head of a rendered body") {
  const body_shape s;
  const upper_body_pose pose = arms_out(s);
  const depth_features f = compute_depth_features(render_frame(pose, s), sr3000);
  REQUIRE(f.foreground_pixels > 0);
  const auto heads = detect_heads(
      f, head_detector_options{.head_width = s.head_width, .head_height = s.head_length});
  REQUIRE_FALSE(heads.empty());
  INFO("best head at ", heads[0].centre.transpose(), " score ", heads[0].score);
  const point3d centre = 0.5 * (pose.top_head() + pose.lower_neck);
  CHECK(pixel_distance(heads[0].centre, centre) < 5.0);
  CHECK(pixel_distance(heads[0].top, pose.top_head()) < 6.0);
  CHECK(heads[0].depth == doctest::Approx(2.0 - 0.5 * s.head_width).epsilon(0.05));
  // Candidates are sorted and at least 20 px apart.
  for (std::size_t i = 1; i < heads.size(); ++i) {
    CHECK(heads[i].score >= heads[i - 1].score);
    for (std::size_t j = 0; j < i; ++j) CHECK((heads[i].centre - heads[j].centre).norm() >= 20.0);
  }
}

TEST_CASE("head detector: a head-sized fist at the end of a hanging arm is not a head") {
  // A hand-drawn silhouette at 2 m: a torso, a head smaller than the template on top,
  // and an arm hanging apart from the torso that ends in an ellipse of exactly the
  // template's size. Alone, eq. 7.12 prefers the fist (it fits the outline better than
  // the smaller real head); the checks above the crown and below the centre reject it.
  const pinhole_camera camera{200.0, 200.0, 87.5, 71.5, 176, 144};
  const double z = 2.0;
  const head_detector_options template_size{.head_width = 0.18, .head_height = 0.234};
  const double a = camera.fx * 0.5 * template_size.head_width / z,
               b = camera.fy * 0.5 * template_size.head_height / z;
  const auto inside_ellipse = [](double x, double y, double cx, double cy, double ax, double by) {
    const double u = (x - cx) / ax, v = (y - cy) / by;
    return u * u + v * v <= 1.0;
  };
  const double fist_x = 120, fist_y = 100;
  // The silhouette with an arm `arm_half` pixels either side of its axis.
  const auto frame = [&](double arm_half) {
    image<float> depth(camera.height, camera.width);
    depth.setConstant(3.2f);  // a wall beyond D_max
    for (index_t y = 0; y < depth.rows(); ++y)
      for (index_t x = 0; x < depth.cols(); ++x) {
        const double px = static_cast<double>(x), py = static_cast<double>(y);
        const bool head = inside_ellipse(px, py, 80, 30, 0.8 * a, 1.1 * b);
        const bool torso = px >= 62 && px <= 98 && py >= 41 && py <= 140;
        const bool arm = std::abs(px - fist_x) <= arm_half && py >= 45 && py <= fist_y;
        const bool fist = inside_ellipse(px, py, fist_x, fist_y, a, b);
        if (head || torso || arm || fist) depth(y, x) = static_cast<float>(z);
      }
    return compute_depth_features(depth, camera);
  };
  const auto near_fist = [&](const std::vector<head_candidate>& heads) {
    for (const auto& h : heads)
      if ((h.centre - point2d(fist_x, fist_y)).norm() < 6.0) return true;
    return false;
  };
  head_detector_options unchecked = template_size;
  unchecked.min_foreground_below = 0;
  unchecked.max_foreground_above = 1;
  const depth_features f = frame(2.0);
  const auto all = detect_heads(f, unchecked);
  REQUIRE_FALSE(all.empty());
  CHECK((all[0].centre - point2d(fist_x, fist_y)).norm() < 6.0);  // the fist wins alone
  const auto heads = detect_heads(f, template_size);
  REQUIRE_FALSE(heads.empty());
  CHECK_FALSE(near_fist(heads));
  CHECK((heads[0].centre - point2d(80, 30)).norm() < 6.0);
  // Each check alone: nothing is under the fist; a thick arm is above it (a thin one
  // can slip between the samples above a tilted outline, which is why both are kept).
  head_detector_options below_only = unchecked, above_only = unchecked;
  below_only.min_foreground_below = template_size.min_foreground_below;
  above_only.max_foreground_above = template_size.max_foreground_above;
  CHECK_FALSE(near_fist(detect_heads(f, below_only)));
  const depth_features thick = frame(0.6 * a);
  CHECK(near_fist(detect_heads(thick, unchecked)));
  CHECK_FALSE(near_fist(detect_heads(thick, above_only)));
}

TEST_CASE("hand candidates: skeleton ends for profile arms, closest points for a pointing arm") {
  const body_shape s;
  const upper_body_pose pose = arms_out(s);
  const depth_features f = compute_depth_features(render_frame(pose, s), sr3000);
  const auto hands = detect_hands(f);
  auto nearest = [&](const point3d& truth) {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& h : hands) best = std::min(best, pixel_distance(h.pixel, truth));
    return best;
  };
  CHECK(nearest(pose.hand_l) < 6.0);
  CHECK(nearest(pose.hand_r) < 6.0);

  upper_body_pose pointing = neutral_pose(s, 2.0);
  pointing.elbow_l = pointing.shoulder_l() + Eigen::Vector3d(0.05, 0.1, -s.upper_arm_length * 0.9);
  pointing.hand_l = pointing.elbow_l + Eigen::Vector3d(0.0, 0.0, -s.forearm_length);
  const depth_features fp = compute_depth_features(render_frame(pointing, s), sr3000);
  const auto close = detect_hands(fp);
  // The pointing hand is the nearest point of the frame (it may be a skeleton end too).
  bool found = false;
  for (const auto& h : close)
    if (pixel_distance(h.pixel, pointing.hand_l) < 6.0 &&
        h.depth == doctest::Approx(pointing.hand_l.z()).epsilon(0.02))
      found = true;
  CHECK(found);
}

namespace {
// A frame of rectangles at their depths in front of a 3.5 m wall (beyond D_max).
struct box {
  index_t x, y, w, h;
  float z;
};
depth_features boxes_frame(const std::vector<box>& boxes) {
  image<float> depth = make_image<float>(176, 144, 3.5f);
  for (const box& b : boxes)
    for (index_t y = b.y; y < b.y + b.h; ++y)
      for (index_t x = b.x; x < b.x + b.w; ++x) depth(y, x) = b.z;
  return compute_depth_features(depth, sr3000);
}
bool has_candidate_near(const std::vector<hand_candidate>& hands, double x, double y,
                        double tolerance) {
  for (const auto& h : hands)
    if ((h.pixel - point2d(x, y)).norm() <= tolerance) return true;
  return false;
}
}  // namespace

TEST_CASE("hand candidates: long branches before spurs, and slots kept for close points") {
  // A body (a bar) with ten short spurs along its top and one long arm hanging from its
  // bottom: every spur tip comes before the arm's tip in raster order, and only the arm's
  // end is on a long branch.
  std::vector<box> parts = {{20, 40, 120, 7, 2.0f}, {70, 47, 3, 45, 2.0f}};
  for (index_t i = 0; i < 10; ++i) parts.push_back({30 + 10 * i, 35, 2, 5, 2.0f});
  const depth_features f = boxes_frame(parts);
  const hand_detector_options o{.min_separation = 5.0, .max_closest = 0, .max_candidates = 4};
  const auto hands = detect_hands(f, o);
  REQUIRE(hands.size() == 4);
  CHECK(has_candidate_near(hands, 71, 91, 3.0));  // the arm's tip, whatever the spurs
  // Branch lengths: the arm's is its length (to the junction where it leaves the bar),
  // a spur's a few pixels.
  const image<std::uint8_t> skeleton = thin(f.foreground);
  const std::vector<point2i> ends = skeleton_end_points(skeleton);
  const std::vector<index_t> lengths = skeleton_branch_lengths(skeleton, ends);
  for (std::size_t i = 0; i < ends.size(); ++i) {
    CAPTURE(ends[i].transpose());
    if (ends[i].y() > 80) CHECK(lengths[i] > 35);
    if (ends[i].y() < 40) CHECK(lengths[i] < 10);
  }

  // Two arms held out (long skeleton branches) and a hand in front of the chest, 40 cm
  // nearer than the body and not a skeleton end: with two slots, one is kept for it.
  const depth_features g = boxes_frame({{60, 30, 40, 80, 2.0f},
                                        {10, 40, 50, 4, 2.0f},
                                        {100, 40, 50, 4, 2.0f},
                                        {76, 70, 8, 8, 1.6f}});
  const auto two = detect_hands(g, hand_detector_options{.max_closest = 1, .max_candidates = 2});
  REQUIRE(two.size() == 2);
  CHECK(two[1].source == hand_source::closest_point);
  CHECK(has_candidate_near({two[1]}, 80, 74, 6.0));
  CHECK(two[1].depth == doctest::Approx(1.6));
  CHECK(two[0].source == hand_source::skeleton_end);
  CHECK((has_candidate_near({two[0]}, 10, 42, 4.0) || has_candidate_near({two[0]}, 149, 42, 4.0)));

  // A hand pointing at the camera, 40 cm in front of the chest and 19 px from the end of
  // a spur of the body (as a foreshortened arm's stub ends beside its own hand): a hand of
  // its own, not the spur's, unless depth is ignored in telling them apart.
  const depth_features p = boxes_frame({{60, 30, 40, 80, 2.0f},
                                        {10, 40, 50, 4, 2.0f},
                                        {100, 72, 12, 3, 2.0f},
                                        {90, 70, 6, 6, 1.6f}});
  const auto own_hand = [&](const hand_detector_options& opts) {
    for (const auto& h : detect_hands(p, opts))
      if (h.source == hand_source::closest_point && (h.pixel - point2d(92.5, 72.5)).norm() < 4.0)
        return true;
    return false;
  };
  bool spur_end = false;  // the premise: the spur's end is a candidate within min_separation
  for (const auto& h : detect_hands(p, hand_detector_options{.max_closest = 0}))
    spur_end = spur_end || (h.pixel - point2d(111, 73)).norm() < 3.0;
  REQUIRE(spur_end);
  CHECK(own_hand(hand_detector_options{}));
  CHECK_FALSE(own_hand(hand_detector_options{.same_hand_depth = 1.0}));

  // A dropout (no measurement) one pixel from an arm's tip: the hole is filled before
  // thinning, so the tip is still an end point, with a measured depth.
  image<float> depth = make_image<float>(176, 144, 3.5f);
  for (index_t y = 30; y < 110; ++y)
    for (index_t x = 60; x < 100; ++x) depth(y, x) = 2.0f;
  for (index_t y = 40; y < 45; ++y)
    for (index_t x = 100; x < 150; ++x) depth(y, x) = 2.0f;
  depth(42, 146) = 0.0f;
  const depth_features holed = compute_depth_features(depth, sr3000);
  const auto tips = detect_hands(holed, hand_detector_options{.max_closest = 0});
  bool tip = false;
  for (const auto& c : tips)
    if ((c.pixel - point2d(149, 42)).norm() <= 4.0) tip = c.depth == doctest::Approx(2.0);
  CHECK(tip);
  CHECK_FALSE(has_candidate_near(
      detect_hands(holed, hand_detector_options{.max_closest = 0, .max_hole_area = 0}), 149, 42,
      4.0));
}

TEST_CASE("forearm from a hand: orientation by edges, elbow by eq. 7.13") {
  const body_shape s;
  const upper_body_pose pose = arms_out(s);
  const depth_features f = compute_depth_features(render_frame(pose, s), sr3000);
  const point2d hand_px = sr3000.project(pose.hand_r);
  const hand_candidate hand{hand_px, detail::depth_at(f, hand_px), hand_source::skeleton_end};
  forearm_candidate c;
  REQUIRE(
      forearm_from_hand(f, hand, forearm_detector_options{.forearm_length = s.forearm_length}, c));
  INFO("elbow ", c.elbow.transpose(), " truth ", pose.elbow_r.transpose());
  CHECK((c.elbow - pose.elbow_r).head<2>().norm() < 0.05);
  CHECK((c.hand - c.elbow).norm() == doctest::Approx(s.forearm_length));
}

TEST_CASE("fitted forearm cylinders with the torso removed") {
  const body_shape s;
  upper_body_pose pose = neutral_pose(s, 2.0);
  // The left forearm held across in front of the body, 30 cm in front of the torso.
  pose.elbow_l = pose.shoulder_l() + Eigen::Vector3d(0.05, s.upper_arm_length * 0.6, -0.25);
  pose.hand_l = pose.elbow_l + Eigen::Vector3d(-s.forearm_length * 0.97, -0.05, -0.05);
  const depth_features f = compute_depth_features(render_frame(pose, s), sr3000);
  image<std::uint8_t> torso = image<std::uint8_t>::Zero(f.depth.rows(), f.depth.cols());
  mark_cylinder_pixels(f, pose.lower_neck, pose.pelvis(), 0.5 * s.torso_width, 0.04, torso);
  mark_cylinder_pixels(f, pose.top_head(), pose.lower_neck, 0.5 * s.head_width, 0.04, torso);
  const forearm_detector_options options{.forearm_length = s.forearm_length,
                                         .forearm_width = s.forearm_width};
  const auto fits = fit_forearm_cylinders(f, options, &torso);
  REQUIRE_FALSE(fits.empty());
  const point2d truth_mid = 0.5 * (sr3000.project(pose.hand_l) + sr3000.project(pose.elbow_l));
  bool found = false;
  for (const auto& c : fits) {
    const point2d mid = 0.5 * (c.hand_pixel + c.elbow_pixel);
    const point2d d = sr3000.project(pose.hand_l) - sr3000.project(pose.elbow_l);
    double da = std::fmod(std::abs(c.angle - std::atan2(d.y(), d.x())), std::numbers::pi);
    da = std::min(da, std::numbers::pi - da);
    if ((mid - truth_mid).norm() < 8.0 && da < 0.3) found = true;
  }
  CHECK(found);
  for (std::size_t i = 1; i < fits.size(); ++i) CHECK(fits[i].score >= fits[i - 1].score);
}

TEST_CASE("blank, saturated and NaN frames give no candidates and no NaN") {
  image<float> blank = image<float>::Zero(144, 176);
  const depth_features fb = compute_depth_features(blank, sr3000);
  CHECK(fb.foreground_pixels == 0);
  CHECK(detect_heads(fb).empty());
  CHECK(detect_hands(fb).empty());
  CHECK(fit_forearm_cylinders(fb).empty());
  image<float> nan = image<float>::Constant(144, 176, std::numeric_limits<float>::quiet_NaN());
  CHECK(detect_heads(compute_depth_features(nan, sr3000)).empty());
  image<float> flat = image<float>::Constant(144, 176, 1.0f);  // everything foreground, no edges
  const depth_features ff = compute_depth_features(flat, sr3000);
  for (const auto& h : detect_heads(ff)) CHECK(std::isfinite(h.score));
  for (const auto& h : detect_hands(ff)) CHECK(std::isfinite(h.depth));
}

TEST_CASE("detectors reject bad input naming the parameter") {
  image<float> small = image<float>::Zero(10, 10);
  CHECK_THROWS_NAMING(compute_depth_features(small, sr3000), "depth");
  const image<float> zero = image<float>::Zero(144, 176);
  CHECK_THROWS_NAMING(compute_depth_features(zero, sr3000, depth_features_options{.max_depth = -1}),
                      "max_depth");
  const depth_features f = compute_depth_features(zero, sr3000);
  CHECK_THROWS_NAMING(detect_heads(f, head_detector_options{.head_width = 0}), "head_width");
  CHECK_THROWS_NAMING(detect_heads(f, head_detector_options{.min_foreground_below = -0.1}),
                      "min_foreground_below");
  CHECK_THROWS_NAMING(detect_heads(f, head_detector_options{.max_foreground_above = 1.5}),
                      "max_foreground_above");
  CHECK_THROWS_NAMING(detect_heads(f, head_detector_options{.max_candidates = 0}),
                      "max_candidates");
  CHECK_THROWS_NAMING(detect_hands(f, hand_detector_options{.min_separation = std::nan("")}),
                      "min_separation");
  CHECK_THROWS_NAMING(detect_hands(f, hand_detector_options{.max_hole_area = -1.0}),
                      "max_hole_area");
  CHECK_THROWS_NAMING(detect_hands(f, hand_detector_options{.max_hole_area = std::nan("")}),
                      "max_hole_area");
  CHECK_THROWS_NAMING(detect_hands(f, hand_detector_options{.same_hand_depth = -0.1}),
                      "same_hand_depth");
  CHECK_THROWS_NAMING(detect_hands(f, hand_detector_options{.same_hand_depth = std::nan("")}),
                      "same_hand_depth");
  image<std::uint8_t> wrong = image<std::uint8_t>::Zero(3, 3);
  CHECK_THROWS_NAMING(detect_hands(f, {}, &wrong), "exclude");
  CHECK_THROWS_NAMING(fit_forearm_cylinders(f, {}, &wrong), "exclude");
  CHECK_THROWS_NAMING(fit_forearm_cylinders(f, forearm_detector_options{.forearm_length = 0}),
                      "forearm_length");
  image<std::uint8_t> small_mask = image<std::uint8_t>::Zero(3, 3);
  const point3d p0(0, 0, 2), p1(0, 0.5, 2);
  CHECK_THROWS_NAMING(mark_cylinder_pixels(f, p0, p1, 0.1, 0.04, small_mask), "mask");
  image<std::uint8_t> mask = image<std::uint8_t>::Zero(144, 176);
  CHECK_THROWS_NAMING(mark_cylinder_pixels(f, p0, p1, -0.1, 0.04, mask), "radius");
  CHECK_THROWS_NAMING(mark_cylinder_pixels(f, point3d(std::nan(""), 0, 2), p1, 0.1, 0.04, mask),
                      "a, b");
}
