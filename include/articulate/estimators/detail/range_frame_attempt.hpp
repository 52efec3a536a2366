#pragma once
// One attempt of the range tracker at a frame (Fig. 7.3, sec. 7.3.5): the frame measured,
// head candidates, the schedule's first step on every chain, the arm candidates with the
// head and torso removed, the rest of the schedule, the best chain's pose. The tracker
// (range_tracker.hpp) decides which attempts a frame gets and what it keeps; this header
// holds the attempt and its helpers, which read the tracker's state only through their
// arguments.

#include <articulate/body/upper_body.hpp>
#include <articulate/core/camera.hpp>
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
#include <articulate/render/depth_conversion.hpp>
#include <articulate/stochastic/metropolis_hastings.hpp>
#include <articulate/stochastic/schedule.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <utility>
#include <vector>

namespace articulate::detail {

using range_clock = std::chrono::steady_clock;

[[nodiscard]] inline double range_ms(range_clock::time_point a, range_clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}
[[nodiscard]] inline Eigen::VectorXd range_to_vector(const upper_body_pose& p) {
  return Eigen::VectorXd(to_parameters(p));
}
[[nodiscard]] inline upper_body_pose range_from_vector(const Eigen::VectorXd& v) {
  return from_parameters(upper_body_parameters(v));
}

/// The largest joint depth of `pose` (metres; 0 for a pose behind the camera).
[[nodiscard]] inline double farthest_joint(const upper_body_pose& pose) {
  double farthest = 0;
  for (const auto& j : pose.joints()) farthest = std::max(farthest, j.z());
  return farthest;
}

/// The pose moved rigidly by `shift` (the offsets and shoulder line are relative).
[[nodiscard]] inline upper_body_pose translated(upper_body_pose p, const Eigen::Vector3d& shift) {
  p.lower_neck += shift;
  p.elbow_l += shift;
  p.elbow_r += shift;
  p.hand_l += shift;
  p.hand_r += shift;
  return p;
}

/// `depth` at 1/k of its resolution (`w` x `h`) into `out`: each k x k block's median
/// measured depth (the lower median; 0 = none), so holes and flying pixels at edges do
/// not leak in and the block's position is its centre.
inline image_view<const float> downsample_median(image_view<const float> depth, index_t k,
                                                 index_t w, index_t h, image<float>& out) {
  out.resize(h, w);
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
      out(y, x) = z;
    }
  return view(out);
}

/// D_max of the frame (sec. 7.3.1, following the subject): the previous pose's farthest
/// joint plus options.foreground_margin, or without one the initial_depth_quantile of
/// the measured depths plus initial_foreground_margin and half the torso width.
[[nodiscard]] inline double foreground_threshold(image_view<const float> depth,
                                                 const std::optional<upper_body_pose>& prev,
                                                 const range_tracker_options& options,
                                                 const body_shape& shape) {
  if (prev) {
    const double farthest = farthest_joint(*prev);
    if (farthest > 0) return farthest + options.foreground_margin;
  }
  std::vector<float> valid;
  valid.reserve(static_cast<std::size_t>(depth.size()));
  for (index_t y = 0; y < depth.height(); ++y)
    for (index_t x = 0; x < depth.width(); ++x)
      if (has_depth(depth(x, y))) valid.push_back(depth(x, y));
  if (valid.empty()) return options.likelihood.max_depth;
  const auto k = std::min(
      valid.size() - 1,
      static_cast<std::size_t>(options.initial_depth_quantile * static_cast<double>(valid.size())));
  std::nth_element(valid.begin(), valid.begin() + static_cast<std::ptrdiff_t>(k), valid.end());
  return static_cast<double>(valid[k]) + options.initial_foreground_margin +
         0.5 * shape.torso_width;
}

/// The start of initialisation chain k of n: `pose` (chain 0), or its arms swung
/// straight up k/n of the way from hanging to overhead. Reason: chains that all start
/// with hanging arms share one arm mode, and raised arms are far from it.
[[nodiscard]] inline upper_body_pose initial_start(const upper_body_pose& pose,
                                                   const body_shape& shape, std::size_t k,
                                                   std::size_t n) {
  if (k == 0) return pose;
  return with_arms_swung(pose, shape,
                         std::numbers::pi * static_cast<double>(k) / static_cast<double>(n));
}

