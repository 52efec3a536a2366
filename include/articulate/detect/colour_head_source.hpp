#pragma once
// Head sources for the colour-video estimators (thesis sec. 3.2.1: the face is found
// first; its box anchors the arm model and trains the skin model; sec. 4.8: the head
// anchors the tree search). Shared by the chapter-3 forearm tracker
// (estimators/forearm_tracker_policies.hpp) and the chapter-4 tree sequence estimator
// (estimators/tree_sequence_estimator_policies.hpp). A head source is called once a frame
// as
//   std::optional<rect> head(image_view<const rgb8> frame, const std::optional<rect>& previous)
// returning the head box (top of the head to the chin, frame pixels) or nothing. `previous`
// is the last box used, so a source can search near it first (sec. 3.2.1: "in subsequent
// frames, we only search in a neighborhood around the previous face result").
//  - given_head: a caller-set box, returned every frame (tests and programs that know
//    where the head is);
//  - skin_blob_head: the box whose lower 70% is most skin-coloured under a fixed
//    chromatic skin rule (no face-trained model exists before the head is found), near
//    the previous box when there is one;
//  - isolated_skin_head: skin_blob_head's search, scored against the skin beside the box,
//    so a skin-coloured patch of the background 1.5 box widths wide or wider does not win;
//  - colour_head_finder_source: the library's colour head finder
//    (detect/colour_head_finder.hpp) near the previous box, then over the whole frame.

#include <articulate/core/error.hpp>
#include <articulate/core/image.hpp>
#include <articulate/core/rect.hpp>
#include <articulate/detect/colour_head_finder.hpp>
#include <articulate/imgproc/colour.hpp>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

namespace articulate {

namespace detail {

/// The integral image of a pixel predicate over a width x height grid: box(x0, y0, x1, y1)
/// counts the pixels (x, y) with x0 <= x < x1, y0 <= y < y1 for which pred(x, y) holds
/// (0 <= x0 <= x1 <= width, 0 <= y0 <= y1 <= height; the caller's loops keep them there).
/// Counts are exact in int32 for grids under 2^31 pixels.
class predicate_integral {
 public:
  template <class Pred>
  predicate_integral(index_t width, index_t height, Pred&& pred)
      : stride_(width + 1), sum_(static_cast<std::size_t>((width + 1) * (height + 1)), 0) {
    for (index_t y = 0; y < height; ++y) {
      std::int32_t row = 0;
      for (index_t x = 0; x < width; ++x) {
        row += pred(x, y) ? 1 : 0;
        sum_[static_cast<std::size_t>((y + 1) * stride_ + x + 1)] =
            sum_[static_cast<std::size_t>(y * stride_ + x + 1)] + row;
      }
    }
  }

  [[nodiscard]] std::int32_t box(index_t x0, index_t y0, index_t x1, index_t y1) const {
    return at(x1, y1) - at(x0, y1) - at(x1, y0) + at(x0, y0);
  }

 private:
  [[nodiscard]] std::int32_t at(index_t x, index_t y) const {
    return sum_[static_cast<std::size_t>(y * stride_ + x)];
  }
  index_t stride_;
  std::vector<std::int32_t> sum_;
};

}  // namespace detail

template <class H>
concept colour_head_source =
    requires(H& h, image_view<const rgb8> frame, const std::optional<rect>& previous) {
      { h(frame, previous) } -> std::convertible_to<std::optional<rect>>;
    };

/// A caller-given head box (none until set).
struct given_head {
  std::optional<rect> box;
  std::optional<rect> operator()(image_view<const rgb8>, const std::optional<rect>&) const {
    return box;
  }
};

/// The fallback head finder (see the header comment).
struct skin_blob_head {
  /// Head box heights searched without a previous box: shares of the frame height,
  /// default 0.08-0.2 in 13 steps; range 0 < min_height <= max_height <= 1, scales in
  /// [1, 1000].
  double min_height = 0.08, max_height = 0.2;
  index_t scales = 13;
  /// Box width / height: default 0.7, range (0, 10].
  double aspect = 0.7;
  /// Least skin share of the lower 70% for a head: default 0.45, range [0, 1].
  double min_share = 0.45;
  /// Near a previous box: searched within this many box heights, default 0.4, range
  /// [0, 10].
  double near = 0.4;
  /// Without a previous box the head's top lies in this top share of the frame (a user
  /// facing the camera): default 0.5, range (0, 1].
  double top_share = 0.5;

