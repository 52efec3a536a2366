// The chapter-6 stereo arm tracker and its building blocks: the arm model (analytic
// cases), the postures, depth from disparity, the unique count against brute force, the
// box removal and the depth head detector on a generated frame, the restart every 10
// frames, the policies, reproducibility and bad input.

#include "../test_support.hpp"

#include <articulate/body/stereo_arm_model.hpp>
#include <articulate/core/execution.hpp>
#include <articulate/core/random.hpp>
#include <articulate/detect/non_torso_points.hpp>
#include <articulate/estimators/stereo_arm_tracker.hpp>
#include <articulate/sim/colour_camera.hpp>
#include <articulate/sim/generator.hpp>
#include <articulate/sim/stereo.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <vector>

namespace {

using namespace articulate;

/// A generated 320x240 stereo frame: depth from the simulated disparity, the left image,
/// the true joints in camera coordinates.
struct stereo_scene {
  pinhole_camera camera;
  image<float> depth;
  image<rgb8> left;
  joint_positions truth{};
};

stereo_scene make_stereo_frame(sim::motion_kind kind, double t, std::uint64_t seed = 6401,
                               index_t width = 320, index_t height = 240) {
  const sim::subject_shape shape = sim::subject('A');
  random_engine motion_engine = make_stream(seed, 0);
  random_engine room_engine = make_stream(seed, 1);
  sim::motion_options mo;
  mo.kind = kind;
  mo.distance = 2.4;
  const sim::scene_generator gen(shape, sim::motion(mo, shape, motion_engine),
                                 sim::make_room({}, room_engine));
  sim::colour_options colour;
  colour.width = width;
  colour.height = height;
  stereo_scene out;
  out.camera = colour.camera();
  const sim::scene sc = gen.scene_at(t);
  random_engine noise = make_stream(seed, 100);
  const sim::appearance a;
  const sim::illumination light;
  const auto rgb = sim::render_colour(colour, sc, a, light, noise);
  out.left.resize(rgb.rows(), rgb.cols());
  for (index_t k = 0; k < rgb.size(); ++k)
    out.left.data()[k] = rgb8{rgb.data()[k].r, rgb.data()[k].g, rgb.data()[k].b};
  const sim::stereo_options stereo;
  const image<float> disparity = sim::render_disparity(stereo, colour, sc, a, light, noise);
  out.depth = depth_from_disparity(disparity, out.camera, stereo.baseline);
  out.truth = gen.joints_at(t);
  return out;
}

/// The true head centre (the midpoint of the top of the head and the head's base) and
/// the head's image radius.
head_observation true_head(const stereo_scene& s) {
  const sim::subject_shape shape = sim::subject('A');
  const point3d top = s.truth[index_of(joint::top_head)];
  const point3d neck = s.truth[index_of(joint::lower_neck)];
  const point3d centre =
      top + (neck - top) * (0.5 * shape.head_height) / (shape.head_height + shape.neck_length);
  head_observation h;
  h.centre = s.camera.project(centre);
  h.radius_px = s.camera.fx * shape.head_half_width / centre.z();
  return h;
}

double image_distance(const pinhole_camera& c, const point3d& a, const point3d& b) {
  return (c.project(a) - c.project(b)).norm();
}

/// A head source that reports a fixed head (for tests that isolate the APF).
struct fixed_head {
  head_observation head;
  [[nodiscard]] std::optional<head_observation> operator()(
      const stereo_frame&, const pinhole_camera&, const std::optional<head_observation>&) const {
    return head;
  }
};
static_assert(stereo_head_source<fixed_head>);

/// A fixed head that is not seen while *hidden is true (a frame without a head).
struct hideable_head {
  head_observation head;
  const bool* hidden = nullptr;
  [[nodiscard]] std::optional<head_observation> operator()(
      const stereo_frame&, const pinhole_camera&, const std::optional<head_observation>&) const {
    if (hidden != nullptr && *hidden) return std::nullopt;
    return head;
  }
};
static_assert(stereo_head_source<hideable_head>);

/// A depth map of a vertical plane through `through` turned by `yaw` about the vertical
/// axis (z = through.z + (x - through.x) tan yaw), seen by `camera`; holes where it lies
/// behind the camera.
image<float> turned_plane(const pinhole_camera& camera, const point3d& through, double yaw) {
  image<float> d(camera.height, camera.width);
  const double t = std::tan(yaw);
  for (index_t y = 0; y < camera.height; ++y)
    for (index_t x = 0; x < camera.width; ++x) {
      // The ray (a z, b z, z) with a = (x - cx) / fx meets z = z0 + (a z - x0) t.
      const double a = (static_cast<double>(x) - camera.cx) / camera.fx;
      const double z = (through.z() - through.x() * t) / (1.0 - a * t);
      d(y, x) = z > 0 ? static_cast<float>(z) : 0.0f;
    }
  return d;
}

}  // namespace

TEST_CASE("stereo arm model: joints of analytic postures") {
  stereo_arm_state s = stereo_arm_bounds{}.centre();
  s[upper_arm_length] = 0.3;
  s[forearm_length] = 0.35;
  s[shoulder_width] = 0.4;
  // Left arm hanging straight down; right upper arm horizontal outward, forearm toward
  // the camera.
  s[left_upper_elevation] = 0;
  s[left_upper_azimuth] = 0;
  s[left_fore_elevation] = 0;
  s[left_fore_azimuth] = 0;
  s[right_upper_elevation] = std::numbers::pi / 2;
  s[right_upper_azimuth] = 0;
  s[right_fore_elevation] = std::numbers::pi / 2;
  s[right_fore_azimuth] = std::numbers::pi / 2;
  const point3d head(0.1, -0.2, 2.5);
  const stereo_arm_geometry g;
  const joint_positions j = stereo_arm_joints(s, head, g);
  const point3d neck = head + point3d(0, g.head_centre_to_neck, 0);
  CHECK((j[index_of(joint::top_head)] - (head - point3d(0, g.head_centre_to_top, 0))).norm() <
        1e-12);
  CHECK((j[index_of(joint::lower_neck)] - neck).norm() < 1e-12);
  const point3d sl = neck + point3d(0.2, g.shoulder_drop, 0);
  const point3d sr = neck + point3d(-0.2, g.shoulder_drop, 0);
  CHECK((j[index_of(joint::shoulder_l)] - sl).norm() < 1e-12);
  CHECK((j[index_of(joint::shoulder_r)] - sr).norm() < 1e-12);
  CHECK((j[index_of(joint::elbow_l)] - (sl + point3d(0, 0.3, 0))).norm() < 1e-12);
  CHECK((j[index_of(joint::hand_l)] - (sl + point3d(0, 0.65, 0))).norm() < 1e-12);
  CHECK((j[index_of(joint::elbow_r)] - (sr + point3d(-0.3, 0, 0))).norm() < 1e-12);
  CHECK((j[index_of(joint::hand_r)] - (sr + point3d(-0.3, 0, -0.35))).norm() < 1e-12);
  CHECK(std::isnan(j[index_of(joint::pelvis)].x()));
}

