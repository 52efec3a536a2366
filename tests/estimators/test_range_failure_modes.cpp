// The range tracker on the failure modes of unseen subjects and motions, with the shape
// estimated (no model.txt): an arm lost while it points at the camera in front of the
// body, found again within 3 frames; a torso leaning 40 degrees and more (picking
// something up, throwing); and the pelvis of subjects whose torso is 15 % longer or
// shorter than the default adult's. Sequences are drawn by the simulator (the smooth sim body, not
// the tracker's cylinders) from fixed seeds.
#include <articulate/estimators/range_tracker.hpp>
#include <articulate/sim/generator.hpp>
#include <articulate/sim/motion.hpp>
#include <articulate/sim/population.hpp>
#include <articulate/sim/scene.hpp>
#include <articulate/sim/tof_sensor.hpp>

#include "test_support.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

using namespace articulate;

namespace {

struct simulated_frame {
  image<float> depth;     // metres
  joint_positions truth;  // camera coordinates
  double lean = 0;        // the torso's forward bend, radians
};

// `frames` frames at 15 fps of the motion `mo` performed by `shape` in front of the
// simulated ToF camera (SR3000, 176x144) in the room `ro`, variation from `seed`; with
// `dropped` > 0 the sensor loses that many frames after frame `drop_after` (the frames
// after it show the motion that much later).
std::vector<simulated_frame> simulate(const sim::subject_shape& shape,
                                      const sim::motion_options& mo, const sim::room_options& ro,
                                      std::uint64_t seed, int frames, int drop_after = 0,
                                      int dropped = 0) {
  random_engine motion_engine = make_stream(seed, 0), room_engine = make_stream(seed, 1);
  const sim::scene_generator gen(shape, sim::motion(mo, shape, motion_engine),
                                 sim::make_room(ro, room_engine));
  const sim::tof_options tof;
  std::vector<simulated_frame> out;
  for (int i = 0; i < frames; ++i) {
    const int shown = dropped > 0 && i > drop_after ? i + dropped : i;
    const double t = static_cast<double>(shown) / 15.0;
    random_engine noise = make_stream(seed, 100 + static_cast<std::uint64_t>(i));
    const auto scenes = gen.exposure(t, tof.subframes, 0.5 / 15.0);
    out.push_back(
        {sim::render_tof(tof, scenes, noise).depth, gen.joints_at(t), gen.pose_at(t).lean});
  }
  return out;
}

// The same for `kind` 2.6 m from the camera in the default room.
std::vector<simulated_frame> simulate(const sim::subject_shape& shape, sim::motion_kind kind,
                                      std::uint64_t seed, int frames) {
  sim::motion_options mo;
  mo.kind = kind;
  mo.distance = 2.6;
  return simulate(shape, mo, sim::room_options{}, seed, frames);
}

// Image error of every joint, pixels, per tracked frame (NaN for a frame without a pose),
// by a tracker with `options` (default: the default adult, shape estimated, no model.txt).
// With `starts`, the image error of every joint of the pose each frame starts from (the
// previous frame's; NaN without one).
std::vector<std::array<double, joint_count>> track_errors(
    const std::vector<simulated_frame>& seq, const range_tracker_options& options = {},
    std::vector<std::array<double, joint_count>>* starts = nullptr) {
  const pinhole_camera camera = sim::tof_options{}.camera();
  range_tracker<> tracker(camera, options);
  std::vector<std::array<double, joint_count>> out;
  for (const auto& f : seq) {
    if (starts != nullptr) {
      std::array<double, joint_count> e{};
      e.fill(std::numeric_limits<double>::quiet_NaN());
      if (tracker.previous_pose()) {
        const joint_positions j = tracker.previous_pose()->joints();
        for (std::size_t k = 0; k < joint_count; ++k)
          e[k] = (camera.project(j[k]) - camera.project(f.truth[k])).norm();
      }
      starts->push_back(e);
    }
    const range_frame_result r = tracker.track(image_view<const float>(f.depth));
    std::array<double, joint_count> e{};
    e.fill(std::numeric_limits<double>::quiet_NaN());
    if (r.status == range_status::tracking) {
      const joint_positions j = r.joints();
      for (std::size_t k = 0; k < joint_count; ++k)
        e[k] = (camera.project(j[k]) - camera.project(f.truth[k])).norm();
    }
    out.push_back(e);
  }
  return out;
}

// Sec. 7.4.1's success: every joint within 15 px at 176 wide.
bool success(const std::array<double, joint_count>& e) {
  return std::all_of(e.begin(), e.end(), [](double v) { return v < 15.0; });
}

}  // namespace

