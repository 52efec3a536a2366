#pragma once
// The Markov-chain dynamics of the range tracker (sec. 7.3.4, Fig. 7.8): MH moves on the
// 25-number body vector of body/upper_body.hpp, the layout of that vector (body_blocks),
// and the default move set.
//
// Contract of every move: it changes only parameters of the schedule step's group
// (move_context::group; all of them when the group is null), reports each one it changed
// in proposal::changed, and returns log q(x | x') - log q(x' | x) in log_hastings.
//
//   random walk       one joint (or the shoulder line) of the group, Gaussian; symmetric,
//                     log q-ratio 0.
//   snap to previous  one joint set to the previous frame's value plus Gaussian noise: an
//                     independence proposal, whose log q-ratio is exact.
//   snap to head      the top of the head onto a head candidate, the lower neck at random
//                     below it, the torso straight under the head, plus noise (Fig. 7.8a).
//   snap to forearm   a hand onto a forearm candidate (depth: the pixel's, a window
//                     average, or the previous one), the elbow kept or from the candidate,
//                     or one of the variants (hand/elbow swapped, elbow straight behind the
//                     hand, elbow at the hand-shoulder midpoint, and, not in the thesis, the
//                     elbow by two-link inverse kinematics at the model's lengths), plus
//                     noise (Fig. 7.8b).
//   snap to depth     one joint's depth set to the depth under it or a window average (the
//                     top of the head also to the lower neck's depth) (Fig. 7.8c).
//   swing limb        not in the thesis: a forearm or a whole arm rotated rigidly;
//                     symmetric, log q-ratio 0.
//
// The snaps to head, forearm and depth jump to data-driven points from any state, and
// the reverse jump has no density under the same move: they report log q-ratio 0, so the
// chain optimises rather than samples. The tracker keeps the best state seen (Fig. 7.2),
// which is the thesis's use of these moves.

#include <articulate/body/upper_body.hpp>
#include <articulate/core/camera.hpp>
#include <articulate/core/error.hpp>
#include <articulate/core/random.hpp>
#include <articulate/detect/depth_features.hpp>
#include <articulate/detect/forearm_detector.hpp>
#include <articulate/detect/head_detector.hpp>
#include <articulate/stochastic/proposal.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <memory>
#include <numbers>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace articulate {

/// The layout of the 25-number body vector (to_parameters, body/upper_body.hpp): the
/// offset of each block, and the schedule's parameter groups (sec. 7.3.5). The tracker's
/// groups and the moves' group tests are all derived from these constants.
namespace body_blocks {
/// Offsets of the 3-vectors (metres, camera frame; the head and pelvis relative to the
/// lower neck) and of the 4-number shoulder line (sec. 7.2).
inline constexpr index_t lower_neck = 0, head_offset = 3, pelvis_offset = 6, shoulders = 9;
inline constexpr index_t elbow_l = 13, hand_l = 16, elbow_r = 19, hand_r = 22;
/// Length of the vector.
inline constexpr index_t parameter_count = 25;

/// A schedule group: the parameters [first, first + count) under a name the schedule and
/// the moves refer to.
struct group {
  const char* name;
  index_t first;
  index_t count;
};
/// Head, torso and shoulders (sec. 7.3.5's first group).
inline constexpr group head_torso{"head_torso", lower_neck, elbow_l - lower_neck};
/// The subject's left elbow and hand.
inline constexpr group left_arm{"left_arm", elbow_l, elbow_r - elbow_l};
/// The subject's right elbow and hand.
inline constexpr group right_arm{"right_arm", elbow_r, parameter_count - elbow_r};
/// The union of the two arm groups, which range_tracker_schedule (stochastic/schedule.hpp)
/// adds under this name.
inline constexpr const char* both_arms = "both_arms";

static_assert(static_cast<std::size_t>(parameter_count) == upper_body_parameter_count);
static_assert(shoulders + 4 == elbow_l && hand_l + 3 == elbow_r && hand_r + 3 == parameter_count);
static_assert(head_torso.count + left_arm.count + right_arm.count == parameter_count);
}  // namespace body_blocks

