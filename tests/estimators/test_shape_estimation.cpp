// Chapter 8's shape estimation: the building blocks (estimators/shape_estimation.hpp) and
// the range tracker's calibration (shape_estimation_options).
#include <articulate/estimators/range_tracker.hpp>
#include <articulate/estimators/shape_estimation.hpp>
#include <articulate/render/cylinder_renderer.hpp>
#include <articulate/sim/body.hpp>
#include <articulate/sim/cylinder_shape.hpp>
#include <articulate/sim/generator.hpp>
#include <articulate/sim/tof_sensor.hpp>

#include "test_support.hpp"

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

using namespace articulate;

TEST_CASE("measured_lengths reads the lengths off a pose, the running mean averages shapes") {
  body_shape s;
  s.forearm_length = 0.33;
  s.shoulder_drop = 0.06;
  const body_shape m = measured_lengths(neutral_pose(s, 2.2), body_shape{});
  upper_body_pose broken = neutral_pose(s, 2.2);
  broken.pelvis_offset.y() = std::nan("");
  CHECK_THROWS_NAMING(measured_lengths(broken, body_shape{}), "pelvis_offset");
  CHECK(m.head_length == doctest::Approx(s.head_length));
  CHECK(m.torso_length == doctest::Approx(s.torso_length));
  CHECK(m.shoulder_width == doctest::Approx(s.shoulder_width));
  CHECK(m.upper_arm_length == doctest::Approx(s.upper_arm_length));
  CHECK(m.forearm_length == doctest::Approx(s.forearm_length));
  CHECK(m.shoulder_drop == doctest::Approx(s.shoulder_drop));
  CHECK(m.torso_width == body_shape{}.torso_width);  // widths from the base

  shape_running_mean mean;
  CHECK(mean.mean(s) == s);  // nothing added: the fallback
  body_shape a, b;
  a.torso_width = 0.30;
  b.torso_width = 0.40;
  a.forearm_length = 0.26;
  b.forearm_length = 0.30;
  mean.add(a);
  mean.add(b);
  CHECK(mean.count() == 2);
  CHECK(mean.mean().torso_width == doctest::Approx(0.35));
  CHECK(mean.mean().forearm_length == doctest::Approx(0.28));
  body_shape bad;
  bad.forearm_width = 0;
  CHECK_THROWS_NAMING(mean.add(bad), "forearm_width");
}

TEST_CASE("measured_arm_lengths splits a straight arm's length at the given share") {
  // Both arms straight along the same line, 0.55 m from shoulder to hand, the elbow 0.30 m
  // or 0.25 m down it (the image is the same): the upper arm gets upper_share of the
  // 0.55 m wherever the elbow lies; measured as fitted (min_elbow_bend 0) it follows the
  // elbow.
  const body_shape shape;
  const auto straight = [&](double elbow_along) {
    upper_body_pose p = neutral_pose(shape, 2.0);
    const auto [sl, sr] = p.shoulders();
    const Eigen::Vector3d down = Eigen::Vector3d(0.2, 1.0, -0.3).normalized();
    p.elbow_l = sl + elbow_along * down;
    p.hand_l = sl + 0.55 * down;
    p.elbow_r = sr + elbow_along * down;
    p.hand_r = sr + 0.55 * down;
    return p;
  };
  const double bend = std::numbers::pi / 6, share = 0.45;
  for (const double along : {0.30, 0.25}) {
    const auto [u, f] = measured_arm_lengths(straight(along), bend, share);
    CHECK(u == doctest::Approx(0.45 * 0.55));
    CHECK(f == doctest::Approx(0.55 * 0.55));
    const auto [u0, f0] = measured_arm_lengths(straight(along), 0.0, share);
    CHECK(u0 == doctest::Approx(along));
    CHECK(f0 == doctest::Approx(0.55 - along));
  }
  // A left elbow bent by 40 degrees shows both of its lengths (0.28 and 0.24 m); the right
  // arm, straight, 0.50 m in all, is split at the share: the means of the two.
  upper_body_pose p = straight(0.25);
  const auto [sl, sr] = p.shoulders();
  const Eigen::Vector3d down(0, 1, 0), out(std::sin(0.7), std::cos(0.7), 0);  // 0.7 rad = 40 deg
  p.elbow_l = sl + 0.28 * down;
  p.hand_l = p.elbow_l + 0.24 * out;
  p.elbow_r = sr + 0.20 * down;
  p.hand_r = sr + 0.50 * down;
  const auto [u, f] = measured_arm_lengths(p, bend, share);
  CHECK(u == doctest::Approx(0.5 * (0.28 + 0.45 * 0.50)));
  CHECK(f == doctest::Approx(0.5 * (0.24 + 0.55 * 0.50)));
  // With the bend threshold above the left elbow's 40 degrees, the left arm is split too.
  const auto [u50, f50] = measured_arm_lengths(p, 50 * std::numbers::pi / 180, share);
  CHECK(u50 == doctest::Approx(0.5 * 0.45 * (0.52 + 0.50)));
  CHECK(f50 == doctest::Approx(0.5 * 0.55 * (0.52 + 0.50)));

  CHECK_THROWS_NAMING(measured_arm_lengths(p, -0.1, share), "min_elbow_bend");
  CHECK_THROWS_NAMING(measured_arm_lengths(p, 4.0, share), "min_elbow_bend");
  CHECK_THROWS_NAMING(measured_arm_lengths(p, std::nan(""), share), "min_elbow_bend");
  CHECK_THROWS_NAMING(measured_arm_lengths(p, bend, 0.0), "upper_share");
  CHECK_THROWS_NAMING(measured_arm_lengths(p, bend, 1.0), "upper_share");
  upper_body_pose broken = p;
  broken.hand_r.x() = std::nan("");
  CHECK_THROWS_NAMING(measured_arm_lengths(broken, bend, share), "hand_r");
}

