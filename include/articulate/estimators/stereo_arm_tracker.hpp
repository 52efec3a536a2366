#pragma once
// The chapter-6 stereo arm tracker (Fig. 6.2): per frame,
//   1. the head in the left image, from the head source policy (sec. 6.3.1; the depth
//      head detector by default, a colour head finder when plugged in);
//   2. the head's 3-D position from the depth map (anchor_head, sec. 6.3.1), and the
//      chest's turn about the vertical (measure_torso_yaw; not in the thesis), which
//      the model's shoulder line follows;
//   3. the head/torso box removal, leaving the non-torso points I_nt (remove_torso,
//      sec. 6.3.1, Fig. 6.4);
//   4. the APF's initial particles: the predefined postures on the first frame and every
//      restart.period frames (recombined arm by arm, with the previous frame's best
//      restart_keep of the particles), the previous frame's particles otherwise
//      (sec. 6.3.3), their worst `reseed` replaced by the best arm-wise postures, and
//      hand_proposals.share of them by arms reaching the points farthest from each
//      shoulder (stereo_arm_tracker_hands.hpp; not in the thesis);
//   5. the annealed particle filter (sec. 6.2, Fig. 6.3) over the 11-DOF model of
//      Fig. 6.5, scored by the objective policy (sec. 6.3.2); the best particle of any
//      layer is the frame's pose, the distinct particles of the last layer ranked by
//      score are its candidates (sec. 6.4, Rank N).
// A frame without a head, or with too few depths under it, is "no pose"; the particles
// are kept for the next frame and the frame counter advances (restarts stay every
// restart.period frames; a restart frame without a pose moves its restart to the next
// frame with one).
//
//   stereo_arm_tracker<> tracker(camera);                   // the published configuration
//   const auto r = tracker.track({depth_m, {}}, thread_execution{2});
//   if (r.has_pose()) use(r.joints());
//
// Reproducible: frame k draws from make_stream(options.seed, k), and the APF's results do
// not depend on the execution policy.

#include <articulate/body/stereo_arm_model.hpp>
#include <articulate/core/camera.hpp>
#include <articulate/core/error.hpp>
#include <articulate/core/execution.hpp>
#include <articulate/core/random.hpp>
#include <articulate/detect/non_torso_points.hpp>
#include <articulate/estimators/stereo_arm_tracker_hands.hpp>
#include <articulate/estimators/stereo_arm_tracker_options.hpp>
#include <articulate/estimators/stereo_arm_tracker_policies.hpp>
#include <articulate/estimators/stereo_arm_tracker_result.hpp>
#include <articulate/stochastic/annealed_particle_filter.hpp>
#include <articulate/stochastic/perturbation.hpp>
#include <articulate/stochastic/restart.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numeric>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace articulate {

/// The APF's perturbation for the arm model: with probability jump_probability * 2^-layer
/// per limb, the limb's two angles are drawn afresh, uniformly in the bounds (a limb can
/// flip to another part of its range while the others keep their fit); then Gaussian
/// noise (gaussian_perturbation); then the state clamped into the bounds.
struct stereo_arm_perturbation {
  gaussian_perturbation noise;
  stereo_arm_bounds bounds;
  double jump_probability = 0;

  void validate(Eigen::Index dimension) const { noise.validate(dimension); }

  template <bit_engine G>
  void operator()(stereo_arm_state& s, const perturbation_context& ctx, G& engine) const {
    const double p = jump_probability * std::pow(0.5, static_cast<double>(ctx.layer));
    if (p > 0)
      for (Eigen::Index limb = 0; limb < 4; ++limb) {
        const double u = uniform01(engine);
        if (u >= p) continue;
        const Eigen::Index e = left_upper_elevation + 2 * limb;
        const double elevation = uniform(engine, bounds.lo[e], bounds.hi[e]);
        const double azimuth = uniform(engine, bounds.lo[e + 1], bounds.hi[e + 1]);
        s[e] = elevation;
        s[e + 1] = azimuth;
      }
    noise(s, ctx, engine);
    s = bounds.clamp(s);
  }
};

