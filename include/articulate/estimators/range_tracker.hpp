#pragma once
// The range-sensor pose tracker of chapter 7 (Fig. 7.3): data-driven MCMC over the
// cylinder body model (sec. 7.2), scored by rendering depth (eq. 7.3-7.9) under the
// prior of eq. 7.10-7.11, with bottom-up head and forearm candidates (sec. 7.3.3)
// feeding the moves (sec. 7.3.4).
//
//   range_tracker<> tracker(camera, options);              // the thesis's policies
//   range_frame_result r = tracker.track(depth);             // one chain at a time
//   r = tracker.track(depth, thread_execution{4});           // chains on 4 threads
//   using mine = range_tracker_policies<>::with_likelihood<my_likelihood>;
//   range_tracker<mine> custom(camera, options);             // one policy swapped
//
// Per frame (Fig. 7.3, sec. 7.3.5):
//   1. measure the frame (foreground under D_max, depth edges, their distance transform);
//   2. detect head candidates; with no previous pose, start from the best one;
//   3. the schedule's first step (600 iterations) on head, torso and shoulders;
//   4. detect hands and forearms with the head and torso pixels removed;
//   5. the rest of the schedule (3600 iterations), group by group;
//   6. the best pose seen is the frame's pose and the next frame's start.
// A frame without a previous pose (the first, or after "no pose") is an initialisation:
// options.initial_iteration_scale times the schedule on options.initial_chains chains,
// whose arms start at different angles (with_arms_swung).
//
// Beyond the thesis, which relies on the snap moves alone to recover, a tracked frame is
// also initialised afresh, and the pose its posterior prefers kept, when its fit worsened
// (options.reinitialise_energy_ratio), its pose strains the prior
// (options.reinitialise_log_prior), or a recent fresh start won by a wide margin
// (options.reinitialise_jump_margin, options.reinitialise_after_jump); the frame's
// range_frame_result::reason says which.
//
// Shape (chapter 8, sec. 8.2; options.shape_estimation, on by default): options.shape is
// the starting shape. After start_after tracked frames, each of the next
// calibration_frames tracked frames (and, with refine_every = K > 0, every K-th tracked
// frame after them) is a calibration frame: its pose is sampled under limb-length
// Gaussians widened to calibration_length_sigma around the current estimate (the torso
// and shoulder-drop terms keep the prior's sigma, and so do the arms unless every arm
// segment of the starting pose lies within max_limb_elevation of the image plane) and
// with the lower-body cut's margin widened, then the widths are sampled by a
// Metropolis-Hastings chain with that pose fixed (estimators/shape_estimation.hpp).
// The frame's M_t (the chain's mean widths, the pose's limb lengths (the arms' only when
// widened, a straight arm's total split as the adult-proportions prior splits it,
// min_elbow_bend, the forearm corrected for the hand, hand_overreach), the torso length from
// the stature they imply) joins the running per-field median (eq. 8.2 with Laplace errors), the
// first burn_in_frames being dropped from it at the end of the burn-in; M_t and the median are
// kept inside the adult-proportions prior (body/shape_prior.hpp). After each calibration frame
// the median is the tracker's shape() for everything: the renderer's widths, the prior's lengths,
// the detectors' head and forearm sizes, the lower-body cut, the initial poses. reset() keeps the
// shape (the same subject); set_shape() and reset_shape() start calibration over.
//
// Determinism: chain c of phase k of frame f draws from make_stream(options.seed,
// (f * 4 + k) * 64 + c), and the width chain of frame f from make_stream(options.seed,
// 2^62 + f), so a tracker gives the same poses and shapes for the same options and frames
// whatever the execution policy and its thread count.
//
// Thread safety: one tracker tracks one sequence; track() is not reentrant. With a
// threaded execution policy the policies are called concurrently (const).

