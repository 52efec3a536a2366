#pragma once
// Heads from their contrast with the local background, joined with the colour head
// finder's (detect/colour_head_finder.hpp): the anchor of the joint-tree search (thesis
// sec. 4.6, Fig. 3.1's head module) for heads whose colours the skin and hair classes miss
// (dark or strongly lit skin, light hair) or whose colours the clutter shares.
//
//  1. (On the image reduced by an integer factor so that its smaller side is about
//     work_side.) A head-and-shoulders silhouette score for boxes of every size from min_head to
//     max_head_fraction * min(width, height) (a factor scale_step apart), width x 1.25
//     width, inside the image, on a grid of a quarter head width:
//       score = min(2, C(head, around)) + 0.5 min(2, C(shoulders, around))
//     with C(p, q) = |mean colour of p - mean colour of q| / (sd(p) + sd(q) + 10) (RGB,
//     8-bit; sd the root of the summed channel variances), head the box's central 80 %,
//     around the background a head has beside and above it (strips half a head wide
//     beside the box and a strip a third of the head's height over it, as wide as all
//     three), shoulders a band 2.2 head widths wide from 0.15 to 0.65 head heights below
//     the box. A head is a uniform blob that differs from a uniform surround, and so does
//     the body below it; inside a larger blob (a torso, a poster) the surround matches.
//  2. Boxes whose head contrast min(2, C(head, around)) >= min_contrast and whose score is
//     >= min_score are kept greedily, best first, dropping any overlapping a kept one by
//     more than max_overlap of the smaller box.
//  3. The colour finder's heads and these are interleaved (the colour finder's best, then
//     the best silhouette head, and so on), a head overlapping one already taken by more
//     than cross_overlap of the smaller box being skipped, up to max_heads and at most
//     silhouette_heads silhouette heads. A silhouette head's score is silhouette_weight
//     times its score of step 1 (the estimator's person confidence adds the head score).
//  4. refine_with_faces: the colour finder's (a face replaces the head it overlaps), then
//     re-sorted by score and re-thinned with the colour finder's max_overlap (default 0.3),
//     at most max_heads: the list the estimator searches (it applies this step with no
//     faces too). So that list is not step 3's order, and it drops a head overlapping a
//     better one by more than that max_overlap even when step 3 admitted it under a larger
//     cross_overlap.
// With silhouette_heads = 0 (and cross_overlap >= the colour finder's max_overlap) the
// result is the colour finder's first max_heads heads.

#include <articulate/core/error.hpp>
#include <articulate/core/image.hpp>
#include <articulate/core/rect.hpp>
#include <articulate/detect/colour_head_finder.hpp>
#include <articulate/imgproc/colour.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string_view>
#include <vector>

