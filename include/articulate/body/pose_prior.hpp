#pragma once
// The pose prior of sec. 7.3.2 (eq. 7.10-7.11):
//
//   p_prior(X) = p_limb(X) (1 - p_impossible(X))
//   p_limb(X) ~ exp(- sum_limbs (|x_i - x_j| - l_ij)^2 / (2 sigma^2))
//
// and three terms of ours:
//   - in the same sum, the shoulder line's drop d below the lower neck against the
//     subject's (body_shape::shoulder_drop), with the same sigma: it keeps both shoulders
//     from sliding down the torso, which would shift each arm's chain one limb inwards;
//   - a weak pull of each arm segment towards hanging down along the torso,
//       - sum_segments w_s (1 - cos angle(segment, neck -> pelvis)),
//     a few nats for a horizontal arm: far less than the likelihood's say about an arm
//     the sensor sees, so it decides only where the depth image cannot, i.e. for an arm
//     hidden behind the body, which the likelihood leaves free to drift anywhere behind
//     the torso; hanging is where such an arm most often is;
//   - a Gaussian on the shoulder line's tilt from square to the torso axis,
//       - tilt^2 / (2 sigma_t^2),   tilt = asin |u . t|  (u the shoulder line, t the torso axis),
//     since theta and phi of sec. 7.2 turn the shoulder line freely, and a strongly tilted
//     line lets a raised arm be explained by a shoulder low on the torso and one long
//     forearm laid along the whole arm.
//
// with zero probability for the impossible classes of Fig. 7.6:
//   (a) the top of the head falls below the lower neck;
//   (b) the upper arms cross;
//   (c) an elbow points up: above both its shoulder and its hand;
//   (d) an upper arm crosses the torso and forms an angle under 135 degrees with its
//       forearm (the arm folds down across the body);
// and two classes of ours:
//   (e) an elbow bent tighter than min_elbow_angle between upper arm and forearm (a
//       flexion near the end of an elbow's range, where the flesh of the two segments
//       meets). It excludes a forearm folded back into the torso, which can explain a
//       fist held in front of the elbow almost as well as the true, less bent arm;
//   (f) the shoulder line slid more than max_shoulder_slide down the torso from the
//       subject's (body_shape::shoulder_drop). The drop's Gaussian (in the limb term)
//       holds it near the subject's, but a hard limit is needed when the arms have moved
//       far since the last frame, where the shifted-chain optimum can outscore the
//       Gaussian. A shoulder girdle drops a few centimetres at most (it rises further,
//       so raising is left to the Gaussian).
// The thesis judges (a)-(d) on the pose's projection. That is right for a subject facing
// the camera, and wrong for one turned sideways: seen in profile, a hanging upper arm
// lies across the torso's axis and the two upper arms swinging back and forth cross, so
// (b) and (d) forbid a walking or carrying person's true pose. By default (b) and (d) are
// therefore judged in the body's own frontal view: the orthographic projection onto
// the plane of the torso axis and the shoulder line, which is the image for a subject
// facing the camera (crossing_view::body_front; crossing_view::image is the thesis').
// Everything is returned as a log value; an impossible pose gets -infinity, so an MH
// chain never accepts it (exp(-inf) = 0 in eq. 7.2).
#include <articulate/body/upper_body.hpp>
#include <articulate/core/camera.hpp>
#include <articulate/core/error.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <limits>
#include <numbers>
#include <optional>
#include <string_view>