TEST_CASE("an arm pointing at the camera in front of the body is found again within 3 frames") {
  // A broad, short-armed subject (girth 1.27, arms 0.94 of subject A's) off the optical
  // axis points the left arm at the camera, the hand 0.3-0.5 m in front of the chest
  // and inside the torso's outline in the image. The hand is easy to lose there (its
  // pixels lie over the torso's), and the tracker must find it again from the
  // hand and forearm candidates: no more than 3 frames in a row with the arm's elbow or
  // hand beyond the success criterion (15 px), the arm tracked on most frames.
  const std::uint64_t seed = 3963875020265259197ULL;
  random_engine subject_engine = make_stream(seed, 2);
  const sim::subject_shape shape = sim::random_subject(subject_engine);
  sim::motion_options mo;
  mo.kind = sim::motion_kind::single_arm_pointing;
  mo.left_arm = true;
  mo.distance = 2.80668;
  mo.lateral = 0.148366;
  mo.camera_height = 1.19466;
  sim::room_options ro;
  ro.wall_distance = 4.76853;
  ro.camera_height = mo.camera_height;
  const auto seq = simulate(shape, mo, ro, seed, 30);
  const auto errors = track_errors(seq);
  int longest_loss = 0, run = 0, arm_fitted = 0;
  for (const auto& e : errors) {
    const bool lost = !(e[index_of(joint::hand_l)] < 15.0 && e[index_of(joint::elbow_l)] < 15.0);
    run = lost ? run + 1 : 0;
    longest_loss = std::max(longest_loss, run);
    arm_fitted += lost ? 0 : 1;
  }
  INFO("left arm within 15 px on ", arm_fitted, " of ", errors.size(), " frames; longest loss ",
       longest_loss, " frames");
  CHECK(longest_loss <= 3);
  CHECK(arm_fitted >= 0.85 * static_cast<double>(errors.size()));
}

