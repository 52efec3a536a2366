#pragma once
// Per-subject shape estimation (chapter 8, sec. 8.2, eq. 8.1-8.2): the building blocks the
// range tracker (range_tracker.hpp, shape_estimation_options) runs on its calibration
// frames, usable on their own.
//
// The shape vector M = [W, L] is a body_shape: the widths W (head, torso, upper arm,
// forearm cylinders; torso_depth follows torso_width at the starting shape's ratio) and the
// lengths L (head, torso, shoulder width, upper arm, forearm, shoulder drop). Each frame t
// gives an estimate M_t:
//   - W_t: the widths sampled by Metropolis-Hastings with the frame's pose X_t held fixed,
//     under p(W | X_t, I_t) ~ p_obs(I_t | X_t, W) p(W) (eq. 7.3 and shape_prior.hpp):
//     the mean of the chain's states after its first half (a posterior-mean estimate);
//   - L_t: the limb lengths measured on the frame's pose X_t (measured_lengths()), the
//     pose having been sampled under a limb-length prior (eq. 7.11) widened and centred
//     on the running estimate, so that the data move the lengths.
// With independent Gaussians p(M_t | M) of a common variance (eq. 8.2), the maximum-
// likelihood M is the sample mean of the M_t: shape_running_mean. With Laplace densities
// instead, whose exponential tails admit the odd frame far off (a limb lost), it is the
// per-field median: shape_running_median, the estimate the range tracker keeps. The
// estimate is kept inside the adult-proportions prior (shape_prior::clamp), and so is each
// M_t before it joins.
//
// The width chain (run_width_chain) has two moves, each changing one width:
//   - random walk: w_k' = w_k + N(0, (step s_k)^2), s_k the k-th width of the chain's
//     reference shape (fixed for the chain): symmetric, log q-ratio 0;
//   - redraw: w_k' ~ N(r_k, (2 step r_k)^2), r_k the reference width, independent of
//     the current state: an independence proposal, whose log q-ratio
//     log N(w_k; r_k, .) - log N(w_k'; r_k, .) is exact.
// Both are reversible with exact Hastings ratios, so the chain has p(W | X_t, I_t) as its
// stationary distribution (tests/estimators/test_shape_estimation.cpp checks it on a toy
// target of known mean and variance).

#include <articulate/body/shape_prior.hpp>
#include <articulate/body/upper_body.hpp>
#include <articulate/core/error.hpp>
#include <articulate/core/random.hpp>
#include <articulate/stochastic/metropolis_hastings.hpp>
#include <articulate/stochastic/proposal.hpp>
#include <articulate/stochastic/schedule.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <string_view>
#include <utility>
#include <vector>

