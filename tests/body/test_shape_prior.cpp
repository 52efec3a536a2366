#include <articulate/body/pose_prior.hpp>
#include <articulate/body/shape_prior.hpp>
#include <articulate/sim/body.hpp>
#include <articulate/sim/cylinder_shape.hpp>

#include "test_support.hpp"

#include <cmath>
#include <string>

using namespace articulate;

TEST_CASE("the default adult and subjects A-E lie inside the adult proportions") {
  const shape_prior prior;
  INFO("default: ", prior.violation(body_shape{}));
  CHECK(prior.contains(body_shape{}));
  CHECK(prior.log_density(body_shape{}) == 0.0);
  for (const char who : {'A', 'B', 'C', 'D', 'E'}) {
    const body_shape s = sim::cylinder_shape(sim::subject(who));
    INFO("subject ", who, ": ", prior.violation(s), " stature ", prior.stature(s));
    CHECK(prior.contains(s));
    CHECK(prior.stature(s) > 1.5);
    CHECK(prior.stature(s) < 1.9);
    CHECK(prior.clamp(s) == s);  // inside: unchanged
  }
}

TEST_CASE("absurd shapes lie outside, named, and clamp() moves them inside") {
  const shape_prior prior;
  struct bad {
    const char* name;
    body_shape shape;
  };
  body_shape long_forearm, fat_arm, giant, tiny, wide_torso, flat_head, deep_drop;
  long_forearm.forearm_length = 0.40;  // a forearm stretched to a far hand
  fat_arm.upper_arm_width = 0.30;      // an upper arm swollen over the torso
  giant.head_length *= 1.6;
  giant.torso_length *= 1.6;
  giant.shoulder_width *= 1.6;
  giant.upper_arm_length *= 1.6;
  giant.forearm_length *= 1.6;
  tiny = giant;
  for (double* l : {&tiny.head_length, &tiny.torso_length, &tiny.shoulder_width,
                    &tiny.upper_arm_length, &tiny.forearm_length})
    *l /= 1.6 * 1.6;
  wide_torso.torso_width = 0.70;
  flat_head.head_width = 0.05;
  deep_drop.shoulder_drop = 0.30;
  const bad cases[] = {{"arm", long_forearm},       {"upper_arm_width", fat_arm},
                       {"stature", giant},          {"stature", tiny},
                       {"torso_width", wide_torso}, {"head_width", flat_head},
                       {"shoulder_drop", deep_drop}};
  for (const auto& [name, s] : cases) {
    INFO("expected ", std::string(name), ", got ", prior.violation(s));
    CHECK(!prior.contains(s));
    CHECK(std::isinf(prior.log_density(s)));
    CHECK(prior.violation(s).find(name) == 0);
    const body_shape c = prior.clamp(s);
    INFO("clamped: ", prior.violation(c));
    CHECK(prior.contains(c));
  }
  body_shape negative;
  negative.head_width = -1;
  CHECK_THROWS_NAMING(prior.clamp(negative), "head_width");
  adult_proportions p;
  p.arm = {1.2, 1.1};
  CHECK_THROWS_NAMING(shape_prior(p), "arm");
  p = {};
  p.forearm_fraction = 1.5;
  CHECK_THROWS_NAMING(shape_prior(p), "forearm_fraction");
}

TEST_CASE("adult_proportions reject an implied-stature band no shape can meet") {
  adult_proportions p;
  p.implied_stature = {1.1, 1.3};
  CHECK_THROWS_NAMING(p.validate(), "implied_stature");
  p.implied_stature = {0.7, 0.95};
  CHECK_THROWS_NAMING(p.validate(), "implied_stature");
  p.implied_stature = {0.8, 1.25};
  CHECK_NOTHROW(p.validate());
}

TEST_CASE("the torso length follows the stature the other lengths imply") {
  const shape_prior prior;
  const body_shape a = sim::cylinder_shape(sim::subject('A'));
  // Subject A's proportions are close to Drillis and Contini's: within 5 %.
  CHECK(std::abs(prior.torso_length_for(a) - a.torso_length) < 0.05 * a.torso_length);
  body_shape twice = a;
  twice.head_length *= 1.1;
  twice.shoulder_width *= 1.1;
  twice.upper_arm_length *= 1.1;
  twice.forearm_length *= 1.1;
  CHECK(prior.torso_length_for(twice) == doctest::Approx(1.1 * prior.torso_length_for(a)));
}

TEST_CASE("pose_prior: a shape and a limb sigma of their own") {
  const body_shape s;
  const upper_body_pose pose = neutral_pose(s, 2.0);
  upper_body_pose longer = pose;
  longer.hand_l += 0.06 * (pose.hand_l - pose.elbow_l).normalized();  // the left forearm 6 cm long
  longer.pelvis_offset.y() += 0.06;                                   // and the torso
  pose_prior p(s);
  const double before = p.log_limb_term(longer);
  p.set_length_sigma(p.options().length_sigma);  // one sigma: eq. 7.11 unchanged
  CHECK(p.log_limb_term(longer) == before);
  p.set_length_sigma(0.03, 0.06);  // the limbs widened, the torso kept
  const double forearm = 0.06 * 0.06 / (2 * 0.06 * 0.06), torso = 0.06 * 0.06 / (2 * 0.03 * 0.03);
  CHECK(p.log_limb_term(longer) == doctest::Approx(-(forearm + torso)));
  body_shape other = s;
  other.forearm_length += 0.06;
  p.set_shape(other);
  p.set_length_sigma(0.03);
  CHECK(p.shape() == other);
  // The left forearm now fits; the right one is 6 cm short of the new length.
  CHECK(p.log_limb_term(longer) == doctest::Approx(-(torso + torso)));
  // The arms' own sigma: widened head and shoulders, the forearm kept at 0.03.
  p.set_shape(s);
  p.set_length_sigma(0.03, 0.06, 0.03);
  CHECK(p.log_limb_term(longer) == doctest::Approx(-(torso + torso)));
  p.set_length_sigma(0.03, 0.03, 0.06);  // only the arms widened
  CHECK(p.log_limb_term(longer) == doctest::Approx(-(forearm + torso)));
  p.set_shape(other);
  CHECK_THROWS_NAMING(p.set_length_sigma(0.0), "length_sigma");
  CHECK_THROWS_NAMING(p.set_length_sigma(0.03, -1.0), "length_sigma");
  CHECK_THROWS_NAMING(p.set_length_sigma(0.03, 0.06, 0.0), "length_sigma");
  body_shape no_torso;
  no_torso.torso_length = 0;
  CHECK_THROWS_NAMING(p.set_shape(no_torso), "torso_length");
}
