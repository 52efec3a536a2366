// The chapter-7 tracker on the bundled synthetic sequences (the smooth sim body, not
// the tracker's cylinders), with fixed seeds, and on degenerate frames.
#include <articulate/estimators/icp_tracker.hpp>
#include <articulate/estimators/range_tracker.hpp>
#include <articulate/eval/joint_rows.hpp>
#include <articulate/eval/sequence_evaluation.hpp>
#include <articulate/sim/body.hpp>
#include <articulate/sim/scene.hpp>
#include <articulate/sim/tof_sensor.hpp>

#include "common/pnm.hpp"
#include "common/sequence_io.hpp"
#include "test_support.hpp"

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

using namespace articulate;

namespace {

struct sequence {
  pinhole_camera camera;
  std::vector<image<float>> frames;
  eval::pose_sequence truth;
};

sequence load(const std::string& name) {
  const std::string dir = std::string(ARTICULATE_SOURCE_DIR) + "/examples/data/depth/" + name;
  sequence s;
  s.camera = io::read_camera(dir + "/camera.txt");
  const int n = io::count_frames(dir, "depth", ".pgm");
  for (int f = 0; f < n; ++f)
    s.frames.push_back(
        io::depth_from_millimetres(io::read_pgm(io::frame_path(dir, "depth", f, ".pgm"))));
  const std::vector<io::joint_row> rows = io::read_joints_csv(dir + "/joints.csv");
  s.truth = eval::to_pose_sequence(std::span<const io::joint_row>(rows));
  return s;
}

eval::frame_joints to_frame(const pinhole_camera& c, const joint_positions& j) {
  eval::frame_joints out;
  for (std::size_t i = 0; i < joint_count; ++i) {
    const point2d uv = c.project(j[i]);
    out[i] = {uv.x(), uv.y(), j[i].z()};
  }
  return out;
}

/// Tracks the frames in the given order; returns the estimate keyed by the frame's
/// number in the sequence.
eval::pose_sequence run(const sequence& s, const std::vector<int>& order,
                        const range_tracker_options& o = {}) {
  range_tracker<> tracker(s.camera, o);
  eval::pose_sequence estimate;
  for (const int f : order) {
    const range_frame_result r =
        tracker.track(image_view<const float>(s.frames[static_cast<std::size_t>(f)]));
    if (r.status == range_status::tracking) estimate[f] = to_frame(s.camera, r.joints());
  }
  return estimate;
}

std::vector<int> all_frames(const sequence& s) {
  std::vector<int> v(s.frames.size());
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<int>(i);
  return v;
}

// Options for a short run: `scale` times the schedule, and an initialisation of one
// schedule on one chain.
range_tracker_options short_run(double scale) {
  range_tracker_options o;
  o.iteration_scale = scale;
  o.initial_iteration_scale = 1;
  o.initial_chains = 1;
  return o;
}

double success_rate(const sequence& s, const eval::pose_sequence& estimate) {
  return *eval::evaluate_sequence(s.truth, estimate, s.camera).summary.success.rate();
}

}  // namespace

TEST_CASE("the tracker follows each motion category from the first frame, without a manual pose") {
  // Slow sequences of subject A; success = largest joint error under 15 px (sec. 7.4.1).
  // Measured with these seeds: SAPr 1.0, SAPt 1.0, TAM 1.0, BAM 1.0 (see README); the
  // bounds leave a margin of one frame in eight.
  for (const char* name : {"SAPr_slow_A", "SAPt_slow_A", "TAM_slow_A", "BAM_slow_A"}) {
    const sequence s = load(name);
    const double rate = success_rate(s, run(s, all_frames(s)));
    INFO(std::string(name), " success ", rate);
    CHECK(rate >= 0.75);
  }
}

TEST_CASE("step patience cuts a frame's iterations and keeps the poses on the bundled motions") {
  // The slow sequences of subject A, as above. With step_patience every one of a frame's 11
  // schedule steps still runs at least min(200, its length) iterations (each 200 or more;
  // the initialisation runs the same steps three times longer on four chains), and fewer
  // than in full when the chains settle.
  for (const char* name : {"SAPr_slow_A", "TAM_slow_A"}) {
    const sequence s = load(name);
    std::size_t evaluations[2] = {0, 0};
    double rate[2] = {0, 0};
    for (const int patient : {0, 1}) {
      range_tracker_options o;
      o.step_patience = patient ? 200 : 0;
      range_tracker<> tracker(s.camera, o);
      eval::pose_sequence estimate;
      for (std::size_t f = 0; f < s.frames.size(); ++f) {
        const range_frame_result r = tracker.track(image_view<const float>(s.frames[f]));
        evaluations[patient] += r.evaluations;
        if (patient) CHECK(r.evaluations >= 11 * 200);  // every step at least 200
        if (r.status == range_status::tracking)
          estimate[static_cast<int>(f)] = to_frame(s.camera, r.joints());
      }
      rate[patient] = success_rate(s, estimate);
    }
    INFO(std::string(name), " evaluations ", evaluations[0], " -> ", evaluations[1], ", success ",
         rate[0], " -> ", rate[1]);
    CHECK(evaluations[1] < 0.8 * static_cast<double>(evaluations[0]));
    CHECK(rate[1] >= 0.75);
    CHECK(rate[1] >= rate[0] - 0.125);  // at most one frame in eight lost to the cut
  }
}

