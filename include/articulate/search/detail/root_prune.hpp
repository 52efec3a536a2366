#pragma once
// The root prune of the bottom-up search (tree_search.hpp, thesis sec. 4.4-4.5): wprune over
// the root's lists gives the returned candidates. Internal to search_tree.

#include <articulate/core/coordinates.hpp>
#include <articulate/search/detail/tree_search_positions.hpp>
#include <articulate/search/detail/tree_search_tables.hpp>
#include <articulate/search/tree_model.hpp>
#include <articulate/search/tree_search_result.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace articulate::search::detail {

/// wprune over every root pixel's list (eq. 4.4 applied at the root): entries in (score,
/// pixel, rank) order, kept when >= sigma from every kept one over all joints, M at most;
/// appends them to result.candidates and counts the entries in result.wprune_inputs.
inline void prune_at_root(const tree_model& model, const std::vector<joint_table>& tables,
                          std::size_t M, std::int64_t too_close, const slot_boxes& boxes,
                          const std::vector<index_t>& all_joints, tree_search_result& result) {
  const joint_tree& tree = model.tree;
  const index_t root = tree.root();
  const auto& rt = tables[static_cast<std::size_t>(root)];
  struct root_entry {
    float score;
    std::size_t slot, rank;
  };
  std::vector<root_entry> entries;
  const bool leaf = tree.children(root).empty();
  for (std::size_t s = 0; s < rt.pixels.size(); ++s) {
    const std::size_t cnt = leaf ? 1 : rt.count[s];
    for (std::size_t r = 0; r < cnt; ++r)
      entries.push_back({leaf ? 0.0f : rt.score[s * M + r], s, r});
  }
  result.wprune_inputs += entries.size();
  std::stable_sort(entries.begin(), entries.end(),
                   [](const root_entry& a, const root_entry& b) { return a.score < b.score; });
  std::vector<point2i> pos(static_cast<std::size_t>(tree.size()));
  for (const auto& e : entries) {
    if (result.candidates.size() >= M) break;
    rebuild_positions(model, tables, M, root, rt.pixels[e.slot], e.rank, pos.data());
    bool distinct = true;
    for (const auto& kept : result.candidates)
      if (closer_than(pos.data(), kept.joints.data(), all_joints, too_close)) {
        distinct = false;
        break;
      }
    if (!distinct) continue;
    result.candidates.push_back(tree_candidate{pos, static_cast<double>(e.score)});
    // Every later entry is too close to this one.
    if (boxes.covers_rest(pos.data(), all_joints)) break;
  }
}

}  // namespace articulate::search::detail
