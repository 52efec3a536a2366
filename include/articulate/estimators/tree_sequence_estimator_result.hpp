#pragma once
// What the chapter-4 tree sequence estimator returns for a frame.

#include <articulate/core/joints.hpp>
#include <articulate/core/rect.hpp>
#include <articulate/search/tree_search_result.hpp>
#include <articulate/search/upper_body_model.hpp>

#include <array>
#include <cstddef>
#include <limits>
#include <optional>
#include <vector>

namespace articulate {

enum class tree_sequence_status {
  no_head,      ///< no head yet: nothing to anchor the first search (no pose)
  anchored,     ///< a full search rooted at the head (first frame or re-anchored)
  tracked,      ///< the sequence search of sec. 4.7 from the previous candidates
  no_candidate  ///< the search admitted nothing (no pose; the next frame re-anchors)
};

struct tree_sequence_result {
  tree_sequence_status status = tree_sequence_status::no_head;
  std::vector<search::tree_candidate> candidates;  ///< best first (model joint indices)
  std::optional<rect> head;
  std::size_t psi_evals = 0;
  double elapsed_ms = 0;

  /// Candidate k's joints in the project layout (pixels); NaN when there is no candidate k.
  [[nodiscard]] std::array<point2d, joint_count> joints(std::size_t k = 0) const {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    std::array<point2d, joint_count> out;
    out.fill(point2d(nan, nan));
    if (k >= candidates.size()) return out;
    for (std::size_t j = 0; j < joint_count; ++j) {
      const auto i = static_cast<std::size_t>(search::upper_body_index(all_joints[j]));
      if (i < candidates[k].joints.size()) out[j] = candidates[k].joints[i].template cast<double>();
    }
    return out;
  }
};

}  // namespace articulate
