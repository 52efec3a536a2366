#pragma once
// Leaf fusion of the bottom-up search (tree_search.hpp, thesis sec. 4.4-4.5, Fig. 4.2):
// fusing a leaf child (a hand, the pelvis) into a single partial configuration, where a
// candidate is one offset of R and wprune's diff test is a precomputed table of offset
// pairs (offset_wprune.hpp). Internal to search_tree.

#include <articulate/core/coordinates.hpp>
#include <articulate/search/detail/fusion_state.hpp>
#include <articulate/search/detail/offset_wprune.hpp>
#include <articulate/search/detail/tree_search_tables.hpp>
#include <articulate/search/tree_search_result.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace articulate::search::detail {

/// Fuses the leaf child of `st` into the single partial sc.cur (cur.n == 1), writing the
/// kept candidates to sc.nxt (empty before): a greedy in (score, l) order, the order
/// by_score gives these candidates, with lw, the edge's offset table, as wprune's diff
/// test. `dense`: every p + R[l] has a child slot, is admitted and batched, so the keys come
/// straight from st.row_cost. Positions are written only when more children follow.
/// Counts the part costs used and the candidates in result.
template <class Scorer, bool AdmitsAll>
void fuse_leaf(const fill_context& cx, const fusion_step<Scorer, AdmitsAll>& st,
               const offset_wprune& lw, bool dense, fusion_scratch& sc,
               tree_search_result& result) {
  const std::size_t L = st.offs.size();
  const std::size_t nu = cx.nu, max_nc = cx.max_nc, k = st.k;
  const float base = sc.cur.score[0];
  sc.keys.resize(lw.padded());
  sc.leaf_score.resize(L);
  std::size_t generated = 0;
  if (dense) {
    generated = lw.keys_from_costs(st.row_cost, base, sc.leaf_score.data(), sc.keys.data());
    result.psi_evals += L;
  } else {
    std::fill(sc.keys.begin(), sc.keys.end(), dead_ukey);
    for (std::size_t l = 0; l < L; ++l) {
      if (st.child_slot(l) < 0 || !st.admits(l)) continue;
      const float cost = st.cost_of(l);
      ++result.psi_evals;
      if (!(cost < std::numeric_limits<float>::infinity())) continue;
      sc.leaf_score[l] = base + (cost + 0.0f);
      sc.keys[l] = ordered_key(sc.leaf_score[l]);
      ++generated;
    }
  }
  result.wprune_inputs += generated;
  sc.fused.insert(sc.fused.end(), st.sub.begin(), st.sub.end());
  sc.picked.resize(cx.M);
  const std::size_t kept = lw.pick(sc.keys.data(), cx.M, sc.picked.data());
  // The pixel's lists are final after the last child: positions no longer needed.
  const bool last = k + 1 == st.nc;
  partial_list& cur = sc.cur;
  partial_list& nxt = sc.nxt;
  const auto c = static_cast<std::size_t>(st.e.c);
  for (std::size_t u = 0; u < kept; ++u) {
    const std::size_t l = sc.picked[u];
    nxt.score[nxt.n] = sc.leaf_score[l];
    if (!last) {
      std::copy_n(cur.pos.begin(), cx.n, nxt.pos.begin() + static_cast<std::ptrdiff_t>(nxt.n * nu));
      nxt.pos[nxt.n * nu + c] = st.p + st.offs[l];
    }
    std::copy_n(cur.back.begin(), k,
                nxt.back.begin() + static_cast<std::ptrdiff_t>(nxt.n * max_nc));
    nxt.back[nxt.n * max_nc + k] = static_cast<std::uint32_t>(l << rank_bits);
    ++nxt.n;
  }
}

}  // namespace articulate::search::detail
