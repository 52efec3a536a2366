// The random subject population (sim/population.hpp) and the leaning actions
// (sim/motion.hpp): draws reproduce per seed, stay inside the stated ranges and the
// anatomy rules, and the population spans the whole stated ranges; the leaning actions
// lean the rendered truth's torso by at least 40 degrees and keep the hands in the
// pace's speed range.
#include "test_support.hpp"

#include <articulate/core/random.hpp>
#include <articulate/sim/generator.hpp>
#include <articulate/sim/population.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

using namespace articulate;
using namespace articulate::sim;

namespace {

/// The angle (radians) of the truth's torso axis (pelvis to lower neck) from the vertical;
/// the camera is level, so the vertical is the camera's y axis.
double torso_angle(const joint_positions& j) {
  const Eigen::Vector3d axis = j[index_of(joint::lower_neck)] - j[index_of(joint::pelvis)];
  return std::acos(std::clamp(-axis.normalized().y(), -1.0, 1.0));
}

}  // namespace

TEST_CASE("population: the presets A-E keep the anatomy rules, broken rules are named") {
  for (const char c : {'A', 'B', 'C', 'D', 'E'}) {
    INFO("subject ", c);
    CHECK(anatomy_violation(subject(c)).empty());
    CHECK_NOTHROW(validate_anatomy(subject(c)));
  }
  subject_shape s;
  s.wrist_radius = 0.045;  // wider than the elbow
  CHECK(anatomy_violation(s) == "wrist_radius");
  CHECK_THROWS_NAMING(validate_anatomy(s), "wrist_radius");
  s = {};
  s.leg_length = 0.5;  // legs as long as the torso
  CHECK_THROWS_NAMING(validate_anatomy(s), "leg_length");
  s = {};
  s.shoulder_width = 0.2;  // the neck does not fit between the arms
  CHECK_THROWS_NAMING(validate_anatomy(s), "torso_half_width");
  s = {};
  s.torso_length = -1;
  CHECK_THROWS_NAMING(validate_anatomy(s), "torso_length");
}

TEST_CASE("population: the same seed gives the same subjects, another seed others") {
  random_engine a = make_stream(7, 2), b = make_stream(7, 2), c = make_stream(8, 2);
  for (int i = 0; i < 20; ++i) {
    const subject_shape sa = random_subject(a), sb = random_subject(b), sc = random_subject(c);
    CHECK(sa.torso_length == sb.torso_length);
    CHECK(sa.leg_length == sb.leg_length);
    CHECK(sa.torso_half_width == sb.torso_half_width);
    CHECK(sa.ankle_radius == sb.ankle_radius);
    CHECK(sa.upper_arm_length != sc.upper_arm_length);
  }
}

