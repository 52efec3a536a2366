#pragma once
// The bottom-up pass of the joint-tree search (tree_search.hpp, thesis sec. 4.5, eq. 4.4-4.7):
// fills each non-leaf joint's table, children before parents, by fusing its children one at
// a time into every pixel's partial list (leaf_fusion.hpp, merge_fusion.hpp), with the
// part costs of each table row batched first (row_cost_batch.hpp). Internal to
// search_tree.

#include <articulate/core/coordinates.hpp>
#include <articulate/core/rect.hpp>
#include <articulate/search/detail/fusion_state.hpp>
#include <articulate/search/detail/leaf_fusion.hpp>
#include <articulate/search/detail/merge_fusion.hpp>
#include <articulate/search/detail/offset_wprune.hpp>
#include <articulate/search/detail/row_cost_batch.hpp>
#include <articulate/search/detail/tree_search_tables.hpp>
#include <articulate/search/part_cost.hpp>
#include <articulate/search/tree_model.hpp>
#include <articulate/search/tree_search_result.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

namespace articulate::search::detail {

/// The per-edge scorer (parent pixel, offset index) -> part cost that bind_edge gives for
/// the cost set Costs.
template <class Costs>
using edge_scorer_t = decltype(bind_edge(
    std::declval<const Costs&>(), index_t{0}, std::declval<const std::vector<point2i>&>(), 1.0f,
    std::declval<const std::shared_ptr<const limb_template_set>&>()));

/// Fills the tables of one search bottom-up: construct once per search (binds every edge's
/// scorer and leaf offset table), then fill(i) for each joint i in post order.
template <class Costs, bool AdmitsAll>
class bottom_up_pass {
 public:
  using scorer_t = edge_scorer_t<Costs>;

  /// cx.tables must be `tables` (after reach_tables); `admitted` its admission bits; the
  /// counters of `result` are added to. The references must outlive the pass.
  bottom_up_pass(const fill_context& cx, const Costs& costs, std::vector<joint_table>& tables,
                 const admitted_offsets<AdmitsAll>& admitted, rect image_rect,
                 tree_search_result& result)
      : cx_(cx),
        tables_(tables),
        admitted_(admitted),
        image_rect_(image_rect),
        result_(result),
        sc_(cx.M, cx.nu, cx.max_nc),
        k_of_(cx.nu, 0),
        leaf_wprune_(cx.nu) {
    bind_scorers(costs);
    make_leaf_wprune();
  }

  /// Fills joint i's table (counts, scores, back-pointers) from its children's; a leaf's
  /// is left as the top-down pass made it.
  void fill(index_t i) {
    const auto& ch = cx_.model.tree.children(i);
    if (ch.empty()) return;
    auto& t = tables_[static_cast<std::size_t>(i)];
    const std::size_t slots = t.pixels.size();
    const std::size_t nc = ch.size();
    t.count.assign(slots, 0);
    t.score.assign(slots * cx_.M, std::numeric_limits<float>::infinity());
    t.back.assign(slots * cx_.M * nc, 0);
    prepare_edges(t, ch);
    for (std::size_t s0 = 0; s0 < slots;) {
      // One table row at a time: slots s0..s1 share y and are sorted by x.
      const index_t y = t.pixels[s0].y();
      std::size_t s1 = s0;
      while (s1 < slots && t.pixels[s1].y() == y) ++s1;
      const index_t x0 = t.pixels[s0].x(), rw = t.pixels[s1 - 1].x() - x0 + 1;
      if constexpr (row_scorer<scorer_t>) {
        const std::size_t need =
            plan_row_batches(cx_.model, edges_, admitted_, s0, s1, rw, wanted_count_);
        if (row_costs_.size() < need) row_costs_.resize(need);
        score_row_batches(cx_.model, edges_, bound_, k_of_, x0, y, rw, row_costs_.data());
      }
      for (std::size_t s = s0; s < s1; ++s) fill_pixel(i, t, s, x0);
      s0 = s1;
    }
    result_.table_bytes +=
        t.count.size() + t.score.size() * sizeof(float) + t.back.size() * sizeof(std::uint32_t);
  }

 private:
  /// Each edge's scorer, bound once (span templates etc., the model's when it has them),
  /// at bound_[k_of_[child joint]].
  void bind_scorers(const Costs& costs) {
    const joint_tree& tree = cx_.model.tree;
    bound_.reserve(cx_.nu);
    for (index_t j = 0; j < cx_.n; ++j) {
      if (j == tree.root()) continue;
      const limb& lb = cx_.model.limbs[static_cast<std::size_t>(j)];
      k_of_[static_cast<std::size_t>(j)] = bound_.size();
      bound_.push_back(bind_edge(costs, j, lb.offsets, lb.width, lb.cached_templates()));
    }
  }

  /// Leaf edges (at most wprune_max_offsets offsets): which offset pairs are closer than
  /// sigma. When a leaf child is fused into a single partial, two candidates differ only in
  /// the leaf's position, so this table is exactly wprune's diff test (offset_wprune.hpp).
  /// Made once per model limb and sigma when the limb has its templates (a sequence's
  /// frames share them), else here.
  void make_leaf_wprune() {
    const joint_tree& tree = cx_.model.tree;
    const std::int64_t too_close = cx_.too_close;
    for (index_t j = 0; j < cx_.n; ++j) {
      const auto& offs = cx_.model.limbs[static_cast<std::size_t>(j)].offsets;
      if (j == tree.root() || !tree.children(j).empty() || offs.size() > wprune_max_offsets)
        continue;
      const auto make = [&] { return offset_wprune(offs, too_close); };
      const auto shared = cx_.model.limbs[static_cast<std::size_t>(j)].cached_templates();
      leaf_wprune_[static_cast<std::size_t>(j)] =
          shared ? shared->derived<offset_wprune>({too_close, 0}, make)
                 : std::make_shared<const offset_wprune>(make());
    }
  }

