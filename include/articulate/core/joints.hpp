#pragma once
// The upper-body joints shared by every estimator, the data formats (joint_names are the
// names in joints.csv's joint column) and the evaluation. "_l" is the subject's left.

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

#include <Eigen/Core>

namespace articulate {

enum class joint : unsigned char {
  top_head,
  lower_neck,
  pelvis,
  shoulder_l,
  shoulder_r,
  elbow_l,
  elbow_r,
  hand_l,
  hand_r,
};

inline constexpr std::size_t joint_count = 9;

inline constexpr std::array<std::string_view, joint_count> joint_names = {
    "top_head", "lower_neck", "pelvis", "shoulder_l", "shoulder_r",
    "elbow_l",  "elbow_r",    "hand_l", "hand_r"};

inline constexpr std::array<joint, joint_count> all_joints = {
    joint::top_head, joint::lower_neck, joint::pelvis, joint::shoulder_l, joint::shoulder_r,
    joint::elbow_l,  joint::elbow_r,    joint::hand_l, joint::hand_r};

[[nodiscard]] constexpr std::size_t index_of(joint j) noexcept {
  return static_cast<std::size_t>(j);
}
[[nodiscard]] constexpr std::string_view name_of(joint j) noexcept {
  return joint_names[index_of(j)];
}

/// The joint with this name, or nothing for an unknown name.
[[nodiscard]] constexpr std::optional<joint> joint_from_name(std::string_view name) noexcept {
  for (std::size_t i = 0; i < joint_count; ++i)
    if (joint_names[i] == name) return all_joints[i];
  return std::nullopt;
}

/// 3-D joint positions in camera coordinates (metres), indexed by index_of(joint).
using joint_positions = std::array<Eigen::Vector3d, joint_count>;

}  // namespace articulate
