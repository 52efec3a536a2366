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
// The admission policy (location_admission.hpp) restricts where a joint may go given its
// parent (sequence mode, sec. 4.7: windows about previous candidates or P_limb above a
// threshold).
//
// The phases, in detail/ (internal):
//  - reach (reach.hpp): the top-down pass; slots are numbered in raster order, and a
//    child's slot is the parent's index plus a per-offset constant (child domains are not
//    clipped to the image); the admission is evaluated once per (parent, offset), for a
//    dense row of parents and every offset at once when it has admit_block
//    (block_admission), and cached as bits for the bottom-up pass;
//  - the bottom-up pass (bottom_up.hpp), per parent table row:
//    - row-cost batching (row_cost_batch.hpp): part costs for a row of parents in one call
//      per edge when the scorer has score_block (block_scorer), else per offset and 32
//      parents with score_row (row_scorer);
//    - leaf fusion (leaf_fusion.hpp): fusing a leaf child into a single partial (the
//      hands, the pelvis) is a vector greedy over per-offset keys with a precomputed table
//      of offset pairs closer than sigma (offset_wprune.hpp);
//    - merges (merge_fusion.hpp): other fusions into a single partial merge the offsets'
//      rank lists with a heap; a fusion into several partials (already sigma apart)
//      computes the child's greedy sequence once and merges the partials' copies of it,
//      with a check that float rounding keeps each partial's order, else sorts one integer
//      key per candidate; sub-tree positions of child entries are cached across parent
//      pixels (tables up to 4 MB);
//  - root prune (root_prune.hpp): wprune over the root's lists.
// Every phase gives the results of the plain per-candidate loop (same floats, same order).
// wprune's diff < sigma is an integer test on squared distances (sigma_threshold), and a
// fusion ends once a kept candidate is closer than sigma to every pixel its sub-tree's
// joints can take (slot_boxes, tree_search_positions.hpp).

#include <articulate/core/coordinates.hpp>
#include <articulate/core/error.hpp>
#include <articulate/core/rect.hpp>
#include <articulate/search/detail/bottom_up.hpp>
#include <articulate/search/detail/fusion_state.hpp>
#include <articulate/search/detail/reach.hpp>
#include <articulate/search/detail/root_prune.hpp>
#include <articulate/search/detail/tree_search_positions.hpp>
#include <articulate/search/detail/tree_search_tables.hpp>
#include <articulate/search/location_admission.hpp>
#include <articulate/search/part_cost.hpp>
#include <articulate/search/tree_model.hpp>
#include <articulate/search/tree_search_result.hpp>
#include <articulate/search/wprune.hpp>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

namespace articulate::search {

/// Finds the top-M distinct configurations of `model` in a width x height image.
/// Allocates the tables; does not modify its inputs. Throws naming the parameter for a bad
/// model (see tree_model::validate), M = 0 or > 255, or a negative / non-finite sigma.
/// The admission is called once per (joint, parent pixel, offset) and must be a pure
/// function of its arguments (its answers are cached for the bottom-up pass).
template <part_cost_set Costs, location_admission Admission = admit_all>
[[nodiscard]] tree_search_result search_tree(const tree_model& model, const Costs& costs,
                                             index_t width, index_t height,
                                             const tree_search_options& options = {},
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
  // d2 < too_close: diff < sigma.
  const std::int64_t too_close = detail::sigma_threshold(options.sigma);
  tree_search_result result;
  std::vector<detail::joint_table> tables(nu);
  detail::admitted_offsets<admits_all> admitted;
  if constexpr (!admits_all) admitted.bits.resize(nu);
  result.table_bytes +=
      detail::reach_tables(model, root_set, width, height, admit, tables, admitted.bits);

  const detail::slot_boxes boxes(tables, too_close);
  const auto subtree = detail::subtree_joints(tree);
  std::size_t max_nc = 1;
  for (index_t j = 0; j < n; ++j) max_nc = std::max(max_nc, tree.children(j).size());
  const detail::fill_context cx{
      model, tables, static_cast<std::size_t>(options.m), n, nu, max_nc, too_close, boxes, subtree};
  // Bottom-up (sec. 4.5): children before parents.
  detail::bottom_up_pass<Costs, admits_all> pass(cx, costs, tables, admitted,
                                                 rect{0, 0, width, height}, result);
  for (index_t i : tree.post_order()) pass.fill(i);
  detail::prune_at_root(model, tables, cx.M, too_close, boxes,
                        subtree[static_cast<std::size_t>(tree.root())], result);
  result.status =
      result.candidates.empty() ? tree_search_status::no_candidate : tree_search_status::ok;
  return result;
}

}  // namespace articulate::search
