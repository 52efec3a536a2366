#pragma once
// The numbers of the chapter-7 range tracker (estimators/range_tracker.hpp): the
// likelihood weights it uses, the detectors', moves' and schedule's options, D_max, the
// lower-body cut and the checks for a lost subject. Validated when a tracker is made.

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
#include <string>
#include <string_view>

namespace articulate {

/// The likelihood weights the tracker uses: range_likelihood_options' per-pixel weights
/// (one silhouette pixel = one missed pixel = 1) times 1/10. The thesis gives no
/// lambdas. Neighbouring pixels' errors are strongly correlated (a limb a few pixels off
/// misses whole rows), so counting each pixel as an independent nat makes the
/// likelihood overrule the prior of eq. 7.10: a chain would stretch a forearm by 20 cm
/// to explain a few more hand pixels of a subject the cylinders do not fit exactly. At
/// 1/10, ten pixels weigh one nat; on the bundled sequences this raised the success rate
/// and lowered the image error (README, tracker section).
[[nodiscard]] inline range_likelihood_options range_tracker_likelihood_defaults() {
  range_likelihood_options o;
  o.lambda_silhouette *= 0.1;
  o.lambda_depth *= 0.1;
  o.lambda_missed *= 0.1;
  return o;
}

struct range_tracker_options {
  body_shape shape;  ///< the subject's model (model.txt, or an average adult)
  /// The default likelihood policy's options (a custom policy brings its own).
  range_likelihood_options likelihood = range_tracker_likelihood_defaults();
  pose_prior_options prior;
  head_detector_options heads;
  hand_detector_options hands;
  forearm_detector_options forearms;
  canny_options depth_edges = depth_features_options{}.canny;
  range_move_options moves;
  /// The default move set's probabilities (a custom move policy brings its own).
  range_move_probabilities move_probabilities;
  /// Scales every step of the sec. 7.3.5 schedule (1 = 600/600/600/200/200/... = 4200).
  double iteration_scale = 1.0;
  /// Further scale for a frame without a previous pose (the first frame, or after "no
  /// pose"): initialisation searches from a neutral pose under the head candidate, far
  /// from the answer, where tracking starts near it. Costs time on that frame only.
  double initial_iteration_scale = 3.0;
  /// Independent chains for a frame without a previous pose (the best wins; at least
  /// `chains`): a failed initialisation would otherwise be carried through the
  /// sequence until the detectors pull it back.
  std::size_t initial_chains = 4;
  /// Frames wider than this are tracked at 1/k resolution, k the smallest integer with
  /// width / k <= working_width: each k x k block becomes the median of its measured
  /// depths (no measurement if it has none). The chapter-7 model needs no more: a
  /// forearm at 2.5 m is still 5 pixels wide at 320x240, and a 640x480 Kinect frame
  /// costs a quarter. The pose is 3-D, so nothing else changes. 0: always full size.
  index_t working_width = 320;
  /// The likelihood (eq. 7.3) is summed over every k-th row of the working frame, k =
  /// likelihood_row_step (the rows image_view::sampled_rows keeps, rendered through
  /// pinhole_camera::sampled_rows), each sampled pixel weighing k pixels: the proposals
  /// render and score 1/k of the pixels. Neighbouring rows' errors are strongly correlated
  /// (the reason the default likelihood weighs a pixel at 1/10), so a sample loses little:
  /// 1, 2 and 3 score the same on the bundled and the real-motion evaluations (README),
  /// and 3 is the fastest of them. 1 = every pixel, as the thesis sums eq. 7.3. Frames
  /// with fewer than k rows use every row.
  index_t likelihood_row_step = 3;
  /// The same for a frame without a previous pose: initialisation searches far from the
  /// answer, where a sampled likelihood failed more often (README), and it is rare.
  index_t initial_likelihood_row_step = 1;
  /// Independent chains per frame (the best wins); run through the execution policy.
  std::size_t chains = 1;
  /// D_max per frame: this far (metres) behind the tracked body's farthest joint. The
  /// body's back is 0.1-0.2 m behind its joints; the rest is motion between frames. A
  /// wider margin lets a second person 0.6 m behind the subject into the foreground, where
  /// an arm reaches for them (README, the Kinect frames).
  double foreground_margin = 0.4;
  /// With no pose yet, D_max is first this far (plus half the torso's width) behind the
  /// initial_depth_quantile of the frame's depths (a subject in front, whose hands may be
  /// the nearest: a tighter guess can leave the head out), and then, once a body is
  /// placed under the best head, foreground_margin behind that body's farthest joint.
  double initial_foreground_margin = 0.6;
  /// The quantile of the frame's measured depths taken as the subject's front when there
  /// is no pose: the subject must cover at least this fraction of the frame. A slender
  /// subject at 2.5 m covers under a tenth of a 176x144 frame; with the 10th percentile
  /// the wall behind became foreground and the head was found on it (README, real motions).
  double initial_depth_quantile = 0.03;
  /// Fewer foreground pixels than this fraction of the image: "no pose".
  double min_foreground_fraction = 0.01;
  /// The model has no legs: measurements beyond the torso's end (the model's torso
  /// length plus this margin, metres, along the torso axis of the start pose) are
  /// removed before scoring, so the torso is not stretched over the hips and legs of a
  /// subject seen below the waist. Negative: keep everything (the thesis's framing).
  double lower_body_margin = 0.04;
  /// A tracked frame whose energy per foreground pixel exceeds this multiple of the last
  /// frame's is also initialised afresh, as a frame without a previous pose, and the pose
  /// the tracked frame's posterior prefers is kept (range_frame_result::reinitialised()):
  /// the tracker's own check for a lost subject. On the Kinect frames, seconds apart, the
  /// frames whose arms were lost rose 1.3-1.5 times, the well-tracked ones at most 1.25.
  /// Every measured pixel the model cannot cover (a wall, the floor) costs the same in
  /// every pose and dilutes the ratio: on the simulated videos, with their wall, it fires
  /// on 32 of 2758 frames (mostly as the subject leaves the view), where a difference
  /// of energies, free of that constant, fired on 401 (motion and noise). 0: never (the
  /// thesis's tracker, which relies on the snap moves alone).
  double reinitialise_energy_ratio = 1.3;
  /// A tracked frame whose pose has a log prior under this (nats) is also initialised
  /// afresh in the same way: a fit the prior alone rates e^-50 unlikely (a limb 30 cm off
  /// the model's length, or several 15 cm off; the shoulder line slid or tilted) has been
  /// dragged there by a start far from the answer. On the Kinect frames, seconds apart, tracked arms that landed in
  /// the wrong mode strained the prior to -60 to -190 nats, where correct fits stay above
  /// -45 but on arms raised high (about -85, where a fresh start costs time only); on the
  /// simulated videos, whose subjects' shapes are known, it never fires. -infinity: never.
  double reinitialise_log_prior = -50.0;
  /// A fresh start that beats the tracked pose by more than this (nats of the tracked
  /// frame's log posterior) shows that the frames jump beyond the tracking moves' reach
  /// (frames seconds apart, not a video): the next reinitialise_after_jump frames are then
  /// initialised afresh as well, whatever their fit, the better pose kept each time, and
  /// every such win renews the count. On the Kinect frames, 6-10 s apart, a fresh start
  /// tried on every frame won by more than 50 nats (52-459) on 3-7 of the 11 tracked
  /// frames of each of 12 seeds; on the simulated videos fresh starts won 2 of the 36
  /// times they were tried, by 4 and 14 nats (README). +infinity: never.
  double reinitialise_jump_margin = 50.0;
  /// Frames initialised afresh after a jump (reinitialise_jump_margin); 0: never.
  std::size_t reinitialise_after_jump = 10;
  /// Fraction of the body's last displacement added to the start pose (0 = start from
  /// the previous pose as the thesis does; see predicted_start()).
  double translation_prediction = 1.0;
  std::uint64_t seed = 1;

