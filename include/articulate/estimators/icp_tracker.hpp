#pragma once
// The ICP baseline of sec. 7.4.1 (after Grest, Woetzel and Koch, ref. [32]): articulated
// ICP of the chapter-7 cylinder model (fixed lengths and widths) to the depth points.
//
// Each iteration assigns every foreground depth point (on a grid) to the nearest
// cylinder surface of the current pose, then takes a Levenberg-Marquardt step on the 25
// body parameters minimising
//
//   sum_points (dist(p, axis) - radius)^2 + w_len^2 sum_limbs (|x_i - x_j| - l_ij)^2,
//
// the second sum holding the limb lengths fixed. The ICP error is the RMS point
// residual. Re-detection is the caller's: track_keep_last_pose() is ICP-LP (a frame whose
// error exceeds options.failure_error keeps the last frame's pose, status kept_last_pose);
// track() alone never re-detects. ICP-GT (reset to the ground truth when a joint is more
// than 15 px off) needs the truth and so lives in the evaluation program, through
// set_pose().

#include <articulate/body/upper_body.hpp>
#include <articulate/core/camera.hpp>
#include <articulate/core/error.hpp>
#include <articulate/core/image.hpp>
#include <articulate/estimators/lower_body_cut.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace articulate {

struct icp_tracker_options {
  /// The model's fixed lengths and widths (metres; see body_shape). Default: the average
  /// adult of body_shape.
  body_shape shape;
  /// Foreground: points nearer than this. Metres, default 3 (D_max of the range
  /// likelihood), range (0, inf).
  double max_depth = 3.0;
  /// The per-frame foreground limit is min(max_depth, farthest joint depth of the last
  /// pose + this): metres, default 0.6, range (0, inf). Keeps the wall and objects
  /// behind the subject out of the matching while leaving room for a step back.
  double foreground_margin = 0.6;
  /// Levenberg-Marquardt iterations per frame: default 12, range [1, 1000]. A frame
  /// ends early when a step cannot lower the cost.
  int iterations = 12;
  /// Point grid spacing in pixels at 176 wide (scaled with the camera width, at least
  /// 1 pixel): default 2, range (0, inf). Every fourth pixel: the fit needs far fewer
  /// points than the image has, and the cost is linear in them.
  double grid_step = 2.0;
  /// Length term weight: w_len = length_weight * sqrt(number of points), so the term
  /// keeps its say however many points match. Dimensionless, default 10, range (0, inf);
  /// large, as the lengths are meant to stay fixed.
  double length_weight = 10.0;
  /// Points farther than this from every cylinder surface are outliers with a constant
  /// residual (no gradient). Metres, default 0.25, range (0, inf): clutter and other
  /// people must not pull the model.
  double max_correspondence = 0.25;
  /// ICP-LP (track_keep_last_pose): a frame whose RMS error exceeds this keeps the last
  /// frame's pose. Metres, default 0.05, range (0, inf).
  double failure_error = 0.05;
  /// Margin of the hip and leg cut (cut_lower_body in lower_body_cut.hpp, with the
  /// torso-wide band). Metres past the torso's end, default 0.04; < 0 disables the cut
  /// (not validated).
  double lower_body_margin = 0.04;

  void validate(std::string_view where = "articulate::icp_tracker") const {
    shape.validate(where);
    require_positive(max_depth, where, "max_depth");
    require_positive(foreground_margin, where, "foreground_margin");
    require_positive(grid_step, where, "grid_step");
    require_positive(length_weight, where, "length_weight");
    require_positive(max_correspondence, where, "max_correspondence");
    require_positive(failure_error, where, "failure_error");
    require(iterations >= 1 && iterations <= 1000, where, "iterations", "must be in [1, 1000]",
            iterations);
  }
};

enum class icp_status { tracking, kept_last_pose, no_pose };

struct icp_frame_result {
  icp_status status = icp_status::no_pose;
  upper_body_pose pose;
  double error = std::numeric_limits<double>::infinity();  ///< RMS point residual, metres
  std::size_t points = 0;
  [[nodiscard]] joint_positions joints() const { return pose.joints(); }
};

class icp_tracker {
 public:
  explicit icp_tracker(const pinhole_camera& camera, const icp_tracker_options& options = {})
      : camera_(camera), options_(options) {
    camera_.validate("articulate::icp_tracker");
    options_.validate();
  }