/// The schedule's parameter_group for one of body_blocks' groups.
[[nodiscard]] inline parameter_group make_parameter_group(const body_blocks::group& g) {
  parameter_group out{g.name, {}};
  out.parameters.reserve(static_cast<std::size_t>(g.count));
  for (index_t i = g.first; i < g.first + g.count; ++i) out.parameters.push_back(i);
  return out;
}

/// The step sizes of the moves (sec. 7.3.4 gives none). Sigmas are standard deviations of
/// the Gaussian noise; all must be > 0 (validate()).
struct range_move_options {
  /// Random walk in the image-plane directions (x, y). Metres, default 0.015.
  double position_sigma = 0.015;
  /// Random walk along the optical axis. Metres, default 0.03: depth is noisier than
  /// the image position (sec. 7.2).
  double depth_sigma = 0.03;
  /// Random walk of the shoulder line's two angles. Radians, default 0.05.
  double angle_sigma = 0.05;
  /// Random walk of the shoulder separation and drop. Metres, default 0.01.
  double length_sigma = 0.01;
  /// Noise added after a snap (and the snap to previous pose's sigma). Metres, default
  /// 0.01: a snap lands near, not on, the data point.
  double snap_sigma = 0.01;
  /// Half size of the window a snap averages depth over. Pixels at 176 columns, scaled
  /// with the frame's width; default 2, range [0, 32].
  int depth_window = 2;

  void validate(std::string_view where) const {
    require_positive(position_sigma, where, "moves.position_sigma");
    require_positive(depth_sigma, where, "moves.depth_sigma");
    require_positive(angle_sigma, where, "moves.angle_sigma");
    require_positive(length_sigma, where, "moves.length_sigma");
    require_positive(snap_sigma, where, "moves.snap_sigma");
    require(depth_window >= 0 && depth_window <= 32, where, "moves.depth_window",
            "must be in [0, 32]", depth_window);
  }
};

/// What the data-driven moves read, filled by the tracker once per frame and shared
/// read-only by every move and chain of the frame.
struct range_move_data {
  const depth_features* features = nullptr;  ///< the frame's foreground and depths; never null
  std::vector<head_candidate> heads;         ///< head candidates, best first (sec. 7.3.3.1)
  std::vector<forearm_candidate> forearms;   ///< forearm candidates (sec. 7.3.3.2)
  Eigen::VectorXd previous;                  ///< the previous frame's body vector; empty: none
  body_shape shape;                          ///< the subject's model
  range_move_options options;                ///< the step sizes
};