TEST_CASE("stereo arm model: fixtures lie on the limbs, the elbow and hand included") {
  const stereo_arm_state s = stereo_arm_postures(7)[5];
  const joint_positions j = stereo_arm_joints(s, point3d(0, 0, 2), {});
  std::vector<point3d> f(16);
  stereo_arm_fixtures(j, 4, f);
  CHECK((f[3] - j[index_of(joint::elbow_l)]).norm() < 1e-12);
  CHECK((f[7] - j[index_of(joint::hand_l)]).norm() < 1e-12);
  CHECK((f[11] - j[index_of(joint::elbow_r)]).norm() < 1e-12);
  CHECK((f[15] - j[index_of(joint::hand_r)]).norm() < 1e-12);
  CHECK(
      (f[0] - (0.75 * j[index_of(joint::shoulder_l)] + 0.25 * j[index_of(joint::elbow_l)])).norm() <
      1e-12);
  std::vector<point3d> wrong(15);
  CHECK_THROWS_NAMING(stereo_arm_fixtures(j, 4, wrong), "out");
}

TEST_CASE("stereo arm postures: 200, in the bounds, distinct, the first hanging") {
  const stereo_arm_bounds b;
  const auto p = stereo_arm_postures(200, b);
  REQUIRE(p.size() == 200);
  for (const auto& s : p) CHECK(b.contains(s));
  CHECK(p[0][left_upper_elevation] == doctest::Approx(0.15));
  CHECK(p[0][right_fore_azimuth] == doctest::Approx(0.0));
  for (std::size_t a = 0; a < p.size(); ++a)
    for (std::size_t c = a + 1; c < p.size(); ++c) CHECK(p[a] != p[c]);
  // Each elevation sweeps its range: some posture in every quarter of [0, pi].
  for (const Eigen::Index i :
       {left_upper_elevation, left_fore_elevation, right_upper_elevation, right_fore_elevation})
    for (int q = 0; q < 4; ++q) {
      bool any = false;
      for (const auto& s : p)
        any = any || (s[i] >= q * std::numbers::pi / 4 && s[i] < (q + 1) * std::numbers::pi / 4);
      CHECK(any);
    }
  CHECK_THROWS_NAMING(stereo_arm_postures(0), "count");
}

TEST_CASE("depth from disparity: z = f b / d, holes stay 0, sizes checked") {
  const pinhole_camera c = pinhole_camera::from_horizontal_fov(4, 3, 1.0);
  image<float> d = image<float>::Constant(3, 4, 10.0f);
  d(1, 2) = 0;
  d(2, 3) = std::numeric_limits<float>::quiet_NaN();
  d(0, 0) = -1;
  const image<float> z = depth_from_disparity(d, c, 0.12);
  CHECK(z(0, 1) == doctest::Approx(c.fx * 0.12 / 10.0));
  CHECK(z(1, 2) == 0.0f);
  CHECK(z(2, 3) == 0.0f);
  CHECK(z(0, 0) == 0.0f);
  CHECK_THROWS_NAMING(depth_from_disparity(d, c, 0.0), "baseline");
  const image<float> small = image<float>::Constant(2, 4, 10.0f);
  CHECK_THROWS_NAMING(depth_from_disparity(small, c, 0.12), "disparity");
}

TEST_CASE("unique counting equals a brute-force count of the union of the neighbourhoods") {
  random_engine engine = make_stream(28, 0);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<image_point> points;
    const int n = 50 + 40 * trial;
    for (int i = 0; i < n; ++i) {
      const double u = uniform(engine, -3.0, 83.0);
      const double v = uniform(engine, 0.0, 60.0);
      const double z = uniform(engine, 1.8, 2.2);
      points.push_back({static_cast<float>(u), static_cast<float>(v), static_cast<float>(z)});
    }
    std::vector<image_point> fixtures;
    for (int i = 0; i < 16; ++i) {
      const double u = uniform(engine, 0.0, 80.0);
      const double v = uniform(engine, 0.0, 60.0);
      const double z = uniform(engine, 1.8, 2.2);
      fixtures.push_back({static_cast<float>(u), static_cast<float>(v), static_cast<float>(z)});
    }
    fixtures.push_back({std::numeric_limits<float>::quiet_NaN(), 0, 2});  // reaches nothing
    const double radius = uniform(engine, 2.0, 9.0);
    const double tolerance = 0.05;
    const non_torso_points set(points, 80, 60, radius);
    std::size_t brute = 0;
    for (const image_point& p : points) {
      bool reached = false;
      for (const image_point& f : fixtures) {
        const double du = static_cast<double>(p.u) - static_cast<double>(f.u);
        const double dv = static_cast<double>(p.v) - static_cast<double>(f.v);
        reached =
            reached || (du * du + dv * dv <= radius * radius &&
                        std::abs(static_cast<double>(p.z) - static_cast<double>(f.z)) <= tolerance);
      }
      brute += reached ? 1 : 0;
    }
    CHECK(set.count_unique(fixtures, radius, tolerance) == brute);
    // Every point counted once: the fixtures twice over count no more.
    std::vector<image_point> twice = fixtures;
    twice.insert(twice.end(), fixtures.begin(), fixtures.end());
    CHECK(set.count_unique(twice, radius, tolerance) == brute);
    // Reversed order, same union.
    std::vector<image_point> reversed(fixtures.rbegin(), fixtures.rend());
    CHECK(set.count_unique(reversed, radius, tolerance) == brute);
  }
  const non_torso_points none;
  const std::vector<image_point> f = {{1, 1, 2}};
  CHECK(none.count_unique(f, 5, 0.05) == 0);
  CHECK_THROWS_NAMING(non_torso_points({}, 10, 10, 0.5), "cell");
}

TEST_CASE("box removal on a generated frame: the torso goes, the arms stay") {
  const stereo_scene s = make_stereo_frame(sim::motion_kind::two_arm, 1.2);
  const head_observation h = true_head(s);
  const auto anchor = anchor_head(s.depth, s.camera, h);
  REQUIRE(anchor.has_value());
  // The anchor's axis is within 5 cm of the true head centre in x, y and 10 cm in z.
  const point3d top = s.truth[index_of(joint::top_head)];
  CHECK(std::abs(anchor->centre.x() - top.x()) < 0.05);
  const torso_box_options box;
  const non_torso_points points = remove_torso(s.depth, s.camera, *anchor, 7.5, box);
  REQUIRE(points.size() > 50);
  // Invariant: no remaining point is in the box or outside the depth band.
  for (const image_point& p : points.points()) {
    const point3d q = s.camera.back_project(p.u, p.v, p.z);
    CHECK_FALSE(in_torso_box(q, *anchor, box));
    CHECK(std::abs(static_cast<double>(p.z) - anchor->surface_depth) <= box.depth_band);
  }
  // Oracle from the truth: no point within 4 px of the chest's centre line (neck to
  // pelvis); some within 8 px of each hand and each elbow.
  const point2d neck = s.camera.project(s.truth[index_of(joint::lower_neck)]);
  const point2d pelvis = s.camera.project(s.truth[index_of(joint::pelvis)]);
  for (const image_point& p : points.points()) {
    const Eigen::Vector2d x(p.u, p.v);
    const Eigen::Vector2d d = pelvis - neck;
    const double t = std::clamp((x - neck).dot(d) / d.squaredNorm(), 0.0, 1.0);
    CHECK((x - (neck + t * d)).norm() > 4.0);
  }
  for (const joint j : {joint::hand_l, joint::hand_r, joint::elbow_l, joint::elbow_r}) {
    const point2d at = s.camera.project(s.truth[index_of(j)]);
    std::size_t near = 0;
    for (const image_point& p : points.points())
      near += (Eigen::Vector2d(p.u, p.v) - at).norm() < 8.0 ? 1 : 0;
    INFO("joint ", name_of(j));
    CHECK(near > 0);
  }
}

