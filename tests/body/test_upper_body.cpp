#include <articulate/body/upper_body.hpp>
#include <articulate/core/random.hpp>

#include "test_support.hpp"

#include <cmath>
#include <limits>
#include <numbers>

using namespace articulate;

namespace {
upper_body_pose random_pose(random_engine& g) {
  upper_body_pose p = neutral_pose(body_shape{}, uniform(g, 1.5, 2.5));
  upper_body_parameters v = to_parameters(p);
  for (std::size_t i = 0; i < upper_body_parameter_count; ++i)
    v[static_cast<Eigen::Index>(i)] += normal(g, 0.0, 0.05);
  v[9] = std::fabs(v[9]);
  return from_parameters(v);
}
}  // namespace

TEST_CASE("upper_body: parameter vector round trip and groups partition it") {
  random_engine g(7);
  for (int k = 0; k < 50; ++k) {
    const upper_body_pose p = random_pose(g);
    CHECK(from_parameters(to_parameters(p)) == p);
  }
  // The groups tile [0, 25) without gaps or overlaps, in schedule order.
  const parameter_range a = range_of(body_group::head_torso_shoulders);
  const parameter_range l = range_of(body_group::left_arm);
  const parameter_range r = range_of(body_group::right_arm);
  CHECK(a.offset == 0);
  CHECK(l.offset == a.offset + a.count);
  CHECK(r.offset == l.offset + l.count);
  CHECK(r.offset + r.count == upper_body_parameter_count);
  // Changing the left-arm group moves only the left elbow and hand.
  upper_body_pose p = random_pose(g);
  upper_body_parameters v = to_parameters(p);
  for (std::size_t i = l.offset; i < l.offset + l.count; ++i)
    v[static_cast<Eigen::Index>(i)] += 0.1;
  const joint_positions before = p.joints(), after = from_parameters(v).joints();
  for (joint j : all_joints) {
    const bool moved = !(before[index_of(j)] == after[index_of(j)]);
    CHECK(moved == (j == joint::elbow_l || j == joint::hand_l));
  }
}

TEST_CASE("upper_body: joints follow the sec. 7.2 parameterisation") {
  upper_body_pose p;
  p.lower_neck = {0.1, -0.2, 2.0};
  p.head_offset = {0, -0.25, 0.01};
  p.pelvis_offset = {0, 0.5, 0};
  p.shoulder_separation = 0.4;
  p.shoulder_theta = 0;
  p.shoulder_phi = 0;
  p.shoulder_drop = 0.1;
  const joint_positions j = p.joints();
  CHECK(j[index_of(joint::top_head)].isApprox(Eigen::Vector3d(0.1, -0.45, 2.01)));
  CHECK(j[index_of(joint::pelvis)].isApprox(Eigen::Vector3d(0.1, 0.3, 2.0)));
  // Shoulders 0.4 apart, 0.1 below the neck, subject's left at +x (image right).
  CHECK(j[index_of(joint::shoulder_l)].isApprox(Eigen::Vector3d(0.3, -0.1, 2.0)));
  CHECK(j[index_of(joint::shoulder_r)].isApprox(Eigen::Vector3d(-0.1, -0.1, 2.0)));
  // Tilting the shoulder line: phi moves the left shoulder away from the camera.
  p.shoulder_phi = 0.5;
  CHECK(p.shoulder_l().z() > 2.0);
  CHECK(p.shoulder_r().z() < 2.0);
  CHECK((p.shoulder_l() - p.shoulder_r()).norm() == doctest::Approx(0.4));
}

TEST_CASE("upper_body: from_joints inverts joints()") {
  random_engine g(11);
  for (int k = 0; k < 50; ++k) {
    const upper_body_pose p = random_pose(g);
    const upper_body_pose q = upper_body_pose::from_joints(p.joints());
    const joint_positions a = p.joints(), b = q.joints();
    for (std::size_t i = 0; i < joint_count; ++i) CHECK((a[i] - b[i]).norm() < 1e-12);
  }
}