namespace articulate {

/// `base` with the lengths measured on `pose`: head_length |top_head - lower_neck|,
/// torso_length |pelvis - lower_neck|, shoulder_width w, upper_arm_length and
/// forearm_length the means of the two sides, shoulder_drop d (clamped to
/// [0, torso_length)). The widths are base's. Metres.
/// Throws articulate::invalid_argument naming the parameter for a non-finite pose.
[[nodiscard]] inline body_shape measured_lengths(const upper_body_pose& pose, body_shape base) {
  pose.validate("articulate::measured_lengths");
  const auto [sl, sr] = pose.shoulders();
  base.head_length = pose.head_offset.norm();
  base.torso_length = pose.pelvis_offset.norm();
  base.shoulder_width = pose.shoulder_separation;
  base.upper_arm_length = 0.5 * ((pose.elbow_l - sl).norm() + (pose.elbow_r - sr).norm());
  base.forearm_length =
      0.5 * ((pose.hand_l - pose.elbow_l).norm() + (pose.hand_r - pose.elbow_r).norm());
  base.shoulder_drop = std::clamp(pose.shoulder_drop, 0.0, 0.999 * base.torso_length);
  return base;
}

/// The upper-arm and forearm lengths a pose shows, for a frame's M_t: the means over the two
/// arms of what each arm shows. An arm whose elbow is bent by at least `min_elbow_bend` (the
/// angle between its upper arm and forearm directions, 0 = straight) shows both lengths, its
/// |elbow - shoulder| and |hand - elbow|. A straighter arm shows its total length
/// |elbow - shoulder| + |hand - elbow| only: the image of a straight arm is the same wherever
/// its elbow lies along it, so the fitted elbow's place says nothing, and the total is split
/// with the fraction `upper_share` going to the upper arm (range_shape_calibration gives the
/// adult-proportions prior's split, body/shape_prior.hpp).
/// min_elbow_bend: radians, range [0, pi]; 0 = every arm's lengths as fitted.
/// upper_share: dimensionless, range (0, 1).
/// Returns {upper_arm_length, forearm_length}, metres. Throws articulate::invalid_argument
/// naming the parameter for a non-finite pose or either number outside its range.
[[nodiscard]] inline std::pair<double, double> measured_arm_lengths(const upper_body_pose& pose,
                                                                    double min_elbow_bend,
                                                                    double upper_share) {
  constexpr std::string_view where = "articulate::measured_arm_lengths";
  pose.validate(where);
  require(
      std::isfinite(min_elbow_bend) && min_elbow_bend >= 0 && min_elbow_bend <= std::numbers::pi,
      where, "min_elbow_bend", "must be in [0, pi]", min_elbow_bend);
  require(std::isfinite(upper_share) && upper_share > 0 && upper_share < 1, where, "upper_share",
          "must be in (0, 1)", upper_share);
  const auto [sl, sr] = pose.shoulders();
  const auto arm = [&](const Eigen::Vector3d& shoulder, const Eigen::Vector3d& elbow,
                       const Eigen::Vector3d& hand) {
    const Eigen::Vector3d u = elbow - shoulder, f = hand - elbow;
    const double a = u.norm(), b = f.norm();
    if (!(min_elbow_bend > 0)) return std::pair{a, b};
    const double n = a * b;
    const double bend = n > 0 ? std::acos(std::clamp(u.dot(f) / n, -1.0, 1.0)) : 0.0;
    if (bend >= min_elbow_bend) return std::pair{a, b};
    const double total = a + b;
    return std::pair{upper_share * total, total - upper_share * total};
  };
  const auto [al, bl] = arm(sl, pose.elbow_l, pose.hand_l);
  const auto [ar, br] = arm(sr, pose.elbow_r, pose.hand_r);
  return {0.5 * (al + ar), 0.5 * (bl + br)};
}

namespace detail {
// body_shape's eleven fields in a fixed order, for per-field statistics.
inline constexpr std::size_t shape_field_count = 11;
inline std::array<double, shape_field_count> shape_to_array(const body_shape& s) {
  return {s.head_width,       s.torso_width,    s.torso_depth,  s.upper_arm_width,
          s.forearm_width,    s.head_length,    s.torso_length, s.shoulder_width,
          s.upper_arm_length, s.forearm_length, s.shoulder_drop};
}
inline body_shape shape_from_array(const std::array<double, shape_field_count>& v) {
  body_shape s;
  s.head_width = v[0];
  s.torso_width = v[1];
  s.torso_depth = v[2];
  s.upper_arm_width = v[3];
  s.forearm_width = v[4];
  s.head_length = v[5];
  s.torso_length = v[6];
  s.shoulder_width = v[7];
  s.upper_arm_length = v[8];
  s.forearm_length = v[9];
  s.shoulder_drop = v[10];
  return s;
}
}  // namespace detail

/// The sample mean of per-frame shape estimates (eq. 8.2's maximum-likelihood M), every
/// field of body_shape averaged.
class shape_running_mean {
 public:
  /// Adds M_t. Throws articulate::invalid_argument naming the field for an invalid shape.
  void add(const body_shape& m) {
    m.validate("articulate::shape_running_mean::add");
    const auto v = detail::shape_to_array(m);
    for (std::size_t k = 0; k < v.size(); ++k) sum_[k] += v[k];
    ++count_;
  }
  /// Frames added so far.
  [[nodiscard]] std::size_t count() const noexcept { return count_; }
  /// The mean of the added shapes; `none` when nothing was added.
  [[nodiscard]] body_shape mean(const body_shape& none = {}) const {
    if (count_ == 0) return none;
    std::array<double, field_count> v{};
    for (std::size_t k = 0; k < v.size(); ++k) v[k] = sum_[k] / static_cast<double>(count_);
    return detail::shape_from_array(v);
  }
  void clear() noexcept { *this = shape_running_mean{}; }

 private:
  static constexpr std::size_t field_count = detail::shape_field_count;
  std::array<double, field_count> sum_{};
  std::size_t count_ = 0;
};

/// The per-field median of per-frame shape estimates: the maximum-likelihood M of eq. 8.2
/// when p(M_t | M) is a Laplace density (an exponential tail in |M_t - M|) instead of a
/// Gaussian. Reason: a frame whose pose lost a limb (an arm stretched to clutter, an elbow
/// on the torso) gives an M_t far off in one or two fields; the mean moves by its error
/// over the frame count, the median not at all while such frames are under half. With an
/// even count the two middle values are averaged, so two frames give their mean.
class shape_running_median {
 public:
  /// Adds M_t. Throws articulate::invalid_argument naming the field for an invalid shape.
  void add(const body_shape& m) {
    m.validate("articulate::shape_running_median::add");
    frames_.push_back(detail::shape_to_array(m));
  }
  /// Frames added so far.
  [[nodiscard]] std::size_t count() const noexcept { return frames_.size(); }
  /// The per-field median of the added shapes; `none` when nothing was added.
  [[nodiscard]] body_shape median(const body_shape& none = {}) const {
    if (frames_.empty()) return none;
    std::array<double, field_count> v{};
    std::vector<double> column(frames_.size());
    const std::size_t n = frames_.size(), half = n / 2;
    for (std::size_t k = 0; k < v.size(); ++k) {
      for (std::size_t i = 0; i < n; ++i) column[i] = frames_[i][k];
      std::nth_element(column.begin(), column.begin() + static_cast<std::ptrdiff_t>(half),
                       column.end());
      const double upper = column[half];
      if (n % 2 == 1) {
        v[k] = upper;
      } else {
        const double lower =
            *std::max_element(column.begin(), column.begin() + static_cast<std::ptrdiff_t>(half));
        v[k] = 0.5 * (lower + upper);
      }
    }
    return detail::shape_from_array(v);
  }
  void clear() noexcept { frames_.clear(); }

