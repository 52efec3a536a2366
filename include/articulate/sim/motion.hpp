#pragma once
// Motions of the evaluation protocol as smooth joint-angle trajectories.
//
// Sec. 7.4.1 sorts the test data into four categories: single arm profile (SAPr, one arm
// moving mostly parallel to the image plane, e.g. waving), single arm pointing (SAPt, an
// arm pointing toward the camera, elbows hidden behind hands), two arm motion (TAM) and
// body arm motion (BAM, motion dominated by the body). Sec. 7.4.2 adds walking toward and
// across the camera while moving the arms; sec. 7.4.3 notes that fast motion is what
// breaks the tracker, so every motion has a slow and a fast pace.
//
// Speeds follow real hand speeds in the UTKinect-Action3D skeletons (Xia, Chen and
// Aggarwal, CVPR Workshops 2012, waveHands segments). The slow pace peaks near 1 m/s
// (hand_speed_slow below), the fast pace near 2.5-3 m/s (hand_speed_fast); walking is
// 0.5 m/s (slow) and 0.9 m/s (fast), a comfortable indoor pace in front of a sensor.
//
// Three leaning actions go beyond the thesis's categories, for held-out data: throwing
// (THR: from the wind-up, hand behind the head, the torso leans forward by up to 49-54
// degrees as the arm swings over the shoulder), picking up (PICK: both arms reach for
// the floor as the torso bends forward by up to 57-63 degrees) and leaning sideways
// (LEAN: the torso bends up to 49-54 degrees toward the active arm, which reaches down
// along the leg, while the other arm goes over the head). Each starts within 15 degrees
// of upright and leans more than leaning_motion_min_lean within its first 2 s at either
// pace; the hands keep to the pace's speed range.
//
// Every trajectory is a sum of sinusoids in the joint angles (infinitely differentiable);
// a seed varies phases and amplitudes by a few percent, so two seeds give two different
// performances of the same motion.

#include <articulate/core/error.hpp>
#include <articulate/core/random.hpp>
#include <articulate/sim/body.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string_view>

namespace articulate::sim {

enum class motion_kind {
  single_arm_profile,   ///< SAPr: waving, arm parallel to the image plane
  single_arm_pointing,  ///< SAPt: pointing at the camera
  two_arm,              ///< TAM
  body_arm,             ///< BAM
  walk_toward,          ///< walking toward the camera (sec. 7.4.2 "distance from camera")
  walk_across,          ///< walking across the view (sec. 7.4.2 "distance along camera")
  throw_object,         ///< THR: an overhand throw with a strong forward lean
  pick_up,              ///< PICK: bending forward to pick something up from the floor
  side_lean,            ///< LEAN: bending sideways, one arm down, the other over the head
};

inline constexpr std::array<motion_kind, 9> all_motions = {motion_kind::single_arm_profile,
                                                           motion_kind::single_arm_pointing,
                                                           motion_kind::two_arm,
                                                           motion_kind::body_arm,
                                                           motion_kind::walk_toward,
                                                           motion_kind::walk_across,
                                                           motion_kind::throw_object,
                                                           motion_kind::pick_up,
                                                           motion_kind::side_lean};

/// The leaning actions, whose torso reaches at least this far from vertical (radians,
/// 40 degrees) within the first 2 s, checked by the tests.
inline constexpr double leaning_motion_min_lean = 40 * std::numbers::pi / 180;

/// Short names as in sec. 7.4.1 (SAPr, SAPt, TAM, BAM) plus walk_toward / walk_across
/// and the leaning actions THR, PICK and LEAN.
[[nodiscard]] constexpr std::string_view short_name(motion_kind k) noexcept {
  switch (k) {
    case motion_kind::single_arm_profile:
      return "SAPr";
    case motion_kind::single_arm_pointing:
      return "SAPt";
    case motion_kind::two_arm:
      return "TAM";
    case motion_kind::body_arm:
      return "BAM";
    case motion_kind::walk_toward:
      return "walk_toward";
    case motion_kind::walk_across:
      return "walk_across";
    case motion_kind::throw_object:
      return "THR";
    case motion_kind::pick_up:
      return "PICK";
    case motion_kind::side_lean:
      return "LEAN";
  }
  return "?";
}

enum class motion_pace { slow, fast };

/// The stated speed ranges (m/s) of the hands' peak speed, checked by the tests.
inline constexpr double hand_speed_slow_min = 0.4, hand_speed_slow_max = 1.6;
inline constexpr double hand_speed_fast_min = 1.6, hand_speed_fast_max = 4.0;

struct motion_options {
  motion_kind kind = motion_kind::single_arm_profile;  ///< default SAPr
  motion_pace pace = motion_pace::slow;                ///< default slow
  /// Pelvis depth z at the start: metres, default 2.5, range (0.5, 10). Inside the
  /// SR3000's working range with the whole upper body in view.
  double distance = 2.5;
  double lateral = 0.0;  ///< pelvis x at the start: metres, default 0, range (-5, 5)
  /// The camera above the floor (as room_options::camera_height): metres, default 1.25,
  /// range (0.1, 5).
  double camera_height = 1.25;
  /// Walking distance of the walking motions: metres, default 1.2, range [0, 5); a
  /// walk_toward must end more than 0.5 m from the camera.
  double walk_length = 1.2;
  /// Single-arm motions use the subject's left arm (else right): default false.
  bool left_arm = false;