TEST_CASE("the running median ignores a frame whose limb was lost, unlike the mean") {
  // Three frames agree on the forearm (0.30-0.32 m); a fourth and a fifth stretched it
  // to clutter (0.60 m) and shrank the torso's width: the median stays with the three.
  shape_running_median median;
  CHECK(median.median(body_shape{}) == body_shape{});  // nothing added: the fallback
  const double forearms[] = {0.31, 0.60, 0.30, 0.32, 0.58};
  const double torsos[] = {0.34, 0.33, 0.35, 0.20, 0.21};
  shape_running_mean mean;
  for (std::size_t i = 0; i < 5; ++i) {
    body_shape s;
    s.forearm_length = forearms[i];
    s.torso_width = torsos[i];
    median.add(s);
    mean.add(s);
  }
  CHECK(median.count() == 5);
  CHECK(median.median().forearm_length == doctest::Approx(0.32));
  CHECK(median.median().torso_width == doctest::Approx(0.33));
  CHECK(median.median().head_width == body_shape{}.head_width);
  CHECK(mean.mean().forearm_length > 0.40);
  // An even count averages the two middle values: 0.30 0.31 0.32 0.60 -> 0.315.
  shape_running_median four;
  for (const double f : {0.31, 0.60, 0.30, 0.32}) {
    body_shape s;
    s.forearm_length = f;
    four.add(s);
  }
  CHECK(four.median().forearm_length == doctest::Approx(0.315));
  body_shape bad;
  bad.upper_arm_length = -1;
  CHECK_THROWS_NAMING(median.add(bad), "upper_arm_length");
  median.clear();
  CHECK(median.count() == 0);
}

