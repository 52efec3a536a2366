#pragma once
// What the colour-photograph pose estimator returns for one image.

#include <articulate/core/coordinates.hpp>
#include <articulate/core/joints.hpp>
#include <articulate/detect/colour_head_finder.hpp>

#include <array>
#include <vector>

namespace articulate {

/// One ranked candidate pose of one person, in image pixels (x = column, y = row).
struct image_pose_candidate {
  std::array<point2d, joint_count> joints{};  ///< indexed by index_of(joint); _l = subject's left
  point2d wrist_l = point2d::Zero(), wrist_r = point2d::Zero();  ///< the wrists (see options)
  double score = 0.0;  ///< Psi of eq. 4.1 (lower is better) per pixel of limb area
};

/// One person: the head that anchored the search and its candidates, best first.
struct image_person {
  detect::head_hypothesis head;
  bool facing_camera = true;  ///< false: seen from behind (left and right swapped)
  double confidence = 0.0;    ///< head score - psi_weight * best score (sorted by it, best first)
  std::vector<image_pose_candidate> candidates;
};

/// All people found, most confident first; empty when no head was found (no person).
struct image_pose_result {
  std::vector<image_person> people;
  std::size_t heads_found = 0;  ///< head hypotheses before the person threshold
  std::size_t faces_found = 0;  ///< faces reported by the face source
};

}  // namespace articulate
