#include <articulate/body/pose_prior.hpp>

#include <articulate/core/random.hpp>

#include "test_support.hpp"

#include <cmath>
#include <limits>
#include <numbers>

using namespace articulate;

namespace {
const pinhole_camera camera =
    pinhole_camera::from_horizontal_fov(176, 144, 47.0 * std::numbers::pi / 180.0);

// Puts the left arm's elbow and hand at image-plane directions from the shoulder
// (angles from +x, y down), keeping the model's lengths.
upper_body_pose with_left_arm(upper_body_pose p, const body_shape& s, double upper, double fore,
                              double fore_dz = 0.0) {
  const Eigen::Vector3d sh = p.shoulder_l();
  p.elbow_l = sh + s.upper_arm_length * Eigen::Vector3d(std::cos(upper), std::sin(upper), 0);
  const Eigen::Vector3d d = Eigen::Vector3d(std::cos(fore), std::sin(fore), fore_dz).normalized();
  p.hand_l = p.elbow_l + s.forearm_length * d;
  return p;
}
}  // namespace

TEST_CASE("limb term is 0 at the model's lengths and Gaussian around them") {
  const body_shape shape;
  const pose_prior prior(shape);
  const upper_body_pose neutral = neutral_pose(shape, 2.0);
  CHECK(prior.log_limb_term(neutral) == doctest::Approx(0.0).epsilon(1e-12));
  CHECK(prior.classify(neutral, camera) == impossible_pose::none);
  CHECK(prior.log_prior(neutral, camera) ==
        doctest::Approx(prior.log_limb_term(neutral) + prior.log_hanging_term(neutral)));
  CHECK(prior.log_hanging_term(neutral) < 0);  // its arms hang 0.35 rad out
  // Stretch the left forearm by 6 cm: one term of (0.06)^2 / (2 * 0.03^2) = 2.
  upper_body_pose stretched = neutral;
  stretched.hand_l = neutral.elbow_l + (neutral.hand_l - neutral.elbow_l) *
                                           ((shape.forearm_length + 0.06) / shape.forearm_length);
  CHECK(prior.log_limb_term(stretched) == doctest::Approx(-2.0));
  const pose_prior loose(shape, pose_prior_options{.length_sigma = 0.06});
  CHECK(loose.log_limb_term(stretched) == doctest::Approx(-0.5));
  // The shoulder line 6 cm lower, the arms moved down with it (their lengths unchanged):
  // the drop's own term, 2 again; a subject whose shoulders sit that low pays nothing.
  upper_body_pose dropped = neutral;
  dropped.shoulder_drop += 0.06;
  const Eigen::Vector3d down = 0.06 * neutral.pelvis_offset.normalized();
  for (Eigen::Vector3d* j : {&dropped.elbow_l, &dropped.hand_l, &dropped.elbow_r, &dropped.hand_r})
    *j += down;
  CHECK(prior.log_limb_term(dropped) == doctest::Approx(-2.0));
  body_shape low = shape;
  low.shoulder_drop += 0.06;
  CHECK(pose_prior(low).log_limb_term(dropped) == doctest::Approx(0.0).epsilon(1e-12));
  CHECK(pose_prior(low).log_limb_term(neutral) == doctest::Approx(-2.0));
  body_shape bad = shape;
  bad.shoulder_drop = -0.01;
  CHECK_THROWS_NAMING(bad.validate(), "shoulder_drop");
  bad.shoulder_drop = shape.torso_length;
  CHECK_THROWS_NAMING(bad.validate(), "shoulder_drop");
}