namespace detail {

inline bool in_group(const move_context& ctx, index_t first) {
  if (ctx.group == nullptr) return true;
  const auto& p = ctx.group->parameters;
  return std::find(p.begin(), p.end(), first) != p.end();
}

/// One of the candidate blocks that lie in the active group, uniformly; -1 when none do.
/// (Counted twice rather than collected: this runs on every proposal.)
template <class G>
index_t pick_block(const move_context& ctx, G& engine, std::span<const index_t> candidates) {
  std::size_t n = 0;
  for (const index_t b : candidates) n += in_group(ctx, b) ? 1 : 0;
  if (n == 0) return -1;
  auto k = static_cast<std::size_t>(uniform_index(engine, n));
  for (const index_t b : candidates)
    if (in_group(ctx, b) && k-- == 0) return b;
  return -1;  // not reached
}

/// The blocks the position moves act on: every joint's 3-vector (the head and pelvis
/// as offsets from the lower neck); the random walk also moves the shoulder line.
inline constexpr std::array<index_t, 7> joint_blocks = {
    body_blocks::lower_neck, body_blocks::head_offset, body_blocks::pelvis_offset,
    body_blocks::elbow_l,    body_blocks::hand_l,      body_blocks::elbow_r,
    body_blocks::hand_r};
inline constexpr std::array<index_t, 8> walk_blocks = {
    body_blocks::lower_neck, body_blocks::head_offset, body_blocks::pelvis_offset,
    body_blocks::shoulders,  body_blocks::elbow_l,     body_blocks::hand_l,
    body_blocks::elbow_r,    body_blocks::hand_r};

template <class G>
void jitter3(Eigen::VectorXd& x, index_t b, double sxy, double sz, G& engine, change_set& changed) {
  x[b] += sxy * normal(engine);
  x[b + 1] += sxy * normal(engine);
  x[b + 2] += sz * normal(engine);
  changed.add(b);
  changed.add(b + 1);
  changed.add(b + 2);
}

/// Mean measured depth in a (2r+1)^2 window around the pixel, or 0 if none.
inline double window_depth(const depth_features& f, const point2d& p, int r) {
  const index_t cx = static_cast<index_t>(std::lround(p.x())),
                cy = static_cast<index_t>(std::lround(p.y()));
  double sum = 0;
  int n = 0;
  for (index_t y = cy - r; y <= cy + r; ++y)
    for (index_t x = cx - r; x <= cx + r; ++x)
      if (f.is_foreground(x, y)) {
        sum += f.depth(y, x);
        ++n;
      }
  return n > 0 ? sum / n : 0.0;
}

/// The half size of a snap's depth window on `camera`'s frame: options.depth_window
/// pixels at 176 columns, scaled with the width, at least 1.
inline int snap_window(const range_move_options& options, const pinhole_camera& camera) {
  return std::max(1, static_cast<int>(options.depth_window * camera.width / 176));
}

/// One element of a non-empty candidate list, uniformly (one draw).
template <class T, class G>
const T& pick_candidate(const std::vector<T>& candidates, G& engine) {
  return candidates[static_cast<std::size_t>(uniform_index(engine, candidates.size()))];
}

/// The common shape of the moves: Move::propose(x, ctx, engine, p) edits `p`, which starts
/// as x unchanged with log q-ratio 0, and may leave it so (no change). `data` is the
/// frame's (never null for the data-driven moves; the swing limb reads none).
template <class Move>
struct range_move {
  std::shared_ptr<const range_move_data> data;
  template <bit_engine G>
  proposal<Eigen::VectorXd> operator()(const Eigen::VectorXd& x, const move_context& ctx,
                                       G& engine) const {
    proposal<Eigen::VectorXd> p{x, 0.0, change_set::nothing()};
    static_cast<const Move&>(*this).propose(x, ctx, engine, p);
    return p;
  }
};

/// Absolute position of the joint whose block is b (the head and pelvis are offsets).
inline Eigen::Vector3d joint_at(const Eigen::VectorXd& x, index_t b) {
  if (b == body_blocks::head_offset || b == body_blocks::pelvis_offset)
    return x.segment<3>(body_blocks::lower_neck) + x.segment<3>(b);
  return x.segment<3>(b);
}
inline void set_joint_depth(Eigen::VectorXd& x, index_t b, double z) {
  if (b == body_blocks::head_offset || b == body_blocks::pelvis_offset)
    x[b + 2] = z - x[body_blocks::lower_neck + 2];
  else
    x[b + 2] = z;
}

/// An elbow that joins `shoulder` to `hand` with the model's upper-arm and forearm
/// lengths (two-link inverse kinematics): on the circle of such points, at `angle` about
/// the shoulder-hand axis (0: towards the camera's -y, up). Out of reach, the arm is
/// straight, the elbow at its length fraction of the way.
inline Eigen::Vector3d elbow_between(const Eigen::Vector3d& shoulder, const Eigen::Vector3d& hand,
                                     const body_shape& shape, double angle) {
  const double a = shape.upper_arm_length, b = shape.forearm_length;
  const Eigen::Vector3d axis = hand - shoulder;
  const double d = axis.norm();
  if (!(d > 1e-9)) return shoulder + Eigen::Vector3d(0, a, 0);
  const Eigen::Vector3d u = axis / d;
  if (d >= a + b) return shoulder + (a / (a + b) * d) * u;
  if (d <= std::abs(a - b)) return shoulder + a * u;  // folded as far as the lengths allow
  const double along = (d * d + a * a - b * b) / (2 * d),
               radius = std::sqrt(std::max(0.0, a * a - along * along));
  // Two directions perpendicular to the axis: the image's up made perpendicular, and
  // the one across both.
  const Eigen::Vector3d up(0, -1, 0);
  Eigen::Vector3d v = up - up.dot(u) * u;
  if (!(v.norm() > 1e-9)) v = Eigen::Vector3d(1, 0, 0) - u.x() * u;
  v.normalize();
  const Eigen::Vector3d w = u.cross(v);
  return shoulder + along * u + radius * (std::cos(angle) * v + std::sin(angle) * w);
}

/// Of the elbows elbow_between offers at `elbow_angles` angles spaced evenly around the
/// shoulder-hand axis, the one whose image lies nearest `target` (a detected elbow pixel):
/// an arm of the model's lengths through the detected hand that bends the way the
/// detected forearm does. Ties go to the first angle (0, up).
inline constexpr int elbow_angles = 16;
inline Eigen::Vector3d elbow_towards(const Eigen::Vector3d& shoulder, const Eigen::Vector3d& hand,
                                     const body_shape& shape, const pinhole_camera& camera,
                                     const point2d& target) {
  Eigen::Vector3d best = elbow_between(shoulder, hand, shape, 0.0);
  double best_distance = std::numeric_limits<double>::infinity();
  for (int k = 0; k < elbow_angles; ++k) {
    const Eigen::Vector3d e =
        elbow_between(shoulder, hand, shape, 2.0 * std::numbers::pi * k / elbow_angles);
    if (!(e.z() > 0)) continue;
    const double distance = (camera.project(e) - target).squaredNorm();
    if (distance < best_distance) {
      best_distance = distance;
      best = e;
    }
  }
  return best;
}

}  // namespace detail