#include <articulate/body/pose_prior.hpp>
#include <articulate/body/upper_body.hpp>
#include <articulate/core/camera.hpp>
#include <articulate/core/error.hpp>
#include <articulate/core/execution.hpp>
#include <articulate/core/image.hpp>
#include <articulate/core/random.hpp>
#include <articulate/detect/depth_features.hpp>
#include <articulate/detect/forearm_detector.hpp>
#include <articulate/detect/hand_detector.hpp>
#include <articulate/detect/head_detector.hpp>
#include <articulate/estimators/detail/range_frame_attempt.hpp>
#include <articulate/estimators/detail/range_shape_calibration.hpp>
#include <articulate/estimators/lower_body_cut.hpp>
#include <articulate/estimators/range_frame_result.hpp>
#include <articulate/estimators/range_moves.hpp>
#include <articulate/estimators/range_tracker_options.hpp>
#include <articulate/estimators/range_tracker_policies.hpp>
#include <articulate/estimators/shape_estimation.hpp>
#include <articulate/render/cylinder_renderer.hpp>
#include <articulate/render/depth_conversion.hpp>
#include <articulate/render/incremental_evaluator.hpp>
#include <articulate/render/pixel_likelihood.hpp>
#include <articulate/render/range_likelihood.hpp>
#include <articulate/stochastic/metropolis_hastings.hpp>
#include <articulate/stochastic/schedule.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace articulate {

/// The chapter-7 tracker.
///  - Policies: a range_tracker_policy_bundle, normally range_tracker_policies<...>
///    (range_tracker_policies.hpp), whose defaults are the thesis's renderer, prior,
///    likelihood and moves.
///  - The numbers are range_tracker_options (range_tracker_options.hpp), validated by
///    the constructors; a frame's outcome is a range_frame_result (range_frame_result.hpp).
template <range_tracker_policy_bundle Policies = range_tracker_policies<>>
class range_tracker {
 public:
  using policies_type = Policies;
  using renderer_type = typename Policies::renderer_policy;
  using prior_type = typename Policies::prior_policy;
  /// The pixel likelihood the likelihood policy makes for a frame.
  using likelihood_type =
      std::invoke_result_t<const typename Policies::likelihood_policy&, image_view<const float>,
                           const pinhole_camera&, double, index_t>;
  using evaluator_type = incremental_evaluator<renderer_type, likelihood_type>;

  /// A tracker for frames of `camera` (its size and intrinsics), every policy built from
  /// `options` (the rule of range_tracker_policies.hpp). Throws
  /// articulate::invalid_argument for an invalid camera or options.
  explicit range_tracker(const pinhole_camera& camera, const range_tracker_options& options = {})
    requires std::constructible_from<Policies, const range_tracker_options&>
      : range_tracker(camera, options, Policies(options)) {}

  /// The same with the policies given built (e.g. Policies::from(options, my_prior{v})).
  range_tracker(const pinhole_camera& camera, const range_tracker_options& options,
                Policies policies)
      : camera_(camera), options_(options), policies_(std::move(policies)) {
    camera_.validate("articulate::range_tracker");
    options_.validate();
    shape_ = options_.shape;
    apply_shape();
    cut_margin_ = options_.lower_body_margin;
    factor_ = options_.working_width > 0
                  ? (camera_.width + options_.working_width - 1) / options_.working_width
                  : 1;
    factor_ = std::max<index_t>(1, std::min(factor_, std::min(camera_.width, camera_.height)));
    work_camera_ = camera_;
    if (factor_ > 1) {
      const auto k = static_cast<double>(factor_);
      work_camera_.fx = camera_.fx / k;
      work_camera_.fy = camera_.fy / k;
      work_camera_.cx =
          (camera_.cx + 0.5) / k - 0.5;  // block (x, y) is centred on pixel x of the result
      work_camera_.cy = (camera_.cy + 0.5) / k - 0.5;
      work_camera_.width = camera_.width / factor_;
      work_camera_.height = camera_.height / factor_;
    }
    schedule_ = range_tracker_schedule(make_parameter_group(body_blocks::head_torso),
                                       make_parameter_group(body_blocks::left_arm),
                                       make_parameter_group(body_blocks::right_arm));
    initial_schedule_ = schedule_;
    const auto scale = [](mh_schedule& schedule, double factor) {
      for (auto& s : schedule.steps)
        s.iterations = std::max<std::size_t>(
            1, static_cast<std::size_t>(std::lround(static_cast<double>(s.iterations) * factor)));
    };
    scale(schedule_, options_.iteration_scale);
    scale(initial_schedule_, options_.iteration_scale * options_.initial_iteration_scale);
  }

