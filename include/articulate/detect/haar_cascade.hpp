#pragma once
// A boosted cascade of Haar-feature classifiers as plain data (Viola and Jones 2001, with
// Lienhart and Maydt's 45-degree features, 2002): the face detector of Fig. 3.1's face
// detection module. The layout follows the cascades that OpenCV's traincascade writes, so
// a trained cascade (such as the frontal and profile face cascades Debian's opencv-data
// ships) is read by a host into these structs and evaluated by haar_cascade_detector.hpp
// with OpenCV's semantics:
//
//  - a window of window_width x window_height pixels (24 x 24 for frontal faces) is
//    normalised by the standard deviation sigma of its inner (w-2) x (h-2) pixels;
//  - a feature is the weighted sum of up to three rectangle sums,
//      f = sum_k weight_k * sum(rect_k),  rect_k in window coordinates,
//    of upright rectangles, or of rectangles turned by 45 degrees (tilted = true: the
//    rectangle's corner (x, y) is its top, its `width` runs down-right and its `height`
//    down-left), and is compared as f / (A * sigma), A = (w-2)(h-2) the normalising area,
//    in single precision as OpenCV computes it (haar_cascade_detector.hpp);
//  - each weak classifier is a small decision tree over features (a stump when it has one
//    node): node i sends the window to `left` when the normalised feature is below
//    `threshold`, else to `right`; a child > 0 is another node of the same tree, a child
//    <= 0 is the leaf -child, whose value is added to the stage's sum;
//  - a stage accepts the window when the sum of its trees' leaves is >= its threshold
//    (minus 1e-5, OpenCV's tolerance); a window is a detection when every stage accepts.
//
// validate_cascade() checks everything the evaluator indexes (feature indices, children,
// leaves, rectangles inside the window), so a cascade that passes cannot read outside its
// tables or the image.

#include <articulate/core/error.hpp>

#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace articulate {

/// One weighted rectangle of a Haar feature, in window pixels.
struct haar_rect {
  int x = 0, y = 0;           ///< upright: top-left corner; tilted: the top corner
  int width = 0, height = 0;  ///< upright: extent; tilted: the down-right and down-left sides
  float weight = 0.0f;        ///< multiplies the rectangle's pixel sum (typically -1, 2, 3)
};

/// A Haar feature: two or three weighted rectangles, upright or turned by 45 degrees.
struct haar_feature {
  std::array<haar_rect, 3> rects{};
  int count = 0;        ///< rectangles used, 1..3 (the rest are ignored)
  bool tilted = false;  ///< all rectangles turned by 45 degrees (tilted integral image)
};

/// A split node of a weak classifier's tree.
struct haar_node {
  int feature = 0;         ///< index into haar_cascade::features
  float threshold = 0.0f;  ///< on the variance-normalised feature value
  int left = 0;   ///< taken when value < threshold: > 0 a node of this tree, <= 0 leaf -left
  int right = 0;  ///< taken otherwise; same coding
};

/// A weak classifier: a decision tree with nodes[0] as root (one node: a stump).
struct haar_tree {
  std::vector<haar_node> nodes;
  std::vector<float> leaves;  ///< leaf values; a tree of n nodes has n + 1 leaves
};

/// A stage: the window passes when the sum of its trees' leaves is >= threshold.
struct haar_stage {
  float threshold = 0.0f;  ///< as trained (the evaluator subtracts OpenCV's 1e-5)
  std::vector<haar_tree> trees;
};

/// A complete cascade: window size, feature table and stages in evaluation order.
struct haar_cascade {
  int window_width = 0;   ///< pixels, >= 3 (24 for OpenCV's frontal face cascades)
  int window_height = 0;  ///< pixels, >= 3
  std::vector<haar_feature> features;
  std::vector<haar_stage> stages;

  /// Whether any feature is tilted (the detector then builds the tilted integral image).
  [[nodiscard]] bool has_tilted_features() const noexcept {
    for (const haar_feature& f : features)
      if (f.tilted) return true;
    return false;
  }
  /// Whether every tree is a single stump (the detector's faster path).
  [[nodiscard]] bool stumps_only() const noexcept {
    for (const haar_stage& s : stages)
      for (const haar_tree& t : s.trees)
        if (t.nodes.size() != 1) return false;
    return true;
  }
};

namespace detail {

inline std::string haar_where(std::string_view what, std::size_t i) {
  return std::string(what) + "[" + std::to_string(i) + "]";
}

}  // namespace detail

