#pragma once
// The state of the bottom-up pass of the joint-tree search (tree_search.hpp, thesis
// sec. 4.5): the admission bits it reads, the partial lists and scratch buffers of a parent
// pixel's fusions, what every fusion of a search reads, and one child edge's fusion at one
// parent pixel. Internal to search_tree.

#include <articulate/core/coordinates.hpp>
#include <articulate/search/detail/offset_wprune.hpp>
#include <articulate/search/detail/tree_search_positions.hpp>
#include <articulate/search/detail/tree_search_tables.hpp>
#include <articulate/search/part_cost.hpp>
#include <articulate/search/tree_model.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace articulate::search::detail {

/// Which offsets the top-down pass admitted (reach_tables), per child joint: bit s * L + l
/// of bits[c] says whether offset l (of L) from parent slot s was admitted. With AdmitsAll
/// (admit_all) every offset is and no bits are stored.
template <bool AdmitsAll>
struct admitted_offsets {
  std::vector<std::vector<std::uint64_t>> bits;  // per child joint; empty with AdmitsAll

  [[nodiscard]] bool operator()([[maybe_unused]] index_t c, [[maybe_unused]] std::size_t s,
                                [[maybe_unused]] std::size_t l,
                                [[maybe_unused]] std::size_t L) const {
    if constexpr (AdmitsAll) {
      return true;
    } else {
      const std::size_t b = s * L + l;
      return ((bits[static_cast<std::size_t>(c)][b >> 6] >> (b & 63)) & 1u) != 0;
    }
  }
};

/// Up to M partial configurations of one parent pixel, flat: per partial its score, every
/// joint's position (valid for the joints fused so far) and one back-pointer per fused
/// child ((offset index << rank_bits) | rank).
struct partial_list {
  std::vector<float> score;         // M
  std::vector<point2i> pos;         // M * n
  std::vector<std::uint32_t> back;  // M * max_nc
  std::size_t n = 0;                // partials held

  partial_list(std::size_t m, std::size_t joints, std::size_t max_nc)
      : score(m), pos(m * joints), back(m * max_nc) {}
};

/// Scratch buffers of the fusions, reused across pixels and edges (sized once, so the hot
/// loops write into them without growing them).
struct fusion_scratch {
  partial_list cur, nxt;                 // the partials before and after the current fusion
  partial_list fin;                      // the merged shared sequences (merge_shared_sequences)
  std::vector<point2i> probe;            // n: a candidate's positions
  std::vector<fusion_candidate> cand;    // prune_all's candidates
  std::vector<std::uint64_t> cand_keys;  // their (score, generation index) keys
  std::vector<std::uint64_t> merge;      // a merge's heap of (score, offer) keys
  std::vector<offer_entry> offer;        // a merge's offers, the first offer_n used
  std::size_t offer_n = 0;
  std::vector<std::size_t> kept_entry;  // M: a merge's kept cached-entry indices
  std::vector<index_t> fused;           // joints of the partials so far
  std::vector<std::uint32_t> keys;      // leaf fusion: per-offset ordered keys
  std::vector<std::uint32_t> picked;    // leaf fusion: offsets kept
  std::vector<float> leaf_score;        // leaf fusion: per-offset scores
  std::vector<float> visited;           // shared sequence: child scores visited
  std::vector<std::size_t> head;        // M: shared sequence merge positions

  fusion_scratch(std::size_t m, std::size_t joints, std::size_t max_nc)
      : cur(m, joints, max_nc),
        nxt(m, joints, max_nc),
        fin(m, joints, max_nc),
        probe(joints),
        kept_entry(m),
        head(m) {}
};

/// What every fusion of one search reads: the model, the tables (the children's filled),
/// M, the joint count n (and as nu), the back-pointer stride of a partial_list, sigma's
/// threshold (sigma_threshold), the slot boxes and every joint's sub-tree (subtree_joints).
struct fill_context {
  const tree_model& model;
  const std::vector<joint_table>& tables;
  std::size_t M;
  index_t n;
  std::size_t nu;
  std::size_t max_nc;
  std::int64_t too_close;
  const slot_boxes& boxes;
  const std::vector<std::vector<index_t>>& subtree;

  /// The positions of joint j's sub-tree placed at q with rank r (rebuild_positions).
  void rebuild(index_t j, const point2i& q, std::size_t r, point2i* pos) const {
    rebuild_positions(model, tables, M, j, q, r, pos);
  }
};

/// One child edge's fusion at one parent pixel p (slot s): the edge, the child's table and
/// offsets R, its bound scorer, the admission bits, the child's sub-tree, k (the child's
/// index among the parent's nc children), p's index in the child's slot map less delta[l]
/// (cbase) and p's batched part costs by offset (row_cost, null when none).
template <class Scorer, bool AdmitsAll>
struct fusion_step {
  edge_state& e;
  const joint_table& ct;
  const std::vector<point2i>& offs;
  const Scorer& scorer;
  const admitted_offsets<AdmitsAll>& admitted;
  const std::vector<index_t>& sub;
  point2i p;
  std::size_t s, k, nc;
  std::ptrdiff_t cbase;
  const float* row_cost;

  /// The child's slot at p + R[l], -1 when it has none.
  [[nodiscard]] std::int32_t child_slot(std::size_t l) const {
    return ct.slot[static_cast<std::size_t>(cbase + e.delta[l])];
  }
  [[nodiscard]] bool admits(std::size_t l) const { return admitted(e.c, s, l, offs.size()); }
  /// The part cost of offset l at p: the batched one when this row has it, else the
  /// scorer's (the same float, see row_scorer).
  [[nodiscard]] float cost_of(std::size_t l) const {
    if constexpr (row_scorer<Scorer>)
      if (row_cost != nullptr && e.batched[l] != 0) return row_cost[l];
    return scorer(p, l);
  }
};

}  // namespace articulate::search::detail