namespace articulate::detect {

struct silhouette_head_options {
  /// The colour finder's options (its max_heads bounds the colour heads taken).
  colour_head_options colour = [] {
    colour_head_options c;
    c.max_heads = 8;
    return c;
  }();
  /// Most heads returned (colour and silhouette together): default 8, range [1, 1000].
  index_t max_heads = 8;
  /// Most silhouette heads taken: default 3, range [0, 1000] (0: the colour finder's heads).
  index_t silhouette_heads = 3;
  /// Steps 1-2 run on the image reduced by the integer factor k = max(1, min(w, h) /
  /// work_side) (k x k block means), the boxes mapped back: default 240, range [16, 1e6].
  /// At 640x480, k = 2: a fourth of the boxes, and heads from 2 min_head pixels.
  index_t work_side = 240;
  index_t min_head = 10;            ///< smallest head width, working pixels: default 10, range >= 4
  double max_head_fraction = 0.45;  ///< largest head width / min(w, h): default 0.45, (0, 1]
  double scale_step = 1.2;          ///< ratio of successive head widths: default 1.2, (1, 4]
  /// Smallest head contrast of step 2: default 0.5, range [0, 2].
  double min_contrast = 0.5;
  double min_score = 1.0;    ///< step 2's acceptance threshold: default 1, range [0, 3]
  double max_overlap = 0.3;  ///< NMS of step 2: overlap / smaller area, default 0.3, [0, 1]
  /// Step 3: a head overlapping one already taken by more than this share of the smaller
  /// box is skipped. Default 0.6, range [0, 1] (in operator()'s list a colour box inside
  /// the true head does not hide the silhouette box around it). refine_with_faces, which
  /// the image pose estimator always applies, re-sorts by score and re-applies the colour
  /// finder's max_overlap (0.3), so the list the estimator searches drops heads overlapping
  /// a better one by more than that.
  double cross_overlap = 0.6;
  /// Factor from step 1's score to a head hypothesis' score: default 0.6, range [0, 10].
  double silhouette_weight = 0.6;
  void validate() const {
    constexpr std::string_view where = "articulate::detect::silhouette_head_options";
    colour.validate();
    require(max_heads >= 1 && max_heads <= 1000, where, "max_heads", "must be in [1, 1000]",
            max_heads);
    require(silhouette_heads >= 0 && silhouette_heads <= 1000, where, "silhouette_heads",
            "must be in [0, 1000]", silhouette_heads);
    require(work_side >= 16 && work_side <= 1000000, where, "work_side", "must be in [16, 1000000]",
            work_side);
    require(min_head >= 4, where, "min_head", "must be >= 4", min_head);
    require(std::isfinite(max_head_fraction) && max_head_fraction > 0 && max_head_fraction <= 1,
            where, "max_head_fraction", "must be in (0, 1]", max_head_fraction);
    require(std::isfinite(scale_step) && scale_step > 1 && scale_step <= 4, where, "scale_step",
            "must be in (1, 4]", scale_step);
    require(std::isfinite(min_contrast) && min_contrast >= 0 && min_contrast <= 2, where,
            "min_contrast", "must be in [0, 2]", min_contrast);
    require(std::isfinite(min_score) && min_score >= 0 && min_score <= 3, where, "min_score",
            "must be in [0, 3]", min_score);
    require(std::isfinite(max_overlap) && max_overlap >= 0 && max_overlap <= 1, where,
            "max_overlap", "must be in [0, 1]", max_overlap);
    require(std::isfinite(cross_overlap) && cross_overlap >= 0 && cross_overlap <= 1, where,
            "cross_overlap", "must be in [0, 1]", cross_overlap);
    require(std::isfinite(silhouette_weight) && silhouette_weight >= 0 && silhouette_weight <= 10,
            where, "silhouette_weight", "must be in [0, 10]", silhouette_weight);
  }
};

/// Step 1's terms at one box: the score and the head contrast min(2, C(head, around)).
struct silhouette_score {
  double score = 0.0;
  double head_contrast = 0.0;
};

/// Integral images of a colour image's channels and of their squared sum, for the mean
/// colour and the colour variance of any box in constant time.
class colour_moments {
 public:
  explicit colour_moments(image_view<const rgb8> img)
      : w_(img.width()), h_(img.height()), W_(static_cast<std::size_t>(img.width() + 1)) {
    require_non_empty(img, "articulate::detect::colour_moments", "img");
    sum_.assign(W_ * static_cast<std::size_t>(h_ + 1), {0, 0, 0, 0});
    for (index_t y = 0; y < h_; ++y) {
      std::array<std::int64_t, 4> row{0, 0, 0, 0};
      for (index_t x = 0; x < w_; ++x) {
        const rgb8 c = img(x, y);
        row[0] += c.r;
        row[1] += c.g;
        row[2] += c.b;
        row[3] += static_cast<std::int64_t>(c.r) * c.r + static_cast<std::int64_t>(c.g) * c.g +
                  static_cast<std::int64_t>(c.b) * c.b;
        const std::size_t i =
            static_cast<std::size_t>(y + 1) * W_ + static_cast<std::size_t>(x + 1);
        for (std::size_t k = 0; k < 4; ++k) sum_[i][k] = sum_[i - W_][k] + row[k];
      }
    }
  }
  [[nodiscard]] index_t width() const noexcept { return w_; }
  [[nodiscard]] index_t height() const noexcept { return h_; }

