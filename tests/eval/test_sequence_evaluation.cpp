// evaluate_sequence: hand-made sequences with known errors, no-pose, partial and
// missing frames (all failures, never skipped), 3-D errors and within-10cm through a camera.
#include <articulate/core/random.hpp>
#include <articulate/eval/sequence_evaluation.hpp>

#include "eval_fixtures.hpp"
#include "test_support.hpp"

using namespace eval_test;

namespace {

// Truth frames 0..5. Estimate:
//  0: exact                              success, image 0
//  1: every joint (3, 4) px off          success, image 5 px each
//  2: hand_r 20 px off, others exact     failure (20 >= 15)
//  3: no pose (all NaN)                  failure, no_pose
//  4: absent                             failure, missing
//  5: partial (head NaN), rest exact     failure, partial
//  9: not in the truth                   ignored, counted
struct fixture {
  pose_sequence truth, estimate;
  fixture() {
    for (int f = 0; f < 6; ++f) truth[f] = truth_pose(static_cast<double>(f));
    estimate[0] = truth[0];
    estimate[1] = moved(truth[1], 3, 4);
    estimate[2] = truth[2];
    estimate[2][index_of(joint::hand_r)].u += 20;
    estimate[3] = frame_joints{};
    estimate[5] = truth[5];
    estimate[5][index_of(joint::top_head)] = joint_observation{};
    estimate[9] = truth[0];
  }
};

}  // namespace

TEST_CASE("evaluate_sequence: failures of every kind are counted, never skipped") {
  const fixture fx;
  const evaluation_result r = evaluate_sequence(fx.truth, fx.estimate);
  REQUIRE(r.frames.size() == 6);
  CHECK(r.threshold_px == doctest::Approx(15.0));
  CHECK_FALSE(r.has_world);
  CHECK(r.unmatched_estimate_frames == 1);
  const auto& s = r.summary;
  CHECK(s.frames() == 6);
  CHECK(s.success.hits == 2);
  CHECK(*s.success.rate() == doctest::Approx(2.0 / 6.0));
  CHECK(s.failed_frames() == 4);
  CHECK(s.complete_frames == 3);
  CHECK(s.partial_frames == 1);
  CHECK(s.no_pose_frames == 1);
  CHECK(s.missing_frames == 1);

  CHECK(r.frames[0].status == frame_status::complete);
  CHECK(r.frames[0].success);
  CHECK(r.frames[1].max_image_px == doctest::Approx(5.0));
  CHECK(r.frames[1].mean_image_px == doctest::Approx(5.0));
  CHECK(r.frames[2].max_image_px == doctest::Approx(20.0));
  CHECK(r.frames[2].mean_image_px == doctest::Approx(20.0 / 9.0));
  CHECK_FALSE(r.frames[2].success);
  CHECK(r.frames[3].status == frame_status::no_pose);
  CHECK(std::isnan(r.frames[3].mean_image_px));
  CHECK(r.frames[4].status == frame_status::missing);
  CHECK(r.frames[4].frame == 4);
  CHECK_FALSE(r.frames[4].success);
  CHECK(r.frames[5].status == frame_status::partial);
  CHECK(r.frames[5].max_image_px == std::numeric_limits<double>::infinity());
  CHECK(r.frames[5].mean_image_px == doctest::Approx(0.0));
  CHECK(name_of(frame_status::partial) == "partial");
}