TEST_CASE(
    "upper_body: shoulder_drop_of measures d from joints, off-axis shoulders projected; no torso "
    "gives 0") {
  random_engine g(12);
  for (int k = 0; k < 50; ++k) {
    const upper_body_pose p = random_pose(g);
    CHECK(upper_body_pose::shoulder_drop_of(p.joints()) ==
          doctest::Approx(p.shoulder_drop).epsilon(1e-12));
  }
  // Shoulders 0.1 below the neck and 0.05 to the side of the torso axis: d is still 0.1.
  joint_positions j{};
  j[index_of(joint::lower_neck)] = Eigen::Vector3d(0, 0, 2);
  j[index_of(joint::pelvis)] = Eigen::Vector3d(0, 0.5, 2);
  j[index_of(joint::shoulder_l)] = Eigen::Vector3d(0.25, 0.1, 2);
  j[index_of(joint::shoulder_r)] = Eigen::Vector3d(-0.15, 0.1, 2);
  CHECK(upper_body_pose::shoulder_drop_of(j) == doctest::Approx(0.1));
  j[index_of(joint::pelvis)] = j[index_of(joint::lower_neck)];
  CHECK(upper_body_pose::shoulder_drop_of(j) == 0.0);
}

TEST_CASE("upper_body: bad input throws naming the parameter") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  upper_body b;
  b.pose.hand_l.x() = nan;
  CHECK_THROWS_NAMING(b.validate(), "hand_l");
  b = upper_body{};
  b.pose.head_offset.z() = std::numeric_limits<double>::infinity();
  CHECK_THROWS_NAMING(b.validate(), "head_offset");
  b = upper_body{};
  b.pose.shoulder_theta = nan;
  CHECK_THROWS_NAMING(b.validate(), "shoulder_theta");
  b = upper_body{};
  b.pose.shoulder_separation = -0.1;
  CHECK_THROWS_NAMING(b.validate(), "shoulder_separation");
  b = upper_body{};
  b.shape.forearm_width = 0;
  CHECK_THROWS_NAMING(b.validate(), "forearm_width");
  b = upper_body{};
  b.shape.torso_width = -0.3;
  CHECK_THROWS_NAMING(b.validate(), "torso_width");
  b = upper_body{};
  b.shape.upper_arm_length = nan;
  CHECK_THROWS_NAMING(b.validate(), "upper_arm_length");
  CHECK_NOTHROW(upper_body{}.validate());
  body_shape s;
  s.set_widths(Eigen::Vector4d(0.2, 0.3, 0.11, 0.09));
  CHECK(s.widths_vector() == Eigen::Vector4d(0.2, 0.3, 0.11, 0.09));
}