  /// Pixel count and channel sums of [x0, x1) x [y0, y1) clipped to the image.
  struct moments {
    double n = 0, r = 0, g = 0, b = 0, sq = 0;
    moments& operator+=(const moments& o) noexcept {
      n += o.n;
      r += o.r;
      g += o.g;
      b += o.b;
      sq += o.sq;
      return *this;
    }
  };
  [[nodiscard]] moments box(index_t x0, index_t y0, index_t x1, index_t y1) const noexcept {
    x0 = std::clamp<index_t>(x0, 0, w_);
    x1 = std::clamp<index_t>(x1, 0, w_);
    y0 = std::clamp<index_t>(y0, 0, h_);
    y1 = std::clamp<index_t>(y1, 0, h_);
    if (x1 <= x0 || y1 <= y0) return {};
    const auto at = [&](index_t x, index_t y, std::size_t k) {
      return sum_[static_cast<std::size_t>(y) * W_ + static_cast<std::size_t>(x)][k];
    };
    const auto s = [&](std::size_t k) {
      return static_cast<double>(at(x1, y1, k) - at(x0, y1, k) - at(x1, y0, k) + at(x0, y0, k));
    };
    return {static_cast<double>((x1 - x0) * (y1 - y0)), s(0), s(1), s(2), s(3)};
  }

 private:
  index_t w_, h_;
  std::size_t W_;
  std::vector<std::array<std::int64_t, 4>> sum_;
};

/// The head-and-shoulders silhouette finder joined with the colour finder (a head-source
/// policy of the image pose estimator).
class silhouette_head_finder {
 public:
  explicit silhouette_head_finder(silhouette_head_options o = {}) : o_(o), colour_(o.colour) {
    o_.validate();
  }
  [[nodiscard]] const silhouette_head_options& options() const noexcept { return o_; }

  /// Step 1 at the head box `b` (pixels; regions are clipped to the image, an empty one
  /// has contrast 0).
  [[nodiscard]] static silhouette_score score_box(const colour_moments& m, const rect& b) {
    using mom = colour_moments::moments;
    // Contrast of two regions: distance of their mean colours over the sum of their
    // colour standard deviations plus 10 grey levels (0 when either is empty).
    const auto contrast = [](const mom& p, const mom& q) {
      if (p.n < 1 || q.n < 1) return 0.0;
      const double pr = p.r / p.n, pg = p.g / p.n, pb = p.b / p.n;
      const double qr = q.r / q.n, qg = q.g / q.n, qb = q.b / q.n;
      const double vp = std::max(0.0, p.sq / p.n - (pr * pr + pg * pg + pb * pb));
      const double vq = std::max(0.0, q.sq / q.n - (qr * qr + qg * qg + qb * qb));
      const double d =
          std::sqrt((pr - qr) * (pr - qr) + (pg - qg) * (pg - qg) + (pb - qb) * (pb - qb));
      return d / (std::sqrt(vp) + std::sqrt(vq) + 10.0);
    };
    const index_t bw = b.width, bh = b.height, x = b.x, y = b.y;
    const index_t mx = bw / 10, my = bh / 10, side = std::max<index_t>(1, bw / 2);
    const index_t cx = x + bw / 2;
    const mom head = m.box(x + mx, y + my, x + bw - mx, y + bh - my);
    mom around = m.box(x - side, y, x, y + bh);
    around += m.box(x + bw, y, x + bw + side, y + bh);
    around += m.box(x - side, y - bh / 3, x + bw + side, y);
    const mom shoulders = m.box(cx - (11 * bw) / 10, y + bh + (3 * bh) / 20, cx + (11 * bw) / 10,
                                y + bh + (13 * bh) / 20);
    silhouette_score s;
    s.head_contrast = std::min(2.0, contrast(head, around));
    s.score = s.head_contrast + 0.5 * std::min(2.0, contrast(shoulders, around));
    return s;
  }

