#pragma once
// Success of a frame (sec. 7.4.1): "a frame in which the maximum joint error between
// the pose and the ground truth in the image plane is less than 15 pixels" at the
// SR3000's 176x144. Other sensors scale the threshold with the image width, so that
// it is the same fraction of the field of view (30.7 px at 360 wide, 54.5 px at 640).
// A frame whose estimate lacks any joint (no pose, NaN) has an infinite largest error:
// it fails, it is never skipped; except where the subject has left the view, whose
// success is "no pose" (sequence_evaluation.hpp).

#include <articulate/core/coordinates.hpp>
#include <articulate/core/error.hpp>
#include <articulate/eval/joint_error.hpp>
#include <articulate/eval/pose_sequence.hpp>

#include <cmath>
#include <limits>

namespace articulate::eval {

struct success_options {
  /// Largest image joint error of a success: pixels at reference_width, default 15
  /// (sec. 7.4.1), range (0, inf).
  double threshold_px = 15.0;
  /// Image width the threshold is stated for: pixels, default 176 (the SR3000), range
  /// [1, inf).
  index_t reference_width = 176;
  /// 3-D radius for "joint within 10 cm": metres, default 0.10 (as the SMMC-10 and EVAL
  /// benchmarks count), range (0, inf).
  double within_m = 0.10;

  void validate(std::string_view where = "articulate::eval::success_options") const {
    require(std::isfinite(threshold_px) && threshold_px > 0, where, "threshold_px",
            "must be finite and > 0", threshold_px);
    require(reference_width > 0, where, "reference_width", "must be > 0", reference_width);
    require(std::isfinite(within_m) && within_m > 0, where, "within_m", "must be finite and > 0",
            within_m);
  }
};

/// The success threshold in pixels for images `image_width` wide:
/// threshold_px * image_width / reference_width.
[[nodiscard]] inline double success_threshold(index_t image_width,
                                              const success_options& options = {}) {
  constexpr std::string_view where = "articulate::eval::success_threshold";
  options.validate(where);
  require(image_width > 0, where, "image_width", "must be > 0", image_width);
  return options.threshold_px * static_cast<double>(image_width) /
         static_cast<double>(options.reference_width);
}

/// The largest image error over the nine joints; +inf if the estimate (or truth) lacks
/// a joint.
[[nodiscard]] inline double max_image_error(const frame_joints& estimate,
                                            const frame_joints& truth) noexcept {
  double worst = 0;
  for (std::size_t j = 0; j < joint_count; ++j) {
    const double e = image_error(estimate[j], truth[j]);
    if (!std::isfinite(e)) return std::numeric_limits<double>::infinity();
    worst = e > worst ? e : worst;
  }
  return worst;
}

/// True when the largest image joint error is strictly below `threshold_px`
/// (use success_threshold to get it for a sensor).
[[nodiscard]] inline bool is_success(const frame_joints& estimate, const frame_joints& truth,
                                     double threshold_px) noexcept {
  return max_image_error(estimate, truth) < threshold_px;
}

}  // namespace articulate::eval
