#pragma once
// What the chapter-3 forearm tracker returns for a frame: per arm its state (Fig. 3.12(c):
// tracking, re-detecting, lost), the active model (Fig. 3.6), the forearm and the scores
// that drove the model switch (Fig. 3.7); and the head box used.

#include <articulate/core/joints.hpp>
#include <articulate/core/rect.hpp>
#include <articulate/detect/colour_forearm_tracking.hpp>

#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string_view>

namespace articulate {

/// An arm's state in a frame.
enum class arm_state : unsigned char {
  tracking,      ///< tracked from the previous frame, or the hand held (arm_result::held)
  re_detecting,  ///< the forearm was (re-)detected in this frame (sec. 3.2.2)
  lost           ///< no forearm: never found, lost and waiting for the 5-frame throttle, or no head
};

[[nodiscard]] constexpr std::string_view name_of(arm_state s) noexcept {
  switch (s) {
    case arm_state::tracking:
      return "tracking";
    case arm_state::re_detecting:
      return "re_detecting";
    case arm_state::lost:
      return "lost";
  }
  return "?";
}

/// One arm's outcome.
struct arm_result {
  arm_state state = arm_state::lost;
  forearm_model model = forearm_model::lateral;  ///< valid unless lost
  forearm_segment forearm;                       ///< elbow and hand centre, px; valid unless lost
  forearm_placement placement;                   ///< the active model's placement
  double fullness = 0;                           ///< Fig. 3.7, of the active model
  double coverage = 0;
  double lm_cost = 0;            ///< sum of squared eq. 3.3 residuals after the LM (0 when held)
  bool lost_this_frame = false;  ///< loss detected in this frame (sec. 3.2.4), even if then held
  bool switched = false;         ///< the model changed in this frame
  /// The arm was lost and waits for its re-detection (the 5-frame throttle): its hand is
  /// held by the pointing circle (forearm_tracker_options::hold_hand), or a bare forearm
  /// by the lateral model (hold_forearm); state tracking.
  bool held = false;
};

struct forearm_frame_result {
  std::array<arm_result, 2> arms;  ///< [0] the subject's left arm, [1] the right
  std::optional<rect> head;        ///< the head box used (given, found, or the last found)
  bool head_found = false;         ///< the head source found a head in this frame
  double elapsed_ms = 0;

  /// The project's joints in pixels (u, v; NaN where unknown): elbow_*, hand_* for arms
  /// not lost; with a head, top_head, lower_neck and the shoulders where the arm model
  /// places them; pelvis always NaN.
  [[nodiscard]] std::array<point2d, joint_count> joints(
      const colour_forearm_options& o = {}) const {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    std::array<point2d, joint_count> out;
    out.fill(point2d(nan, nan));
    if (head) {
      const double h = static_cast<double>(head->height);
      const double cx = static_cast<double>(head->x) + 0.5 * static_cast<double>(head->width);
      out[index_of(joint::top_head)] = point2d(cx, static_cast<double>(head->y));
      out[index_of(joint::lower_neck)] = point2d(cx, static_cast<double>(head->y) + 1.25 * h);
      out[index_of(joint::shoulder_l)] = shoulder_for(*head, arm_side::left, o);
      out[index_of(joint::shoulder_r)] = shoulder_for(*head, arm_side::right, o);
    }
    const joint elbows[2] = {joint::elbow_l, joint::elbow_r},
                hands[2] = {joint::hand_l, joint::hand_r};
    for (int a = 0; a < 2; ++a) {
      const auto& r = arms[static_cast<std::size_t>(a)];
      if (r.state == arm_state::lost) continue;
      out[index_of(elbows[a])] = r.forearm.elbow;
      out[index_of(hands[a])] = r.forearm.hand;
    }
    return out;
  }
};

}  // namespace articulate