/// A neutral pose hanging from the detected head: the initialisation without a manual
/// pose.
[[nodiscard]] inline upper_body_pose pose_under_head(const head_candidate& head,
                                                     const pinhole_camera& camera,
                                                     const body_shape& s) {
  const point3d top = head.top_3d(camera) + Eigen::Vector3d(0, 0, 0.5 * s.head_width);
  const upper_body_pose p = neutral_pose(s, top.z());
  return translated(p, top - p.top_head());
}

/// Step 4 of Fig. 7.3: the hand candidates and the forearm candidates (from the hands and
/// fitted cylinders) of `features` with the head and torso of `ht` removed; the counts go
/// into `result`.
[[nodiscard]] inline std::vector<forearm_candidate> arm_candidates(
    const depth_features& features, const pinhole_camera& camera, const upper_body_pose& ht,
    const body_shape& shape, const range_tracker_options& options, range_frame_result& result) {
  image<std::uint8_t> torso = image<std::uint8_t>::Zero(camera.height, camera.width);
  mark_cylinder_pixels(features, ht.lower_neck, ht.pelvis(),
                       torso_section_seen(ht, shape).half_width, 0.04, torso);
  mark_cylinder_pixels(features, ht.top_head(), ht.lower_neck, 0.5 * shape.head_width, 0.04, torso);
  const auto hands = detect_hands(features, options.hands, &torso);
  forearm_detector_options fa = options.forearms;
  fa.forearm_length = shape.forearm_length;
  fa.forearm_width = shape.forearm_width;
  std::vector<forearm_candidate> forearms = forearms_from_hands(features, hands, fa);
  const auto fitted = fit_forearm_cylinders(features, fa, &torso);
  forearms.insert(forearms.end(), fitted.begin(), fitted.end());
  result.hand_candidates = hands.size();
  result.forearm_candidates = forearms.size();
  return forearms;
}

/// One Metropolis-Hastings chain of the tracker from `from` under `schedule`: the target
/// log p(X | I) = -energy + log p_prior (eq. 7.1, 7.3, 7.10), the energy of `evaluator`
/// (rendering `shape`) summed over the sampled rows and weighed by `row_weight` (the
/// pixels each scored pixel stands for); impossible poses are rejected before rendering.
/// The moves are those `moves` adds for `data`; the pixels rendered go into
/// `dirty_pixels`. A step ends after `patience` iterations without a new best (0: never;
/// mh_options::patience).
template <class Evaluator, class Prior, class Moves>
mh_result<Eigen::VectorXd> run_range_chain(Evaluator& evaluator, double row_weight,
                                           const mh_schedule& schedule, const Eigen::VectorXd& from,
                                           const std::shared_ptr<const range_move_data>& data,
                                           random_engine& engine, std::size_t& dirty_pixels,
                                           const Prior& prior, const Moves& moves_policy,
                                           const pinhole_camera& camera, const body_shape& shape,
                                           std::size_t patience) {
  proposal_mixture<Eigen::VectorXd, random_engine> moves;
  moves_policy.add_moves(moves, data);

  bool pending_rendered = false;
  auto target = [&](const Eigen::VectorXd& x) {
    const upper_body_pose pose = range_from_vector(x);
    const double lp = prior.log_prior(pose, camera);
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
      evaluator.reset(upper_body{range_from_vector(step.current), shape});
    else
      evaluator.reject();
  };
  evaluator.reset(upper_body{range_from_vector(from), shape});
  mh_options mh;
  mh.patience = patience;
  return metropolis_hastings(from, target, moves, schedule, engine, mh, observer);
}