TEST_CASE("each impossible class of Fig. 7.6 is rejected, its possible neighbour is not") {
  const body_shape s;
  const pose_prior prior(s);
  const upper_body_pose base = neutral_pose(s, 2.0);
  const double pi = std::numbers::pi;

  // (a) head below the lower neck.
  upper_body_pose a = base;
  a.head_offset = Eigen::Vector3d(0, 0.2, 0);
  CHECK(prior.classify(a, camera) == impossible_pose::head_below_neck);
  CHECK(prior.log_prior(a, camera) == -std::numeric_limits<double>::infinity());
  a.head_offset = Eigen::Vector3d(0.05, -0.25, 0.05);  // tilted, still above
  CHECK(prior.classify(a, camera) == impossible_pose::none);

  // (b) upper arms crossing: the left elbow reaches far to the right past the right one.
  upper_body_pose b = base;
  b.elbow_l = base.shoulder_r() + Eigen::Vector3d(-0.15, 0.1, -0.1);
  b.hand_l = b.elbow_l + Eigen::Vector3d(0, 0.28, 0);
  b.elbow_r = base.shoulder_r() + Eigen::Vector3d(0.05, 0.28, 0);
  CHECK(prior.classify(b, camera) == impossible_pose::upper_arms_cross);

  // (c) elbow above both shoulder and hand ("elbow pointing up") ...
  const upper_body_pose c = with_left_arm(base, s, -pi / 4, pi / 4);  // up-right, then down-right
  CHECK(prior.classify(c, camera) == impossible_pose::elbow_points_up);
  // ... while a waving arm (elbow level, hand up) and a raised straight arm are fine.
  CHECK(prior.classify(with_left_arm(base, s, 0.0, -pi / 2), camera) == impossible_pose::none);
  CHECK(prior.classify(with_left_arm(base, s, -pi / 3, -pi / 3), camera) == impossible_pose::none);

  // (d) the left upper arm crosses the torso axis and the forearm folds back down.
  const upper_body_pose d = with_left_arm(base, s, pi - 0.5, pi / 2 - 0.2, 0.0);
  CHECK(prior.classify(d, camera) == impossible_pose::arm_folds_over_torso);
  // Crossing the torso with a nearly straight arm is possible (reaching across).
  CHECK(prior.classify(with_left_arm(base, s, pi - 0.5, pi - 0.45), camera) ==
        impossible_pose::none);
}

TEST_CASE(
    "class (e): an elbow bent under min_elbow_angle is impossible, at any turn about the upper "
    "arm") {
  const body_shape s;
  const pose_prior prior(s);
  const double limit = prior.options().min_elbow_angle;
  REQUIRE(limit > 0.3);
  const pose_prior off(s, pose_prior_options{.min_elbow_angle = 0});
  const upper_body_pose base = neutral_pose(s, 2.0);
  const double pi = std::numbers::pi;
  random_engine g(11);
  int overflexed = 0;
  for (int k = 0; k < 300; ++k) {
    // The left upper arm level and straight out (no other class can fire), the forearm
    // at angle t from pointing back along it, turned by psi about the upper arm.
    const double t = uniform(g, 1.0, 89.0) * pi / 180.0, psi = uniform(g, -pi, pi);
    if (std::abs(t - limit) < 0.5 * pi / 180.0) continue;
    upper_body_pose p = base;
    p.elbow_l = p.shoulder_l() + s.upper_arm_length * Eigen::Vector3d(1, 0, 0);
    p.hand_l =
        p.elbow_l + s.forearm_length * Eigen::Vector3d(-std::cos(t), std::sin(t) * std::cos(psi),
                                                       std::sin(t) * std::sin(psi));
    INFO("k=", k, " t=", t * 180 / pi, " psi=", psi);
    const bool expected = t < limit;
    overflexed += expected ? 1 : 0;
    CHECK(prior.classify(p, camera) ==
          (expected ? impossible_pose::elbow_overflexed : impossible_pose::none));
    CHECK(std::isinf(prior.log_prior(p, camera)) == expected);
    CHECK(off.classify(p, camera) == impossible_pose::none);
  }
  CHECK(overflexed > 50);  // both sides of the limit were tried
  // The right arm too; and a forearm of zero length has no angle and is left to the limb term.
  upper_body_pose r = base;
  r.hand_r =
      r.elbow_r + 0.05 * (r.shoulder_r() - r.elbow_r).normalized() + Eigen::Vector3d(0, 0, 0.01);
  CHECK(prior.classify(r, camera) == impossible_pose::elbow_overflexed);
  r.hand_r = r.elbow_r;
  CHECK(prior.classify(r, camera) == impossible_pose::none);
  CHECK_THROWS_NAMING(pose_prior(s, pose_prior_options{.min_elbow_angle = -0.1}),
                      "min_elbow_angle");
  CHECK_THROWS_NAMING(pose_prior(s, pose_prior_options{.min_elbow_angle = pi / 2}),
                      "min_elbow_angle");
  CHECK_THROWS_NAMING(pose_prior(s, pose_prior_options{.min_elbow_angle = std::nan("")}),
                      "min_elbow_angle");
}