 private:
  static constexpr std::size_t field_count = detail::shape_field_count;
  std::vector<std::array<double, field_count>> frames_;
};

/// The numbers of a width chain.
struct width_chain_options {
  /// MH iterations. Count, >= 1.
  std::size_t iterations = 120;
  /// Random-walk step as a fraction of the reference width. Dimensionless, (0, 1].
  double step = 0.06;
  /// Probability of the redraw move (the rest are random-walk steps). In [0, 1].
  double redraw_probability = 0.1;

  void validate(std::string_view where = "articulate::width_chain_options") const {
    require(iterations >= 1, where, "iterations", "must be >= 1", iterations);
    require(std::isfinite(step) && step > 0 && step <= 1, where, "step", "must be in (0, 1]", step);
    require(std::isfinite(redraw_probability) && redraw_probability >= 0 && redraw_probability <= 1,
            where, "redraw_probability", "must be in [0, 1]", redraw_probability);
  }
};

/// What a width chain returns: the MH result and the mean of its states after the first
/// half of the iterations (the per-frame estimate W_t).
struct width_chain_result {
  mh_result<Eigen::VectorXd> chain;
  Eigen::VectorXd mean;
};

/// The random-walk move of the header comment on one uniformly chosen width.
struct width_random_walk {
  Eigen::VectorXd sigma;  ///< per width, metres
  template <bit_engine G>
  proposal<Eigen::VectorXd> operator()(const Eigen::VectorXd& x, const move_context&,
                                       G& engine) const {
    proposal<Eigen::VectorXd> p{x, 0.0, change_set::nothing()};
    const auto k = static_cast<index_t>(uniform_index(engine, static_cast<std::size_t>(x.size())));
    p.state[k] += sigma[k] * normal(engine);
    p.changed.add(k);
    return p;
  }
};

/// The redraw move of the header comment on one uniformly chosen width.
struct width_redraw {
  Eigen::VectorXd centre;  ///< per width, metres
  Eigen::VectorXd sigma;   ///< per width, metres
  template <bit_engine G>
  proposal<Eigen::VectorXd> operator()(const Eigen::VectorXd& x, const move_context&,
                                       G& engine) const {
    proposal<Eigen::VectorXd> p{x, 0.0, change_set::nothing()};
    const auto k = static_cast<index_t>(uniform_index(engine, static_cast<std::size_t>(x.size())));
    p.state[k] = centre[k] + sigma[k] * normal(engine);
    p.changed.add(k);
    const auto log_q = [&](double w) {
      const double z = (w - centre[k]) / sigma[k];
      return -0.5 * z * z;
    };
    p.log_hastings = log_q(x[k]) - log_q(p.state[k]);
    return p;
  }
};

/// Runs the width chain of the header comment from `initial` (metres) on `target` (log
/// density of the widths; -infinity rules a state out) with reference widths `reference`
/// (metres, > 0), calling `observer` after each step as metropolis_hastings does. Throws
/// articulate::invalid_argument naming the parameter for invalid options, a reference
/// width that is not > 0 or sizes that differ.
template <class Target, bit_engine Engine, class Observer = no_observer>
[[nodiscard]] width_chain_result run_width_chain(const Eigen::VectorXd& initial,
                                                 const Eigen::VectorXd& reference, Target&& target,
                                                 const width_chain_options& options, Engine& engine,
                                                 Observer&& observer = {}) {
  constexpr std::string_view where = "articulate::run_width_chain";
  options.validate(where);
  require(initial.size() == reference.size() && initial.size() > 0, where, "initial",
          "must have reference's size (> 0)", initial.size());
  require(reference.allFinite() && (reference.array() > 0).all(), where, "reference",
          "must be finite and > 0", reference.minCoeff());
  proposal_mixture<Eigen::VectorXd, Engine> moves;
  moves.add("width_walk", 1.0 - options.redraw_probability,
            width_random_walk{options.step * reference});
  if (options.redraw_probability > 0)
    moves.add("width_redraw", options.redraw_probability,
              width_redraw{reference, 2.0 * options.step * reference});
  mh_schedule schedule;
  schedule.steps.push_back(mh_schedule_step{"", options.iterations});
  const std::size_t burn_in = options.iterations / 2;
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(initial.size());
  std::size_t kept = 0;
  auto watch = [&](const mh_step_info<Eigen::VectorXd>& step) {
    observer(step);
    if (step.iteration >= burn_in) {
      sum += step.current;
      ++kept;
    }
  };
  width_chain_result out;
  out.chain = metropolis_hastings(initial, target, moves, schedule, engine, mh_options{}, watch);
  out.mean = kept > 0 ? Eigen::VectorXd(sum / static_cast<double>(kept)) : out.chain.state;
  return out;
}

}  // namespace articulate
