#pragma once
// Real AdaBoost with domain-partitioning weak learners (thesis sec. 5.2, 5.4-5.5, eq. 5.2;
// Schapire & Singer 1999, "Improved boosting algorithms using confidence-rated
// predictions", sec. 4.1-4.2).
//
// Given samples x_i with labels y_i in {-1, +1} and weights w_i (uniform at first), each
// round t:
//   1. for every feature j with partition X_1..X_B: W+_b = sum of w_i over positives in
//      bin b, W-_b likewise over negatives;
//   2. pick the feature minimising Z = 2 sum_b sqrt(W+_b W-_b) (S&S eq. 16);
//   3. its weak hypothesis outputs h_b = 1/2 ln((W+_b + eps) / (W-_b + eps)) on bin b
//      (eq. 15 with the smoothing of sec. 4.2);
//   4. w_i <- w_i exp(-y_i h(x_i)) / Z_t, with Z_t the sum that renormalises.
// The strong classifier is H(x) = sum_t h_t(x) (eq. 5.2). Its training error is bounded by
// prod_t Z_t (S&S Theorem 1), which the result reports round by round.
//
// Speed: features are binned once (binned_features.hpp); a round then costs one pass of
// uint8 codes per feature, accumulating weights into a per-bin histogram. The feature
// search runs on the execution policy; each feature's sums are formed in a fixed order
// and the arg-min breaks ties by the lowest index, so the model is bit-identical for
// any thread count.

#include <articulate/core/error.hpp>
#include <articulate/core/execution.hpp>
#include <articulate/core/progress.hpp>
#include <articulate/learn/bin_edges.hpp>
#include <articulate/learn/binned_features.hpp>
#include <articulate/learn/boosted_classifier.hpp>
#include <articulate/learn/feature_pool.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

namespace articulate {

/// Numbers of the booster. Defaults follow sec. 5.6.1 where the thesis gives them.
struct boost_options {
  /// Cap on weak hypotheses (boosting rounds): default 40 ("at most 40 features",
  /// sec. 5.6.1), range [1, inf).
  std::size_t rounds = 40;
  /// Bins per feature partition: default 16, range [1, 256]. Not given in the thesis.
  std::size_t bins = 16;
  /// eps = smoothing / n (n samples): dimensionless, default 0.5, range (0, inf).
  /// Schapire and Singer (1999) sec. 4.2 advise eps of order 1/n so that an empty side
  /// of a bin gives a large but finite confidence.
  double smoothing = 0.5;
  /// Early stop when the best round's Z > 1 - min_gain, i.e. no weak hypothesis still
  /// lowers the training-error bound prod Z_t by a relative min_gain. Dimensionless,
  /// default 1e-6, range [0, inf); 0 never stops early on this test.
  double min_gain = 1e-6;
};

enum class boost_status {
  completed,  ///< ran all `rounds` rounds
  converged,  ///< stopped early: Z no longer improved the bound (min_gain)
  separated,  ///< stopped early: a round's Z was 0, every bin is pure (training error 0)
};

/// A trained model plus the per-round diagnostics.
struct boost_result {
  boosted_classifier model;
  boost_status status = boost_status::completed;
  std::vector<double> z;  ///< per round: 2 sum_b sqrt(W+_b W-_b) of the chosen feature
  std::vector<double>
      normalizer;  ///< per round: Z_t = sum_i w_i exp(-y_i h(x_i)) (>= z when eps > 0)
  std::vector<double> training_error;  ///< per round: fraction of samples with y_i H(x_i) <= 0
};

namespace detail {

inline void validate_boost(std::span<const int> labels, std::size_t samples,
                           const boost_options& options, std::string_view where,
                           std::string_view samples_name) {
  require(samples > 0, where, samples_name, "must have at least one sample", samples);
  require(labels.size() == samples, where, "labels",
          "must hold one label per sample (" + std::to_string(samples) + ")", labels.size());
  std::size_t positives = 0;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    require(labels[i] == 1 || labels[i] == -1, where, "labels", "must be +1 or -1", labels[i]);
    positives += labels[i] == 1 ? 1u : 0u;
  }
  require(positives > 0 && positives < samples, where, "labels",
          "must contain both classes (positives among " + std::to_string(samples) + " samples)",
          positives);
  require(options.rounds >= 1, where, "rounds", "must be >= 1", options.rounds);
  require(options.bins >= 1 && options.bins <= max_bins, where, "bins", "must be in [1, 256]",
          options.bins);
  require(std::isfinite(options.smoothing) && options.smoothing > 0, where, "smoothing",
          "must be finite and > 0", options.smoothing);
  require(std::isfinite(options.min_gain) && options.min_gain >= 0, where, "min_gain",
          "must be finite and >= 0", options.min_gain);
}

// Per-bin weight sums of one feature: hist[b] = W-_b, hist[max_bins + b] = W+_b.
// Four interleaved partial histograms break the store-to-load dependency when
// neighbouring samples share a bin; they are added in a fixed order (determinism).
inline void accumulate_bins(const std::uint8_t* code, const std::uint16_t* offset, const double* w,
                            std::size_t n, std::size_t bins,
                            std::array<double, 2 * max_bins>& hist) {
  std::array<std::array<double, 2 * max_bins>, 4> part{};
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    part[0][code[i] + offset[i]] += w[i];
    part[1][code[i + 1] + offset[i + 1]] += w[i + 1];
    part[2][code[i + 2] + offset[i + 2]] += w[i + 2];
    part[3][code[i + 3] + offset[i + 3]] += w[i + 3];
  }
  for (; i < n; ++i) part[0][code[i] + offset[i]] += w[i];
  for (std::size_t b = 0; b < bins; ++b) {
    hist[b] = (part[0][b] + part[1][b]) + (part[2][b] + part[3][b]);
    const std::size_t p = max_bins + b;
    hist[p] = (part[0][p] + part[1][p]) + (part[2][p] + part[3][p]);
  }
}

