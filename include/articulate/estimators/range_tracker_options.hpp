#pragma once
// The options of the chapter-7 range tracker (estimators/range_tracker.hpp).
//
// Each member states its meaning, unit, default, valid range, the reason for the
// default, and the thesis section or equation it belongs to. Members marked "not in the
// thesis" extend the tracker of chapter 7; each has a value that turns the extension
// off. validate() enforces the ranges and is called by the tracker's constructors, which
// throw articulate::invalid_argument naming the member.

#include <articulate/body/pose_prior.hpp>
#include <articulate/body/upper_body.hpp>
#include <articulate/core/coordinates.hpp>
#include <articulate/core/error.hpp>
#include <articulate/detect/depth_features.hpp>
#include <articulate/detect/forearm_detector.hpp>
#include <articulate/detect/hand_detector.hpp>
#include <articulate/detect/head_detector.hpp>
#include <articulate/estimators/range_moves.hpp>
#include <articulate/render/range_likelihood.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <string>
#include <string_view>

namespace articulate {

/// The tracker's default weights of eq. 7.3: range_likelihood_options' per-pixel weights
/// (lambda_silhouette = lambda_depth = lambda_missed = 1 per pixel) times 1/10, so that
/// ten pixels weigh one nat. Reason: the thesis gives no lambdas, and neighbouring
/// pixels' errors are strongly correlated (a limb a few pixels off misses whole rows);
/// counted as independent nats they overrule the prior of eq. 7.10, and a chain
/// stretches a limb far off the model's length to explain a few pixels more.
[[nodiscard]] inline range_likelihood_options range_tracker_likelihood_defaults() {
  range_likelihood_options o;
  o.lambda_silhouette *= 0.1;
  o.lambda_depth *= 0.1;
  o.lambda_missed *= 0.1;
  return o;
}

/// Per-subject shape estimation (chapter 8, sec. 8.2, eq. 8.1-8.2) inside the range
/// tracker: on a calibration frame the MCMC also samples the cylinder widths, the frame's
/// shape estimate M_t (those widths, and the limb lengths measured on the frame's pose)
/// joins a running per-field median, which becomes the tracker's shape (renderer widths, the
/// prior's lengths, the detectors' sizes, the lower-body cut). See
/// estimators/shape_estimation.hpp.
struct shape_estimation_options {
  /// Estimate the shape. Default true; false: the tracker keeps options.shape throughout,
  /// exactly the tracker of chapter 7.
  bool enabled = true;

  /// Tracked frames (from a previous pose) before calibration begins, after the start or
  /// set_shape / reset_shape. Frames; default 8; range [0, 100000]. Reason: an
  /// initialisation's pose is often off for several frames while the tracker recovers,
  /// and a calibration frame on such a pose bakes the error into the shape (a head grown
  /// over a shoulder, an arm stretched to a missed hand), which then keeps the pose wrong.
  index_t start_after = 8;

  /// Tracked frames after start_after that run the shape moves and feed the running median.
  /// Frames; default 15 (10 after the burn-in); range [0, 100000]; 0 = the shape is never
  /// estimated (options.shape kept, as with enabled = false).
  index_t calibration_frames = 15;

  /// The first burn_in_frames of the calibration frames are left out of the final
  /// estimate, the median of the calibration frames after them: their estimates still lean
  /// towards the starting shape, the chains having started from it. While calibrating, the
  /// shape is the median of every calibration frame so far. Frames; default 5; range
  /// [0, 100000]; at most calibration_frames - 1 are left out.
  index_t burn_in_frames = 5;

  /// After calibration, one tracked frame in refine_every also runs the shape moves (as a
  /// calibration frame: widened limb sigma and cut margin) and joins the median. Frames;
  /// default 0 (the shape is frozen after calibration: a person's shape does not change,
  /// and a refinement frame's widened prior puts that frame's pose at risk); range
  /// [0, 100000]. Every refinement frame's M_t is kept (eleven numbers) for the median,
  /// which costs time linear in their count on each refinement frame: for a tracker that
  /// runs for hours, choose refine_every accordingly.
  index_t refine_every = 0;