namespace articulate {

/// Which class of Fig. 7.6 makes a pose impossible (none: the pose is possible).
enum class impossible_pose : unsigned char {
  none,
  head_below_neck,       ///< Fig. 7.6(a)
  upper_arms_cross,      ///< Fig. 7.6(b)
  elbow_points_up,       ///< Fig. 7.6(c)
  arm_folds_over_torso,  ///< Fig. 7.6(d)
  elbow_overflexed,      ///< (e) of the header comment: ours, not the thesis'
  shoulders_slid_down    ///< (f) of the header comment: ours
};

/// Where Fig. 7.6 (b) and (d), the crossing classes, are judged.
enum class crossing_view : unsigned char {
  body_front,  ///< the body's frontal plane (torso axis and shoulder line), seen from the front
  image        ///< the camera image, as the thesis does
};

struct pose_prior_options {
  /// sigma of eq. 7.11: metres, default 0.03, range (0, inf). The thesis gives no value;
  /// 3 cm lets lengths follow a subject within a few centimetres of the model while
  /// keeping limbs from stretching to reach clutter.
  double length_sigma = 0.03;
  /// Fig. 7.6(d): an arm crossing the torso must not bend under this elbow angle.
  /// Radians, default 135 degrees (the thesis'), range [0, pi].
  double min_crossing_elbow_angle = 135.0 * std::numbers::pi / 180.0;
  /// Class (e): no elbow may bend under this angle between upper arm and forearm.
  /// Radians, default 40 degrees, range [0, pi/2); 0 turns the class off, as in the
  /// thesis. Tight enough to rule out a forearm folded back into the torso, loose enough
  /// to allow all but the last part of a real elbow's flexion.
  double min_elbow_angle = 40.0 * std::numbers::pi / 180.0;
  /// Class (f): the shoulder line may not sit more than this below the subject's
  /// (body_shape::shoulder_drop), measured along the torso axis. Metres, default 0.08,
  /// range (0, inf]; infinity turns the class off. A shoulder girdle drops a few
  /// centimetres at most.
  double max_shoulder_slide = 0.08;
  /// Fig. 7.6(c) tolerance: the elbow must be this far (along the camera's image-down
  /// axis) above both shoulder and hand to count as "pointing up". Metres, default 0.04,
  /// range [0, inf): a level arm with measurement noise is not rejected.
  double elbow_up_margin = 0.04;
  /// Where the crossing classes (b) and (d) are judged (see the header comment). Default
  /// body_front; crossing_view::image is the thesis'.
  crossing_view crossings = crossing_view::body_front;
  /// w_s of the hanging-arm term for the upper arm: nats per unit of (1 - cos angle) from
  /// hanging down, default 4, range [0, inf); 0 turns the term off (the thesis' prior).
  /// A horizontal upper arm pays 4 and a raised one 8: weak against the likelihood of
  /// an arm the sensor sees.
  double hanging_upper_arm_weight = 4.0;
  /// The same for the forearm: nats, default 2, range [0, inf); half the upper
  /// arm's weight.
  double hanging_forearm_weight = 2.0;
  /// sigma_t of the shoulder-tilt term: how far the shoulder line may turn from square to
  /// the torso axis. Radians, default 5 degrees, range [0, inf); 0 turns the term off
  /// (the thesis's prior, where theta and phi are free). A shrug lifts one shoulder some
  /// 10 degrees, two sigma.
  double shoulder_tilt_sigma = 5.0 * std::numbers::pi / 180.0;