  [[nodiscard]] const pinhole_camera& camera() const noexcept { return camera_; }
  [[nodiscard]] const range_tracker_options& options() const noexcept { return options_; }
  /// The policy objects the tracker uses.
  [[nodiscard]] const Policies& policies() const noexcept { return policies_; }
  /// The pose the next frame starts from (the last tracked frame's); empty: the next
  /// frame is an initialisation.
  [[nodiscard]] const std::optional<upper_body_pose>& previous_pose() const noexcept {
    return previous_;
  }
  /// The current shape (chapter 8): the estimate so far, options.shape before the first
  /// calibration frame and throughout when shape estimation is disabled. Metres.
  [[nodiscard]] const body_shape& shape() const noexcept { return shape_; }

  /// Replaces the current shape by `shape` and restarts calibration from it (when shape
  /// estimation is enabled; else `shape` is used throughout). The previous pose is kept.
  /// Throws articulate::invalid_argument naming the field for an invalid shape.
  void set_shape(const body_shape& shape) {
    shape.validate("articulate::range_tracker::set_shape");
    shape_ = shape;
    apply_shape();
    calibration_.restart();
  }

  /// Starts shape estimation over from options.shape (a different subject); the previous
  /// pose is forgotten as by reset().
  void reset_shape() {
    set_shape(options_.shape);
    reset();
  }

  /// Forgets the previous pose: the next frame initialises from its detections. The
  /// shape estimate is kept (the same subject); reset_shape() starts it over.
  void reset() {
    previous_.reset();
    before_previous_.reset();
    last_energy_per_pixel_.reset();
    jump_frames_left_ = 0;
  }
  /// Starts the next frame from `pose` (e.g. a known initial pose). Throws
  /// articulate::invalid_argument for a non-finite pose; a pose the prior rules out makes
  /// the next frame an initialisation.
  void set_pose(const upper_body_pose& pose) {
    pose.validate("articulate::range_tracker::set_pose");
    previous_ = pose;
    before_previous_.reset();
    last_energy_per_pixel_.reset();
    jump_frames_left_ = 0;
  }

  /// Tracks one frame of 16-bit millimetres (0 = no return), as a Kinect, RealSense or
  /// libfreenect buffer delivers it: converted to metres once, then as below.
  template <execution_policy Exec = sequential_execution>
  range_frame_result track(image_view<const std::uint16_t> depth_mm, const Exec& exec = {}) {
    require_camera_size(depth_mm.width(), depth_mm.height());
    image<float> metres(depth_mm.height(), depth_mm.width());
    depth_from_millimetres(depth_mm, view(metres));
    return track(image_view<const float>(metres), exec);
  }