TEST_CASE("evaluate_sequence: per-joint and pooled means, over all and successful frames") {
  const fixture fx;
  const auto& s = evaluate_sequence(fx.truth, fx.estimate).summary;
  // hand_r estimated in frames 0, 1, 2, 5 with errors 0, 5, 20, 0.
  const auto& hand = s.joints[index_of(joint::hand_r)];
  CHECK(hand.image_px.count == 4);
  CHECK(*hand.image_px.mean() == doctest::Approx(25.0 / 4.0));
  CHECK(hand.estimated.hits == 4);
  CHECK(hand.estimated.trials == 6);
  // Successful frames are 0 and 1 only: errors 0 and 5.
  CHECK(hand.image_px_successful.count == 2);
  CHECK(*hand.image_px_successful.mean() == doctest::Approx(2.5));
  // top_head missing also in frame 5: estimated in 0, 1, 2 -> 0, 5, 0.
  const auto& head = s.joints[index_of(joint::top_head)];
  CHECK(head.image_px.count == 3);
  CHECK(*head.image_px.mean() == doctest::Approx(5.0 / 3.0));
  // Depth: the estimates keep the truth's depth, so depth errors are 0.
  CHECK(*hand.depth_m.mean() == doctest::Approx(0.0));
  // Pooled: 9 joints x 3 complete frames + 8 joints in the partial frame = 35 samples,
  // sum = 9*5 (frame 1) + 20 (frame 2).
  CHECK(s.overall.image_px.count == 35);
  CHECK(*s.overall.image_px.mean() == doctest::Approx(65.0 / 35.0));
  CHECK(*s.overall.image_px_successful.mean() == doctest::Approx(45.0 / 18.0));
  // No camera: no 3-D errors, no within-10cm trials.
  CHECK(s.overall.world_m.count == 0);
  CHECK_FALSE(s.overall.within.rate().has_value());
}

TEST_CASE("evaluate_sequence with a camera: 3-D error and the within-10cm fraction") {
  // fx = fy = 100, principal point (0, 0). Truth joint j at (u, v, z); the estimate
  // moves joints 0..4 by du = 100 * d / z (d = 0.05 m sideways: within 10 cm) and
  // joints 5..8 by 0.15 m sideways (not within).
  const pinhole_camera camera{100, 100, 0, 0, 176, 144};
  pose_sequence truth, estimate;
  truth[0] = truth_pose();
  estimate[0] = truth[0];
  for (std::size_t j = 0; j < joint_count; ++j) {
    const double d = j < 5 ? 0.05 : 0.15;
    estimate[0][j].u += 100.0 * d / truth[0][j].z;
  }
  truth[1] = truth_pose();  // frame 1: no pose -> 9 joints not within
  estimate[1] = frame_joints{};
  const evaluation_result r = evaluate_sequence(truth, estimate, camera);
  CHECK(r.has_world);
  CHECK(r.threshold_px == doctest::Approx(15.0));
  const auto& s = r.summary;
  CHECK(r.frames[0].world_m[0] == doctest::Approx(0.05));
  CHECK(r.frames[0].world_m[8] == doctest::Approx(0.15));
  CHECK(std::isnan(r.frames[1].world_m[0]));
  CHECK(s.overall.within.hits == 5);
  CHECK(s.overall.within.trials == 18);
  CHECK(*s.overall.within.rate() == doctest::Approx(5.0 / 18.0));
  CHECK(*s.joints[0].within.rate() == doctest::Approx(0.5));
  CHECK(*s.joints[8].within.rate() == doctest::Approx(0.0));
  CHECK(*s.overall.world_m.mean() == doctest::Approx((5 * 0.05 + 4 * 0.15) / 9));
}

TEST_CASE("evaluate_sequence: the threshold follows the camera width or image_width") {
  pose_sequence truth, estimate;
  truth[0] = truth_pose();
  estimate[0] = truth[0];
  estimate[0][3].u += 20;  // 20 px: fails at 176 wide, succeeds at 640 wide
  CHECK(evaluate_sequence(truth, estimate).summary.success.hits == 0);
  evaluation_options wide;
  wide.image_width = 640;
  const auto r = evaluate_sequence(truth, estimate, wide);
  CHECK(r.threshold_px == doctest::Approx(54.5454545));
  CHECK(r.summary.success.hits == 1);
  const pinhole_camera kinect{525, 525, 319.5, 239.5, 640, 480};
  CHECK(evaluate_sequence(truth, estimate, kinect).summary.success.hits == 1);
}

