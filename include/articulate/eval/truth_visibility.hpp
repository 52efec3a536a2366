#pragma once
// What a depth sensor saw of a true pose: every joint in front of the camera in plain
// sight, some joint hidden behind another surface, some joint outside the image, or
// none inside it (the subject has left the view; the evaluation's right answer there
// is "no pose", sequence_evaluation.hpp).
// An evaluation split this way separates what a tracker gets wrong from what no
// tracker can see (an arm behind the body of a subject in profile), which an oracle
// such as ICP-GT is handed back at every reset (sec. 7.4.1).
//
// A joint is hidden when the nearest measured depth in the (2 window + 1)^2 pixels
// around its image point is more than `slack` metres in front of it. The joints lie
// on the limbs' axes, a limb's radius (5-10 cm) behind its own surface, so the slack
// must exceed the thickest limb's radius; 12 cm does for the chapter-7 bodies.
// Pixels without a measurement (0 or NaN) say nothing, and a joint without a depth
// (a 2-D truth) cannot be judged hidden. A joint is outside when its image point,
// rounded to the nearest pixel, is not in the frame (a truth joint without an image
// point counts as outside too).

#include <articulate/core/error.hpp>
#include <articulate/core/image.hpp>
#include <articulate/eval/pose_sequence.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <string_view>

namespace articulate::eval {

enum class truth_visibility : unsigned char {
  visible,  ///< every joint inside the image and not behind another surface
  hidden,   ///< every joint inside the image, some behind another surface
  outside,  ///< some joint outside the image, some inside
  absent,   ///< no joint inside the image: the subject has left the view
};

/// Every class, in the enum's order (tables index by it).
inline constexpr std::array<truth_visibility, 4> all_truth_visibilities = {
    truth_visibility::visible, truth_visibility::hidden, truth_visibility::outside,
    truth_visibility::absent};

[[nodiscard]] constexpr std::string_view name_of(truth_visibility v) noexcept {
  switch (v) {
    case truth_visibility::visible:
      return "visible";
    case truth_visibility::hidden:
      return "hidden";
    case truth_visibility::outside:
      return "outside";
    case truth_visibility::absent:
      return "absent";
  }
  return "unknown";
}

struct truth_visibility_options {
  /// How far behind the nearest surface a joint may lie and count as visible: metres,
  /// default 0.12 (above the thickest limb radius, see above), range [0, inf).
  double slack_m = 0.12;
  /// Half size of the (2 window + 1)^2 neighbourhood searched for that surface: pixels,
  /// default 1, range [0, 16].
  index_t window = 1;

  void validate(std::string_view where = "articulate::eval::truth_visibility_options") const {
    require(std::isfinite(slack_m) && slack_m >= 0, where, "slack_m", "must be finite and >= 0",
            slack_m);
    require(window >= 0 && window <= 16, where, "window", "must be in [0, 16]", window);
  }
};

/// The visibility class of the true pose `truth` in the depth frame `depth` (metres;
/// 0 or NaN = no measurement) it was seen in. Throws naming the option that is out of
/// range.
[[nodiscard]] inline truth_visibility classify_truth_visibility(
    const frame_joints& truth, image_view<const float> depth,
    const truth_visibility_options& options = {}) {
  options.validate("articulate::eval::classify_truth_visibility");
  if (out_of_view(truth, depth.width(), depth.height())) return truth_visibility::absent;
  bool hidden = false;
  for (const joint_observation& j : truth) {
    if (!in_image(j, depth.width(), depth.height())) return truth_visibility::outside;
    if (hidden || !j.has_depth()) continue;
    const auto x = static_cast<index_t>(std::round(j.u)), y = static_cast<index_t>(std::round(j.v));
    const index_t w = options.window;
    for (index_t yy = std::max<index_t>(0, y - w); yy <= std::min(depth.height() - 1, y + w); ++yy)
      for (index_t xx = std::max<index_t>(0, x - w); xx <= std::min(depth.width() - 1, x + w);
           ++xx) {
        const float d = depth(xx, yy);
        if (d > 0 && std::isfinite(d) && static_cast<double>(d) < j.z - options.slack_m)
          hidden = true;
      }
  }
  return hidden ? truth_visibility::hidden : truth_visibility::visible;
}

}  // namespace articulate::eval
