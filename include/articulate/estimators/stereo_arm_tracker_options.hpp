#pragma once
// The options of the chapter-6 stereo arm tracker (estimators/stereo_arm_tracker.hpp).
//
// Each member states its meaning, unit, default, valid range and the thesis section it
// belongs to; members marked "not in the thesis" fill in what the thesis leaves open.
// validate() enforces the ranges and is called by the tracker's constructors, which
// throw articulate::invalid_argument naming the member.

#include <articulate/body/stereo_arm_model.hpp>
#include <articulate/core/error.hpp>
#include <articulate/detect/depth_features.hpp>
#include <articulate/detect/head_detector.hpp>
#include <articulate/detect/non_torso_points.hpp>
#include <articulate/stochastic/restart.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace articulate {

/// The objective of sec. 6.3.2: the number of distinct non-torso points near the arm
/// model's fixtures.
struct stereo_objective_options {
  /// Fixtures per limb (upper arm, forearm; four limbs): count, default 4, range [1, 32].
  /// Not in the thesis (Fig. 6.5 shows a few per limb): four keep neighbouring fixtures
  /// closer than the search diameter on an adult's limb at 2-3 m, so a limb's points are
  /// covered without gaps.
  std::size_t fixtures_per_limb = 4;
  /// The image search radius about a fixture: pixels at 640 wide, scaled by width / 640;
  /// default 15 (sec. 6.3.2: "a radius of about 15 pixels" on the 640x480 Bumblebee
  /// images), range (0, 200].
  double radius_640 = 15.0;
  /// Largest depth difference between a point and a fixture: metres, default 0.08, range
  /// (0, 1]. The thesis: "within .05 units in depth" (sec. 6.3.2) for fixtures on the
  /// limb's surface; ours lie on the axis less a fixed surface_offset, while adults' limb
  /// radii range over 0.03-0.065 m and a turned chest's measured yaw leaves the shoulders
  /// a few centimetres off in depth, so 0.05 m would reject the points of whole limbs
  /// (docs/stereo-tracker.md compares the values).
  double depth_tolerance = 0.08;
  /// The limb's visible surface before its axis, subtracted from a fixture's depth before
  /// the comparison: metres, default 0.04 (an adult arm's radius), range [0, 0.5]. Not in
  /// the thesis: its fixtures lie on the limb's surface; ours lie on the axis the joints
  /// are reported on.
  double surface_offset = 0.04;
  /// Tie-breaking terms, in points (the count's unit) per radian, subtracted from the
  /// count: bend_weight times each elbow's bend (the angle between upper arm and forearm)
  /// and rest_weight times each upper arm's elevation. Range [0, 100] each (0 and 0: the
  /// thesis's count). Not in the thesis: they decide the direction of a limb that
  /// explains no point (outside the image, or in front of the torso inside the box, whose
  /// points are removed). bend_weight defaults to 1.5: a forearm without points then
  /// continues its upper arm instead of lying anywhere, and a full bend (pi rad) costs 4.7
  /// points, fewer than the points a forearm in view explains. rest_weight defaults
  /// to 0. docs/stereo-tracker.md says what they do to the accuracy.
  double bend_weight = 1.5;
  double rest_weight = 0.0;

  void validate(std::string_view where) const {
    require(fixtures_per_limb >= 1 && fixtures_per_limb <= 32, where, "objective.fixtures_per_limb",
            "must be in [1, 32]", fixtures_per_limb);
    require(std::isfinite(radius_640) && radius_640 > 0 && radius_640 <= 200, where,
            "objective.radius_640", "must be in (0, 200] px", radius_640);
    require(std::isfinite(depth_tolerance) && depth_tolerance > 0 && depth_tolerance <= 1, where,
            "objective.depth_tolerance", "must be in (0, 1] m", depth_tolerance);
    require(std::isfinite(surface_offset) && surface_offset >= 0 && surface_offset <= 0.5, where,
            "objective.surface_offset", "must be in [0, 0.5] m", surface_offset);
    require(std::isfinite(bend_weight) && bend_weight >= 0 && bend_weight <= 100, where,
            "objective.bend_weight", "must be in [0, 100]", bend_weight);
    require(std::isfinite(rest_weight) && rest_weight >= 0 && rest_weight <= 100, where,
            "objective.rest_weight", "must be in [0, 100]", rest_weight);
  }
  /// The search radius in an image `width` pixels wide.
  [[nodiscard]] double radius_px(index_t width) const {
    return radius_640 * static_cast<double>(width) / 640.0;
  }
};