/// Random walk (sec. 7.3.4): one joint or the shoulder line of the active group, chosen
/// uniformly, plus Gaussian noise of range_move_options' sigmas. The choice does not
/// depend on the state, so the move is symmetric: log q-ratio 0.
struct range_random_walk : detail::range_move<range_random_walk> {
  template <bit_engine G>
  void propose(const Eigen::VectorXd& /*x*/, const move_context& ctx, G& engine,
               proposal<Eigen::VectorXd>& p) const {
    using namespace body_blocks;
    const auto& o = data->options;
    const index_t b = detail::pick_block(ctx, engine, detail::walk_blocks);
    if (b < 0) return;
    if (b == shoulders) {
      const double s[4] = {o.length_sigma, o.angle_sigma, o.angle_sigma, o.length_sigma};
      for (index_t i = 0; i < 4; ++i) {
        p.state[b + i] += s[i] * normal(engine);
        p.changed.add(b + i);
      }
    } else {
      detail::jitter3(p.state, b, o.position_sigma, o.depth_sigma, engine, p.changed);
    }
  }
};

/// Snap to previous pose (sec. 7.3.4): one joint b of the group takes its previous-frame
/// value plus N(0, snap_sigma^2) per coordinate. An independence proposal on that joint:
///   log q(x|x') - log q(x'|x) = (|x'_b - prev_b|^2 - |x_b - prev_b|^2) / (2 snap_sigma^2).
/// No change when there is no previous pose.
struct range_snap_to_previous : detail::range_move<range_snap_to_previous> {
  template <bit_engine G>
  void propose(const Eigen::VectorXd& x, const move_context& ctx, G& engine,
               proposal<Eigen::VectorXd>& p) const {
    if (data->previous.size() != x.size()) return;
    const index_t b = detail::pick_block(ctx, engine, detail::joint_blocks);
    if (b < 0) return;
    const double s = data->options.snap_sigma;
    double before = 0, after = 0;
    for (index_t i = b; i < b + 3; ++i) {
      p.state[i] = data->previous[i] + s * normal(engine);
      p.changed.add(i);
      before += (x[i] - data->previous[i]) * (x[i] - data->previous[i]);
      after += (p.state[i] - data->previous[i]) * (p.state[i] - data->previous[i]);
    }
    p.log_hastings = (after - before) / (2.0 * s * s);
  }
};

