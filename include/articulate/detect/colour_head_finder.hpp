#pragma once
// Finding heads in a colour photograph without a face detector (the anchor of the
// joint-tree search, thesis sec. 4.6 and Fig. 3.1's face-detection module). A frontal face
// detector misses heads that are small, turned, seen from behind or backlit, so heads are
// found from colour, and refined by a face where one is found:
//
//  1. Every pixel is classed skin (Cb/Cr box) or hair (dark, weakly saturated), see
//     imgproc/appearance_models.hpp; two integral images count them.
//  2. A head-shaped part cost is evaluated for boxes of every size from min_head to
//     max_head_fraction * min(width, height) (a factor scale_step apart), width x
//     1.25 width, on a grid of a quarter head width:
//       score = f_in - f_side + skin_bonus * f_skin_in
//     with f_in the head-coloured (skin or hair) fraction of the box's central 80 %, f_side
//     the head-coloured fraction of two side strips half a head wide at the head's height
//     (a head stands out from what is beside it; below it is the neck and body, so no
//     strip there), and f_skin_in the skin fraction (a face is stronger evidence than hair).
//  3. Boxes scoring >= min_score are kept greedily, best first, dropping any overlapping a
//     kept one by more than max_overlap of the smaller box (non-maximum suppression);
//     at most max_heads.
//  4. refine_with_faces: a face box replaces the head it overlaps (the head box is the
//     face widened by 1.15 and raised to include the hair) and scores face_score; a face
//     overlapping no head is added.
// An image with no skin- or hair-coloured blob gives no head: a person-free image has no
// anchor and the estimator returns nothing.

#include <articulate/core/error.hpp>
#include <articulate/core/image.hpp>
#include <articulate/core/rect.hpp>
#include <articulate/imgproc/appearance_models.hpp>
#include <articulate/imgproc/colour.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string_view>
#include <utility>
#include <vector>

namespace articulate::detect {

/// One head hypothesis: its box (pixels; width = head width), score and origin.
struct head_hypothesis {
  rect box{};
  double score = 0.0;      ///< the head-shaped cost of step 2 (face_score for a face)
  bool from_face = false;  ///< true when a face detection placed it
};

struct colour_head_options {
  index_t min_head = 10;            ///< smallest head width, pixels: default 10, range >= 4
  double max_head_fraction = 0.45;  ///< largest head width / min(w, h): default 0.45, (0, 1]
  double scale_step = 1.2;          ///< ratio of successive head widths: default 1.2, (1, 4]
  double skin_bonus = 0.3;          ///< weight of f_skin_in: default 0.3, range [0, 10]
  double min_score = 0.6;           ///< acceptance threshold: default 0.6, range [-2, 2]
  double max_overlap = 0.3;         ///< NMS: overlap / smaller area, default 0.3, range [0, 1]
  index_t max_heads = 4;            ///< most heads returned: default 4, range [1, 1000]
  double face_score = 3.0;  ///< score of a head placed by a face: default 3, range [-2, 100]
  int hair_value = 90;      ///< hair class brightness bound, 8-bit: default 90, [0, 255]
  /// Fewest head-coloured (skin or hair) pixels in a head box, a fraction: default 0.4,
  /// range [0, 1]. No box passes in an image without skin or hair colours.
  double min_head_colour = 0.4;
  /// Weight of the torso box's not-background share: default 1, range [0, 10].
  double torso_weight = 1.0;
  /// A colour is "not background" when its share of the border's pixels is below this
  /// times the uniform share 1/512 (8 x 8 x 8 RGB bins): default 0.5, range (0, 100].
  double unlikely_colour = 0.5;
  /// Score added per doubling of the head width above min_head: default 0.2, range
  /// [0, 2]. Small boxes inside any dark or skin-coloured patch score as well as a head on
  /// the colour terms alone; a head is the largest such blob with a body below it.
  double size_weight = 0.2;

