#pragma once
// Resampling of a weighted particle set (the "resample {X^k} with new weights" line of
// the APF, thesis Fig. 6.3). A resampler draws ancestor indices a_0..a_{N-1} such that
// the expected number of copies of particle i is N * w_i / sum(w) (unbiasedness); the
// three shipped ones differ in variance:
//  - multinomial_resampler: N independent draws (highest variance, the textbook one);
//  - systematic_resampler: one uniform offset, N evenly spaced pointers; the copies of
//    particle i are floor(N w_i) or ceil(N w_i) (lowest variance, O(N));
//  - residual_resampler: floor(N w_i) copies deterministically, the remaining ones by
//    multinomial draws on the residual weights.
// Weights must be non-negative and finite with a positive sum; the drivers guarantee it
// (they check the sum before resampling and report a status otherwise). The public
// functions check it too, because a user may call them directly.

#include <articulate/core/error.hpp>
#include <articulate/core/random.hpp>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <span>
#include <vector>

namespace articulate {

namespace detail {
inline double checked_weight_sum(std::span<const double> weights, const char* where) {
  require(!weights.empty(), where, "weights", "must not be empty", weights.size());
  double sum = 0.0;
  for (const double w : weights) {
    require(std::isfinite(w) && w >= 0.0, where, "weights", "must be finite and >= 0", w);
    sum += w;
  }
  require(sum > 0.0, where, "weights", "must have a positive sum", sum);
  require(std::isfinite(sum), where, "weights", "must have a finite sum", sum);
  return sum;
}

/// Index of the first cumulative weight > u (u in [0, total)), clamped to the last.
inline std::size_t find_cumulative(const std::vector<double>& cumulative, double u) {
  const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), u);
  auto i = static_cast<std::size_t>(it - cumulative.begin());
  if (i < cumulative.size()) return i;
  // u rounded up to the total: take the last entry with positive weight.
  i = cumulative.size() - 1;
  while (i > 0 && cumulative[i] == cumulative[i - 1]) --i;
  return i;
}
}  // namespace detail

/// N independent draws from the categorical distribution of the weights.
struct multinomial_resampler {
  template <bit_engine G>
  void operator()(std::span<const double> weights, std::span<std::size_t> ancestors,
                  G& engine) const {
    const double sum = detail::checked_weight_sum(weights, "articulate::multinomial_resampler");
    std::vector<double> cumulative(weights.size());
    double acc = 0.0;
    for (std::size_t i = 0; i < weights.size(); ++i) cumulative[i] = (acc += weights[i]);
    for (auto& a : ancestors) a = detail::find_cumulative(cumulative, uniform01(engine) * sum);
  }
};

/// One uniform offset u ~ U[0, 1/N), pointers u + k/N (Kitagawa 1996; Carpenter et al.).
struct systematic_resampler {
  template <bit_engine G>
  void operator()(std::span<const double> weights, std::span<std::size_t> ancestors,
                  G& engine) const {
    const double sum = detail::checked_weight_sum(weights, "articulate::systematic_resampler");
    const std::size_t n = ancestors.size();
    if (n == 0) return;
    const double step = sum / static_cast<double>(n);
    const double offset = uniform01(engine) * step;
    std::size_t i = 0;
    double cumulative = weights[0];
    for (std::size_t k = 0; k < n; ++k) {
      const double pointer = offset + static_cast<double>(k) * step;
      while (pointer >= cumulative && i + 1 < weights.size()) cumulative += weights[++i];
      std::size_t pick = i;  // a pointer rounded past the total must not land on w = 0
      while (pick > 0 && weights[pick] == 0.0) --pick;
      ancestors[k] = pick;
    }
  }
};

/// floor(N w_i) deterministic copies, the rest multinomially on the residuals (Liu & Chen 1998).
struct residual_resampler {
  template <bit_engine G>
  void operator()(std::span<const double> weights, std::span<std::size_t> ancestors,
                  G& engine) const {
    const double sum = detail::checked_weight_sum(weights, "articulate::residual_resampler");
    const std::size_t n = ancestors.size();
    // Normalise first (w_i / sum <= 1), then scale by N: n / sum overflows to infinity
    // for denormal weights.
    std::vector<double> residual(weights.size());
    std::size_t filled = 0;
    for (std::size_t i = 0; i < weights.size(); ++i) {
      const double expected = std::min(weights[i] / sum, 1.0) * static_cast<double>(n);
      const double whole = std::floor(expected);
      auto copies = static_cast<std::size_t>(whole);
      copies = std::min(copies, n - filled);  // guards rounding at the last ulp
      for (std::size_t c = 0; c < copies; ++c) ancestors[filled++] = i;
      residual[i] = std::max(0.0, expected - whole);
    }
    if (filled == n) return;
    std::vector<double> cumulative(residual.size());
    double acc = 0.0;
    for (std::size_t i = 0; i < residual.size(); ++i) cumulative[i] = (acc += residual[i]);
    if (!(acc > 0.0)) {  // rounding left slots but no residual mass: repeat the heaviest
      const auto heaviest = static_cast<std::size_t>(
          std::max_element(weights.begin(), weights.end()) - weights.begin());
      while (filled < n) ancestors[filled++] = heaviest;
      return;
    }
    while (filled < n)
      ancestors[filled++] = detail::find_cumulative(cumulative, uniform01(engine) * acc);
  }
};

/// A resampler: fills `ancestors` (any length) with indices into `weights`.
template <class R>
concept resampler = requires(const R& r, std::span<const double> w, std::span<std::size_t> a,
                             random_engine& g) { r(w, a, g); };

static_assert(resampler<multinomial_resampler>);
static_assert(resampler<systematic_resampler>);
static_assert(resampler<residual_resampler>);
static_assert(!resampler<int>);

}  // namespace articulate