  /// Metropolis-Hastings iterations of the width block per calibration frame (after the
  /// pose schedule), scaled by range_tracker_options::iteration_scale. Count; default 120;
  /// range [1, 100000].
  index_t width_iterations = 120;

  /// Standard deviation of a width random-walk step, as a fraction of the width.
  /// Dimensionless; default 0.06; range (0, 1].
  double width_step = 0.06;

  /// sigma of the limb-length Gaussians (eq. 7.11) of the head, shoulder width, upper arms
  /// and forearms on a calibration frame, centred on the current estimate, so that the
  /// lengths can move off the starting shape's. The torso and shoulder-drop terms keep
  /// prior.length_sigma: the torso's end and the shoulder joints are not seen (the torso
  /// length follows the stature the other lengths imply, body/shape_prior.hpp). Metres;
  /// default 0.08; range (0, 1]. Outside calibration prior.length_sigma applies to all.
  double calibration_length_sigma = 0.08;

  /// A calibration (or refinement) frame widens the upper-arm and forearm length terms
  /// and measures the arm lengths only when every upper arm and forearm of the pose it
  /// starts from lies within this angle of the image plane (its direction at least 90
  /// degrees minus this from the view ray through its middle); otherwise the arms keep
  /// prior.length_sigma and the current lengths. Radians; default 45 degrees; range
  /// (0, pi/2], pi/2 = always. Reason: the image shows the length of a limb that points
  /// at the camera only through the depths of its ends, and the nearest depth of a hand
  /// pointing at the camera is its finger tips: under the widened prior such an arm
  /// stretches to them, the pose loses the arm and the stretched length joins the
  /// estimate.
  double max_limb_elevation = std::numbers::pi / 4;

  /// The correction of a calibration frame's measured forearm for the hand. The model's
  /// forearm ends at the hand point, the middle of the hand (sim::cylinder_shape puts it
  /// half a hand past the wrist), but the depth image shows the hand on beyond it, to the
  /// finger tips, and the widened length prior lets the fitted forearm follow it: the fit's
  /// end lies somewhere between the hand's middle and its finger tips. M_t's forearm length
  /// is the measured one divided by 1 + hand_overreach * h, h = 0.27 the half hand over
  /// the forearm cylinder (Drillis and Contini's hand 0.108 of stature, halved, over the
  /// forearm cylinder's 0.200, body/shape_prior.hpp). Dimensionless; default 0.5 (the end
  /// halfway between the hand's middle and the finger tips: the middle of the range it can
  /// take); range [0, 1]: 0 takes the measured length as it is, 1 assumes the end at the
  /// finger tips. The default is set for upper arms that run joint to joint
  /// (cylinder_renderer_options::shoulder_cap 0) and kept with the default cap, where the
  /// calibrated forearm comes out short of the subject's: the value is chosen for the
  /// tracking's success, not the forearm's length (docs/evaluation.md, the estimated shape
  /// against the truth).
  double hand_overreach = 0.5;

  /// On a calibration frame that measures the arm lengths (max_limb_elevation), an arm
  /// shows its upper-arm and forearm lengths apart only when its elbow is bent by at least
  /// this angle; a straighter arm shows its total length, split as the adult-proportions
  /// prior splits an arm (Drillis and Contini's upper arm 0.186 and forearm 0.200 of
  /// stature, body/shape_prior.hpp; measured_arm_lengths, estimators/shape_estimation.hpp).
  /// Radians; default 30 degrees, at which the elbow of an average adult's arm lies about
  /// 6 cm, twice the forearm's radius, off the shoulder-hand line, so that the bend shows
  /// in the image; range [0, pi]; 0 = every arm's lengths measured as fitted. Reason: the
  /// image of a straight arm is the same wherever its elbow lies along it, and a fitted
  /// elbow there stays where the starting shape put it, whose split may be any adult's.
  /// A starting shape measured for this subject (`shape` given by the caller) knows its
  /// split better than the prior: set 0 to keep it (track_depth --model does).
  double min_elbow_bend = std::numbers::pi / 6;

