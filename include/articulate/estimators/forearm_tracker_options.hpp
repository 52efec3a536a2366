#pragma once
// The options of the chapter-3 forearm tracker (estimators/forearm_tracker.hpp): every
// number it uses, with the thesis's value where the thesis gives one.

#include <articulate/core/error.hpp>
#include <articulate/detect/colour_forearm.hpp>
#include <articulate/detect/colour_forearm_tracking.hpp>

#include <cmath>
#include <string>
#include <string_view>

namespace articulate {

struct forearm_tracker_options {
  /// The features and the detector (sec. 3.2.1-3.2.2).
  colour_forearm_options features{};
  /// Frames that must pass after an arm's detection before it is detected again: default 5
  /// (sec. 3.3.1: "preventing the system from performing successive detection on a given
  /// limb until at least 5 frames have passed"), range [1, 1000].
  int redetect_interval = 5;
  /// Levenberg-Marquardt iterations per model fit (sec. 3.2.3: "a fixed number of
  /// iterations"; the thesis does not give it): default 8, range [1, 100].
  int lm_iterations = 8;
  /// The fixed-size region about the previous forearm whose features are computed
  /// (sec. 3.2.3): the model's bounding box grown by this many head heights on each side;
  /// default 0.8, range (0, 10].
  double track_margin = 0.8;
  /// The tracked region of the pointing circle (the hand alone, which swings farther per
  /// frame than its own size): the circle grown by this many head heights; default 1.5,
  /// range (0, 10].
  double pointing_track_margin = 1.5;
  /// When the pointing circle's LM fit loses the hand (coverage below
  /// pointing_exit_coverage or fullness below loss_fullness) the circle restarts on the most
  /// skin-covered hand square of its tracked region (as the hand fallback of a detection,
  /// the other arm masked), kept if it passes those tests: default true (false: the arm is
  /// lost and waits for the throttled re-detection).
  bool pointing_reacquire = true;
  /// While a lost arm's re-detection waits for the throttle (redetect_interval), its hand is
  /// held by the pointing circle on the most skin-covered hand square of the circle's
  /// tracked region about its last hand, when that square and the circle are at least
  /// loss_fullness skin, the circle covers pointing_exit_coverage and no bare forearm runs
  /// on from it (the tests a tracked circle passes): default true (false: the arm stays
  /// lost until the re-detection). The result marks such an arm (arm_result::held).
  bool hold_hand = true;
  /// When the circle fails those tests there (typically a bare forearm running on from the
  /// square), the arm is held by the lateral model along the longest skin run from the
  /// circle instead (the run's end nearer the last forearm's elbow is the elbow when the
  /// arm was last the lateral model, else the end nearer the shoulder; its length within
  /// the detector's; LM fit and tip search), kept when the run reaches pointing_exit_run,
  /// the model holds at least hand_fallback_fullness skin (a detection's test for a bare
  /// forearm), is longer than the shortest forearm (short_run_loss's test), has its elbow
  /// within the loss test's reach (reach_factor) and its hand on the arm's side
  /// (midline_margin): default true (false: such an arm stays lost until the
  /// re-detection). Only with hold_hand. A held arm, circle or forearm, is tracked from the
  /// next frame on and detected again only once it is lost again.
  bool hold_forearm = true;
  /// Fig. 3.8: the lateral model "falls below a threshold" of fullness (not given in the
  /// thesis): default 0.75, range [0, 1].
  double lateral_fullness_floor = 0.75;
  /// Fig. 3.8: a model is switched to when its fullness exceeds this and its coverage
  /// exceeds switch_coverage: defaults 0.9 and 0.9 (sec. 3.2.4: "above 90% and it
  /// accounts for 90% of the nearby skin pixels"), range [0, 1].
  double switch_fullness = 0.9;
  double switch_coverage = 0.9;
  /// The expanded region of the coverage score (Fig. 3.7): the model grown by this many
  /// head heights; default 0.25, range (0, 5].
  double coverage_margin = 0.25;
  /// Loss (sec. 3.2.4): "the total number of skin pixels falls below a threshold": the
  /// model's skin pixels below this share of its pixels; default 0.3, range [0, 1].
  double loss_fullness = 0.3;
  /// Loss also when the tracked elbow is farther from the Fig. 3.3 shoulder (at the height
  /// the shirt gives, measure_shoulder) than this many times the detector's longest upper
  /// arm (upper_arm_length + 2 upper_arm_sigma): default 1.25, range [1, 100].
  double reach_factor = 1.25;
  /// The pointing model is left (by a re-detection, Fig. 3.8) when its coverage falls
  /// below this (the forearm shows again beside the hand): default 0.6, range [0, 1].
  double pointing_exit_coverage = 0.6;
  /// The lateral model's finger tips follow the end of the hand's skin along its axis
  /// (detect/colour_forearm_tracking.hpp skin_run_end; eq. 3.3 fits centre and angle, not
  /// the length, and the detector's lengths are 0.2 h apart): the tip is searched from the
  /// model's centre to this many head heights beyond its end, default 0.8, range [0, 5]
  /// (0: the length stays the detected one).
  double tip_reach = 0.8;
  /// A gap in the skin longer than this many head heights ends the hand: default 0.15,
  /// range (0, 1].
  double tip_gap = 0.15;
  /// The forearm the tip search may leave: elbow to the hand's centre at least this many
  /// head heights (a forearm foreshortened toward the camera), default 0.3, range (0, 10].
  double tip_min_forearm = 0.3;
  /// A tracked lateral model whose skin run along its axis (the tip search) is no longer
  /// than the shortest forearm the search keeps (tip_min_forearm + hand_extent) is lost
  /// (sec. 3.2.4's loss: then held or re-detected as any lost arm): the fit has left the
  /// forearm's axis (a swing beyond the LM's basin leaves it across the forearm, on a patch
  /// of its skin) or holds a hand alone (a sleeve), and the fullness test, which a patch of
  /// skin passes, does not see it. Default true (false: the short model is tracked on);
  /// without a tip search (tip_reach 0) no model is lost this way.
  bool short_run_loss = true;
  /// The lateral model's hand centre lies hand_extent head heights behind its finger tips
  /// scaled by the model's length over the unforeshortened elbow-to-tips length
  /// (rest_forearm_length + hand_extent): a forearm reaching toward the camera is seen
  /// shorter, and its hand with it. The factor is kept in [hand_foreshortening, 1]:
  /// default 0.5, range (0, 1] (1: the hand always hand_extent behind the tips).
  double hand_foreshortening = 0.5;
  /// The face mask (sec. 3.2.3: "the face region is masked out to prevent detectors from
  /// being attracted to it") reaches this many head heights below the chin, over the box's
  /// width, so the neck's skin is masked with it: default 0.35, range [0, 5].
  double neck_mask = 0.35;
  /// A detection whose forearm (eq. 3.1-3.2, after the tip search) has a fullness below
  /// this, or no accepted forearm, falls back to the hand alone, tracked by the pointing
  /// circle (Fig. 3.6(c): "only the hand is visible"; also a sleeved forearm, where sec.
  /// 3.2's short-sleeve assumption fails): default 0.4, range [0, 1] (0: no fallback).
  double hand_fallback_fullness = 0.4;
  /// The hand's square (pointing_diameter wide) must be at least this share skin (also
  /// when the circle re-finds a hand, pointing_reacquire): default 0.25, range [0, 1]. The
  /// circle inside the square is pi/4 of it, so a quarter of the square lying in the
  /// circle is about loss_fullness's default share of the circle: a hand is found on about
  /// as much skin as keeps it tracked. A hand covers only part of the square and the
  /// face-learned model reads a shaded hand as skin only in part, so a higher share misses
  /// hands in plain view.
  double hand_fallback_min_skin = 0.25;
  /// Every search for a hand (a detection's forearm, the hand alone, the circle's re-finding
  /// and the held hand or forearm) takes one only when it lies on the arm's side of the head
  /// box's vertical centre line or at most this many head heights past it (the detector's
  /// hand, the hand square's centre before its fit, the held forearm's fitted hand);
  /// tracking by the LM fit is not limited.
  /// Default 0.5, range [0, 100] (100: any side). Reason: with both arms lost, each arm's
  /// search region reaches the other arm's hand, and an arm that takes it is then tracked
  /// there while its own hand is left.
  double midline_margin = 0.5;
  /// The upper arm of the arm model when only the hand is seen (the circle's elbow):
  /// shoulder to elbow in head heights, default 1.3, range (0, 10]. Longer than the
  /// detector's rest length (colour_forearm_options::upper_arm_length, 1.15 h, the centre
  /// of eq. 3.2's soft constraint): the circle's elbow lies exactly this far from the
  /// shoulder, and an adult's upper arm is about 1.4 head heights, seen shorter when it
  /// leans toward or away from the camera. sleeve_elbow_options::upper_length has the same
  /// default.
  double rest_upper_arm_length = 1.3;
  /// The forearm of the arm model when only the hand is seen (the circle's elbow): elbow
  /// to the hand's centre in head heights, default 1.4 (between the detector's lengths),
  /// range (0, 10].
  double rest_forearm_length = 1.4;
  /// The pointing model is also left when the skin runs on from the hand's centre farther
  /// than this many head heights in some direction (a bare forearm shows again; a hand
  /// alone runs about 0.4 h from its centre): default 0.8, range (0, 10].
  double pointing_exit_run = 0.8;
  /// The elbow of an arm tracked by its hand alone (the pointing circle, a sleeved
  /// forearm) is the bend of the arm's colour ridge (detect/colour_forearm_tracking.hpp
  /// sleeve_elbow: shirt or skin from the shoulder through the elbow to the hand) instead
  /// of the arm model's fixed-length guess alone: default true.
  bool sleeve_elbow = true;
  /// That search's grid and weights (head heights).
  sleeve_elbow_options sleeve{};
  /// The shirt's colour model (the skin model's learning, sec. 3.2.1, on another region)
  /// is learned from the torso below the chin: over +-shirt_half_width head heights about
  /// the head's centre and from shirt_top to shirt_bottom head heights below the chin;
  /// defaults 0.45, 0.6, 1.6 (below the Fig. 3.3 shoulders at 0.41), ranges (0, 5],
  /// [0, 10) and (shirt_top, 10].
  double shirt_half_width = 0.45;
  double shirt_top = 0.6;
  double shirt_bottom = 1.6;
  /// The shoulder from which the circle's arm-model elbow hangs (arm_model_elbow, also
  /// sleeve_elbow's prior, its ridge's start and its upper arm's length) and from which the
  /// loss test's reach (reach_factor) is measured is at the height read from the shirt's top
  /// (detect/colour_forearm_tracking.hpp shirt_shoulder_height, measured whenever the shirt's
  /// model is learned and at every skin update with the last shirt's colours; a frame whose
  /// shirt gives no top keeps the last height) instead of the Fig. 3.3 model's fixed 1.41 h
  /// below the head box's top: default true. The circle's elbow
  /// comes from the arm model alone (the hand has no orientation), so it inherits every error
  /// of that shoulder; a hard reach from a shoulder placed high loses a hanging forearm. The
  /// detector keeps the model's shoulder (its upper-arm term is soft).
  bool measure_shoulder = true;
  /// That measurement's run, rows, columns and depth (head heights).
  shoulder_height_options shoulder{};
  /// 3/4 model length as a share of the lateral model's: default 0.55, range (0, 1).
  double three_quarter_ratio = 0.55;
  /// Pointing circle diameter: head heights, default 0.6 (a hand seen end-on), range
  /// (0, 5].
  double pointing_diameter = 0.6;
  /// Detections whose eq. 3.1 score exceeds this are not accepted (no forearm there):
  /// default 2.5 (nats-scale; the skin floor alone scores 3.9), range (0, 1000].
  double accept_score = 2.5;
  /// The face-learned skin model is relearned every this many frames with a head (sec.
  /// 3.2.1 updates it from every face; relearning costs a frame's sub-sampled histogram):
  /// default 10, range [1, 1000].
  int skin_update_interval = 10;