TEST_CASE("the box's unit is head_width, not the head's measured width, unless 0") {
  const stereo_scene s = make_stereo_frame(sim::motion_kind::two_arm, 1.2);
  const auto anchor = anchor_head(s.depth, s.camera, true_head(s));
  REQUIRE(anchor.has_value());
  // The same head measured a third narrower (a colour head box of a smaller scale).
  head_anchor narrow = *anchor;
  narrow.width *= 0.67;
  const auto same = [](const non_torso_points& a, const non_torso_points& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (a.points()[i].u != b.points()[i].u || a.points()[i].v != b.points()[i].v) return false;
    return true;
  };
  const torso_box_options box;  // head_width 0.18 m
  CHECK(box.unit(narrow) == 0.18);
  CHECK(same(remove_torso(s.depth, s.camera, *anchor, 7.5, box),
             remove_torso(s.depth, s.camera, narrow, 7.5, box)));
  // Oracle: the box 1.2 x 0.18 m to each side of the head's axis.
  const point3d side(anchor->centre.x() + 1.19 * 0.18, anchor->centre.y() + 0.3,
                     anchor->surface_depth);
  CHECK(in_torso_box(side, narrow, box));
  CHECK_FALSE(in_torso_box(side + point3d(0.02, 0, 0), narrow, box));
  torso_box_options measured;
  measured.head_width = 0;  // the thesis: the measured head's width
  CHECK(box.unit(narrow) != measured.unit(narrow));
  CHECK(remove_torso(s.depth, s.camera, narrow, 7.5, measured).size() >
        remove_torso(s.depth, s.camera, *anchor, 7.5, measured).size());
  torso_box_options bad;
  bad.head_width = -0.1;
  CHECK_THROWS_WITH_AS((void)remove_torso(s.depth, s.camera, *anchor, 7.5, bad),
                       doctest::Contains("head_width"), invalid_argument);
}

TEST_CASE("the depth head detector finds the head of a generated stereo frame") {
  const stereo_scene s = make_stereo_frame(sim::motion_kind::single_arm_profile, 0.5);
  const depth_head_source heads{stereo_arm_tracker_options{}};
  const auto h = heads(stereo_frame{s.depth, {}}, s.camera, std::nullopt);
  REQUIRE(h.has_value());
  const head_observation truth = true_head(s);
  CHECK((h->centre - truth.centre).norm() < truth.radius_px);
  CHECK(h->radius_px == doctest::Approx(truth.radius_px).epsilon(0.3));
}

TEST_CASE("the tracker follows a generated stereo sequence from the depth head detector") {
  stereo_arm_tracker<> tracker(make_stereo_frame(sim::motion_kind::two_arm, 0).camera);
  int good = 0;
  for (int f = 0; f < 4; ++f) {
    const stereo_scene s = make_stereo_frame(sim::motion_kind::two_arm, 1.0 + f / 15.0);
    const stereo_arm_frame_result r = tracker.track({s.depth, {}});
    REQUIRE(r.has_pose());
    const joint_positions j = r.joints();
    double worst = 0;
    for (const joint k : {joint::top_head, joint::lower_neck, joint::shoulder_l, joint::shoulder_r,
                          joint::elbow_l, joint::elbow_r, joint::hand_l, joint::hand_r})
      worst = std::max(worst, image_distance(s.camera, j[index_of(k)], s.truth[index_of(k)]));
    INFO("frame ", f, " largest joint error ", worst, " px");
    // The success threshold of the evaluation: 15 px at 176 wide.
    good += worst < 15.0 * 320.0 / 176.0 ? 1 : 0;
    CHECK(std::isnan(j[index_of(joint::pelvis)].x()));
    CHECK(r.non_torso_points > 0);
    // A restart, and every other frame's reseed, scores every posture twice (arm by
    // arm) before the layers; the hand proposals score each arm's own arm and at most
    // candidates x swivels more.
    const std::size_t before =
        r.layers * tracker.options().particles +
        (r.restarted || tracker.options().reseed > 0 ? 2 * tracker.postures().size() : 0);
    const stereo_hand_proposal_options& hp = tracker.options().hand_proposals;
    CHECK(r.evaluations >= before + 2);
    CHECK(r.evaluations <= before + 2 * (1 + hp.candidates * hp.swivels));
  }
  CHECK(good >= 3);
}

TEST_CASE("with a left image the colour head source is used; without one it falls back") {
  const stereo_scene s = make_stereo_frame(sim::motion_kind::single_arm_profile, 0.5);
  const stereo_colour_head_source heads{stereo_arm_tracker_options{}};
  const auto fallback = heads(stereo_frame{s.depth, {}}, s.camera, std::nullopt);
  const auto depth_only =
      depth_head_source{stereo_arm_tracker_options{}}(stereo_frame{s.depth, {}}, s.camera, {});
  REQUIRE(fallback.has_value());
  REQUIRE(depth_only.has_value());
  CHECK(fallback->centre == depth_only->centre);
  const auto coloured = heads(stereo_frame{s.depth, s.left}, s.camera, std::nullopt);
  REQUIRE(coloured.has_value());
  // Whatever it found has depth under its centre (an anchor is possible).
  CHECK(s.depth(static_cast<index_t>(std::lround(coloured->centre.y())),
                static_cast<index_t>(std::lround(coloured->centre.x()))) > 0);
  using colour_tracker =
      stereo_arm_tracker<stereo_arm_tracker_policies<>::with_heads<stereo_colour_head_source>>;
  colour_tracker tracker(s.camera);
  const auto r = tracker.track({s.depth, s.left});
  CHECK(r.status != stereo_arm_status::no_head);
}

TEST_CASE("a left image without a head falls back to the depth head (depth_when_none)") {
  const stereo_scene s = make_stereo_frame(sim::motion_kind::single_arm_profile, 0.5);
  // A plain grey left image: no face for the colour finder.
  const image<rgb8> blank = make_image(s.camera.width, s.camera.height, rgb8{128, 128, 128});
  stereo_colour_head_source heads{stereo_arm_tracker_options{}};
  const auto depth_only =
      depth_head_source{stereo_arm_tracker_options{}}(stereo_frame{s.depth, {}}, s.camera, {});
  REQUIRE(depth_only.has_value());
  const auto found = heads(stereo_frame{s.depth, blank}, s.camera, std::nullopt);
  REQUIRE(found.has_value());
  CHECK(found->centre == depth_only->centre);
  CHECK(found->radius_px == depth_only->radius_px);
  heads.depth_when_none = false;
  CHECK_FALSE(heads(stereo_frame{s.depth, blank}, s.camera, std::nullopt).has_value());
}

TEST_CASE("restart from the predefined postures every 10 frames") {
  const stereo_scene s = make_stereo_frame(sim::motion_kind::two_arm, 1.0, 6401, 160, 120);
  stereo_arm_tracker_options o;
  o.particles = 200;
  o.layers = 1;
  o.length_sigma = 0;
  o.angle_sigma = 0;
  o.jump_probability = 0;
  o.restart_keep = 0;
  o.initial_layers = 1;
  o.arm_wise_postures = false;
  o.hand_proposals.share = 0;  // every particle from the postures or the previous set
  using fixed_policies = stereo_arm_tracker_policies<>::with_heads<fixed_head>;
  stereo_arm_tracker<fixed_policies> tracker(
      s.camera, o, fixed_policies(unique_point_objective(o), generated_postures{}, {true_head(s)}));
  const auto is_posture = [&](const stereo_arm_state& x) {
    for (const auto& p : tracker.postures())
      if (p == x) return true;
    return false;
  };
  for (std::size_t f = 0; f < 23; ++f) {
    const auto r = tracker.track({s.depth, {}});
    REQUIRE(r.has_pose());
    CHECK(r.frame == f);
    CHECK(r.restarted == (f % 10 == 0));
    // With no noise the set after a restart is resampled postures, all 200 kept once
    // before resampling; between restarts it is resampled from the previous set.
    if (r.restarted)
      for (const auto& p : tracker.particles()) CHECK(is_posture(p));
  }
  // The period is an option.
  o.restart.period = 3;
  stereo_arm_tracker<fixed_policies> every3(
      s.camera, o, fixed_policies(unique_point_objective(o), generated_postures{}, {true_head(s)}));
  for (std::size_t f = 0; f < 7; ++f) CHECK(every3.track({s.depth, {}}).restarted == (f % 3 == 0));
  // reset() makes the next frame frame 0, a restart.
  every3.reset();
  CHECK(every3.track({s.depth, {}}).restarted);
}