  /// The lower-body cut's margin (range_tracker_options::lower_body_margin) on a
  /// calibration frame, so that an arm reaching lower than the current estimate allows is
  /// still seen.
  /// Metres; default 0.10; range [0, 1]; ignored when the cut is disabled.
  double calibration_lower_body_margin = 0.10;

  /// Throws articulate::invalid_argument naming `where` and the member unless every member
  /// is in its valid range.
  void validate(std::string_view where = "articulate::shape_estimation_options") const {
    require(calibration_frames >= 0 && calibration_frames <= 100000, where,
            "shape_estimation.calibration_frames", "must be in [0, 100000]", calibration_frames);
    require(start_after >= 0 && start_after <= 100000, where, "shape_estimation.start_after",
            "must be in [0, 100000]", start_after);
    require(burn_in_frames >= 0 && burn_in_frames <= 100000, where,
            "shape_estimation.burn_in_frames", "must be in [0, 100000]", burn_in_frames);
    require(refine_every >= 0 && refine_every <= 100000, where, "shape_estimation.refine_every",
            "must be in [0, 100000]", refine_every);
    require(width_iterations >= 1 && width_iterations <= 100000, where,
            "shape_estimation.width_iterations", "must be in [1, 100000]", width_iterations);
    require(std::isfinite(width_step) && width_step > 0 && width_step <= 1, where,
            "shape_estimation.width_step", "must be in (0, 1]", width_step);
    require(std::isfinite(calibration_length_sigma) && calibration_length_sigma > 0 &&
                calibration_length_sigma <= 1,
            where, "shape_estimation.calibration_length_sigma", "must be in (0, 1]",
            calibration_length_sigma);
    require(std::isfinite(max_limb_elevation) && max_limb_elevation > 0 &&
                max_limb_elevation <= std::numbers::pi / 2,
            where, "shape_estimation.max_limb_elevation", "must be in (0, pi/2]",
            max_limb_elevation);
    require(std::isfinite(hand_overreach) && hand_overreach >= 0 && hand_overreach <= 1, where,
            "shape_estimation.hand_overreach", "must be in [0, 1]", hand_overreach);
    require(
        std::isfinite(min_elbow_bend) && min_elbow_bend >= 0 && min_elbow_bend <= std::numbers::pi,
        where, "shape_estimation.min_elbow_bend", "must be in [0, pi]", min_elbow_bend);
    require(std::isfinite(calibration_lower_body_margin) && calibration_lower_body_margin >= 0 &&
                calibration_lower_body_margin <= 1,
            where, "shape_estimation.calibration_lower_body_margin", "must be in [0, 1]",
            calibration_lower_body_margin);
  }
};

struct range_tracker_options {
  /// The subject's model: cylinder widths and limb lengths (sec. 7.2). With shape
  /// estimation (shape_estimation.enabled) the STARTING shape, which calibration replaces
  /// by the estimate (range_tracker::shape()); without, the shape used throughout.
  /// Default: an average adult. Checked by body_shape::validate().
  body_shape shape;

  /// Per-subject shape estimation (chapter 8); see shape_estimation_options. Default on.
  shape_estimation_options shape_estimation;

  /// The weights and thresholds of eq. 7.3-7.9 (lambda_1..3, d_thresh). Default:
  /// range_tracker_likelihood_defaults(). Read by the default likelihood policy, and by
  /// a custom one built from the options (range_tracker_policies.hpp); max_depth is
  /// replaced by each frame's D_max.
  range_likelihood_options likelihood = range_tracker_likelihood_defaults();

  /// The limb-length Gaussians and impossible-pose tests of eq. 7.10-7.11, read by the
  /// default prior policy. Checked by pose_prior_options::validate().
  pose_prior_options prior;