/// The depth head detector used as the head source when there is no colour image
/// (sec. 7.3.3.1 on the stereo depth): eq. 7.12's outline search on the frame's depth.
struct stereo_depth_head_options {
  /// The detector's options; max_candidates 10 (not 5): the chest, the shoulders and the
  /// hips also fit the outline, and the head must be among the candidates to be chosen;
  /// no foreground required below the head (see make_detector).
  head_detector_options detector = make_detector();
  /// The detector's foreground: depths nearer than this, metres; default 3.6 (behind a
  /// subject 2-3.2 m away, before a wall 3.8 m or more away), range (0, 100).
  double max_depth = 3.6;
  /// With a previous head, candidates within this many head radii of it are preferred
  /// to better-scoring ones farther away: default 3, range [0, 100] (0: always the best
  /// score). Not in the thesis (its face tracker keeps the head from frame to frame).
  double keep_radius = 3.0;
  /// A candidate is a head only when less than this fraction of the strip above its crown
  /// lies at its depth (depth_head_source::clear_above): default 0.2, range (0, 1] (1:
  /// every candidate). Not in the thesis: the subject is upright (sec. 6.1), so nothing
  /// of the subject is above the head, while the detector's outline also fits the chest.
  double clear_fraction = 0.2;

  [[nodiscard]] static head_detector_options make_detector() {
    head_detector_options o;
    o.max_candidates = 10;
    // Stereo leaves holes where a shirt has no texture, so the torso under a head may be
    // missing from the depth: no foreground is required below a stereo head (where the
    // detector asks for it).
    no_foreground_below(o);
    return o;
  }
  template <class Options>
  static void no_foreground_below(Options& o) {
    if constexpr (requires { o.min_foreground_below = 0.0; }) o.min_foreground_below = 0.0;
  }

  void validate(std::string_view where) const {
    detector.validate(std::string(where) + " (heads)");
    require(std::isfinite(max_depth) && max_depth > 0 && max_depth < 100, where, "heads.max_depth",
            "must be in (0, 100) m", max_depth);
    require(std::isfinite(keep_radius) && keep_radius >= 0 && keep_radius <= 100, where,
            "heads.keep_radius", "must be in [0, 100]", keep_radius);
    require(clear_fraction > 0 && clear_fraction <= 1, where, "heads.clear_fraction",
            "must be in (0, 1]", clear_fraction);
  }
};

/// Data-driven arm proposals (estimators/stereo_arm_tracker_hands.hpp; not in the
/// thesis): on every frame, the non-torso points farthest from each shoulder are hand
/// candidates, and inverse kinematics turns each into arm angles at `swivels` elbow
/// positions. Each arm's proposals, and the previous frame's best arm (posture 0 on a fresh
/// start), are scored with the other arm of that particle, ranked, and the k-th best left is paired
/// with the k-th best right in `share` of the APF's initial particles.
struct stereo_hand_proposal_options {
  /// Fraction of the particles (rounded down) replaced by proposals on every frame with
  /// a pose: default 0.05, range [0, 0.5] (0: no proposals, the thesis).
  double share = 0.05;
  /// Hand candidates per arm: count, default 3, range [1, 32].
  std::size_t candidates = 3;
  /// Least distance between two candidates of one arm: metres, default 0.15 (a hand's
  /// length: the next candidate is another limb or another end), range [0, 2].
  double spacing = 0.15;
  /// Elbow positions per candidate about the shoulder-hand axis, 45 degrees apart at the
  /// default: count, default 8, range [1, 32] (docs/stereo-tracker.md compares 4, 8 and
  /// 12).
  std::size_t swivels = 8;
  /// Points nearer the shoulder than this are not hands: metres, default 0.2, range
  /// [0, max_reach).
  double min_reach = 0.2;
  /// Points farther from the shoulder than this are not the arm's: metres, default 0.95
  /// (the longest arm of the bounds, 0.86 m to the middle of the hand, and half a hand),
  /// range (0, 5].
  double max_reach = 0.95;
  /// How far a hand may cross the body's midline (the head's axis) toward the other arm:
  /// metres, default 0.1, range [0, 2].
  double cross = 0.1;