TEST_CASE("a restart keeps the previous frame's best restart_keep of the particles") {
  const stereo_scene s = make_stereo_frame(sim::motion_kind::two_arm, 1.0, 6401, 160, 120);
  stereo_arm_tracker_options o;
  o.particles = 40;
  o.layers = 2;
  o.restart.period = 2;
  o.hand_proposals.share = 0;  // the kept particles alone carry the fit over
  using fixed_policies = stereo_arm_tracker_policies<>::with_heads<fixed_head>;
  const auto make = [&](double keep) {
    stereo_arm_tracker_options k = o;
    k.restart_keep = keep;
    return stereo_arm_tracker<fixed_policies>(
        s.camera, k,
        fixed_policies(unique_point_objective(k), generated_postures{}, {true_head(s)}));
  };
  auto plain = make(0.0), kept = make(0.5);
  (void)plain.track({s.depth, {}});
  (void)kept.track({s.depth, {}});
  const double second_plain = plain.track({s.depth, {}}).best.score;
  const double second_kept = kept.track({s.depth, {}}).best.score;
  // Frame 2 is a restart: the kept half carries the last frame's fit over.
  const double restart_plain = plain.track({s.depth, {}}).best.score;
  const double restart_kept = kept.track({s.depth, {}}).best.score;
  CHECK(restart_kept >= 0.9 * second_kept);
  CHECK(restart_kept >= restart_plain - 1e-9);
  (void)second_plain;
}

TEST_CASE("stereo tracker: same seed, same poses; one thread_execution or two, same poses") {
  const stereo_scene s =
      make_stereo_frame(sim::motion_kind::single_arm_pointing, 0.8, 6402, 160, 120);
  stereo_arm_tracker_options o;
  o.particles = 60;
  o.layers = 4;
  o.initial_layers = 4;
  o.top_candidates = 5;
  stereo_arm_tracker<> a(s.camera, o), b(s.camera, o), c(s.camera, o);
  for (int f = 0; f < 3; ++f) {
    const auto ra = a.track({s.depth, {}});
    const auto rb = b.track({s.depth, {}}, thread_execution{2});
    const auto rc = c.track({s.depth, {}}, sequential_execution{});
    REQUIRE(ra.has_pose());
    CHECK(ra.best.state == rb.best.state);
    CHECK(ra.best.state == rc.best.state);
    REQUIRE(ra.top.size() == rb.top.size());
    for (std::size_t k = 0; k < ra.top.size(); ++k) CHECK(ra.top[k].state == rb.top[k].state);
    // The ranked candidates are distinct and best first.
    for (std::size_t k = 1; k < ra.top.size(); ++k) {
      CHECK(ra.top[k].state != ra.top[0].state);
      if (k >= 2) CHECK(ra.top[k].score <= ra.top[k - 1].score);
    }
  }
  stereo_arm_tracker_options other = o;
  other.seed = 2;
  stereo_arm_tracker<> d(s.camera, other);
  const auto rd = d.track({s.depth, {}});
  stereo_arm_tracker<> e(s.camera, o);
  CHECK(rd.best.state != e.track({s.depth, {}}).best.state);
}

TEST_CASE("stereo tracker: swapping the head source changes where the model is anchored") {
  const stereo_scene s = make_stereo_frame(sim::motion_kind::two_arm, 1.0, 6401, 160, 120);
  stereo_arm_tracker_options o;
  o.particles = 30;
  o.layers = 2;
  o.initial_layers = 2;
  using fixed_policies = stereo_arm_tracker_policies<>::with_heads<fixed_head>;
  head_observation elsewhere = true_head(s);
  elsewhere.centre.x() -= 2;
  stereo_arm_tracker<fixed_policies> moved(
      s.camera, o, fixed_policies(unique_point_objective(o), generated_postures{}, {elsewhere}));
  const auto r = moved.track({s.depth, {}});
  REQUIRE(r.has_pose());
  CHECK(s.camera.project(r.joints()[index_of(joint::top_head)]).x() ==
        doctest::Approx(elsewhere.centre.x()).epsilon(1e-9));
  stereo_arm_tracker<fixed_policies> centred(
      s.camera, o, fixed_policies(unique_point_objective(o), generated_postures{}, {true_head(s)}));
  CHECK(s.camera.project(centred.track({s.depth, {}}).joints()[index_of(joint::top_head)]).x() ==
        doctest::Approx(true_head(s).centre.x()).epsilon(1e-9));
  static_assert(stereo_head_source<stereo_colour_head_source>);
  static_assert(!stereo_head_source<int>);
  static_assert(!stereo_objective_policy<fixed_head>);
  static_assert(!stereo_posture_policy<unique_point_objective>);
}

TEST_CASE("stereo tracker bad input: a clear exception or a no-pose frame, never a crash") {
  const pinhole_camera camera = pinhole_camera::from_horizontal_fov(160, 120, 0.96);
  stereo_arm_tracker_options o;
  o.particles = 20;
  o.layers = 2;
  o.initial_layers = 2;
  stereo_arm_tracker<> tracker(camera, o);
  // All-zero depth (an all-zero disparity): no head, no pose.
  const image<float> zero = image<float>::Zero(120, 160);
  auto r = tracker.track({zero, {}});
  CHECK(r.status == stereo_arm_status::no_head);
  CHECK_FALSE(r.has_pose());
  for (const auto& p : r.joints()) CHECK(std::isnan(p.x()));
  // All NaN, saturated, 1 m everywhere: no crash, no NaN in a pose.
  for (const float v : {std::numeric_limits<float>::quiet_NaN(), 1e30f, 1.0f}) {
    const image<float> flat = image<float>::Constant(120, 160, v);
    r = tracker.track({flat, {}});
    if (r.has_pose())
      for (const joint j : all_joints)
        if (j != joint::pelvis) CHECK(r.joints()[index_of(j)].allFinite());
  }
  // Frames of another size name the parameter.
  const image<float> other = image<float>::Zero(100, 160);
  CHECK_THROWS_NAMING(tracker.track({other, {}}), "depth_m");
  const image<rgb8> left(60, 80);
  CHECK_THROWS_NAMING(tracker.track({zero, left}), "left");
  // A head with no depth under it: no_depth.
  using fixed_policies = stereo_arm_tracker_policies<>::with_heads<fixed_head>;
  stereo_arm_tracker<fixed_policies> anchored(
      camera, o,
      fixed_policies(unique_point_objective(o), generated_postures{},
                     {head_observation{point2d(80, 30), 8}}));
  CHECK(anchored.track({zero, {}}).status == stereo_arm_status::no_depth);
  // Options out of range name the member.
  const auto bad = [&](auto change, const char* name) {
    stereo_arm_tracker_options b;
    change(b);
    CHECK_THROWS_NAMING(stereo_arm_tracker<>(camera, b), name);
  };
  bad([](auto& b) { b.particles = 0; }, "particles");
  bad([](auto& b) { b.layers = 0; }, "layers");
  bad([](auto& b) { b.postures = 0; }, "postures");
  bad([](auto& b) { b.restart.period = 0; }, "restart.period");
  bad([](auto& b) { b.restart_keep = 1.0; }, "restart_keep");
  bad([](auto& b) { b.top_candidates = 0; }, "top_candidates");
  bad([](auto& b) { b.objective.radius_640 = -1; }, "objective.radius_640");
  bad([](auto& b) { b.objective.depth_tolerance = 0; }, "objective.depth_tolerance");
  bad([](auto& b) { b.box.half_width = 0; }, "half_width");
  bad([](auto& b) { b.anchor.sample_fraction = 2; }, "sample_fraction");
  bad([](auto& b) { b.angle_sigma = std::nan(""); }, "angle_sigma");
  bad([](auto& b) { b.jump_probability = 2; }, "jump_probability");
  bad([](auto& b) { b.heads.max_depth = 0; }, "heads.max_depth");
  bad([](auto& b) { b.bounds.lo[0] = 1.0; }, "bounds");
  pinhole_camera broken = camera;
  broken.fx = 0;
  CHECK_THROWS_AS(stereo_arm_tracker<>(broken, o), invalid_argument);
  // anchor_head checks its head.
  CHECK_THROWS_NAMING(anchor_head(zero, camera, head_observation{point2d(80, 30), 0}), "head");
  CHECK_FALSE(anchor_head(zero, camera, head_observation{point2d(-500, 30), 5}).has_value());
}

