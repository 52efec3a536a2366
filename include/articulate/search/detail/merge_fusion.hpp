#pragma once
// Merge fusions of the bottom-up search (tree_search.hpp, thesis sec. 4.4-4.5, eq. 4.5,
// Fig. 4.2): fusing a child into the partials of one parent pixel by merging the sorted
// lists the offsets of R give, pruning by wprune as candidates are visited. Internal to
// search_tree.
//
// One partial: each offset's candidates (its child ranks) come sorted by (score, generation
// order) (the child's list is sorted, float addition monotone), so a k-way merge over the
// offsets visits them in by_score order and stops once M are kept (run_merge). Ties
// between offsets go to the lower offset, which is the lower offer index in the key.
//
// Several partials: they are pairwise >= sigma apart over the joints fused so far (the
// previous fusion pruned them), so two candidates of different partials are never closer
// than sigma, and each partial keeps exactly the child entries that wprune keeps among the
// child's entries alone, visited in the order of partial score + child score. That order
// is the child-score order unless float rounding makes two different child scores equal
// after the addition, which is checked (shared_order_holds). So the child's greedy
// sequence G is computed once, by run_merge on base score 0, and the partials' copies of
// it are merged by (score, offset, rank, partial), by_score's order
// (merge_shared_sequences); when the check fails, all cur.n x |child entries| candidates
// are pruned directly (prune_all).

#include <articulate/core/coordinates.hpp>
#include <articulate/search/detail/fusion_state.hpp>
#include <articulate/search/detail/tree_search_positions.hpp>
#include <articulate/search/detail/tree_search_tables.hpp>
#include <articulate/search/tree_search_result.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