TEST_CASE(
    "class (f): a shoulder line slid down the torso past max_shoulder_slide is impossible; raised "
    "is not") {
  const body_shape s;
  const pose_prior prior(s);
  const double limit = prior.options().max_shoulder_slide;
  const pose_prior off(
      s, pose_prior_options{.max_shoulder_slide = std::numeric_limits<double>::infinity()});
  const upper_body_pose base = neutral_pose(s, 2.0);
  int slid = 0;
  for (double offset = -0.2; offset <= 0.3 + 1e-9; offset += 0.01) {
    if (std::abs(offset - limit) < 0.002) continue;
    // The shoulder line moved along the torso by `offset`, the arms carried with it, so
    // no other class can fire.
    upper_body_pose p = base;
    p.shoulder_drop = s.shoulder_drop + offset;
    const Eigen::Vector3d shift = offset * base.pelvis_offset.normalized();
    for (Eigen::Vector3d* j : {&p.elbow_l, &p.hand_l, &p.elbow_r, &p.hand_r}) *j += shift;
    INFO("offset=", offset);
    const bool expected = offset > limit;
    slid += expected ? 1 : 0;
    CHECK(prior.classify(p, camera) ==
          (expected ? impossible_pose::shoulders_slid_down : impossible_pose::none));
    CHECK(off.classify(p, camera) == impossible_pose::none);
  }
  CHECK(slid > 10);
  // Measured from the subject's own drop: a subject whose shoulders sit lower is not slid.
  body_shape low = s;
  low.shoulder_drop += 0.1;
  upper_body_pose q = base;
  q.shoulder_drop = low.shoulder_drop;
  CHECK(prior.classify(q, camera) == impossible_pose::shoulders_slid_down);
  CHECK(pose_prior(low).classify(q, camera) == impossible_pose::none);
  for (const double bad : {0.0, -0.1, std::nan("")})
    CHECK_THROWS_NAMING(pose_prior(s, pose_prior_options{.max_shoulder_slide = bad}),
                        "max_shoulder_slide");
}

TEST_CASE("a joint behind the camera is impossible; bad options throw") {
  const body_shape s;
  const pose_prior prior(s);
  upper_body_pose p = neutral_pose(s, 2.0);
  p.hand_r.z() = -0.1;
  CHECK(prior.classify(p, camera) != impossible_pose::none);
  CHECK_THROWS_NAMING(pose_prior(s, pose_prior_options{.length_sigma = 0}), "length_sigma");
  CHECK_THROWS_NAMING(pose_prior(s, pose_prior_options{.length_sigma = std::nan("")}),
                      "length_sigma");
  CHECK_THROWS_NAMING(pose_prior(s, pose_prior_options{.min_crossing_elbow_angle = 4.0}),
                      "min_crossing_elbow_angle");
  CHECK_THROWS_NAMING(pose_prior(s, pose_prior_options{.elbow_up_margin = -1}), "elbow_up_margin");
  CHECK_THROWS_NAMING(pose_prior(s, pose_prior_options{.hanging_upper_arm_weight = -1}),
                      "hanging_upper_arm_weight");
  CHECK_THROWS_NAMING(pose_prior(s, pose_prior_options{.hanging_forearm_weight = std::nan("")}),
                      "hanging_forearm_weight");
  body_shape bad = s;
  bad.forearm_length = 0;
  CHECK_THROWS_NAMING(pose_prior(bad), "forearm_length");
}