  /// One edge_state per child of table t: slot deltas, R's box, mask, and the position
  /// caches of small non-leaf children (edge_state::entries).
  void prepare_edges(const joint_table& t, const std::vector<index_t>& children) {
    const std::size_t M = cx_.M, nu = cx_.nu;
    edges_.clear();
    for (index_t c : children) {
      const auto cu = static_cast<std::size_t>(c);
      const auto& offs = cx_.model.limbs[cu].offsets;
      edge_state e{c,
                   &tables_[cu],
                   cx_.model.tree.children(c).empty(),
                   {},
                   0,
                   {},
                   false,
                   false,
                   rect{},
                   !cx_.model.masks.empty() && cx_.model.masks[cu].has_value(),
                   0,
                   {},
                   {},
                   {}};
      for (const auto& o : offs) e.reach = unite(e.reach, rect{o.x(), o.y(), 1, 1});
      if (!e.leaf && e.ct->pixels.size() * M * nu * sizeof(point2i) <= max_cached_position_bytes) {
        e.entries = e.ct->pixels.size() * M;
        e.entry_pos.resize(e.entries * nu);
        e.entry_ready.assign(e.entries, 0);
        if (e.entries <= max_cached_entries) e.close.assign(e.entries * e.entries, 0);
      }
      const rect& cd = e.ct->domain;
      for (const auto& o : offs)
        e.delta.push_back((o.y() + t.domain.y - cd.y) * cd.width + (o.x() + t.domain.x - cd.x));
      edges_.push_back(std::move(e));
    }
  }

  /// Fuses the children of table t's slot s (row starting at x0) one at a time into its
  /// partial list (eq. 4.5), then stores the list.
  void fill_pixel(index_t i, joint_table& t, std::size_t s, index_t x0) {
    const std::size_t M = cx_.M, nc = edges_.size(), max_nc = cx_.max_nc;
    const point2i p = t.pixels[s];
    const auto xi = static_cast<std::size_t>(p.x() - x0);
    sc_.cur.n = 1;
    sc_.cur.score[0] = 0.0f;
    std::fill(sc_.cur.pos.begin(), sc_.cur.pos.begin() + cx_.n, p);
    sc_.fused.assign(1, i);
    for (std::size_t k = 0; k < nc && sc_.cur.n > 0; ++k) {
      edge_state& e = edges_[k];
      const auto cu = static_cast<std::size_t>(e.c);
      const joint_table& ct = *e.ct;
      const auto& offs = cx_.model.limbs[cu].offsets;
      const std::ptrdiff_t cbase = (p.y() - t.domain.y) * ct.domain.width + (p.x() - t.domain.x);
      const float* row_cost = nullptr;  // this pixel's batched costs, by offset
      if constexpr (row_scorer<scorer_t>)
        if (e.any_batched) row_cost = row_costs_.data() + e.cost_base + xi * offs.size();
      const fusion_step<scorer_t, AdmitsAll> st{
          e, ct, offs, bound_[k_of_[cu]], admitted_, cx_.subtree[cu], p, s, k, nc, cbase, row_cost};
      sc_.nxt.n = 0;
      const offset_wprune* lwp = leaf_wprune_[cu].get();
      if (e.leaf && sc_.cur.n == 1 && lwp != nullptr && !lwp->empty()) {
        // Every child position reachable: all admitted, no mask, R inside the image (the
        // child's slots are the parent's dilated by R, so each p + R[l] has one).
        const bool dense =
            AdmitsAll && e.all_batched && !e.masked &&
            image_rect_.contains(p.x() + e.reach.x, p.y() + e.reach.y) &&
            image_rect_.contains(p.x() + e.reach.right() - 1, p.y() + e.reach.bottom() - 1);
        fuse_leaf(cx_, st, *lwp, dense, sc_, result_);
      } else {
        fuse_by_merge(cx_, st, sc_, result_);
      }
      std::swap(sc_.cur, sc_.nxt);
    }
    const partial_list& cur = sc_.cur;
    t.count[s] = static_cast<std::uint8_t>(cur.n);
    for (std::size_t r = 0; r < cur.n; ++r) {
      t.score[s * M + r] = cur.score[r];
      std::copy_n(cur.back.begin() + static_cast<std::ptrdiff_t>(r * max_nc), nc,
                  t.back.begin() + static_cast<std::ptrdiff_t>((s * M + r) * nc));
    }
    result_.partials_stored += cur.n;
  }

  const fill_context& cx_;
  std::vector<joint_table>& tables_;
  const admitted_offsets<AdmitsAll>& admitted_;
  rect image_rect_;
  tree_search_result& result_;
  fusion_scratch sc_;
  std::vector<scorer_t> bound_;
  std::vector<std::size_t> k_of_;
  std::vector<std::shared_ptr<const offset_wprune>> leaf_wprune_;
  std::vector<edge_state> edges_;
  std::vector<float> row_costs_;             // the row's batched costs (plan_row_batches)
  std::vector<std::uint32_t> wanted_count_;  // plan_row_batches' scratch
};

}  // namespace articulate::search::detail
