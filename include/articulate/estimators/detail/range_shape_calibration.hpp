#pragma once
// The range tracker's shape estimation (chapter 8, sec. 8.2) on its tracked frames: the
// schedule of calibration and refinement frames, and one calibration frame's estimate M_t
// joining the running per-field median (eq. 8.2 with Laplace errors,
// shape_running_median). range_tracker.hpp describes the behaviour; the
// building blocks are those of estimators/shape_estimation.hpp.

#include <articulate/body/shape_prior.hpp>
#include <articulate/body/upper_body.hpp>
#include <articulate/core/camera.hpp>
#include <articulate/core/random.hpp>
#include <articulate/estimators/range_frame_result.hpp>
#include <articulate/estimators/range_tracker_options.hpp>
#include <articulate/estimators/shape_estimation.hpp>
#include <articulate/stochastic/metropolis_hastings.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>

namespace articulate::detail {

/// The state of one subject's shape estimation: how many tracked frames have settled, how
/// many calibration frames have run, the frames since calibration ended, and the running
/// medians of the frames' M_t. Not thread-safe (one tracker, one sequence).
class range_shape_calibration {
 public:
  /// Half the hand's length over the forearm cylinder's (elbow to the middle of the hand):
  /// Drillis and Contini's fractions of stature, 0.108 / 2 over 0.200 (body/shape_prior.hpp).
  static constexpr double half_hand_per_forearm = 0.054 / 0.200;

  /// Restarts the estimation (a new starting shape, or a new subject).
  void restart() {
    after_burn_in_.clear();
    all_.clear();
    shape_frames_ = 0;
    settle_frames_ = 0;
    frames_after_calibration_ = 0;
  }

  /// Whether shape estimation runs at all under `o`.
  [[nodiscard]] static bool estimating(const shape_estimation_options& o) noexcept {
    return o.enabled && o.calibration_frames > 0;
  }

  /// Whether the calibration frames are over (refinement may follow).
  [[nodiscard]] bool calibrated(const shape_estimation_options& o) const noexcept {
    return estimating(o) && shape_frames_ >= calibration_frames(o);
  }

  /// Whether every upper arm and forearm of `pose` lies within `max_elevation` radians of
  /// the image plane: its direction at least pi/2 - max_elevation from the view ray
  /// through its middle (shape_estimation_options::max_limb_elevation).
  [[nodiscard]] static bool limbs_in_view_plane(const upper_body_pose& pose, double max_elevation) {
    if (!(max_elevation < std::numbers::pi / 2)) return true;
    const double limit = std::sin(max_elevation);
    const auto [sl, sr] = pose.shoulders();
    const auto within = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
      const Eigen::Vector3d d = b - a, ray = 0.5 * (a + b);
      const double n = d.norm() * ray.norm();
      return n > 0 && std::abs(d.dot(ray)) <= limit * n;
    };
    return within(sl, pose.elbow_l) && within(pose.elbow_l, pose.hand_l) &&
           within(sr, pose.elbow_r) && within(pose.elbow_r, pose.hand_r);
  }

  /// Whether the next tracked frame runs the shape moves: one of the first
  /// calibration_frames after start_after settled frames, or every refine_every-th after
  /// them.
  [[nodiscard]] bool frame_due(const shape_estimation_options& o) const noexcept {
    if (!estimating(o)) return false;
    if (settle_frames_ < static_cast<std::size_t>(o.start_after)) return false;
    if (shape_frames_ < calibration_frames(o)) return true;
    const auto k = static_cast<std::size_t>(o.refine_every);
    return k > 0 && frames_after_calibration_ % k == k - 1;
  }

  /// Counts a frame tracked from a previous pose (`from_previous`), which was past the
  /// calibration when it began (`after_calibration`).
  void count_tracked(bool from_previous, bool after_calibration) noexcept {
    if (after_calibration) ++frames_after_calibration_;
    if (from_previous) ++settle_frames_;
  }