TEST_CASE("the width chain samples its target: detailed balance on a known distribution") {
  // A toy target of known moments: independent Gaussians, each width's mean and standard
  // deviation given, truncated at 0 far out in the tail. Both moves (random walk and the
  // redraw independence proposal with its exact Hastings ratio) must leave it invariant:
  // the chain's moments match the target's.
  const Eigen::Vector4d mu(0.17, 0.36, 0.09, 0.075), sd(0.010, 0.020, 0.006, 0.004);
  const Eigen::Vector4d reference(0.18, 0.32, 0.10, 0.08);  // off the target's mean
  auto target = [&](const Eigen::VectorXd& w) {
    if (!(w.array() > 0).all()) return -std::numeric_limits<double>::infinity();
    return -0.5 * ((w - Eigen::VectorXd(mu)).array() / sd.array()).square().sum();
  };
  for (const double redraw : {0.0, 0.5, 1.0}) {
    width_chain_options o;
    o.iterations = 400000;
    o.step = 0.1;
    o.redraw_probability = redraw;
    random_engine engine = make_stream(11, static_cast<std::uint64_t>(redraw * 10));
    Eigen::VectorXd sum = Eigen::VectorXd::Zero(4), sq = Eigen::VectorXd::Zero(4);
    std::size_t n = 0;
    auto observer = [&](const mh_step_info<Eigen::VectorXd>& step) {
      if (step.iteration < o.iterations / 2) return;
      sum += step.current;
      sq += step.current.cwiseProduct(step.current);
      ++n;
    };
    const width_chain_result r = run_width_chain(
        Eigen::VectorXd(reference), Eigen::VectorXd(reference), target, o, engine, observer);
    const Eigen::VectorXd mean = sum / static_cast<double>(n);
    const Eigen::VectorXd var = sq / static_cast<double>(n) - mean.cwiseProduct(mean);
    INFO("redraw probability ", redraw);
    for (int k = 0; k < 4; ++k) {
      INFO("width ", k, " mean ", mean[k], " sd ", std::sqrt(var[k]));
      CHECK(std::abs(mean[k] - mu[k]) < 0.08 * sd[k]);
      CHECK(std::sqrt(var[k]) == doctest::Approx(sd[k]).epsilon(0.05));
      CHECK(r.mean[k] == doctest::Approx(mean[k]));  // the second half's mean
    }
    CHECK(r.chain.acceptance_rate() > 0.05);
  }
}

TEST_CASE("bad shape-estimation options are named") {
  const pinhole_camera camera = sim::tof_options{}.camera();
  const auto throws = [&](auto change, const char* name) {
    range_tracker_options o;
    change(o.shape_estimation);
    CHECK_THROWS_NAMING(range_tracker<>(camera, o), name);
  };
  throws([](shape_estimation_options& s) { s.calibration_frames = -1; },
         "shape_estimation.calibration_frames");
  throws([](shape_estimation_options& s) { s.refine_every = -3; }, "shape_estimation.refine_every");
  throws([](shape_estimation_options& s) { s.start_after = -2; }, "shape_estimation.start_after");
  throws([](shape_estimation_options& s) { s.burn_in_frames = -1; },
         "shape_estimation.burn_in_frames");
  throws([](shape_estimation_options& s) { s.width_iterations = 0; },
         "shape_estimation.width_iterations");
  throws([](shape_estimation_options& s) { s.width_step = 0; }, "shape_estimation.width_step");
  throws([](shape_estimation_options& s) { s.width_step = std::nan(""); },
         "shape_estimation.width_step");
  throws([](shape_estimation_options& s) { s.calibration_length_sigma = -0.1; },
         "shape_estimation.calibration_length_sigma");
  throws([](shape_estimation_options& s) { s.calibration_lower_body_margin = 2; },
         "shape_estimation.calibration_lower_body_margin");
  throws([](shape_estimation_options& s) { s.max_limb_elevation = 0; },
         "shape_estimation.max_limb_elevation");
  throws([](shape_estimation_options& s) { s.max_limb_elevation = 1.6; },
         "shape_estimation.max_limb_elevation");
  throws([](shape_estimation_options& s) { s.hand_overreach = -0.1; },
         "shape_estimation.hand_overreach");
  throws([](shape_estimation_options& s) { s.hand_overreach = std::nan(""); },
         "shape_estimation.hand_overreach");
  throws([](shape_estimation_options& s) { s.min_elbow_bend = -0.1; },
         "shape_estimation.min_elbow_bend");
  throws([](shape_estimation_options& s) { s.min_elbow_bend = 3.2; },
         "shape_estimation.min_elbow_bend");
  range_tracker<> t(camera);
  body_shape bad;
  bad.upper_arm_width = 0;
  CHECK_THROWS_NAMING(t.set_shape(bad), "upper_arm_width");
  width_chain_options w;
  w.redraw_probability = 2;
  random_engine engine(1);
  auto flat = [](const Eigen::VectorXd&) { return 0.0; };
  CHECK_THROWS_NAMING(
      run_width_chain(Eigen::VectorXd::Ones(4), Eigen::VectorXd::Ones(4), flat, w, engine),
      "redraw_probability");
}