inline double z_of(const std::array<double, 2 * max_bins>& hist, std::size_t bins) {
  double s = 0.0;
  for (std::size_t b = 0; b < bins; ++b) s += std::sqrt(hist[max_bins + b] * hist[b]);
  return 2.0 * s;
}

}  // namespace detail

/// Trains real AdaBoost on pre-binned features (see the file comment). `labels[i]` is +1
/// or -1. Throws invalid_argument naming "data" (no samples or features), "labels" (size, values,
/// or only one class present: there is nothing to separate), "rounds", "smoothing",
/// "min_gain". `options.bins` is ignored here (the binning fixed it). Progress is reported
/// once per round as stage "boosting round". Allocates O(samples + rounds * bins).
template <execution_policy Execution = sequential_execution>
[[nodiscard]] boost_result train_adaboost(const binned_features& data, std::span<const int> labels,
                                          const boost_options& options = {},
                                          const Execution& execution = {},
                                          const progress_callback& progress = {}) {
  constexpr std::string_view where = "articulate::train_adaboost";
  boost_options checked = options;
  checked.bins = 1;  // validated by bin_features
  detail::validate_boost(labels, data.samples, checked, where, "data");
  require(data.features > 0, where, "data", "must have at least one feature", data.features);

  const std::size_t n = data.samples;
  const std::size_t m = data.features;
  const double eps = options.smoothing / static_cast<double>(n);

  std::vector<std::uint16_t> offset(n);  // where a sample's label sends it in a histogram
  for (std::size_t i = 0; i < n; ++i)
    offset[i] = static_cast<std::uint16_t>(labels[i] == 1 ? max_bins : 0);
  std::vector<double> w(n, 1.0 / static_cast<double>(n));
  std::vector<double> margin(n, 0.0);  // y_i H(x_i)
  std::vector<double> z(m);

  boost_result result;
  result.model.feature_count = m;
  // Features are scored in blocks so each task reuses one histogram.
  const std::size_t block = 8;
  const std::size_t blocks = (m + block - 1) / block;

  for (std::size_t round = 0; round < options.rounds; ++round) {
    execution.for_each_index(blocks, [&](std::size_t k) {
      std::array<double, 2 * max_bins> hist{};
      const std::size_t end = std::min(m, (k + 1) * block);
      for (std::size_t j = k * block; j < end; ++j) {
        detail::accumulate_bins(data.feature(j).data(), offset.data(), w.data(), n, data.bins(j),
                                hist);
        z[j] = detail::z_of(hist, data.bins(j));
      }
    });
    std::size_t best = 0;
    for (std::size_t j = 1; j < m; ++j)
      if (z[j] < z[best]) best = j;

    // The chosen hypothesis's outputs and the multiplicative update.
    std::array<double, 2 * max_bins> hist{};
    const std::size_t bins = data.bins(best);
    detail::accumulate_bins(data.feature(best).data(), offset.data(), w.data(), n, bins, hist);
    weak_hypothesis h{best, data.thresholds[best], std::vector<double>(bins)};
    std::array<double, 2 * max_bins> factor{};  // exp(-y h_b), indexed like hist
    for (std::size_t b = 0; b < bins; ++b) {
      h.outputs[b] = 0.5 * std::log((hist[max_bins + b] + eps) / (hist[b] + eps));
      factor[b] = std::exp(h.outputs[b]);              // negatives: exp(+h)
      factor[max_bins + b] = std::exp(-h.outputs[b]);  // positives: exp(-h)
    }
    const std::uint8_t* code = data.feature(best).data();
    double total = 0.0;
    std::size_t errors = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t c = code[i];
      w[i] *= factor[c + offset[i]];
      total += w[i];
      margin[i] += offset[i] ? h.outputs[c] : -h.outputs[c];
      errors += margin[i] <= 0.0 ? 1u : 0u;
    }
    const double inv = 1.0 / total;
    for (double& wi : w) wi *= inv;

    result.z.push_back(z[best]);
    result.normalizer.push_back(total);
    result.training_error.push_back(static_cast<double>(errors) / static_cast<double>(n));
    result.model.weak.push_back(std::move(h));
    report(progress, "boosting round", round + 1, options.rounds);

    if (z[best] <= 0.0) {
      result.status = boost_status::separated;
      break;
    }
    if (z[best] > 1.0 - options.min_gain) {
      result.status = boost_status::converged;
      break;
    }
  }
  return result;
}

/// Bins `pool` (bin_features with `bins_policy` and options.bins) and trains on it. Throws
/// as bin_features (naming "pool", "bins") and as train_adaboost above.
template <feature_pool Pool, bin_edge_policy Bins = quantile_bins,
          execution_policy Execution = sequential_execution>
[[nodiscard]] boost_result train_adaboost(const Pool& pool, std::span<const int> labels,
                                          const boost_options& options = {},
                                          const Bins& bins_policy = {},
                                          const Execution& execution = {},
                                          const progress_callback& progress = {}) {
  constexpr std::string_view where = "articulate::train_adaboost";
  require(options.bins >= 1 && options.bins <= max_bins, where, "bins", "must be in [1, 256]",
          options.bins);
  detail::validate_boost(labels, static_cast<std::size_t>(pool.sample_count()), options, where,
                         "pool");
  const binned_features data = bin_features(pool, options.bins, bins_policy, execution);
  return train_adaboost(data, labels, options, execution, progress);
}

}  // namespace articulate
