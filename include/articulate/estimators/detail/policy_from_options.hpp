#pragma once
// The one rule by which an estimator's policy bundle builds each of its policies from the
// estimator's options: P(options) when P has that constructor (a policy with numbers of its
// own in the options), else P{} (a policy without any).

#include <concepts>

namespace articulate::detail {

template <class P, class Options>
[[nodiscard]] P policy_from_options(const Options& o) {
  if constexpr (std::constructible_from<P, const Options&>)
    return P(o);
  else
    return P{};
}

}  // namespace articulate::detail