/// Throws articulate::invalid_argument naming the offending field unless the cascade can be
/// evaluated: window >= 3x3 pixels (and <= 4096), at least one stage, every stage with at
/// least one tree, every tree with 1..256 nodes, nodes + 1 leaves, children that are nodes
/// after their parent or leaves in range (so every path ends), finite thresholds and
/// leaves, feature indices in range, and every feature's rectangles (1..3 of them, with
/// positive sides and finite weights) inside the window: upright x >= 0, y >= 0,
/// x + width <= window_width, y + height <= window_height; tilted x - height >= 0,
/// x + width <= window_width, y + width + height <= window_height.
inline void validate_cascade(const haar_cascade& c) {
  constexpr std::string_view where = "validate_cascade";
  require(c.window_width >= 3 && c.window_width <= 4096, where, "window_width",
          "must be in [3, 4096]", c.window_width);
  require(c.window_height >= 3 && c.window_height <= 4096, where, "window_height",
          "must be in [3, 4096]", c.window_height);
  require(!c.stages.empty(), where, "stages", "must hold at least one stage", c.stages.size());
  for (std::size_t fi = 0; fi < c.features.size(); ++fi) {
    const haar_feature& f = c.features[fi];
    require(f.count >= 1 && f.count <= 3, where, detail::haar_where("features", fi) + ".count",
            "must be 1, 2 or 3", f.count);
    for (int k = 0; k < f.count; ++k) {
      const haar_rect& r = f.rects[static_cast<std::size_t>(k)];
      const std::string name =
          detail::haar_where("features", fi) + ".rects[" + std::to_string(k) + "]";
      require(r.width > 0 && r.height > 0, where, name, "must have positive sides",
              std::to_string(r.width) + "x" + std::to_string(r.height));
      require(std::isfinite(r.weight), where, name + ".weight", "must be finite", r.weight);
      const bool inside =
          f.tilted ? (r.y >= 0 && r.x - r.height >= 0 && r.x + r.width <= c.window_width &&
                      r.y + r.width + r.height <= c.window_height)
                   : (r.x >= 0 && r.y >= 0 && r.x + r.width <= c.window_width &&
                      r.y + r.height <= c.window_height);
      require(inside, where, name, "must lie inside the window", [&] {
        return std::to_string(r.x) + "," + std::to_string(r.y) + " " + std::to_string(r.width) +
               "x" + std::to_string(r.height) + (f.tilted ? " tilted" : "") + " in " +
               std::to_string(c.window_width) + "x" + std::to_string(c.window_height);
      });
    }
  }
  for (std::size_t si = 0; si < c.stages.size(); ++si) {
    const haar_stage& s = c.stages[si];
    const std::string sname = detail::haar_where("stages", si);
    require(std::isfinite(s.threshold), where, sname + ".threshold", "must be finite", s.threshold);
    require(!s.trees.empty(), where, sname + ".trees", "must hold at least one tree",
            s.trees.size());
    for (std::size_t ti = 0; ti < s.trees.size(); ++ti) {
      const haar_tree& t = s.trees[ti];
      const std::string tname = sname + "." + detail::haar_where("trees", ti);
      const std::size_t n = t.nodes.size();
      require(n >= 1 && n <= 256, where, tname + ".nodes", "must hold 1..256 nodes", n);
      require(t.leaves.size() == n + 1, where, tname + ".leaves",
              "must hold one more value than the tree has nodes (" + std::to_string(n + 1) + ")",
              t.leaves.size());
      for (std::size_t li = 0; li < t.leaves.size(); ++li)
        require(std::isfinite(t.leaves[li]), where, tname + "." + detail::haar_where("leaves", li),
                "must be finite", t.leaves[li]);
      for (std::size_t ni = 0; ni < n; ++ni) {
        const haar_node& node = t.nodes[ni];
        const std::string nname = tname + "." + detail::haar_where("nodes", ni);
        require(node.feature >= 0 && static_cast<std::size_t>(node.feature) < c.features.size(),
                where, nname + ".feature",
                "must index the " + std::to_string(c.features.size()) + " features", node.feature);
        require(std::isfinite(node.threshold), where, nname + ".threshold", "must be finite",
                node.threshold);
        for (const auto& [child, cname] : {std::pair{node.left, "left"}, {node.right, "right"}}) {
          const bool ok =
              child > 0
                  ? (static_cast<std::size_t>(child) > ni && static_cast<std::size_t>(child) < n)
                  : static_cast<std::size_t>(-static_cast<long long>(child)) < t.leaves.size();
          require(ok, where, nname + "." + cname,
                  "must be a later node (1.." + std::to_string(n - 1) + ") or a leaf (0..-" +
                      std::to_string(n) + ")",
                  child);
        }
      }
    }
  }
}

}  // namespace articulate