TEST_CASE("the objective's tie-breaking terms: bend on by default, prefer straight hanging arms") {
  const std::vector<image_point> far = {{1000, 1000, 50}};
  const non_torso_points points(far, 10, 10, 5);
  const pinhole_camera camera = pinhole_camera::from_horizontal_fov(10, 10, 1.0);
  head_anchor head;
  head.centre = point3d(0, 0, 2);
  head.width = 0.18;
  const stereo_objective_frame frame{&points, head, camera, {}};
  stereo_arm_state straight = stereo_arm_postures(1)[0];
  stereo_arm_state bent = straight;
  bent[left_fore_elevation] = 2.0;
  stereo_objective_options thesis;
  thesis.bend_weight = 0;
  const unique_point_objective plain(thesis);
  CHECK(plain(straight, frame) == 0.0);
  CHECK(plain(bent, frame) == 0.0);
  // The default: 1.5 points per radian of bend, no rest term.
  const unique_point_objective defaults;
  CHECK(defaults(straight, frame) == doctest::Approx(0.0));
  CHECK(defaults(bent, frame) == doctest::Approx(-1.5 * (2.0 - 0.15)));
  stereo_objective_options o;
  o.bend_weight = 2;
  o.rest_weight = 1;
  const unique_point_objective tie(o);
  // Straight arms hanging at 0.15 rad: the rest term only, 2 x 0.15.
  CHECK(tie(straight, frame) == doctest::Approx(-0.3));
  // The left elbow bent by 2 - 0.15 rad costs 2 per radian more.
  CHECK(tie(bent, frame) == doctest::Approx(-0.3 - 2 * (2.0 - 0.15)));
  stereo_arm_tracker_options bad;
  bad.objective.bend_weight = -1;
  CHECK_THROWS_NAMING(bad.validate(), "objective.bend_weight");
}

TEST_CASE("an arm without points straightens with the default objective") {
  // Frame 0 sees the arms, the left elbow bent. Frame 1 is the same frame with every
  // depth within reach of the true left elbow and more than 0.1 m to the left of the
  // neck erased (the head stays), so the count is the same wherever the left arm lies:
  // with the thesis's count the left elbow keeps a bend from frame 0's particles, the
  // default bend term straightens it.
  const stereo_scene seen = make_stereo_frame(sim::motion_kind::two_arm, 1.0);
  stereo_scene s = seen;
  const point3d shoulder = s.truth[index_of(joint::shoulder_l)];
  const point3d elbow = s.truth[index_of(joint::elbow_l)];
  const point3d hand = s.truth[index_of(joint::hand_l)];
  const double true_bend = std::acos(
      std::clamp((elbow - shoulder).normalized().dot((hand - elbow).normalized()), -1.0, 1.0));
  INFO("true left elbow bend ", true_bend, " rad");
  REQUIRE(true_bend > 0.6);
  const double reach = (hand - elbow).norm() + (shoulder - elbow).norm() + 0.1;
  const point3d neck = s.truth[index_of(joint::lower_neck)];
  const double left = shoulder.x() > neck.x() ? 1.0 : -1.0;
  std::size_t erased = 0;
  for (index_t y = 0; y < s.camera.height; ++y)
    for (index_t x = 0; x < s.camera.width; ++x) {
      const float z = s.depth(y, x);
      if (!(z > 0)) continue;
      const point3d q = s.camera.back_project(static_cast<double>(x), static_cast<double>(y), z);
      if ((q - elbow).norm() < reach && left * (q.x() - neck.x()) > 0.1) {
        s.depth(y, x) = 0.0f;
        ++erased;
      }
    }
  REQUIRE(erased > 100);
  using fixed_policies = stereo_arm_tracker_policies<>::with_heads<fixed_head>;
  const auto left_bend = [&](const stereo_arm_tracker_options& o) {
    stereo_arm_tracker<fixed_policies> t(
        s.camera, o,
        fixed_policies(unique_point_objective(o), generated_postures{}, {true_head(s)}));
    (void)t.track({seen.depth, {}});
    const auto r = t.track({s.depth, {}});
    REQUIRE(r.has_pose());
    const stereo_arm_state& b = r.best.state;
    const Eigen::Vector3d upper =
        stereo_limb_direction(b[left_upper_elevation], b[left_upper_azimuth], 1.0);
    const Eigen::Vector3d fore =
        stereo_limb_direction(b[left_fore_elevation], b[left_fore_azimuth], 1.0);
    return std::acos(std::clamp(upper.dot(fore), -1.0, 1.0));
  };
  stereo_arm_tracker_options thesis;
  thesis.objective.bend_weight = 0;
  const double kept = left_bend(thesis), by_default = left_bend({});
  INFO("left elbow bend on frame 1: thesis count ", kept, " rad, default ", by_default, " rad");
  CHECK(by_default < 0.3);
  CHECK(kept > 0.3);
}

TEST_CASE("stereo arm model: the shoulders follow the chest's turn") {
  stereo_arm_state s = stereo_arm_bounds{}.centre();
  s[shoulder_width] = 0.4;
  const point3d head(0.1, -0.2, 2.5);
  const stereo_arm_geometry g;
  const double yaw = 0.5;
  const joint_positions j = stereo_arm_joints(s, head, g, yaw);
  const joint_positions facing = stereo_arm_joints(s, head, g);
  const point3d neck = head + point3d(0, g.head_centre_to_neck, 0);
  const point3d sl = neck + point3d(0.2 * std::cos(yaw), g.shoulder_drop, 0.2 * std::sin(yaw));
  const point3d sr = neck - point3d(0.2 * std::cos(yaw), -g.shoulder_drop, 0.2 * std::sin(yaw));
  CHECK((j[index_of(joint::shoulder_l)] - sl).norm() < 1e-12);
  CHECK((j[index_of(joint::shoulder_r)] - sr).norm() < 1e-12);
  // The limbs keep their directions and lengths: each arm moves with its shoulder.
  for (const auto& [from, to] : {std::pair{joint::shoulder_l, joint::hand_l},
                                 std::pair{joint::shoulder_r, joint::elbow_r}}) {
    const point3d moved = j[index_of(to)] - j[index_of(from)];
    const point3d still = facing[index_of(to)] - facing[index_of(from)];
    CHECK((moved - still).norm() < 1e-12);
  }
}