  void validate(std::string_view where = "articulate::range_tracker") const {
    shape.validate(where);
    likelihood.validate(where);
    prior.validate(where);
    // The detectors' options are named by their own members: say which detector.
    heads.validate(std::string(where) + " (heads)");
    hands.validate(std::string(where) + " (hands)");
    forearms.validate(std::string(where) + " (forearms)");
    moves.validate(where);
    require(std::isfinite(iteration_scale) && iteration_scale > 0 && iteration_scale <= 100, where,
            "iteration_scale", "must be in (0, 100]", iteration_scale);
    require(std::isfinite(initial_iteration_scale) && initial_iteration_scale >= 1 && initial_iteration_scale <= 100,
            where, "initial_iteration_scale", "must be in [1, 100]", initial_iteration_scale);
    require(chains >= 1 && chains <= 64, where, "chains", "must be in [1, 64]", chains);
    require(working_width == 0 || working_width >= 32, where, "working_width", "must be 0 or >= 32",
            working_width);
    require(likelihood_row_step >= 1 && likelihood_row_step <= 8, where, "likelihood_row_step", "must be in [1, 8]",
            likelihood_row_step);
    require(initial_likelihood_row_step >= 1 && initial_likelihood_row_step <= 8, where,
            "initial_likelihood_row_step", "must be in [1, 8]", initial_likelihood_row_step);
    require(initial_chains >= 1 && initial_chains <= 64, where, "initial_chains", "must be in [1, 64]",
            initial_chains);
    require(std::isfinite(foreground_margin) && foreground_margin > 0, where, "foreground_margin",
            "must be finite and > 0", foreground_margin);
    require(std::isfinite(initial_foreground_margin) && initial_foreground_margin > 0, where,
            "initial_foreground_margin", "must be finite and > 0", initial_foreground_margin);
    require(initial_depth_quantile >= 0 && initial_depth_quantile < 1, where, "initial_depth_quantile",
            "must be in [0, 1)", initial_depth_quantile);
    require(reinitialise_energy_ratio == 0 || (std::isfinite(reinitialise_energy_ratio) && reinitialise_energy_ratio >= 1),
            where, "reinitialise_energy_ratio", "must be 0 (never) or finite and >= 1", reinitialise_energy_ratio);
    require(reinitialise_jump_margin >= 0, where, "reinitialise_jump_margin", "must be >= 0 (nats)",
            reinitialise_jump_margin);
    require(reinitialise_log_prior <= 0, where, "reinitialise_log_prior", "must be <= 0 (-infinity: never)",
            reinitialise_log_prior);
    require(min_foreground_fraction >= 0 && min_foreground_fraction < 1, where, "min_foreground_fraction",
            "must be in [0, 1)", min_foreground_fraction);
    const auto& p = move_probabilities;
    for (const double v :
         {p.random_walk, p.snap_to_previous, p.snap_to_head, p.snap_to_forearm, p.snap_to_depth, p.swing_limb})
      require(std::isfinite(v) && v >= 0, where, "move_probabilities", "must be finite and >= 0", v);
    require(p.random_walk > 0, where, "move_probabilities.random_walk", "must be > 0 (it runs in every group)",
            p.random_walk);
  }
};

}  // namespace articulate