namespace articulate::search::detail {

/// The candidates' strict order: score, then the generation order (offset, rank, partial)
/// for ties, so results do not depend on the selection algorithm.
struct by_score {
  [[nodiscard]] bool operator()(const fusion_candidate& a, const fusion_candidate& b) const {
    if (a.score != b.score) return a.score < b.score;
    if (a.offset != b.offset) return a.offset < b.offset;
    if (a.rank != b.rank) return a.rank < b.rank;
    return a.partial < b.partial;
  }
};

/// Visits the job's candidates in by_score order until `limit` are kept or none is left,
/// keeping each one >= sigma (over the child's sub-tree) from every kept one: its score
/// (the child part, cs, for a shared sequence), positions and back-pointers go to the job's
/// outputs. With jb.several the visited child scores are appended to sc.visited.
inline void run_merge(const fill_context& cx, fusion_scratch& sc, merge_job& jb,
                      std::size_t limit) {
  edge_state& ee = *jb.edge;
  const index_t c = ee.c;
  const auto& ct = *ee.ct;
  const auto& offs = cx.model.limbs[static_cast<std::size_t>(c)].offsets;
  const auto& sub = cx.subtree[static_cast<std::size_t>(c)];
  const std::size_t M = cx.M, nu = cx.nu, max_nc = cx.max_nc;
  point2i* probe = sc.probe.data();
  while (jb.kept < limit && jb.heap_n > 0) {
    std::pop_heap(jb.heap, jb.heap + jb.heap_n, std::greater<>{});
    --jb.heap_n;
    const auto idx = static_cast<std::size_t>(jb.heap[jb.heap_n] & 0xffffffffu);
    auto& f = jb.offers[idx];
    const std::size_t r = f.next++;
    const float cs = f.cost + (ee.leaf ? 0.0f : ct.score[static_cast<std::size_t>(f.slot) * M + r]);
    const float score = jb.base + cs;
    if (jb.several) sc.visited.push_back(cs);
    if (f.next < f.cnt) {
      const float ns = jb.base + (f.cost + ct.score[static_cast<std::size_t>(f.slot) * M + f.next]);
      jb.heap[jb.heap_n++] = candidate_key(ns, idx);
      std::push_heap(jb.heap, jb.heap + jb.heap_n, std::greater<>{});
    }
    const point2i q = jb.p + offs[f.l];
    // probe: the child's sub-tree only (every candidate and kept entry of the merge has the
    // partial's positions elsewhere, so those never tell them apart); the partial's are
    // copied in when the candidate is kept.
    if (ee.entries > 0) {
      const std::size_t ent = static_cast<std::size_t>(f.slot) * M + r;
      point2i* ep = ee.entry_pos.data() + ent * nu;
      if (ee.entry_ready[ent] == 0) {
        cx.rebuild(c, q, r, ep);
        ee.entry_ready[ent] = 1;
      }
      bool near = false;
      if (!ee.close.empty()) {
        for (std::size_t kk = 0; kk < jb.kept && !near; ++kk) {
          const std::size_t other = jb.entry[kk];
          auto& m = ee.close[ent * ee.entries + other];
          if (m == 0) {
            m = closer_than(ep, ee.entry_pos.data() + other * nu, sub, cx.too_close) ? 1 : 2;
            ee.close[other * ee.entries + ent] = m;
          }
          near = m == 1;
        }
      }
      for (index_t j : sub) probe[static_cast<std::size_t>(j)] = ep[static_cast<std::size_t>(j)];
      // Positions cached, answers not: compare with the kept ones.
      if (ee.close.empty()) near = close_to_any(probe, jb.pos, jb.kept, nu, sub, cx.too_close);
      if (near) continue;
      jb.entry[jb.kept] = ent;
    } else {
      cx.rebuild(c, q, r, probe);
      if (close_to_any(probe, jb.pos, jb.kept, nu, sub, cx.too_close)) continue;
    }
    jb.score[jb.kept] = jb.several ? cs : score;
    point2i* kept_pos = jb.pos + jb.kept * nu;
    std::copy_n(jb.partial_pos, cx.n, kept_pos);
    for (index_t j : sub)
      kept_pos[static_cast<std::size_t>(j)] = probe[static_cast<std::size_t>(j)];
    std::copy_n(jb.partial_back, jb.k, jb.back + jb.kept * max_nc);
    jb.back[jb.kept * max_nc + jb.k] = static_cast<std::uint32_t>((f.l << rank_bits) | r);
    ++jb.kept;
    // Every later candidate is too close to this one.
    if (cx.boxes.covers_rest(jb.pos + (jb.kept - 1) * nu, sub)) break;
  }
}

/// Calls f(l, slot, count, cost) for every offset of `st` whose child location holds
/// partials, is admitted and has a finite part cost; counts each cost looked up (a Psi
/// evaluation) in result.psi_evals.
template <class Scorer, bool AdmitsAll, class F>
void for_each_offer(const fill_context& cx, const fusion_step<Scorer, AdmitsAll>& st,
                    tree_search_result& result, F&& f) {
  const std::size_t L = st.offs.size();
  const joint_table& ct = st.ct;
  const bool leaf = st.e.leaf;
#if defined(__GNUC__)
  // The child's lists are read at scattered slots (one per offset) and miss the caches:
  // ask for their counts, scores and back-pointers first, all at once.
  if (!leaf) {
    const std::size_t cnc = cx.model.tree.children(st.e.c).size();
    for (std::size_t l = 0; l < L; ++l) {
      const std::int32_t qs = st.child_slot(l);
      if (qs < 0) continue;
      const auto q = static_cast<std::size_t>(qs);
      __builtin_prefetch(ct.count.data() + q);
      __builtin_prefetch(ct.score.data() + q * cx.M);
      __builtin_prefetch(ct.back.data() + q * cx.M * cnc);
    }
  }
#endif
  for (std::size_t l = 0; l < L; ++l) {
    const std::int32_t qs = st.child_slot(l);
    if (qs < 0) continue;
    const std::size_t cnt = leaf ? 1 : ct.count[static_cast<std::size_t>(qs)];
    if (cnt == 0 || !st.admits(l)) continue;
    const float cost = st.cost_of(l);
    ++result.psi_evals;
    if (!(cost < std::numeric_limits<float>::infinity())) continue;
    f(l, qs, cnt, cost);
  }
}

/// True when adding any partial's score keeps the order of the visited child scores
/// (sc.visited, the last one bounding the unvisited ones) strict where it was, and the
/// edge's L offsets fit merge_shared_sequences' key.
[[nodiscard]] inline bool shared_order_holds(const fusion_scratch& sc, std::size_t L) {
  bool same_order = L < (std::size_t{1} << 16);
  const auto& visited = sc.visited;
  for (std::size_t a = 0; a < sc.cur.n && same_order; ++a)
    for (std::size_t v = 0; v + 1 < visited.size() && same_order; ++v)
      same_order = !(visited[v] < visited[v + 1] &&
                     sc.cur.score[a] + visited[v] == sc.cur.score[a] + visited[v + 1]);
  return same_order;
}

/// With sc.nxt holding the child's greedy sequence G (child scores, positions over
/// partial 0, back-pointer k), merges the partials' copies of it by (score, offset, rank,
/// partial) into at most M entries, which become sc.nxt. `sub` is the child's sub-tree.
inline void merge_shared_sequences(const fill_context& cx, std::size_t k,
                                   const std::vector<index_t>& sub, fusion_scratch& sc) {
  const std::size_t M = cx.M, nu = cx.nu, max_nc = cx.max_nc;
  const partial_list& cur = sc.cur;
  const partial_list& g_list = sc.nxt;
  partial_list& fin = sc.fin;
  const std::size_t g_n = g_list.n;
  std::fill(sc.head.begin(), sc.head.begin() + static_cast<std::ptrdiff_t>(cur.n), std::size_t{0});
  std::size_t fin_n = 0;
  while (fin_n < M) {
    std::size_t best_a = cur.n;
    std::uint64_t best_key = 0;
    for (std::size_t a = 0; a < cur.n; ++a) {
      if (sc.head[a] >= g_n) continue;
      const std::uint32_t gb = g_list.back[sc.head[a] * max_nc + k];
      const std::uint64_t key =
          (static_cast<std::uint64_t>(ordered_key(cur.score[a] + g_list.score[sc.head[a]])) << 32) |
          (static_cast<std::uint64_t>(gb >> rank_bits) << 16) |
          (static_cast<std::uint64_t>(gb & ((1u << rank_bits) - 1u)) << 8) | a;
      if (best_a == cur.n || key < best_key) {
        best_a = a;
        best_key = key;
      }
    }
    if (best_a == cur.n) break;
    const std::size_t g = sc.head[best_a]++;
    fin.score[fin_n] = cur.score[best_a] + g_list.score[g];
    point2i* fp = fin.pos.data() + fin_n * nu;
    std::copy_n(cur.pos.begin() + static_cast<std::ptrdiff_t>(best_a * nu), cx.n, fp);
    for (index_t j : sub)
      fp[static_cast<std::size_t>(j)] = g_list.pos[g * nu + static_cast<std::size_t>(j)];
    std::copy_n(cur.back.begin() + static_cast<std::ptrdiff_t>(best_a * max_nc), k,
                fin.back.begin() + static_cast<std::ptrdiff_t>(fin_n * max_nc));
    fin.back[fin_n * max_nc + k] = g_list.back[g * max_nc + k];
    ++fin_n;
  }
  fin.n = fin_n;
  std::swap(sc.nxt, sc.fin);
}

/// wprune (Fig. 4.2) over every partial x every child entry of the offers (the fallback of
/// the shared-sequence fusion), into sc.nxt (empty before): candidates are visited in
/// by_score order by lazy selection (a partial quickselect of a growing prefix, then a
/// sort of it), positions rebuilt only for visited ones, kept when >= sigma from every
/// kept one. Candidates are made in (offset, rank, partial) order, so by_score's order is
/// that of one (score, generation index) integer key each.
template <class Scorer, bool AdmitsAll>
void prune_all(const fill_context& cx, const fusion_step<Scorer, AdmitsAll>& st,
               fusion_scratch& sc) {
  const std::size_t M = cx.M, nu = cx.nu, max_nc = cx.max_nc, k = st.k;
  const partial_list& cur = sc.cur;
  partial_list& nxt = sc.nxt;
  auto& cand = sc.cand;
  cand.clear();
  for (std::size_t u = 0; u < sc.offer_n; ++u) {
    const auto& f = sc.offer[u];
    for (std::size_t r = 0; r < f.cnt; ++r) {
      const float cs =
          f.cost + (st.e.leaf ? 0.0f : st.ct.score[static_cast<std::size_t>(f.slot) * M + r]);
      for (std::size_t a = 0; a < cur.n; ++a)
        cand.push_back({cur.score[a] + cs, static_cast<std::uint32_t>(a),
                        static_cast<std::uint32_t>(f.l), static_cast<std::uint32_t>(r)});
    }
  }
  auto visit = [&](const fusion_candidate& fc) {
    std::copy_n(cur.pos.begin() + static_cast<std::ptrdiff_t>(fc.partial * nu), cx.n,
                sc.probe.begin());
    cx.rebuild(st.e.c, st.p + st.offs[fc.offset], fc.rank, sc.probe.data());
    if (close_to_any(sc.probe.data(), nxt.pos.data(), nxt.n, nu, sc.fused, cx.too_close)) return;
    nxt.score[nxt.n] = fc.score;
    std::copy_n(sc.probe.begin(), cx.n, nxt.pos.begin() + static_cast<std::ptrdiff_t>(nxt.n * nu));
    std::copy_n(cur.back.begin() + static_cast<std::ptrdiff_t>(fc.partial * max_nc), k,
                nxt.back.begin() + static_cast<std::ptrdiff_t>(nxt.n * max_nc));
    nxt.back[nxt.n * max_nc + k] = (fc.offset << rank_bits) | fc.rank;
    ++nxt.n;
  };
  std::size_t done = 0, chunk = 4 * M;
  const auto at = [](auto& v, std::size_t i) { return v.begin() + static_cast<std::ptrdiff_t>(i); };
  if (cand.size() <= std::numeric_limits<std::uint32_t>::max()) {
    auto& keys = sc.cand_keys;
    keys.resize(cand.size());
    for (std::size_t g = 0; g < cand.size(); ++g) keys[g] = candidate_key(cand[g].score, g);
    while (nxt.n < M && done < keys.size()) {
      const std::size_t upto = std::min(keys.size(), done + chunk);
      if (upto < keys.size()) std::nth_element(at(keys, done), at(keys, upto), keys.end());
      std::sort(at(keys, done), at(keys, upto));
      for (; done < upto && nxt.n < M; ++done)
        visit(cand[static_cast<std::size_t>(keys[done] & 0xffffffffu)]);
      chunk *= 4;
    }
  } else {
    while (nxt.n < M && done < cand.size()) {
      const std::size_t upto = std::min(cand.size(), done + chunk);
      if (upto < cand.size())
        std::nth_element(at(cand, done), at(cand, upto), cand.end(), by_score{});
      std::sort(at(cand, done), at(cand, upto), by_score{});
      for (; done < upto && nxt.n < M; ++done) visit(cand[done]);
      chunk *= 4;
    }
  }
}

/// Fuses the child of `st` into the partials sc.cur by merges (see the header comment),
/// writing sc.nxt (empty before); counts part costs and candidates in result.
template <class Scorer, bool AdmitsAll>
void fuse_by_merge(const fill_context& cx, const fusion_step<Scorer, AdmitsAll>& st,
                   fusion_scratch& sc, tree_search_result& result) {
  const std::size_t M = cx.M, L = st.offs.size();
  const joint_table& ct = st.ct;
  const bool leaf = st.e.leaf;
  const bool several = sc.cur.n > 1;
  const float base = several ? 0.0f : sc.cur.score[0];
  sc.visited.clear();
  if (sc.offer.size() < L) sc.offer.resize(L);
  if (sc.merge.size() < L) sc.merge.resize(L);
  offer_entry* offer = sc.offer.data();
  std::uint64_t* merge = sc.merge.data();
  std::size_t offer_n = 0, total = 0;
  for_each_offer(cx, st, result, [&](std::size_t l, std::int32_t qs, std::size_t cnt, float cost) {
    merge[offer_n] = candidate_key(
        base + (cost + (leaf ? 0.0f : ct.score[static_cast<std::size_t>(qs) * M])), offer_n);
    offer[offer_n++] = {l, 0, cost, qs, cnt};
    total += cnt;
  });
  sc.offer_n = offer_n;
  result.wprune_inputs += total * sc.cur.n;
  sc.fused.insert(sc.fused.end(), st.sub.begin(), st.sub.end());
  std::make_heap(merge, merge + offer_n, std::greater<>{});
  merge_job jb;
  jb.edge = &st.e;
  jb.k = st.k;
  jb.p = st.p;
  jb.base = base;
  jb.several = several;
  jb.offers = offer;
  jb.heap = merge;
  jb.heap_n = offer_n;
  jb.partial_pos = sc.cur.pos.data();
  jb.partial_back = sc.cur.back.data();
  jb.score = sc.nxt.score.data();
  jb.pos = sc.nxt.pos.data();
  jb.back = sc.nxt.back.data();
  jb.entry = sc.kept_entry.data();
  run_merge(cx, sc, jb, M);
  sc.nxt.n = jb.kept;
  if (!several) return;
  // The next child entry after the visited ones bounds where unvisited entries fall in each
  // partial's order.
  if (jb.heap_n > 0) {
    const auto& f = offer[static_cast<std::size_t>(merge[0] & 0xffffffffu)];
    sc.visited.push_back(f.cost +
                         (leaf ? 0.0f : ct.score[static_cast<std::size_t>(f.slot) * M + f.next]));
  }
  if (shared_order_holds(sc, L)) {
    merge_shared_sequences(cx, st.k, st.sub, sc);
  } else {
    sc.nxt.n = 0;
    prune_all(cx, st, sc);
  }
}

}  // namespace articulate::search::detail