/// Snap to head (sec. 7.3.4, Fig. 7.8a): the top of the head onto a head candidate chosen
/// uniformly, the lower neck at random below it, the torso under the head; changes the
/// lower neck, head and pelvis blocks. Only in a group holding the lower neck.
struct range_snap_to_head : detail::range_move<range_snap_to_head> {
  template <bit_engine G>
  void propose(const Eigen::VectorXd& x, const move_context& ctx, G& engine,
               proposal<Eigen::VectorXd>& p) const {
    using namespace body_blocks;
    if (data->heads.empty() || !detail::in_group(ctx, lower_neck)) return;
    const auto& c = detail::pick_candidate(data->heads, engine);
    const pinhole_camera& cam = data->features->camera;
    const body_shape& s = data->shape;
    const double sn = data->options.snap_sigma;
    // The candidate's top is on the head's front surface; the joint is on its axis.
    // One draw per statement (a call's arguments are evaluated in no fixed order), z first.
    const double nz = normal(engine), ny = normal(engine), nx = normal(engine);
    const Eigen::Vector3d top =
        c.top_3d(cam) + Eigen::Vector3d(sn * nx, sn * ny, 0.5 * s.head_width + 2 * sn * nz);
    // The lower neck "at random" below the top, around the candidate's tilt.
    const double tilt = c.tilt + 0.15 * normal(engine);
    const Eigen::Vector3d down(-std::sin(tilt), std::cos(tilt), 0.1 * normal(engine));
    const Eigen::Vector3d neck = top + s.head_length * down.normalized();
    p.state.segment<3>(lower_neck) = neck;
    p.state.segment<3>(head_offset) = top - neck;
    // The torso directly under the head, keeping its length.
    const double torso_length = x.segment<3>(pelvis_offset).norm() > 0
                                    ? x.segment<3>(pelvis_offset).norm()
                                    : s.torso_length;
    const double tz = normal(engine), tx = normal(engine);  // one draw per statement
    const Eigen::Vector3d torso_dir(0.05 * tx, 1.0, 0.05 * tz);
    p.state.segment<3>(pelvis_offset) = torso_length * torso_dir.normalized();
    for (index_t i = lower_neck; i < shoulders; ++i) p.changed.add(i);
  }
};

/// Snap to forearm (sec. 7.3.4, Fig. 7.8b) and its variants: one hand and its elbow onto
/// a forearm candidate chosen uniformly, the arm being the group's (the nearer shoulder's
/// when the group holds both). Only in a group holding a hand.
struct range_snap_to_forearm : detail::range_move<range_snap_to_forearm> {
  template <bit_engine G>
  void propose(const Eigen::VectorXd& x, const move_context& ctx, G& engine,
               proposal<Eigen::VectorXd>& p) const {
    using namespace body_blocks;
    if (data->forearms.empty()) return;
    std::vector<index_t> arms;  // hand blocks allowed
    if (detail::in_group(ctx, hand_l)) arms.push_back(hand_l);
    if (detail::in_group(ctx, hand_r)) arms.push_back(hand_r);
    if (arms.empty()) return;
    const auto& c = detail::pick_candidate(data->forearms, engine);
    const pinhole_camera& cam = data->features->camera;
    const upper_body_pose pose = from_parameters(x);
    // The subject's left arm is on the image's right (+x) for a subject facing us: pick
    // the allowed arm whose shoulder is nearer the candidate's hand.
    index_t hand = arms[0];
    const auto [shoulder_left, shoulder_right] = pose.shoulders();
    if (arms.size() == 2) {
      const double dl = (cam.project(shoulder_left) - c.hand_pixel).norm();
      const double dr = (cam.project(shoulder_right) - c.hand_pixel).norm();
      hand = dl <= dr ? hand_l : hand_r;
    }
    const index_t elbow = hand == hand_l ? elbow_l : elbow_r;
    const Eigen::Vector3d shoulder = hand == hand_l ? shoulder_left : shoulder_right;
    const range_move_data& d = *data;
    // Hand depth: the candidate's (a nearby pixel), a window average, or the previous one.
    double z = c.hand.z();
    const auto depth_choice = uniform_index(engine, 3);
    if (depth_choice == 1) {
      const double w =
          detail::window_depth(*d.features, c.hand_pixel, detail::snap_window(d.options, cam));
      if (w > 0) z = w;
    } else if (depth_choice == 2) {
      z = x[hand + 2];
    }
    Eigen::Vector3d h = cam.back_project(c.hand_pixel.x(), c.hand_pixel.y(), z);
    Eigen::Vector3d e = uniform_index(engine, 2) == 0
                            ? Eigen::Vector3d(x.segment<3>(elbow))
                            : c.elbow + (z - c.hand.z()) * Eigen::Vector3d::UnitZ();
    switch (uniform_index(engine, 6)) {  // variants, 1 in 6 none
      case 0:
        std::swap(h, e);
        break;
      case 1:
        e = h + d.shape.forearm_length * Eigen::Vector3d::UnitZ();
        break;  // straight behind
      case 2:
        e = 0.5 * (h + shoulder);
        break;
      case 3:
        e = detail::elbow_between(shoulder, h, d.shape,
                                  uniform(engine, -std::numbers::pi, std::numbers::pi));
        break;
      case 4:
        e = detail::elbow_towards(shoulder, h, d.shape, cam, c.elbow_pixel);
        break;
      default:
        break;
    }
    p.state.segment<3>(hand) = h;
    p.state.segment<3>(elbow) = e;
    for (index_t i = 0; i < 3; ++i) {
      p.changed.add(hand + i);
      p.changed.add(elbow + i);
    }
    detail::jitter3(p.state, hand, d.options.snap_sigma, d.options.snap_sigma, engine, p.changed);
    detail::jitter3(p.state, elbow, d.options.snap_sigma, d.options.snap_sigma, engine, p.changed);
  }
};