TEST_CASE("segment crossing and interior angle helpers") {
  using V = Eigen::Vector2d;
  CHECK(detail::segments_cross(V(0, 0), V(2, 2), V(0, 2), V(2, 0)));
  CHECK_FALSE(detail::segments_cross(V(0, 0), V(1, 1), V(2, 0), V(3, 1)));
  CHECK_FALSE(
      detail::segments_cross(V(0, 0), V(2, 0), V(1, 0), V(1, 1)));  // touching is not crossing
  CHECK(detail::interior_angle(Eigen::Vector3d(1, 0, 0), Eigen::Vector3d::Zero(),
                               Eigen::Vector3d(0, 1, 0)) == doctest::Approx(std::numbers::pi / 2));
  CHECK(detail::interior_angle(Eigen::Vector3d(1, 0, 0), Eigen::Vector3d::Zero(),
                               Eigen::Vector3d(-1, 0, 0)) == doctest::Approx(std::numbers::pi));
}

TEST_CASE("crossing classes are judged in the body's frontal view: a turned subject's arms pass") {
  const body_shape s;
  const pose_prior prior(s);  // crossing_view::body_front
  const pose_prior thesis(s, pose_prior_options{.crossings = crossing_view::image});
  const double pi = std::numbers::pi;
  // Facing the camera, both views agree on every fixture of Fig. 7.6 and on the neutral pose.
  const upper_body_pose base = neutral_pose(s, 2.0);
  upper_body_pose crossed = base;
  crossed.elbow_l = base.shoulder_r() + Eigen::Vector3d(-0.15, 0.1, -0.1);
  crossed.hand_l = crossed.elbow_l + Eigen::Vector3d(0, 0.28, 0);
  crossed.elbow_r = base.shoulder_r() + Eigen::Vector3d(0.05, 0.28, 0);
  for (const upper_body_pose& p : {base, crossed, with_left_arm(base, s, pi - 0.5, pi / 2 - 0.2),
                                   with_left_arm(base, s, pi - 0.5, pi - 0.45)})
    CHECK(prior.classify(p, camera) == thesis.classify(p, camera));
  CHECK(prior.classify(crossed, camera) == impossible_pose::upper_arms_cross);

  // In profile right of the image centre, facing image-left (the shoulder line along the
  // view ray: the left shoulder 0.18 m farther away, so nearer the image centre).
  upper_body_pose side = base;
  side.lower_neck = Eigen::Vector3d(0.4, -0.25, 2.0);
  side.shoulder_phi = pi / 2;
  const auto [sl, sr] = side.shoulders();
  const Eigen::Vector3d down(0, 1, 0), forward(-1, 0, 0);
  // Walking: the left arm swings back, the right one forward. In the image the upper arms
  // cross (each starts on the other's side); seen from the body's front both hang down.
  upper_body_pose walking = side;
  walking.elbow_l = sl + s.upper_arm_length * (std::cos(0.4) * down - std::sin(0.4) * forward);
  walking.hand_l =
      walking.elbow_l + s.forearm_length * (std::cos(0.6) * down - std::sin(0.6) * forward);
  walking.elbow_r = sr + s.upper_arm_length * (std::cos(0.4) * down + std::sin(0.4) * forward);
  walking.hand_r =
      walking.elbow_r + s.forearm_length * (std::cos(0.2) * down + std::sin(0.2) * forward);
  CHECK(thesis.classify(walking, camera) == impossible_pose::upper_arms_cross);
  CHECK(prior.classify(walking, camera) == impossible_pose::none);
  // Carrying: the near (right) upper arm hangs slightly forward, the forearm level in front
  // (elbow at 90 degrees). In the image the upper arm crosses the torso's axis with a bent
  // elbow, class (d); from the body's front it hangs at its side.
  upper_body_pose carrying = side;
  carrying.elbow_l = sl + s.upper_arm_length * down;
  carrying.hand_l = carrying.elbow_l + s.forearm_length * forward;
  carrying.elbow_r = sr + s.upper_arm_length * (std::cos(0.15) * down + std::sin(0.15) * forward);
  carrying.hand_r =
      carrying.elbow_r + s.forearm_length * (std::cos(1.72) * down + std::sin(1.72) * forward);
  CHECK(thesis.classify(carrying, camera) == impossible_pose::arm_folds_over_torso);
  CHECK(prior.classify(carrying, camera) == impossible_pose::none);
  // An arm that truly folds across the chest of the turned body is still impossible: the
  // left elbow crosses to the right side of the body's midline, the forearm folded back.
  upper_body_pose folded = side;
  const Eigen::Vector3d across = (sl - sr).normalized();
  folded.elbow_l = sl + s.upper_arm_length * (std::cos(1.1) * down - std::sin(1.1) * across);
  folded.hand_l =
      folded.elbow_l + s.forearm_length * (std::cos(0.3) * down + std::sin(0.3) * across);
  CHECK(prior.classify(folded, camera) == impossible_pose::arm_folds_over_torso);

  const auto bad = static_cast<crossing_view>(7);
  CHECK_THROWS_NAMING(pose_prior(s, pose_prior_options{.crossings = bad}), "crossings");
}