  void validate(std::string_view where) const {
    require(share >= 0 && share <= 0.5, where, "hand_proposals.share", "must be in [0, 0.5]",
            share);
    require(candidates >= 1 && candidates <= 32, where, "hand_proposals.candidates",
            "must be in [1, 32]", candidates);
    require(std::isfinite(spacing) && spacing >= 0 && spacing <= 2, where, "hand_proposals.spacing",
            "must be in [0, 2] m", spacing);
    require(swivels >= 1 && swivels <= 32, where, "hand_proposals.swivels", "must be in [1, 32]",
            swivels);
    require(std::isfinite(max_reach) && max_reach > 0 && max_reach <= 5, where,
            "hand_proposals.max_reach", "must be in (0, 5] m", max_reach);
    require(std::isfinite(min_reach) && min_reach >= 0 && min_reach < max_reach, where,
            "hand_proposals.min_reach", "must be in [0, max_reach) m", min_reach);
    require(std::isfinite(cross) && cross >= 0 && cross <= 2, where, "hand_proposals.cross",
            "must be in [0, 2] m", cross);
  }
};

struct stereo_arm_tracker_options {
  /// Particles of the APF (sec. 6.2): count, default 600, range [1, 100000]. The thesis
  /// gives no number; 600 is three times the postures, so a restart holds each posture
  /// and repeats the best-ranked, and the set still covers a forearm in fast motion
  /// between restarts, within the 20 ms frame budget at 320x240 (docs/stereo-tracker.md
  /// compares 200 to 700 particles and gives the cost).
  std::size_t particles = 600;
  /// Annealing layers per frame (Fig. 6.3): count, default 8, range [1, 100]. The thesis
  /// gives no value; Deutscher et al. use 10. Fewer layers leave time for the 600
  /// particles within a frame's budget; docs/stereo-tracker.md compares the choices.
  std::size_t layers = 8;
  /// The predefined postures (sec. 6.3.3): count, default 200 (the thesis's number),
  /// range [1, 100000].
  std::size_t postures = 200;
  /// Forced restart from the postures every `restart.period` frames: default 10
  /// (sec. 6.3.3), range [1, 100000].
  apf_restart_options restart{};
  /// On a restart frame, this fraction of the particles (rounded down) are the previous
  /// frame's best-scoring ones, the rest the predefined postures: default 0.25, range
  /// [0, 1) (0: the thesis's restart from the postures alone). Not in the thesis: a
  /// restart that converges more slowly than one frame loses a good track for a frame or
  /// two; with kept particles a good track survives it, and a failed one is still
  /// replaced by the postures that fit better.
  double restart_keep = 0.25;
  /// On a restart frame, recombine the postures arm by arm (each arm's postures ranked by
  /// the objective with the other arm fixed, the k-th best left with the k-th best right;
  /// stereo_arm_tracker::arm_wise_postures), at the cost of two evaluations per posture.
  /// Default true; false: the postures as they are (the thesis). Not in the thesis: the
  /// objective is close to a sum over the arms, and 200 postures of two arms rarely hold
  /// one with both arms right, while ranked arm by arm the best pairs come first.
  bool arm_wise_postures = true;
  /// On a frame that is not a restart frame, this fraction of the particles (rounded
  /// down) are the best arm-wise recombined postures (arm_wise_postures; at two
  /// evaluations per posture) and the rest the previous frame's best-scoring particles:
  /// default 0.25, range [0, 1) (0: the previous particles alone, the thesis). Not in the
  /// thesis: a fast forearm leaves the previous particles' reach and, between restarts,
  /// the filter does not find it again; the postures that fit the frame bring it back
  /// within the frame.
  double reseed = 0.25;
  /// APF layers on a frame with no previous particles (the first frame, after reset()):
  /// count, default 24, range [1, 1000]. Not in the thesis: converging from the
  /// postures alone takes more layers than following a previous frame.
  std::size_t initial_layers = 24;
  /// The seed of the tracker's random numbers; frame k draws from make_stream(seed, k).
  std::uint64_t seed = 1;
  /// Highest-scoring distinct particles kept per frame (Rank-N evaluation, sec. 6.4):
  /// count, default 1, range [1, particles].
  std::size_t top_candidates = 1;