/// Snap to depth (sec. 7.3.4, Fig. 7.8c): one joint's depth from the image under it (a
/// nearby pixel or a window average, plus the limb's radius: the surface is nearer than
/// the axis), or the top of the head to the lower neck's depth.
struct range_snap_to_depth : detail::range_move<range_snap_to_depth> {
  template <bit_engine G>
  void propose(const Eigen::VectorXd& x, const move_context& ctx, G& engine,
               proposal<Eigen::VectorXd>& p) const {
    using namespace body_blocks;
    const index_t b = detail::pick_block(ctx, engine, detail::joint_blocks);
    if (b < 0) return;
    const depth_features& f = *data->features;
    const Eigen::Vector3d j = detail::joint_at(x, b);
    if (!(j.z() > 0)) return;
    const point2d uv = f.camera.project(j);
    double z = 0;
    const auto choice = uniform_index(engine, b == head_offset ? 3 : 2);
    if (choice == 0) {
      // A nearby depth point: the pixel under the joint, jittered by a pixel.
      const double dv = std::round(normal(engine)), du = std::round(normal(engine));
      const point2d q = uv + point2d(du, dv);
      z = detail::window_depth(f, q, 0);
    } else if (choice == 1) {
      z = detail::window_depth(f, uv, detail::snap_window(data->options, f.camera));
    } else {
      z = x[lower_neck + 2];  // the top of the head at the lower neck's depth
    }
    if (!(z > 0)) return;
    // A point on the surface is nearer than the joint on the limb's axis: by the radius,
    // or for the torso by its section's half depth towards the camera.
    const double radius =
        b == head_offset ? 0.5 * data->shape.head_width
        : b == pelvis_offset || b == lower_neck
            ? torso_section_seen(from_parameters(upper_body_parameters(x)), data->shape).half_depth
            : 0.5 * data->shape.forearm_width;
    detail::set_joint_depth(p.state, b, choice == 2 ? z : z + radius);
    p.changed.add(b + 2);
    if (b == lower_neck) {  // the offsets ride along; keep the head and pelvis depths
      p.state[head_offset + 2] -= p.state[b + 2] - x[b + 2];
      p.state[pelvis_offset + 2] -= p.state[b + 2] - x[b + 2];
      p.changed.add(head_offset + 2);
      p.changed.add(pelvis_offset + 2);
    }
  }
};