  /// Tracks one frame of depth in metres (0 or NaN = no measurement), of the camera's
  /// size (else throws articulate::invalid_argument naming "depth"). `exec` runs the
  /// frame's chains (core/execution.hpp); the result does not depend on it.
  template <execution_policy Exec = sequential_execution>
  range_frame_result track(image_view<const float> depth, const Exec& exec = {}) {
    const auto t0 = clock::now();
    require_camera_size(depth.width(), depth.height());
    if (factor_ > 1) depth = downsample(depth);
    const std::uint64_t frame = frame_++;
    // A start the prior rules out (set_pose of an impossible pose) has no posterior to
    // climb from: the frame is initialised instead.
    if (previous_ && !std::isfinite(prior().log_prior(*previous_, work_camera_))) reset();
    // Chapter 8: a calibration (or refinement) frame samples the widths too, under a
    // limb-length prior widened around the current estimate.
    const bool had_previous = previous_.has_value();
    const bool shape_frame = had_previous && calibration_.frame_due(options_.shape_estimation);
    // A calibration frame widens the arms' length prior only when the start shows their
    // lengths (shape_estimation_options::max_limb_elevation).
    const bool arms_seen =
        shape_frame && detail::range_shape_calibration::limbs_in_view_plane(
                           *previous_, options_.shape_estimation.max_limb_elevation);
    const bool after_calibration =
        previous_.has_value() && calibration_.calibrated(options_.shape_estimation);
    set_calibrating(shape_frame, arms_seen);
    const frame_attempt tracked = attempt(depth, previous_.has_value(), frame, 0, t0, exec);
    range_frame_result result = tracked.result;
    const auto per_pixel = [&](double energy) {
      return energy / static_cast<double>(std::max<index_t>(1, tracked.foreground_pixels));
    };
    const bool worsened =
        last_energy_per_pixel_ && options_.reinitialise_energy_ratio > 0 &&
        per_pixel(result.energy) > options_.reinitialise_energy_ratio * *last_energy_per_pixel_;
    const bool strained =
        result.log_posterior + result.energy < options_.reinitialise_log_prior;  // log prior
    const bool jumping = jump_frames_left_ > 0;
    if (previous_ && jumping) --jump_frames_left_;
    if (previous_ && result.status == range_status::tracking && (worsened || strained || jumping)) {
      // The fit got much worse than the last frame's, the prior finds the pose absurd, or
      // the frames have lately jumped beyond the moves' reach (frames far apart, a fast
      // jump). Initialise as well, and keep the pose the tracked frame's own posterior
      // prefers.
      const frame_attempt fresh = attempt(depth, false, frame, 2, clock::now(), exec);
      result.reason = jumping    ? reinitialise_reason::after_jump
                      : worsened ? reinitialise_reason::fit_worsened
                                 : reinitialise_reason::prior_strained;
      result.evaluations += fresh.result.evaluations;
      result.dirty_pixels += fresh.result.dirty_pixels;
      result.timing.detect_ms += fresh.result.timing.detect_ms;
      result.timing.mcmc_ms += fresh.result.timing.mcmc_ms;
      result.timing.other_ms += fresh.result.timing.other_ms;
      if (fresh.result.status == range_status::tracking) {
        const double log_posterior = score(tracked, fresh.result.pose);
        if (log_posterior > result.log_posterior) {
          if (log_posterior > result.log_posterior + options_.reinitialise_jump_margin)
            jump_frames_left_ = options_.reinitialise_after_jump;
          result.fresh_pose_kept = true;
          result.pose = fresh.result.pose;
          result.log_posterior = log_posterior;
          result.energy = -(log_posterior - prior().log_prior(result.pose, work_camera_));
        }
      }
    }
    if (result.status == range_status::tracking) {
      before_previous_ =
          result.fresh_pose_kept ? std::nullopt : previous_;  // a new start has no velocity
      previous_ = result.pose;
      last_energy_per_pixel_ = per_pixel(result.energy);
    }
    if (shape_frame && result.status == range_status::tracking) {
      const auto s0 = clock::now();
      estimate_shape(tracked, result, frame, arms_seen);
      result.timing.mcmc_ms += ms(s0, clock::now());
      result.calibrating = true;
    }
    if (result.status == range_status::tracking)
      calibration_.count_tracked(had_previous, after_calibration);
    set_calibrating(false, false);
    result.shape = shape_;
    return result;
  }

 private:
  using clock = detail::range_clock;
  using frame_attempt = detail::range_frame_attempt<likelihood_type>;

  // The current shape handed to the prior (its limb lengths, eq. 7.11), when the prior
  // policy takes one; the renderer, detectors and the lower-body cut read shape_ itself.
  void apply_shape() {
    if constexpr (requires(prior_type& p) { p.set_shape(shape_); })
      policies_.prior.set_shape(shape_);
  }