TEST_CASE("torso_section_seen: the elliptic section's supports, against sampling its rim") {
  const body_shape shape;  // torso 0.32 wide, 0.20 deep
  const double a = 0.5 * shape.torso_width, b = 0.5 * shape.torso_depth;
  // Facing the camera: the full half width, its front half the depth before the axis;
  // turned sideways (the shoulder line along the view ray) the other way round; a round
  // torso (the thesis') never changes.
  upper_body_pose p = neutral_pose(shape, 2.0);
  p.lower_neck.x() = 0;
  CHECK(torso_section_seen(p, shape).half_width == doctest::Approx(a));
  CHECK(torso_section_seen(p, shape).half_depth == doctest::Approx(b));
  p.shoulder_phi = std::numbers::pi / 2;
  CHECK(torso_section_seen(p, shape).half_width == doctest::Approx(b));
  CHECK(torso_section_seen(p, shape).half_depth == doctest::Approx(a));
  p.shoulder_phi = std::numbers::pi / 4;
  CHECK(torso_section_seen(p, shape).half_width ==
        doctest::Approx(std::sqrt(0.5 * (a * a + b * b))));
  CHECK(torso_section_seen(p, shape).half_depth ==
        doctest::Approx(std::sqrt(0.5 * (a * a + b * b))));
  body_shape round = shape;
  round.torso_depth = round.torso_width;
  CHECK(torso_section_seen(p, round).half_width == a);
  CHECK(torso_section_seen(p, round).half_depth == a);

  // Random torsos anywhere in view: the largest offsets of the rim's points sideways
  // (n = axis x view ray) and towards the camera (the view ray made perpendicular to the
  // axis, reversed), by brute force.
  random_engine g(31);
  for (int k = 0; k < 200; ++k) {
    upper_body_pose q = random_pose(g);
    const double dx = uniform(g, -0.5, 0.5), dy = uniform(g, -0.5, 0.5);
    q.lower_neck += Eigen::Vector3d(dx, dy, 0);
    q.shoulder_theta = uniform(g, -0.4, 0.4);
    q.shoulder_phi = uniform(g, -1.6, 1.6);
    const Eigen::Vector3d axis = q.pelvis_offset.normalized();
    const auto [sl, sr] = q.shoulders();
    Eigen::Vector3d across = sl - sr;
    across = (across - across.dot(axis) * axis).normalized();
    const Eigen::Vector3d front = axis.cross(across);
    const Eigen::Vector3d middle = q.lower_neck + 0.5 * q.pelvis_offset;
    const Eigen::Vector3d n = axis.cross(middle).normalized();
    const Eigen::Vector3d towards = -(middle - middle.dot(axis) * axis).normalized();
    double widest = 0, nearest = 0;
    for (int i = 0; i < 20000; ++i) {
      const double t = 2 * std::numbers::pi * i / 20000.0;
      const Eigen::Vector3d rim = a * std::cos(t) * across + b * std::sin(t) * front;
      widest = std::max(widest, rim.dot(n));
      nearest = std::max(nearest, rim.dot(towards));
    }
    INFO("k=", k);
    const torso_section seen = torso_section_seen(q, shape);
    CHECK(seen.half_width == doctest::Approx(widest).epsilon(1e-6));
    CHECK(seen.half_depth == doctest::Approx(nearest).epsilon(1e-6));
  }

  // No torso axis: facing the camera by convention. Bad input throws naming it.
  upper_body_pose none = p;
  none.pelvis_offset.setZero();
  CHECK(torso_section_seen(none, shape).half_width == a);
  CHECK(torso_section_seen(none, shape).half_depth == b);
  body_shape bad = shape;
  bad.torso_depth = 0;
  CHECK_THROWS_NAMING(torso_section_seen(p, bad), "torso_depth");
  bad = shape;
  bad.torso_width = std::nan("");
  CHECK_THROWS_NAMING(torso_section_seen(p, bad), "torso_width");
  upper_body_pose broken = p;
  broken.shoulder_phi = std::numeric_limits<double>::infinity();
  CHECK_THROWS_NAMING(torso_section_seen(broken, shape), "shoulder_phi");
  broken = p;
  broken.pelvis_offset.y() = std::nan("");
  CHECK_THROWS_NAMING(torso_section_seen(broken, shape), "pelvis_offset");
  body_shape flat = shape;
  flat.torso_depth = -0.2;
  CHECK_THROWS_NAMING(flat.validate(), "torso_depth");
}

