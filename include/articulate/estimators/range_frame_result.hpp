#pragma once
// What the chapter-7 range tracker (estimators/range_tracker.hpp) reports for a frame:
// the pose or "no pose", its energy and posterior, the detections, the MCMC's cost and
// the time split.

#include <articulate/body/upper_body.hpp>

#include <cstddef>
#include <limits>

namespace articulate {

enum class range_status {
  tracking,  ///< a pose was found
  no_pose    ///< nothing to track in this frame (blank, no foreground, no head candidate)
};

/// Why a tracked frame was also initialised afresh (range_frame_result::reinitialised());
/// the first that applies, in this order.
enum class reinitialise_reason {
  none,
  after_jump,      ///< within options.reinitialise_after_jump frames of a fresh start's win by a margin
  fit_worsened,    ///< energy per pixel past options.reinitialise_energy_ratio times the last frame's
  prior_strained   ///< log prior under options.reinitialise_log_prior
};

struct range_timing {
  double detect_ms = 0;  ///< features, head, hand and forearm detection
  double mcmc_ms = 0;    ///< Metropolis-Hastings (render + score + prior)
  double other_ms = 0;   ///< frame conversion, likelihood set-up
};

struct range_frame_result {
  range_status status = range_status::no_pose;
  upper_body_pose pose;        ///< valid when status == tracking
  /// eq. 7.3's exponent of the pose (lower is better): over the sampled rows, times the
  /// frame's row step (likelihood_row_step, or initial_likelihood_row_step on an
  /// initialisation), an estimate of the sum over every pixel
  double energy = 0;
  double log_posterior = -std::numeric_limits<double>::infinity();
  std::size_t head_candidates = 0, hand_candidates = 0, forearm_candidates = 0;
  std::size_t evaluations = 0;
  /// Pixels the frame's proposals re-rendered and re-scored (their dirty regions), summed:
  /// dirty_pixels / evaluations is what one MCMC iteration costs in pixels.
  std::size_t dirty_pixels = 0;
  double acceptance_rate = 0;
  double max_depth = 0;        ///< D_max used for the frame
  /// Why the frame was also initialised afresh (none: it was not). Its cost is then in
  /// timing and evaluations, and `pose`, `energy` and `log_posterior` are those of the
  /// pose kept, under the tracked frame's likelihood.
  reinitialise_reason reason = reinitialise_reason::none;
  /// The fresh start's pose was kept: its log posterior beat the tracked pose's.
  bool fresh_pose_kept = false;
  range_timing timing;
  [[nodiscard]] joint_positions joints() const { return pose.joints(); }
  /// The frame was also initialised afresh: the fit had worsened past
  /// options.reinitialise_energy_ratio, its log prior fallen under
  /// options.reinitialise_log_prior, or a recent frame's fresh start had won by more than
  /// options.reinitialise_jump_margin (`reason` says which).
  [[nodiscard]] bool reinitialised() const noexcept { return reason != reinitialise_reason::none; }
};

}  // namespace articulate