/// One attempt at a frame (Fig. 7.3) and what scoring a pose against it needs.
template <class Likelihood>
struct range_frame_attempt {
  range_frame_result result;
  index_t foreground_pixels = 0;  ///< of the frame's measurement (D_max, lower body cut)
  image<float> upper;  ///< the frame with the lower body cut away (empty: none), kept for a
                       ///< likelihood that views it
  std::optional<Likelihood> likelihood;
  index_t row_step = 1;  ///< the rows the likelihood scores (camera.sampled_rows)
};

/// What an attempt reads of the tracker: its policies, working camera, options, current
/// shape, the lower-body cut's margin and the two schedules (tracked, initialisation).
template <class Policies>
struct range_attempt_setup {
  const Policies& policies;
  const pinhole_camera& camera;  ///< at the working resolution
  const range_tracker_options& options;
  const body_shape& shape;
  double cut_margin;
  const mh_schedule& schedule;
  const mh_schedule& initial_schedule;
};

/// The frame `depth` (at the working resolution) tracked from `prev` when it holds a pose
/// (the chains starting from `predicted`), else initialised from its detections; random
/// streams of phases `phase` and `phase + 1` of `frame`: chain c of phase k draws from
/// make_stream(options.seed, (frame * 4 + k) * 64 + c). `exec` runs the chains.
template <class Evaluator, class Likelihood, class Policies, class Exec>
range_frame_attempt<Likelihood> attempt_range_frame(const range_attempt_setup<Policies>& s,
                                                    image_view<const float> depth,
                                                    const std::optional<upper_body_pose>& prev,
                                                    const upper_body_pose& predicted,
                                                    std::uint64_t frame, std::uint64_t phase,
                                                    range_clock::time_point t0, const Exec& exec) {
  const range_tracker_options& options = s.options;
  const pinhole_camera& camera = s.camera;
  const body_shape& shape = s.shape;
  range_frame_attempt<Likelihood> out;
  range_frame_result& result = out.result;
  const auto cut = [&](const upper_body_pose& pose) {
    return cut_lower_body(depth, camera, pose, shape, s.cut_margin);
  };

  // D_max follows the subject (options.foreground_margin; sec. 7.3.1 uses a fixed one).
  result.max_depth = foreground_threshold(depth, prev, options, shape);
  depth_features_options fo;
  fo.max_depth = result.max_depth;
  fo.canny = options.depth_edges;
  image<float>& upper = out.upper;  // the frame with the lower body cut away, once a start is known
  if (prev) upper = cut(*prev);
  depth_features features =
      compute_depth_features(upper.size() ? image_view<const float>(upper) : depth, camera, fo);
  const auto t1 = range_clock::now();
  const double min_pixels =
      options.min_foreground_fraction * static_cast<double>(camera.width * camera.height);
  if (static_cast<double>(features.foreground_pixels) < std::max(1.0, min_pixels)) {
    result.timing.detect_ms = range_ms(t0, t1);
    return out;  // no pose; the previous pose is kept for the next frame
  }

  auto data = std::make_shared<range_move_data>();
  data->features = &features;
  data->shape = shape;
  data->options = options.moves;
  head_detector_options ho = options.heads;
  ho.head_width = shape.head_width;
  ho.head_height = 0.9 * shape.head_length;
  data->heads = detect_heads(features, ho);
  result.head_candidates = data->heads.size();
  const auto t2 = range_clock::now();

  // The start: the previous pose, or a neutral pose under the best head candidate.
  upper_body_pose start;
  if (prev) {
    start = predicted;
    data->previous = range_to_vector(*prev);
  } else if (!data->heads.empty()) {
    // Initialisation: now that a body is placed, D_max follows it as in tracking (the
    // frame-wide guess can lie behind a near wall and make the wall foreground), and the
    // lower body is cut; the features and heads are measured again with both.
    start = pose_under_head(data->heads.front(), camera, shape);
    result.max_depth =
        std::min(result.max_depth, farthest_joint(start) + options.foreground_margin);
    fo.max_depth = result.max_depth;
    upper = cut(start);
    features =
        compute_depth_features(upper.size() ? image_view<const float>(upper) : depth, camera, fo);
    data->heads = detect_heads(features, ho);
    result.head_candidates = data->heads.size();
  } else {
    result.timing.detect_ms = range_ms(t0, t2);
    return out;
  }

  const index_t step = prev ? options.likelihood_row_step : options.initial_likelihood_row_step;
  const index_t row_step = step > camera.height ? 1 : step;  // fewer rows than the step: every row
  const pinhole_camera score_camera = camera.sampled_rows(row_step);
  const Likelihood likelihood = s.policies.likelihood(
      upper.size() ? image_view<const float>(upper) : depth, camera, result.max_depth, row_step);

  // Step 3: head and torso before the forearm detectors (Fig. 7.3).
  const mh_schedule& frame_schedule = prev ? s.schedule : s.initial_schedule;
  const std::size_t chains =
      prev ? options.chains : std::max(options.chains, options.initial_chains);
  mh_schedule first = frame_schedule;
  first.steps.resize(1);
  mh_schedule rest = frame_schedule;
  rest.steps.erase(rest.steps.begin());
  double mcmc_ms = 0, detect_ms = range_ms(t0, t1) + range_ms(t1, t2);
  std::size_t evaluations = 0, accepted = 0, iterations = 0;
  std::vector<std::size_t> chain_pixels(chains, 0);

  // Chain c runs `schedule` from from[c]; returns every chain's result and the best one's index.
  auto run = [&](const mh_schedule& schedule, const std::vector<Eigen::VectorXd>& from,
                 std::uint64_t stage) {
    std::vector<mh_result<Eigen::VectorXd>> results(chains);
    std::vector<std::optional<Evaluator>> evaluators(chains);
    exec.for_each_index(chains, [&](std::size_t c) {
      evaluators[c].emplace(score_camera, likelihood, s.policies.renderer);
      random_engine engine = make_stream(options.seed, (frame * 4 + stage) * 64 + c);
      results[c] =
          run_range_chain(*evaluators[c], static_cast<double>(row_step), schedule, from[c], data,
                          engine, chain_pixels[c], s.policies.prior, s.policies.moves, camera,
                          shape, static_cast<std::size_t>(options.step_patience));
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
  const auto m0 = range_clock::now();
  std::vector<Eigen::VectorXd> starts(chains);
  for (std::size_t c = 0; c < chains; ++c)
    starts[c] = range_to_vector(prev ? start : initial_start(start, shape, c, chains));
  auto [head_torso, best_head_torso] = run(first, starts, phase);
  const auto m1 = range_clock::now();
  mcmc_ms += range_ms(m0, m1);

  // Step 4: forearm candidates with the head and torso of the best estimate removed.
  const upper_body_pose ht = range_from_vector(head_torso[best_head_torso].best_state);
  data->forearms = arm_candidates(features, camera, ht, shape, options, result);
  const auto m2 = range_clock::now();
  detect_ms += range_ms(m1, m2);

  // Step 5: the rest of the schedule, each chain going on from its own state.
  for (std::size_t c = 0; c < chains; ++c) starts[c] = head_torso[c].best_state;
  const auto [results, best] = run(rest, starts, phase + 1);
  const auto& final_result = results[best];
  const auto m3 = range_clock::now();
  mcmc_ms += range_ms(m2, m3);

  result.pose = range_from_vector(final_result.best_state);
  result.log_posterior = final_result.best_log_target;
  result.energy = -(final_result.best_log_target - s.policies.prior.log_prior(result.pose, camera));
  result.evaluations = evaluations;
  for (const std::size_t px : chain_pixels) result.dirty_pixels += px;
  result.acceptance_rate =
      iterations ? static_cast<double>(accepted) / static_cast<double>(iterations) : 0.0;
  result.timing.detect_ms = detect_ms;
  result.timing.mcmc_ms = mcmc_ms;
  result.timing.other_ms = range_ms(t0, m3) - detect_ms - mcmc_ms;
  if (std::isfinite(result.log_posterior)) result.status = range_status::tracking;
  out.foreground_pixels = features.foreground_pixels;
  out.likelihood.emplace(likelihood);
  out.row_step = row_step;
  return out;
}

}  // namespace articulate::detail