  // Enters (true) or leaves (false) a calibration frame: the prior's length sigma (the
  // arms' widened only with `arms_seen`) and the lower-body cut's margin.
  void set_calibrating(bool on, bool arms_seen) {
    const auto& se = options_.shape_estimation;
    cut_margin_ = on && options_.lower_body_margin >= 0 ? se.calibration_lower_body_margin
                                                        : options_.lower_body_margin;
    const double sigma = options_.prior.length_sigma;
    if constexpr (requires(prior_type& p) { p.set_length_sigma(1.0, 1.0, 1.0); }) {
      if (on)
        policies_.prior.set_length_sigma(sigma, se.calibration_length_sigma,
                                         arms_seen ? se.calibration_length_sigma : sigma);
      else
        policies_.prior.set_length_sigma(sigma);
    } else if constexpr (requires(prior_type& p) { p.set_length_sigma(1.0, 1.0); }) {
      if (on)
        policies_.prior.set_length_sigma(sigma, se.calibration_length_sigma);
      else
        policies_.prior.set_length_sigma(sigma);
    }
  }

  /// log p(X | I) of `pose` under the attempt's likelihood and the prior.
  double score(const frame_attempt& a, const upper_body_pose& pose) const {
    evaluator_type evaluator(work_camera_.sampled_rows(a.row_step), *a.likelihood,
                             policies_.renderer);
    const double energy = evaluator.reset(upper_body{pose, shape_});
    return -static_cast<double>(a.row_step) * energy + prior().log_prior(pose, work_camera_);
  }

  // Chapter 8 on a tracked frame (detail/range_shape_calibration.hpp): the frame's M_t
  // joins the running median, whose clamped value becomes the tracker's shape.
  void estimate_shape(const frame_attempt& a, range_frame_result& result, std::uint64_t frame,
                      bool arms_seen) {
    shape_ = calibration_.template estimate<evaluator_type>(
        result.pose, shape_, work_camera_, *a.likelihood, policies_.renderer, a.row_step, options_,
        frame, arms_seen, result);
    apply_shape();
  }

  /// The frame (at the working resolution) tracked from the previous pose when
  /// `from_previous`, else initialised from its detections (detail/range_frame_attempt.hpp);
  /// random streams of phases `phase` and `phase + 1` of the frame. The tracker's state
  /// is left as it is.
  template <class Exec>
  frame_attempt attempt(image_view<const float> depth, bool from_previous, std::uint64_t frame,
                        std::uint64_t phase, clock::time_point t0, const Exec& exec) {
    const std::optional<upper_body_pose> none;
    const std::optional<upper_body_pose>& prev = from_previous ? previous_ : none;
    const upper_body_pose predicted = prev ? predicted_start() : upper_body_pose{};
    const detail::range_attempt_setup<Policies> setup{
        policies_, work_camera_, options_, shape_, cut_margin_, schedule_, initial_schedule_};
    return detail::attempt_range_frame<evaluator_type, likelihood_type>(
        setup, depth, prev, predicted, frame, phase, t0, exec);
  }

  const prior_type& prior() const noexcept { return policies_.prior; }
  static double ms(clock::time_point a, clock::time_point b) { return detail::range_ms(a, b); }

  void require_camera_size(index_t w, index_t h) const {
    require(w == camera_.width && h == camera_.height, "articulate::range_tracker::track", "depth",
            "must have the camera's size " + std::to_string(camera_.width) + "x" +
                std::to_string(camera_.height),
            std::to_string(w) + "x" + std::to_string(h));
  }

  // The frame at the working resolution (detail::downsample_median).
  image_view<const float> downsample(image_view<const float> depth) {
    return detail::downsample_median(depth, factor_, work_camera_.width, work_camera_.height,
                                     work_depth_);
  }

  /// The previous pose moved by the body's last displacement (the lower neck's, applied
  /// to every joint): a constant-velocity prediction of the body's translation, which
  /// keeps a walking subject inside the moves' reach. Arm articulation is not
  /// extrapolated: arms reverse direction too often for that to help.
  upper_body_pose predicted_start() const {
    upper_body_pose p = *previous_;
    if (!before_previous_ || !(options_.translation_prediction > 0)) return p;
    const Eigen::Vector3d shift =
        options_.translation_prediction * (previous_->lower_neck - before_previous_->lower_neck);
    if (!(shift.norm() < 0.5)) return p;  // a jump that large is a failure, not motion
    return detail::translated(p, shift);
  }