  void validate() const {
    constexpr std::string_view where = "articulate::detect::colour_head_options";
    require(min_head >= 4, where, "min_head", "must be >= 4", min_head);
    require(std::isfinite(max_head_fraction) && max_head_fraction > 0 && max_head_fraction <= 1,
            where, "max_head_fraction", "must be in (0, 1]", max_head_fraction);
    require(std::isfinite(scale_step) && scale_step > 1 && scale_step <= 4, where, "scale_step",
            "must be in (1, 4]", scale_step);
    require(std::isfinite(skin_bonus) && skin_bonus >= 0 && skin_bonus <= 10, where, "skin_bonus",
            "must be in [0, 10]", skin_bonus);
    require(std::isfinite(min_score) && min_score >= -2 && min_score <= 2, where, "min_score",
            "must be in [-2, 2]", min_score);
    require(std::isfinite(max_overlap) && max_overlap >= 0 && max_overlap <= 1, where,
            "max_overlap", "must be in [0, 1]", max_overlap);
    require(max_heads >= 1 && max_heads <= 1000, where, "max_heads", "must be in [1, 1000]",
            max_heads);
    require(std::isfinite(face_score) && face_score >= -2 && face_score <= 100, where, "face_score",
            "must be in [-2, 100]", face_score);
    require(std::isfinite(min_head_colour) && min_head_colour >= 0 && min_head_colour <= 1, where,
            "min_head_colour", "must be in [0, 1]", min_head_colour);
    require(std::isfinite(torso_weight) && torso_weight >= 0 && torso_weight <= 10, where,
            "torso_weight", "must be in [0, 10]", torso_weight);
    require(std::isfinite(unlikely_colour) && unlikely_colour > 0 && unlikely_colour <= 100, where,
            "unlikely_colour", "must be in (0, 100]", unlikely_colour);
    require(std::isfinite(size_weight) && size_weight >= 0 && size_weight <= 2, where,
            "size_weight", "must be in [0, 2]", size_weight);
    require(hair_value >= 0 && hair_value <= 255, where, "hair_value", "must be in [0, 255]",
            hair_value);
  }
};

/// Overlap of two boxes as a fraction of the smaller one's area (0 when either is empty).
[[nodiscard]] inline double overlap_of_smaller(const rect& a, const rect& b) noexcept {
  const index_t x0 = std::max(a.x, b.x), y0 = std::max(a.y, b.y);
  const index_t x1 = std::min(a.right(), b.right()), y1 = std::min(a.bottom(), b.bottom());
  if (x1 <= x0 || y1 <= y0 || a.empty() || b.empty()) return 0.0;
  const double inter = static_cast<double>(x1 - x0) * static_cast<double>(y1 - y0);
  return inter / static_cast<double>(std::min(a.area(), b.area()));
}

/// Greedy non-maximum suppression of head hypotheses: sorted best first (ties keep their
/// order), each kept unless it overlaps a kept one by more than `max_overlap` of the smaller
/// box (overlap_of_smaller), at most `max_heads` kept.
[[nodiscard]] inline std::vector<head_hypothesis> suppress_overlapping_heads(
    std::vector<head_hypothesis> heads, double max_overlap, index_t max_heads) {
  std::stable_sort(
      heads.begin(), heads.end(),
      [](const head_hypothesis& a, const head_hypothesis& b) { return a.score > b.score; });
  std::vector<head_hypothesis> kept;
  for (const auto& c : heads) {
    if (static_cast<index_t>(kept.size()) >= max_heads) break;
    bool free = true;
    for (const auto& k : kept)
      if (overlap_of_smaller(c.box, k.box) > max_overlap) {
        free = false;
        break;
      }
    if (free) kept.push_back(c);
  }
  return kept;
}

/// The colour head finder of steps 1-3 (a head-source policy of the image pose estimator).
class colour_head_finder {
 public:
  explicit colour_head_finder(colour_head_options o = {}) : o_(o) { o_.validate(); }
  [[nodiscard]] const colour_head_options& options() const noexcept { return o_; }