namespace {
// Subject A in a room without furniture, pelvis at (x, 0.25, 2.6), both arms straight at
// `elevation` from hanging (sim/body.hpp), seen by the simulated ToF camera.
struct sim_shot {
  image<float> depth;
  joint_positions joints;
};
sim_shot render_subject_a(double x, double elevation, random_engine& noise) {
  sim::room_options ro;
  ro.furniture = false;
  random_engine room_engine(7);
  sim::scene scene;
  scene.space = sim::make_room(ro, room_engine);
  const sim::subject_shape shape = sim::subject('A');
  sim::body_pose pose;
  pose.pelvis = Eigen::Vector3d(x, 0.25, 2.6);
  for (sim::arm_angles* arm : {&pose.left, &pose.right}) {
    arm->upper = sim::limb_direction{elevation, 0.15};
    arm->fore = sim::limb_direction{elevation + 0.05, 0.15};
  }
  const sim::body_skeleton skeleton = sim::pose_skeleton(shape, pose);
  scene.body = sim::pose_solids(shape, skeleton);
  sim::tof_options to;
  to.subframes = 1;
  const sim::scene scenes[1] = {scene};
  return {sim::render_tof(to, std::span<const sim::scene>(scenes), noise).depth, skeleton.joints};
}
const pinhole_camera sim_camera = sim::tof_options{}.camera();
range_tracker_options subject_a_options(std::uint64_t seed) {
  const sim::subject_shape shape = sim::subject('A');
  range_tracker_options o;
  o.shape.upper_arm_length = shape.upper_arm_length;
  o.shape.forearm_length = shape.forearm_length + 0.5 * shape.hand_length;
  o.shape_estimation.enabled = false;  // the subject's own lengths: a measured shape, kept
  o.seed = seed;
  return o;
}
// The largest image error of the pose's joints (px).
double max_joint_error(const joint_positions& estimate, const joint_positions& truth) {
  double worst = 0;
  for (std::size_t k = 0; k < joint_count; ++k)
    worst =
        std::max(worst, (sim_camera.project(estimate[k]) - sim_camera.project(truth[k])).norm());
  return worst;
}
}  // namespace

TEST_CASE("arms raised high are found from nothing, elbows on the arms") {
  // Both arms raised 40 degrees above the horizontal and straight, as in the Kinect
  // frames' "hands up" (on the real frames, initialisation chains that all started from
  // hanging arms laid the elbows in the torso; the simulated body is found either way, so
  // this guards the capability, not that remedy).
  random_engine e(7);
  const sim_shot shot = render_subject_a(0.0, 2.27, e);
  for (const std::uint64_t seed : {1, 2, 3}) {
    range_tracker<> tracker(sim_camera, subject_a_options(seed));
    const range_frame_result r = tracker.track(image_view<const float>(shot.depth));
    REQUIRE(r.status == range_status::tracking);
    INFO("seed ", seed);
    CHECK(max_joint_error(r.joints(), shot.joints) < 15.0);
  }
}

TEST_CASE(
    "a fit that worsens past reinitialise_energy_ratio initialises the frame afresh and keeps the "
    "better pose") {
  // Two frames of arms hanging at x = -0.3 m, then the subject 0.9 m to the side with the
  // arms raised overhead: beyond the tracking moves' reach.
  random_engine e(3);
  const sim_shot shots[3] = {render_subject_a(-0.3, 0.3, e), render_subject_a(-0.3, 0.32, e),
                             render_subject_a(0.6, 2.6, e)};
  int lost_without = 0;
  for (const std::uint64_t seed : {1, 2, 3}) {
    INFO("seed ", seed);
    for (const double ratio : {0.0, 1.0}) {  // never; on any worsening
      range_tracker_options o = subject_a_options(seed);
      o.reinitialise_energy_ratio = ratio;
      range_tracker<> tracker(sim_camera, o);
      range_frame_result r;
      for (const sim_shot& shot : shots) r = tracker.track(image_view<const float>(shot.depth));
      REQUIRE(r.status == range_status::tracking);
      const double error = max_joint_error(r.joints(), shots[2].joints);
      INFO("ratio ", ratio, " error ", error, " px");
      if (ratio == 0) {
        CHECK_FALSE(r.reinitialised());
        lost_without += error >= 15.0 ? 1 : 0;
      } else {
        CHECK(r.reinitialised());
        CHECK(r.reason == reinitialise_reason::fit_worsened);
        CHECK(error < 15.0);
      }
    }
  }
  CHECK(lost_without >= 2);  // the remedy is needed: tracking alone loses the subject
  // On a steady video the default never fires.
  const sequence s = load("SAPr_slow_A");
  range_tracker<> steady(s.camera);
  for (const image<float>& frame : s.frames)
    CHECK_FALSE(steady.track(image_view<const float>(frame)).reinitialised());
}