  /// The head detector (sec. 7.3.3.1, eq. 7.12). Its head width and height are replaced
  /// by shape's.
  head_detector_options heads;

  /// The hand detector of the forearm candidates (sec. 7.3.3.2).
  hand_detector_options hands;

  /// The forearm detector (sec. 7.3.3.2, eq. 7.13). Its forearm length and width are
  /// replaced by shape's.
  forearm_detector_options forearms;

  /// The depth-edge detector whose distance transform the head detector scores
  /// (sec. 7.3.3.1). Default: depth_features_options' Canny thresholds.
  canny_options depth_edges = depth_features_options{}.canny;

  /// The moves' step sizes (sec. 7.3.4); see range_move_options.
  range_move_options moves;

  /// The moves' relative probabilities (sec. 7.3.4), read by the default move policy.
  /// Each finite and >= 0, random_walk > 0.
  range_move_probabilities move_probabilities;

  /// Multiplies every step of the schedule of sec. 7.3.5 (600 + 3600 = 4200 iterations
  /// at 1). Dimensionless; default 1; range (0, 100]. Less is faster and less accurate.
  double iteration_scale = 1.0;

  /// Further multiplies the schedule on a frame without a previous pose (the first, or
  /// after "no pose"). Dimensionless; default 3; range [1, 100]. Reason: initialisation
  /// starts from a neutral pose under the head candidate, far from the answer, where
  /// tracking starts near it; the cost falls on those frames only. Not in the thesis.
  double initial_iteration_scale = 3.0;

  /// A step of a frame's schedule (either schedule, every pose chain) ends once this many
  /// consecutive iterations have not improved the best pose the chain has seen so far, in
  /// any step (mh_options::patience): a chain that has settled spends the rest of the step
  /// proposing poses no better than the one it keeps. Not scaled by iteration_scale or
  /// initial_iteration_scale, so it cuts the initialisation's longer steps the most.
  /// Iterations; default 0 = every step runs in full (the schedule of sec. 7.3.5); range
  /// [0, 100000]. Faster when set, with results that differ from the full schedule's
  /// (docs/performance.md). Not in the thesis.
  index_t step_patience = 0;

  /// Independent chains on a frame without a previous pose, the best kept; the chains
  /// beyond the first start with the arms swung to different angles. Count; default 4;
  /// range [1, 64], at least `chains` are run. Reason: a failed initialisation is carried
  /// through the following frames. Not in the thesis.
  std::size_t initial_chains = 4;

  /// Frames wider than this are tracked at 1/k resolution, k the smallest integer with
  /// width / k <= working_width, each k x k block becoming the lower median of its
  /// measured depths (no measurement if it has none). Pixels; default 320; 0 = always
  /// full size, else >= 32. Reason: at 320x240 a forearm at 2.5 m is still about 5
  /// pixels wide, and a 640x480 frame costs a quarter. The pose is 3-D and unaffected.
  /// Not in the thesis.
  index_t working_width = 320;

  /// The likelihood of a tracked frame is summed over every k-th row of the working
  /// frame, k = likelihood_row_step (image_view::sampled_rows, rendered through
  /// pinhole_camera::sampled_rows), each sampled pixel weighing k pixels. Rows; default
  /// 3; range [1, 8]; 1 = every pixel, as eq. 7.3 sums. Frames with fewer than k rows use
  /// every row. Reason: neighbouring rows' errors are strongly correlated, so a sample
  /// loses little accuracy, and the proposals render and score 1/k of the pixels.
  index_t likelihood_row_step = 3;

  /// likelihood_row_step for a frame without a previous pose. Rows; default 1; range
  /// [1, 8]. Reason: initialisation searches far from the answer, where a sampled
  /// likelihood misleads the search more, and it is rare.
  index_t initial_likelihood_row_step = 1;

  /// Independent chains per tracked frame, the best kept; run through the execution
  /// policy passed to track(). Count; default 1 (the thesis's single chain); range
  /// [1, 64].
  std::size_t chains = 1;