TEST_CASE("hanging-arm term: w (1 - cos) per segment from the torso's down direction") {
  const body_shape s;
  const pose_prior prior(s);  // weights 4 (upper arm) and 2 (forearm)
  const double pi = std::numbers::pi;
  upper_body_pose p = neutral_pose(s, 2.0);
  // Every segment straight down the torso: nothing to pay.
  p = with_left_arm(p, s, pi / 2, pi / 2);
  const auto [sl, sr] = p.shoulders();
  p.elbow_r = sr + s.upper_arm_length * Eigen::Vector3d(0, 1, 0);
  p.hand_r = p.elbow_r + s.forearm_length * Eigen::Vector3d(0, 1, 0);
  CHECK(prior.log_hanging_term(p) == doctest::Approx(0.0).scale(1));
  // Left upper arm horizontal, forearm down: 4 (1 - 0). Both segments straight up: 4 * 2 + 2 * 2.
  CHECK(prior.log_hanging_term(with_left_arm(p, s, 0.0, pi / 2)) == doctest::Approx(-4.0));
  CHECK(prior.log_hanging_term(with_left_arm(p, s, -pi / 2, -pi / 2)) == doctest::Approx(-12.0));
  // Forearm pointing at the camera (along +z): perpendicular to the torso, 2.
  upper_body_pose pointing = p;
  pointing.hand_l = pointing.elbow_l + s.forearm_length * Eigen::Vector3d(0, 0, -1);
  CHECK(prior.log_hanging_term(pointing) == doctest::Approx(-2.0));
  // Measured from the torso, not the image: a torso leaning 90 degrees makes the
  // image-vertical arms horizontal to it.
  upper_body_pose leaning = p;
  leaning.pelvis_offset = Eigen::Vector3d(s.torso_length, 0, 0);
  const auto [ll, lr] = leaning.shoulders();
  leaning.elbow_l = ll + s.upper_arm_length * Eigen::Vector3d(0, 1, 0);
  leaning.hand_l = leaning.elbow_l + s.forearm_length * Eigen::Vector3d(0, 1, 0);
  leaning.elbow_r = lr + s.upper_arm_length * Eigen::Vector3d(0, 1, 0);
  leaning.hand_r = leaning.elbow_r + s.forearm_length * Eigen::Vector3d(0, 1, 0);
  CHECK(prior.log_hanging_term(leaning) == doctest::Approx(-12.0));
  // Off (the thesis' prior) and the log_prior sum.
  const pose_prior off(
      s, pose_prior_options{.hanging_upper_arm_weight = 0, .hanging_forearm_weight = 0});
  CHECK(off.log_hanging_term(with_left_arm(p, s, -pi / 2, -pi / 2)) == 0.0);
  const upper_body_pose raised = with_left_arm(p, s, -pi / 2, -pi / 2);
  CHECK(prior.log_prior(raised, camera) - off.log_prior(raised, camera) == doctest::Approx(-12.0));
  // A non-finite pose is named, never answered with NaN (both public terms).
  upper_body_pose broken = p;
  broken.elbow_l.y() = std::nan("");
  CHECK_THROWS_NAMING(prior.log_hanging_term(broken), "elbow_l");
  CHECK_THROWS_NAMING(prior.log_limb_term(broken), "elbow_l");
  CHECK(prior.log_prior(broken, camera) == -std::numeric_limits<double>::infinity());
}