TEST_CASE(
    "a fresh start that wins by more than reinitialise_jump_margin initialises the next frames "
    "afresh too") {
  // Two frames of arms hanging, a jump beyond the moves' reach (the subject 0.9 m to the
  // side, arms overhead: the fit worsens, and the fresh start wins by far), then the
  // same frame three times more, whose fresh starts find nothing better.
  random_engine e(3);
  std::vector<sim_shot> shots;
  shots.push_back(render_subject_a(-0.3, 0.3, e));
  shots.push_back(render_subject_a(-0.3, 0.32, e));
  shots.push_back(render_subject_a(0.6, 2.6, e));
  for (int f = 0; f < 3; ++f) shots.push_back(shots[2]);
  for (const std::size_t after : {0, 2}) {
    for (const double margin : {50.0, std::numeric_limits<double>::infinity()}) {
      range_tracker_options o = subject_a_options(1);
      o.reinitialise_energy_ratio = 1;  // any worsening: the jump's frame
      o.reinitialise_after_jump = after;
      o.reinitialise_jump_margin = margin;
      range_tracker<> tracker(sim_camera, o);
      std::vector<range_frame_result> r;
      for (const sim_shot& shot : shots)
        r.push_back(tracker.track(image_view<const float>(shot.depth)));
      INFO("after ", after, " margin ", margin);
      REQUIRE(r[2].status == range_status::tracking);
      CHECK(r[2].reason == reinitialise_reason::fit_worsened);
      CHECK(r[2].fresh_pose_kept);
      CHECK(max_joint_error(r[2].joints(), shots[2].joints) < 15.0);
      const bool streak = after > 0 && std::isfinite(margin);
      for (std::size_t f = 3; f < shots.size(); ++f) {
        INFO("frame ", f);
        const bool in_streak = streak && f < 3 + after;
        // (Outside a streak the ratio of 1 may still initialise a frame afresh: its D_max
        // and lower-body cut follow a different last pose.)
        CHECK((r[f].reason == reinitialise_reason::after_jump) == in_streak);
        if (in_streak) CHECK(r[f].reinitialised());
        CHECK_FALSE((r[f].fresh_pose_kept && !r[f].reinitialised()));
        CHECK(max_joint_error(r[f].joints(), shots[f].joints) < 15.0);
      }
    }
  }
  // reset() and set_pose() end a streak: the next frames are an initialisation and then
  // tracked frames of their own.
  for (const bool use_reset : {true, false}) {
    range_tracker_options o = subject_a_options(1);
    o.reinitialise_energy_ratio = 1;
    range_tracker<> tracker(sim_camera, o);
    range_frame_result r;
    for (std::size_t f = 0; f < 3; ++f) r = tracker.track(image_view<const float>(shots[f].depth));
    REQUIRE(r.fresh_pose_kept);
    if (use_reset)
      tracker.reset();
    else
      tracker.set_pose(r.pose);
    INFO("reset ", use_reset);
    for (std::size_t f = 3; f < shots.size(); ++f)
      CHECK(tracker.track(image_view<const float>(shots[f].depth)).reason !=
            reinitialise_reason::after_jump);
  }
  // The frames before the jump are tracked without a fresh start.
  range_tracker<> tracker(sim_camera, subject_a_options(1));
  for (std::size_t f = 0; f < 2; ++f) {
    const range_frame_result r = tracker.track(image_view<const float>(shots[f].depth));
    CHECK_FALSE(r.reinitialised());
    CHECK_FALSE(r.fresh_pose_kept);
    CHECK(r.reason == reinitialise_reason::none);
  }
  range_tracker_options bad;
  for (const double v : {-1.0, std::nan("")}) {
    bad.reinitialise_jump_margin = v;
    CHECK_THROWS_NAMING(range_tracker<>(sim_camera, bad), "reinitialise_jump_margin");
  }
}

namespace {
/// A prior that rates every pose the same, `value` nats: the check on the tracked pose's
/// log prior then fires on every tracked frame or on none.
struct constant_prior {
  double value = 0;
  [[nodiscard]] double log_prior(const upper_body_pose&, const pinhole_camera&) const noexcept {
    return value;
  }
};
}  // namespace

TEST_CASE(
    "a tracked pose with a log prior under reinitialise_log_prior initialises the frame afresh") {
  const sequence s = load("SAPr_slow_A");
  range_tracker_options o;
  o.iteration_scale = 0.1;
  o.reinitialise_energy_ratio = 0;  // only the prior's check
  for (const double value : {-100.0, -10.0}) {
    for (const double floor : {-50.0, -std::numeric_limits<double>::infinity()}) {
      o.reinitialise_log_prior = floor;
      // A policy with run-time state is given built; the other policies are built from o.
      using constant_policies = range_tracker_policies<>::with_prior<constant_prior>;
      range_tracker<constant_policies> tracker(s.camera, o,
                                               constant_policies::from(o, constant_prior{value}));
      INFO("prior ", value, " floor ", floor);
      for (std::size_t f = 0; f < 3; ++f) {
        const range_frame_result r = tracker.track(image_view<const float>(s.frames[f]));
        REQUIRE(r.status == range_status::tracking);
        // The first frame is an initialisation already; a tracked one fires iff strained.
        CHECK(r.reinitialised() == (f > 0 && value < floor));
        CHECK(r.reason == (f > 0 && value < floor ? reinitialise_reason::prior_strained
                                                  : reinitialise_reason::none));
        CHECK(r.log_posterior == doctest::Approx(value - r.energy));
      }
    }
  }
  range_tracker_options bad;
  for (const double v : {0.5, std::nan("")}) {
    bad.reinitialise_log_prior = v;
    CHECK_THROWS_NAMING(range_tracker<>(s.camera, bad), "reinitialise_log_prior");
  }
}

TEST_CASE("the tracker recovers by itself after a blank frame and after swapped frames") {
  const sequence s = load("TAM_fast_A");
  range_tracker<> tracker(s.camera);
  const image<float> blank = image<float>::Zero(s.camera.height, s.camera.width);
  eval::pose_sequence estimate;
  // Frames 0-2, a blank frame, then 6, 5, 4, 7: a jump forward and back in time.
  for (const int f : {0, 1, 2, -1, 6, 5, 4, 3, 7}) {
    if (f < 0) {
      const range_frame_result r = tracker.track(image_view<const float>(blank));
      CHECK(r.status == range_status::no_pose);
      continue;
    }
    const range_frame_result r =
        tracker.track(image_view<const float>(s.frames[static_cast<std::size_t>(f)]));
    if (r.status == range_status::tracking) estimate[f] = to_frame(s.camera, r.joints());
  }
  // After the disturbances, the last frames are tracked again.
  const auto result = eval::evaluate_sequence(s.truth, estimate, s.camera);
  int good_after = 0;
  for (const auto& fr : result.frames)
    if ((fr.frame == 3 || fr.frame == 7) && fr.success) ++good_after;
  CHECK(good_after >= 1);
  CHECK(*result.summary.success.rate() >= 0.5);
}