  /// D_max of eq. 7.5 on a tracked frame: this far behind the previous pose's farthest
  /// joint. Metres; default 0.4; range (0, inf). Reason: the body's back is 0.1-0.2 m
  /// behind its joints, the rest allows for motion between frames; a wider margin lets
  /// people or furniture behind the subject into the foreground. The thesis uses a fixed
  /// D_max (sec. 7.3.1).
  double foreground_margin = 0.4;

  /// D_max on a frame without a previous pose, first: this far plus half the torso's
  /// width behind the initial_depth_quantile of the frame's depths. Once a body is
  /// placed under the best head candidate, D_max is foreground_margin behind that body's
  /// farthest joint. Metres; default 0.6; range (0, inf). Reason: the subject's hands
  /// may be its nearest points; a tighter first guess can leave the head out.
  double initial_foreground_margin = 0.6;

  /// The quantile of the frame's measured depths taken as the subject's front when there
  /// is no pose. Fraction; default 0.03; range [0, 1). Reason: the subject must cover at
  /// least this fraction of the frame; a slender subject at 2.5 m covers under a tenth
  /// of a 176x144 frame, and a higher quantile can fall on the wall behind it.
  double initial_depth_quantile = 0.03;

  /// A frame with fewer foreground pixels than this fraction of the working frame's
  /// pixels is "no pose" (range_status::no_pose); the previous pose is kept. Fraction;
  /// default 0.01; range [0, 1).
  double min_foreground_fraction = 0.01;

  /// The lower-body cut (lower_body_cut.hpp): measurements beyond the torso's end (the
  /// model's torso length plus this margin, along the start pose's torso axis) are
  /// removed before scoring. Metres; default 0.04; < 0 disables the cut (the thesis's
  /// framing, the subject seen to the waist). Reason: the model has no legs; without the
  /// cut the torso is stretched over the hips and legs of a subject seen below the waist.
  double lower_body_margin = 0.04;

  /// A tracked frame whose energy per foreground pixel exceeds this multiple of the last
  /// frame's is also initialised afresh, and the pose the tracked frame's posterior
  /// prefers is kept (reinitialise_reason::fit_worsened). Dimensionless; default 1.3;
  /// 0 = never (the thesis recovers through the snap moves alone), else finite and >= 1.
  /// Reason: a ratio, unlike a difference of energies, is diluted by the measured pixels
  /// no pose can cover (a wall, the floor), which cost the same in every pose: motion and
  /// noise stay under it, a lost subject's fit does not. Not in the thesis.
  double reinitialise_energy_ratio = 1.3;

  /// A tracked frame whose pose has a log prior (eq. 7.10) under this is also
  /// initialised afresh in the same way (reinitialise_reason::prior_strained). Nats;
  /// default -50; range [-inf, 0]; -inf = never. Reason: a pose the prior alone rates
  /// e^-50 unlikely (a limb 30 cm off the model's length, or several 15 cm off; the
  /// shoulder line slid or tilted) has been dragged there from a start far from the
  /// answer. Not in the thesis.
  double reinitialise_log_prior = -50.0;

  /// A fresh start that beats the tracked pose by more than this (the tracked frame's
  /// log posterior, eq. 7.1) shows that the frames jump beyond the tracking moves' reach
  /// (frames seconds apart rather than a video): the next reinitialise_after_jump frames
  /// are then initialised afresh as well, whatever their fit, the better pose kept each
  /// time, and every such win renews the count (reinitialise_reason::after_jump). Nats;
  /// default 50; range [0, inf]; +inf = never. Reason: on a video a fresh start rarely
  /// wins, and then by a few nats. Not in the thesis.
  double reinitialise_jump_margin = 50.0;

  /// Frames initialised afresh after a jump (reinitialise_jump_margin). Count; default
  /// 10; 0 = never. Not in the thesis.
  std::size_t reinitialise_after_jump = 10;

