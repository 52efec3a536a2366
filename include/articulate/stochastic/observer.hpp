#pragma once
// Observers for the stochastic drivers: an optional callable the
// annealed particle filter calls once per layer and the Metropolis-Hastings driver once
// per iteration, for visualisation, progress bars and sample collection. The default,
// no_observer, does nothing and costs nothing (the call is inlined away).

namespace articulate {

/// The do-nothing observer: accepts any step or layer record.
struct no_observer {
  template <class Info>
  constexpr void operator()(const Info&) const noexcept {}
};

}  // namespace articulate
