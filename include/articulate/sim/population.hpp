#pragma once
// A population of random subjects around the five presets A-E (body.hpp), for held-out
// evaluation data on bodies the tracker was never tuned on.
//
// The distribution. Every dimension is subject A's (the subject_shape defaults) times
// factors drawn independently and uniformly, each within the range of
// population_options (defaults in brackets):
//   stature  h in [stature_min, stature_max] [0.85, 1.15]: every length (torso, neck,
//            head height, arms, hand, legs, shoulder width and drop) and, with the girth,
//            every width;
//   girth    g in [girth_min, girth_max] [0.8, 1.3]: every radius and half width except
//            the head's (chest, hips, neck, arms, hands, legs);
//   torso_leg p in [-torso_leg_spread, torso_leg_spread] [0.10]: the torso length times
//            (1 + p), the leg length times (1 - p) (long torso, short legs or the reverse);
//   shoulder w in [shoulder_min, shoulder_max] [0.9, 1.15]: the shoulder width (and the
//            shoulder drop) relative to the stature (narrow or broad shoulders);
//   arm      a in [1 - arm_spread, 1 + arm_spread] [0.07]: the upper arm, forearm and
//            hand lengths relative to the stature;
//   jitter   each width field on its own times [1 - width_jitter, 1 + width_jitter]
//            [0.05], and the head's three dimensions together times the same range, so no
//            two parts scale exactly alike.
// So with the defaults: the torso length is A's times [0.765, 1.265], the legs' times
// [0.765, 1.265], the arms' times [0.79, 1.23], the shoulder width A's times
// [0.765, 1.32], the widths A's times [0.646, 1.57] (girth x stature x jitter). Every
// dimension is rounded to 0.1 mm, so model.txt (6 significant digits) holds it exactly.
//
// Plausibility. A draw is kept only when it passes subject_shape::validate() and
// anatomy_violation() (the rules below, which A-E satisfy); otherwise the factors are
// drawn again (rare with the defaults: a small, broad-chested subject with narrow
// shoulders). The kept draws are therefore the distribution above conditioned on the
// rules; every factor still spans its whole range.

#include <articulate/core/error.hpp>
#include <articulate/core/random.hpp>
#include <articulate/sim/body.hpp>

#include <array>
#include <cmath>
#include <string_view>

