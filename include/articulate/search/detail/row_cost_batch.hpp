#pragma once
// Row-cost batching of the bottom-up search (tree_search.hpp, thesis sec. 4.5, eq. 4.7-4.8):
// the part costs of a parent table row's children, scored for the whole row at once before
// its pixels are fused. Internal to search_tree.

#include <articulate/core/coordinates.hpp>
#include <articulate/search/detail/fusion_state.hpp>
#include <articulate/search/detail/tree_search_tables.hpp>
#include <articulate/search/part_cost.hpp>
#include <articulate/search/tree_model.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace articulate::search::detail {

/// Parents per score_row call and the padding unit of a batched row: the prefix-sum
/// kernels' lane count.
inline constexpr index_t row_block = 32;

/// Marks, per child edge, the offsets whose costs are batched for the parent row of slots
/// [s0, s1) (span rw pixels): those wanted by >= 1/8 of the span, with admit_all every
/// offset of a row that dense (a batched parent costs far less than one scored alone, and
/// scoring a sparse row in a batch would score mostly unused parents). Sets each edge's
/// batched, any_batched, all_batched and cost_base (into the row's cost buffer, L entries
/// per parent of the span padded to whole row_blocks); returns the buffer's size. Offsets
/// whose child has no slot may be counted with an admission (their bits are unspecified):
/// that costs a kernel lane, never a result.
template <bool AdmitsAll>
std::size_t plan_row_batches(const tree_model& model, std::vector<edge_state>& edges,
                             const admitted_offsets<AdmitsAll>& admitted, std::size_t s0,
                             std::size_t s1, index_t rw, std::vector<std::uint32_t>& wanted_count) {
  const index_t padded = (rw + row_block - 1) / row_block * row_block;
  std::size_t need = 0;
  for (auto& e : edges) {
    const std::size_t L = model.limbs[static_cast<std::size_t>(e.c)].offsets.size();
    e.batched.assign(L, 0);
    e.any_batched = false;
    e.all_batched = false;
    if constexpr (AdmitsAll) {
      if (8 * static_cast<index_t>(s1 - s0) >= rw) {
        std::fill(e.batched.begin(), e.batched.end(), std::uint8_t{1});
        e.any_batched = e.all_batched = true;
      }
    } else {
      // How many of the row's parents admit each offset: the set bits of the row's
      // admission ranges (bit s * L + l), word by word.
      wanted_count.assign(L, 0);
      const std::uint64_t* bits = admitted.bits[static_cast<std::size_t>(e.c)].data();
      for (std::size_t s = s0; s < s1; ++s)
        for_each_set_bit(bits, s * L, (s + 1) * L,
                         [&](std::size_t b) { ++wanted_count[b - s * L]; });
      for (std::size_t l = 0; l < L; ++l)
        if (8 * static_cast<index_t>(wanted_count[l]) >= rw) {
          e.batched[l] = 1;
          e.any_batched = true;
        }
    }
    e.cost_base = need;
    if (e.any_batched) need += L * static_cast<std::size_t>(padded);
  }
  return need;
}

/// Scores the batched offsets (plan_row_batches) of every edge for the parents
/// (x0 + x, y), x < rw padded to whole row_blocks, into row_costs at
/// e.cost_base + x * L + l: every offset in one call per edge with score_block
/// (block_scorer), else offset by offset for one row_block of parents at a time, so
/// successive offsets (neighbours in R) reuse the prefix sums just read. `bound[k_of[c]]`
/// is child c's scorer.
template <class Scorer>
void score_row_batches(const tree_model& model, const std::vector<edge_state>& edges,
                       const std::vector<Scorer>& bound, const std::vector<std::size_t>& k_of,
                       index_t x0, index_t y, index_t rw, float* row_costs) {
  const index_t padded = (rw + row_block - 1) / row_block * row_block;
  for (const auto& e : edges) {
    if (!e.any_batched) continue;
    const auto& sc = bound[k_of[static_cast<std::size_t>(e.c)]];
    const std::size_t L = model.limbs[static_cast<std::size_t>(e.c)].offsets.size();
    if constexpr (block_scorer<Scorer>) {
      sc.score_block(point2i(x0, y), padded, row_costs + e.cost_base,
                     static_cast<std::ptrdiff_t>(L), e.all_batched ? nullptr : e.batched.data());
    } else {
      for (index_t xb = 0; xb < padded; xb += row_block)
        for (std::size_t l = 0; l < L; ++l)
          if (e.batched[l] != 0)
            sc.score_row(l, point2i(x0 + xb, y), row_block,
                         row_costs + e.cost_base + static_cast<std::size_t>(xb) * L + l,
                         static_cast<std::ptrdiff_t>(L));
    }
  }
}

}  // namespace articulate::search::detail
