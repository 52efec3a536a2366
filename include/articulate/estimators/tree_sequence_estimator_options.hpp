#pragma once
// The options of the chapter-4 tree sequence estimator (estimators/tree_sequence_estimator.hpp).

#include <articulate/core/error.hpp>
#include <articulate/search/sequence_search.hpp>
#include <articulate/search/upper_body_model.hpp>

#include <cmath>
#include <string>
#include <string_view>

namespace articulate {

struct tree_sequence_estimator_options {
  /// The search of every frame: M = 10, sigma = 40 px (sec. 4.6), W = 30 px and
  /// P_limb > 1/2 (sec. 4.8); `first_stage` is filled by the estimator when
  /// partial_update is on.
  search::sequence_options sequence{};
  /// The partial update of sec. 4.7.3 (head and torso first, then the arms): default on.
  bool partial_update = true;
  /// The motion mask of eq. 4.10 and the discontinuous-motion admission of sec. 4.7.2:
  /// default on (sec. 4.8's second row).
  bool motion_mask = true;
  /// sigma_TH of eq. 4.10: the largest channel difference that is not motion, 8-bit
  /// levels; default 20, range [0, 255].
  double motion_threshold = 20;
  /// L of eq. 4.10: the second frame differenced is n - L; default 1 ("Typically L = 1"),
  /// range [1, 30].
  int lag = 1;
  /// The head box height (px) at which the Fig. 4.3 model has scale 1: default 61 (the
  /// model's head for a person 300 px tall), range (0, 10000].
  double head_height_at_unit_scale = 61;
  /// Re-anchor (a full search rooted at the head) when the head source's box centre is
  /// farther than this many box heights from the best candidate's top_head: default 0.75,
  /// range (0, 100].
  double reanchor_distance = 0.75;
  /// Part costs: per-pixel costs are clamped to [-1, 1]; the shirt cost is
  /// -log(P_shirt / P_frame) / shirt_cost_scale (nats per unit), default 2, range (0, 100].
  double shirt_cost_scale = 2;

  void validate(std::string_view where = "articulate::tree_sequence_estimator") const {
    require(sequence.window >= 1 && sequence.window <= 10000, where, "window",
            "must be in [1, 10000]", sequence.window);
    require(std::isfinite(sequence.motion_threshold) && sequence.motion_threshold >= 0 &&
                sequence.motion_threshold <= 1,
            where, "motion_threshold", "must be in [0, 1] (P_limb)", sequence.motion_threshold);
    require(sequence.search.m >= 1 && sequence.search.m <= 255, where, "m", "must be in [1, 255]",
            sequence.search.m);
    require(std::isfinite(sequence.search.sigma) && sequence.search.sigma >= 0, where, "sigma",
            "must be finite and >= 0", sequence.search.sigma);
    require(std::isfinite(motion_threshold) && motion_threshold >= 0 && motion_threshold <= 255,
            where, "motion_threshold", "must be in [0, 255] levels", motion_threshold);
    require(lag >= 1 && lag <= 30, where, "lag", "must be in [1, 30]", lag);
    require(std::isfinite(head_height_at_unit_scale) && head_height_at_unit_scale > 0 &&
                head_height_at_unit_scale <= 10000,
            where, "head_height_at_unit_scale", "must be in (0, 10000]", head_height_at_unit_scale);
    require(std::isfinite(reanchor_distance) && reanchor_distance > 0 && reanchor_distance <= 100,
            where, "reanchor_distance", "must be in (0, 100]", reanchor_distance);
    require(std::isfinite(shirt_cost_scale) && shirt_cost_scale > 0 && shirt_cost_scale <= 100,
            where, "shirt_cost_scale", "must be in (0, 100]", shirt_cost_scale);
  }
};

}  // namespace articulate