  void validate(std::string_view where = "articulate::pose_prior_options") const {
    require(std::isfinite(length_sigma) && length_sigma > 0, where, "length_sigma",
            "must be finite and > 0", length_sigma);
    require(std::isfinite(min_crossing_elbow_angle) && min_crossing_elbow_angle >= 0 &&
                min_crossing_elbow_angle <= std::numbers::pi,
            where, "min_crossing_elbow_angle", "must be in [0, pi]", min_crossing_elbow_angle);
    require(std::isfinite(min_elbow_angle) && min_elbow_angle >= 0 &&
                min_elbow_angle < std::numbers::pi / 2,
            where, "min_elbow_angle", "must be in [0, pi/2)", min_elbow_angle);
    require(max_shoulder_slide > 0, where, "max_shoulder_slide", "must be > 0 (infinity: off)",
            max_shoulder_slide);
    require(std::isfinite(elbow_up_margin) && elbow_up_margin >= 0, where, "elbow_up_margin",
            "must be finite and >= 0", elbow_up_margin);
    require(std::isfinite(hanging_upper_arm_weight) && hanging_upper_arm_weight >= 0, where,
            "hanging_upper_arm_weight", "must be finite and >= 0", hanging_upper_arm_weight);
    require(std::isfinite(hanging_forearm_weight) && hanging_forearm_weight >= 0, where,
            "hanging_forearm_weight", "must be finite and >= 0", hanging_forearm_weight);
    require(std::isfinite(shoulder_tilt_sigma) && shoulder_tilt_sigma >= 0, where,
            "shoulder_tilt_sigma", "must be finite and >= 0", shoulder_tilt_sigma);
    require(crossings == crossing_view::body_front || crossings == crossing_view::image, where,
            "crossings", "must be crossing_view::body_front or crossing_view::image",
            static_cast<int>(crossings));
  }
};

namespace detail {

/// Twice the signed area of the triangle (a, b, c): > 0 when c is left of a -> b.
inline double orientation(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                          const Eigen::Vector2d& c) noexcept {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

/// True when the open segments pq and rs cross at a single interior point.
inline bool segments_cross(const Eigen::Vector2d& p, const Eigen::Vector2d& q,
                           const Eigen::Vector2d& r, const Eigen::Vector2d& s) noexcept {
  const double d1 = orientation(p, q, r), d2 = orientation(p, q, s);
  const double d3 = orientation(r, s, p), d4 = orientation(r, s, q);
  return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}

/// Interior angle at b of the 3-D polyline a - b - c, in [0, pi].
inline double interior_angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                             const Eigen::Vector3d& c) noexcept {
  const Eigen::Vector3d u = a - b, v = c - b;
  return std::atan2(u.cross(v).norm(), u.dot(v));
}

}  // namespace detail

/// The prior of eq. 7.10: limb lengths from `shape`, options for the impossible classes.
class pose_prior {
 public:
  explicit pose_prior(const body_shape& shape = {}, const pose_prior_options& options = {})
      : shape_(shape),
        options_(options),
        limb_sigma_(options.length_sigma),
        arm_sigma_(options.length_sigma) {
    shape_.validate("articulate::pose_prior");
    options_.validate("articulate::pose_prior");
  }

  [[nodiscard]] const body_shape& shape() const noexcept { return shape_; }
  [[nodiscard]] const pose_prior_options& options() const noexcept { return options_; }

  /// Holds the limbs to `shape`'s lengths from now on (chapter 8's estimated shape).
  /// Throws articulate::invalid_argument naming the field for an invalid shape.
  void set_shape(const body_shape& shape) {
    shape.validate("articulate::pose_prior::set_shape");
    shape_ = shape;
  }
  /// sigma of eq. 7.11 from now on: `sigma` for every term, or, when `limb_sigma` is
  /// given, `limb_sigma` for the head, shoulder-width, upper-arm and forearm terms (e.g.
  /// widened while a shape is calibrated, chapter 8) and `sigma` for the torso and the
  /// shoulder drop; `arm_sigma`, when given, replaces limb_sigma for the upper-arm and
  /// forearm terms (e.g. not widened for arms whose length the frame does not show).
  /// Metres, each finite and > 0; throws articulate::invalid_argument naming length_sigma
  /// otherwise.
  void set_length_sigma(double sigma, std::optional<double> limb_sigma = std::nullopt,
                        std::optional<double> arm_sigma = std::nullopt) {
    pose_prior_options o = options_;
    o.length_sigma = sigma;
    o.validate("articulate::pose_prior::set_length_sigma");
    const double limb = limb_sigma.value_or(sigma), arm = arm_sigma.value_or(limb);
    for (const double v : {limb, arm})
      require(std::isfinite(v) && v > 0, "articulate::pose_prior::set_length_sigma", "length_sigma",
              "must be finite and > 0", v);
    options_ = o;
    limb_sigma_ = limb;
    arm_sigma_ = arm;
  }