  void validate(std::string_view where = "articulate::sim::motion_options") const {
    require(std::isfinite(distance) && distance > 0.5 && distance < 10, where, "distance",
            "must be in (0.5, 10) m", distance);
    require(std::isfinite(lateral) && std::abs(lateral) < 5, where, "lateral",
            "must be in (-5, 5) m", lateral);
    require(std::isfinite(camera_height) && camera_height > 0.1 && camera_height < 5, where,
            "camera_height", "must be in (0.1, 5) m", camera_height);
    require(std::isfinite(walk_length) && walk_length >= 0 && walk_length < 5, where, "walk_length",
            "must be in [0, 5) m", walk_length);
    require(kind != motion_kind::walk_toward || distance - walk_length > 0.5, where, "walk_length",
            "must leave the subject more than 0.5 m from the camera", walk_length);
  }
};

/// Height of the pelvis joint above the floor for a subject standing straight.
[[nodiscard]] inline double standing_pelvis_height(const subject_shape& s) {
  return 0.05 + 0.95 * s.leg_length + s.ankle_radius;
}

/// A motion: options plus the seed-dependent variation. pose_at(t) is the pose at time t (s).
class motion {
 public:
  template <bit_engine Engine>
  motion(const motion_options& o, const subject_shape& shape, Engine& engine)
      : o_(o), shape_(shape) {
    o.validate("articulate::sim::motion");
    shape.validate("articulate::sim::motion");
    for (auto& p : phase_) p = uniform(engine, 0.0, 2 * std::numbers::pi);
    for (auto& a : gain_) a = uniform(engine, 0.9, 1.1);
    rate_ = (o.pace == motion_pace::fast ? 2.4 : 1.0) * uniform(engine, 0.95, 1.05);
  }

  [[nodiscard]] const motion_options& options() const noexcept { return o_; }

  /// A leaning action's frequency relative to the base frequency of pose_at (0.35 Hz
  /// slow): a throw and a sideways lean take longer than a quick pick-up, so every hand
  /// stays within the pace's stated speed range.
  [[nodiscard]] static constexpr double lean_frequency(motion_kind k) noexcept {
    return k == motion_kind::pick_up ? 1.3 : k == motion_kind::throw_object ? 0.5 : 0.6;
  }