namespace articulate::sim {

/// The proportions a plausible adult body keeps (every rule holds for A-E with a margin).
/// Returns the name of the subject_shape field of the first rule `s` breaks, or an empty
/// view when it breaks none:
///   wrist_radius < elbow_radius <= upper_arm_radius, ankle_radius < thigh_radius
///     (limbs taper away from the body);
///   upper_arm_radius < torso_half_width (the chest is wider than an arm);
///   torso_half_width < shoulder_width / 2 + upper_arm_radius (the chest does not bulge
///     past the arms hanging at the shoulders);
///   neck_radius + upper_arm_radius < shoulder_width / 2 (the neck fits between the arms);
///   hip_half_width in [0.6, 1.3] x torso_half_width;
///   leg_length in [1.35, 2.35] x torso_length;
///   upper_arm_length + forearm_length + hand_length in [1.1, 1.9] x torso_length;
///   shoulder_width in [0.5, 1.0] x torso_length;
///   neck_length + head_height in [0.4, 0.8] x torso_length.
[[nodiscard]] inline std::string_view anatomy_violation(const subject_shape& s) {
  if (!(s.wrist_radius < s.elbow_radius)) return "wrist_radius";
  if (!(s.elbow_radius <= s.upper_arm_radius)) return "elbow_radius";
  if (!(s.ankle_radius < s.thigh_radius)) return "ankle_radius";
  if (!(s.upper_arm_radius < s.torso_half_width)) return "upper_arm_radius";
  if (!(s.torso_half_width < 0.5 * s.shoulder_width + s.upper_arm_radius))
    return "torso_half_width";
  if (!(s.neck_radius + s.upper_arm_radius < 0.5 * s.shoulder_width)) return "neck_radius";
  const auto within = [](double v, double lo, double hi) { return v >= lo && v <= hi; };
  if (!within(s.hip_half_width / s.torso_half_width, 0.6, 1.3)) return "hip_half_width";
  if (!within(s.leg_length / s.torso_length, 1.35, 2.35)) return "leg_length";
  if (!within((s.upper_arm_length + s.forearm_length + s.hand_length) / s.torso_length, 1.1, 1.9))
    return "upper_arm_length";
  if (!within(s.shoulder_width / s.torso_length, 0.5, 1.0)) return "shoulder_width";
  if (!within((s.neck_length + s.head_height) / s.torso_length, 0.4, 0.8)) return "head_height";
  return {};
}

/// validate() and then the rules of anatomy_violation(): throws articulate::invalid_argument
/// naming the field of the first broken rule.
inline void validate_anatomy(const subject_shape& s,
                             std::string_view where = "articulate::sim::validate_anatomy") {
  s.validate(where);
  const std::string_view bad = anatomy_violation(s);
  require(bad.empty(), where, bad.empty() ? "shape" : bad,
          "breaks a proportion rule of anatomy_violation()", "out of proportion");
}

/// The ranges of the population (see the file comment). Every factor is dimensionless.
struct population_options {
  double stature_min = 0.85, stature_max = 1.15;   ///< lengths x h; range [0.5, 2], min <= max
  double girth_min = 0.8, girth_max = 1.3;         ///< widths x g; range [0.5, 2], min <= max
  double torso_leg_spread = 0.10;                  ///< p's half range; [0, 0.3]
  double shoulder_min = 0.9, shoulder_max = 1.15;  ///< shoulder width x w; [0.5, 2], min <= max
  double arm_spread = 0.07;                        ///< a's half range; [0, 0.3]
  double width_jitter = 0.05;                      ///< per-width factor's half range; [0, 0.2]

