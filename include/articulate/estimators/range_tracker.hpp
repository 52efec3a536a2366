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
// calibration_frames tracked frames (and, with
// refine_every = K > 0, every K-th tracked frame after them) is a calibration frame: its
// pose is sampled under limb-length Gaussians widened to calibration_length_sigma around
// the current estimate (the torso and shoulder-drop terms keep the prior's sigma) and
// with the lower-body cut's margin widened, then the widths are sampled by a
// Metropolis-Hastings chain with that pose fixed (estimators/shape_estimation.hpp). The
// frame's M_t (the chain's mean widths, the pose's limb lengths, the torso length from the
// stature they imply) joins the running mean of eq. 8.2, the first burn_in_frames being
// dropped from it at the end of the burn-in; M_t and the mean are kept inside the
// adult-proportions prior (body/shape_prior.hpp). After each calibration frame the mean is
// the tracker's shape() for everything: the renderer's widths, the prior's lengths, the
// detectors' head and forearm sizes, the lower-body cut, the initial poses. reset() keeps
// the shape (the same subject); set_shape() and reset_shape() start calibration over.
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
    shape_mean_.clear();
    shape_mean_all_.clear();
    shape_frames_ = 0;
    settle_frames_ = 0;
    frames_after_calibration_ = 0;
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
    const bool shape_frame = had_previous && shape_frame_due();
    const bool after_calibration =
        previous_.has_value() && estimating() && shape_frames_ >= calibration_frames();
    set_calibrating(shape_frame);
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
      estimate_shape(tracked, result, frame);
      result.timing.mcmc_ms += ms(s0, clock::now());
      result.calibrating = true;
    }
    if (after_calibration && result.status == range_status::tracking) ++frames_after_calibration_;
    if (had_previous && result.status == range_status::tracking) ++settle_frames_;
    set_calibrating(false);
    result.shape = shape_;
    return result;
  }

 private:
  using clock = std::chrono::steady_clock;

  [[nodiscard]] bool estimating() const noexcept {
    return options_.shape_estimation.enabled && options_.shape_estimation.calibration_frames > 0;
  }
  [[nodiscard]] std::size_t calibration_frames() const noexcept {
    return static_cast<std::size_t>(options_.shape_estimation.calibration_frames);
  }
  // The calibration frames dropped from the mean at the end of the burn-in (0: none).
  [[nodiscard]] std::size_t burn_in_frames() const noexcept {
    const auto n = calibration_frames();
    const auto b = static_cast<std::size_t>(options_.shape_estimation.burn_in_frames);
    return n > 0 ? std::min(b, n - 1) : 0;
  }
  // Whether the next tracked frame runs the shape moves: one of the first
  // calibration_frames, or every refine_every-th after them.
  [[nodiscard]] bool shape_frame_due() const noexcept {
    if (!estimating()) return false;
    if (settle_frames_ < static_cast<std::size_t>(options_.shape_estimation.start_after))
      return false;
    if (shape_frames_ < calibration_frames()) return true;
    const auto k = static_cast<std::size_t>(options_.shape_estimation.refine_every);
    return k > 0 && frames_after_calibration_ % k == k - 1;
  }

  // The current shape handed to the prior (its limb lengths, eq. 7.11), when the prior
  // policy takes one; the renderer, detectors and the lower-body cut read shape_ itself.
  void apply_shape() {
    if constexpr (requires(prior_type& p) { p.set_shape(shape_); })
      policies_.prior.set_shape(shape_);
  }

  // Enters (true) or leaves (false) a calibration frame: the prior's length sigma and the
  // lower-body cut's margin.
  void set_calibrating(bool on) {
    const auto& se = options_.shape_estimation;
    cut_margin_ = on && options_.lower_body_margin >= 0 ? se.calibration_lower_body_margin
                                                        : options_.lower_body_margin;
    if constexpr (requires(prior_type& p) { p.set_length_sigma(1.0, 1.0); }) {
      if (on)
        policies_.prior.set_length_sigma(options_.prior.length_sigma, se.calibration_length_sigma);
      else
        policies_.prior.set_length_sigma(options_.prior.length_sigma);
    }
  }

  /// One attempt at a frame (Fig. 7.3) and what scoring a pose against it needs.
  struct frame_attempt {
    range_frame_result result;
    index_t foreground_pixels = 0;  ///< of the frame's measurement (D_max, lower body cut)
    image<float> upper;  ///< the frame with the lower body cut away (empty: none), kept for a
                         ///< likelihood that views it
    std::optional<likelihood_type> likelihood;
    index_t row_step = 1;  ///< the rows the likelihood scores (work_camera_.sampled_rows)
  };

  /// log p(X | I) of `pose` under the attempt's likelihood and the prior.
  double score(const frame_attempt& a, const upper_body_pose& pose) const {
    evaluator_type evaluator(work_camera_.sampled_rows(a.row_step), *a.likelihood,
                             policies_.renderer);
    const double energy = evaluator.reset(upper_body{pose, shape_});
    return -static_cast<double>(a.row_step) * energy + prior().log_prior(pose, work_camera_);
  }

  // Chapter 8 on a tracked frame: W_t by the width chain with the frame's pose fixed, L_t
  // measured on the pose, M_t (kept inside the adult prior) joins the running mean, whose
  // clamped value becomes the tracker's shape.
  void estimate_shape(const frame_attempt& a, range_frame_result& result, std::uint64_t frame) {
    const upper_body_pose& pose = result.pose;
    body_shape frame_shape = measured_lengths(pose, shape_);
    // The torso's end (hips below it look alike in depth, and the lower-body cut follows
    // the current length) and the shoulder joints' drop (inside the body) are not seen:
    // the torso length follows the stature the other lengths imply, the drop keeps its
    // fraction of the torso.
    frame_shape.torso_length = shape_prior_.torso_length_for(frame_shape);
    frame_shape.shoulder_drop =
        shape_.shoulder_drop / shape_.torso_length * frame_shape.torso_length;
    frame_shape = shape_prior_.clamp(frame_shape);
    const double depth_ratio = shape_.torso_depth / shape_.torso_width;
    const auto with_widths = [&](const Eigen::VectorXd& w) {
      body_shape s = frame_shape;
      s.set_widths(Eigen::Vector4d(w));
      s.torso_depth = depth_ratio * s.torso_width;
      return s;
    };
    evaluator_type evaluator(work_camera_.sampled_rows(a.row_step), *a.likelihood,
                             policies_.renderer);
    const auto row_weight = static_cast<double>(a.row_step);
    bool pending_rendered = false;
    std::size_t pixels = 0;
    auto target = [&](const Eigen::VectorXd& w) {
      pending_rendered = false;
      if (!w.allFinite() || !(w.array() > 0).all()) return -std::numeric_limits<double>::infinity();
      const body_shape s = with_widths(w);
      const double lp = shape_prior_.log_density(s);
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
        1, std::lround(static_cast<double>(options_.shape_estimation.width_iterations) *
                       options_.iteration_scale)));
    wo.step = options_.shape_estimation.width_step;
    random_engine engine = make_stream(options_.seed, (std::uint64_t{1} << 62) + frame);
    const width_chain_result w =
        run_width_chain(start, shape_.widths_vector(), target, wo, engine, observer);
    result.evaluations += w.chain.evaluations;
    result.dirty_pixels += pixels;
    frame_shape = shape_prior_.clamp(with_widths(w.mean));
    // During calibration the shape is the mean of every calibration frame so far; when it
    // ends (and on refinement frames), the mean of those after the burn-in.
    ++shape_frames_;
    shape_mean_all_.add(frame_shape);
    if (shape_frames_ > burn_in_frames()) shape_mean_.add(frame_shape);
    const bool calibrated = shape_frames_ >= calibration_frames() && shape_mean_.count() > 0;
    shape_ = shape_prior_.clamp(calibrated ? shape_mean_.mean() : shape_mean_all_.mean());
    apply_shape();
  }

  /// The frame (at the working resolution) tracked from the previous pose when
  /// `from_previous`, else initialised from its detections; random streams of phases
  /// `phase` and `phase + 1` of the frame. The tracker's state is left as it is.
  template <class Exec>
  frame_attempt attempt(image_view<const float> depth, bool from_previous, std::uint64_t frame,
                        std::uint64_t phase, clock::time_point t0, const Exec& exec) {
    const std::optional<upper_body_pose> none;
    const std::optional<upper_body_pose>& prev = from_previous ? previous_ : none;
    frame_attempt out;
    range_frame_result& result = out.result;

    // D_max follows the subject (options.foreground_margin; sec. 7.3.1 uses a fixed one).
    result.max_depth = foreground_threshold(depth, prev);
    depth_features_options fo;
    fo.max_depth = result.max_depth;
    fo.canny = options_.depth_edges;
    image<float>& upper =
        out.upper;  // the frame with the lower body cut away, once a start is known
    if (prev) upper = cut_lower_body(depth, *prev);
    depth_features features = compute_depth_features(
        upper.size() ? image_view<const float>(upper) : depth, work_camera_, fo);
    const auto t1 = clock::now();
    const double min_pixels = options_.min_foreground_fraction *
                              static_cast<double>(work_camera_.width * work_camera_.height);
    if (static_cast<double>(features.foreground_pixels) < std::max(1.0, min_pixels)) {
      result.timing.detect_ms = ms(t0, t1);
      return out;  // no pose; the previous pose is kept for the next frame
    }

    auto data = std::make_shared<range_move_data>();
    data->features = &features;
    data->shape = shape_;
    data->options = options_.moves;
    head_detector_options ho = options_.heads;
    ho.head_width = shape_.head_width;
    ho.head_height = 0.9 * shape_.head_length;
    data->heads = detect_heads(features, ho);
    result.head_candidates = data->heads.size();
    const auto t2 = clock::now();

    // The start: the previous pose, or a neutral pose under the best head candidate.
    upper_body_pose start;
    if (prev) {
      start = predicted_start();
      data->previous = to_vector(*prev);
    } else if (!data->heads.empty()) {
      // Initialisation: now that a body is placed, D_max follows it as in tracking (the
      // frame-wide guess can lie behind a near wall and make the wall foreground), and
      // the lower body is cut; the features and heads are measured again with both.
      start = pose_under_head(data->heads.front());
      result.max_depth =
          std::min(result.max_depth, farthest_joint(start) + options_.foreground_margin);
      fo.max_depth = result.max_depth;
      upper = cut_lower_body(depth, start);
      features = compute_depth_features(upper.size() ? image_view<const float>(upper) : depth,
                                        work_camera_, fo);
      data->heads = detect_heads(features, ho);
      result.head_candidates = data->heads.size();
    } else {
      result.timing.detect_ms = ms(t0, t2);
      return out;
    }

    const index_t step = prev ? options_.likelihood_row_step : options_.initial_likelihood_row_step;
    const index_t row_step =
        step > work_camera_.height ? 1 : step;  // fewer rows than the step: every row
    const pinhole_camera score_camera = work_camera_.sampled_rows(row_step);
    const likelihood_type likelihood =
        policies_.likelihood(upper.size() ? image_view<const float>(upper) : depth, work_camera_,
                             result.max_depth, row_step);

    // Step 3: head and torso before the forearm detectors (Fig. 7.3).
    const mh_schedule& frame_schedule = prev ? schedule_ : initial_schedule_;
    const std::size_t chains =
        prev ? options_.chains : std::max(options_.chains, options_.initial_chains);
    mh_schedule first = frame_schedule;
    first.steps.resize(1);
    mh_schedule rest = frame_schedule;
    rest.steps.erase(rest.steps.begin());
    double mcmc_ms = 0, detect_ms = ms(t0, t1) + ms(t1, t2);
    std::size_t evaluations = 0, accepted = 0, iterations = 0;
    std::vector<std::size_t> chain_pixels(chains, 0);

    // Chain c runs `schedule` from from[c]; returns every chain's result and the best one's index.
    auto run = [&](const mh_schedule& schedule, const std::vector<Eigen::VectorXd>& from,
                   std::uint64_t stage) {
      std::vector<mh_result<Eigen::VectorXd>> results(chains);
      std::vector<std::optional<evaluator_type>> evaluators(chains);
      exec.for_each_index(chains, [&](std::size_t c) {
        evaluators[c].emplace(score_camera, likelihood, policies_.renderer);
        random_engine engine = make_stream(options_.seed, (frame * 4 + stage) * 64 + c);
        results[c] = run_chain(*evaluators[c], static_cast<double>(row_step), schedule, from[c],
                               data, engine, chain_pixels[c]);
      });
      std::size_t best = 0;
      for (std::size_t c = 0; c < results.size(); ++c) {
        evaluations += results[c].evaluations;
        accepted += results[c].accepted;
        iterations += results[c].iterations;
        if (results[c].best_log_target > results[best].best_log_target) best = c;
      }
      return std::pair{std::move(results), best};
    };
    const auto m0 = clock::now();
    std::vector<Eigen::VectorXd> starts(chains);
    for (std::size_t c = 0; c < chains; ++c)
      starts[c] = to_vector(prev ? start : initial_start(start, c, chains));
    auto [head_torso, best_head_torso] = run(first, starts, phase);
    const auto m1 = clock::now();
    mcmc_ms += ms(m0, m1);

    // Step 4: forearm candidates with the head and torso of the best estimate removed.
    const upper_body_pose ht = from_vector(head_torso[best_head_torso].best_state);
    image<std::uint8_t> torso = image<std::uint8_t>::Zero(work_camera_.height, work_camera_.width);
    mark_cylinder_pixels(features, ht.lower_neck, ht.pelvis(),
                         torso_section_seen(ht, shape_).half_width, 0.04, torso);
    mark_cylinder_pixels(features, ht.top_head(), ht.lower_neck, 0.5 * shape_.head_width, 0.04,
                         torso);
    const auto hands = detect_hands(features, options_.hands, &torso);
    forearm_detector_options fa = options_.forearms;
    fa.forearm_length = shape_.forearm_length;
    fa.forearm_width = shape_.forearm_width;
    data->forearms = forearms_from_hands(features, hands, fa);
    const auto fitted = fit_forearm_cylinders(features, fa, &torso);
    data->forearms.insert(data->forearms.end(), fitted.begin(), fitted.end());
    result.hand_candidates = hands.size();
    result.forearm_candidates = data->forearms.size();
    const auto m2 = clock::now();
    detect_ms += ms(m1, m2);

    // Step 5: the rest of the schedule, each chain going on from its own state.
    for (std::size_t c = 0; c < chains; ++c) starts[c] = head_torso[c].best_state;
    const auto [results, best] = run(rest, starts, phase + 1);
    const auto& final_result = results[best];
    const auto m3 = clock::now();
    mcmc_ms += ms(m2, m3);

    result.pose = from_vector(final_result.best_state);
    result.log_posterior = final_result.best_log_target;
    result.energy = -(final_result.best_log_target - prior().log_prior(result.pose, work_camera_));
    result.evaluations = evaluations;
    for (const std::size_t px : chain_pixels) result.dirty_pixels += px;
    result.acceptance_rate =
        iterations ? static_cast<double>(accepted) / static_cast<double>(iterations) : 0.0;
    result.timing.detect_ms = detect_ms;
    result.timing.mcmc_ms = mcmc_ms;
    result.timing.other_ms = ms(t0, m3) - detect_ms - mcmc_ms;
    if (std::isfinite(result.log_posterior)) result.status = range_status::tracking;
    out.foreground_pixels = features.foreground_pixels;
    out.likelihood.emplace(likelihood);
    out.row_step = row_step;
    return out;
  }

  const prior_type& prior() const noexcept { return policies_.prior; }
  static double ms(std::chrono::steady_clock::time_point a,
                   std::chrono::steady_clock::time_point b) {
    return std::chrono::duration<double, std::milli>(b - a).count();
  }
  static Eigen::VectorXd to_vector(const upper_body_pose& p) {
    return Eigen::VectorXd(to_parameters(p));
  }
  static upper_body_pose from_vector(const Eigen::VectorXd& v) {
    return from_parameters(upper_body_parameters(v));
  }

  void require_camera_size(index_t w, index_t h) const {
    require(w == camera_.width && h == camera_.height, "articulate::range_tracker::track", "depth",
            "must have the camera's size " + std::to_string(camera_.width) + "x" +
                std::to_string(camera_.height),
            std::to_string(w) + "x" + std::to_string(h));
  }

  // The frame at the working resolution: each factor_ x factor_ block's median measured
  // depth (the lower median; 0 = none), so holes and flying pixels at edges do not
  // leak in and the block's position is its centre.
  image_view<const float> downsample(image_view<const float> depth) {
    const index_t k = factor_, w = work_camera_.width, h = work_camera_.height;
    work_depth_.resize(h, w);
    std::vector<float> block;
    block.reserve(static_cast<std::size_t>(k * k));
    for (index_t y = 0; y < h; ++y)
      for (index_t x = 0; x < w; ++x) {
        block.clear();
        for (index_t v = y * k; v < (y + 1) * k; ++v)
          for (index_t u = x * k; u < (x + 1) * k; ++u)
            if (has_depth(depth(u, v))) block.push_back(depth(u, v));
        float z = 0.0f;
        if (!block.empty()) {
          const auto mid = block.begin() + static_cast<std::ptrdiff_t>((block.size() - 1) / 2);
          std::nth_element(block.begin(), mid, block.end());
          z = *mid;
        }
        work_depth_(y, x) = z;
      }
    return view(work_depth_);
  }

  static double farthest_joint(const upper_body_pose& pose) {
    double farthest = 0;
    for (const auto& j : pose.joints()) farthest = std::max(farthest, j.z());
    return farthest;
  }

  double foreground_threshold(image_view<const float> depth,
                              const std::optional<upper_body_pose>& prev) const {
    if (prev) {
      const double farthest = farthest_joint(*prev);
      if (farthest > 0) return farthest + options_.foreground_margin;
    }
    std::vector<float> valid;
    valid.reserve(static_cast<std::size_t>(depth.size()));
    for (index_t y = 0; y < depth.height(); ++y)
      for (index_t x = 0; x < depth.width(); ++x)
        if (has_depth(depth(x, y))) valid.push_back(depth(x, y));
    if (valid.empty()) return options_.likelihood.max_depth;
    const auto k =
        std::min(valid.size() - 1, static_cast<std::size_t>(options_.initial_depth_quantile *
                                                            static_cast<double>(valid.size())));
    std::nth_element(valid.begin(), valid.begin() + static_cast<std::ptrdiff_t>(k), valid.end());
    return static_cast<double>(valid[k]) + options_.initial_foreground_margin +
           0.5 * shape_.torso_width;
  }

  image<float> cut_lower_body(image_view<const float> depth, const upper_body_pose& pose) const {
    return articulate::cut_lower_body(depth, work_camera_, pose, shape_, cut_margin_);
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
    return translated(p, shift);
  }

  /// The pose moved rigidly by `shift` (the offsets and shoulder line are relative).
  static upper_body_pose translated(upper_body_pose p, const Eigen::Vector3d& shift) {
    p.lower_neck += shift;
    p.elbow_l += shift;
    p.elbow_r += shift;
    p.hand_l += shift;
    p.hand_r += shift;
    return p;
  }

  /// The start of initialisation chain k of n: `pose` (chain 0), or its arms swung
  /// straight up k/n of the way from hanging to overhead. Reason: chains that all start
  /// with hanging arms share one arm mode, and raised arms are far from it.
  upper_body_pose initial_start(const upper_body_pose& pose, std::size_t k, std::size_t n) const {
    if (k == 0) return pose;
    return with_arms_swung(pose, shape_,
                           std::numbers::pi * static_cast<double>(k) / static_cast<double>(n));
  }

  /// A neutral pose hanging from the detected head: the initialisation without a
  /// manual pose.
  upper_body_pose pose_under_head(const head_candidate& head) const {
    const body_shape& s = shape_;
    const point3d top = head.top_3d(work_camera_) + Eigen::Vector3d(0, 0, 0.5 * s.head_width);
    const upper_body_pose p = neutral_pose(s, top.z());
    return translated(p, top - p.top_head());
  }

  // row_weight: the pixels each scored pixel stands for (the likelihood's row step).
  mh_result<Eigen::VectorXd> run_chain(evaluator_type& evaluator, double row_weight,
                                       const mh_schedule& schedule, const Eigen::VectorXd& from,
                                       const std::shared_ptr<const range_move_data>& data,
                                       random_engine& engine, std::size_t& dirty_pixels) const {
    proposal_mixture<Eigen::VectorXd, random_engine> moves;
    policies_.moves.add_moves(moves, data);

    const body_shape& shape = shape_;
    bool pending_rendered = false;
    // log p(X | I) = -energy + log p_prior (eq. 7.1, 7.3, 7.10), the energy summed over
    // the sampled rows and weighed by the row step; impossible poses are rejected before
    // rendering.
    auto target = [&](const Eigen::VectorXd& x) {
      const upper_body_pose pose = from_vector(x);
      const double lp = prior().log_prior(pose, work_camera_);
      pending_rendered = false;
      if (!std::isfinite(lp) || !x.allFinite()) return -std::numeric_limits<double>::infinity();
      pending_rendered = true;
      const auto r = evaluator.propose_result(upper_body{pose, shape});
      dirty_pixels += static_cast<std::size_t>(r.pixels);
      return -row_weight * r.energy + lp;
    };
    auto observer = [&](const mh_step_info<Eigen::VectorXd>& step) {
      if (step.accepted && pending_rendered)
        evaluator.accept();
      else if (step.accepted)
        evaluator.reset(upper_body{from_vector(step.current), shape});
      else
        evaluator.reject();
    };
    evaluator.reset(upper_body{from_vector(from), shape});
    return metropolis_hastings(from, target, moves, schedule, engine, mh_options{}, observer);
  }

  pinhole_camera camera_;       // the frames' camera
  index_t factor_ = 1;          // the working resolution is 1 / factor_ of it
  pinhole_camera work_camera_;  // the camera of the working resolution
  image<float> work_depth_;     // the frame at the working resolution
  range_tracker_options options_;
  body_shape shape_;  // the current shape (shape())
  Policies policies_;
  shape_prior shape_prior_;            // the adult proportions (chapter 8)
  shape_running_mean shape_mean_;      // of the calibration frames' M_t after the burn-in (eq. 8.2)
  shape_running_mean shape_mean_all_;  // of every calibration frame's M_t
  std::size_t settle_frames_ = 0;      // tracked frames towards start_after
  std::size_t shape_frames_ = 0;       // calibration frames run (burn-in included)
  std::size_t frames_after_calibration_ = 0;  // tracked frames since calibration ended
  double cut_margin_ = 0;                     // the lower-body cut's margin on this frame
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