namespace {

// `frames` frames of subject `who` doing `kind` (default the two-arm motion, TAM), seen by
// the simulated SR3000 at 15 fps.
struct sim_sequence {
  pinhole_camera camera;
  std::vector<image<float>> frames;
  std::vector<joint_positions> truth;
};
sim_sequence simulate(char who, int frames, sim::motion_kind kind = sim::motion_kind::two_arm) {
  const sim::subject_shape shape = sim::subject(who);
  random_engine motion_engine = make_stream(5, 0), room_engine = make_stream(5, 1);
  sim::motion_options mo;
  mo.kind = kind;
  const sim::scene_generator gen(shape, sim::motion(mo, shape, motion_engine),
                                 sim::make_room({}, room_engine));
  const sim::tof_options tof;
  sim_sequence s;
  s.camera = tof.camera();
  for (int i = 0; i < frames; ++i) {
    const double t = i / 15.0;
    random_engine noise = make_stream(5, 100 + static_cast<std::uint64_t>(i));
    s.frames.push_back(
        sim::render_tof(tof, gen.exposure(t, tof.subframes, 0.5 / 15.0), noise).depth);
    s.truth.push_back(gen.joints_at(t));
  }
  return s;
}

double relative_error(double estimate, double truth) { return std::abs(estimate - truth) / truth; }

// The default policies with the renderer's upper arms from joint to joint (shoulder_cap 0).
range_tracker_policies<> joint_to_joint_arms(const range_tracker_options& o) {
  cylinder_renderer_options r;
  r.shoulder_cap = 0;
  return range_tracker_policies<>::from(o, cylinder_renderer(r));
}

}  // namespace

TEST_CASE("a wrong starting shape converges toward the subject's: D slender-tall, E broad") {
  // Started from the default adult, which is 25-60 % off D's and E's widths; after the
  // calibration frames every width and length is within 30 % of the subject's cylinders
  // and their mean error at most 0.6 of the starting shape's (the default adult's: 26 %
  // for D, 15 % for E), so a shape that stayed near its start fails. (In
  // this two-arm motion the arms leave the image plane on the calibration frames, so
  // their lengths stay the default adult's; the shoulder joints lie inside the body, and
  // E's torso is wider than they are apart.)
  for (const char who : {'D', 'E'}) {
    const sim_sequence s = simulate(who, 24);
    const body_shape truth = sim::cylinder_shape(sim::subject(who));
    range_tracker_options o;
    REQUIRE(o.shape == body_shape{});
    range_tracker<> tracker(s.camera, o);
    int calibrating = 0;
    for (const auto& f : s.frames) {
      const range_frame_result r = tracker.track(image_view<const float>(f));
      calibrating += r.calibrating ? 1 : 0;
      CHECK(r.shape == tracker.shape());
    }
    CHECK(calibrating == o.shape_estimation.calibration_frames);
    const body_shape& e = tracker.shape();
    const std::pair<const char*, std::pair<double, double>> fields[] = {
        {"head_width", {e.head_width, truth.head_width}},
        {"torso_width", {e.torso_width, truth.torso_width}},
        {"upper_arm_width", {e.upper_arm_width, truth.upper_arm_width}},
        {"forearm_width", {e.forearm_width, truth.forearm_width}},
        {"head_length", {e.head_length, truth.head_length}},
        {"torso_length", {e.torso_length, truth.torso_length}},
        {"shoulder_width", {e.shoulder_width, truth.shoulder_width}},
        {"upper_arm_length", {e.upper_arm_length, truth.upper_arm_length}},
        {"forearm_length", {e.forearm_length, truth.forearm_length}}};
    const body_shape start = o.shape;
    const double starts[] = {start.head_width,     start.torso_width,      start.upper_arm_width,
                             start.forearm_width,  start.head_length,      start.torso_length,
                             start.shoulder_width, start.upper_arm_length, start.forearm_length};
    double sum = 0, start_sum = 0;
    std::size_t k = 0;
    for (const auto& [name, v] : fields) {
      INFO("subject ", std::string(1, who), " ", std::string(name), " estimate ", v.first,
           " truth ", v.second);
      CHECK(relative_error(v.first, v.second) < 0.30);
      sum += relative_error(v.first, v.second);
      start_sum += relative_error(starts[k++], v.second);
    }
    INFO("subject ", std::string(1, who), " mean error ", sum / 9, " from ", start_sum / 9);
    CHECK(start_sum / 9 > 0.14);  // the start is far off: 26 % (D), 15 % (E)
    CHECK(sum < 0.6 * start_sum);
    CHECK(shape_prior{}.contains(e));
  }
}