TEST_CASE(
    "with_arms_swung: straight arms of the model's lengths at the angle from hanging, in the "
    "body's frontal plane") {
  const body_shape s;
  random_engine g(21);
  for (int k = 0; k < 50; ++k) {
    upper_body_pose p = random_pose(g);
    const double angle = uniform(g, 0.0, std::numbers::pi);
    const upper_body_pose q = with_arms_swung(p, s, angle);
    INFO("k=", k, " angle=", angle);
    // Head, torso and shoulders untouched.
    CHECK(q.lower_neck == p.lower_neck);
    CHECK(q.pelvis_offset == p.pelvis_offset);
    CHECK(q.shoulder_l() == p.shoulder_l());
    const Eigen::Vector3d down = p.pelvis_offset.normalized();
    Eigen::Vector3d front =
        down.cross(p.shoulder_direction()).normalized();  // the frontal plane's normal
    for (const auto& [sh, e, h] : {std::tuple{q.shoulder_l(), q.elbow_l, q.hand_l},
                                   std::tuple{q.shoulder_r(), q.elbow_r, q.hand_r}}) {
      CHECK((e - sh).norm() == doctest::Approx(s.upper_arm_length));
      CHECK((h - e).norm() == doctest::Approx(s.forearm_length));
      CHECK(((h - e).normalized() - (e - sh).normalized()).norm() < 1e-9);  // straight
      CHECK(std::acos(std::clamp((e - sh).normalized().dot(down), -1.0, 1.0)) ==
            doctest::Approx(angle).epsilon(1e-6));
      CHECK(std::abs((h - sh).dot(front)) < 1e-9);  // in the frontal plane
    }
    // Each arm on its own side: the left hand towards the left shoulder's side (across
    // the torso axis, in the frontal plane).
    if (angle > 0.1 && angle < std::numbers::pi - 0.1) {
      Eigen::Vector3d across = q.shoulder_l() - q.shoulder_r();
      across -= across.dot(down) * down;
      CHECK((q.hand_l - q.shoulder_l()).dot(across) > 0);
      CHECK((q.hand_r - q.shoulder_r()).dot(across) < 0);
    }
  }
  // No torso axis: nothing to swing about.
  upper_body_pose flat = neutral_pose(s, 2.0);
  flat.pelvis_offset.setZero();
  CHECK(with_arms_swung(flat, s, 1.0) == flat);
}

TEST_CASE("with_arms_swung names bad input") {
  const body_shape s;
  const upper_body_pose p = neutral_pose(s, 2.0);
  CHECK_THROWS_NAMING(with_arms_swung(p, s, std::nan("")), "angle");
  upper_body_pose broken = p;
  broken.elbow_r.z() = std::numeric_limits<double>::infinity();
  CHECK_THROWS_NAMING(with_arms_swung(broken, s, 1.0), "elbow_r");
  body_shape bad = s;
  bad.forearm_length = -0.1;
  CHECK_THROWS_NAMING(with_arms_swung(p, bad, 1.0), "forearm_length");
}

TEST_CASE(
    "frontal_axes_of: the torso axis and the shoulder line made square to it; none without a "
    "plane") {
  const Eigen::Vector3d neck(0.1, -0.3, 2.0), pelvis = neck + Eigen::Vector3d(0, 0.5, 0);
  // Shoulders tilted in the image and turned in depth: across keeps only the part square to the
  // axis.
  const Eigen::Vector3d l = neck + Eigen::Vector3d(0.15, 0.08, -0.1),
                        r = neck + Eigen::Vector3d(-0.15, -0.02, 0.1);
  const auto f = frontal_axes_of(neck, pelvis, l, r);
  REQUIRE(f.has_value());
  CHECK((f->down - Eigen::Vector3d(0, 1, 0)).norm() < 1e-12);
  CHECK((f->across - Eigen::Vector3d(0.3, 0, -0.2).normalized()).norm() < 1e-12);
  CHECK_FALSE(frontal_axes_of(neck, neck, l, r).has_value());  // no torso
  CHECK_FALSE(frontal_axes_of(neck, pelvis, neck, neck + Eigen::Vector3d(0, 0.2, 0))
                  .has_value());  // line along it
  const Eigen::Vector3d nan(std::nan(""), 0, 0);
  CHECK_FALSE(frontal_axes_of(nan, pelvis, l, r).has_value());  // never NaN axes
}
