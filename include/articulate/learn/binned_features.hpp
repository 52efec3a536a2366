#pragma once
// Binning a feature pool once before boosting (speed design of the domain-partitioning
// learner, Schapire & Singer 1999 sec. 4.1).
//
// Every round of real AdaBoost scores every feature by the weight mass per bin. Since a
// feature's partition is fixed, each training value is replaced by its bin code once,
// up front: codes are uint8 (at most 256 bins), stored feature-major (all samples of
// feature j are contiguous), so a round only streams codes and accumulates weights.
// This is what makes training independent of the cost of the features themselves.

#include <articulate/core/error.hpp>
#include <articulate/core/execution.hpp>
#include <articulate/learn/bin_edges.hpp>
#include <articulate/learn/feature_pool.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace articulate {

/// The largest number of bins a binned feature may have (uint8 codes).
inline constexpr std::size_t max_bins = 256;

/// A pool reduced to bin codes: code(j, i) = bin of feature j on sample i.
struct binned_features {
  std::size_t samples = 0;
  std::size_t features = 0;
  std::vector<std::uint8_t> codes;             ///< features x samples, feature-major
  std::vector<std::vector<float>> thresholds;  ///< per feature, ascending (bins - 1 values)

  [[nodiscard]] std::span<const std::uint8_t> feature(std::size_t j) const noexcept {
    return {codes.data() + j * samples, samples};
  }
  [[nodiscard]] std::size_t bins(std::size_t j) const noexcept { return thresholds[j].size() + 1; }
};

/// Evaluates every feature of `pool` on every sample (feature-major), chooses each
/// feature's thresholds with `policy` (at most `bins` bins, 1..256) and stores the codes.
/// Throws invalid_argument naming "pool" for an empty pool or a non-finite value
/// (features are measurements; a NaN would silently fall in an arbitrary bin), and
/// naming "bins" for 0 or > 256. Features are processed in parallel by `execution`; the
/// result does not depend on the thread count. Allocates samples * features bytes.
template <feature_pool Pool, bin_edge_policy Policy = quantile_bins,
          execution_policy Execution = sequential_execution>
[[nodiscard]] binned_features bin_features(const Pool& pool, std::size_t bins,
                                           const Policy& policy = {},
                                           const Execution& execution = {}) {
  constexpr std::string_view where = "articulate::bin_features";
  require(bins >= 1 && bins <= max_bins, where, "bins", "must be in [1, 256]", bins);
  binned_features out;
  out.samples = static_cast<std::size_t>(pool.sample_count());
  out.features = static_cast<std::size_t>(pool.feature_count());
  require(out.samples > 0, where, "pool", "must have at least one sample", out.samples);
  require(out.features > 0, where, "pool", "must have at least one feature", out.features);
  out.codes.resize(out.samples * out.features);
  out.thresholds.resize(out.features);
  std::vector<std::uint8_t> bad(out.features, 0);  // per-feature flag: no shared writes
  execution.for_each_index(out.features, [&](std::size_t j) {
    std::vector<float> values(out.samples);
    for (std::size_t i = 0; i < out.samples; ++i) {
      values[i] = static_cast<float>(pool(j, i));
      if (!std::isfinite(values[i])) bad[j] = 1;
    }
    if (bad[j]) return;
    std::vector<float> scratch = values;
    std::vector<float> t = policy.edges(std::span<float>(scratch), bins);
    // A policy must give at most bins - 1 ascending thresholds; keep the codes valid
    // even for a sloppy user policy.
    if (t.size() > bins - 1) t.resize(bins - 1);
    std::uint8_t* code = out.codes.data() + j * out.samples;
    for (std::size_t i = 0; i < out.samples; ++i)
      code[i] = static_cast<std::uint8_t>(bin_of(t, values[i]));
    out.thresholds[j] = std::move(t);
  });
  for (std::size_t j = 0; j < out.features; ++j)
    require(!bad[j], where, "pool",
            "must hold finite values only; feature " + std::to_string(j) +
                " has a NaN or infinite value",
            j);
  return out;
}

}  // namespace articulate
