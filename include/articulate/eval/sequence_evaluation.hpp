#pragma once
// Evaluation of an estimated pose sequence against its ground truth (sec. 7.4.1):
// per-joint and pooled image errors (px), depth errors (m), 3-D errors (m, with a
// camera), the success rate, and the fraction of joints within 10 cm in 3-D.
//
// Protocol, fixed so that numbers are comparable between estimators:
//  - every frame of the truth is one trial; the estimate's frames are matched by number;
//  - a truth frame absent from the estimate is "missing", one whose estimate has no
//    joint at all is "no pose", one with some joints is "partial": all three are
//    failures of the success rate and are never skipped;
//  - a truth frame with no joint inside the image (the subject has left the view,
//    out_of_view) has one right answer, "no pose": it is a success exactly when the
//    estimate has no joint, and a failure when the estimator reports a pose there (or
//    the frame is missing). The thesis's sequences never lose their subject; a
//    tracker that sees nobody and says so is right, one that reports a pose is not;
//  - a joint without an estimate is "not within 10 cm";
//  - error means are reported twice: over every frame where the joint was estimated,
//    and over the successful frames only, as the thesis's Fig. 7.10 does ("the
//    statistics shown are for frames that are successful");
//  - estimate frames absent from the truth are ignored and counted.

#include <articulate/core/camera.hpp>
#include <articulate/core/error.hpp>
#include <articulate/eval/accumulator.hpp>
#include <articulate/eval/joint_error.hpp>
#include <articulate/eval/pose_sequence.hpp>
#include <articulate/eval/success.hpp>

#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace articulate::eval {

enum class frame_status {
  complete,  ///< every joint estimated
  partial,   ///< some joints estimated (a failure)
  no_pose,   ///< the estimator returned no joint for the frame (a failure)
  missing,   ///< the frame is absent from the estimate (a failure)
};

[[nodiscard]] constexpr std::string_view name_of(frame_status s) noexcept {
  switch (s) {
    case frame_status::complete:
      return "complete";
    case frame_status::partial:
      return "partial";
    case frame_status::no_pose:
      return "no_pose";
    case frame_status::missing:
      return "missing";
  }
  return "unknown";
}

/// The errors of one frame. Entries are NaN where unavailable (joint not estimated,
/// no depth, no camera for world_m).
struct frame_evaluation {
  int frame = 0;
  frame_status status = frame_status::missing;
  std::array<double, joint_count> image_px{};
  std::array<double, joint_count> depth_m{};
  std::array<double, joint_count> world_m{};
  double max_image_px = std::numeric_limits<double>::infinity();    ///< +inf unless complete
  double mean_image_px = std::numeric_limits<double>::quiet_NaN();  ///< over estimated joints
  bool out_of_view = false;  ///< no truth joint inside the image: "no pose" is the success
  bool success = false;
};

/// Statistics of one joint (or of all joints pooled).
struct joint_statistics {
  error_accumulator image_px;             ///< frames where the joint was estimated
  error_accumulator depth_m;              ///< ... and had depth in estimate and truth
  error_accumulator world_m;              ///< ... and a camera was given
  error_accumulator image_px_successful;  ///< successful frames only (Fig. 7.10)
  error_accumulator depth_m_successful;
  error_accumulator world_m_successful;
  rate_counter estimated;  ///< estimated / truth frames
  rate_counter within;     ///< within within_m in 3-D / truth joints with depth (camera only)

  joint_statistics& operator+=(const joint_statistics& o) noexcept {
    image_px += o.image_px;
    depth_m += o.depth_m;
    world_m += o.world_m;
    image_px_successful += o.image_px_successful;
    depth_m_successful += o.depth_m_successful;
    world_m_successful += o.world_m_successful;
    estimated += o.estimated;
    within += o.within;
    return *this;
  }
};

/// Everything that pools across sequences (per category, per subject and model).
struct evaluation_summary {
  std::array<joint_statistics, joint_count> joints{};
  joint_statistics overall;  ///< all joints pooled
  rate_counter success;      ///< successful frames / truth frames
  std::size_t complete_frames = 0;
  std::size_t partial_frames = 0;
  std::size_t no_pose_frames = 0;
  std::size_t missing_frames = 0;
  std::size_t out_of_view_frames = 0;  ///< truth frames with no joint in the image

  [[nodiscard]] std::size_t frames() const noexcept { return success.trials; }
  [[nodiscard]] std::size_t failed_frames() const noexcept { return success.trials - success.hits; }

  evaluation_summary& operator+=(const evaluation_summary& o) noexcept {
    for (std::size_t j = 0; j < joint_count; ++j) joints[j] += o.joints[j];
    overall += o.overall;
    success += o.success;
    complete_frames += o.complete_frames;
    partial_frames += o.partial_frames;
    no_pose_frames += o.no_pose_frames;
    missing_frames += o.missing_frames;
    out_of_view_frames += o.out_of_view_frames;
    return *this;
  }
};

struct evaluation_options {
  success_options success{};  ///< default 15 px at 176 wide, 10 cm (sec. 7.4.1)
  /// Without a camera: the image width the threshold is scaled to. Pixels, default 176
  /// (the SR3000), range [1, inf).
  index_t image_width = 176;
  /// Without a camera: with image_width, the image out_of_view frames are judged in.
  /// Pixels, default 144, range [1, inf).
  index_t image_height = 144;
};

