#pragma once
// Options of the colour-photograph pose estimator (estimators/image_pose_estimator.hpp).

#include <articulate/core/error.hpp>
#include <articulate/detect/colour_head_finder.hpp>
#include <articulate/detect/silhouette_head_finder.hpp>
#include <articulate/estimators/image_pose_estimator_policies.hpp>
#include <articulate/imgproc/appearance_models.hpp>

#include <cmath>
#include <string_view>

namespace articulate {

struct image_pose_estimator_options {
  /// M, candidates returned per person (sec. 4.6: 10). Range [1, 255].
  index_t top_m = 10;
  /// sigma of wprune in head widths: two kept candidates differ by at least this (sec. 4.6:
  /// 40 px for a head about 40 px wide). Default 1, range [0, 20].
  double sigma_heads = 1.0;
  /// Head width, pixels, of the reference model of Fig. 4.3 (make_upper_body_model at
  /// scale 1, whose head limb is 40 px wide): the model is scaled by
  /// head width / reference_head_width. Default 36, range [1, 1000].
  double reference_head_width = 36.0;
  /// Rectangular-grid spacing at scale 1, pixels (sec. 4.6: 4); scaled with the model and
  /// never below 1. Range [1, 64].
  double grid_step = 4.0;
  /// Heads wider than this, pixels, are searched on the image resampled so that the head
  /// is this wide (the model's scale follows): the search's cost grows with the cube of
  /// the scale, while PCK@0.2 needs joints to a fifth of a torso (about 0.7 head widths).
  /// Default 16, range [8, 1000] (1000: always full resolution).
  double search_head_width = 16.0;
  /// Most people returned per image. Default 3, range [1, 100].
  index_t max_people = 3;
  /// A further person is reported only if its confidence is within this margin of the
  /// best person's. Default 0.3, range [0, 100].
  double person_margin = 0.3;
  /// Weight of the best candidate's Psi per unit limb area in a person's confidence
  /// (confidence = head score - psi_weight * Psi / area). Default 1, range [0, 100].
  double psi_weight = 1.0;
  /// A head is taken to face the camera (subject's left = image right) when at least this
  /// share of its head-coloured pixels is skin, else it is seen from behind and the model's
  /// left and right are swapped. Default 0.35, range [0, 1]. A face detection always faces.
  double facing_skin_share = 0.35;
  /// Wrist = hand moved towards the elbow by this many head widths (at most half the
  /// forearm): the model's hand joint is the hand's centre. Default 0.35, range [0, 5].
  double wrist_offset_heads = 0.35;
  /// Further head hypotheses, unclaimed by any other person, whose candidates are merged
  /// into the most confident person's list (round robin). Default 2, range [0, 20].
  index_t alternative_anchors = 2;
  /// Margin added on every side of the image for the search, pixels at model scale 1
  /// (scaled with the head): joints may lie outside the image, and the limb rectangles
  /// of the Fig. 4.3 model near the border take the prefix sums' fast path.
  /// Default 64, range [0, 1000] (wider costs more time than it saves).
  double padding = 64.0;
  /// The search's canvas covers every position the model can reach from the head plus
  /// this many widths of the widest limb (the rectangles about a limb, e.g. eq. 4.11's
  /// strips at twice the limb width, must lie on it). Default 1.5, range [1, 10].
  double crop_margin = 1.5;
  /// Smallest image side accepted, pixels. Default 16, range >= 8.
  index_t min_image_side = 16;
  /// Heads given the full search. When the head source gives more, each is first
  /// searched coarsely (prerank_head_width, one candidate) and the most confident by
  /// that search's confidence are kept: the tree search, not the head score alone,
  /// chooses among head hypotheses (a head seen from behind, without a face, scores no
  /// better than dark clothing or hair-coloured clutter). Default 3, range [1, 100].
  index_t searched_heads = 3;
  /// Working head width of that coarse search, pixels: its cost is about
  /// (prerank_head_width / search_head_width)^3 of a full search. Default 6, range [4, 1000].
  double prerank_head_width = 6.0;
  /// Grid spacing of that coarse search, working pixels (the full search's spacing,
  /// grid_step scaled, would be 1 px at that width: as many positions as the full search).
  /// Default 2, range [1, 64].
  index_t prerank_grid_step = 2;

  /// The head finder's options; the estimator asks it for up to 8 heads (max_heads),
  /// searched_heads of which are searched fully.
  detect::colour_head_options heads = [] {
    detect::colour_head_options h;
    h.max_heads = 8;
    return h;
  }();
  /// The silhouette head finder's options, used when the HeadSource is
  /// detect::silhouette_head_finder (its colour options are then `heads`).
  detect::silhouette_head_options silhouette{};
  appearance_model_options appearance{};

  void validate(std::string_view where = "articulate::image_pose_estimator") const {
    require(top_m >= 1 && top_m <= 255, where, "top_m", "must be in [1, 255]", top_m);
    require(std::isfinite(sigma_heads) && sigma_heads >= 0 && sigma_heads <= 20, where,
            "sigma_heads", "must be in [0, 20]", sigma_heads);
    require(std::isfinite(reference_head_width) && reference_head_width >= 1 &&
                reference_head_width <= 1000,
            where, "reference_head_width", "must be in [1, 1000]", reference_head_width);
    require(std::isfinite(grid_step) && grid_step >= 1 && grid_step <= 64, where, "grid_step",
            "must be in [1, 64]", grid_step);
    require(std::isfinite(search_head_width) && search_head_width >= 8 && search_head_width <= 1000,
            where, "search_head_width", "must be in [8, 1000]", search_head_width);
    require(max_people >= 1 && max_people <= 100, where, "max_people", "must be in [1, 100]",
            max_people);
    require(std::isfinite(person_margin) && person_margin >= 0 && person_margin <= 100, where,
            "person_margin", "must be in [0, 100]", person_margin);
    require(std::isfinite(psi_weight) && psi_weight >= 0 && psi_weight <= 100, where, "psi_weight",
            "must be in [0, 100]", psi_weight);
    require(std::isfinite(facing_skin_share) && facing_skin_share >= 0 && facing_skin_share <= 1,
            where, "facing_skin_share", "must be in [0, 1]", facing_skin_share);
    require(std::isfinite(wrist_offset_heads) && wrist_offset_heads >= 0 && wrist_offset_heads <= 5,
            where, "wrist_offset_heads", "must be in [0, 5]", wrist_offset_heads);
    require(alternative_anchors >= 0 && alternative_anchors <= 20, where, "alternative_anchors",
            "must be in [0, 20]", alternative_anchors);
    require(std::isfinite(padding) && padding >= 0 && padding <= 1000, where, "padding",
            "must be in [0, 1000]", padding);
    require(std::isfinite(crop_margin) && crop_margin >= 1 && crop_margin <= 10, where,
            "crop_margin", "must be in [1, 10]", crop_margin);
    require(min_image_side >= 8, where, "min_image_side", "must be >= 8", min_image_side);
    require(searched_heads >= 1 && searched_heads <= 100, where, "searched_heads",
            "must be in [1, 100]", searched_heads);
    require(
        std::isfinite(prerank_head_width) && prerank_head_width >= 4 && prerank_head_width <= 1000,
        where, "prerank_head_width", "must be in [4, 1000]", prerank_head_width);
    require(prerank_grid_step >= 1 && prerank_grid_step <= 64, where, "prerank_grid_step",
            "must be in [1, 64]", prerank_grid_step);
    heads.validate();
    silhouette.validate();
    appearance.validate();
  }
};

}  // namespace articulate