  /// Throws invalid_argument naming the first field out of its documented range.
  void validate(std::string_view where = "articulate::skin_blob_head") const {
    require(std::isfinite(min_height) && min_height > 0 && min_height <= 1, where, "min_height",
            "must be in (0, 1]", min_height);
    require(std::isfinite(max_height) && max_height >= min_height && max_height <= 1, where,
            "max_height", "must be in [min_height, 1]", max_height);
    require(scales >= 1 && scales <= 1000, where, "scales", "must be in [1, 1000]", scales);
    require(std::isfinite(aspect) && aspect > 0 && aspect <= 10, where, "aspect",
            "must be in (0, 10]", aspect);
    require(std::isfinite(min_share) && min_share >= 0 && min_share <= 1, where, "min_share",
            "must be in [0, 1]", min_share);
    require(std::isfinite(near) && near >= 0 && near <= 10, where, "near", "must be in [0, 10]",
            near);
    require(std::isfinite(top_share) && top_share > 0 && top_share <= 1, where, "top_share",
            "must be in (0, 1]", top_share);
  }

  /// The fixed chromatic rule: reddish, not grey, not dark (a loose form of the usual
  /// RGB skin rules; the face-learned model replaces it for everything but the head).
  [[nodiscard]] static bool skin_rule(rgb8 c) noexcept {
    const int r = c.r, g = c.g, b = c.b;
    return r > 45 && r > g && g > b && (r - b) * 100 > 22 * r && (r - b) * 100 < 58 * r &&
           (r - g) * 100 > 8 * r && (r - g) * 100 < 45 * r;
  }

  /// The head box; throws invalid_argument (validate()) when a field is out of range.
  std::optional<rect> operator()(image_view<const rgb8> frame,
                                 const std::optional<rect>& previous) const {
    return best_box(frame, previous, 0.0, std::nullopt);
  }

