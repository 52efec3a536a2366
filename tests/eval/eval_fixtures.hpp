#pragma once
// Small hand-made poses shared by the eval tests.
#include <articulate/eval/pose_sequence.hpp>

#include <cmath>
#include <limits>

namespace eval_test {

using namespace articulate;
using namespace articulate::eval;

inline constexpr double qnan = std::numeric_limits<double>::quiet_NaN();

/// A truth pose: joint j at (20 + 10 j, 30 + 5 j), depth 2 + 0.1 j metres.
inline frame_joints truth_pose(double shift_u = 0) {
  frame_joints f;
  for (std::size_t j = 0; j < joint_count; ++j)
    f[j] =
        joint_observation{20.0 + 10.0 * static_cast<double>(j) + shift_u,
                          30.0 + 5.0 * static_cast<double>(j), 2.0 + 0.1 * static_cast<double>(j)};
  return f;
}

/// `pose` with every joint moved by (du, dv) pixels and dz metres.
inline frame_joints moved(frame_joints pose, double du, double dv, double dz = 0) {
  for (auto& j : pose) {
    j.u += du;
    j.v += dv;
    j.z += dz;
  }
  return pose;
}

}  // namespace eval_test