TEST_CASE("population: draws stay in the stated ranges and span them") {
  const population_options o;
  const subject_shape a;  // subject A, the reference of every factor
  random_engine engine = make_stream(2026, 2);
  constexpr int draws = 3000;
  double lo_h = 9, hi_h = 0, lo_g = 9, hi_g = 0, lo_p = 9, hi_p = -9, lo_w = 9, hi_w = 0;
  double lo_a = 9, hi_a = 0, lo_torso = 9, hi_torso = 0, lo_ratio = 9, hi_ratio = 0;
  double lo_sh = 9, hi_sh = 0;
  for (int i = 0; i < draws; ++i) {
    subject_factors f;
    const subject_shape s = random_subject(engine, o, &f);
    CHECK_NOTHROW(s.validate());
    CHECK(anatomy_violation(s).empty());
    // The factors lie in their ranges and the shape is theirs.
    CHECK(f.stature >= o.stature_min);
    CHECK(f.stature <= o.stature_max);
    CHECK(f.girth >= o.girth_min);
    CHECK(f.girth <= o.girth_max);
    CHECK(std::abs(f.torso_leg) <= o.torso_leg_spread);
    CHECK(f.shoulder >= o.shoulder_min);
    CHECK(f.shoulder <= o.shoulder_max);
    CHECK(std::abs(f.arm - 1) <= o.arm_spread);
    for (const double j : f.jitter) CHECK(std::abs(j - 1) <= o.width_jitter);
    const subject_shape again = subject_from_factors(f);
    CHECK(again.torso_length == s.torso_length);
    CHECK(again.thigh_radius == s.thigh_radius);
    // The dimensions follow from the factors (within the 0.1 mm rounding).
    CHECK(s.torso_length ==
          doctest::Approx(a.torso_length * f.stature * (1 + f.torso_leg)).epsilon(0.001));
    CHECK(s.leg_length ==
          doctest::Approx(a.leg_length * f.stature * (1 - f.torso_leg)).epsilon(0.001));
    CHECK(s.upper_arm_length ==
          doctest::Approx(a.upper_arm_length * f.stature * f.arm).epsilon(0.001));
    CHECK(s.shoulder_width ==
          doctest::Approx(a.shoulder_width * f.stature * f.shoulder).epsilon(0.001));
    CHECK(s.torso_half_width ==
          doctest::Approx(a.torso_half_width * f.stature * f.girth * f.jitter[0]).epsilon(0.002));
    // Every dimension is a whole number of 0.1 mm.
    CHECK(std::abs(s.hand_length * 1e4 - std::round(s.hand_length * 1e4)) < 1e-6);
    lo_h = std::min(lo_h, f.stature), hi_h = std::max(hi_h, f.stature);
    lo_g = std::min(lo_g, f.girth), hi_g = std::max(hi_g, f.girth);
    lo_p = std::min(lo_p, f.torso_leg), hi_p = std::max(hi_p, f.torso_leg);
    lo_w = std::min(lo_w, f.shoulder), hi_w = std::max(hi_w, f.shoulder);
    lo_a = std::min(lo_a, f.arm), hi_a = std::max(hi_a, f.arm);
    const double torso = s.torso_length / a.torso_length;
    lo_torso = std::min(lo_torso, torso), hi_torso = std::max(hi_torso, torso);
    const double ratio = s.torso_length / s.leg_length;
    lo_ratio = std::min(lo_ratio, ratio), hi_ratio = std::max(hi_ratio, ratio);
    const double shoulders = s.shoulder_width / s.torso_length;
    lo_sh = std::min(lo_sh, shoulders), hi_sh = std::max(hi_sh, shoulders);
  }
  // Oracle: 3000 uniform draws come within 1 % of a range's width of both ends (the
  // chance of missing one end is (0.99)^3000, about 1e-13).
  const auto spans = [](double lo, double hi, double min, double max) {
    const double margin = 0.01 * (max - min);
    return lo <= min + margin && hi >= max - margin;
  };
  CHECK(spans(lo_h, hi_h, o.stature_min, o.stature_max));
  CHECK(spans(lo_g, hi_g, o.girth_min, o.girth_max));
  CHECK(spans(lo_p, hi_p, -o.torso_leg_spread, o.torso_leg_spread));
  CHECK(spans(lo_w, hi_w, o.shoulder_min, o.shoulder_max));
  CHECK(spans(lo_a, hi_a, 1 - o.arm_spread, 1 + o.arm_spread));
  // The lengths vary by at least +-15 % around subject A, and the proportions vary: torso
  // against legs and shoulders against torso beyond the span of the presets A-E.
  CHECK(lo_torso <= 0.85);
  CHECK(hi_torso >= 1.15);
  double preset_lo_ratio = 9, preset_hi_ratio = 0, preset_lo_sh = 9, preset_hi_sh = 0;
  for (const char c : {'A', 'B', 'C', 'D', 'E'}) {
    const subject_shape p = subject(c);
    preset_lo_ratio = std::min(preset_lo_ratio, p.torso_length / p.leg_length);
    preset_hi_ratio = std::max(preset_hi_ratio, p.torso_length / p.leg_length);
    preset_lo_sh = std::min(preset_lo_sh, p.shoulder_width / p.torso_length);
    preset_hi_sh = std::max(preset_hi_sh, p.shoulder_width / p.torso_length);
  }
  CHECK(lo_ratio < preset_lo_ratio - 0.05);
  CHECK(hi_ratio > preset_hi_ratio + 0.05);
  CHECK(hi_sh - lo_sh > 0.25);
  CHECK(hi_sh > preset_hi_sh);
}