  [[nodiscard]] body_pose pose_at(double t) const {
    constexpr double pi = std::numbers::pi;
    body_pose p;
    const double ground = o_.camera_height - standing_pelvis_height(shape_);
    p.pelvis = Eigen::Vector3d(o_.lateral, ground, o_.distance);
    // Rest: arms hanging, slightly forward, elbows a little bent.
    const arm_angles rest{{0.12, 0.6}, {0.35, 1.2}};
    p.left = rest;
    p.right = rest;
    const double w = 2 * pi * 0.35 * rate_;  // base angular frequency (rad/s): 0.35 Hz slow
    auto wave = [&](int k, double f) {
      return std::sin(f * w * t + phase_[static_cast<std::size_t>(k)]);
    };
    auto g = [&](int k) { return gain_[static_cast<std::size_t>(k)]; };
    arm_angles& active = o_.left_arm ? p.left : p.right;
    switch (o_.kind) {
      case motion_kind::single_arm_profile: {
        // The arm sweeps up and down in the frontal plane, the forearm waving ahead of it.
        active.upper = {1.2 + 0.55 * g(0) * wave(0, 1.0), 0.05 + 0.1 * wave(1, 0.5)};
        active.fore = {
            active.upper.elevation + 0.6 + 0.5 * g(1) * std::sin(w * t + phase_[0] + 0.9),
            0.1 + 0.1 * wave(2, 0.5)};
        break;
      }
      case motion_kind::single_arm_pointing: {
        // Raise the arm toward the camera and point at targets around the sensor.
        const double raise = 0.5 - 0.5 * std::cos(0.7 * w * t + phase_[0]);  // 0..1
        active.upper = {0.35 + 1.1 * g(0) * raise + 0.25 * wave(1, 1.1),
                        1.45 + 0.4 * g(2) * wave(2, 0.9)};
        active.fore = {active.upper.elevation + 0.15 + 0.2 * (1 - raise),
                       active.upper.azimuth + 0.05};
        break;
      }
      case motion_kind::two_arm: {
        // Left: sideways raise; right: forward-and-across sweep with the elbow bent.
        p.left.upper = {1.1 + 0.75 * g(0) * wave(0, 1.0), 0.15 + 0.15 * wave(3, 0.5)};
        p.left.fore = {p.left.upper.elevation + 0.4 + 0.3 * wave(1, 1.0), 0.3};
        p.right.upper = {1.0 + 0.5 * g(1) * wave(2, 0.8), 0.9 + 0.5 * g(2) * wave(4, 0.6)};
        p.right.fore = {p.right.upper.elevation + 0.5 + 0.4 * wave(5, 0.8),
                        p.right.upper.azimuth + 0.6};
        break;
      }
      case motion_kind::body_arm: {
        // The body leans, bends sideways and twists; the arms follow with smaller motions.
        p.lean = 0.18 + 0.18 * g(0) * wave(0, 0.6);
        p.side_bend = 0.22 * g(1) * wave(1, 0.5);
        p.twist = 0.35 * g(2) * wave(2, 0.6);
        p.yaw = 0.2 * wave(3, 0.3);
        p.pelvis.x() += 0.08 * wave(4, 0.3);
        p.head_tilt = 0.1 * wave(5, 0.6);
        active.upper = {0.8 + 0.6 * wave(1, 0.9), 0.8 + 0.3 * wave(3, 0.5)};
        active.fore = {active.upper.elevation + 0.5, active.upper.azimuth + 0.3};
        arm_angles& other = o_.left_arm ? p.right : p.left;
        other.upper = {0.3 + 0.2 * wave(4, 0.7), 0.5};
        other.fore = {other.upper.elevation + 0.4, 1.0};
        break;
      }
      case motion_kind::walk_toward:
      case motion_kind::walk_across: {
        const double speed = o_.pace == motion_pace::fast ? 0.9 : 0.5;  // m/s
        // Constant speed, then a smooth stop over `ramp` seconds (smoothstep speed profile)
        // that ends exactly walk_length from the start.
        constexpr double ramp = 0.6;
        const double stop = o_.walk_length / speed + 0.5 * ramp;   // the instant the subject stands
        const double u = std::clamp((stop - t) / ramp, 0.0, 1.0);  // 1 walking .. 0 standing
        const double amp = t < stop - ramp ? 1.0 : u * u * (3 - 2 * u);
        const double travelled =
            t < stop - ramp
                ? speed * std::max(t, 0.0)
                : speed * (stop - ramp) + speed * ramp * (0.5 - u * u * u + 0.5 * u * u * u * u);
        const bool toward = o_.kind == motion_kind::walk_toward;
        if (toward)
          p.pelvis.z() -= travelled;
        else
          p.pelvis.x() += travelled;
        // Steps of 0.6 m: one leg cycle per 1.2 m travelled.
        const double step = 2 * pi * travelled / 1.2 + phase_[0];
        p.leg_swing = amp * (toward ? 0.35 : 0.12) * std::sin(step);
        p.pelvis.y() -= amp * 0.015 * (1 - std::cos(2 * step));
        p.yaw = toward ? 0.0 : 0.15;
        // Arms: swing against the legs and wave the active arm (the user "moves his arms").
        p.left.upper = {0.25 * amp * std::sin(step + pi) + 0.1, pi / 2};
        p.left.fore = {p.left.upper.elevation + 0.35, pi / 2};
        p.right.upper = {0.25 * amp * std::sin(step) + 0.1, pi / 2};
        p.right.fore = {p.right.upper.elevation + 0.35, pi / 2};
        active.upper = {1.3 + 0.4 * g(1) * wave(1, 0.8), 0.2};
        active.fore = {active.upper.elevation + 0.7 + 0.4 * wave(2, 0.8), 0.3};
        break;
      }
      case motion_kind::throw_object:
      case motion_kind::pick_up:
      case motion_kind::side_lean:
        lean_pose(p, t);
        break;
    }
    return p;
  }

