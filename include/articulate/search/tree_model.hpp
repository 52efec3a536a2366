#pragma once
// The searchable model of sec. 4.2-4.3: a joint tree, for every parent->child edge the
// relative-location set R^i_j and the fixed limb width w^ij, a per-joint mask M^i (eq. 4.2:
// forces a joint inside, or away from, a region) and the root location set.
// Edges are indexed by their child joint: edge j connects parent(j) -> j.

#include <articulate/core/error.hpp>
#include <articulate/core/image.hpp>
#include <articulate/search/joint_tree.hpp>
#include <articulate/search/location_sets.hpp>
#include <articulate/search/row_prefix_sums.hpp>

#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace articulate::search {

/// One parent->child edge: where the child may be relative to the parent, and the limb width.
struct limb {
  std::vector<point2i> offsets;  ///< R^i_j (pixels, child - parent)
  float width = 10.0f;           ///< w^ij (pixels), the fixed rectangle width (Fig. 4.1c)
  /// The limb rectangles of every offset, rasterised once (make_tree_model fills it; copies
  /// of the model share it). Used only while it matches offsets and width, so editing
  /// those afterwards is safe: the rectangles are then made again where needed.
  std::shared_ptr<const limb_template_set> templates{};

  /// The shared templates when they match this limb's offsets and width, else null.
  [[nodiscard]] std::shared_ptr<const limb_template_set> cached_templates() const {
    return templates && templates->matches(offsets, static_cast<double>(width)) ? templates
                                                                                : nullptr;
  }
};

struct tree_model {
  joint_tree tree;
  std::vector<limb> limbs;  ///< indexed by child joint; the root's entry is unused
  std::vector<std::optional<image<std::uint8_t>>>
      masks;  ///< M^i: non-zero = allowed; empty = anywhere
  root_locations root = root_locations::in_rectangle(rect{0, 0, 1 << 20, 1 << 20});

  /// Throws naming the problem: 'limbs' (wrong count), 'offsets' (an empty R), 'width'
  /// (<= 0 or not finite), 'masks' (wrong count or a mask not width x height).
  void validate(index_t width, index_t height) const {
    constexpr std::string_view where = "articulate::search::tree_model";
    const index_t n = tree.size();
    require(n > 0, where, "tree", "must have at least one joint", n);
    require(static_cast<index_t>(limbs.size()) == n, where, "limbs",
            "must have one entry per joint (" + std::to_string(n) + ")", limbs.size());
    for (index_t j = 0; j < n; ++j) {
      if (j == tree.root()) continue;
      const auto& l = limbs[static_cast<std::size_t>(j)];
      require(!l.offsets.empty(), where, "offsets",
              "must not be empty (relative-location set R of joint '" + tree.name(j) + "')", 0);
      require(std::isfinite(l.width) && l.width > 0.0f, where, "width",
              "must be finite and > 0 (limb to joint '" + tree.name(j) + "')", l.width);
      require(l.offsets.size() < (std::size_t{1} << 24), where, "offsets",
              "must hold < 2^24 points", l.offsets.size());
    }
    require(masks.empty() || static_cast<index_t>(masks.size()) == n, where, "masks",
            "must be empty or have one entry per joint", masks.size());
    for (std::size_t j = 0; j < masks.size(); ++j)
      if (masks[j])
        require(masks[j]->cols() == width && masks[j]->rows() == height, where, "masks",
                "must have the image's size " + std::to_string(width) + "x" +
                    std::to_string(height) + " (mask of joint '" +
                    tree.name(static_cast<index_t>(j)) + "')",
                std::to_string(masks[j]->cols()) + "x" + std::to_string(masks[j]->rows()));
  }

  /// M^i(x^i) of eq. 4.2 as a boolean: true when joint j may sit at (x, y).
  [[nodiscard]] bool allowed(index_t j, index_t x, index_t y) const noexcept {
    if (masks.empty()) return true;
    const auto& m = masks[static_cast<std::size_t>(j)];
    return !m || (*m)(y, x) != 0;
  }
};

/// Builds a model with empty masks; limbs[j] for j = root is ignored.
[[nodiscard]] inline tree_model make_tree_model(joint_tree tree, std::vector<limb> limbs,
                                                root_locations root) {
  tree_model m;
  m.tree = std::move(tree);
  m.limbs = std::move(limbs);
  m.root = std::move(root);
  // Rasterise every limb once (a bad width is left for validate() to report).
  for (index_t j = 0; j < m.tree.size() && static_cast<std::size_t>(j) < m.limbs.size(); ++j) {
    limb& l = m.limbs[static_cast<std::size_t>(j)];
    if (j != m.tree.root() && std::isfinite(l.width) && l.width > 0.0f)
      l.templates = limb_templates_for(l.templates, l.offsets, static_cast<double>(l.width));
  }
  return m;
}

}  // namespace articulate::search