TEST_CASE("evaluate_sequence: a subject out of view is found by reporting no pose") {
  // Truth 0-3 wholly right of a 176-wide image, 4 half out, 5 in view.
  pose_sequence truth, estimate;
  for (int f = 0; f < 4; ++f) truth[f] = moved(truth_pose(), 200, 0);
  truth[4] = moved(truth_pose(), 120, 0);  // joints at u = 140..220: some inside
  truth[5] = truth_pose();
  estimate[0] = frame_joints{};  // no pose: right
  estimate[1] = truth[1];        // the true pose outside the image: wrong
  estimate[3] = truth[3];        // 2 missing: wrong; 3 partial: wrong
  estimate[3][index_of(joint::hand_l)] = joint_observation{};
  estimate[4] = frame_joints{};  // no pose of a subject half in view: wrong
  estimate[5] = truth[5];
  const evaluation_result r = evaluate_sequence(truth, estimate);
  REQUIRE(r.frames.size() == 6);
  for (int f = 0; f < 4; ++f) CHECK(r.frames[static_cast<std::size_t>(f)].out_of_view);
  CHECK_FALSE(r.frames[4].out_of_view);
  CHECK_FALSE(r.frames[5].out_of_view);
  CHECK(r.summary.out_of_view_frames == 4);
  CHECK(r.frames[0].success);
  CHECK(r.frames[0].status == frame_status::no_pose);
  CHECK(r.frames[1].max_image_px == 0.0);  // exact, and still a failure
  CHECK_FALSE(r.frames[1].success);
  CHECK_FALSE(r.frames[2].success);
  CHECK_FALSE(r.frames[3].success);
  CHECK_FALSE(r.frames[4].success);
  CHECK(r.frames[5].success);
  CHECK(r.summary.success.hits == 2);
  // Below a 144-high image (v = 230..270) is out of view at the default height, in view
  // at 480 high, and a camera's own height decides when one is given.
  pose_sequence low;
  low[0] = moved(truth_pose(), 0, 200);
  const pose_sequence none{{0, frame_joints{}}};
  CHECK(evaluate_sequence(low, none).summary.success.hits == 1);
  evaluation_options tall;
  tall.image_height = 480;
  CHECK(evaluate_sequence(low, none, tall).summary.success.hits == 0);
  CHECK(evaluate_sequence(low, none, pinhole_camera{100, 100, 88, 72, 176, 144})
            .summary.success.hits == 1);
  CHECK(evaluate_sequence(low, none, pinhole_camera{100, 100, 88, 240, 176, 480})
            .summary.success.hits == 0);
  tall.image_height = 0;
  CHECK_THROWS_NAMING(evaluate_sequence(low, none, tall), "image_height");
}

TEST_CASE("evaluate_sequence: an empty estimate fails every frame") {
  const fixture fx;
  const auto r = evaluate_sequence(fx.truth, pose_sequence{});
  CHECK(r.summary.success.hits == 0);
  CHECK(r.summary.missing_frames == 6);
  CHECK(r.summary.overall.image_px.count == 0);
  CHECK_FALSE(r.summary.overall.image_px.mean().has_value());
  CHECK(*r.summary.success.rate() == 0.0);
}

TEST_CASE("evaluate_sequence: bad input names the parameter") {
  const fixture fx;
  CHECK_THROWS_NAMING(evaluate_sequence(pose_sequence{}, fx.estimate), "truth");
  pose_sequence bad = fx.truth;
  bad[2][index_of(joint::elbow_r)].v = qnan;
  CHECK_THROWS_NAMING(evaluate_sequence(bad, fx.estimate), "truth");
  evaluation_options o;
  o.image_width = 0;
  CHECK_THROWS_NAMING(evaluate_sequence(fx.truth, fx.estimate, o), "image_width");
  o = {};
  o.success.threshold_px = -1;
  CHECK_THROWS_NAMING(evaluate_sequence(fx.truth, fx.estimate, o), "threshold_px");
  pinhole_camera camera{100, 100, 0, 0, 176, 144};
  camera.fx = 0;
  CHECK_THROWS_NAMING(evaluate_sequence(fx.truth, fx.estimate, camera), "fx");
  camera = {100, 100, 0, 0, 0, 144};
  CHECK_THROWS_NAMING(evaluate_sequence(fx.truth, fx.estimate, camera), "width");
}

