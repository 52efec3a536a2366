#pragma once
// Poses of a sequence in the joints.csv layout (rows frame,joint,u,v,z), held in memory:
// for every frame, each joint's image point (u, v) in pixels and depth z in metres.
//
// "Not there" is NaN, exactly as in joints.csv: an estimator that returned no pose for
// a frame writes NaN for it. The evaluation never skips such frames: a joint without
// an image point is an unestimated joint, and a frame with one is a failure (sec. 7.4.1).
// A joint with an image point but no depth is a 2-D estimate (ch. 3-5 estimators):
// its image error counts, its depth and 3-D errors are unavailable.

#include <articulate/core/joints.hpp>

#include <array>
#include <cmath>
#include <limits>
#include <map>

namespace articulate::eval {

/// One joint as a sensor sees it: image point (u = column, v = row) and depth z (metres).
struct joint_observation {
  double u = std::numeric_limits<double>::quiet_NaN();
  double v = std::numeric_limits<double>::quiet_NaN();
  double z = std::numeric_limits<double>::quiet_NaN();

  /// True when the image point is a finite pair (the joint was estimated).
  [[nodiscard]] bool has_image() const noexcept { return std::isfinite(u) && std::isfinite(v); }
  /// True when the depth is a positive finite number (0 and NaN mean no depth).
  [[nodiscard]] bool has_depth() const noexcept { return std::isfinite(z) && z > 0; }
};

/// The nine joints of one frame, indexed by index_of(joint). Default: all NaN (no pose).
using frame_joints = std::array<joint_observation, joint_count>;

/// Frame number -> joints. Ordered by frame; a frame not in the map is "missing".
using pose_sequence = std::map<int, frame_joints>;

/// True when every joint of the frame has an image point (a complete pose).
[[nodiscard]] inline bool has_pose(const frame_joints& f) noexcept {
  for (const auto& j : f)
    if (!j.has_image()) return false;
  return true;
}

/// True when the joint has an image point that, rounded to the nearest pixel, lies in a
/// width x height image.
[[nodiscard]] inline bool in_image(const joint_observation& j, long long width,
                                   long long height) noexcept {
  if (!j.has_image()) return false;
  const double u = std::round(j.u), v = std::round(j.v);
  return u >= 0 && v >= 0 && u < static_cast<double>(width) && v < static_cast<double>(height);
}

/// True when no joint of the frame lies in a width x height image: a true pose so
/// judged is a subject who has left the view.
[[nodiscard]] inline bool out_of_view(const frame_joints& f, long long width,
                                      long long height) noexcept {
  for (const auto& j : f)
    if (in_image(j, width, height)) return false;
  return true;
}

/// Number of joints of the frame that have an image point.
[[nodiscard]] inline std::size_t estimated_joints(const frame_joints& f) noexcept {
  std::size_t n = 0;
  for (const auto& j : f) n += j.has_image() ? 1 : 0;
  return n;
}

}  // namespace articulate::eval