  /// log p_limb(X) of eq. 7.11 (up to its constant) with the shoulder-drop term: <= 0, 0 at
  /// the model's lengths and drop. Throws naming the first non-finite pose parameter.
  [[nodiscard]] double log_limb_term(const upper_body_pose& pose) const {
    pose.validate("articulate::pose_prior::log_limb_term");
    return log_limb_term(pose, pose.joints());
  }

  /// The hanging-arm term (see the header comment): <= 0, 0 with every arm segment
  /// hanging along the torso's neck -> pelvis direction. Throws naming the first
  /// non-finite pose parameter.
  [[nodiscard]] double log_hanging_term(const upper_body_pose& pose) const {
    pose.validate("articulate::pose_prior::log_hanging_term");
    return -hanging_term(pose.joints());
  }

  /// The shoulder-tilt term (see the header comment): <= 0, 0 with the shoulder line
  /// square to the torso axis or with shoulder_tilt_sigma = 0. Throws naming the first
  /// non-finite pose parameter.
  [[nodiscard]] double log_shoulder_tilt_term(const upper_body_pose& pose) const {
    pose.validate("articulate::pose_prior::log_shoulder_tilt_term");
    return -shoulder_tilt_term(pose.joints());
  }

  /// The first class of Fig. 7.6 the pose falls in, judged on its projection through
  /// `camera`. A joint behind the camera cannot be judged in the image: such a pose is
  /// classed with (a), since no real subject stands behind the sensor; so is a pose with
  /// a non-finite joint, which log_prior() thus rates -infinity, never NaN.
  [[nodiscard]] impossible_pose classify(const upper_body_pose& pose,
                                         const pinhole_camera& camera) const {
    return classify(pose.joints(), camera);
  }

  /// log p_prior(X) of eq. 7.10: the limb term plus the hanging-arm and shoulder-tilt
  /// terms, or -infinity for an impossible pose.
  [[nodiscard]] double log_prior(const upper_body_pose& pose, const pinhole_camera& camera) const {
    // A negative shoulder separation swaps the shoulders: the same joints as a positive
    // one turned half round, but not a pose (upper_body_pose::validate).
    if (!(pose.shoulder_separation >= 0)) return -std::numeric_limits<double>::infinity();
    const joint_positions j = pose.joints();  // once for both: every MCMC proposal asks
    if (classify(j, camera) != impossible_pose::none)
      return -std::numeric_limits<double>::infinity();
    return log_limb_term(pose, j) - hanging_term(j) - shoulder_tilt_term(j);
  }

 private:
  // log_limb_term() of `pose`, whose joints are j.
  [[nodiscard]] double log_limb_term(const upper_body_pose& pose, const joint_positions& j) const {
    auto length = [&](joint a, joint b) { return (j[index_of(a)] - j[index_of(b)]).norm(); };
    const double terms[] = {
        length(joint::top_head, joint::lower_neck) - shape_.head_length,
        length(joint::lower_neck, joint::pelvis) - shape_.torso_length,
        length(joint::shoulder_l, joint::shoulder_r) - shape_.shoulder_width,
        length(joint::shoulder_l, joint::elbow_l) - shape_.upper_arm_length,
        length(joint::shoulder_r, joint::elbow_r) - shape_.upper_arm_length,
        length(joint::elbow_l, joint::hand_l) - shape_.forearm_length,
        length(joint::elbow_r, joint::hand_r) - shape_.forearm_length,
        // The shoulder line's drop below the lower neck, held like a length: without it
        // nothing keeps an initialisation from sliding both shoulders down an upper arm's
        // length, each arm's chain shifted one limb towards the body (elbows where the
        // shoulders are), a local optimum the arm moves cannot leave.
        pose.shoulder_drop - shape_.shoulder_drop,
    };
    if (limb_sigma_ == options_.length_sigma && arm_sigma_ == limb_sigma_) {
      double sum = 0;  // the single sigma of eq. 7.11
      for (const double t : terms) sum += t * t;
      return -sum / (2.0 * options_.length_sigma * options_.length_sigma);
    }
    // terms[1] (torso) and terms[7] (drop) keep length_sigma; the head and shoulder width
    // have limb_sigma_, the arms arm_sigma_.
    const double limb_sum = terms[0] * terms[0] + terms[2] * terms[2];
    double arm_sum = 0;
    for (const std::size_t k : {3u, 4u, 5u, 6u}) arm_sum += terms[k] * terms[k];
    const double body_sum = terms[1] * terms[1] + terms[7] * terms[7];
    return -limb_sum / (2.0 * limb_sigma_ * limb_sigma_) -
           arm_sum / (2.0 * arm_sigma_ * arm_sigma_) -
           body_sum / (2.0 * options_.length_sigma * options_.length_sigma);
  }