  /// Fraction of the body's last displacement (the lower neck's, between the last two
  /// tracked frames) added to the start pose; the arms are not extrapolated.
  /// Dimensionless; default 1 (constant velocity); 0 = start from the previous pose, as
  /// the thesis does. Reason: keeps a walking subject within the moves' reach. Not in
  /// the thesis.
  double translation_prediction = 1.0;

  /// Seed of every random stream (make_stream(seed, ...)): the same seed, options and
  /// frames give the same poses. Default 1; any value.
  std::uint64_t seed = 1;

  /// Throws articulate::invalid_argument, naming `where` and the member, unless every
  /// member is in its valid range.
  void validate(std::string_view where = "articulate::range_tracker") const {
    shape.validate(where);
    shape_estimation.validate(where);
    likelihood.validate(where);
    prior.validate(where);
    // The detectors' options are named by their own members: say which detector.
    heads.validate(std::string(where) + " (heads)");
    hands.validate(std::string(where) + " (hands)");
    forearms.validate(std::string(where) + " (forearms)");
    moves.validate(where);
    require(std::isfinite(iteration_scale) && iteration_scale > 0 && iteration_scale <= 100, where,
            "iteration_scale", "must be in (0, 100]", iteration_scale);
    require(std::isfinite(initial_iteration_scale) && initial_iteration_scale >= 1 &&
                initial_iteration_scale <= 100,
            where, "initial_iteration_scale", "must be in [1, 100]", initial_iteration_scale);
    require(step_patience >= 0 && step_patience <= 100000, where, "step_patience",
            "must be in [0, 100000]", step_patience);
    require(chains >= 1 && chains <= 64, where, "chains", "must be in [1, 64]", chains);
    require(working_width == 0 || working_width >= 32, where, "working_width", "must be 0 or >= 32",
            working_width);
    require(likelihood_row_step >= 1 && likelihood_row_step <= 8, where, "likelihood_row_step",
            "must be in [1, 8]", likelihood_row_step);
    require(initial_likelihood_row_step >= 1 && initial_likelihood_row_step <= 8, where,
            "initial_likelihood_row_step", "must be in [1, 8]", initial_likelihood_row_step);
    require(initial_chains >= 1 && initial_chains <= 64, where, "initial_chains",
            "must be in [1, 64]", initial_chains);
    require(std::isfinite(foreground_margin) && foreground_margin > 0, where, "foreground_margin",
            "must be finite and > 0", foreground_margin);
    require(std::isfinite(initial_foreground_margin) && initial_foreground_margin > 0, where,
            "initial_foreground_margin", "must be finite and > 0", initial_foreground_margin);
    require(initial_depth_quantile >= 0 && initial_depth_quantile < 1, where,
            "initial_depth_quantile", "must be in [0, 1)", initial_depth_quantile);
    require(reinitialise_energy_ratio == 0 ||
                (std::isfinite(reinitialise_energy_ratio) && reinitialise_energy_ratio >= 1),
            where, "reinitialise_energy_ratio", "must be 0 (never) or finite and >= 1",
            reinitialise_energy_ratio);
    require(reinitialise_jump_margin >= 0, where, "reinitialise_jump_margin", "must be >= 0 (nats)",
            reinitialise_jump_margin);
    require(reinitialise_log_prior <= 0, where, "reinitialise_log_prior",
            "must be <= 0 (-infinity: never)", reinitialise_log_prior);
    require(min_foreground_fraction >= 0 && min_foreground_fraction < 1, where,
            "min_foreground_fraction", "must be in [0, 1)", min_foreground_fraction);
    const auto& p = move_probabilities;
    for (const double v : {p.random_walk, p.snap_to_previous, p.snap_to_head, p.snap_to_forearm,
                           p.snap_to_depth, p.swing_limb})
      require(std::isfinite(v) && v >= 0, where, "move_probabilities", "must be finite and >= 0",
              v);
    require(p.random_walk > 0, where, "move_probabilities.random_walk",
            "must be > 0 (it runs in every group)", p.random_walk);
  }
};

}  // namespace articulate