  /// The search of operator(), each box scored
  ///   2 n - A - side_weight * (n_left + n_right)
  /// (n: the rule's skin pixels in the box's lower 70 %, of area A; n_left, n_right: those
  /// in the strips half a box wide, rounded down, on either side over the same rows, clipped
  /// to the frame), and only boxes inside `within` (frame pixels) when given. The boxes:
  /// without a previous box (or with an empty one) every height of the scales over the
  /// whole frame, their tops in its top_share; near a non-empty previous box its height, over
  /// the region `near` box heights (+ 2 px) about it; width max(3, round(aspect x height));
  /// positions every max(1, height / 16) px from the searched region's corner; the first
  /// best score kept, in the order heights, rows, columns. side_weight 0 and no `within`:
  /// operator()'s box. side_weight: finite, >= 0 (isolated_skin_head). Throws
  /// invalid_argument naming side_weight or the first field out of range (validate()).
  [[nodiscard]] std::optional<rect> best_box(image_view<const rgb8> frame,
                                             const std::optional<rect>& previous,
                                             double side_weight,
                                             const std::optional<rect>& within) const {
    validate();
    require(std::isfinite(side_weight) && side_weight >= 0, "articulate::skin_blob_head::best_box",
            "side_weight", "must be finite and >= 0", side_weight);
    if (frame.empty()) return std::nullopt;
    const index_t H = frame.height();
    rect area = frame.bounds();
    std::vector<index_t> heights;
    const bool near_previous = previous && !previous->empty();
    if (near_previous) {
      const auto m = static_cast<index_t>(near * static_cast<double>(previous->height)) + 2;
      area = intersect(
          rect{previous->x - m, previous->y - m, previous->width + 2 * m, previous->height + 2 * m},
          frame.bounds());
      heights.push_back(std::max<index_t>(4, previous->height));
    } else {
      for (index_t k = 0; k < scales; ++k) {
        const double t = scales == 1 ? 0.0 : double(k) / double(scales - 1);
        heights.push_back(std::max<index_t>(
            4, static_cast<index_t>(std::lround((min_height + t * (max_height - min_height)) *
                                                static_cast<double>(H)))));
      }
    }
    if (area.empty()) return std::nullopt;
    const auto width_of = [&](index_t bh) {
      return std::max<index_t>(3, static_cast<index_t>(std::lround(aspect * double(bh))));
    };
    // The searched region: boxes lie inside `within` when given (the grid stays area's), so
    // a search inside a small box counts skin and steps boxes there alone.
    const rect searched = within ? intersect(area, *within) : area;
    if (searched.empty()) return std::nullopt;
    // The counted region: the searched one widened by the side strips when they count.
    index_t pad = 0;
    if (side_weight > 0)
      for (const index_t bh : heights) pad = std::max(pad, width_of(bh) / 2);
    const rect counted =
        intersect(rect{searched.x - pad, searched.y, searched.width + 2 * pad, searched.height},
                  frame.bounds());
    const detail::predicate_integral skin(counted.width, counted.height, [&](index_t x, index_t y) {
      return skin_rule(frame.row(counted.y + y)[counted.x + x]);
    });
    // Skin in [x0, x1) x [y0, y1), frame coordinates, clipped to the counted region.
    const auto count = [&](index_t x0, index_t y0, index_t x1, index_t y1) -> double {
      x0 = std::clamp<index_t>(x0 - counted.x, 0, counted.width);
      x1 = std::clamp<index_t>(x1 - counted.x, 0, counted.width);
      y0 = std::clamp<index_t>(y0 - counted.y, 0, counted.height);
      y1 = std::clamp<index_t>(y1 - counted.y, 0, counted.height);
      return x1 > x0 && y1 > y0 ? static_cast<double>(skin.box(x0, y0, x1, y1)) : 0.0;
    };
    const index_t ah = area.height;
    std::optional<rect> best;
    double best_score = 0;
    for (const index_t bh : heights) {
      const index_t bw = width_of(bh);
      const index_t top_cut = bh * 3 / 10;  // the hair above the face
      const index_t side = bw / 2;
      const index_t step = std::max<index_t>(1, bh / 16);
      const index_t y_end =
          near_previous ? ah
                        : std::min<index_t>(ah, static_cast<index_t>(top_share * double(ah)) + bh);
      // The grid's first offsets inside the searched region, and its ends there.
      const auto first = [step](index_t skip) { return (skip + step - 1) / step * step; };
      const index_t y_begin = first(searched.y - area.y), x_begin = first(searched.x - area.x);
      const index_t y_stop = std::min(y_end, searched.bottom() - area.y);
      const index_t x_stop = searched.right() - area.x;
      for (index_t y = y_begin; y + bh <= y_stop; y += step)
        for (index_t x = x_begin; x + bw <= x_stop; x += step) {
          const rect b{area.x + x, area.y + y, bw, bh};
          const index_t y0 = b.y + top_cut, y1 = b.bottom();
          const double n = count(b.x, y0, b.right(), y1);
          const auto area_px = static_cast<double>(bw * (bh - top_cut));
          if (n / area_px < min_share) continue;
          const double beside = side_weight > 0 ? count(b.x - side, y0, b.x, y1) +
                                                      count(b.right(), y0, b.right() + side, y1)
                                                : 0.0;
          // skin rewarded, non-skin and skin beside the box penalised
          const double score = 2 * n - area_px - side_weight * beside;
          if (score > best_score) {
            best_score = score;
            best = b;
          }
        }
    }
    return best;
  }
};

/// The library's colour head finder (detect/colour_head_finder.hpp): the whole frame
/// without a previous box, else the region of three box heights about it (sec. 3.2.1's
/// search near the previous face), falling back to the whole frame when that finds none.
struct colour_head_finder_source {
  detect::colour_head_finder finder{};
  std::optional<rect> operator()(image_view<const rgb8> frame,
                                 const std::optional<rect>& previous) const {
    if (frame.empty()) return std::nullopt;
    if (previous && !previous->empty()) {
      const index_t m = previous->height;
      const rect area = intersect(
          rect{previous->x - m, previous->y - m, previous->width + 2 * m, previous->height + 2 * m},
          frame.bounds());
      if (!area.empty()) {
        const auto near = finder(frame.sub(area));
        if (!near.empty()) {
          rect b = near.front().box;
          b.x += area.x;
          b.y += area.y;
          return b;
        }
      }
    }
    const auto all = finder(frame);
    if (all.empty()) return std::nullopt;
    return all.front().box;
  }
};

static_assert(colour_head_source<given_head>);
static_assert(colour_head_source<skin_blob_head>);

/// skin_blob_head's search (the same box heights, aspect, fixed chromatic rule, least skin
/// share, search near the previous box at its height) in two steps:
///  1. the head: the box scoring  2 n - A - side_weight * (n_left + n_right),  with n the
///     rule's skin pixels in the box's lower 70 % (its area A) and n_left, n_right those in
///     the strips half a box wide on either side over the same rows (clipped to the frame).
///     A face stands out from what is beside it (the wall, the hair; the shirt lies lower);
///     a skin-coloured patch of the background wider than the box is skin beside a box
///     inside it, so it does not outscore the face by its size (the principle of
///     colour_head_finder's f_side). side_weight 2: a skin pixel beside the box costs what
///     one inside it earns, so a box inside a uniform skin patch 1.5 box widths wide or wider
///     (at least A / 2 skin beside it) scores at most 2A - A - A = 0 and is never taken;
///  2. the box: skin_blob_head's own score, 2 n - A, over the boxes inside step 1's box
///     grown by fit_margin of its size on every side. Step 1 penalises a box whose strips
///     touch the face's edge and so prefers one enclosing the whole face; step 2 fits the box
///     to the face as skin_blob_head does, so the arm model's scale (the box height) is the
///     one it has on an isolated head.
/// With side_weight 0 and any fit_margin the box is skin_blob_head's.
struct isolated_skin_head {
  skin_blob_head blob{};  ///< heights, aspect, min_share, near and top_share (its defaults)
  /// Weight of the skin beside the box: default 2, range [0, 10] (0: skin_blob_head's score).
  double side_weight = 2.0;
  /// Step 2's margin, a share of step 1's box size: default 0.1, range [0, 1].
  double fit_margin = 0.1;