  // sum_segments w_s (1 - cos angle(segment, neck -> pelvis)) of the joints j; a segment
  // or torso without length contributes nothing.
  [[nodiscard]] double hanging_term(const joint_positions& j) const {
    const double wu = options_.hanging_upper_arm_weight, wf = options_.hanging_forearm_weight;
    if (wu == 0 && wf == 0) return 0;
    const Eigen::Vector3d axis = j[index_of(joint::pelvis)] - j[index_of(joint::lower_neck)];
    const double n = axis.norm();
    if (!(n > 0)) return 0;
    const Eigen::Vector3d down = axis / n;
    auto off_hanging = [&](joint from, joint to) {
      const Eigen::Vector3d s = j[index_of(to)] - j[index_of(from)];
      const double length = s.norm();
      return length > 0 ? 1.0 - s.dot(down) / length : 0.0;
    };
    return wu * (off_hanging(joint::shoulder_l, joint::elbow_l) +
                 off_hanging(joint::shoulder_r, joint::elbow_r)) +
           wf * (off_hanging(joint::elbow_l, joint::hand_l) +
                 off_hanging(joint::elbow_r, joint::hand_r));
  }

  // tilt^2 / (2 sigma_t^2) of the joints j; a pose without a torso axis or shoulder line
  // contributes nothing.
  [[nodiscard]] double shoulder_tilt_term(const joint_positions& j) const {
    const double sigma = options_.shoulder_tilt_sigma;
    if (sigma == 0) return 0;
    const Eigen::Vector3d axis = j[index_of(joint::pelvis)] - j[index_of(joint::lower_neck)];
    const Eigen::Vector3d line = j[index_of(joint::shoulder_l)] - j[index_of(joint::shoulder_r)];
    const double n = axis.norm() * line.norm();
    if (!(n > 0)) return 0;
    const double tilt = std::asin(std::min(1.0, std::abs(axis.dot(line)) / n));
    return tilt * tilt / (2.0 * sigma * sigma);
  }