 private:
  // The leaning actions: s runs 0 (upright, wind-up) .. 1 (full lean) .. 0 as a raised
  // cosine, starting 0.5-0.9 rad past the upright end (s(0) in [0.06, 0.19]).
  void lean_pose(body_pose& p, double t) const {
    constexpr double pi = std::numbers::pi;
    const double w = 2 * pi * 0.35 * rate_;
    const double start = 0.5 + 0.4 * phase_[0] / (2 * pi);
    const double s = 0.5 - 0.5 * std::cos(lean_frequency(o_.kind) * w * t + start);
    auto wave = [&](int k, double f) {
      return std::sin(f * w * t + phase_[static_cast<std::size_t>(k)]);
    };
    const double depth = 1 + 0.5 * (gain_[0] - 1);  // 0.95 .. 1.05
    const double side = o_.left_arm ? 1.0 : -1.0;   // the active arm's side
    arm_angles& active = o_.left_arm ? p.left : p.right;
    arm_angles& other = o_.left_arm ? p.right : p.left;
    switch (o_.kind) {
      case motion_kind::throw_object: {
        // Wind-up: the hand behind and above the shoulder, the throwing shoulder turned
        // back; release and follow-through: the arm swings forward over the shoulder.
        p.lean = 0.9 * depth * s;
        p.twist = side * (0.45 - 0.8 * s);
        p.side_bend = 0.08 * wave(1, 0.5);
        p.yaw = 0.1 * wave(3, 0.3);
        p.head_tilt = 0.15 * s;
        active.upper = {2.2 - 0.95 * s + 0.05 * wave(2, 1.0), -0.2 + 1.2 * s};
        active.fore = {active.upper.elevation + 0.1 + 0.55 * (1 - s), active.upper.azimuth + 0.3};
        other.upper = {0.9 - 0.5 * s, 1.3};
        other.fore = {other.upper.elevation + 0.5, 1.5};
        break;
      }
      case motion_kind::pick_up: {
        // From holding an object at the waist to reaching for the floor with both hands.
        p.lean = 0.05 + 1.0 * depth * s;
        p.side_bend = 0.1 * wave(1, 0.5);
        p.head_tilt = 0.3 * s;
        const double reach = p.lean + 0.1;  // the arms hang toward the floor at full lean
        for (arm_angles* arm : {&p.left, &p.right}) {
          arm->upper = {0.3 + s * (reach - 0.3) + 0.05 * wave(2, 0.9), 1.2 + 0.3 * s};
          arm->fore = {arm->upper.elevation + 1.0 * (1 - s) + 0.05, 1.5};
        }
        break;
      }
      default: {  // side_lean
        p.side_bend = side * (0.05 + 0.85 * depth * s);
        p.lean = 0.1 * s + 0.05 * wave(1, 0.5);
        p.twist = 0.1 * wave(2, 0.4);
        const double bend = std::abs(p.side_bend);
        active.upper = {0.15 + s * (bend - 0.1), 0.3};
        active.fore = {active.upper.elevation + 0.15, 0.4};
        other.upper = {0.5 + 2.0 * s, 0.2};
        other.fore = {std::min(other.upper.elevation + 0.3, pi - 0.05), 0.3};
        break;
      }
    }
  }

  motion_options o_;
  subject_shape shape_;
  std::array<double, 6> phase_{};
  std::array<double, 3> gain_{};
  double rate_ = 1;
};

}  // namespace articulate::sim