  /// Heads in `img`, best first (empty when nothing head-like is found, or when the image
  /// is smaller than min_head). Throws naming `img` when it is empty.
  [[nodiscard]] std::vector<head_hypothesis> operator()(image_view<const rgb8> img) const {
    require_non_empty(img, "articulate::detect::colour_head_finder", "img");
    const index_t w = img.width(), h = img.height();
    const auto W = static_cast<std::size_t>(w + 1);
    // Integral images of head-coloured (skin or hair) and skin pixels.
    // The border's colours (top, left and right bands): a colour rarer there than
    // unlikely_colour times the uniform share is "not background".
    const rgb_binning bins{8};
    std::vector<double> border(static_cast<std::size_t>(bins.bin_count()), 0.0);
    const index_t band = std::max<index_t>(1, std::min(w, h) / 12);
    double border_total = 0;
    for (index_t y = 0; y < h; ++y)
      for (index_t x = 0; x < w; ++x)
        if (y < band || x < band || x >= w - band) {
          border[static_cast<std::size_t>(bins.bin(img(x, y)))] += 1.0;
          border_total += 1.0;
        }
    const double rare = o_.unlikely_colour * border_total / static_cast<double>(bins.bin_count());
    std::vector<std::int32_t> any(W * static_cast<std::size_t>(h + 1), 0), skin(any.size(), 0),
        fg(any.size(), 0);
    for (index_t y = 0; y < h; ++y) {
      std::int32_t ra = 0, rs = 0, rf = 0;
      for (index_t x = 0; x < w; ++x) {
        const rgb8 c = img(x, y);
        const bool s = skin_colour_prior(c);
        const bool a = s || hair_colour_prior(c, o_.hair_value);
        ra += a ? 1 : 0;
        rs += s ? 1 : 0;
        rf += border[static_cast<std::size_t>(bins.bin(c))] < rare ? 1 : 0;
        const std::size_t i = static_cast<std::size_t>(y + 1) * W + static_cast<std::size_t>(x + 1);
        any[i] = any[i - W] + ra;
        skin[i] = skin[i - W] + rs;
        fg[i] = fg[i - W] + rf;
      }
    }
    const auto box_sum = [&](const std::vector<std::int32_t>& t, index_t x0, index_t y0, index_t x1,
                             index_t y1) -> double {  // clipped, [x0, x1) x [y0, y1)
      x0 = std::clamp<index_t>(x0, 0, w);
      x1 = std::clamp<index_t>(x1, 0, w);
      y0 = std::clamp<index_t>(y0, 0, h);
      y1 = std::clamp<index_t>(y1, 0, h);
      if (x1 <= x0 || y1 <= y0) return 0.0;
      const auto at = [&](index_t x, index_t y) {
        return t[static_cast<std::size_t>(y) * W + static_cast<std::size_t>(x)];
      };
      return static_cast<double>(at(x1, y1) - at(x0, y1) - at(x1, y0) + at(x0, y0));
    };
    const auto area = [&](index_t x0, index_t y0, index_t x1, index_t y1) -> double {
      x0 = std::clamp<index_t>(x0, 0, w);
      x1 = std::clamp<index_t>(x1, 0, w);
      y0 = std::clamp<index_t>(y0, 0, h);
      y1 = std::clamp<index_t>(y1, 0, h);
      return x1 > x0 && y1 > y0 ? static_cast<double>((x1 - x0) * (y1 - y0)) : 0.0;
    };
    std::vector<head_hypothesis> all;
    const double largest = o_.max_head_fraction * static_cast<double>(std::min(w, h));
    for (double hw = static_cast<double>(o_.min_head); hw <= largest; hw *= o_.scale_step) {
      const auto bw = static_cast<index_t>(std::lround(hw));
      const auto bh = static_cast<index_t>(std::lround(1.25 * hw));
      const index_t step = std::max<index_t>(1, bw / 4);
      const double size_term = o_.size_weight * std::log2(hw / static_cast<double>(o_.min_head));
      const index_t mx = bw / 10, my = bh / 10, side = std::max<index_t>(1, bw / 2);
      for (index_t y = 0; y + bh <= h; y += step)
        for (index_t x = -bw / 4; x + (3 * bw) / 4 <= w; x += step) {
          const index_t ix0 = x + mx, iy0 = y + my, ix1 = x + bw - mx, iy1 = y + bh - my;
          const double ain = area(ix0, iy0, ix1, iy1);
          if (ain < 0.6 * static_cast<double>((bw - 2 * mx) * (bh - 2 * my))) continue;
          const double f_in = box_sum(any, ix0, iy0, ix1, iy1) / ain;
          if (f_in < o_.min_head_colour) continue;
          const double f_skin = box_sum(skin, ix0, iy0, ix1, iy1) / ain;
          const double as = area(x - side, y, x, y + bh) + area(x + bw, y, x + bw + side, y + bh);
          const double f_side = as > 0 ? (box_sum(any, x - side, y, x, y + bh) +
                                          box_sum(any, x + bw, y, x + bw + side, y + bh)) /
                                             as
                                       : 0.0;
          const double g_in = box_sum(fg, ix0, iy0, ix1, iy1) / ain;
          const double g_side = as > 0 ? (box_sum(fg, x - side, y, x, y + bh) +
                                          box_sum(fg, x + bw, y, x + bw + side, y + bh)) /
                                             as
                                       : 0.5;
          // The torso box below the head: 2.2 head widths wide, 2 head heights tall.
          const index_t tx0 = x + bw / 2 - (11 * bw) / 10, tx1 = x + bw / 2 + (11 * bw) / 10;
          const index_t ty0 = y + bh + bh / 5, ty1 = y + bh + (11 * bh) / 5;
          const double at = area(tx0, ty0, tx1, ty1);
          const double full = static_cast<double>((tx1 - tx0) * (ty1 - ty0));
          if (at < 0.5 * full) continue;  // a head needs a body below it in the image
          const double g_torso = box_sum(fg, tx0, ty0, tx1, ty1) / full;
          const double score = 0.5 * (f_in - f_side) + 0.5 * (g_in - g_side) +
                               o_.torso_weight * g_torso + o_.skin_bonus * f_skin + size_term;
          if (score >= o_.min_score) all.push_back({rect{x, y, bw, bh}, score, false});
        }
    }
    return suppress_overlapping_heads(std::move(all), o_.max_overlap, o_.max_heads);
  }

  /// Step 4: faces (boxes in pixels, e.g. from a Haar cascade) refine or add heads; the
  /// result is sorted best first and holds at most max_heads.
  [[nodiscard]] std::vector<head_hypothesis> refine_with_faces(
      std::vector<head_hypothesis> heads, const std::vector<rect>& faces) const {
    for (const rect& f : faces) {
      if (f.empty()) continue;
      const index_t hw = (115 * f.width) / 100;
      const rect box{f.x + f.width / 2 - hw / 2, f.y - (35 * f.height) / 100, hw, (5 * hw) / 4};
      bool matched = false;
      for (auto& hh : heads)
        if (!hh.from_face && overlap_of_smaller(hh.box, box) > 0.3) {
          hh = {box, o_.face_score, true};
          matched = true;
          break;
        }
      if (!matched) heads.push_back({box, o_.face_score, true});
    }
    return suppress_overlapping_heads(std::move(heads), o_.max_overlap, o_.max_heads);
  }

 private:
  colour_head_options o_;
};

}  // namespace articulate::detect