TEST_CASE("the chest's turn measured from a turned plane, small turns taken as 0") {
  const pinhole_camera camera{300, 300, 159.5, 119.5, 320, 240};
  head_anchor head;
  head.width = 0.18;
  head.surface_depth = 2.4;
  head.centre = point3d(0.05, -0.3, 2.5);
  head.image.centre = camera.project(head.centre);
  head.image.radius_px = 0.5 * camera.fx * head.width / head.surface_depth;
  const torso_box_options box;
  // The chest plane through the head's axis at the head's surface depth, 0.45 m below it.
  const point3d chest(head.centre.x(), head.centre.y() + 0.45, head.surface_depth);
  for (const double yaw : {-0.6, -0.3, 0.3, 0.6}) {
    INFO("yaw ", yaw);
    CHECK(std::abs(measure_torso_yaw(turned_plane(camera, chest, yaw), camera, head, box) - yaw) <
          0.02);
  }
  // Below min_yaw: 0; beyond max_yaw: clamped; max_yaw 0: off.
  CHECK(measure_torso_yaw(turned_plane(camera, chest, 0.1), camera, head, box) == 0.0);
  torso_yaw_options narrow;
  narrow.max_yaw = 0.4;
  CHECK(measure_torso_yaw(turned_plane(camera, chest, 0.6), camera, head, box, narrow) ==
        doctest::Approx(0.4));
  torso_yaw_options off;
  off.max_yaw = 0;
  off.min_yaw = 0;
  CHECK(measure_torso_yaw(turned_plane(camera, chest, 0.6), camera, head, box, off) == 0.0);
  // No depth at all: 0 (too few points), never NaN.
  const image<float> empty = image<float>::Zero(240, 320);
  CHECK(measure_torso_yaw(empty, camera, head, box) == 0.0);
  // Bad input names the parameter.
  const image<float> small = image<float>::Zero(120, 160);
  CHECK_THROWS_WITH_AS((void)measure_torso_yaw(small, camera, head, box),
                       doctest::Contains("depth"), invalid_argument);
  torso_yaw_options bad;
  bad.min_yaw = 1.0;
  CHECK_THROWS_WITH_AS((void)measure_torso_yaw(empty, camera, head, box, bad),
                       doctest::Contains("min_yaw"), invalid_argument);
  stereo_arm_tracker_options o;
  o.torso_yaw.top = 5;
  o.torso_yaw.bottom = 4;
  CHECK_THROWS_WITH_AS(o.validate(), doctest::Contains("top"), invalid_argument);
  o = {};
  o.reseed = 1;
  CHECK_THROWS_WITH_AS(o.validate(), doctest::Contains("reseed"), invalid_argument);
}

TEST_CASE("a restart frame without a pose moves the restart to the next frame with one") {
  const stereo_scene s = make_stereo_frame(sim::motion_kind::two_arm, 1.0, 6401, 160, 120);
  stereo_arm_tracker_options o;
  o.particles = 20;
  o.layers = 1;
  o.initial_layers = 1;
  o.restart.period = 4;
  bool hidden = false;
  using policies = stereo_arm_tracker_policies<>::with_heads<hideable_head>;
  stereo_arm_tracker<policies> tracker(
      s.camera, o,
      policies(unique_point_objective(o), generated_postures{}, {true_head(s), &hidden}));
  std::vector<bool> restarted;
  for (std::size_t f = 0; f < 10; ++f) {
    hidden = f == 4 || f == 5;  // the restart frame 4 and the frame after it see no head
    const auto r = tracker.track({s.depth, {}});
    CHECK(r.has_pose() == !hidden);
    restarted.push_back(r.restarted);
  }
  // Frames 0 and 8 by the period; frame 6, the first with a pose after frame 4.
  const std::vector<bool> expected = {true,  false, false, false, false,
                                      false, true,  false, true,  false};
  CHECK(restarted == expected);
}

TEST_CASE("reseeding brings the posture that fits back on a frame between restarts") {
  // Frames 0-1 see one pose; frame 2, not a restart frame, a very different one.
  const stereo_scene a = make_stereo_frame(sim::motion_kind::two_arm, 1.0);
  const stereo_scene b = make_stereo_frame(sim::motion_kind::two_arm, 2.6);
  stereo_arm_tracker_options o;
  o.jump_probability = 0;
  o.hand_proposals.share = 0;  // reseeding alone
  using fixed_policies = stereo_arm_tracker_policies<>::with_heads<fixed_head>;
  const auto score_on_b = [&](double reseed) {
    stereo_arm_tracker_options k = o;
    k.reseed = reseed;
    stereo_arm_tracker<fixed_policies> t(
        a.camera, k,
        fixed_policies(unique_point_objective(k), generated_postures{}, {true_head(a)}));
    (void)t.track({a.depth, {}});
    (void)t.track({a.depth, {}});
    const auto r = t.track({b.depth, {}});
    REQUIRE(r.has_pose());
    CHECK_FALSE(r.restarted);
    return r.best.score;
  };
  const double plain = score_on_b(0.0), reseeded = score_on_b(0.25);
  INFO("best score without reseeding ", plain, ", with ", reseeded);
  CHECK(reseeded > plain);
}

TEST_CASE("a moved restart draws from the postures when arm_wise_postures is off") {
  // With no noise and no kept particles, a set between restarts is resampled from the
  // previous one (a subset of it), while a restart draws 20 of the 200 postures afresh.
  const stereo_scene s = make_stereo_frame(sim::motion_kind::two_arm, 1.0, 6401, 160, 120);
  stereo_arm_tracker_options o;
  o.particles = 20;
  o.layers = 1;
  o.initial_layers = 1;
  o.length_sigma = 0;
  o.angle_sigma = 0;
  o.jump_probability = 0;
  o.restart_keep = 0;
  o.restart.period = 4;
  o.arm_wise_postures = false;
  o.hand_proposals.share = 0;  // every particle from the postures or the previous set
  bool hidden = false;
  using policies = stereo_arm_tracker_policies<>::with_heads<hideable_head>;
  stereo_arm_tracker<policies> tracker(
      s.camera, o,
      policies(unique_point_objective(o), generated_postures{}, {true_head(s), &hidden}));
  std::vector<stereo_arm_state> before;
  for (std::size_t f = 0; f < 7; ++f) {
    hidden = f == 4 || f == 5;  // the restart moves from frame 4 to frame 6
    const auto r = tracker.track({s.depth, {}});
    CHECK(r.has_pose() == !hidden);
    CHECK(r.restarted == (f == 0 || f == 6));
    if (f == 3) before = tracker.particles();
  }
  const auto contains = [](const std::vector<stereo_arm_state>& set, const stereo_arm_state& x) {
    return std::find(set.begin(), set.end(), x) != set.end();
  };
  bool fresh = false;
  for (const auto& p : tracker.particles()) {
    CHECK(contains(tracker.postures(), p));
    fresh = fresh || !contains(before, p);
  }
  CHECK(fresh);
}