  // classify() of the pose whose joints are j; each joint projected once.
  [[nodiscard]] impossible_pose classify(const joint_positions& j,
                                         const pinhole_camera& camera) const {
    for (const auto& p : j)
      if (!(p.allFinite() && p.z() > 0)) return impossible_pose::head_below_neck;
    std::array<point2d, joint_count> projected;
    for (std::size_t i = 0; i < joint_count; ++i) projected[i] = camera.project(j[i]);
    auto uv = [&](joint a) -> const point2d& { return projected[index_of(a)]; };
    auto at = [&](joint a) -> const Eigen::Vector3d& { return j[index_of(a)]; };
    const std::array<point2d, joint_count> crossing_points = crossing_projection(j, projected);
    auto seen = [&](joint a) -> const point2d& { return crossing_points[index_of(a)]; };

    // (a) image y grows downwards: "below" is a larger y.
    if (uv(joint::top_head).y() > uv(joint::lower_neck).y())
      return impossible_pose::head_below_neck;
    // (f)
    if (upper_body_pose::shoulder_drop_of(j) - shape_.shoulder_drop > options_.max_shoulder_slide)
      return impossible_pose::shoulders_slid_down;
    // (b)
    if (detail::segments_cross(seen(joint::shoulder_l), seen(joint::elbow_l),
                               seen(joint::shoulder_r), seen(joint::elbow_r)))
      return impossible_pose::upper_arms_cross;
    const joint shoulders[2] = {joint::shoulder_l, joint::shoulder_r};
    const joint elbows[2] = {joint::elbow_l, joint::elbow_r};
    const joint hands[2] = {joint::hand_l, joint::hand_r};
    for (int side = 0; side < 2; ++side) {
      const double elbow_y = at(elbows[side]).y();
      // (c) judged along the image-down axis of the camera frame, with a margin.
      if (elbow_y < at(shoulders[side]).y() - options_.elbow_up_margin &&
          elbow_y < at(hands[side]).y() - options_.elbow_up_margin &&
          uv(elbows[side]).y() < uv(shoulders[side]).y() &&
          uv(elbows[side]).y() < uv(hands[side]).y())
        return impossible_pose::elbow_points_up;
      // (d) the upper arm's projection crosses the torso axis (neck - pelvis) and the
      // elbow bends under the limit.
      const double elbow_angle =
          detail::interior_angle(at(shoulders[side]), at(elbows[side]), at(hands[side]));
      if (detail::segments_cross(seen(shoulders[side]), seen(elbows[side]), seen(joint::lower_neck),
                                 seen(joint::pelvis)) &&
          elbow_angle < options_.min_crossing_elbow_angle)
        return impossible_pose::arm_folds_over_torso;
      // (e) in 3-D; a segment without length has no angle (atan2(0, 0) = 0) and passes.
      const bool has_segments = (at(elbows[side]) - at(shoulders[side])).squaredNorm() > 0 &&
                                (at(hands[side]) - at(elbows[side])).squaredNorm() > 0;
      if (has_segments && elbow_angle < options_.min_elbow_angle)
        return impossible_pose::elbow_overflexed;
    }
    return impossible_pose::none;
  }

  // The joints as the crossing classes see them: the image points, or the orthographic
  // projection onto the body's frontal plane, in coordinates (along the shoulder line
  // made perpendicular to the torso axis, along the torso axis). A pose without a
  // torso direction or with the shoulder line along it has no frontal plane and is
  // judged in the image.
  [[nodiscard]] std::array<point2d, joint_count> crossing_projection(
      const joint_positions& j, const std::array<point2d, joint_count>& image) const {
    if (options_.crossings == crossing_view::image) return image;
    const auto frame =
        frontal_axes_of(j[index_of(joint::lower_neck)], j[index_of(joint::pelvis)],
                        j[index_of(joint::shoulder_l)], j[index_of(joint::shoulder_r)]);
    if (!frame) return image;
    std::array<point2d, joint_count> front;
    for (std::size_t i = 0; i < joint_count; ++i)
      front[i] = point2d(j[i].dot(frame->across), j[i].dot(frame->down));
    return front;
  }

  body_shape shape_;
  pose_prior_options options_;
  double limb_sigma_;  // the limb terms' sigma (set_length_sigma); options_.length_sigma
  double arm_sigma_;   // the upper-arm and forearm terms' sigma (set_length_sigma)
                       // unless set apart
};

/// What a tracker needs from a prior: log p_prior(X) for a pose seen through a camera,
/// -infinity for an impossible pose.
template <class P>
concept pose_prior_policy =
    requires(const P& p, const upper_body_pose& pose, const pinhole_camera& camera) {
      { p.log_prior(pose, camera) } -> std::convertible_to<double>;
    };

/// The do-nothing prior: every pose is equally likely (for tests, or a likelihood-only
/// search).
struct flat_pose_prior {
  [[nodiscard]] static double log_prior(const upper_body_pose&, const pinhole_camera&) noexcept {
    return 0.0;
  }
};

static_assert(pose_prior_policy<pose_prior>);
static_assert(pose_prior_policy<flat_pose_prior>);
static_assert(!pose_prior_policy<body_shape>);

}  // namespace articulate