  /// The valid states (lengths and angles of the 11-DOF model).
  stereo_arm_bounds bounds{};
  /// The fixed proportions that place the model at the head.
  stereo_arm_geometry geometry{};
  /// The objective (sec. 6.3.2).
  stereo_objective_options objective{};
  /// The head's 3-D position from the depth map (sec. 6.3.1).
  head_anchor_options anchor{};
  /// The head/torso box and the subject's depth band (sec. 6.3.1).
  torso_box_options box{};
  /// The chest's turn measured in the box (measure_torso_yaw); max_yaw 0 keeps the
  /// shoulders parallel to the image (the thesis).
  torso_yaw_options torso_yaw{};
  /// The depth head detector (the default head source).
  stereo_depth_head_options heads{};
  /// Data-driven arm proposals from the hand candidates (stereo_arm_tracker_hands.hpp).
  stereo_hand_proposal_options hand_proposals{};

  /// Perturbation of the APF (Fig. 6.3, "perturb samples"): Gaussian with these standard
  /// deviations at layer 0, shrinking by sqrt(1/2) per layer. Not in the thesis. Lengths
  /// metres, default 0.01 (a frame-to-frame length estimate changes little), range
  /// [0, 1]; angles radians, default 0.25 (about 7 cm at the hand of a 0.3 m limb),
  /// range [0, pi].
  double length_sigma = 0.01;
  double angle_sigma = 0.25;
  /// Probability that a coordinate is perturbed in a layer: default 0.5 (a good limb is
  /// not spoilt by noise on the others: the objective is close to a sum over limbs),
  /// range (0, 1].
  double coordinate_probability = 0.5;
  /// Probability per limb and particle that the first layer draws the limb's two angles
  /// afresh in the bounds, halving per layer (stereo_arm_perturbation): default
  /// 0.1, range [0, 1]. Not in the thesis: its diffusion cannot turn a forearm from up to
  /// down between restarts; a fresh draw of one limb keeps the others' fit.
  double jump_probability = 0.1;

  void validate(std::string_view where = "articulate::stereo_arm_tracker") const {
    require(particles >= 1 && particles <= 100000, where, "particles", "must be in [1, 100000]",
            particles);
    require(layers >= 1 && layers <= 100, where, "layers", "must be in [1, 100]", layers);
    require(postures >= 1 && postures <= 100000, where, "postures", "must be in [1, 100000]",
            postures);
    require(restart_keep >= 0 && restart_keep < 1, where, "restart_keep", "must be in [0, 1)",
            restart_keep);
    require(reseed >= 0 && reseed < 1, where, "reseed", "must be in [0, 1)", reseed);
    require(initial_layers >= 1 && initial_layers <= 1000, where, "initial_layers",
            "must be in [1, 1000]", initial_layers);
    require(restart.period >= 1 && restart.period <= 100000, where, "restart.period",
            "must be in [1, 100000]", restart.period);
    require(top_candidates >= 1 && top_candidates <= particles, where, "top_candidates",
            "must be in [1, particles]", top_candidates);
    bounds.validate(std::string(where) + " (bounds)");
    geometry.validate(std::string(where) + " (geometry)");
    objective.validate(where);
    anchor.validate(std::string(where) + " (anchor)");
    box.validate(std::string(where) + " (box)");
    torso_yaw.validate(std::string(where) + " (torso_yaw)");
    heads.validate(where);
    hand_proposals.validate(where);
    require(std::isfinite(length_sigma) && length_sigma >= 0 && length_sigma <= 1, where,
            "length_sigma", "must be in [0, 1] m", length_sigma);
    require(std::isfinite(angle_sigma) && angle_sigma >= 0 && angle_sigma <= 3.15, where,
            "angle_sigma", "must be in [0, pi] rad", angle_sigma);
    require(coordinate_probability > 0 && coordinate_probability <= 1, where,
            "coordinate_probability", "must be in (0, 1]", coordinate_probability);
    require(jump_probability >= 0 && jump_probability <= 1, where, "jump_probability",
            "must be in [0, 1]", jump_probability);
  }
};

}  // namespace articulate