  void validate(std::string_view where = "articulate::sim::population_options") const {
    const auto range = [&](const char* lo_name, double lo, const char* hi_name, double hi) {
      require(std::isfinite(lo) && lo >= 0.5 && lo <= 2, where, lo_name, "must be in [0.5, 2]", lo);
      require(std::isfinite(hi) && hi >= lo && hi <= 2, where, hi_name,
              "must be in [the minimum, 2]", hi);
    };
    range("stature_min", stature_min, "stature_max", stature_max);
    range("girth_min", girth_min, "girth_max", girth_max);
    range("shoulder_min", shoulder_min, "shoulder_max", shoulder_max);
    require(std::isfinite(torso_leg_spread) && torso_leg_spread >= 0 && torso_leg_spread <= 0.3,
            where, "torso_leg_spread", "must be in [0, 0.3]", torso_leg_spread);
    require(std::isfinite(arm_spread) && arm_spread >= 0 && arm_spread <= 0.3, where, "arm_spread",
            "must be in [0, 0.3]", arm_spread);
    require(std::isfinite(width_jitter) && width_jitter >= 0 && width_jitter <= 0.2, where,
            "width_jitter", "must be in [0, 0.2]", width_jitter);
  }
};

/// One subject's factors (see the file comment); jitter[k] multiplies the k-th width
/// (order: torso_half_width, torso_half_depth, neck_radius, upper_arm_radius,
/// elbow_radius, wrist_radius, hand_half_width, hand_half_thickness, hip_half_width,
/// thigh_radius, ankle_radius, then the head).
struct subject_factors {
  double stature = 1, girth = 1, torso_leg = 0, shoulder = 1, arm = 1;
  std::array<double, 12> jitter{1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1};
};

/// The shape of subject A scaled by `f`, each dimension rounded to 0.1 mm. Not checked:
/// random_subject() checks its draws.
[[nodiscard]] inline subject_shape subject_from_factors(const subject_factors& f) {
  const subject_shape a;  // subject A
  const auto mm = [](double v) { return std::round(v * 1e4) / 1e4; };
  const double h = f.stature, g = f.girth * f.stature;
  const auto& j = f.jitter;
  subject_shape s;
  s.torso_length = mm(a.torso_length * h * (1 + f.torso_leg));
  s.leg_length = mm(a.leg_length * h * (1 - f.torso_leg));
  s.shoulder_width = mm(a.shoulder_width * h * f.shoulder);
  s.shoulder_drop = mm(a.shoulder_drop * h * f.shoulder);
  s.neck_length = mm(a.neck_length * h);
  s.head_height = mm(a.head_height * h * j[11]);
  s.head_half_width = mm(a.head_half_width * h * j[11]);
  s.head_half_depth = mm(a.head_half_depth * h * j[11]);
  s.upper_arm_length = mm(a.upper_arm_length * h * f.arm);
  s.forearm_length = mm(a.forearm_length * h * f.arm);
  s.hand_length = mm(a.hand_length * h * f.arm);
  s.torso_half_width = mm(a.torso_half_width * g * j[0]);
  s.torso_half_depth = mm(a.torso_half_depth * g * j[1]);
  s.neck_radius = mm(a.neck_radius * g * j[2]);
  s.upper_arm_radius = mm(a.upper_arm_radius * g * j[3]);
  s.elbow_radius = mm(a.elbow_radius * g * j[4]);
  s.wrist_radius = mm(a.wrist_radius * g * j[5]);
  s.hand_half_width = mm(a.hand_half_width * g * j[6]);
  s.hand_half_thickness = mm(a.hand_half_thickness * g * j[7]);
  s.hip_half_width = mm(a.hip_half_width * g * j[8]);
  s.thigh_radius = mm(a.thigh_radius * g * j[9]);
  s.ankle_radius = mm(a.ankle_radius * g * j[10]);
  return s;
}

/// Factors drawn from the distribution of `o` (no plausibility check).
template <bit_engine Engine>
[[nodiscard]] subject_factors draw_subject_factors(Engine& engine,
                                                   const population_options& o = {}) {
  o.validate("articulate::sim::draw_subject_factors");
  subject_factors f;
  f.stature = uniform(engine, o.stature_min, o.stature_max);
  f.girth = uniform(engine, o.girth_min, o.girth_max);
  f.torso_leg = uniform(engine, -o.torso_leg_spread, o.torso_leg_spread);
  f.shoulder = uniform(engine, o.shoulder_min, o.shoulder_max);
  f.arm = uniform(engine, 1 - o.arm_spread, 1 + o.arm_spread);
  for (double& x : f.jitter) x = uniform(engine, 1 - o.width_jitter, 1 + o.width_jitter);
  return f;
}

/// A random subject of the population (the file comment gives the distribution): the
/// same engine state gives the same subject. Draws again while a draw breaks validate()
/// or anatomy_violation(); throws articulate::invalid_argument naming `options` when
/// 1000 draws in a row do (ranges no plausible body fits). `factors`, unless null,
/// receives the kept draw's factors.
template <bit_engine Engine>
[[nodiscard]] subject_shape random_subject(Engine& engine, const population_options& options = {},
                                           subject_factors* factors = nullptr) {
  for (int attempt = 0; attempt < 1000; ++attempt) {
    const subject_factors f = draw_subject_factors(engine, options);
    const subject_shape s = subject_from_factors(f);
    bool valid = true;
    try {
      s.validate();
    } catch (const invalid_argument&) {
      valid = false;
    }
    if (valid && anatomy_violation(s).empty()) {
      if (factors) *factors = f;
      return s;
    }
  }
  throw_invalid_argument("articulate::sim::random_subject", "options",
                         "give no anatomically plausible subject in 1000 draws", "too wide");
}

}  // namespace articulate::sim