/// Swing a limb (not in the thesis): one forearm rotated about its elbow, or one whole
/// arm (elbow and hand) about its shoulder, by an angle uniform in [-pi, pi] about a
/// uniformly random axis; lengths are kept. Reason: a forearm folded back onto its upper
/// arm is a local optimum that neither the random walk nor, without a hand candidate,
/// the snaps can leave. The limb is chosen with state-independent probabilities and a
/// rotation is as likely as its inverse: symmetric, log q-ratio 0.
struct range_swing_limb : detail::range_move<range_swing_limb> {
  template <bit_engine G>
  void propose(const Eigen::VectorXd& x, const move_context& ctx, G& engine,
               proposal<Eigen::VectorXd>& p) const {
    using namespace body_blocks;
    static constexpr std::array<index_t, 4> limbs = {elbow_l, hand_l, elbow_r, hand_r};
    const index_t b = detail::pick_block(ctx, engine, limbs);
    if (b < 0) return;
    const bool left = b == elbow_l || b == hand_l, whole_arm = b == elbow_l || b == elbow_r;
    const index_t elbow = left ? elbow_l : elbow_r, hand = left ? hand_l : hand_r;
    if (whole_arm && !detail::in_group(ctx, hand)) return;  // the hand must move with the elbow
    const double az = normal(engine), ay = normal(engine), ax = normal(engine);
    Eigen::Vector3d axis(ax, ay, az);  // one draw per statement: a fixed order
    const double angle = uniform(engine, -std::numbers::pi, std::numbers::pi);
    if (!(axis.norm() > 1e-12)) return;
    const Eigen::Matrix3d r = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
    Eigen::Vector3d pivot;
    if (whole_arm) {
      const upper_body_pose pose = from_parameters(upper_body_parameters(x));
      pivot = left ? pose.shoulder_l() : pose.shoulder_r();
      p.state.segment<3>(elbow) = pivot + r * (x.segment<3>(elbow) - pivot);
      for (index_t i = 0; i < 3; ++i) p.changed.add(elbow + i);
    } else {
      pivot = x.segment<3>(elbow);
    }
    p.state.segment<3>(hand) = pivot + r * (x.segment<3>(hand) - pivot);
    for (index_t i = 0; i < 3; ++i) p.changed.add(hand + i);
  }
};

/// Relative probabilities of the moves (sec. 7.3.4 gives none), normalised over the
/// moves present in the step's group. Each must be finite and >= 0, random_walk > 0
/// (range_tracker_options::validate()); 0 leaves a move out.
struct range_move_probabilities {
  double random_walk = 0.5;       ///< default 0.5; > 0: every group and frame has a move
  double snap_to_previous = 0.1;  ///< default 0.1
  double snap_to_head = 0.1;      ///< default 0.1
  double snap_to_forearm = 0.2;   ///< default 0.2
  double snap_to_depth = 0.1;     ///< default 0.1
  double swing_limb = 0.1;        ///< default 0.1 (not in the thesis)
};

/// The default move policy (range_move_policy): the moves above with `probabilities`.
/// A move whose data is missing in a frame (no previous pose, no head or forearm
/// candidate) is left out of it. Snap to head runs only in the head_torso group, snap to
/// forearm and swing limb only in the arm groups. The tracker builds it from
/// range_tracker_options::move_probabilities (range_tracker_policies.hpp).
struct range_default_moves {
  range_move_probabilities probabilities;

  /// The groups the arm moves run in.
  [[nodiscard]] static std::vector<std::string> arm_groups() {
    return {body_blocks::left_arm.name, body_blocks::right_arm.name, body_blocks::both_arms};
  }

  template <class Mixture>
  void add_moves(Mixture& moves, const std::shared_ptr<const range_move_data>& data) const {
    const auto& pr = probabilities;
    moves.add("random_walk", pr.random_walk, range_random_walk{data});
    if (pr.snap_to_previous > 0 && data->previous.size() > 0)
      moves.add("snap_to_previous", pr.snap_to_previous, range_snap_to_previous{data});
    if (pr.snap_to_head > 0 && !data->heads.empty())
      moves.add("snap_to_head", pr.snap_to_head, range_snap_to_head{data},
                {body_blocks::head_torso.name});
    if (pr.snap_to_forearm > 0 && !data->forearms.empty())
      moves.add("snap_to_forearm", pr.snap_to_forearm, range_snap_to_forearm{data}, arm_groups());
    if (pr.snap_to_depth > 0)
      moves.add("snap_to_depth", pr.snap_to_depth, range_snap_to_depth{data});
    if (pr.swing_limb > 0) moves.add("swing_limb", pr.swing_limb, range_swing_limb{}, arm_groups());
  }
};

}  // namespace articulate
