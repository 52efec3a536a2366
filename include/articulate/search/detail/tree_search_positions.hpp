#pragma once
// Positions of the bottom-up search's partial configurations (tree_search.hpp, thesis
// sec. 4.4-4.5) and the tests on them: rebuilding a sub-tree's joint positions from the
// tables' back-pointers, wprune's "closer than sigma" as an exact integer test, and the
// bound that ends a fusion early. Internal to search_tree.

#include <articulate/core/coordinates.hpp>
#include <articulate/core/rect.hpp>
#include <articulate/search/detail/tree_search_tables.hpp>
#include <articulate/search/tree_model.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

namespace articulate::search::detail {

/// Each joint's sub-tree, the joint first then its children's sub-trees in child order.
[[nodiscard]] inline std::vector<std::vector<index_t>> subtree_joints(const joint_tree& tree) {
  std::vector<std::vector<index_t>> subtree(static_cast<std::size_t>(tree.size()));
  for (index_t j : tree.post_order()) {
    auto& s = subtree[static_cast<std::size_t>(j)];
    s.push_back(j);
    for (index_t c : tree.children(j))
      s.insert(s.end(), subtree[static_cast<std::size_t>(c)].begin(),
               subtree[static_cast<std::size_t>(c)].end());
  }
  return subtree;
}

/// The positions of the sub-tree rooted at joint j, placed at q with rank r in j's list,
/// into pos (indexed by joint), following the back-pointers of filled tables (M entries
/// per slot).
inline void rebuild_positions(const tree_model& model, const std::vector<joint_table>& tables,
                              std::size_t M, index_t j, const point2i& q, std::size_t r,
                              point2i* pos) {
  pos[static_cast<std::size_t>(j)] = q;
  const auto& ch = model.tree.children(j);
  if (ch.empty()) return;
  const auto& t = tables[static_cast<std::size_t>(j)];
  const auto s = static_cast<std::size_t>(t.slot_of(q));
  const std::size_t base = (s * M + r) * ch.size();
  for (std::size_t k = 0; k < ch.size(); ++k) {
    const std::uint32_t b = t.back[base + k];
    const auto& o = model.limbs[static_cast<std::size_t>(ch[k])].offsets[b >> rank_bits];
    rebuild_positions(model, tables, M, ch[k], q + o, b & ((1u << rank_bits) - 1u), pos);
  }
}

/// diff(a, b) < sigma (sec. 4.4) over `joints`: the largest squared distance between
/// corresponding positions is below too_close = sigma_threshold(sigma).
[[nodiscard]] inline bool closer_than(const point2i* a, const point2i* b,
                                      const std::vector<index_t>& joints, std::int64_t too_close) {
  std::int64_t d2 = 0;
  for (index_t j : joints) {
    const point2i e = a[static_cast<std::size_t>(j)] - b[static_cast<std::size_t>(j)];
    d2 = std::max<std::int64_t>(d2, e.x() * e.x() + e.y() * e.y());
  }
  return d2 < too_close;
}

/// True when pos is closer than sigma (closer_than over `joints`) to one of the kept_n
/// configurations at kept, kept + stride, ... (stride = positions per configuration).
[[nodiscard]] inline bool close_to_any(const point2i* pos, const point2i* kept, std::size_t kept_n,
                                       std::size_t stride, const std::vector<index_t>& joints,
                                       std::int64_t too_close) {
  for (std::size_t k = 0; k < kept_n; ++k)
    if (closer_than(pos, kept + k * stride, joints, too_close)) return true;
  return false;
}

/// Per joint, the bounding box of its table's slot pixels (empty when it has none).
///
/// Every position a candidate can give joint j lies in box j. So a kept candidate whose
/// sub-tree joints are each closer than sigma to every point of their boxes is closer than
/// sigma to every candidate still to come in its fusion, since they differ from it only in
/// those joints: the fusion can stop, with the same result (covers_rest). It applies when
/// the tables are narrower than sigma (sequence-mode windows, sec. 4.7.1).
class slot_boxes {
 public:
  slot_boxes(const std::vector<joint_table>& tables, std::int64_t too_close)
      : too_close_(too_close) {
    box_.reserve(tables.size());
    for (const auto& t : tables) box_.push_back(t.slotted);
  }
  /// True when kept[j] is closer than sigma to every pixel of box j, for every j in joints.
  [[nodiscard]] bool covers_rest(const point2i* kept, const std::vector<index_t>& joints) const {
    for (index_t j : joints) {
      const rect& b = box_[static_cast<std::size_t>(j)];
      if (b.area() == 0) continue;
      const point2i& q = kept[static_cast<std::size_t>(j)];
      const std::int64_t dx = std::max(std::abs(q.x() - b.x), std::abs(q.x() - (b.right() - 1)));
      const std::int64_t dy = std::max(std::abs(q.y() - b.y), std::abs(q.y() - (b.bottom() - 1)));
      if (dx * dx + dy * dy >= too_close_) return false;
    }
    return true;
  }

 private:
  std::vector<rect> box_;
  std::int64_t too_close_;
};

}  // namespace articulate::search::detail