TEST_CASE(
    "an arm lost when the sensor drops frames of a fast swing is found again within 3 frames") {
  // A random subject swings the right arm out from pointing at the camera (SAPt, fast),
  // and the sensor drops 6 frames (0.4 s) after frame 9: the arm the tracker carries
  // into frame 10 lies tens of pixels from the arm in the frame (checked: a real loss, not
  // a small drift), beyond the random walk's reach. The hand and forearm candidates of the
  // frame propose the arm where it is (snap to forearm), and the arm must be tracked again
  // within 3 frames: no more than 3 frames in a row from frame 10 on with its elbow or hand
  // beyond the success criterion (15 px).
  const auto run = [](double snap_to_forearm, double& start_error, int& longest_loss) {
    const std::uint64_t seed = 1002;
    random_engine subject_engine = make_stream(seed, 2), layout = make_stream(seed, 3);
    const sim::subject_shape shape = sim::random_subject(subject_engine);
    sim::motion_options mo;
    mo.kind = sim::motion_kind::single_arm_pointing;
    mo.pace = sim::motion_pace::fast;
    const double distance = uniform(layout, 2.4, 2.9);
    const double lateral = uniform(layout, -0.3, 0.3);
    mo.distance = distance;
    mo.lateral = lateral;
    mo.left_arm = uniform_index(layout, 2) == 1;
    REQUIRE_FALSE(mo.left_arm);
    const int drop_after = 9;
    const auto seq = simulate(shape, mo, sim::room_options{}, seed, 20, drop_after, 6);
    range_tracker_options o;
    o.move_probabilities.snap_to_forearm = snap_to_forearm;
    // The shape kept (the average adult): the frames after the gap would otherwise be
    // calibration frames, and the chain's path would follow the shape estimate's.
    o.shape_estimation.enabled = false;
    std::vector<std::array<double, joint_count>> starts;
    const auto errors = track_errors(seq, o, &starts);
    const auto arm = [](const std::array<double, joint_count>& e) {
      return std::max(e[index_of(joint::hand_r)], e[index_of(joint::elbow_r)]);
    };
    start_error = arm(starts[drop_after + 1]);
    REQUIRE(std::isfinite(start_error));  // the tracker carries a pose into frame 10
    longest_loss = 0;
    int loss = 0;
    for (std::size_t i = drop_after + 1; i < errors.size(); ++i) {
      loss = arm(errors[i]) < 15.0 ? 0 : loss + 1;
      longest_loss = std::max(longest_loss, loss);
    }
  };
  double start_error = 0;
  int longest_loss = 0;
  run(range_move_probabilities{}.snap_to_forearm, start_error, longest_loss);
  INFO("right arm of the start ", start_error, " px off; longest loss ", longest_loss, " frames");
  CHECK(start_error > 30);
  CHECK(longest_loss <= 3);
  // The control: without the snap to the forearm candidates the random walk alone does
  // not find the arm within 3 frames, so the recovery above is the detectors'.
  double start_without = 0;
  int loss_without = 0;
  run(0.0, start_without, loss_without);
  INFO("without the snap: longest loss ", loss_without, " frames");
  CHECK(loss_without > 3);
}

TEST_CASE("a torso leaning 40 degrees and more is fitted within the success criterion") {
  // Picking something up (the torso bends towards the camera, the arms hang to the floor)
  // and an overhand throw, every frame whose torso leans 40 degrees or more. The lower
  // body cut's own test (test_lower_body_cut.cpp) checks that hands hanging from such a
  // torso are kept.
  for (const auto kind : {sim::motion_kind::pick_up, sim::motion_kind::throw_object}) {
    const auto seq = simulate(sim::subject('A'), kind, 11, 30);
    const auto errors = track_errors(seq);
    int leaning = 0, fitted = 0;
    for (std::size_t i = 0; i < seq.size(); ++i) {
      if (seq[i].lean < sim::leaning_motion_min_lean) continue;
      ++leaning;
      fitted += success(errors[i]) ? 1 : 0;
    }
    INFO(sim::short_name(kind), ": ", fitted, " of ", leaning, " leaning frames fitted");
    REQUIRE(leaning >= 5);  // the motion does lean that far within 2 s
    CHECK(fitted >= 0.8 * leaning);
  }
}

TEST_CASE("the pelvis lands within 10 px on subjects with a torso 15 % longer or shorter") {
  // The torso lengths differ from the default adult's by about 15 %; after calibration
  // (default schedule: frames 9-23) the estimated torso length puts the pelvis on the
  // subject's.
  for (const double torso_leg : {-0.15, 0.15}) {
    sim::subject_factors f;
    f.torso_leg = torso_leg;
    const sim::subject_shape shape = sim::subject_from_factors(f);
    const auto seq = simulate(shape, sim::motion_kind::two_arm, 5, 36);
    const auto errors = track_errors(seq);
    int frames = 0, within = 0;
    for (std::size_t i = 24; i < seq.size(); ++i) {
      ++frames;
      within += errors[i][index_of(joint::pelvis)] <= 10.0 ? 1 : 0;
    }
    INFO("torso_leg ", torso_leg, ": pelvis within 10 px on ", within, " of ", frames, " frames");
    CHECK(within >= 0.9 * frames);
  }
}