TEST_CASE(
    "a second person 0.7 m behind the subject stays background while the subject is tracked") {
  // Each frame with a copy of the subject 60 px to the side and 0.7 m farther, drawn
  // where the frame is background: the tracker's D_max (foreground_margin behind the
  // body's farthest joint) must leave the copy out.
  sequence s = load("SAPr_slow_A");
  constexpr float behind = 0.7f;
  constexpr index_t shift = 60;
  float nearest_copy = std::numeric_limits<float>::infinity();
  for (image<float>& frame : s.frames) {
    const image<float> original = frame;
    for (index_t y = 0; y < frame.rows(); ++y)
      for (index_t x = shift; x < frame.cols(); ++x) {
        const float subject = original(y, x - shift), here = original(y, x);
        if (subject > 0 && subject < 2.8f && (!(here > 0) || here > subject + behind)) {
          frame(y, x) = subject + behind;
          nearest_copy = std::min(nearest_copy, subject + behind);
        }
      }
  }
  range_tracker<> tracker(s.camera);
  eval::pose_sequence estimate;
  for (std::size_t f = 0; f < s.frames.size(); ++f) {
    const range_frame_result r = tracker.track(image_view<const float>(s.frames[f]));
    REQUIRE(r.status == range_status::tracking);
    if (f > 0) CHECK(r.max_depth < nearest_copy);  // tracked frames: the copy is background
    estimate[static_cast<int>(f)] = to_frame(s.camera, r.joints());
  }
  CHECK(success_rate(s, estimate) >= 0.75);
}

TEST_CASE(
    "a subject covering under a tenth of the frame is initialised on, not on the wall behind") {
  // Frame 0 of a bundled sequence in the middle of a view 1.5 times as wide and high
  // (the same focal length), the rest a wall 1.2 m behind the subject: the subject covers
  // about 5 % of the frame, so the frame's 10th depth percentile lies on the wall.
  const sequence s = load("SAPr_slow_A");
  const index_t left = s.camera.width / 4, top = s.camera.height / 4;
  pinhole_camera wide = s.camera;
  wide.width += 2 * left;
  wide.height += 2 * top;
  wide.cx += static_cast<double>(left);
  wide.cy += static_cast<double>(top);
  image<float> frame = make_image<float>(wide.width, wide.height, 3.7f);
  index_t subject_pixels = 0;
  for (index_t y = 0; y < s.camera.height; ++y)
    for (index_t x = 0; x < s.camera.width; ++x) {
      const float d = s.frames[0](y, x);
      if (d > 0 && d < 2.8f) {
        frame(y + top, x + left) = d;
        ++subject_pixels;
      }
    }
  INFO("subject fraction ",
       static_cast<double>(subject_pixels) / static_cast<double>(frame.size()));
  REQUIRE(static_cast<double>(subject_pixels) < 0.1 * static_cast<double>(frame.size()));
  REQUIRE(static_cast<double>(subject_pixels) > 0.03 * static_cast<double>(frame.size()));
  range_tracker<> tracker(wide);
  const range_frame_result r = tracker.track(image_view<const float>(frame));
  REQUIRE(r.status == range_status::tracking);
  const auto& truth = s.truth.at(0);
  const point2d head = wide.project(r.pose.top_head());
  const auto& t = truth[index_of(joint::top_head)];
  const point2d expected(t.u + static_cast<double>(left), t.v + static_cast<double>(top));
  INFO("head at ", head.transpose(), ", truth ", expected.transpose());
  CHECK((head - expected).norm() < 8.0);
  CHECK(r.pose.top_head().z() < 3.0);
}

TEST_CASE("same seed, same poses; 1 and 2 threads of chains give the same poses") {
  const sequence s = load("SAPr_fast_A");
  range_tracker_options o;
  o.iteration_scale = 0.25;
  o.chains = 2;
  range_tracker<> a(s.camera, o), b(s.camera, o);
  for (int f = 0; f < 3; ++f) {
    const image_view<const float> frame(s.frames[static_cast<std::size_t>(f)]);
    const auto ra = a.track(frame);  // sequential_execution
    const auto rb = b.track(frame, thread_execution{2});
    REQUIRE(ra.status == range_status::tracking);
    CHECK(to_parameters(ra.pose) == to_parameters(rb.pose));
    CHECK(ra.energy == rb.energy);
    CHECK(ra.calibrating == rb.calibrating);  // shape estimation (on by default) as well
    CHECK(ra.shape == rb.shape);
    // The dirty-pixel count is the chains' sum, the same with threads; every proposal
    // re-renders at most the frame, and the body's proposals re-render something.
    CHECK(ra.dirty_pixels == rb.dirty_pixels);
    CHECK(ra.dirty_pixels > ra.evaluations);
    CHECK(ra.dirty_pixels <=
          ra.evaluations * static_cast<std::size_t>(s.camera.width * s.camera.height));
  }
}

