#pragma once
// Bottom-up top-M candidate search (thesis sec. 4.4-4.5, eq. 4.4-4.7).
//
// For every sub-tree X^i and every pixel its root may occupy, keep the M best mutually
// distinct partial configurations {kX^i_l}. Children are fused one at a time and the
// result is pruned with wprune (Fig. 4.2) after each fusion (eq. 4.5), so at most
// M * (R * M) candidates reach wprune per fusion instead of (M R)^nc (eq. 4.4).
// A candidate's score is the sum of the already computed partial scores plus one new part
// cost (the constant-time beta of eq. 4.7): partial scores are reused, never recomputed.
// With M = 1 every list holds the exact optimum of its sub-tree, so the result is the
// global optimum of Psi (dynamic programming on the tree).
//
// Memory: a partial is stored as its score plus, per child, one packed back-pointer
// (offset index into R, rank in the child's list): 4 + 4 nc bytes. Joint positions are
// rebuilt by following back-pointers, only for candidates wprune must compare and for the
// returned ones. Leaves store only a slot map (their single partial has score 0). Tables
// exist only for pixels reachable from the root set (a top-down pass), see
// tree_search_result::table_bytes.
//
// The admission policy restricts where a joint may go given its parent (sequence mode,
// sec. 4.7: windows about previous candidates or P_limb above a threshold).
//
// Speed, with results identical to the plain per-candidate loop (same floats, same order):
//  - slots are numbered in raster order, and a child's slot is the parent's index plus a
//    per-offset constant (child domains are not clipped to the image);
//  - part costs for a row of parents come in one call per edge when the scorer has
//    score_block (block_scorer: every offset, e.g. rectangle_colour_cost's sums by the
//    model's sum plans), else per offset and 32 parents with score_row (row_scorer);
//  - fusing a leaf child into a single partial (the hands, the pelvis) is a vector greedy
//    over per-offset keys with a precomputed table of offset pairs closer than sigma
//    (offset_wprune.hpp);
//  - other fusions into a single partial merge the offsets' rank lists with a heap;
//  - a fusion into several partials (already sigma apart) computes the child's greedy
//    sequence once and merges the partials' copies of it, with a check that float
//    rounding keeps each partial's order, else sorts one integer key per candidate;
//  - sub-tree positions of child entries are cached across parent pixels (tables up to
//    4 MB);
//  - wprune's diff < sigma is an integer test on squared distances (sigma_threshold);
//  - a fusion ends once a kept candidate is closer than sigma to every pixel its
//    sub-tree's joints can take (slot_boxes, tree_search_positions.hpp);
//  - the admission is evaluated once per (parent, offset), for a dense row of parents and
//    every offset at once when it has admit_block (block_admission), and cached as bits for
//    the bottom-up pass.

#include <articulate/core/coordinates.hpp>
#include <articulate/core/error.hpp>
#include <articulate/core/rect.hpp>
#include <articulate/search/part_cost.hpp>
#include <articulate/search/tree_model.hpp>
#include <articulate/search/tree_search_positions.hpp>
#include <articulate/search/tree_search_reach.hpp>
#include <articulate/search/tree_search_result.hpp>
#include <articulate/search/tree_search_tables.hpp>
#include <articulate/search/wprune.hpp>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string_view>
#include <vector>

