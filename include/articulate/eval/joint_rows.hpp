#pragma once
// Builds a pose_sequence from rows shaped like joints.csv ("frame,joint,u,v,z"), e.g.
// the examples' io::joint_row, without the library knowing any file format.

#include <articulate/core/error.hpp>
#include <articulate/core/joints.hpp>
#include <articulate/eval/pose_sequence.hpp>

#include <array>
#include <concepts>
#include <map>
#include <span>
#include <string>

namespace articulate::eval {

/// A row of joints.csv: an integer frame, a joint, and u, v, z numbers.
template <class Row>
concept joint_row_like = requires(const Row& r) {
  { r.frame } -> std::convertible_to<int>;
  { r.which } -> std::convertible_to<joint>;
  { r.u } -> std::convertible_to<double>;
  { r.v } -> std::convertible_to<double>;
  { r.z } -> std::convertible_to<double>;
};

/// The poses in `rows`. A joint absent from a frame's rows stays NaN (not estimated).
/// Throws invalid_argument naming "rows" for a negative frame number or for the same
/// (frame, joint) given twice (ambiguous input; never silently overwritten).
/// Infinite values are stored as they are and treated as "not there" by the metrics.
template <joint_row_like Row>
[[nodiscard]] pose_sequence to_pose_sequence(std::span<const Row> rows) {
  constexpr std::string_view where = "articulate::eval::to_pose_sequence";
  pose_sequence poses;
  std::map<int, std::array<bool, joint_count>> seen;
  for (const Row& r : rows) {
    const int frame = static_cast<int>(r.frame);
    require(frame >= 0, where, "rows", "must have frame numbers >= 0", frame);
    const auto j = index_of(static_cast<joint>(r.which));
    require(j < joint_count, where, "rows", "must name one of the nine joints", j);
    auto& flags = seen[frame];
    if (flags[j])
      throw_invalid_argument(
          where, "rows", "must give each (frame, joint) once",
          "frame " + std::to_string(frame) + " joint " + std::string(joint_names[j]) + " twice");
    flags[j] = true;
    poses[frame][j] = joint_observation{static_cast<double>(r.u), static_cast<double>(r.v),
                                        static_cast<double>(r.z)};
  }
  return poses;
}

}  // namespace articulate::eval
