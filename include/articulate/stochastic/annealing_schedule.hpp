#pragma once
// Annealing schedules for the APF (thesis sec. 6.2: "beta is initialized with a small
// value ... between iterations beta increases, thereby accentuating the global optimum").
// The particles are weighted by Psi^beta; the drivers work with log Psi, so the weight
// is exp(beta * (log Psi - max log Psi)), which never overflows.
//
// Two schedules ship:
//  - fixed_beta_ladder: beta_m read from a list (the last value repeats);
//  - survival_rate_schedule (Deutscher, Blake and Reid 2000): beta_m is chosen so that
//    the survival rate of the weighted set equals a target alpha, where the survival
//    rate is the effective sample ratio
//        alpha(beta) = (sum_i w_i)^2 / (N * sum_i w_i^2),   w_i = Psi_i^beta,
//    i.e. the effective number of particles divided by N. alpha(0) = 1 and alpha falls
//    towards (number of maxima)/N as beta grows, so beta is found by bisection.

#include <articulate/core/error.hpp>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <limits>
#include <span>
#include <utility>
#include <vector>

namespace articulate {

/// Survival rate (effective sample ratio) of the weights exp(beta * log_objective):
/// (sum w)^2 / (N sum w^2). Entries that are -inf or NaN get weight 0 (they count in N).
/// Returns 0 when no entry is finite.
[[nodiscard]] inline double survival_rate(std::span<const double> log_objective, double beta) {
  double top = -std::numeric_limits<double>::infinity();
  for (const double l : log_objective)
    if (std::isfinite(l)) top = std::max(top, l);
  if (!std::isfinite(top) || log_objective.empty()) return 0.0;
  double sum = 0.0, sum_sq = 0.0;
  for (const double l : log_objective) {
    if (!std::isfinite(l)) continue;
    const double w = std::exp(beta * (l - top));
    sum += w;
    sum_sq += w * w;
  }
  return sum * sum / (static_cast<double>(log_objective.size()) * sum_sq);
}

/// The beta >= 0 whose survival_rate equals `rate`, to |rate error| < 1e-9. When even
/// beta = 0 gives a rate <= `rate` (many invalid entries) returns 0; when no finite beta
/// reaches it (every finite entry equal, or the maxima alone hold more than `rate` of
/// the set: the rate tends to (number of maxima)/N) returns +inf, which the survival-rate
/// schedule treats as "keep the previous beta". Throws unless 0 < rate < 1.
///
/// Root finding: bracket by doubling/halving beta, then regula falsi with the Illinois
/// modification on log beta, where the rate is smooth and close to linear, so it needs
/// far fewer evaluations than plain bisection to the same accuracy; each evaluation is N
/// exponentials, most of the APF's per-layer overhead.
[[nodiscard]] inline double beta_for_survival_rate(std::span<const double> log_objective,
                                                   double rate) {
  constexpr const char* where = "articulate::beta_for_survival_rate";
  require(rate > 0.0 && rate < 1.0, where, "rate", "must be in (0, 1)", rate);
  require(!log_objective.empty(), where, "log_objective", "must not be empty",
          log_objective.size());
  constexpr double infinity = std::numeric_limits<double>::infinity();
  if (survival_rate(log_objective, 0.0) <= rate) return 0.0;
  double lo_l = infinity, hi_l = -infinity;
  for (const double l : log_objective)
    if (std::isfinite(l)) lo_l = std::min(lo_l, l), hi_l = std::max(hi_l, l);
  const double range = hi_l - lo_l;
  if (!(range > 0.0)) return infinity;
  std::size_t maxima = 0;
  for (const double l : log_objective) maxima += l == hi_l ? 1 : 0;
  if (static_cast<double>(maxima) / static_cast<double>(log_objective.size()) >= rate)
    return infinity;
  auto excess = [&](double beta) { return survival_rate(log_objective, beta) - rate; };
  // Bracket [lo, hi] with excess(lo) > 0 >= excess(hi), both > 0.
  double lo = 1.0 / range, hi = lo;
  double f_lo = excess(lo), f_hi = f_lo;
  if (f_lo > 0.0) {
    while (f_hi > 0.0 && std::isfinite(hi)) lo = hi, f_lo = f_hi, hi *= 2.0, f_hi = excess(hi);
    if (!std::isfinite(hi)) return infinity;
  } else {
    while (f_lo <= 0.0 && lo > 0.0) hi = lo, f_hi = f_lo, lo *= 0.5, f_lo = excess(lo);
    if (!(lo > 0.0)) return 0.0;
  }
  double a = std::log(lo), b = std::log(hi), fa = f_lo, fb = f_hi;
  int side = 0;
  for (int it = 0; it < 100; ++it) {
    const double t = (a * fb - b * fa) / (fb - fa);
    const double ft = excess(std::exp(t));
    if (std::abs(ft) < 1e-10 || std::abs(b - a) < 1e-14 * std::max(1.0, std::abs(t)))
      return std::exp(t);
    if ((ft > 0.0) == (fa > 0.0)) {
      a = t, fa = ft;
      if (side == -1) fb *= 0.5;
      side = -1;
    } else {
      b = t, fb = ft;
      if (side == 1) fa *= 0.5;
      side = 1;
    }
  }
  return std::exp((a * fb - b * fa) / (fb - fa));
}

/// What the APF passes a schedule each layer.
struct annealing_context {
  std::size_t layer = 0;       ///< 0-based layer index
  std::size_t layers = 0;      ///< the layer budget (apf_options::layers)
  double previous_beta = 0.0;  ///< beta of the previous layer (0 before the first)
};

/// beta_m read from a list; layers past its end reuse the last value.
class fixed_beta_ladder {
 public:
  explicit fixed_beta_ladder(std::vector<double> betas) : betas_(std::move(betas)) {
    constexpr const char* where = "articulate::fixed_beta_ladder";
    require(!betas_.empty(), where, "betas", "must not be empty", betas_.size());
    for (const double b : betas_)
      require(std::isfinite(b) && b > 0.0, where, "betas", "must be finite and > 0", b);
  }
  [[nodiscard]] double operator()(const annealing_context& ctx, std::span<const double>) const {
    return betas_[std::min(ctx.layer, betas_.size() - 1)];
  }
  [[nodiscard]] const std::vector<double>& betas() const noexcept { return betas_; }

