#pragma once
// Skin likelihood normalisation of sec. 3.2.1: after back-projecting the face-trained
// hue-saturation histogram, "zero out those pixels falling in the least likely bin
// ... to eliminate pixels that constitute the least likely 40% of skin pixels. The
// likelihood scores of the remaining pixels are then rescaled to be between 0 and 1."
//
// Here "40% of skin pixels" is measured as 40% of the total skin likelihood mass
// (sum of likelihoods), or, with by_mass = false, as 40% of the pixels with a non-zero
// likelihood. Pixels are removed from the least likely upwards, never splitting a tie:
// the largest set of least-likely pixels whose share does not exceed the fraction is
// zeroed (so at most 40% goes). The survivors are divided by the maximum, so the most
// skin-like pixel becomes 1 and likelihood ratios are kept.
// Non-finite and negative inputs count as 0 (no skin). Works in place (out may be the
// input); allocates a histogram and the values of one bin.

#include <articulate/core/error.hpp>
#include <articulate/core/image.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace articulate {

/// Parameters of the skin normalisation (sec. 3.2.1).
struct skin_normalisation_options {
  /// Least likely share of skin to zero: a fraction, default 0.4 (the thesis' 40%),
  /// range [0, 1).
  double discard_fraction = 0.4;
  /// The share is of likelihood mass (true, default) or of skin pixels (false).
  bool by_mass = true;
};

/// Outcome of the normalisation.
struct skin_normalisation_result {
  float threshold = 0;         ///< the largest likelihood zeroed (0 if none)
  float maximum = 0;           ///< the largest input likelihood (1 after rescaling)
  index_t zeroed = 0;          ///< skin pixels (likelihood > 0) set to 0
  index_t kept = 0;            ///< pixels left with a likelihood > 0
  double discarded_share = 0;  ///< share of skin (mass or pixels) actually zeroed
  bool any_skin = false;       ///< false: no pixel had a positive likelihood (all 0 out)
};

/// Normalises the skin likelihood image `likelihood` into `out` (same size; may be the
/// same view).
inline skin_normalisation_result normalise_skin(image_view<const float> likelihood,
                                                image_view<float> out,
                                                const skin_normalisation_options& options = {}) {
  constexpr std::string_view where = "articulate::normalise_skin";
  require_non_empty(likelihood, where, "likelihood");
  require_same_size(likelihood, image_view<const float>(out), where, "out");
  require_finite(options.discard_fraction, where, "discard_fraction");
  require(options.discard_fraction >= 0 && options.discard_fraction < 1, where, "discard_fraction",
          "must be in [0, 1)", options.discard_fraction);
  const index_t w = likelihood.width(), h = likelihood.height();
  const auto value = [](float v) { return std::isfinite(v) && v > 0 ? v : 0.0f; };
  const auto weight = [&](float v) { return options.by_mass ? double(v) : 1.0; };

  skin_normalisation_result result;
  double total = 0;
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x) {
      const float v = value(likelihood(x, y));
      if (v > 0) {
        result.maximum = std::max(result.maximum, v);
        total += weight(v);
        ++result.kept;
      }
    }
  if (result.kept == 0) {
    for (index_t y = 0; y < h; ++y)
      for (index_t x = 0; x < w; ++x) out(x, y) = 0.0f;
    return result;
  }
  result.any_skin = true;
  // Histogram of the share per likelihood bin over (0, max], then the exact cut inside
  // the bin where the cumulative share crosses the fraction.
  constexpr index_t bins = 4096;
  std::vector<double> share(bins, 0.0);
  const double scale = double(bins) / double(result.maximum);
  const auto bin_of = [&](float v) {
    return std::min<index_t>(bins - 1, static_cast<index_t>(double(v) * scale));
  };
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x) {
      const float v = value(likelihood(x, y));
      if (v > 0) share[static_cast<std::size_t>(bin_of(v))] += weight(v);
    }
  const double budget = options.discard_fraction * total;
  double below = 0;
  index_t crossing = 0;
  while (crossing < bins && below + share[static_cast<std::size_t>(crossing)] <= budget) {
    below += share[static_cast<std::size_t>(crossing)];
    ++crossing;
  }
  // All bins below `crossing` go; inside the crossing bin, distinct values go in
  // ascending order while the budget allows.
  float threshold = 0.0f;     // the largest value zeroed inside the crossing bin
  bool cut_below_bin = true;  // nothing of the crossing bin goes
  if (crossing < bins) {
    std::vector<float> inside;
    for (index_t y = 0; y < h; ++y)
      for (index_t x = 0; x < w; ++x) {
        const float v = value(likelihood(x, y));
        if (v > 0 && bin_of(v) == crossing) inside.push_back(v);
      }
    std::sort(inside.begin(), inside.end());
    std::size_t i = 0;
    while (i < inside.size()) {
      std::size_t j = i;
      double tie = 0;
      while (j < inside.size() && inside[j] == inside[i]) tie += weight(inside[j++]);
      if (below + tie > budget) break;
      below += tie;
      threshold = inside[i];
      cut_below_bin = false;
      i = j;
    }
  }
  const auto zeroed_value = [&](float v) {
    if (v <= 0) return true;
    const index_t b = bin_of(v);
    if (b < crossing) return true;
    return !cut_below_bin && b == crossing && v <= threshold;
  };
  result.kept = 0;
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x) {
      const float v = value(likelihood(x, y));
      if (zeroed_value(v)) {
        if (v > 0) {
          ++result.zeroed;
          result.threshold = std::max(result.threshold, v);
        }
        out(x, y) = 0.0f;
      } else {
        ++result.kept;
        out(x, y) = v / result.maximum;  // exact 1 at the maximum
      }
    }
  result.discarded_share = below / total;
  return result;
}

}  // namespace articulate