TEST_CASE("reseeding that would replace no particle scores no postures") {
  // 3 particles x reseed 0.25 rounds down to 0: the frame between restarts costs what
  // it costs without reseeding, and gives the same poses.
  const stereo_scene s = make_stereo_frame(sim::motion_kind::two_arm, 1.0, 6401, 160, 120);
  using fixed_policies = stereo_arm_tracker_policies<>::with_heads<fixed_head>;
  const auto second_frame = [&](double reseed) {
    stereo_arm_tracker_options o;
    o.particles = 3;
    o.layers = 1;
    o.initial_layers = 1;
    o.reseed = reseed;
    stereo_arm_tracker<fixed_policies> t(
        s.camera, o,
        fixed_policies(unique_point_objective(o), generated_postures{}, {true_head(s)}));
    (void)t.track({s.depth, {}});
    return t.track({s.depth, {}});
  };
  const auto plain = second_frame(0.0), rounded = second_frame(0.25);
  REQUIRE(plain.has_pose());
  REQUIRE(rounded.has_pose());
  CHECK_FALSE(rounded.restarted);
  CHECK(rounded.evaluations == plain.evaluations);
  CHECK(rounded.best.state == plain.best.state);
}

TEST_CASE("stereo arm model: a non-finite torso_yaw is rejected by name") {
  const stereo_arm_state s = stereo_arm_bounds{}.centre();
  const point3d head(0, 0, 2.5);
  for (const double yaw :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()})
    CHECK_THROWS_WITH_AS((void)stereo_arm_joints(s, head, {}, yaw), doctest::Contains("torso_yaw"),
                         invalid_argument);
}

TEST_CASE("stereo arm IK: the hand lands on the target at every swivel (forward kinematics)") {
  const stereo_arm_bounds bounds;
  random_engine engine = make_stream(2801, 0);
  const point3d head(0.1, -0.2, 2.3);
  for (int trial = 0; trial < 50; ++trial) {
    stereo_arm_state s;
    for (Eigen::Index i = 0; i < stereo_arm_dof; ++i) {
      const double u = uniform(engine, bounds.lo[i], bounds.hi[i]);
      s[i] = u;
    }
    const joint_positions j = stereo_arm_joints(s, head, {}, 0.2);
    for (int arm = 0; arm < 2; ++arm) {
      const double side = arm == 0 ? 1.0 : -1.0;
      const Eigen::Index from = arm == 0 ? left_upper_elevation : right_upper_elevation;
      const joint sj = arm == 0 ? joint::shoulder_l : joint::shoulder_r;
      const joint hj = arm == 0 ? joint::hand_l : joint::hand_r;
      const joint ej = arm == 0 ? joint::elbow_l : joint::elbow_r;
      // The limb angles invert the limb direction.
      const Eigen::Vector3d d = stereo_limb_direction(s[from], s[from + 1], side);
      const Eigen::Vector2d back = stereo_limb_angles(d, side);
      CHECK((stereo_limb_direction(back.x(), back.y(), side) - d).norm() < 1e-9);
      bool some_swivel_near_truth = false;
      for (std::size_t k = 0; k < 8; ++k) {
        stereo_arm_state t = s;
        t.segment<4>(from) = stereo_arm_ik(j[index_of(sj)], j[index_of(hj)], s[upper_arm_length],
                                           s[forearm_length], side, k, 8);
        const joint_positions jt = stereo_arm_joints(t, head, {}, 0.2);
        // Reached within the 0.1 % margin of a stretched arm.
        CHECK((jt[index_of(hj)] - j[index_of(hj)]).norm() <
              1e-3 * (s[upper_arm_length] + s[forearm_length]) + 1e-9);
        CHECK((jt[index_of(sj)] - j[index_of(sj)]).norm() < 1e-12);
        some_swivel_near_truth =
            some_swivel_near_truth ||
            (jt[index_of(ej)] - j[index_of(ej)]).norm() < 0.5 * s[upper_arm_length];
      }
      // Eight elbows 45 degrees apart on the circle: one lies near the true elbow.
      CHECK(some_swivel_near_truth);
    }
  }
  // A target beyond reach: the arm points straight at it.
  const point3d shoulder(0, 0, 2);
  const point3d far(1.5, 0, 2);
  const stereo_arm_angles a = stereo_arm_ik(shoulder, far, 0.3, 0.4, 1.0, 0, 4);
  const Eigen::Vector3d hand = shoulder + 0.3 * stereo_limb_direction(a[0], a[1], 1.0) +
                               0.4 * stereo_limb_direction(a[2], a[3], 1.0);
  CHECK(hand.x() == doctest::Approx(0.7 * (1 - 1e-3)).epsilon(1e-6));
  CHECK(std::abs(hand.y()) < 1e-9);
  CHECK(std::abs(hand.z() - 2) < 1e-9);
  // The swivel order: a hand 0.5 m straight before the shoulder (toward the camera), four
  // elbows on a circle of radius sqrt(0.3^2 - 0.25^2) = 0.166 m: k = 0 below the axis
  // (+y is down), k = 1 on the arm's outer side.
  for (const double side : {1.0, -1.0}) {
    const point3d s0(0.2 * side, 0, 2), h0(0.2 * side, 0, 1.5);
    std::array<Eigen::Vector3d, 2> elbows;
    for (std::size_t k = 0; k < 2; ++k) {
      const stereo_arm_angles b = stereo_arm_ik(s0, h0, 0.3, 0.3, side, k, 4);
      elbows[k] = s0 + 0.3 * stereo_limb_direction(b[0], b[1], side);
    }
    CHECK(elbows[0].y() == doctest::Approx(0.166).epsilon(0.01));
    CHECK(std::abs(elbows[0].x() - s0.x()) < 1e-9);
    CHECK(side * (elbows[1].x() - s0.x()) == doctest::Approx(0.166).epsilon(0.01));
    CHECK(std::abs(elbows[1].y()) < 1e-9);
  }
}

TEST_CASE("extremal hand points equal a brute-force search: farthest first, apart, in reach") {
  const pinhole_camera camera = pinhole_camera::from_horizontal_fov(160, 120, 0.96);
  random_engine engine = make_stream(2802, 0);
  std::vector<image_point> raw;
  for (int i = 0; i < 400; ++i) {
    const double u = uniform(engine, 0.0, 159.0);
    const double v = uniform(engine, 0.0, 119.0);
    const double z = uniform(engine, 1.8, 2.8);
    raw.push_back(image_point{static_cast<float>(u), static_cast<float>(v), static_cast<float>(z)});
  }
  const non_torso_points points(raw, 160, 120, 5.0);
  const point3d shoulder(0.15, 0.0, 2.3);
  stereo_hand_proposal_options o;
  o.candidates = 5;
  o.spacing = 0.2;
  o.min_reach = 0.3;
  o.max_reach = 0.8;
  o.cross = 0.05;
  const double midline = 0.0;
  for (const double side : {1.0, -1.0}) {
    // Brute force: repeatedly the farthest qualifying point at least `spacing` from all taken.
    std::vector<point3d> expected;
    std::vector<bool> used(points.size(), false);
    while (expected.size() < o.candidates) {
      double best = -1;
      std::size_t pick = points.size();
      for (std::size_t i = 0; i < points.size(); ++i) {
        const image_point& p = points.points()[i];
        const point3d x = camera.back_project(p.u, p.v, p.z);
        const double r = (x - shoulder).norm();
        if (used[i] || r < o.min_reach || r > o.max_reach || side * (x.x() - midline) < -o.cross)
          continue;
        bool apart = true;
        for (const point3d& t : expected) apart = apart && (t - x).norm() >= o.spacing;
        if (apart && r > best) {
          best = r;
          pick = i;
        }
      }
      if (pick == points.size()) break;
      used[pick] = true;
      const image_point& p = points.points()[pick];
      expected.push_back(camera.back_project(p.u, p.v, p.z));
    }
    const std::vector<point3d> found =
        extremal_hand_points(points, camera, shoulder, midline, side, o);
    REQUIRE(found.size() == expected.size());
    CHECK(found.size() == o.candidates);
    for (std::size_t k = 0; k < found.size(); ++k) CHECK((found[k] - expected[k]).norm() < 1e-12);
  }
  // Nothing in reach: no candidate.
  o.min_reach = 4.0;
  o.max_reach = 5.0;
  CHECK(extremal_hand_points(points, camera, shoulder, midline, 1.0, o).empty());
}