  void set_pose(const upper_body_pose& pose) {
    pose.validate("articulate::icp_tracker::set_pose");
    pose_ = pose;
  }
  [[nodiscard]] const std::optional<upper_body_pose>& pose() const noexcept { return pose_; }

  /// Aligns the model to one frame (metres, 0/NaN = none), starting from the last pose.
  /// Without a pose (set_pose never called) it reports no_pose: ICP cannot initialise.
  icp_frame_result track(image_view<const float> depth_in) {
    require(depth_in.width() == camera_.width && depth_in.height() == camera_.height,
            "articulate::icp_tracker::track", "depth", "must have the camera's size", [&] {
              return std::to_string(depth_in.width()) + "x" + std::to_string(depth_in.height());
            });
    icp_frame_result r;
    if (!pose_) return r;
    double farthest = 0;
    for (const auto& j : pose_->joints()) farthest = std::max(farthest, j.z());
    const double d_max = std::min(options_.max_depth, farthest + options_.foreground_margin);
    // The torso-wide band: sparing the hanging hands would leave the outer thighs to the
    // point matching, which assigns them to the nearest cylinder like body points.
    const image<float> upper =
        cut_lower_body(depth_in, camera_, *pose_, options_.shape, options_.lower_body_margin,
                       lower_body_band::torso_width);
    const image_view<const float> depth = upper.size() ? image_view<const float>(upper) : depth_in;
    std::vector<Eigen::Vector3d> points;
    const double step =
        std::max(1.0, options_.grid_step * static_cast<double>(camera_.width) / 176.0);
    for (double y = 0; y < static_cast<double>(camera_.height); y += step)
      for (double x = 0; x < static_cast<double>(camera_.width); x += step) {
        const float d = depth(static_cast<index_t>(x), static_cast<index_t>(y));
        if (has_depth(d) && d < d_max) points.push_back(camera_.back_project(x, y, d));
      }
    r.points = points.size();
    if (points.size() < 10) {
      r.status = icp_status::no_pose;
      r.pose = *pose_;
      return r;
    }
    Eigen::VectorXd x = Eigen::VectorXd(to_parameters(*pose_));
    double lambda = 1e-3;
    double cost = total_cost(x, points);
    for (int it = 0; it < options_.iterations; ++it) {
      // Numeric Jacobian of all residuals (point-to-surface and length terms).
      const Eigen::VectorXd r0 = residuals(x, points);
      Eigen::MatrixXd jac(r0.size(), x.size());
      for (index_t k = 0; k < x.size(); ++k) {
        Eigen::VectorXd xk = x;
        const double h = 1e-5;
        xk[k] += h;
        jac.col(k) = (residuals(xk, points, &x) - r0) / h;
      }
      const Eigen::MatrixXd jtj = jac.transpose() * jac;
      const Eigen::VectorXd jtr = jac.transpose() * r0;
      bool improved = false;
      for (int attempt = 0; attempt < 6 && !improved; ++attempt) {
        Eigen::MatrixXd a = jtj;
        a.diagonal().array() += lambda * (1.0 + jtj.diagonal().array());
        const Eigen::VectorXd delta = a.ldlt().solve(-jtr);
        const Eigen::VectorXd candidate = x + delta;
        const double c = candidate.allFinite() ? total_cost(candidate, points)
                                               : std::numeric_limits<double>::infinity();
        if (c < cost) {
          x = candidate;
          cost = c;
          lambda = std::max(1e-7, lambda * 0.3);
          improved = true;
        } else {
          lambda *= 10;
        }
      }
      if (!improved) break;
    }
    const Eigen::VectorXd final_r = point_residuals(x, points, nullptr);
    r.error = std::sqrt(final_r.squaredNorm() / static_cast<double>(final_r.size()));
    r.pose = from_parameters(upper_body_parameters(x));
    r.status = icp_status::tracking;
    pose_ = r.pose;
    return r;
  }

  /// ICP-LP of sec. 7.4.1: track, and keep the pose from before this frame when the RMS
  /// error exceeds options.failure_error (status kept_last_pose).
  icp_frame_result track_keep_last_pose(image_view<const float> depth) {
    const std::optional<upper_body_pose> before = pose_;
    icp_frame_result r = track(depth);
    if (r.status == icp_status::tracking && r.error > options_.failure_error && before) {
      pose_ = before;
      r.pose = *before;
      r.status = icp_status::kept_last_pose;
    }
    return r;
  }