  /// Steps 1-2: the silhouette heads alone, best first, at most max_heads (empty when the
  /// image is smaller than min_head). Throws naming `img` when it is empty.
  [[nodiscard]] std::vector<head_hypothesis> silhouette_heads(image_view<const rgb8> img) const {
    require_non_empty(img, "articulate::detect::silhouette_head_finder", "img");
    const index_t k = std::max<index_t>(1, std::min(img.width(), img.height()) / o_.work_side);
    const index_t w = img.width() / k, h = img.height() / k;
    image<rgb8> reduced;
    if (k > 1) {  // k x k block means
      reduced.resize(h, w);
      const auto n = static_cast<std::uint32_t>(k * k);
      for (index_t y = 0; y < h; ++y)
        for (index_t x = 0; x < w; ++x) {
          std::uint32_t r = 0, g = 0, b = 0;
          for (index_t v = y * k; v < (y + 1) * k; ++v)
            for (index_t u = x * k; u < (x + 1) * k; ++u) {
              const rgb8 c = img(u, v);
              r += c.r;
              g += c.g;
              b += c.b;
            }
          reduced(y, x) = rgb8{static_cast<std::uint8_t>((r + n / 2) / n),
                               static_cast<std::uint8_t>((g + n / 2) / n),
                               static_cast<std::uint8_t>((b + n / 2) / n)};
        }
    }
    const colour_moments m(k > 1 ? image_view<const rgb8>(reduced) : img);
    std::vector<head_hypothesis> all;
    const double largest = o_.max_head_fraction * static_cast<double>(std::min(w, h));
    for (double hw = static_cast<double>(o_.min_head); hw <= largest; hw *= o_.scale_step) {
      const auto bw = static_cast<index_t>(std::lround(hw));
      const auto bh = static_cast<index_t>(std::lround(1.25 * hw));
      const index_t step = std::max<index_t>(1, bw / 4);
      for (index_t y = 0; y + bh <= h; y += step)
        for (index_t x = 0; x + bw <= w; x += step) {
          const rect b{x, y, bw, bh};
          const silhouette_score s = score_box(m, b);
          if (s.head_contrast >= o_.min_contrast && s.score >= o_.min_score)
            all.push_back({b, s.score, false});
        }
    }
    std::vector<head_hypothesis> kept =
        suppress_overlapping_heads(std::move(all), o_.max_overlap, o_.max_heads);
    for (auto& c : kept) c.box = rect{c.box.x * k, c.box.y * k, c.box.width * k, c.box.height * k};
    return kept;
  }

  /// Steps 1-3: colour and silhouette heads interleaved, at most max_heads.
  [[nodiscard]] std::vector<head_hypothesis> operator()(image_view<const rgb8> img) const {
    require_non_empty(img, "articulate::detect::silhouette_head_finder", "img");
    const std::vector<head_hypothesis> colour = colour_(img);
    std::vector<head_hypothesis> shape;
    if (o_.silhouette_heads > 0) shape = silhouette_heads(img);
    for (auto& s : shape) s.score *= o_.silhouette_weight;
    std::vector<head_hypothesis> out;
    const auto take = [&](const head_hypothesis& c) {
      for (const auto& k : out)
        if (overlap_of_smaller(c.box, k.box) > o_.cross_overlap) return false;
      out.push_back(c);
      return true;
    };
    std::size_t ci = 0, si = 0;
    index_t taken_shapes = 0;
    const auto next_shape = [&] {
      while (static_cast<index_t>(out.size()) < o_.max_heads && si < shape.size() &&
             taken_shapes < o_.silhouette_heads)
        if (take(shape[si++])) {
          ++taken_shapes;
          break;
        }
    };
    const auto next_colour = [&] {
      while (static_cast<index_t>(out.size()) < o_.max_heads && ci < colour.size())
        if (take(colour[ci++])) break;
    };
    while (static_cast<index_t>(out.size()) < o_.max_heads &&
           (ci < colour.size() || (si < shape.size() && taken_shapes < o_.silhouette_heads))) {
      next_colour();
      next_shape();
    }
    return out;
  }

  /// Step 4: faces refine or add heads as in colour_head_finder::refine_with_faces (a face
  /// replaces the head it overlaps by more than 0.3 of the smaller box, else is added);
  /// the result is sorted best first, overlaps above the colour finder's max_overlap
  /// dropped, at most max_heads.
  [[nodiscard]] std::vector<head_hypothesis> refine_with_faces(
      std::vector<head_hypothesis> heads, const std::vector<rect>& faces) const {
    colour_head_options c = o_.colour;
    c.max_heads = std::max(o_.max_heads, c.max_heads);
    std::vector<head_hypothesis> out =
        colour_head_finder(c).refine_with_faces(std::move(heads), faces);
    if (static_cast<index_t>(out.size()) > o_.max_heads)
      out.resize(static_cast<std::size_t>(o_.max_heads));
    return out;
  }

 private:
  silhouette_head_options o_;
  colour_head_finder colour_;
};

}  // namespace articulate::detect
