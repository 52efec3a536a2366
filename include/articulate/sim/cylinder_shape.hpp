#pragma once
// The cylinder model (body_shape, sec. 7.2) that best stands for a simulated subject
// (sim::subject_shape): what the tracker should use for subject A-E, and what chapter 8's
// shape estimation should find.

#include <articulate/body/upper_body.hpp>
#include <articulate/sim/body.hpp>

namespace articulate::sim {

/// The cylinders of `s`: widths are diameters (twice the radii; the forearm the mean of the
/// elbow's and wrist's), the head from the lower neck (neck and head heights), the forearm
/// to the middle of the hand (the model's hand point). Metres.
[[nodiscard]] inline body_shape cylinder_shape(const subject_shape& s) {
  body_shape b;
  b.head_width = 2 * s.head_half_width;
  b.head_length = s.neck_length + s.head_height;
  b.torso_width = 2 * s.torso_half_width;
  b.torso_depth = 2 * s.torso_half_depth;
  b.torso_length = s.torso_length;
  b.shoulder_width = s.shoulder_width;
  b.upper_arm_width = 2 * s.upper_arm_radius;
  b.upper_arm_length = s.upper_arm_length;
  b.forearm_width = s.elbow_radius + s.wrist_radius;
  b.forearm_length = s.forearm_length + 0.5 * s.hand_length;
  b.shoulder_drop = s.shoulder_drop;
  return b;
}

}  // namespace articulate::sim