TEST_CASE("degenerate frames: no pose or a finite pose, never a crash or NaN") {
  const sequence s = load("SAPr_slow_A");
  const pinhole_camera c = s.camera;
  range_tracker_options o;
  o.iteration_scale = 0.1;
  range_tracker<> tracker(c, o);
  const image<float> blank = image<float>::Zero(c.height, c.width);
  const image<float> saturated =
      image<float>::Constant(c.height, c.width, 0.3f);  // everything "near"
  const image<float> nan =
      image<float>::Constant(c.height, c.width, std::numeric_limits<float>::quiet_NaN());
  image<float> noise(c.height, c.width);
  random_engine engine(3);
  for (index_t i = 0; i < noise.size(); ++i)
    noise.data()[i] = static_cast<float>(uniform(engine, 0.3, 5.0));
  const std::vector<const image<float>*> frames = {&blank,       &nan, &saturated,  &noise,
                                                   &s.frames[0], &nan, &s.frames[1]};
  for (const image<float>* frame : frames) {
    const range_frame_result r = tracker.track(image_view<const float>(*frame));
    if (r.status == range_status::tracking) {
      CHECK(to_parameters(r.pose).allFinite());
      CHECK(std::isfinite(r.energy));
    }
  }
  CHECK(tracker.track(image_view<const float>(blank)).status == range_status::no_pose);
  CHECK(tracker.track(image_view<const float>(nan)).status == range_status::no_pose);
  // A 1x1 camera and frame.
  const pinhole_camera tiny{1, 1, 0, 0, 1, 1};
  range_tracker<> small(tiny, o);
  const image<float> one = image<float>::Constant(1, 1, 1.0f);
  CHECK(small.track(image_view<const float>(one)).status == range_status::no_pose);
  // 16-bit millimetres, as a Kinect delivers them, give the same pose as metres.
  range_tracker<> in_mm(c, o), in_m(c, o);
  const image<std::uint16_t> mm = io::depth_to_millimetres(s.frames[0]);
  const image<float> metres = io::depth_from_millimetres(mm);
  CHECK(to_parameters(in_mm.track(image_view<const std::uint16_t>(mm)).pose) ==
        to_parameters(in_m.track(image_view<const float>(metres)).pose));
}

TEST_CASE("bad input to the trackers throws naming the parameter") {
  const pinhole_camera c = pinhole_camera::from_horizontal_fov(176, 144, 0.83);
  range_tracker<> tracker(c);
  const image<float> wrong = image<float>::Zero(10, 10);
  CHECK_THROWS_NAMING(tracker.track(image_view<const float>(wrong)), "depth");
  CHECK_THROWS_NAMING(range_tracker<>(pinhole_camera{0, 1, 0, 0, 5, 5}), "fx");
  range_tracker_options o;
  o.iteration_scale = 0;
  CHECK_THROWS_NAMING(range_tracker<>(c, o), "iteration_scale");
  o = {};
  o.chains = 0;
  CHECK_THROWS_NAMING(range_tracker<>(c, o), "chains");
  {
    // Each bad value of an option is rejected naming the option.
    const auto rejects = [&](auto member, auto value, const char* name) {
      range_tracker_options bad;
      bad.*member = value;
      CAPTURE(name);
      CHECK_THROWS_NAMING(range_tracker<>(c, bad), name);
    };
    // An initialisation never gets fewer iterations than a tracked frame.
    rejects(&range_tracker_options::initial_iteration_scale, 0.5, "initial_iteration_scale");
    rejects(&range_tracker_options::initial_chains, std::size_t{0}, "initial_chains");
    rejects(&range_tracker_options::step_patience, index_t{-1}, "step_patience");
    rejects(&range_tracker_options::step_patience, index_t{100001}, "step_patience");
    for (const double margin : {0.0, std::nan("")}) {
      rejects(&range_tracker_options::foreground_margin, margin, "foreground_margin");
      rejects(&range_tracker_options::initial_foreground_margin, margin,
              "initial_foreground_margin");
    }
    for (const double q : {-0.1, 1.0, std::nan("")})
      rejects(&range_tracker_options::initial_depth_quantile, q, "initial_depth_quantile");
    for (const double ratio : {0.5, -1.0, std::nan(""), std::numeric_limits<double>::infinity()})
      rejects(&range_tracker_options::reinitialise_energy_ratio, ratio,
              "reinitialise_energy_ratio");
    for (const index_t step : {0, -1, 9}) {
      rejects(&range_tracker_options::likelihood_row_step, step, "likelihood_row_step");
      rejects(&range_tracker_options::initial_likelihood_row_step, step,
              "initial_likelihood_row_step");
    }
    range_tracker_options bad;
    bad.likelihood.depth_threshold = -1;
    CHECK_THROWS_NAMING(range_tracker<>(c, bad), "depth_threshold");
    // The moves' and detectors' options are checked when the tracker is made, not on
    // the first frame; a detector's are named with the detector.
    for (const double sigma : {0.0, -0.01, std::nan("")}) {
      bad = {};
      bad.moves.position_sigma = sigma;
      CHECK_THROWS_NAMING(range_tracker<>(c, bad), "moves.position_sigma");
      bad = {};
      bad.moves.snap_sigma = sigma;
      CHECK_THROWS_NAMING(range_tracker<>(c, bad), "moves.snap_sigma");
    }
    bad = {};
    bad.moves.depth_window = -1;
    CHECK_THROWS_NAMING(range_tracker<>(c, bad), "moves.depth_window");
    bad = {};
    bad.heads.max_score = 0;
    CHECK_THROWS_WITH_AS(range_tracker<>(c, bad),
                         doctest::Contains("(heads): parameter 'max_score'"),
                         std::invalid_argument);
    bad = {};
    bad.hands.min_separation = std::nan("");
    CHECK_THROWS_WITH_AS(range_tracker<>(c, bad),
                         doctest::Contains("(hands): parameter 'min_separation'"),
                         std::invalid_argument);
    bad = {};
    bad.forearms.max_candidates = 0;
    CHECK_THROWS_WITH_AS(range_tracker<>(c, bad),
                         doctest::Contains("(forearms): parameter 'max_candidates'"),
                         std::invalid_argument);
  }
  o = {};
  o.move_probabilities.random_walk = 0;
  CHECK_THROWS_NAMING(range_tracker<>(c, o), "move_probabilities.random_walk");
  o = {};
  o.move_probabilities.swing_limb = -0.1;
  CHECK_THROWS_NAMING(range_tracker<>(c, o), "move_probabilities");
  o.move_probabilities.swing_limb = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_NAMING(range_tracker<>(c, o), "move_probabilities");
  o = {};
  o.shape.forearm_width = -1;
  CHECK_THROWS_NAMING(range_tracker<>(c, o), "forearm_width");
  upper_body_pose bad;
  bad.hand_l.x() = std::nan("");
  CHECK_THROWS_NAMING(tracker.set_pose(bad), "hand_l");
  icp_tracker icp(c);
  CHECK_THROWS_NAMING(icp.track(image_view<const float>(wrong)), "depth");
  icp_tracker_options io_;
  io_.iterations = 0;
  CHECK_THROWS_NAMING(icp_tracker(c, io_), "iterations");
}