 private:
  std::vector<double> betas_;
};

/// Deutscher et al.'s schedule: beta_m gives survival rate `rate` on layer m's weights.
struct survival_rate_schedule {
  /// Target survival rate alpha: a fraction, default 0.5, range (0, 1) (checked by
  /// beta_for_survival_rate on every call). Deutscher, Blake and Reid (2000) use 0.5; the
  /// thesis (sec. 6.2) gives no value and follows them.
  double rate = 0.5;
  /// Keep beta non-decreasing across layers (Fig. 6.3: "sharpen objective function by
  /// increasing beta"); default true; when false, each layer's beta hits `rate` exactly.
  bool monotone = true;

  [[nodiscard]] double operator()(const annealing_context& ctx,
                                  std::span<const double> log_objective) const {
    double beta = beta_for_survival_rate(log_objective, rate);
    if (!std::isfinite(beta)) beta = ctx.previous_beta;  // all equal: nothing to sharpen
    return monotone ? std::max(beta, ctx.previous_beta) : beta;
  }
};

/// A schedule maps (layer context, that layer's log-objectives) to beta >= 0.
template <class S>
concept annealing_schedule =
    requires(const S& s, const annealing_context& c, std::span<const double> l) {
      { s(c, l) } -> std::convertible_to<double>;
    };

static_assert(annealing_schedule<fixed_beta_ladder>);
static_assert(annealing_schedule<survival_rate_schedule>);
static_assert(!annealing_schedule<double>);

}  // namespace articulate
