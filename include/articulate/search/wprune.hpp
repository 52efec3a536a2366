#pragma once
// wprune (thesis Fig. 4.2): repeatedly keep the lowest-score candidate X* and drop every
// candidate with diff(X, X*) < sigma, until M are kept or none is left. diff is the
// maximum distance between corresponding joints (sec. 4.4). Generic over the candidate
// type: the caller supplies score(c) and diff(a, b).
//
// Note: Fig. 4.2's loop condition reads `|C_out| <= M`, which would keep M + 1; the text
// ("the best M configurations") and eq. 4.4-4.5 keep M, as here.
// Cost: O(|C_in| log |C_in|) for the ordering plus O(|C_in| M) diff calls (eq. 4.3).

#include <articulate/core/coordinates.hpp>
#include <articulate/core/error.hpp>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <numeric>
#include <string_view>
#include <vector>

namespace articulate::search {

/// diff(X, X') of sec. 4.4: the largest Euclidean distance between corresponding joints.
[[nodiscard]] inline double max_joint_distance(const std::vector<point2i>& a,
                                               const std::vector<point2i>& b) {
  double d2 = 0.0;
  const std::size_t n = std::min(a.size(), b.size());
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = static_cast<double>(a[i].x() - b[i].x());
    const double dy = static_cast<double>(a[i].y() - b[i].y());
    d2 = std::max(d2, dx * dx + dy * dy);
  }
  return std::sqrt(d2);
}

struct wprune_options {
  double sigma = 40.0;  ///< minimum diff between kept candidates, 40 px (sec. 4.6)
  index_t m = 10;       ///< candidates kept, M = 10 (sec. 4.6)
};

inline void validate(const wprune_options& o, std::string_view where) {
  require(std::isfinite(o.sigma) && o.sigma >= 0.0, where, "sigma", "must be finite and >= 0",
          o.sigma);
  require(o.m > 0, where, "m", "must be > 0 (M, the number of candidates kept)", o.m);
}

/// Indices into `candidates` of the kept ones, best first. Ties in score keep input order.
template <class Candidate, class Score, class Diff>
  requires std::invocable<const Score&, const Candidate&> &&
           std::invocable<const Diff&, const Candidate&, const Candidate&>
[[nodiscard]] std::vector<std::size_t> wprune(const std::vector<Candidate>& candidates,
                                              const Score& score, const Diff& diff,
                                              const wprune_options& options = {}) {
  validate(options, "articulate::search::wprune");
  std::vector<double> s(candidates.size());
  for (std::size_t i = 0; i < candidates.size(); ++i)
    s[i] = static_cast<double>(score(candidates[i]));
  std::vector<std::size_t> order(candidates.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return s[a] < s[b]; });
  std::vector<std::size_t> kept;
  const auto m = static_cast<std::size_t>(options.m);
  // Walking in score order and keeping a candidate iff it is >= sigma from all kept ones is
  // exactly Fig. 4.2: a candidate removed there is one within sigma of an earlier-kept X*.
  for (std::size_t idx : order) {
    if (kept.size() >= m) break;
    if (!std::isfinite(s[idx])) break;  // inadmissible (+inf) candidates are never kept
    bool distinct = true;
    for (std::size_t k : kept)
      if (static_cast<double>(diff(candidates[idx], candidates[k])) < options.sigma) {
        distinct = false;
        break;
      }
    if (distinct) kept.push_back(idx);
  }
  return kept;
}

}  // namespace articulate::search