TEST_CASE(
    "ICP baseline: tracks from a correct start, keeps the last pose on failure, cannot start "
    "alone") {
  const sequence s = load("SAPr_slow_A");
  icp_tracker icp(s.camera);
  CHECK(icp.track(image_view<const float>(s.frames[0])).status == icp_status::no_pose);  // no start
  joint_positions start;
  for (std::size_t j = 0; j < joint_count; ++j) {
    const auto& o = s.truth.at(0)[j];
    start[j] = s.camera.back_project(o.u, o.v, o.z);
  }
  icp.set_pose(upper_body_pose::from_joints(start));
  eval::pose_sequence estimate;
  for (int f = 0; f < static_cast<int>(s.frames.size()); ++f) {
    const icp_frame_result r =
        icp.track(image_view<const float>(s.frames[static_cast<std::size_t>(f)]));
    REQUIRE(r.status == icp_status::tracking);
    CHECK(std::isfinite(r.error));
    estimate[f] = to_frame(s.camera, r.joints());
  }
  const auto result = eval::evaluate_sequence(s.truth, estimate, s.camera);
  INFO("ICP success ", *result.summary.success.rate());
  CHECK(*result.summary.success.rate() >= 0.25);
  // ICP-LP: an empty frame is a failure (no points): the last pose stays.
  const upper_body_pose before = *icp.pose();
  const image<float> blank = image<float>::Zero(s.camera.height, s.camera.width);
  const icp_frame_result r = icp.track_keep_last_pose(image_view<const float>(blank));
  CHECK(r.status == icp_status::no_pose);
  CHECK(to_parameters(*icp.pose()) == to_parameters(before));
}

TEST_CASE(
    "the prior is a policy: a flat prior lets impossible poses through, the default rejects them") {
  const sequence s = load("SAPr_slow_A");
  range_tracker_options o;
  o.iteration_scale = 0.1;
  range_tracker<range_tracker_policies<>::with_prior<flat_pose_prior>> flat(s.camera, o);
  const range_frame_result r = flat.track(image_view<const float>(s.frames[0]));
  REQUIRE(r.status == range_status::tracking);
  CHECK(to_parameters(r.pose).allFinite());
  // Without a prior the log posterior is minus the energy exactly.
  CHECK(r.log_posterior == doctest::Approx(-r.energy));
  // With the default prior, an impossible start (head below the neck) is never the answer:
  // the tracker cannot climb from it and initialises the frame instead.
  range_tracker<> strict(s.camera, o);
  upper_body_pose upside_down = r.pose;
  upside_down.head_offset = -upside_down.head_offset;
  strict.set_pose(upside_down);
  const range_frame_result q = strict.track(image_view<const float>(s.frames[0]));
  REQUIRE(q.status == range_status::tracking);
  CHECK(pose_prior(o.shape).classify(q.pose, s.camera) == impossible_pose::none);
}

namespace {
// A likelihood policy that forwards to the default, built from the same options, and
// counts its frames.
struct counting_likelihood {
  std::shared_ptr<int> frames = std::make_shared<int>(0);
  range_likelihood_default inner;
  explicit counting_likelihood(const range_tracker_options& o) : inner(o) {}
  range_likelihood operator()(image_view<const float> depth, const pinhole_camera& c,
                              double max_depth, index_t row_step) const {
    ++*frames;
    return inner(depth, c, max_depth, row_step);
  }
};

// A likelihood of another type: the silhouette term alone (eq. 7.4-7.5), forwarding
// only the rectangle sums, so the evaluator takes its run-by-run path.
struct silhouette_only {
  using terms_type = range_terms;
  range_likelihood inner;
  [[nodiscard]] range_terms empty_terms() const { return inner.empty_terms(); }
  [[nodiscard]] range_terms score_delta(image_view<const float> r, const rect& region) const {
    return inner.score_delta(r, region);
  }
  [[nodiscard]] double energy(const range_terms& t) const {
    return 0.5 * static_cast<double>(t.silhouette);
  }
  [[nodiscard]] index_t width() const { return inner.width(); }
  [[nodiscard]] index_t height() const { return inner.height(); }
};
struct silhouette_policy {
  range_likelihood_default inner;
  explicit silhouette_policy(const range_tracker_options& o) : inner(o) {}
  silhouette_only operator()(image_view<const float> depth, const pinhole_camera& c,
                             double max_depth, index_t row_step) const {
    return silhouette_only{inner(depth, c, max_depth, row_step)};
  }
};

// A move set of the random walk alone, counting how often it is asked for moves.
struct random_walk_only {
  std::shared_ptr<int> calls = std::make_shared<int>(0);
  explicit random_walk_only(const range_tracker_options&) {}
  template <class Mixture>
  void add_moves(Mixture& moves, const std::shared_ptr<const range_move_data>& data) const {
    ++*calls;
    moves.add("random_walk", 1.0, range_random_walk{data});
  }
};
}  // namespace

static_assert(range_likelihood_policy<range_likelihood_default>);
static_assert(range_likelihood_policy<silhouette_policy>);
static_assert(!range_likelihood_policy<int>);
static_assert(!range_likelihood_policy<range_likelihood>);  // a likelihood, not a policy making one
static_assert(range_move_policy<range_default_moves>);
static_assert(range_move_policy<random_walk_only>);
static_assert(!range_move_policy<int>);

