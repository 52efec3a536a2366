#pragma once
// When the APF stops (thesis Fig. 6.3: "while samples not converged to single optimum").
// apf_options::layers is always an upper bound; a stopping rule may end the run earlier.
//  - run_all_layers: never stops early (a fixed number of layers, as in Deutscher et al.);
//  - spread_below: stops once the particle spread (largest per-dimension standard
//    deviation of the resampled set) is below a threshold: the samples have converged.

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <span>

namespace articulate {

/// Never stops early.
struct run_all_layers {
  template <class State>
  [[nodiscard]] constexpr bool operator()(std::span<const State>) const noexcept {
    return false;
  }
};

/// Largest per-dimension standard deviation of a set of vector-like states
/// (x.size(), x[d]); 0 for fewer than two states.
template <class State>
[[nodiscard]] double particle_spread(std::span<const State> particles) {
  if (particles.size() < 2) return 0.0;
  const auto dims = static_cast<std::size_t>(particles.front().size());
  const double n = static_cast<double>(particles.size());
  double worst = 0.0;
  for (std::size_t d = 0; d < dims; ++d) {
    double mean = 0.0;
    for (const auto& p : particles)
      mean += static_cast<double>(p[static_cast<decltype(p.size())>(d)]);
    mean /= n;
    double var = 0.0;
    for (const auto& p : particles) {
      const double e = static_cast<double>(p[static_cast<decltype(p.size())>(d)]) - mean;
      var += e * e;
    }
    worst = std::max(worst, std::sqrt(var / n));
  }
  return worst;
}

/// Stops when particle_spread(particles) < threshold.
struct spread_below {
  /// Spread to stop below, in the state's coordinate units: default 0 (never stops),
  /// range [0, inf).
  double threshold = 0.0;
  template <class State>
  [[nodiscard]] bool operator()(std::span<const State> particles) const {
    return particle_spread(particles) < threshold;
  }
};

/// A stopping rule looks at the resampled particles after a layer.
template <class R, class State>
concept stopping_rule = requires(const R& r, std::span<const State> p) {
  { r(p) } -> std::convertible_to<bool>;
};

}  // namespace articulate