  void validate(std::string_view where = "articulate::forearm_tracker") const {
    features.validate(std::string(where) + " (features)");
    const auto unit = [&](double v, std::string_view name) {
      require(std::isfinite(v) && v >= 0 && v <= 1, where, name, "must be in [0, 1]", v);
    };
    require(redetect_interval >= 1 && redetect_interval <= 1000, where, "redetect_interval",
            "must be in [1, 1000]", redetect_interval);
    require(lm_iterations >= 1 && lm_iterations <= 100, where, "lm_iterations",
            "must be in [1, 100]", lm_iterations);
    require(std::isfinite(track_margin) && track_margin > 0 && track_margin <= 10, where,
            "track_margin", "must be in (0, 10]", track_margin);
    require(std::isfinite(pointing_track_margin) && pointing_track_margin > 0 &&
                pointing_track_margin <= 10,
            where, "pointing_track_margin", "must be in (0, 10]", pointing_track_margin);
    unit(lateral_fullness_floor, "lateral_fullness_floor");
    unit(switch_fullness, "switch_fullness");
    unit(switch_coverage, "switch_coverage");
    require(std::isfinite(coverage_margin) && coverage_margin > 0 && coverage_margin <= 5, where,
            "coverage_margin", "must be in (0, 5]", coverage_margin);
    unit(loss_fullness, "loss_fullness");
    unit(pointing_exit_coverage, "pointing_exit_coverage");
    require(std::isfinite(reach_factor) && reach_factor >= 1 && reach_factor <= 100, where,
            "reach_factor", "must be in [1, 100]", reach_factor);
    require(std::isfinite(tip_reach) && tip_reach >= 0 && tip_reach <= 5, where, "tip_reach",
            "must be in [0, 5]", tip_reach);
    require(std::isfinite(tip_gap) && tip_gap > 0 && tip_gap <= 1, where, "tip_gap",
            "must be in (0, 1]", tip_gap);
    require(std::isfinite(tip_min_forearm) && tip_min_forearm > 0 && tip_min_forearm <= 10, where,
            "tip_min_forearm", "must be in (0, 10]", tip_min_forearm);
    require(
        std::isfinite(hand_foreshortening) && hand_foreshortening > 0 && hand_foreshortening <= 1,
        where, "hand_foreshortening", "must be in (0, 1]", hand_foreshortening);
    require(std::isfinite(neck_mask) && neck_mask >= 0 && neck_mask <= 5, where, "neck_mask",
            "must be in [0, 5]", neck_mask);
    unit(hand_fallback_fullness, "hand_fallback_fullness");
    unit(hand_fallback_min_skin, "hand_fallback_min_skin");
    require(std::isfinite(midline_margin) && midline_margin >= 0 && midline_margin <= 100, where,
            "midline_margin", "must be in [0, 100]", midline_margin);
    require(
        std::isfinite(rest_forearm_length) && rest_forearm_length > 0 && rest_forearm_length <= 10,
        where, "rest_forearm_length", "must be in (0, 10]", rest_forearm_length);
    require(std::isfinite(rest_upper_arm_length) && rest_upper_arm_length > 0 &&
                rest_upper_arm_length <= 10,
            where, "rest_upper_arm_length", "must be in (0, 10]", rest_upper_arm_length);
    require(std::isfinite(pointing_exit_run) && pointing_exit_run > 0 && pointing_exit_run <= 10,
            where, "pointing_exit_run", "must be in (0, 10]", pointing_exit_run);
    require(
        std::isfinite(three_quarter_ratio) && three_quarter_ratio > 0 && three_quarter_ratio < 1,
        where, "three_quarter_ratio", "must be in (0, 1)", three_quarter_ratio);
    require(std::isfinite(pointing_diameter) && pointing_diameter > 0 && pointing_diameter <= 5,
            where, "pointing_diameter", "must be in (0, 5]", pointing_diameter);
    require(std::isfinite(accept_score) && accept_score > 0 && accept_score <= 1000, where,
            "accept_score", "must be in (0, 1000]", accept_score);
    sleeve.validate(std::string(where) + " (sleeve)");
    shoulder.validate(std::string(where) + " (shoulder)");
    require(std::isfinite(shirt_half_width) && shirt_half_width > 0 && shirt_half_width <= 5, where,
            "shirt_half_width", "must be in (0, 5]", shirt_half_width);
    require(std::isfinite(shirt_top) && shirt_top >= 0 && shirt_top < 10, where, "shirt_top",
            "must be in [0, 10)", shirt_top);
    require(std::isfinite(shirt_bottom) && shirt_bottom > shirt_top && shirt_bottom <= 10, where,
            "shirt_bottom", "must be in (shirt_top, 10]", shirt_bottom);
    require(skin_update_interval >= 1 && skin_update_interval <= 1000, where,
            "skin_update_interval", "must be in [1, 1000]", skin_update_interval);
  }
};

}  // namespace articulate