TEST_CASE("stereo arm IK and extremal hand points reject bad input by name") {
  const point3d shoulder(0.2, 0, 2), hand(0.5, 0.2, 2);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto ik_throws = [&](const point3d& s, const point3d& h, double upper, double fore,
                             double side, std::size_t k, std::size_t swivels, const char* name) {
    CHECK_THROWS_WITH_AS((void)stereo_arm_ik(s, h, upper, fore, side, k, swivels),
                         doctest::Contains(name), invalid_argument);
  };
  ik_throws(point3d(nan, 0, 2), hand, 0.3, 0.3, 1, 0, 4, "shoulder");
  ik_throws(shoulder, point3d(0, nan, 2), 0.3, 0.3, 1, 0, 4, "hand");
  ik_throws(shoulder, hand, 0, 0.3, 1, 0, 4, "upper");
  ik_throws(shoulder, hand, 0.3, -0.1, 1, 0, 4, "fore");
  ik_throws(shoulder, hand, 0.3, nan, 1, 0, 4, "fore");
  ik_throws(shoulder, hand, 0.3, 0.3, 0.5, 0, 4, "side");
  ik_throws(shoulder, hand, 0.3, 0.3, 1, 0, 0, "swivels");
  ik_throws(shoulder, hand, 0.3, 0.3, 1, 4, 4, "k");
  // Limbs so unequal that no reachable range is left: the middle distance, finite angles
  // (the tracker's bounds allow any positive lengths).
  const stereo_arm_angles a = stereo_arm_ik(shoulder, hand, 1e-4, 0.3, 1, 0, 4);
  CHECK(a.allFinite());
  const Eigen::Vector3d reached = shoulder + 1e-4 * stereo_limb_direction(a[0], a[1], 1.0) +
                                  0.3 * stereo_limb_direction(a[2], a[3], 1.0);
  CHECK((reached - shoulder).norm() == doctest::Approx(0.3).epsilon(1e-6));

  const pinhole_camera camera = pinhole_camera::from_horizontal_fov(160, 120, 0.96);
  const std::vector<image_point> raw = {image_point{80.0f, 60.0f, 2.0f}};
  const non_torso_points points(raw, 160, 120, 5.0);
  const stereo_hand_proposal_options good;
  const auto points_throw = [&](const point3d& s, double midline, double side,
                                const stereo_hand_proposal_options& o, const char* name) {
    CHECK_THROWS_WITH_AS((void)extremal_hand_points(points, camera, s, midline, side, o),
                         doctest::Contains(name), invalid_argument);
  };
  points_throw(point3d(0, 0, nan), 0, 1, good, "shoulder");
  points_throw(shoulder, nan, 1, good, "midline_x");
  points_throw(shoulder, 0, 0, good, "side");
  stereo_hand_proposal_options bad = good;
  bad.candidates = 0;
  points_throw(shoulder, 0, 1, bad, "hand_proposals.candidates");
  bad = good;
  bad.spacing = nan;
  points_throw(shoulder, 0, 1, bad, "hand_proposals.spacing");
}

TEST_CASE("hand proposals find a forearm that moved past the particles between restarts") {
  // Frames 0-1 see the arms in one pose; frame 2, not a restart frame, a waving pose far
  // from it. Without reseeding and jumps only the proposals can bring the hands there.
  const stereo_scene a = make_stereo_frame(sim::motion_kind::two_arm, 1.0);
  const stereo_scene b = make_stereo_frame(sim::motion_kind::two_arm, 2.6);
  using fixed_policies = stereo_arm_tracker_policies<>::with_heads<fixed_head>;
  const auto on_b = [&](double share) {
    stereo_arm_tracker_options o;
    o.jump_probability = 0;
    o.reseed = 0;
    o.hand_proposals.share = share;
    stereo_arm_tracker<fixed_policies> t(
        a.camera, o,
        fixed_policies(unique_point_objective(o), generated_postures{}, {true_head(a)}));
    (void)t.track({a.depth, {}});
    (void)t.track({a.depth, {}});
    const auto r = t.track({b.depth, {}});
    REQUIRE(r.has_pose());
    CHECK_FALSE(r.restarted);
    return r;
  };
  const auto hand_error = [&](const stereo_arm_frame_result& r) {
    return std::max(image_distance(b.camera, r.best.joints[index_of(joint::hand_l)],
                                   b.truth[index_of(joint::hand_l)]),
                    image_distance(b.camera, r.best.joints[index_of(joint::hand_r)],
                                   b.truth[index_of(joint::hand_r)]));
  };
  const auto plain = on_b(0.0), proposed = on_b(0.05);
  const double threshold = 15.0 * 320.0 / 176.0;
  INFO("hand error without proposals ", hand_error(plain), " px, with ", hand_error(proposed),
       " px; scores ", plain.best.score, ", ", proposed.best.score);
  CHECK(hand_error(plain) > threshold);
  CHECK(hand_error(proposed) < threshold);
  CHECK(proposed.best.score > plain.best.score);
  // The proposals cost one evaluation per candidate arm (base's own arm included).
  CHECK(proposed.evaluations > plain.evaluations);
  const stereo_hand_proposal_options hp;
  CHECK(proposed.evaluations <= plain.evaluations + 2 * (1 + hp.candidates * hp.swivels));
}

TEST_CASE("hand proposal options out of range are rejected by name") {
  const pinhole_camera camera = pinhole_camera::from_horizontal_fov(160, 120, 0.96);
  const auto bad = [&](auto change, const char* name) {
    stereo_arm_tracker_options b;
    change(b);
    CHECK_THROWS_NAMING(stereo_arm_tracker<>(camera, b), name);
  };
  bad([](auto& b) { b.hand_proposals.share = 0.6; }, "hand_proposals.share");
  bad([](auto& b) { b.hand_proposals.share = -0.1; }, "hand_proposals.share");
  bad([](auto& b) { b.hand_proposals.candidates = 0; }, "hand_proposals.candidates");
  bad([](auto& b) { b.hand_proposals.spacing = std::nan(""); }, "hand_proposals.spacing");
  bad([](auto& b) { b.hand_proposals.swivels = 0; }, "hand_proposals.swivels");
  bad([](auto& b) { b.hand_proposals.max_reach = 0; }, "hand_proposals.max_reach");
  bad([](auto& b) { b.hand_proposals.min_reach = 1.0; }, "hand_proposals.min_reach");
  bad([](auto& b) { b.hand_proposals.cross = -1; }, "hand_proposals.cross");
}