TEST_CASE("summaries pool by frames: merging two halves equals evaluating the whole") {
  const fixture fx;
  pose_sequence first, second;
  for (const auto& [f, p] : fx.truth) (f < 3 ? first : second)[f] = p;
  evaluation_summary merged = evaluate_sequence(first, fx.estimate).summary;
  merged += evaluate_sequence(second, fx.estimate).summary;
  const auto whole = evaluate_sequence(fx.truth, fx.estimate).summary;
  CHECK(merged.success.hits == whole.success.hits);
  CHECK(merged.frames() == whole.frames());
  CHECK(merged.missing_frames == whole.missing_frames);
  CHECK(merged.overall.image_px.count == whole.overall.image_px.count);
  CHECK(*merged.overall.image_px.mean() == doctest::Approx(*whole.overall.image_px.mean()));
  CHECK(*merged.joints[8].image_px.stddev() == doctest::Approx(*whole.joints[8].image_px.stddev()));
}

TEST_CASE("evaluate_sequence: Gaussian image noise gives the Rayleigh success rate and mean") {
  // Each joint's image error is Rayleigh(sigma) for isotropic Gaussian noise: the mean
  // is sigma sqrt(pi / 2), and P(error >= t) = exp(-t^2 / (2 sigma^2)). With 9
  // independent joints a complete frame succeeds with (1 - exp(-t^2/2s^2))^9; 10% of
  // frames have no pose (failures). sigma = 6, t = 15: P(success) = 0.9 * 0.667 = 0.600.
  random_engine g(20261214);
  const double sigma = 6.0;
  pose_sequence truth, estimate;
  const int frames = 4000;
  for (int f = 0; f < frames; ++f) {
    truth[f] = truth_pose();
    if (uniform01(g) < 0.1) {
      estimate[f] = frame_joints{};
      continue;
    }
    estimate[f] = truth[f];
    for (auto& j : estimate[f]) {
      j.u += normal(g, 0, sigma);
      j.v += normal(g, 0, sigma);
    }
  }
  const auto r = evaluate_sequence(truth, estimate);
  const double p_joint = 1 - std::exp(-15.0 * 15.0 / (2 * sigma * sigma));
  const double expected = 0.9 * std::pow(p_joint, 9);
  const double rate = *r.summary.success.rate();
  // Binomial standard error sqrt(p(1-p)/n) ~ 0.0075; allow 5 of them.
  CHECK(std::abs(rate - expected) < 0.04);
  CHECK(*r.summary.overall.image_px.mean() ==
        doctest::Approx(sigma * std::sqrt(std::acos(-1.0) / 2)).epsilon(0.02));
  CHECK(r.summary.no_pose_frames > 300);
  CHECK(r.summary.no_pose_frames < 500);
  // Successful frames are selected for small errors: their mean is smaller.
  CHECK(*r.summary.overall.image_px_successful.mean() < *r.summary.overall.image_px.mean());
}

TEST_CASE(
    "evaluate_sequence: a truth joint without depth (2-D annotation) has no depth or 3-D error") {
  const pinhole_camera camera{100, 100, 0, 0, 176, 144};
  pose_sequence truth, estimate;
  truth[0] = truth_pose();
  truth[0][index_of(joint::pelvis)].z = qnan;
  estimate[0] = moved(truth_pose(), 0, 0, 0.05);
  estimate[0][index_of(joint::hand_l)].z = qnan;  // a 2-D estimate of one joint
  const auto r = evaluate_sequence(truth, estimate, camera);
  CHECK(r.summary.success.hits == 1);  // success is image-only
  CHECK(std::isnan(r.frames[0].depth_m[index_of(joint::pelvis)]));
  CHECK(std::isnan(r.frames[0].world_m[index_of(joint::pelvis)]));
  CHECK(std::isnan(r.frames[0].depth_m[index_of(joint::hand_l)]));
  CHECK(r.summary.overall.depth_m.count == 7);
  CHECK(*r.summary.overall.depth_m.mean() == doctest::Approx(0.05));
  // within: 8 trials (the pelvis has no truth depth); hand_l without depth is not within.
  CHECK(r.summary.overall.within.trials == 8);
  CHECK(r.summary.overall.within.hits == 7);
}
