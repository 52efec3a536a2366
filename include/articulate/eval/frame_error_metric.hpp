#pragma once
// The error of a whole candidate pose against the truth, as a policy: rank-N statistics
// (sec. 4.6) use the mean image error of the joints, sec. 6.5 (Fig. 6.8) ranks by the
// 3-D joint error. Any callable (estimate, truth) -> double fits; a pose that lacks a
// joint must score +infinity so it is never preferred to a complete one.

#include <articulate/core/camera.hpp>
#include <articulate/eval/joint_error.hpp>
#include <articulate/eval/pose_sequence.hpp>

#include <concepts>
#include <limits>

namespace articulate::eval {

template <class Metric>
concept frame_error_metric =
    requires(const Metric& m, const frame_joints& estimate, const frame_joints& truth) {
      { m(estimate, truth) } -> std::convertible_to<double>;
    };

/// Mean image error of the nine joints in pixels (sec. 4.6); +inf if a joint is missing.
struct mean_image_error {
  [[nodiscard]] double operator()(const frame_joints& estimate,
                                  const frame_joints& truth) const noexcept {
    double sum = 0;
    for (std::size_t j = 0; j < joint_count; ++j) {
      const double e = image_error(estimate[j], truth[j]);
      if (!std::isfinite(e)) return std::numeric_limits<double>::infinity();
      sum += e;
    }
    return sum / static_cast<double>(joint_count);
  }
};

/// Mean 3-D joint error in metres through `camera` (sec. 6.5); +inf if a joint or its
/// depth is missing.
struct mean_world_error {
  pinhole_camera camera;
  [[nodiscard]] double operator()(const frame_joints& estimate,
                                  const frame_joints& truth) const noexcept {
    double sum = 0;
    for (std::size_t j = 0; j < joint_count; ++j) {
      const double e = world_error(estimate[j], truth[j], camera);
      if (!std::isfinite(e)) return std::numeric_limits<double>::infinity();
      sum += e;
    }
    return sum / static_cast<double>(joint_count);
  }
};

}  // namespace articulate::eval