  /// Chapter 8 on a tracked frame: W_t by the width chain with `pose` fixed, L_t measured
  /// on the pose, M_t (kept inside the adult prior) joins the running median; returns the
  /// median's clamped value, the tracker's new shape. `Evaluator` is built as
  /// Evaluator(camera, likelihood, renderer) and scores (pose, shape) by propose_result;
  /// the likelihood scores every `row_step`-th row. The width chain draws from
  /// make_stream(seed, 2^62 + frame). Adds the chain's evaluations and pixels to `result`.
  /// Without `arms_seen` (the frame's arms were not all in view, limbs_in_view_plane) the
  /// arm lengths of M_t are the current ones; with it they are measured_arm_lengths' (a
  /// straight arm's total split as the adult-proportions prior splits it,
  /// shape_estimation_options::min_elbow_bend) and the forearm is corrected for the hand
  /// beyond the hand point (shape_estimation_options::hand_overreach).
  template <class Evaluator, class Likelihood, class Renderer>
  body_shape estimate(const upper_body_pose& pose, const body_shape& current,
                      const pinhole_camera& camera, const Likelihood& likelihood,
                      const Renderer& renderer, index_t row_step,
                      const range_tracker_options& options, std::uint64_t frame, bool arms_seen,
                      range_frame_result& result) {
    const shape_estimation_options& se = options.shape_estimation;
    body_shape frame_shape = measured_lengths(pose, current);
    if (!arms_seen) {
      frame_shape.upper_arm_length = current.upper_arm_length;
      frame_shape.forearm_length = current.forearm_length;
    } else {
      // A straight arm shows its total length only (shape_estimation_options::min_elbow_bend),
      // split as the prior's proportions split it, with the fitted forearm's overreach.
      const double overreach = 1 + se.hand_overreach * half_hand_per_forearm;
      const adult_proportions& p = prior_.proportions();
      const double upper_share =
          p.upper_arm_fraction / (p.upper_arm_fraction + overreach * p.forearm_fraction);
      const auto [upper, fore] = measured_arm_lengths(pose, se.min_elbow_bend, upper_share);
      frame_shape.upper_arm_length = upper;
      frame_shape.forearm_length = fore / overreach;
    }
    // The torso's end (hips below it look alike in depth, and the lower-body cut follows
    // the current length) and the shoulder joints' drop (inside the body) are not seen:
    // the torso length follows the stature the other lengths imply, the drop keeps its
    // fraction of the torso.
    frame_shape.torso_length = prior_.torso_length_for(frame_shape);
    frame_shape.shoulder_drop =
        current.shoulder_drop / current.torso_length * frame_shape.torso_length;
    frame_shape = prior_.clamp(frame_shape);
    const double depth_ratio = current.torso_depth / current.torso_width;
    const auto with_widths = [&](const Eigen::VectorXd& w) {
      body_shape s = frame_shape;
      s.set_widths(Eigen::Vector4d(w));
      s.torso_depth = depth_ratio * s.torso_width;
      return s;
    };
    Evaluator evaluator(camera.sampled_rows(row_step), likelihood, renderer);
    const auto row_weight = static_cast<double>(row_step);
    bool pending_rendered = false;
    std::size_t pixels = 0;
    auto target = [&](const Eigen::VectorXd& w) {
      pending_rendered = false;
      if (!w.allFinite() || !(w.array() > 0).all()) return -std::numeric_limits<double>::infinity();
      const body_shape s = with_widths(w);
      const double lp = prior_.log_density(s);
      if (!std::isfinite(lp)) return -std::numeric_limits<double>::infinity();
      pending_rendered = true;
      const auto r = evaluator.propose_result(upper_body{pose, s});
      pixels += static_cast<std::size_t>(r.pixels);
      return -row_weight * r.energy + lp;
    };
    auto observer = [&](const mh_step_info<Eigen::VectorXd>& step) {
      if (step.accepted && pending_rendered)
        evaluator.accept();
      else if (step.accepted)
        evaluator.reset(upper_body{pose, with_widths(step.current)});
      else
        evaluator.reject();
    };
    const Eigen::VectorXd start = frame_shape.widths_vector();
    evaluator.reset(upper_body{pose, with_widths(start)});
    width_chain_options wo;
    wo.iterations = static_cast<std::size_t>(std::max<long>(
        1, std::lround(static_cast<double>(se.width_iterations) * options.iteration_scale)));
    wo.step = se.width_step;
    random_engine engine = make_stream(options.seed, (std::uint64_t{1} << 62) + frame);
    const width_chain_result w =
        run_width_chain(start, current.widths_vector(), target, wo, engine, observer);
    result.evaluations += w.chain.evaluations;
    result.dirty_pixels += pixels;
    frame_shape = prior_.clamp(with_widths(w.mean));
    // During calibration the shape is the median of every calibration frame so far; when
    // it ends (and on refinement frames), the median of those after the burn-in.
    ++shape_frames_;
    all_.add(frame_shape);
    if (shape_frames_ > burn_in_frames(se)) after_burn_in_.add(frame_shape);
    const bool calibrated = shape_frames_ >= calibration_frames(se) && after_burn_in_.count() > 0;
    return prior_.clamp(calibrated ? after_burn_in_.median() : all_.median());
  }

 private:
  [[nodiscard]] static std::size_t calibration_frames(const shape_estimation_options& o) noexcept {
    return static_cast<std::size_t>(o.calibration_frames);
  }
  // The calibration frames dropped from the median at the end of the burn-in (0: none).
  [[nodiscard]] static std::size_t burn_in_frames(const shape_estimation_options& o) noexcept {
    const auto n = calibration_frames(o);
    const auto b = static_cast<std::size_t>(o.burn_in_frames);
    return n > 0 ? std::min(b, n - 1) : 0;
  }

  shape_prior prior_;                         // the adult proportions (chapter 8)
  shape_running_median after_burn_in_;        // the calibration frames' M_t after the burn-in
  shape_running_median all_;                  // every calibration frame's M_t
  std::size_t settle_frames_ = 0;             // tracked frames towards start_after
  std::size_t shape_frames_ = 0;              // calibration frames run (burn-in included)
  std::size_t frames_after_calibration_ = 0;  // tracked frames since calibration ended
};

}  // namespace articulate::detail