template <class Policies = stereo_arm_tracker_policies<>>
  requires stereo_arm_tracker_policy_bundle<Policies>
class stereo_arm_tracker {
 public:
  /// Throws invalid_argument naming the option or the camera field.
  explicit stereo_arm_tracker(const pinhole_camera& camera,
                              const stereo_arm_tracker_options& options = {})
    requires std::constructible_from<Policies, const stereo_arm_tracker_options&>
      : stereo_arm_tracker(camera, options, Policies(checked(options))) {}

  stereo_arm_tracker(const pinhole_camera& camera, const stereo_arm_tracker_options& options,
                     Policies policies)
      : camera_(camera), options_(checked(options)), policies_(std::move(policies)) {
    camera_.validate("articulate::stereo_arm_tracker");
    postures_ = policies_.postures(options_);
    require(!postures_.empty(), "articulate::stereo_arm_tracker", "postures",
            "must give at least one posture", postures_.size());
    for (auto& p : postures_) p = options_.bounds.clamp(p);
  }

  [[nodiscard]] const pinhole_camera& camera() const noexcept { return camera_; }
  [[nodiscard]] const stereo_arm_tracker_options& options() const noexcept { return options_; }
  [[nodiscard]] const Policies& policies() const noexcept { return policies_; }
  [[nodiscard]] const std::vector<stereo_arm_state>& postures() const noexcept { return postures_; }
  /// The particles the next frame starts from when it is not a restart frame.
  [[nodiscard]] const std::vector<stereo_arm_state>& particles() const noexcept {
    return particles_;
  }
  /// Frames tracked so far (the next frame's index).
  [[nodiscard]] std::size_t frames() const noexcept { return frame_; }

  /// Forgets the previous frames: the next frame is frame 0 (a restart).
  void reset() {
    frame_ = 0;
    particles_.clear();
    particle_scores_.clear();
    previous_head_.reset();
    restart_pending_ = false;
  }