TEST_CASE("the likelihood and the move set are policies") {
  const sequence s = load("SAPr_slow_A");
  const range_tracker_options o = short_run(0.1);
  // Forwarding to the default changes nothing: the same poses, bit for bit.
  range_tracker<> plain(s.camera, o);
  using counting_policies = range_tracker_policies<>::with_likelihood<counting_likelihood>;
  range_tracker<counting_policies> counted(s.camera, o);
  for (int f = 0; f < 2; ++f) {
    const auto a = plain.track(image_view<const float>(s.frames[static_cast<std::size_t>(f)]));
    const auto b = counted.track(image_view<const float>(s.frames[static_cast<std::size_t>(f)]));
    REQUIRE(a.status == range_status::tracking);
    CHECK(to_parameters(a.pose) == to_parameters(b.pose));
  }
  CHECK(*counted.policies().likelihood.frames == 2);
  // Another likelihood type and a reduced move set: the tracker runs on them, and the
  // energy it reports is theirs (half the silhouette count: a multiple of 0.5).
  using custom_policies =
      range_tracker_policies<>::with_likelihood<silhouette_policy>::with_moves<random_walk_only>;
  range_tracker<custom_policies> custom(s.camera, o);
  const auto r = custom.track(image_view<const float>(s.frames[0]));
  REQUIRE(r.status == range_status::tracking);
  CHECK(to_parameters(r.pose).allFinite());
  CHECK(*custom.policies().moves.calls == 2);  // head/torso phase, then the rest of the schedule
  CHECK(std::fabs(2.0 * r.energy - std::round(2.0 * r.energy)) < 1e-6);
  CHECK(r.energy > 0);
}

namespace {
// A custom likelihood policy: the default's eq. 7.3-7.9 under the options it was built
// from, which it keeps so that the test can see them.
struct recording_likelihood {
  range_likelihood_options built_from;
  explicit recording_likelihood(const range_tracker_options& o) : built_from(o.likelihood) {}
  range_likelihood operator()(image_view<const float> depth, const pinhole_camera& c,
                              double max_depth, index_t row_step) const {
    return range_likelihood_default(built_from)(depth, c, max_depth, row_step);
  }
};
// A stateful likelihood policy that cannot be built from the options.
struct unbuildable_likelihood {
  range_likelihood_options options;
  range_likelihood operator()(image_view<const float> depth, const pinhole_camera& c,
                              double max_depth, index_t row_step) const {
    return range_likelihood_default(options)(depth, c, max_depth, row_step);
  }
};
using recording_policies = range_tracker_policies<>::with_likelihood<recording_likelihood>;
}  // namespace

static_assert(std::is_same_v<range_tracker<>, range_tracker<range_tracker_policies<>>>);
static_assert(std::is_same_v<recording_policies::likelihood_policy, recording_likelihood>);
static_assert(std::is_same_v<recording_policies::prior_policy, pose_prior>);
static_assert(std::is_same_v<recording_policies::with_likelihood<range_likelihood_default>,
                             range_tracker_policies<>>);
static_assert(range_policy_buildable<recording_likelihood>);
static_assert(range_policy_buildable<cylinder_renderer> && range_policy_buildable<pose_prior> &&
              range_policy_buildable<range_likelihood_default> &&
              range_policy_buildable<range_default_moves>);
// No silent default construction: a policy that cannot be built from the options makes a
// bundle that must be given it built.
static_assert(!range_policy_buildable<unbuildable_likelihood>);
static_assert(range_policy_buildable<flat_pose_prior>);  // stateless: nothing to build from
using unbuildable_policies = range_tracker_policies<>::with_likelihood<unbuildable_likelihood>;
static_assert(!std::is_constructible_v<unbuildable_policies, const range_tracker_options&>);
static_assert(!std::is_constructible_v<range_tracker<unbuildable_policies>, const pinhole_camera&,
                                       const range_tracker_options&>);
static_assert(std::is_constructible_v<range_tracker<unbuildable_policies>, const pinhole_camera&,
                                      const range_tracker_options&, unbuildable_policies>);

TEST_CASE("one line swaps the likelihood, and the custom likelihood is built from the options") {
  const sequence s = load("SAPr_slow_A");
  range_tracker_options o = short_run(0.1);
  o.likelihood.lambda_silhouette *= 2;  // not the default: it must reach the custom policy
  o.likelihood.depth_threshold = 0.08;
  range_tracker<recording_policies> custom(s.camera, o);
  const range_likelihood_options& built = custom.policies().likelihood.built_from;
  CHECK(built.lambda_silhouette == o.likelihood.lambda_silhouette);
  CHECK(built.depth_threshold == o.likelihood.depth_threshold);
  // The same likelihood as the default policy under the same options: the same poses.
  range_tracker<> plain(s.camera, o);
  for (int f = 0; f < 2; ++f) {
    const image_view<const float> frame(s.frames[static_cast<std::size_t>(f)]);
    const auto a = plain.track(frame);
    const auto b = custom.track(frame);
    REQUIRE(a.status == range_status::tracking);
    CHECK(to_parameters(a.pose) == to_parameters(b.pose));
    CHECK(a.energy == b.energy);
  }
  // A stateful policy that is not buildable is handed over built; the rest still come
  // from the options.
  unbuildable_likelihood given;
  given.options = o.likelihood;
  range_tracker<unbuildable_policies> handed(s.camera, o, unbuildable_policies::from(o, given));
  CHECK(handed.policies().likelihood.options.lambda_silhouette == o.likelihood.lambda_silhouette);
  const auto r = handed.track(image_view<const float>(s.frames[0]));
  REQUIRE(r.status == range_status::tracking);
  range_tracker<> again(s.camera, o);
  const auto expected = again.track(image_view<const float>(s.frames[0]));
  CHECK(to_parameters(r.pose) == to_parameters(expected.pose));
}