  pinhole_camera camera_;       // the frames' camera
  index_t factor_ = 1;          // the working resolution is 1 / factor_ of it
  pinhole_camera work_camera_;  // the camera of the working resolution
  image<float> work_depth_;     // the frame at the working resolution
  range_tracker_options options_;
  body_shape shape_;  // the current shape (shape())
  Policies policies_;
  detail::range_shape_calibration calibration_;  // chapter 8's schedule and running medians
  double cut_margin_ = 0;                        // the lower-body cut's margin on this frame
  mh_schedule schedule_, initial_schedule_;
  std::optional<upper_body_pose> previous_, before_previous_;
  std::optional<double> last_energy_per_pixel_;  // of the last pose (reinitialise_energy_ratio)
  std::size_t jump_frames_left_ = 0;  // frames still to initialise afresh (reinitialise_after_jump)
  std::uint64_t frame_ = 0;
};

/// Deprecated: range_tracker spelled with five template parameters. The execution policy
/// is a class parameter, stored and used by track(depth); each policy not passed to the
/// constructor is built as Prior(options.shape, options.prior) when that compiles,
/// range_likelihood_default from options.likelihood, range_default_moves from
/// options.move_probabilities, and value-initialised otherwise.
template <depth_renderer Renderer = cylinder_renderer, execution_policy Exec = sequential_execution,
          pose_prior_policy Prior = pose_prior,
          range_likelihood_policy Likelihood = range_likelihood_default,
          range_move_policy Moves = range_default_moves>
class [[deprecated(
    "use range_tracker<range_tracker_policies<Renderer, Prior, Likelihood, Moves>> "
    "and pass the execution policy to track()")]] basic_range_tracker
    : public range_tracker<range_tracker_policies<Renderer, Prior, Likelihood, Moves>> {
  using base = range_tracker<range_tracker_policies<Renderer, Prior, Likelihood, Moves>>;

 public:
  explicit basic_range_tracker(const pinhole_camera& camera,
                               const range_tracker_options& options = {}, Exec exec = {},
                               Renderer renderer = {})
      : basic_range_tracker(camera, options, std::move(exec), std::move(renderer),
                            legacy_prior(options)) {}

  basic_range_tracker(const pinhole_camera& camera, const range_tracker_options& options, Exec exec,
                      Renderer renderer, Prior prior)
      : basic_range_tracker(camera, options, std::move(exec), std::move(renderer), std::move(prior),
                            legacy_likelihood(options), legacy_moves(options)) {}

  basic_range_tracker(const pinhole_camera& camera, const range_tracker_options& options, Exec exec,
                      Renderer renderer, Prior prior, Likelihood likelihood, Moves moves)
      : base(camera, options,
             typename base::policies_type(std::move(renderer), std::move(prior),
                                          std::move(likelihood), std::move(moves))),
        exec_(std::move(exec)) {}

  /// As range_tracker::track, through the stored execution policy.
  range_frame_result track(image_view<const std::uint16_t> depth_mm) {
    return base::track(depth_mm, exec_);
  }
  range_frame_result track(image_view<const float> depth) { return base::track(depth, exec_); }

 private:
  static Prior legacy_prior(const range_tracker_options& o) {
    if constexpr (std::is_constructible_v<Prior, const body_shape&, const pose_prior_options&>)
      return Prior(o.shape, o.prior);
    else
      return Prior{};
  }
  static Likelihood legacy_likelihood(const range_tracker_options& o) {
    if constexpr (std::is_same_v<Likelihood, range_likelihood_default>)
      return Likelihood{o.likelihood};
    else
      return Likelihood{};
  }
  static Moves legacy_moves(const range_tracker_options& o) {
    if constexpr (std::is_same_v<Moves, range_default_moves>)
      return Moves{o.move_probabilities};
    else
      return Moves{};
  }

  Exec exec_;
};

}  // namespace articulate