TEST_CASE("shoulder-tilt term: tilt^2 / (2 sigma^2) from square to the torso axis, free to turn") {
  const body_shape s;
  const double pi = std::numbers::pi, sigma = 5.0 * pi / 180.0;
  const pose_prior prior(s);  // sigma_t = 5 degrees
  CHECK(prior.options().shoulder_tilt_sigma == doctest::Approx(sigma));
  const upper_body_pose p = neutral_pose(s, 2.0);
  CHECK(prior.log_shoulder_tilt_term(p) == doctest::Approx(0.0).scale(1));
  // Tilted in the image by a (theta): -a^2 / (2 sigma^2), the same either way.
  for (const double a : {0.05, 0.2, 0.6}) {
    upper_body_pose tilted = p;
    tilted.shoulder_theta = a;
    CHECK(prior.log_shoulder_tilt_term(tilted) == doctest::Approx(-a * a / (2 * sigma * sigma)));
    tilted.shoulder_theta = -a;
    CHECK(prior.log_shoulder_tilt_term(tilted) == doctest::Approx(-a * a / (2 * sigma * sigma)));
  }
  // Turning about the torso axis (phi, a subject turning sideways) keeps the line square.
  upper_body_pose turned = p;
  turned.shoulder_phi = 1.2;
  CHECK(prior.log_shoulder_tilt_term(turned) == doctest::Approx(0.0).scale(1));
  // Measured from the torso, not the image: a torso leaning by b with the line tilted by
  // the same b is square; the image-level line on it tilts by b.
  upper_body_pose leaning = p;
  const double b = 0.3;
  leaning.pelvis_offset = s.torso_length * Eigen::Vector3d(-std::sin(b), std::cos(b), 0);
  leaning.shoulder_theta = b;
  CHECK(prior.log_shoulder_tilt_term(leaning) == doctest::Approx(0.0).scale(1));
  leaning.shoulder_theta = 0;
  CHECK(prior.log_shoulder_tilt_term(leaning) == doctest::Approx(-b * b / (2 * sigma * sigma)));
  // In log_prior's sum, and off at sigma 0 (the thesis' prior).
  upper_body_pose tilted = p;
  tilted.shoulder_theta = 0.2;
  const pose_prior off(s, pose_prior_options{.shoulder_tilt_sigma = 0});
  CHECK(off.log_shoulder_tilt_term(tilted) == 0.0);
  CHECK(prior.log_prior(tilted, camera) - off.log_prior(tilted, camera) ==
        doctest::Approx(prior.log_shoulder_tilt_term(tilted)));
  // A shoulder line along the torso axis is the largest tilt, pi/2, never NaN.
  upper_body_pose along = p;
  along.shoulder_theta = pi / 2;
  CHECK(prior.log_shoulder_tilt_term(along) ==
        doctest::Approx(-(pi / 2) * (pi / 2) / (2 * sigma * sigma)));
  // Bad input is named.
  CHECK_THROWS_NAMING(pose_prior(s, pose_prior_options{.shoulder_tilt_sigma = -0.1}),
                      "shoulder_tilt_sigma");
  CHECK_THROWS_NAMING(pose_prior(s, pose_prior_options{.shoulder_tilt_sigma = std::nan("")}),
                      "shoulder_tilt_sigma");
  upper_body_pose broken = p;
  broken.hand_r.x() = std::numeric_limits<double>::infinity();
  CHECK_THROWS_NAMING(prior.log_shoulder_tilt_term(broken), "hand_r");
}

TEST_CASE("a negative shoulder separation is ruled out, not scored as its mirror") {
  // The joints of separation -w equal those of +w with the shoulder line turned half round,
  // so a prior reading only the joints would score it; the renderer rejects such a pose.
  const body_shape s;
  const pose_prior prior(s);
  upper_body_pose p = neutral_pose(s, 2.0);
  CHECK(std::isfinite(prior.log_prior(p, camera)));
  p.shoulder_separation = -0.01;
  CHECK(prior.log_prior(p, camera) == -std::numeric_limits<double>::infinity());
  p.shoulder_separation = 0.0;
  CHECK(std::isfinite(prior.log_prior(p, camera)) ==
        (prior.classify(p, camera) == impossible_pose::none));
}