TEST_CASE("the calibrated forearm is corrected for the hand the depth shows past the hand point") {
  // Subject A waving with the arm parallel to the image plane (SAPr, so the calibration
  // frames measure the arms), started from the default adult (whose forearm is 20 % short
  // of A's cylinder forearm, elbow to the middle of the hand). Measured as fitted, the
  // forearm follows the hand towards the finger tips and comes out long; with the hand
  // correction it lands within 8 % of A's. The model's upper arms run joint to joint
  // (shoulder_cap 0): the cap moves the fitted shoulders, and with them how the arm's
  // length divides, which would mix with the hand's overreach measured here.
  const sim_sequence s = simulate('A', 24, sim::motion_kind::single_arm_profile);
  const double truth = sim::cylinder_shape(sim::subject('A')).forearm_length;
  const auto calibrated = [&](double overreach) {
    range_tracker_options o;
    o.shape_estimation.hand_overreach = overreach;
    range_tracker<> tracker(s.camera, o, joint_to_joint_arms(o));
    for (const auto& f : s.frames) (void)tracker.track(image_view<const float>(f));
    return tracker.shape().forearm_length;
  };
  const double corrected = calibrated(range_tracker_options{}.shape_estimation.hand_overreach);
  const double uncorrected = calibrated(0.0);
  INFO("forearm truth ", truth, " corrected ", corrected, " uncorrected ", uncorrected);
  CHECK(relative_error(corrected, truth) < 0.08);
  CHECK(uncorrected > 1.08 * truth);
}

TEST_CASE("a straight arm's calibrated split is the prior's, not the fitted elbow's") {
  // Subject A walking toward the camera, arms hanging nearly straight, started from a
  // shape whose upper arm is 3 % long (0.30 m against A's 0.29 m cylinder); the
  // calibration of frames 2-13. Measured as fitted (min_elbow_bend 0) the elbows of the
  // straight arms drift towards the hands and the upper arm comes out long; split as the
  // adult-proportions prior splits a straight arm, it lands nearer A's. Upper arms joint
  // to joint (shoulder_cap 0), as above: the split is measured on the fitted elbow alone.
  const sim_sequence s = simulate('A', 16, sim::motion_kind::walk_toward);
  const double truth = sim::cylinder_shape(sim::subject('A')).upper_arm_length;
  const auto calibrated = [&](double min_elbow_bend) {
    range_tracker_options o;
    o.shape.upper_arm_length = 0.30;
    o.shape.forearm_length = 0.27;
    o.shape_estimation.start_after = 2;
    o.shape_estimation.calibration_frames = 12;
    o.shape_estimation.burn_in_frames = 2;
    o.shape_estimation.min_elbow_bend = min_elbow_bend;
    range_tracker<> tracker(s.camera, o, joint_to_joint_arms(o));
    for (const auto& f : s.frames) (void)tracker.track(image_view<const float>(f));
    return tracker.shape().upper_arm_length;
  };
  const double split = calibrated(range_tracker_options{}.shape_estimation.min_elbow_bend);
  const double as_fitted = calibrated(0.0);
  INFO("upper arm truth ", truth, " split ", split, " as fitted ", as_fitted);
  CHECK(relative_error(split, truth) + 0.04 < relative_error(as_fitted, truth));
}