#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdeprecated-declarations"
#endif
TEST_CASE("the deprecated five-parameter spelling still compiles and tracks as before") {
  const sequence s = load("SAPr_fast_A");
  range_tracker_options o = short_run(0.1);
  o.chains = 2;
  basic_range_tracker<cylinder_renderer, thread_execution> old(s.camera, o, thread_execution{2});
  basic_range_tracker<cylinder_renderer, sequential_execution, flat_pose_prior> old_flat(
      s.camera, o, sequential_execution{}, cylinder_renderer{}, flat_pose_prior{});
  range_tracker<> now(s.camera, o);
  range_tracker<range_tracker_policies<>::with_prior<flat_pose_prior>> now_flat(s.camera, o);
  for (int f = 0; f < 2; ++f) {
    const image_view<const float> frame(s.frames[static_cast<std::size_t>(f)]);
    const auto a = old.track(frame);
    const auto b = now.track(frame);
    REQUIRE(a.status == range_status::tracking);
    CHECK(to_parameters(a.pose) == to_parameters(b.pose));
    CHECK(to_parameters(old_flat.track(frame).pose) == to_parameters(now_flat.track(frame).pose));
  }
}
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

TEST_CASE("the likelihood is summed over every k-th row, each scored pixel weighing k") {
  const sequence s = load("SAPr_slow_B");
  range_tracker_options o = short_run(0.2);
  o.lower_body_margin = -1;  // score the frame as it is, so the oracle below sees the same pixels
  o.shape_estimation.enabled = false;  // the oracle below draws options.shape
  for (const index_t step : {1, 2, 3}) {
    CAPTURE(step);
    o.likelihood_row_step = step;
    range_tracker<> tracker(s.camera, o);
    for (int f = 0; f < 3; ++f) {
      const image_view<const float> frame(s.frames[static_cast<std::size_t>(f)]);
      const auto r = tracker.track(frame);
      REQUIRE(r.status == range_status::tracking);
      // The oracle: the documented likelihood of the frame's sampled rows, rendered from
      // the sampled camera (the first frame, an initialisation, uses every row).
      const index_t k = f == 0 ? o.initial_likelihood_row_step : step;
      incremental_evaluator<> ev(s.camera.sampled_rows(k), range_likelihood_default{o.likelihood}(
                                                               frame, s.camera, r.max_depth, k));
      const double sampled = ev.reset(upper_body{r.pose, o.shape});
      CHECK(r.energy == doctest::Approx(static_cast<double>(k) * sampled).epsilon(1e-9));
    }
  }
  // Sampled rows still hold the body: with the default options otherwise, every joint of
  // a sequence's frames within the success threshold at every step.
  for (const index_t step : {1, 2, 3}) {
    CAPTURE(step);
    range_tracker_options d;
    d.likelihood_row_step = step;
    const eval::pose_sequence estimate = run(s, all_frames(s), d);
    CHECK(success_rate(s, estimate) == 1.0);
  }
  // A frame with fewer rows than the step scores every row it has (here, from a given
  // pose, so that the frame reaches the MCMC).
  range_tracker_options tiny;
  tiny.likelihood_row_step = 8;
  tiny.iteration_scale = 0.05;
  tiny.lower_body_margin = -1;  // the oracle below scores the frame as it is
  const pinhole_camera c{20, 20, 1.5, 1.5, 4, 4};
  range_tracker<> t(c, tiny);
  t.set_pose(neutral_pose(tiny.shape, 2.0));
  const image<float> flat = make_image<float>(4, 4, 2.0f);
  const auto r = t.track(image_view<const float>(flat));
  REQUIRE(r.status == range_status::tracking);
  CHECK(to_parameters(r.pose).allFinite());
  incremental_evaluator<> every_row(
      c, range_likelihood_default{tiny.likelihood}(view(flat), c, r.max_depth, 1));
  CHECK(r.energy == doctest::Approx(every_row.reset(upper_body{r.pose, tiny.shape})).epsilon(1e-9));
}

TEST_CASE(
    "large frames are tracked at the working resolution: a 2x upsampled sequence gives the same "
    "poses") {
  const sequence s = load("TAM_slow_A");
  range_tracker_options o;
  o.iteration_scale = 0.25;
  // The same frames at twice the size (each pixel a 2x2 block) with the camera scaled to
  // match; a working width of 176 brings them back to the original pixels exactly.
  const pinhole_camera big = s.camera.scaled(2.0);
  range_tracker_options ob = o;
  ob.working_width = 176;
  range_tracker<> small_tracker(s.camera, o), big_tracker(big, ob);
  CHECK(big_tracker.camera() == big);
  for (int f = 0; f < 3; ++f) {
    const image<float>& frame = s.frames[static_cast<std::size_t>(f)];
    image<float> up(2 * frame.rows(), 2 * frame.cols());
    for (index_t y = 0; y < up.rows(); ++y)
      for (index_t x = 0; x < up.cols(); ++x) up(y, x) = frame(y / 2, x / 2);
    const auto a = small_tracker.track(image_view<const float>(frame));
    const auto b = big_tracker.track(image_view<const float>(up));
    REQUIRE(a.status == range_status::tracking);
    REQUIRE(b.status == range_status::tracking);
    CHECK(to_parameters(a.pose) == to_parameters(b.pose));
  }
  // At full size (working_width 0) the big frames are tracked too, just slower.
  range_tracker_options full = o;
  full.working_width = 0;
  range_tracker<> full_tracker(big, full);
  CHECK_THROWS_NAMING(full_tracker.track(image_view<const float>(s.frames[0])),
                      "depth");  // wrong size
  o.working_width = 16;
  CHECK_THROWS_NAMING(range_tracker<>(s.camera, o), "working_width");
}
