#pragma once
// A tree of named 2-D joints (thesis sec. 4.2, Fig. 4.1a): X^i is the sub-tree rooted at
// joint i, c^k(i) its k-th child. The tree is validated once, on construction: exactly one
// root, every parent index in range, no cycle, every joint reachable from the root.
// The bottom-up search (sec. 4.5) walks `post_order()` (children before parents).

#include <articulate/core/coordinates.hpp>
#include <articulate/core/error.hpp>

#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace articulate::search {

/// Parent index of the root.
inline constexpr index_t no_parent = -1;

/// An immutable validated joint tree. Joints are indexed 0..size()-1 in the order given.
class joint_tree {
 public:
  joint_tree() = default;

  /// `names[i]` is joint i's name, `parents[i]` its parent index or no_parent for the root.
  /// Throws articulate::invalid_argument naming 'parents' (two roots, no root, an index out
  /// of range, a cycle, an unreachable joint) or 'names' (size mismatch, empty, duplicate).
  joint_tree(std::vector<std::string> names, std::vector<index_t> parents)
      : names_(std::move(names)), parents_(std::move(parents)) {
    constexpr std::string_view where = "articulate::search::joint_tree";
    const auto n = static_cast<index_t>(names_.size());
    require(n > 0, where, "names", "must name at least one joint", n);
    require(static_cast<index_t>(parents_.size()) == n, where, "parents",
            "must have one entry per name (" + std::to_string(n) + ")", parents_.size());
    for (index_t i = 0; i < n; ++i)
      for (index_t k = 0; k < i; ++k)
        require(names_[static_cast<std::size_t>(i)] != names_[static_cast<std::size_t>(k)], where,
                "names", "must be unique", names_[static_cast<std::size_t>(i)]);
    root_ = no_parent;
    for (index_t i = 0; i < n; ++i) {
      const index_t p = parents_[static_cast<std::size_t>(i)];
      if (p == no_parent) {
        require(root_ == no_parent, where, "parents",
                "must have exactly one root (no_parent entry); found two roots",
                "joints " + std::to_string(root_) + " and " + std::to_string(i));
        root_ = i;
      } else {
        require(p >= 0 && p < n, where, "parents", "must hold indices of joints or no_parent",
                "parents[" + std::to_string(i) + "] = " + std::to_string(p));
        require(p != i, where, "parents", "must not make a joint its own parent (a cycle)",
                "parents[" + std::to_string(i) + "] = " + std::to_string(p));
      }
    }
    require(root_ != no_parent, where, "parents",
            "must have exactly one root; found none (a cycle)", n);
    children_.assign(static_cast<std::size_t>(n), {});
    for (index_t i = 0; i < n; ++i)
      if (i != root_)
        children_[static_cast<std::size_t>(parents_[static_cast<std::size_t>(i)])].push_back(i);
    // Pre-order from the root; a joint never visited lies on a cycle detached from the root.
    std::vector<index_t> pre;
    pre.reserve(static_cast<std::size_t>(n));
    std::vector<index_t> stack{root_};
    while (!stack.empty()) {
      const index_t j = stack.back();
      stack.pop_back();
      pre.push_back(j);
      const auto& ch = children_[static_cast<std::size_t>(j)];
      for (auto it = ch.rbegin(); it != ch.rend(); ++it) stack.push_back(*it);
    }
    if (static_cast<index_t>(pre.size()) != n) {
      std::vector<bool> seen(static_cast<std::size_t>(n), false);
      for (index_t j : pre) seen[static_cast<std::size_t>(j)] = true;
      index_t lost = 0;
      while (seen[static_cast<std::size_t>(lost)]) ++lost;
      throw_invalid_argument(
          where, "parents",
          "must connect every joint to the root; joint is on a cycle / unreachable",
          names_[static_cast<std::size_t>(lost)]);
    }
    pre_order_ = pre;
    post_order_.assign(pre.rbegin(), pre.rend());  // reverse pre-order: children first
  }

  [[nodiscard]] index_t size() const noexcept { return static_cast<index_t>(names_.size()); }
  [[nodiscard]] index_t root() const noexcept { return root_; }
  [[nodiscard]] index_t parent(index_t j) const { return parents_[static_cast<std::size_t>(j)]; }
  [[nodiscard]] const std::vector<index_t>& children(index_t j) const {
    return children_[static_cast<std::size_t>(j)];
  }
  [[nodiscard]] const std::string& name(index_t j) const {
    return names_[static_cast<std::size_t>(j)];
  }
  [[nodiscard]] const std::vector<std::string>& names() const noexcept { return names_; }
  [[nodiscard]] const std::vector<index_t>& parents() const noexcept { return parents_; }
  /// Joints with every parent before its children (root first).
  [[nodiscard]] const std::vector<index_t>& pre_order() const noexcept { return pre_order_; }
  /// Joints with every child before its parent (root last): the bottom-up order of sec. 4.5.
  [[nodiscard]] const std::vector<index_t>& post_order() const noexcept { return post_order_; }
  /// Index of the joint called `name`, or no_parent when there is none.
  [[nodiscard]] index_t find(std::string_view name) const noexcept {
    for (std::size_t i = 0; i < names_.size(); ++i)
      if (names_[i] == name) return static_cast<index_t>(i);
    return no_parent;
  }

 private:
  std::vector<std::string> names_;
  std::vector<index_t> parents_;
  std::vector<std::vector<index_t>> children_;
  std::vector<index_t> pre_order_, post_order_;
  index_t root_ = no_parent;
};

}  // namespace articulate::search