struct evaluation_result {
  std::vector<frame_evaluation> frames;  ///< one per truth frame, in frame order
  evaluation_summary summary;
  double threshold_px = 0;                    ///< the scaled success threshold used
  bool has_world = false;                     ///< 3-D errors and within-10cm were computed
  std::size_t unmatched_estimate_frames = 0;  ///< estimate frames not in the truth (ignored)
};

namespace detail {

inline void check_truth(const pose_sequence& truth, std::string_view where) {
  require(!truth.empty(), where, "truth", "must have at least one frame", 0);
  for (const auto& [frame, joints] : truth)
    for (std::size_t j = 0; j < joint_count; ++j)
      if (!joints[j].has_image())
        throw_invalid_argument(where, "truth",
                               "must give a finite (u, v) for every joint of every frame",
                               "frame " + std::to_string(frame) + " joint " +
                                   std::string(joint_names[j]) + " without one");
}

inline evaluation_result evaluate(const pose_sequence& truth, const pose_sequence& estimate,
                                  const pinhole_camera* camera, index_t width, index_t height,
                                  const evaluation_options& options, std::string_view where) {
  options.success.validate(where);
  check_truth(truth, where);
  evaluation_result result;
  result.threshold_px = success_threshold(width, options.success);
  result.has_world = camera != nullptr;
  result.frames.reserve(truth.size());
  auto& s = result.summary;
  const frame_joints nothing{};
  for (const auto& [frame, t] : truth) {
    frame_evaluation fe;
    fe.frame = frame;
    const auto found = estimate.find(frame);
    const frame_joints& e = found == estimate.end() ? nothing : found->second;
    const std::size_t n = estimated_joints(e);
    fe.status = found == estimate.end() ? frame_status::missing
                : n == joint_count      ? frame_status::complete
                : n == 0                ? frame_status::no_pose
                                        : frame_status::partial;
    double sum = 0;
    for (std::size_t j = 0; j < joint_count; ++j) {
      fe.image_px[j] = image_error(e[j], t[j]);
      fe.depth_m[j] = depth_error(e[j], t[j]);
      fe.world_m[j] =
          camera ? world_error(e[j], t[j], *camera) : std::numeric_limits<double>::quiet_NaN();
      if (std::isfinite(fe.image_px[j])) sum += fe.image_px[j];
    }
    if (n > 0) fe.mean_image_px = sum / static_cast<double>(n);
    fe.max_image_px = max_image_error(e, t);
    fe.out_of_view = out_of_view(t, width, height);
    fe.success =
        fe.out_of_view ? fe.status == frame_status::no_pose : fe.max_image_px < result.threshold_px;
    s.out_of_view_frames += fe.out_of_view ? 1 : 0;

    switch (fe.status) {
      case frame_status::complete:
        ++s.complete_frames;
        break;
      case frame_status::partial:
        ++s.partial_frames;
        break;
      case frame_status::no_pose:
        ++s.no_pose_frames;
        break;
      case frame_status::missing:
        ++s.missing_frames;
        break;
    }
    s.success.add(fe.success);
    for (std::size_t j = 0; j < joint_count; ++j) {
      for (joint_statistics* js : {&s.joints[j], &s.overall}) {
        js->image_px.add(fe.image_px[j]);
        js->depth_m.add(fe.depth_m[j]);
        js->world_m.add(fe.world_m[j]);
        if (fe.success) {
          js->image_px_successful.add(fe.image_px[j]);
          js->depth_m_successful.add(fe.depth_m[j]);
          js->world_m_successful.add(fe.world_m[j]);
        }
        js->estimated.add(e[j].has_image());
        // NaN (not estimated, no depth) compares false: not within.
        if (camera && t[j].has_depth()) js->within.add(fe.world_m[j] < options.success.within_m);
      }
    }
    result.frames.push_back(fe);
  }
  for (const auto& entry : estimate)
    result.unmatched_estimate_frames += truth.count(entry.first) ? 0 : 1;
  return result;
}

}  // namespace detail

/// Image and depth errors and the success rate, without 3-D errors. The success
/// threshold is scaled to options.image_width, and out-of-view frames are judged in an
/// image_width x image_height image. Throws invalid_argument naming "truth" for an empty
/// truth or a truth joint without (u, v), and naming the option for a bad option.
/// Allocates the per-frame records.
[[nodiscard]] inline evaluation_result evaluate_sequence(const pose_sequence& truth,
                                                         const pose_sequence& estimate,
                                                         const evaluation_options& options = {}) {
  constexpr std::string_view where = "articulate::eval::evaluate_sequence";
  require(options.image_width > 0, where, "image_width", "must be > 0", options.image_width);
  require(options.image_height > 0, where, "image_height", "must be > 0", options.image_height);
  return detail::evaluate(truth, estimate, nullptr, options.image_width, options.image_height,
                          options, where);
}

/// As above, plus 3-D errors and the within-10cm fraction by back-projecting (u, v, z)
/// through `camera`; the threshold is scaled to camera.width and out-of-view frames are
/// judged in the camera's image (options.image_width and image_height are not used).
/// Throws invalid_argument naming the camera field for an invalid camera.
[[nodiscard]] inline evaluation_result evaluate_sequence(const pose_sequence& truth,
                                                         const pose_sequence& estimate,
                                                         const pinhole_camera& camera,
                                                         const evaluation_options& options = {}) {
  constexpr std::string_view where = "articulate::eval::evaluate_sequence";
  camera.validate(where);
  return detail::evaluate(truth, estimate, &camera, camera.width, camera.height, options, where);
}

}  // namespace articulate::eval