  /// Throws invalid_argument naming the first field out of its documented range.
  void validate(std::string_view where = "articulate::isolated_skin_head") const {
    blob.validate(where);
    require(std::isfinite(side_weight) && side_weight >= 0 && side_weight <= 10, where,
            "side_weight", "must be in [0, 10]", side_weight);
    require(std::isfinite(fit_margin) && fit_margin >= 0 && fit_margin <= 1, where, "fit_margin",
            "must be in [0, 1]", fit_margin);
  }

  /// The head box; throws invalid_argument (validate()) when a field is out of range.
  std::optional<rect> operator()(image_view<const rgb8> frame,
                                 const std::optional<rect>& previous) const {
    validate();
    const std::optional<rect> head = blob.best_box(frame, previous, side_weight, std::nullopt);
    if (!head) return std::nullopt;
    const auto mx = static_cast<index_t>(std::lround(fit_margin * double(head->width)));
    const auto my = static_cast<index_t>(std::lround(fit_margin * double(head->height)));
    // Step 1's box is among step 2's (the same grid, inside the grown box, 2 n - A > 0).
    return blob.best_box(
        frame, previous, 0.0,
        rect{head->x - mx, head->y - my, head->width + 2 * mx, head->height + 2 * my});
  }
};

static_assert(colour_head_source<isolated_skin_head>);
static_assert(colour_head_source<colour_head_finder_source>);
static_assert(!colour_head_source<int>);

}  // namespace articulate