TEST_CASE("population: bad options throw naming the option") {
  random_engine e(1);
  population_options o;
  o.girth_max = 0.7;  // below girth_min
  CHECK_THROWS_NAMING(random_subject(e, o), "girth_max");
  o = {};
  o.stature_min = std::nan("");
  CHECK_THROWS_NAMING(random_subject(e, o), "stature_min");
  o = {};
  o.torso_leg_spread = 0.5;
  CHECK_THROWS_NAMING(draw_subject_factors(e, o), "torso_leg_spread");
  // Ranges no plausible body fits: the draws are rejected, then the options are named.
  o = {};
  o.shoulder_min = o.shoulder_max = 0.5;
  CHECK_THROWS_NAMING(random_subject(e, o), "options");
}

TEST_CASE("leaning actions lean the truth's torso at least 40 degrees within 2 s") {
  for (const motion_kind kind :
       {motion_kind::throw_object, motion_kind::pick_up, motion_kind::side_lean})
    for (const motion_pace pace : {motion_pace::slow, motion_pace::fast})
      for (const std::uint64_t seed : {1u, 2u, 3u, 4u}) {
        random_engine e(seed);
        const subject_shape shape = random_subject(e);
        motion_options o;
        o.kind = kind;
        o.pace = pace;
        o.left_arm = seed % 2 == 0;
        const scene_generator g(shape, motion(o, shape, e), make_room({}, e));
        double most = 0;
        for (int i = 0; i < 30; ++i)  // the frames of 2 s at 15 fps
          most = std::max(most, torso_angle(g.joints_at(i / 15.0)));
        INFO(short_name(kind), pace == motion_pace::slow ? " slow" : " fast", " seed ", seed,
             " largest torso angle (deg) ", most * 180 / std::numbers::pi);
        CHECK(most >= leaning_motion_min_lean);
        CHECK(torso_angle(g.joints_at(0)) < 15 * std::numbers::pi / 180);  // starts upright
        // Sideways for LEAN (the neck beside the pelvis in the image), forward otherwise
        // (the neck nearer the camera than the pelvis).
        double sideways = 0, forward = 0;
        for (int i = 0; i < 30; ++i) {
          const joint_positions j = g.joints_at(i / 15.0);
          const Eigen::Vector3d axis = j[index_of(joint::lower_neck)] - j[index_of(joint::pelvis)];
          sideways = std::max(sideways, std::abs(axis.x()) / axis.norm());
          forward = std::max(forward, -axis.z() / axis.norm());
        }
        if (kind == motion_kind::side_lean)
          CHECK(sideways >= std::sin(leaning_motion_min_lean));
        else
          CHECK(forward >= std::sin(leaning_motion_min_lean));
      }
}

TEST_CASE("leaning actions: hands within the pace's speed range, joints continuous") {
  for (const motion_kind kind :
       {motion_kind::throw_object, motion_kind::pick_up, motion_kind::side_lean})
    for (const motion_pace pace : {motion_pace::slow, motion_pace::fast})
      for (const char who : {'A', 'D', 'E'}) {
        random_engine e(11);
        motion_options o;
        o.kind = kind;
        o.pace = pace;
        const subject_shape shape = subject(who);
        const motion m(o, shape, e);
        const double dt = 1.0 / 120;
        joint_positions previous = pose_skeleton(shape, m.pose_at(0)).joints;
        double peak = 0;
        for (double t = dt; t < 6.0; t += dt) {
          const joint_positions now = pose_skeleton(shape, m.pose_at(t)).joints;
          for (const joint j : {joint::hand_l, joint::hand_r})
            peak = std::max(peak, (now[index_of(j)] - previous[index_of(j)]).norm() / dt);
          for (std::size_t k = 0; k < joint_count; ++k) CHECK((now[k] - previous[k]).norm() < 0.05);
          previous = now;
        }
        INFO(short_name(kind), pace == motion_pace::slow ? " slow" : " fast", " subject ", who,
             " peak hand speed ", peak);
        if (pace == motion_pace::slow) {
          CHECK(peak >= hand_speed_slow_min);
          CHECK(peak <= hand_speed_slow_max);
        } else {
          CHECK(peak >= hand_speed_fast_min);
          CHECK(peak <= hand_speed_fast_max);
        }
      }
}