  /// Tracks one frame. frame.depth_m must have the camera's size, frame.left the
  /// camera's size or be empty (else throws naming "depth_m" or "left").
  template <execution_policy Exec = sequential_execution>
  [[nodiscard]] stereo_arm_frame_result track(const stereo_frame& frame, const Exec& exec = {}) {
    constexpr std::string_view where = "articulate::stereo_arm_tracker::track";
    require(frame.depth_m.width() == camera_.width && frame.depth_m.height() == camera_.height,
            where, "depth_m", "must have the camera's size", [&] {
              return std::to_string(frame.depth_m.width()) + "x" +
                     std::to_string(frame.depth_m.height());
            });
    require(frame.left.empty() ||
                (frame.left.width() == camera_.width && frame.left.height() == camera_.height),
            where, "left", "must be empty or have the camera's size", [&] {
              return std::to_string(frame.left.width()) + "x" + std::to_string(frame.left.height());
            });
    using clock = std::chrono::steady_clock;
    const auto ms = [](clock::time_point a, clock::time_point b) {
      return std::chrono::duration<double, std::milli>(b - a).count();
    };
    stereo_arm_frame_result r;
    r.frame = frame_++;
    random_engine engine = make_stream(options_.seed, r.frame);

    // 1-2. The head, anchored in 3-D (sec. 6.3.1).
    const auto t0 = clock::now();
    const std::optional<head_observation> seen = policies_.heads(frame, camera_, previous_head_);
    if (seen) r.head = anchor_head(frame.depth_m, camera_, *seen, options_.anchor);
    const auto t1 = clock::now();
    r.head_ms = ms(t0, t1);
    if (!seen || !r.head) {
      r.status = seen ? stereo_arm_status::no_depth : stereo_arm_status::no_head;
      if (!seen) previous_head_.reset();
      if (is_restart_frame(r.frame, options_.restart)) restart_pending_ = true;
      return r;
    }
    previous_head_ = r.head->image;
    r.head->torso_yaw =
        measure_torso_yaw(frame.depth_m, camera_, *r.head, options_.box, options_.torso_yaw);

    // 3. The non-torso points I_nt (Fig. 6.4).
    const double radius = options_.objective.radius_px(camera_.width);
    const non_torso_points points =
        remove_torso(frame.depth_m, camera_, *r.head, std::max(1.0, radius), options_.box);
    r.non_torso_points = points.size();
    const auto t2 = clock::now();
    r.points_ms = ms(t1, t2);

    // The objective (sec. 6.3.2) on this frame's points.
    const stereo_objective_frame scored{&points, *r.head, camera_, options_.geometry};
    const Objective& objective = policies_.objective;
    auto log_objective = [&objective, &scored](const stereo_arm_state& s) {
      return static_cast<double>(objective(s, scored));
    };

    // 4. The initial particles (sec. 6.3.3): the postures on a restart frame (arm-wise
    // ranked when arm_wise_postures), with the previous frame's best restart_keep of the
    // particles when there are any; else the previous frame's particles, the worst
    // `reseed` of them replaced by the best arm-wise postures. A restart frame without a
    // pose moves the restart to the next frame with one.
    const bool fresh = particles_.empty();
    r.restarted = is_restart_frame(r.frame, options_.restart) || restart_pending_ || fresh;
    restart_pending_ = false;
    const auto share = [this](double f) {
      return static_cast<std::size_t>(f * static_cast<double>(options_.particles));
    };
    // Reseeding needs at least one particle to replace: share(reseed) == 0 skips it.
    const bool reseeding = !r.restarted && share(options_.reseed) > 0 && options_.arm_wise_postures;
    const std::size_t keep = fresh         ? 0
                             : r.restarted ? share(options_.restart_keep)
                             : reseeding   ? options_.particles - share(options_.reseed)
                                           : 0;
    std::vector<stereo_arm_state> initial;
    if ((r.restarted || reseeding) && options_.arm_wise_postures) {
      initial = arm_wise_postures(options_.particles - keep, log_objective, exec);
      r.evaluations += 2 * postures_.size();
    } else {
      // A restart (moved or not) draws from the postures alone: initial_particles sees
      // no previous set, whatever r.frame is.
      const std::span<const stereo_arm_state> previous =
          r.restarted ? std::span<const stereo_arm_state>{}
                      : std::span<const stereo_arm_state>(particles_);
      initial = initial_particles(r.frame, previous, std::span<const stereo_arm_state>(postures_),
                                  options_.particles - keep, engine, options_.restart);
    }
    if (keep > 0) {
      std::vector<std::size_t> order(particles_.size());
      std::iota(order.begin(), order.end(), std::size_t{0});
      std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return particle_scores_[a] > particle_scores_[b];
      });
      for (std::size_t k = 0; k < keep; ++k) initial.push_back(particles_[order[k % order.size()]]);
    }

    // The data-driven proposals replace the tail of the postures' (or the previous
    // particles') part, never the kept particles.
    const std::size_t proposals =
        std::min(share(options_.hand_proposals.share), initial.size() - keep);
    if (proposals > 0) {
      const stereo_arm_state base =
          fresh ? postures_.front()
                : particles_[static_cast<std::size_t>(
                      std::max_element(particle_scores_.begin(), particle_scores_.end()) -
                      particle_scores_.begin())];
      const std::vector<stereo_arm_state> proposed =
          hand_proposals(base, points, *r.head, proposals, log_objective, exec, r.evaluations);
      std::copy(proposed.begin(), proposed.end(),
                initial.begin() + static_cast<std::ptrdiff_t>(initial.size() - keep - proposals));
    }

    // 5. The APF (Fig. 6.3).
    stereo_arm_perturbation perturb{gaussian_perturbation{}, options_.bounds,
                                    options_.jump_probability};
    perturb.noise.sigma = Eigen::VectorXd::Constant(stereo_arm_dof, options_.angle_sigma);
    perturb.noise.sigma.head(3).setConstant(options_.length_sigma);
    perturb.noise.coordinate_probability = options_.coordinate_probability;
    apf_options apf_o;
    apf_o.layers = fresh ? options_.initial_layers : options_.layers;
    const auto apf = make_annealed_particle_filter(log_objective, perturb, apf_o);
    std::vector<stereo_arm_state> last;
    std::vector<double> last_scores;
    auto observe = [&](const apf_layer_info<stereo_arm_state>& info) {
      if (info.layer + 1 != apf_o.layers || options_.top_candidates <= 1) return;
      last.assign(info.perturbed.begin(), info.perturbed.end());
      last_scores.assign(info.log_objective.begin(), info.log_objective.end());
    };
    apf_result<stereo_arm_state> run = apf.run(std::move(initial), engine, exec, observe);
    r.evaluations += run.evaluations;
    r.layers = run.layers;
    particles_ = std::move(run.particles);
    particle_scores_ = std::move(run.log_objective);
    r.apf_ms = ms(t2, clock::now());

    r.status = stereo_arm_status::tracking;
    r.best = candidate(run.best_state, run.status == apf_status::ok ? run.best_log_objective : 0.0,
                       *r.head);
    r.top.push_back(r.best);
    if (options_.top_candidates > 1) {
      std::vector<std::size_t> order(last.size());
      std::iota(order.begin(), order.end(), std::size_t{0});
      std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return last_scores[a] > last_scores[b];
      });
      for (const std::size_t k : order) {
        if (r.top.size() >= options_.top_candidates) break;
        const bool seen_before = std::any_of(r.top.begin(), r.top.end(),
                                             [&](const auto& c) { return c.state == last[k]; });
        if (!seen_before && std::isfinite(last_scores[k]))
          r.top.push_back(candidate(last[k], last_scores[k], *r.head));
      }
    }
    return r;
  }

 private:
  using Objective = typename Policies::objective_policy;

  /// The postures recombined arm by arm: each posture's left arm is scored with posture
  /// 0's right arm, and its right arm with posture 0's left; particle k takes the lengths
  /// of posture k, the k-th best left arm and the k-th best right arm (ties by posture
  /// order), cycling when count exceeds the postures.
  template <class LogObjective, execution_policy Exec>
  [[nodiscard]] std::vector<stereo_arm_state> arm_wise_postures(std::size_t count,
                                                                const LogObjective& f,
                                                                const Exec& exec) const {
    const std::size_t m = postures_.size();
    std::vector<double> left(m), right(m);
    const stereo_arm_state& base = postures_.front();
    exec.for_each_index(2 * m, [&](std::size_t i) {
      stereo_arm_state s = base;
      const std::size_t k = i % m;
      const Eigen::Index from = i < m ? left_upper_elevation : right_upper_elevation;
      s.segment<4>(from) = postures_[k].template segment<4>(from);
      const double v = f(std::as_const(s));
      (i < m ? left : right)[k] = std::isfinite(v) ? v : -std::numeric_limits<double>::infinity();
    });
    const auto ranked = [m](const std::vector<double>& score) {
      std::vector<std::size_t> order(m);
      std::iota(order.begin(), order.end(), std::size_t{0});
      std::stable_sort(order.begin(), order.end(),
                       [&](std::size_t a, std::size_t b) { return score[a] > score[b]; });
      return order;
    };
    const std::vector<std::size_t> best_left = ranked(left), best_right = ranked(right);
    std::vector<stereo_arm_state> out;
    out.reserve(count);
    for (std::size_t k = 0; k < count; ++k) {
      stereo_arm_state s = postures_[k % m];
      s.segment<4>(left_upper_elevation) =
          postures_[best_left[k % m]].template segment<4>(left_upper_elevation);
      s.segment<4>(right_upper_elevation) =
          postures_[best_right[k % m]].template segment<4>(right_upper_elevation);
      out.push_back(s);
    }
    return out;
  }

  /// `count` states from the hand candidates (stereo_hand_proposal_options): each arm's
  /// candidates (extremal_hand_points from the shoulders of `base`) through stereo_arm_ik
  /// at every swivel, clamped into the bounds, and base's own arm, each scored with base's
  /// other arm and ranked (ties by candidate order, base's arm first); state k takes base's
  /// lengths, the k-th best left arm and the k-th best right arm, cycling.
  template <class LogObjective, execution_policy Exec>
  [[nodiscard]] std::vector<stereo_arm_state> hand_proposals(
      const stereo_arm_state& base, const non_torso_points& points, const head_anchor& head,
      std::size_t count, const LogObjective& f, const Exec& exec, std::size_t& evaluations) const {
    const stereo_hand_proposal_options& o = options_.hand_proposals;
    const joint_positions j =
        stereo_arm_joints(base, head.centre, options_.geometry, head.torso_yaw);
    std::array<std::vector<stereo_arm_state>, 2> arms;
    std::array<std::vector<double>, 2> scores;
    for (int arm = 0; arm < 2; ++arm) {
      const double side = arm == 0 ? 1.0 : -1.0;
      const Eigen::Index from = arm == 0 ? left_upper_elevation : right_upper_elevation;
      const point3d shoulder = j[index_of(arm == 0 ? joint::shoulder_l : joint::shoulder_r)];
      arms[arm].push_back(base);
      for (const point3d& hand :
           extremal_hand_points(points, camera_, shoulder, head.centre.x(), side, o))
        for (std::size_t k = 0; k < o.swivels; ++k) {
          stereo_arm_state s = base;
          s.segment<4>(from) = stereo_arm_ik(shoulder, hand, base[upper_arm_length],
                                             base[forearm_length], side, k, o.swivels);
          arms[arm].push_back(options_.bounds.clamp(s));
        }
      scores[arm].resize(arms[arm].size());
    }
    const std::size_t nl = arms[0].size(), nr = arms[1].size();
    exec.for_each_index(nl + nr, [&](std::size_t i) {
      const stereo_arm_state& s = i < nl ? arms[0][i] : arms[1][i - nl];
      const double v = f(s);
      (i < nl ? scores[0][i] : scores[1][i - nl]) =
          std::isfinite(v) ? v : -std::numeric_limits<double>::infinity();
    });
    evaluations += nl + nr;
    std::array<std::vector<std::size_t>, 2> ranked;
    for (int arm = 0; arm < 2; ++arm) {
      ranked[arm].resize(arms[arm].size());
      std::iota(ranked[arm].begin(), ranked[arm].end(), std::size_t{0});
      std::stable_sort(ranked[arm].begin(), ranked[arm].end(), [&](std::size_t a, std::size_t b) {
        return scores[arm][a] > scores[arm][b];
      });
    }
    std::vector<stereo_arm_state> out;
    out.reserve(count);
    for (std::size_t k = 0; k < count; ++k) {
      stereo_arm_state s = base;
      s.segment<4>(left_upper_elevation) =
          arms[0][ranked[0][k % nl]].template segment<4>(left_upper_elevation);
      s.segment<4>(right_upper_elevation) =
          arms[1][ranked[1][k % nr]].template segment<4>(right_upper_elevation);
      out.push_back(s);
    }
    return out;
  }

  static const stereo_arm_tracker_options& checked(const stereo_arm_tracker_options& o) {
    o.validate();
    return o;
  }

  [[nodiscard]] stereo_arm_candidate candidate(const stereo_arm_state& s, double score,
                                               const head_anchor& head) const {
    return stereo_arm_candidate{
        s, score, stereo_arm_joints(s, head.centre, options_.geometry, head.torso_yaw)};
  }

  pinhole_camera camera_;
  stereo_arm_tracker_options options_;
  Policies policies_;
  std::vector<stereo_arm_state> postures_;
  std::vector<stereo_arm_state> particles_;
  std::vector<double> particle_scores_;  ///< the objective of each of particles_
  std::optional<head_observation> previous_head_;
  std::size_t frame_ = 0;
  bool restart_pending_ = false;  ///< a restart frame had no pose: the next pose restarts
};

}  // namespace articulate
