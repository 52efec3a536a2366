#pragma once
// What the chapter-7 range tracker (estimators/range_tracker.hpp) reports for a frame:
// the pose or "no pose", its energy and log posterior (eq. 7.1, 7.3, 7.10), the
// detections (sec. 7.3.3), the MCMC's cost and the time spent.

#include <articulate/body/upper_body.hpp>

#include <cstddef>
#include <limits>

namespace articulate {

enum class range_status {
  tracking,  ///< a pose was found: range_frame_result::pose is valid
  no_pose    ///< nothing to track (too few foreground pixels, no head candidate, or no
             ///< pose of finite posterior)
};

/// Why a tracked frame was also initialised afresh (range_frame_result::reinitialised());
/// when several apply, the first in this order.
enum class reinitialise_reason {
  none,           ///< it was not
  after_jump,     ///< within options.reinitialise_after_jump frames of a fresh start that
                  ///< won by more than options.reinitialise_jump_margin
  fit_worsened,   ///< energy per foreground pixel over options.reinitialise_energy_ratio
                  ///< times the last frame's
  prior_strained  ///< log prior (eq. 7.10) under options.reinitialise_log_prior
};

/// Wall-clock time of a frame, milliseconds, >= 0; the three add up to the frame's time
/// in track().
struct range_timing {
  double detect_ms = 0;  ///< foreground, depth edges, head, hand and forearm detection
  double mcmc_ms = 0;    ///< Metropolis-Hastings: rendering, scoring and the prior
  double other_ms = 0;   ///< the rest: conversion, downsampling, likelihood set-up
};

struct range_frame_result {
  /// tracking: `pose` holds the frame's pose; no_pose: `pose`, `energy` and
  /// `log_posterior` mean nothing, and the tracker keeps its previous pose.
  range_status status = range_status::no_pose;

  /// The best pose of the frame's chains (Fig. 7.2): the maximum of p(X | I), eq. 7.1.
  /// Metres, camera frame. Valid when status == tracking.
  upper_body_pose pose;

  /// -log p_obs(I | X) of `pose`, eq. 7.3's exponent: >= 0, lower is better. Summed over
  /// the sampled rows and multiplied by the frame's row step (likelihood_row_step, or
  /// initial_likelihood_row_step on an initialisation): an estimate of the sum over
  /// every pixel. Nats.
  double energy = 0;

  /// log p(X | I) of `pose` up to a constant: -energy + log p_prior (eq. 7.1, 7.10).
  /// Nats; -infinity when there is no pose.
  double log_posterior = -std::numeric_limits<double>::infinity();

  /// Candidates detected on the frame (sec. 7.3.3.1, 7.3.3.2). Counts.
  std::size_t head_candidates = 0, hand_candidates = 0, forearm_candidates = 0;

  /// Likelihood evaluations, summed over the frame's chains. Count.
  std::size_t evaluations = 0;

  /// Pixels the frame's proposals re-rendered and re-scored (their dirty regions), summed
  /// over the chains: dirty_pixels / evaluations is one iteration's cost. Count.
  std::size_t dirty_pixels = 0;

  /// Accepted proposals over iterations, of every chain of the frame. In [0, 1].
  double acceptance_rate = 0;

  /// D_max of the frame (eq. 7.5). Metres.
  double max_depth = 0;

  /// Why the frame was also initialised afresh; none: it was not. The fresh start's cost
  /// is then included in `timing`, `evaluations` and `dirty_pixels`, and `pose`,
  /// `energy` and `log_posterior` are those of the pose kept, under the tracked frame's
  /// likelihood.
  reinitialise_reason reason = reinitialise_reason::none;

  /// The fresh start's pose was kept: its log posterior beat the tracked pose's. False
  /// when reason == none.
  bool fresh_pose_kept = false;

  range_timing timing;

  /// The tracker's shape after this frame (range_tracker::shape()): the current estimate,
  /// including this frame's contribution when `calibrating`; options.shape when shape
  /// estimation is disabled. Metres.
  body_shape shape;

  /// This frame ran the shape moves and its shape estimate joined the running mean
  /// (a calibration or refinement frame, chapter 8).
  bool calibrating = false;

  /// The pose's joint positions (metres, camera frame).
  [[nodiscard]] joint_positions joints() const { return pose.joints(); }

  /// The frame was also initialised afresh (reason != none).
  [[nodiscard]] bool reinitialised() const noexcept { return reason != reinitialise_reason::none; }
};

}  // namespace articulate