namespace articulate::search {

/// Finds the top-M distinct configurations of `model` in a width x height image.
/// Allocates the tables; does not modify its inputs. Throws naming the parameter for a bad
/// model (see tree_model::validate), M = 0 or > 255, or a negative / non-finite sigma.
/// The admission is called once per (joint, parent pixel, offset) and must be a pure
/// function of its arguments (its answers are cached for the bottom-up pass).
template <part_cost_set Costs, location_admission Admission = admit_all>
[[nodiscard]] tree_search_result search_tree(const tree_model& model, const Costs& costs, index_t width,
                                             index_t height, const tree_search_options& options = {},
                                             const Admission& admit = {}) {
  constexpr std::string_view where = "articulate::search::search_tree";
  require(width > 0, where, "width", "must be > 0", width);
  require(height > 0, where, "height", "must be > 0", height);
  require(options.m > 0 && options.m <= 255, where, "m", "must be in [1, 255]", options.m);
  require(std::isfinite(options.sigma) && options.sigma >= 0.0, where, "sigma",
          "must be finite and >= 0", options.sigma);
  model.validate(width, height);
  const auto root_set = root_pixels(model.root, width, height);

  constexpr bool admits_all = std::same_as<Admission, admit_all>;
  const joint_tree& tree = model.tree;
  const index_t n = tree.size();
  const auto nu = static_cast<std::size_t>(n);
  const auto M = static_cast<std::size_t>(options.m);
  const std::int64_t too_close = detail::sigma_threshold(options.sigma);  // d2 < this: diff < sigma
  const rect image_rect{0, 0, width, height};
  tree_search_result result;
  std::vector<detail::joint_table> tables(nu);
  // Per edge (child joint), when the admission is not admit_all: bit s * |R| + l says whether
  // offset l from parent slot s was admitted in the top-down pass. Where the child location
  // has no slot (outside the image or its mask) a bit may be set by the block path: the
  // fusions look the slot up first; the batching count below may count such offsets, which
  // costs a kernel lane, never a result.
  std::vector<std::vector<std::uint64_t>> admitted(admits_all ? 0 : nu);
  auto is_admitted = [&](index_t c, std::size_t s, std::size_t l) {
    if constexpr (admits_all) {
      return true;
    } else {
      const std::size_t b = s * model.limbs[static_cast<std::size_t>(c)].offsets.size() + l;
      return ((admitted[static_cast<std::size_t>(c)][b >> 6] >> (b & 63)) & 1u) != 0;
    }
  };

  result.table_bytes += detail::reach_tables(model, root_set, width, height, admit, tables, admitted);

  auto rebuild = [&](index_t j, const point2i& q, std::size_t r, point2i* pos) {
    detail::rebuild_positions(model, tables, M, j, q, r, pos);
  };

  const detail::slot_boxes boxes(tables, too_close);  // ends fusions early (see slot_boxes)

  const auto subtree = detail::subtree_joints(tree);
  std::size_t max_nc = 1;
  for (index_t j = 0; j < n; ++j) max_nc = std::max(max_nc, tree.children(j).size());
  // Scratch reused across pixels: the current and next partial lists, flat (score; every
  // joint's position, valid for the fused joints; one back-pointer per fused child).
  std::vector<float> cur_score(M), nxt_score(M);
  std::vector<point2i> cur_pos(M * nu), nxt_pos(M * nu), probe(nu);
  std::vector<std::uint32_t> cur_back(M * max_nc), nxt_back(M * max_nc);
  std::size_t cur_n = 0, nxt_n = 0;
  std::vector<detail::fusion_candidate> cand;
  std::vector<std::uint64_t> cand_keys, merge;
  std::vector<std::size_t> kept_entry(M);
  std::vector<detail::offer_entry> offer;  // the first offer_n are this fusion's (sized once per edge, no push_back:
  std::size_t offer_n = 0;                 // at -O2 GCC calls it out of line)
  std::vector<index_t> fused;  // joints of the partial so far
  std::vector<std::uint32_t> keys, picked;
  std::vector<float> visited, fin_score(M);
  std::vector<point2i> fin_pos(M * nu);
  std::vector<std::uint32_t> fin_back(M * max_nc);
  std::vector<std::size_t> head(M);
  std::vector<float> leaf_score, row_costs;
  std::vector<std::uint32_t> wanted_count;
  // True when pos (a probe) is closer than sigma to one of the kept_n kept partials, over
  // the fused joints (a merge's candidates share their partial's positions, so it passes
  // only the child's sub-tree).
  auto close_to = [&](const point2i* pos, const point2i* kept, std::size_t kept_n,
                      const std::vector<index_t>* over_joints = nullptr) {
    const std::vector<index_t>& joints = over_joints != nullptr ? *over_joints : fused;
    for (std::size_t k = 0; k < kept_n; ++k)
      if (detail::closer_than(pos, kept + k * nu, joints, too_close)) return true;
    return false;
  };
  // Strict order: score, then the generation order (offset, rank, partial) for ties, so
  // results do not depend on the selection algorithm.
  const auto by_score = [](const detail::fusion_candidate& a, const detail::fusion_candidate& b) {
    if (a.score != b.score) return a.score < b.score;
    if (a.offset != b.offset) return a.offset < b.offset;
    if (a.rank != b.rank) return a.rank < b.rank;
    return a.partial < b.partial;
  };

  // Each edge's scorer, bound once (span templates etc., the model's when it has them),
  // indexed by child joint.
  using scorer_t = decltype(bind_edge(costs, index_t{0}, model.limbs[0].offsets, 1.0f, model.limbs[0].cached_templates()));
  std::vector<scorer_t> bound;
  std::vector<std::size_t> k_of(nu, 0);
  bound.reserve(nu);
  for (index_t j = 0; j < n; ++j) {
    if (j == tree.root()) continue;
    const limb& lb = model.limbs[static_cast<std::size_t>(j)];
    k_of[static_cast<std::size_t>(j)] = bound.size();
    bound.push_back(bind_edge(costs, j, lb.offsets, lb.width, lb.cached_templates()));
  }
  // Leaf edges: which offset pairs are closer than sigma. When a leaf child is fused into a
  // single partial, two candidates differ only in the leaf's position, so this table is
  // exactly wprune's diff test (offset_wprune.hpp).
  // Made once per model limb and sigma when the limb has its templates (a sequence's
  // frames share them), else here.
  std::vector<std::shared_ptr<const detail::offset_wprune>> leaf_wprune(nu);
  for (index_t j = 0; j < n; ++j) {
    const auto& offs = model.limbs[static_cast<std::size_t>(j)].offsets;
    if (j == tree.root() || !tree.children(j).empty() || offs.size() > detail::wprune_max_offsets) continue;
    const auto make = [&] { return detail::offset_wprune(offs, too_close); };
    const auto shared = model.limbs[static_cast<std::size_t>(j)].cached_templates();
    leaf_wprune[static_cast<std::size_t>(j)] = shared ? shared->derived<detail::offset_wprune>({too_close, 0}, make)
                                                      : std::make_shared<const detail::offset_wprune>(make());
  }

  // Bottom-up (sec. 4.5): children before parents.
  std::vector<detail::edge_state> edges;
  // One single-partial merge (the fusion below, detail::merge_job). It has one caller, but
  // stays a lambda over a job: written inline in the pixel loop, the single-image search
  // ran 8-13 % slower (84-85 against 92-96 ms, interleaved runs).
  // Visits the job's candidates in by_score order until `limit` are kept or none is left.
  auto run_merge = [&](detail::merge_job& jb, std::size_t limit) {
    detail::edge_state& ee = *jb.edge;
    const index_t c = ee.c;
    const auto& ct = *ee.ct;
    const auto& offs = model.limbs[static_cast<std::size_t>(c)].offsets;
    const auto& sub = subtree[static_cast<std::size_t>(c)];
    while (jb.kept < limit && jb.heap_n > 0) {
      std::pop_heap(jb.heap, jb.heap + jb.heap_n, std::greater<>{});
      --jb.heap_n;
      const auto idx = static_cast<std::size_t>(jb.heap[jb.heap_n] & 0xffffffffu);
      auto& f = jb.offers[idx];
      const std::size_t r = f.next++;
      const float cs = f.cost + (ee.leaf ? 0.0f : ct.score[static_cast<std::size_t>(f.slot) * M + r]);
      const float score = jb.base + cs;
      if (jb.several) visited.push_back(cs);
      if (f.next < f.cnt) {
        const float ns = jb.base + (f.cost + ct.score[static_cast<std::size_t>(f.slot) * M + f.next]);
        jb.heap[jb.heap_n++] = detail::candidate_key(ns, idx);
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
          rebuild(c, q, r, ep);
          ee.entry_ready[ent] = 1;
        }
        bool near = false;
        if (!ee.close.empty()) {
          for (std::size_t kk = 0; kk < jb.kept && !near; ++kk) {
            const std::size_t other = jb.entry[kk];
            auto& m = ee.close[ent * ee.entries + other];
            if (m == 0) {
              m = detail::closer_than(ep, ee.entry_pos.data() + other * nu, sub, too_close) ? 1 : 2;
              ee.close[other * ee.entries + ent] = m;
            }
            near = m == 1;
          }
        }
        for (index_t j : sub) probe[static_cast<std::size_t>(j)] = ep[static_cast<std::size_t>(j)];
        if (ee.close.empty()) near = close_to(probe.data(), jb.pos, jb.kept, &sub);  // positions cached, answers not
        if (near) continue;
        jb.entry[jb.kept] = ent;
      } else {
        rebuild(c, q, r, probe.data());
        if (close_to(probe.data(), jb.pos, jb.kept, &sub)) continue;
      }
      jb.score[jb.kept] = jb.several ? cs : score;
      point2i* kept_pos = jb.pos + jb.kept * nu;
      std::copy_n(jb.partial_pos, n, kept_pos);
      for (index_t j : sub) kept_pos[static_cast<std::size_t>(j)] = probe[static_cast<std::size_t>(j)];
      std::copy_n(jb.partial_back, jb.k, jb.back + jb.kept * max_nc);
      jb.back[jb.kept * max_nc + jb.k] = static_cast<std::uint32_t>((f.l << detail::rank_bits) | r);
      ++jb.kept;
      if (boxes.covers_rest(jb.pos + (jb.kept - 1) * nu, sub)) break;  // every later candidate is too close
    }
  };
  for (index_t i : tree.post_order()) {
    const auto& ch = tree.children(i);
    if (ch.empty()) continue;
    auto& t = tables[static_cast<std::size_t>(i)];
    const std::size_t slots = t.pixels.size();
    const std::size_t nc = ch.size();
    t.count.assign(slots, 0);
    t.score.assign(slots * M, std::numeric_limits<float>::infinity());
    t.back.assign(slots * M * nc, 0);
    edges.clear();
    for (index_t c : ch) {
      detail::edge_state e{c, &tables[static_cast<std::size_t>(c)], tree.children(c).empty(), {}, 0, {}, false, false, rect{},
                   !model.masks.empty() && model.masks[static_cast<std::size_t>(c)].has_value(), 0, {}, {}, {}};
      for (const auto& o : model.limbs[static_cast<std::size_t>(c)].offsets) e.reach = unite(e.reach, rect{o.x(), o.y(), 1, 1});
      if (!e.leaf && e.ct->pixels.size() * M * nu * sizeof(point2i) <= detail::max_cached_position_bytes) {
        e.entries = e.ct->pixels.size() * M;
        e.entry_pos.resize(e.entries * nu);
        e.entry_ready.assign(e.entries, 0);
        if (e.entries <= detail::max_cached_entries) e.close.assign(e.entries * e.entries, 0);
      }
      const rect& cd = e.ct->domain;
      for (const auto& o : model.limbs[static_cast<std::size_t>(c)].offsets)
        e.delta.push_back((o.y() + t.domain.y - cd.y) * cd.width + (o.x() + t.domain.x - cd.x));
      edges.push_back(std::move(e));
    }
    for (std::size_t s0 = 0; s0 < slots;) {
      // One table row at a time: slots s0..s1 share y and are sorted by x.
      const index_t y = t.pixels[s0].y();
      std::size_t s1 = s0;
      while (s1 < slots && t.pixels[s1].y() == y) ++s1;
      const index_t x0 = t.pixels[s0].x(), rw = t.pixels[s1 - 1].x() - x0 + 1;
      if constexpr (row_scorer<scorer_t>) {
        // Offsets wanted by >= 1/8 of the row's span (every offset of a dense row when all
        // are admitted) are scored for the whole row at once (score_block), or with only
        // score_row for blocks of row_block parents, block by block, so successive offsets
        // (neighbours in R) reuse the prefix sums just read.
        // (A batched parent costs about 1/8 of one scored alone: BM_search_part_cost_row.)
        // The span is padded to whole blocks (a few extra parents scored and ignored).
        constexpr index_t row_block = 32;  // the prefix-sum kernels' lane count
        const index_t padded = (rw + row_block - 1) / row_block * row_block;
        std::size_t need = 0;
        for (auto& e : edges) {
          const std::size_t L = model.limbs[static_cast<std::size_t>(e.c)].offsets.size();
          e.batched.assign(L, 0);
          e.any_batched = false;
          e.all_batched = false;
          if constexpr (admits_all) {
            if (8 * static_cast<index_t>(s1 - s0) >= rw) {
              std::fill(e.batched.begin(), e.batched.end(), std::uint8_t{1});
              e.any_batched = e.all_batched = true;
            }
          } else {
            // How many of the row's parents admit each offset: the set bits of the row's
            // admission ranges (bit s * L + l), word by word.
            wanted_count.assign(L, 0);
            const std::uint64_t* bits = admitted[static_cast<std::size_t>(e.c)].data();
            for (std::size_t s = s0; s < s1; ++s)
              detail::for_each_set_bit(bits, s * L, (s + 1) * L, [&](std::size_t b) { ++wanted_count[b - s * L]; });
            for (std::size_t l = 0; l < L; ++l)
              if (8 * static_cast<index_t>(wanted_count[l]) >= rw) {
                e.batched[l] = 1;
                e.any_batched = true;
              }
          }
          e.cost_base = need;
          if (e.any_batched) need += L * static_cast<std::size_t>(padded);
        }
        if (row_costs.size() < need) row_costs.resize(need);
        for (auto& e : edges) {
          if (!e.any_batched) continue;
          const auto& sc = bound[k_of[static_cast<std::size_t>(e.c)]];
          const std::size_t L = model.limbs[static_cast<std::size_t>(e.c)].offsets.size();
          if constexpr (block_scorer<scorer_t>) {
            sc.score_block(point2i(x0, y), padded, row_costs.data() + e.cost_base, static_cast<std::ptrdiff_t>(L),
                           e.all_batched ? nullptr : e.batched.data());
          } else {
            for (index_t xb = 0; xb < padded; xb += row_block)
              for (std::size_t l = 0; l < L; ++l)
                if (e.batched[l] != 0)
                  sc.score_row(l, point2i(x0 + xb, y), row_block,
                               row_costs.data() + e.cost_base + static_cast<std::size_t>(xb) * L + l,
                               static_cast<std::ptrdiff_t>(L));
          }
        }
      }
      for (std::size_t s = s0; s < s1; ++s) {
        const point2i p = t.pixels[s];
        const auto xi = static_cast<std::size_t>(p.x() - x0);
        cur_n = 1;
        cur_score[0] = 0.0f;
        std::fill(cur_pos.begin(), cur_pos.begin() + n, p);
        fused.assign(1, i);
        for (std::size_t k = 0; k < nc && cur_n > 0; ++k) {
          const detail::edge_state& e = edges[k];
          const index_t c = e.c;
          const auto& ct = *e.ct;
          const auto& offs = model.limbs[static_cast<std::size_t>(c)].offsets;
          const std::size_t L = offs.size();
          const auto& scorer = bound[k_of[static_cast<std::size_t>(c)]];
          const std::ptrdiff_t cbase = (p.y() - t.domain.y) * ct.domain.width + (p.x() - t.domain.x);
          const float* row_cost = nullptr;  // this pixel's batched costs, by offset
          if constexpr (row_scorer<scorer_t>)
            if (e.any_batched) row_cost = row_costs.data() + e.cost_base + xi * L;
          auto cost_of = [&](std::size_t l) -> float {
            if constexpr (row_scorer<scorer_t>)
              if (row_cost != nullptr && e.batched[l] != 0) return row_cost[l];
            return scorer(p, l);
          };
          // Calls f(l, slot, count, cost) for every offset whose child location holds
          // partials, is admitted and has a finite part cost (each cost looked up is a Psi
          // evaluation).
          const auto for_each_offer = [&](auto&& f) {
#if defined(__GNUC__)
            // The child's lists are read at scattered slots (one per offset) and miss the
            // caches: ask for their counts, scores and back-pointers first, all at once.
            if (!e.leaf)
              for (std::size_t l = 0; l < L; ++l) {
                const std::int32_t qs = ct.slot[static_cast<std::size_t>(cbase + e.delta[l])];
                if (qs < 0) continue;
                const auto q = static_cast<std::size_t>(qs);
                __builtin_prefetch(ct.count.data() + q);
                __builtin_prefetch(ct.score.data() + q * M);
                __builtin_prefetch(ct.back.data() + q * M * tree.children(c).size());
              }
#endif
            for (std::size_t l = 0; l < L; ++l) {
              const std::int32_t qs = ct.slot[static_cast<std::size_t>(cbase + e.delta[l])];
              if (qs < 0) continue;
              const std::size_t cnt = e.leaf ? 1 : ct.count[static_cast<std::size_t>(qs)];
              if (cnt == 0 || !is_admitted(c, s, l)) continue;
              const float cost = cost_of(l);
              ++result.psi_evals;
              if (!(cost < std::numeric_limits<float>::infinity())) continue;
              f(l, qs, cnt, cost);
            }
          };
          const auto& sub = subtree[static_cast<std::size_t>(c)];
          nxt_n = 0;
          // Every partial x every child entry of the offers, pruned directly (the fallback of
          // the shared-sequence fusion below).
          const auto prune_all = [&]() {
            cand.clear();
            for (std::size_t u = 0; u < offer_n; ++u) {
              const auto& f = offer[u];
              for (std::size_t r = 0; r < f.cnt; ++r) {
                const float cs = f.cost + (e.leaf ? 0.0f : ct.score[static_cast<std::size_t>(f.slot) * M + r]);
                for (std::size_t a = 0; a < cur_n; ++a)
                  cand.push_back({cur_score[a] + cs, static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(f.l),
                                  static_cast<std::uint32_t>(r)});
              }
            }
            // wprune (Fig. 4.2) by lazy selection: visit candidates in score order (a partial
            // quickselect of a growing prefix, then a sort of it), rebuild positions only for
            // visited ones, keep those >= sigma from every kept one.
            // The order by_score defines is (score, generation index): candidates are made in
            // (offset, rank, partial) order. So it is sorted as one integer key each.
            auto visit = [&](const detail::fusion_candidate& fc) {
              std::copy_n(cur_pos.begin() + static_cast<std::ptrdiff_t>(fc.partial * nu), n, probe.begin());
              rebuild(c, p + offs[fc.offset], fc.rank, probe.data());
              if (close_to(probe.data(), nxt_pos.data(), nxt_n)) return;
              nxt_score[nxt_n] = fc.score;
              std::copy_n(probe.begin(), n, nxt_pos.begin() + static_cast<std::ptrdiff_t>(nxt_n * nu));
              std::copy_n(cur_back.begin() + static_cast<std::ptrdiff_t>(fc.partial * max_nc), k,
                          nxt_back.begin() + static_cast<std::ptrdiff_t>(nxt_n * max_nc));
              nxt_back[nxt_n * max_nc + k] = (fc.offset << detail::rank_bits) | fc.rank;
              ++nxt_n;
            };
            std::size_t done = 0, chunk = 4 * M;
            if (cand.size() <= std::numeric_limits<std::uint32_t>::max()) {
              cand_keys.resize(cand.size());
              for (std::size_t g = 0; g < cand.size(); ++g)
                cand_keys[g] = detail::candidate_key(cand[g].score, g);
              while (nxt_n < M && done < cand_keys.size()) {
                const std::size_t upto = std::min(cand_keys.size(), done + chunk);
                auto first = cand_keys.begin() + static_cast<std::ptrdiff_t>(done);
                if (upto < cand_keys.size())
                  std::nth_element(first, cand_keys.begin() + static_cast<std::ptrdiff_t>(upto), cand_keys.end());
                std::sort(first, cand_keys.begin() + static_cast<std::ptrdiff_t>(upto));
                for (; done < upto && nxt_n < M; ++done) visit(cand[static_cast<std::size_t>(cand_keys[done] & 0xffffffffu)]);
                chunk *= 4;
              }
            } else {
              while (nxt_n < M && done < cand.size()) {
                const std::size_t upto = std::min(cand.size(), done + chunk);
                if (upto < cand.size())
                  std::nth_element(cand.begin() + static_cast<std::ptrdiff_t>(done),
                                   cand.begin() + static_cast<std::ptrdiff_t>(upto), cand.end(), by_score);
                std::sort(cand.begin() + static_cast<std::ptrdiff_t>(done), cand.begin() + static_cast<std::ptrdiff_t>(upto),
                          by_score);
                for (; done < upto && nxt_n < M; ++done) visit(cand[done]);
                chunk *= 4;
              }
            }
          };
          const detail::offset_wprune* lwp = leaf_wprune[static_cast<std::size_t>(c)].get();
          if (e.leaf && cur_n == 1 && lwp != nullptr && !lwp->empty()) {
            const detail::offset_wprune& lw = *lwp;
            // Fast path: one partial and a leaf child, so a candidate is one offset and
            // wprune's diff test is the precomputed table (offset_wprune). Greedy in
            // (score, l) order, which is the order by_score gives these candidates.
            keys.resize(lw.padded());
            leaf_score.resize(L);
            std::size_t generated = 0;
            // Every child position reachable: all admitted, no mask, R inside the image
            // (the child's slots are the parent's dilated by R, so each p + R[l] has one).
            const bool dense = admits_all && e.all_batched && !e.masked &&
                               image_rect.contains(p.x() + e.reach.x, p.y() + e.reach.y) &&
                               image_rect.contains(p.x() + e.reach.right() - 1, p.y() + e.reach.bottom() - 1);
            if (dense) {
              generated = lw.keys_from_costs(row_cost, cur_score[0], leaf_score.data(), keys.data());
              result.psi_evals += L;
            } else {
              std::fill(keys.begin(), keys.end(), detail::dead_ukey);
              for (std::size_t l = 0; l < L; ++l) {
                if (ct.slot[static_cast<std::size_t>(cbase + e.delta[l])] < 0 || !is_admitted(c, s, l)) continue;
                const float cost = cost_of(l);
                ++result.psi_evals;
                if (!(cost < std::numeric_limits<float>::infinity())) continue;
                leaf_score[l] = cur_score[0] + (cost + 0.0f);
                keys[l] = detail::ordered_key(leaf_score[l]);
                ++generated;
              }
            }
            result.wprune_inputs += generated;
            fused.insert(fused.end(), sub.begin(), sub.end());
            picked.resize(M);
            const std::size_t kept = lw.pick(keys.data(), M, picked.data());
            const bool last = k + 1 == nc;  // the pixel's lists are final: positions no longer needed
            for (std::size_t u = 0; u < kept; ++u) {
              const std::size_t l = picked[u];
              nxt_score[nxt_n] = leaf_score[l];
              if (!last) {
                std::copy_n(cur_pos.begin(), n, nxt_pos.begin() + static_cast<std::ptrdiff_t>(nxt_n * nu));
                nxt_pos[nxt_n * nu + static_cast<std::size_t>(c)] = p + offs[l];
              }
              std::copy_n(cur_back.begin(), k, nxt_back.begin() + static_cast<std::ptrdiff_t>(nxt_n * max_nc));
              nxt_back[nxt_n * max_nc + k] = static_cast<std::uint32_t>(l << detail::rank_bits);
              ++nxt_n;
            }
          } else {
            // One partial: each offset's candidates (its child ranks) come sorted by
            // (score, generation order) (the child's list is sorted, float addition
            // monotone), so a k-way merge over offsets visits them in by_score order and
            // stops once M are kept. Ties between offsets go to the lower offset, which is
            // the lower offer index in the key.
            //
            // Several partials: they are pairwise >= sigma apart over the joints fused so
            // far (the previous fusion pruned them), so two candidates of different partials
            // are never closer than sigma, and each partial keeps exactly the child entries
            // that wprune keeps among the child's entries alone, visited in the order of
            // partial score + child score. That order is the child-score order unless float
            // rounding makes two different child scores equal after the addition, which
            // is checked. So the child's greedy sequence G is computed once, with the merge
            // below on base score 0 (into nxt), and the partials' sequences are merged by
            // (score, offset, rank, partial), by_score's order; when the check fails, all
            // cur_n x |child entries| candidates are pruned directly.
            const bool several = cur_n > 1;
            const float base = several ? 0.0f : cur_score[0];
            visited.clear();
            if (offer.size() < L) offer.resize(L);
            if (merge.size() < L) merge.resize(L);
            offer_n = 0;
            std::size_t total = 0;
            for_each_offer([&](std::size_t l, std::int32_t qs, std::size_t cnt, float cost) {
              merge[offer_n] = detail::candidate_key(
                  base + (cost + (e.leaf ? 0.0f : ct.score[static_cast<std::size_t>(qs) * M])), offer_n);
              offer[offer_n++] = {l, 0, cost, qs, cnt};
              total += cnt;
            });
            result.wprune_inputs += total * cur_n;
            fused.insert(fused.end(), sub.begin(), sub.end());
            std::make_heap(merge.begin(), merge.begin() + static_cast<std::ptrdiff_t>(offer_n), std::greater<>{});
            detail::merge_job jb;
            jb.edge = &edges[k];
            jb.k = k;
            jb.p = p;
            jb.base = base;
            jb.several = several;
            jb.offers = offer.data();
            jb.heap = merge.data();
            jb.heap_n = offer_n;
            jb.partial_pos = cur_pos.data();
            jb.partial_back = cur_back.data();
            jb.score = nxt_score.data();
            jb.pos = nxt_pos.data();
            jb.back = nxt_back.data();
            jb.entry = kept_entry.data();
            run_merge(jb, M);
            nxt_n = jb.kept;
            if (several) {
              // The next child entry after the visited ones bounds where unvisited entries
              // fall in each partial's order.
              if (jb.heap_n > 0) {
                const auto& f = offer[static_cast<std::size_t>(merge.front() & 0xffffffffu)];
                visited.push_back(f.cost + (e.leaf ? 0.0f : ct.score[static_cast<std::size_t>(f.slot) * M + f.next]));
              }
              bool same_order = L < (std::size_t{1} << 16);  // offsets fit the merge key
              for (std::size_t a = 0; a < cur_n && same_order; ++a)
                for (std::size_t v = 0; v + 1 < visited.size() && same_order; ++v)
                  same_order = !(visited[v] < visited[v + 1] && cur_score[a] + visited[v] == cur_score[a] + visited[v + 1]);
              if (same_order) {
                // nxt holds G (child scores cs, positions over partial 0); merge the partials'
                // sequences into fin, then make fin the next list.
                const std::size_t g_n = nxt_n;
                std::fill(head.begin(), head.begin() + static_cast<std::ptrdiff_t>(cur_n), std::size_t{0});
                std::size_t fin_n = 0;
                while (fin_n < M) {
                  std::size_t best_a = cur_n;
                  std::uint64_t best_key = 0;
                  for (std::size_t a = 0; a < cur_n; ++a) {
                    if (head[a] >= g_n) continue;
                    const std::uint32_t gb = nxt_back[head[a] * max_nc + k];
                    const std::uint64_t key =
                        (static_cast<std::uint64_t>(detail::ordered_key(cur_score[a] + nxt_score[head[a]])) << 32) |
                        (static_cast<std::uint64_t>(gb >> detail::rank_bits) << 16) |
                        (static_cast<std::uint64_t>(gb & ((1u << detail::rank_bits) - 1u)) << 8) | a;
                    if (best_a == cur_n || key < best_key) {
                      best_a = a;
                      best_key = key;
                    }
                  }
                  if (best_a == cur_n) break;
                  const std::size_t g = head[best_a]++;
                  fin_score[fin_n] = cur_score[best_a] + nxt_score[g];
                  point2i* fp = fin_pos.data() + fin_n * nu;
                  std::copy_n(cur_pos.begin() + static_cast<std::ptrdiff_t>(best_a * nu), n, fp);
                  for (index_t j : sub) fp[static_cast<std::size_t>(j)] = nxt_pos[g * nu + static_cast<std::size_t>(j)];
                  std::copy_n(cur_back.begin() + static_cast<std::ptrdiff_t>(best_a * max_nc), k,
                              fin_back.begin() + static_cast<std::ptrdiff_t>(fin_n * max_nc));
                  fin_back[fin_n * max_nc + k] = nxt_back[g * max_nc + k];
                  ++fin_n;
                }
                std::swap(nxt_score, fin_score);
                std::swap(nxt_pos, fin_pos);
                std::swap(nxt_back, fin_back);
                nxt_n = fin_n;
              } else {
                nxt_n = 0;
                prune_all();
              }
            }
          }
          std::swap(cur_score, nxt_score);
          std::swap(cur_pos, nxt_pos);
          std::swap(cur_back, nxt_back);
          cur_n = nxt_n;
        }
        t.count[s] = static_cast<std::uint8_t>(cur_n);
        for (std::size_t r = 0; r < cur_n; ++r) {
          t.score[s * M + r] = cur_score[r];
          std::copy_n(cur_back.begin() + static_cast<std::ptrdiff_t>(r * max_nc), nc,
                      t.back.begin() + static_cast<std::ptrdiff_t>((s * M + r) * nc));
        }
        result.partials_stored += cur_n;
      }
      s0 = s1;
    }
    result.table_bytes += t.count.size() + t.score.size() * sizeof(float) + t.back.size() * sizeof(std::uint32_t);
  }

  detail::prune_at_root(model, tables, M, too_close, boxes, subtree[static_cast<std::size_t>(tree.root())], result);
  result.status = result.candidates.empty() ? tree_search_status::no_candidate : tree_search_status::ok;
  return result;
}

}  // namespace articulate::search
