#pragma once
// The trained model of real AdaBoost (thesis eq. 5.2, sec. 5.6.4; Schapire & Singer 1999).
//
// A weak hypothesis looks at one feature, finds its bin among the thresholds and returns
// that bin's confidence h_b = 1/2 ln((W+_b + eps) / (W-_b + eps)). The strong classifier
// is H(x) = sum_k h_k(x) (eq. 5.2); its sign is the class and its size the confidence.
// sec. 5.6.4 turns it into a probability with the logistic function e^H / (1 + e^H)
// (citing Friedman, Hastie & Tibshirani, whose population minimiser would be e^{2H}
// form; we follow the thesis's form). Plain aggregates: copy, compare, store as text.

#include <articulate/core/error.hpp>
#include <articulate/learn/bin_edges.hpp>

#include <cmath>
#include <concepts>
#include <cstddef>
#include <span>
#include <vector>

namespace articulate {

/// One domain-partitioning weak hypothesis: feature index, thresholds (B-1 ascending
/// values, see bin_edges.hpp) and the B per-bin outputs.
struct weak_hypothesis {
  std::size_t feature = 0;
  std::vector<float> thresholds;
  std::vector<double> outputs;  ///< h_b, one per bin (thresholds.size() + 1 values)

  /// h(x) for feature value `value` (NaN -> bin 0, see bin_of).
  [[nodiscard]] double operator()(float value) const noexcept {
    return outputs[bin_of(thresholds, value)];
  }
  friend bool operator==(const weak_hypothesis&, const weak_hypothesis&) = default;
};

/// The logistic function e^H / (1 + e^H) of sec. 5.6.4, evaluated without overflow.
[[nodiscard]] inline double boost_probability(double score) noexcept {
  if (score >= 0) return 1.0 / (1.0 + std::exp(-score));
  const double e = std::exp(score);
  return e / (1.0 + e);
}

/// The strong classifier H(x) = sum_k h_k(x) (eq. 5.2).
struct boosted_classifier {
  std::size_t feature_count = 0;  ///< size of the pool the features index into
  std::vector<weak_hypothesis> weak;

  /// H(x), with feature values supplied by `value_of(j)` (only the selected features
  /// are asked for, so an on-demand pose feature is computed only where it is used).
  template <class ValueOf>
    requires std::invocable<const ValueOf&, std::size_t>
  [[nodiscard]] double score(const ValueOf& value_of) const {
    double h = 0.0;
    for (const auto& w : weak) h += w(static_cast<float>(value_of(w.feature)));
    return h;
  }
  /// H(x) for a dense feature vector (size feature_count). Throws
  /// articulate::invalid_argument when a weak hypothesis's feature is not in `features`
  /// (one comparison per round, beside the bin search).
  [[nodiscard]] double score(std::span<const float> features) const {
    double h = 0.0;
    for (const auto& w : weak) {
      require(w.feature < features.size(), "articulate::boosted_classifier::score", "features",
              "must hold every selected feature (size feature_count)", features.size());
      h += w(features[w.feature]);
    }
    return h;
  }
  /// P(positive | x) = e^H / (1 + e^H) (sec. 5.6.4).
  template <class X>
  [[nodiscard]] double probability(const X& x) const {
    return boost_probability(score(x));
  }
  /// +1 when H(x) > 0, else -1.
  template <class X>
  [[nodiscard]] int classify(const X& x) const {
    return score(x) > 0.0 ? 1 : -1;
  }
  /// The first `rounds` weak hypotheses (H truncated, e.g. to study features vs error).
  [[nodiscard]] boosted_classifier truncated(std::size_t rounds) const {
    boosted_classifier out{feature_count, {}};
    out.weak.assign(weak.begin(), weak.begin() + static_cast<std::ptrdiff_t>(
                                                     rounds < weak.size() ? rounds : weak.size()));
    return out;
  }
  friend bool operator==(const boosted_classifier&, const boosted_classifier&) = default;
};

}  // namespace articulate