 private:
  struct cylinder {
    Eigen::Vector3d a, b;
    double radius;
  };
  [[nodiscard]] std::array<cylinder, 6> cylinders(const Eigen::VectorXd& x) const {
    const upper_body_pose p = from_parameters(upper_body_parameters(x));
    const body_shape& s = options_.shape;
    const auto [sl, sr] = p.shoulders();
    return {cylinder{p.top_head(), p.lower_neck, 0.5 * s.head_width},
            cylinder{p.lower_neck, p.pelvis(), 0.5 * s.torso_width},
            cylinder{sl, p.elbow_l, 0.5 * s.upper_arm_width},
            cylinder{sr, p.elbow_r, 0.5 * s.upper_arm_width},
            cylinder{p.elbow_l, p.hand_l, 0.5 * s.forearm_width},
            cylinder{p.elbow_r, p.hand_r, 0.5 * s.forearm_width}};
  }
  static double surface_distance(const cylinder& c, const Eigen::Vector3d& p) {
    const Eigen::Vector3d ab = c.b - c.a;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0 ? std::clamp((p - c.a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    return (p - (c.a + t * ab)).norm() - c.radius;
  }
  /// Point residuals; correspondences come from `assign_from` (the unperturbed state
  /// during differentiation, so the Jacobian sees a fixed assignment) or from x.
  [[nodiscard]] Eigen::VectorXd point_residuals(const Eigen::VectorXd& x,
                                                const std::vector<Eigen::Vector3d>& points,
                                                const Eigen::VectorXd* assign_from) const {
    const auto cyl = cylinders(x);
    const auto ref = assign_from ? cylinders(*assign_from) : cyl;
    Eigen::VectorXd r(static_cast<index_t>(points.size()));
    for (std::size_t i = 0; i < points.size(); ++i) {
      std::size_t best = 0;
      double best_d = std::numeric_limits<double>::infinity();
      for (std::size_t c = 0; c < ref.size(); ++c) {
        const double d = std::abs(surface_distance(ref[c], points[i]));
        if (d < best_d) {
          best_d = d;
          best = c;
        }
      }
      // Outliers (clutter, the other person) get a constant residual: no gradient.
      r[static_cast<index_t>(i)] = best_d > options_.max_correspondence
                                       ? options_.max_correspondence
                                       : surface_distance(cyl[best], points[i]);
    }
    return r;
  }
  [[nodiscard]] Eigen::VectorXd residuals(const Eigen::VectorXd& x,
                                          const std::vector<Eigen::Vector3d>& points,
                                          const Eigen::VectorXd* assign_from = nullptr) const {
    const Eigen::VectorXd pr = point_residuals(x, points, assign_from);
    const upper_body_pose p = from_parameters(upper_body_parameters(x));
    const body_shape& s = options_.shape;
    const double w = options_.length_weight * std::sqrt(static_cast<double>(points.size()));
    const joint_positions j = p.joints();
    auto len = [&](joint a, joint b) { return (j[index_of(a)] - j[index_of(b)]).norm(); };
    Eigen::VectorXd r(pr.size() + 8);
    r.head(pr.size()) = pr;
    r.tail(8) << w * (len(joint::top_head, joint::lower_neck) - s.head_length),
        w * (len(joint::lower_neck, joint::pelvis) - s.torso_length),
        w * (p.shoulder_separation - s.shoulder_width),
        w * (len(joint::shoulder_l, joint::elbow_l) - s.upper_arm_length),
        w * (len(joint::shoulder_r, joint::elbow_r) - s.upper_arm_length),
        w * (len(joint::elbow_l, joint::hand_l) - s.forearm_length),
        w * (len(joint::elbow_r, joint::hand_r) - s.forearm_length),
        w * (p.shoulder_drop - s.shoulder_drop);
    return r;
  }
  [[nodiscard]] double total_cost(const Eigen::VectorXd& x,
                                  const std::vector<Eigen::Vector3d>& points) const {
    return residuals(x, points).squaredNorm();
  }

  pinhole_camera camera_;
  icp_tracker_options options_;
  std::optional<upper_body_pose> pose_;
};

}  // namespace articulate
