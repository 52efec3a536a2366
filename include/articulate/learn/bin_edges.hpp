#pragma once
// Bin-edge policies for domain-partitioning weak learners (Schapire & Singer 1999, sec. 4.1;
// thesis sec. 5.2 "domain partition weak learners").
//
// A weak hypothesis partitions one feature's range into disjoint bins X_1..X_B and is
// constant on each. The partition is chosen once per feature, before boosting, from that
// feature's training values: the policy returns the interior thresholds t_1 < ... < t_{B-1};
// a value v falls in bin b = #{k : t_k <= v} (so bin b is [t_{b}, t_{b+1}) with
// t_0 = -inf). Fewer thresholds than asked for are fine (a constant feature gets none).

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <span>
#include <vector>

namespace articulate {

/// Computes ascending, distinct interior thresholds for at most `bins` bins from one
/// feature's finite training values. `values` is scratch: the policy may reorder it.
template <class P>
concept bin_edge_policy = requires(const P& p, std::span<float> values, std::size_t bins) {
  { p.edges(values, bins) } -> std::same_as<std::vector<float>>;
};

/// Equal-frequency bins (the default): thresholds at the k/B quantiles, placed halfway
/// between neighbouring distinct sample values, so each bin holds about n/B training
/// samples. Ties collapse bins rather than splitting equal values.
struct quantile_bins {
  [[nodiscard]] std::vector<float> edges(std::span<float> values, std::size_t bins) const {
    std::vector<float> out;
    const std::size_t n = values.size();
    if (n < 2 || bins < 2) return out;
    std::sort(values.begin(), values.end());
    out.reserve(bins - 1);
    for (std::size_t k = 1; k < bins; ++k) {
      std::size_t q = (k * n) / bins;  // first sample of bin k
      if (q == 0) continue;
      // Move q to the next change of value so equal values stay in one bin.
      if (values[q - 1] == values[q]) {
        q = static_cast<std::size_t>(std::upper_bound(values.begin(), values.end(), values[q]) -
                                     values.begin());
        if (q >= n) continue;
      }
      const float t = values[q - 1] + 0.5f * (values[q] - values[q - 1]);
      // Halfway may round onto the lower value; the threshold must exceed it.
      const float edge = t > values[q - 1] ? t : values[q];
      if (out.empty() || edge > out.back()) out.push_back(edge);
    }
    return out;
  }
};

/// Equal-width bins over [min, max] of the training values.
struct uniform_bins {
  [[nodiscard]] std::vector<float> edges(std::span<float> values, std::size_t bins) const {
    std::vector<float> out;
    if (values.empty() || bins < 2) return out;
    const auto [lo_it, hi_it] = std::minmax_element(values.begin(), values.end());
    const double lo = *lo_it;
    const double hi = *hi_it;
    if (!(hi > lo)) return out;
    out.reserve(bins - 1);
    for (std::size_t k = 1; k < bins; ++k) {
      const auto edge =
          static_cast<float>(lo + (hi - lo) * static_cast<double>(k) / static_cast<double>(bins));
      if (edge > lo && (out.empty() || edge > out.back())) out.push_back(edge);
    }
    return out;
  }
};

/// The bin of `value` given ascending thresholds: the number of thresholds <= value.
/// A NaN compares false with everything and lands in bin 0 (documented fallback for
/// evaluation; training rejects NaN).
[[nodiscard]] inline std::size_t bin_of(std::span<const float> thresholds, float value) noexcept {
  if (std::isnan(value) || thresholds.empty()) return 0;
  // Branch-free binary search (the comparisons are data-dependent and unpredictable when
  // evaluating a model): keeps [base, base + n) holding the first threshold > value.
  const float* base = thresholds.data();
  std::size_t n = thresholds.size();
  while (n > 1) {
    const std::size_t half = n / 2;
    base = base[half - 1] <= value ? base + half : base;
    n -= half;
  }
  return static_cast<std::size_t>(base - thresholds.data()) + (*base <= value ? 1u : 0u);
}

static_assert(bin_edge_policy<quantile_bins>);
static_assert(bin_edge_policy<uniform_bins>);
static_assert(!bin_edge_policy<int>);

}  // namespace articulate