TEST_CASE("calibration schedule: frames, refinement, reset keeps the shape, set_shape restarts") {
  const sim_sequence s = simulate('E', 9);
  range_tracker_options o;
  o.iteration_scale = 0.25;
  o.shape_estimation.start_after = 0;
  o.shape_estimation.calibration_frames = 3;
  o.shape_estimation.burn_in_frames = 1;
  o.shape_estimation.refine_every = 2;
  range_tracker<> t(s.camera, o);
  std::vector<bool> calibrating;
  for (int f = 0; f < 7; ++f)
    calibrating.push_back(
        t.track(image_view<const float>(s.frames[static_cast<std::size_t>(f)])).calibrating);
  // Frame 0 initialises; 1-3 calibrate; then every second tracked frame refines.
  CHECK(calibrating == std::vector<bool>{false, true, true, true, false, true, false});
  const body_shape estimate = t.shape();
  CHECK(!(estimate == o.shape));
  t.reset();  // the same subject: the estimate is kept
  CHECK(t.shape() == estimate);
  const auto r = t.track(image_view<const float>(s.frames[7]));
  CHECK(!r.calibrating);  // an initialisation
  CHECK(r.shape == estimate);
  body_shape given;
  given.torso_width = 0.40;
  t.set_shape(given);
  CHECK(t.shape() == given);
  CHECK(t.track(image_view<const float>(s.frames[8])).calibrating);  // calibration restarts
  t.reset_shape();
  CHECK(t.shape() == o.shape);
  CHECK(!t.previous_pose());
}

TEST_CASE("disabled estimation keeps options.shape; 1 and 2 threads give the same shape") {
  const sim_sequence s = simulate('D', 4);
  range_tracker_options off;
  off.iteration_scale = 0.25;
  off.shape_estimation.enabled = false;
  range_tracker_options none = off;  // enabled, but no calibration frame
  none.shape_estimation.enabled = true;
  none.shape_estimation.calibration_frames = 0;
  range_tracker_options on = off;
  on.shape_estimation.enabled = true;
  on.shape_estimation.start_after = 0;
  on.chains = 2;
  range_tracker<> a(s.camera, off), b(s.camera, none), c(s.camera, on), d(s.camera, on);
  for (const auto& f : s.frames) {
    const image_view<const float> frame(f);
    const auto ra = a.track(frame), rb = b.track(frame);
    CHECK(!ra.calibrating);
    CHECK(ra.shape == off.shape);
    CHECK(to_parameters(ra.pose) == to_parameters(rb.pose));
    CHECK(ra.energy == rb.energy);
    const auto rc = c.track(frame);
    const auto rd = d.track(frame, thread_execution{2});
    CHECK(rc.calibrating == rd.calibrating);
    CHECK(rc.shape == rd.shape);
    CHECK(to_parameters(rc.pose) == to_parameters(rd.pose));
  }
  CHECK(a.shape() == off.shape);
  CHECK(!(c.shape() == on.shape));
}

TEST_CASE("calibration widens the arms' lengths only with every arm segment near the image plane") {
  using detail::range_shape_calibration;
  const body_shape s;
  const upper_body_pose hanging = neutral_pose(s, 2.5);
  CHECK(range_shape_calibration::limbs_in_view_plane(hanging, std::numbers::pi / 4));
  // The left forearm turned towards the camera by 30 and by 60 degrees out of the image
  // plane (about the elbow, in the plane of the hanging forearm and the optical axis).
  for (const double degrees : {30.0, 60.0}) {
    upper_body_pose p = hanging;
    const double a = degrees * std::numbers::pi / 180.0, l = (p.hand_l - p.elbow_l).norm();
    p.hand_l = p.elbow_l + l * Eigen::Vector3d(0, std::cos(a), -std::sin(a));
    // The forearm's middle on the optical axis: its view ray is the z axis, so its angle
    // out of the image plane is exactly `degrees`.
    const Eigen::Vector3d middle = 0.5 * (p.elbow_l + p.hand_l);
    p = detail::translated(p, Eigen::Vector3d(-middle.x(), -middle.y(), 0));
    CHECK(range_shape_calibration::limbs_in_view_plane(p, (degrees + 1) * std::numbers::pi / 180));
    CHECK_FALSE(
        range_shape_calibration::limbs_in_view_plane(p, (degrees - 1) * std::numbers::pi / 180));
  }
  CHECK(range_shape_calibration::limbs_in_view_plane(hanging, std::numbers::pi / 2));
}
