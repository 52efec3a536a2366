#pragma once
// What the stereo arm tracker (estimators/stereo_arm_tracker.hpp) returns for a frame.

#include <articulate/body/stereo_arm_model.hpp>
#include <articulate/core/joints.hpp>
#include <articulate/detect/non_torso_points.hpp>

#include <cstddef>
#include <limits>
#include <optional>
#include <string_view>
#include <vector>

namespace articulate {

enum class stereo_arm_status {
  tracking,  ///< a pose: the head was anchored and the APF ran
  no_head,   ///< the head source found no head: no pose
  no_depth,  ///< a head, but too few depths under it to anchor it in 3-D: no pose
};

[[nodiscard]] constexpr std::string_view name_of(stereo_arm_status s) noexcept {
  switch (s) {
    case stereo_arm_status::tracking:
      return "tracking";
    case stereo_arm_status::no_head:
      return "no_head";
    case stereo_arm_status::no_depth:
      return "no_depth";
  }
  return "unknown";
}

/// One particle of the final set: its state, its objective and its joints.
struct stereo_arm_candidate {
  stereo_arm_state state = stereo_arm_state::Zero();
  double score = 0;  ///< the objective: distinct non-torso points explained
  joint_positions joints{};
};

struct stereo_arm_frame_result {
  stereo_arm_status status = stereo_arm_status::no_head;
  std::size_t frame = 0;            ///< the tracker's frame counter (0 = the first frame tracked)
  bool restarted = false;           ///< the APF started from the predefined postures (sec. 6.3.3)
  std::optional<head_anchor> head;  ///< the anchored head, when found
  /// The best particle of any layer; valid when status == tracking.
  stereo_arm_candidate best;
  /// Up to options.top_candidates distinct particles, best score first (Rank-N, sec. 6.4);
  /// top.front() is `best`. Empty without a pose.
  std::vector<stereo_arm_candidate> top;
  std::size_t non_torso_points = 0;  ///< |I_nt| (after the box removal and subsampling)
  std::size_t evaluations = 0;       ///< objective evaluations this frame
  std::size_t layers = 0;            ///< APF layers run
  double head_ms = 0;                ///< finding and anchoring the head
  double points_ms = 0;              ///< the box removal
  double apf_ms = 0;                 ///< the APF

  [[nodiscard]] bool has_pose() const noexcept { return status == stereo_arm_status::tracking; }
  /// The joints in camera coordinates (metres), pelvis NaN; all NaN without a pose.
  [[nodiscard]] joint_positions joints() const {
    if (has_pose()) return best.joints;
    joint_positions none;
    for (auto& j : none) j = point3d::Constant(std::numeric_limits<double>::quiet_NaN());
    return none;
  }
};

}  // namespace articulate
