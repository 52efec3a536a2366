#pragma once
// Per-image appearance models for finding a person in one colour photograph (thesis
// sec. 3.2.1 and sec. 4.6-4.8): colour histograms learned from the image itself, once a
// head has been located (by a face or by colour, see detect/colour_head_finder.hpp).
//
//  - skin: a hue-saturation histogram (hs_histogram_model, the sec. 3.2.1 model) of the
//    skin-coloured pixels of the head region ("initialised from the colour information in
//    the image region of the detected face"); when the head shows too little skin (a head
//    seen from behind) it is learned from every skin-coloured pixel of the image instead;
//  - head: an RGB histogram of the head region's inner ellipse (skin and hair);
//  - clothing: an RGB histogram of the torso region below the head (sec. 4.8's foreground
//    model P_fg, learned "from the sequence itself");
//  - background: RGB and HS histograms of a band along the image's top, left and right
//    borders (a photograph has no background image; the bottom border is usually the
//    person's own body in a portrait or a crop, so it is left out).
// Each model becomes a per-pixel cost image, the -log P_ij(cp) of eq. 4.8 expressed as a
// log likelihood ratio against the background, -log(P_model(c) / P_bkg(c)), clamped to
// [-ratio_clamp, ratio_clamp]: negative where a colour is likelier on the part than in the
// background, so a long limb is not penalised merely for covering more pixels (and a short
// one not favoured). Bins are smoothed with `smoothing` pseudo-counts per bin so a colour
// seen a few times in a small region does not get an infinite ratio.
//
// The generic colour priors used before any model exists are the Cb/Cr box of Chai and
// Ngan (skin: 77 <= Cb <= 127, 133 <= Cr <= 173, luma >= 40) and a dark, weakly saturated
// class for hair (value <= hair_value, saturation <= 0.65). Both are crude, documented
// choices: they only seed the per-image models and the head finder.

#include <articulate/core/error.hpp>
#include <articulate/core/image.hpp>
#include <articulate/core/rect.hpp>
#include <articulate/imgproc/colour.hpp>
#include <articulate/imgproc/colour_histogram.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string_view>
#include <vector>

namespace articulate {

/// The Cb/Cr skin box (Chai and Ngan 1999) with a luma floor of 40 (8-bit units).
[[nodiscard]] inline bool skin_colour_prior(rgb8 c) noexcept {
  const double r = c.r, g = c.g, b = c.b;
  const double y = 0.299 * r + 0.587 * g + 0.114 * b;
  const double cb = 128.0 - 0.168736 * r - 0.331264 * g + 0.5 * b;
  const double cr = 128.0 + 0.5 * r - 0.418688 * g - 0.081312 * b;
  return y >= 40.0 && cb >= 77.0 && cb <= 127.0 && cr >= 133.0 && cr <= 173.0;
}

/// Dark and weakly saturated: max(r, g, b) <= hair_value (8-bit, default 90) and HSV
/// saturation <= 0.65 (black, brown and dark grey hair; blond hair is not covered).
[[nodiscard]] inline bool hair_colour_prior(rgb8 c, int hair_value = 90) noexcept {
  const int mx = std::max({int(c.r), int(c.g), int(c.b)});
  const int mn = std::min({int(c.r), int(c.g), int(c.b)});
  if (mx > hair_value) return false;
  return mx == 0 || static_cast<double>(mx - mn) / static_cast<double>(mx) <= 0.65;
}

/// Parameters of the per-image appearance models.
struct appearance_model_options {
  index_t rgb_bins = 8;          ///< bins per RGB channel: default 8 (512 bins), range [2, 64]
  index_t hue_bins = 16;         ///< skin model hue bins, default 16, range [1, 256]
  index_t saturation_bins = 16;  ///< skin model saturation bins, default 16, range [1, 256]
  /// Pseudo-count added to every bin before normalising: default 0.5, range (0, 1e6].
  double smoothing = 0.5;
  /// |cost| bound of a log likelihood ratio: default 3 (a factor of e^3 = 20), range (0, 20].
  double ratio_clamp = 3.0;
  /// Border band width as a fraction of min(width, height): default 0.08, range (0, 0.5].
  double border_fraction = 0.08;
  /// Fewest skin pixels in the head region for a face-learned skin model: default 20,
  /// range >= 1 (fewer: learned from the whole image's skin-coloured pixels).
  index_t min_skin_pixels = 20;

  void validate() const {
    constexpr std::string_view where = "articulate::appearance_model_options";
    require(rgb_bins >= 2 && rgb_bins <= 64, where, "rgb_bins", "must be in [2, 64]", rgb_bins);
    require(hue_bins >= 1 && hue_bins <= 256, where, "hue_bins", "must be in [1, 256]", hue_bins);
    require(saturation_bins >= 1 && saturation_bins <= 256, where, "saturation_bins",
            "must be in [1, 256]", saturation_bins);
    require(std::isfinite(smoothing) && smoothing > 0 && smoothing <= 1e6, where, "smoothing",
            "must be in (0, 1e6]", smoothing);
    require(std::isfinite(ratio_clamp) && ratio_clamp > 0 && ratio_clamp <= 20, where,
            "ratio_clamp", "must be in (0, 20]", ratio_clamp);
    require(std::isfinite(border_fraction) && border_fraction > 0 && border_fraction <= 0.5, where,
            "border_fraction", "must be in (0, 0.5]", border_fraction);
    require(min_skin_pixels >= 1, where, "min_skin_pixels", "must be >= 1", min_skin_pixels);
  }
};

/// The per-pixel cost images (all of the input's size) and what they were learned from.
struct appearance_models {
  image<float> skin;      ///< -log(P_skin / P_bkg), HS histograms
  image<float> head;      ///< -log(P_head / P_bkg), RGB histograms
  image<float> clothing;  ///< -log(P_clothing / P_bkg), RGB histograms
  /// min(clothing, skin): a limb that may be sleeved or bare.
  image<float> limb;
  rect head_region{}, clothing_region{};  ///< the training regions, clipped to the image
  index_t skin_pixels = 0;                ///< pixels the skin model was learned from
  index_t head_skin_pixels = 0;           ///< skin-coloured pixels inside the head's inner ellipse
  index_t head_hair_pixels = 0;           ///< hair-coloured pixels inside the head's inner ellipse
  index_t head_pixels = 0;                ///< pixels of the head's inner ellipse
  index_t clothing_pixels = 0;            ///< pixels the clothing model was learned from
  index_t background_pixels = 0;          ///< pixels the background model was learned from
  bool skin_from_head = false;            ///< true: the skin model is the head's (sec. 3.2.1)
};

namespace detail {

[[nodiscard]] inline rect clip_rect(rect r, index_t w, index_t h) noexcept {
  const index_t x0 = std::clamp<index_t>(r.x, 0, w), y0 = std::clamp<index_t>(r.y, 0, h);
  const index_t x1 = std::clamp<index_t>(r.x + r.width, 0, w),
                y1 = std::clamp<index_t>(r.y + r.height, 0, h);
  return rect{x0, y0, std::max<index_t>(0, x1 - x0), std::max<index_t>(0, y1 - y0)};
}

// -log((P_a + eps_a) / (P_b + eps_b)) per bin, with eps = smoothing / total over bins.
template <colour_binning B>
[[nodiscard]] std::vector<float> log_ratio_table(const colour_histogram<B>& a,
                                                 const colour_histogram<B>& b, double smoothing,
                                                 double clamp) {
  const index_t n = a.bin_count();
  std::vector<float> t(static_cast<std::size_t>(n));
  const double ta = a.total() + smoothing * static_cast<double>(n);
  const double tb = b.total() + smoothing * static_cast<double>(n);
  for (index_t i = 0; i < n; ++i) {
    const double pa = (a.count(i) + smoothing) / ta, pb = (b.count(i) + smoothing) / tb;
    t[static_cast<std::size_t>(i)] =
        static_cast<float>(std::clamp(-std::log(pa / pb), -clamp, clamp));
  }
  return t;
}

template <colour_binning B>
void apply_table(image_view<const rgb8> img, const B& binning, const std::vector<float>& t,
                 image<float>& out) {
  out.resize(img.height(), img.width());
  for (index_t y = 0; y < img.height(); ++y)
    for (index_t x = 0; x < img.width(); ++x)
      out(y, x) = t[static_cast<std::size_t>(binning.bin(img(x, y)))];
}

}  // namespace detail

/// Learns the models of the person whose head occupies `head` (pixels; may reach outside
/// the image, it is clipped) in `img`. The clothing region is the box below the head,
/// 2.4 head widths wide, from 0.3 to 2.5 head heights under the head's bottom edge.
/// Throws naming `img` (empty), `head` (empty, or outside the image) or an option.
[[nodiscard]] inline appearance_models learn_appearance_models(
    image_view<const rgb8> img, rect head, const appearance_model_options& o = {}) {
  constexpr std::string_view where = "articulate::learn_appearance_models";
  o.validate();
  require_non_empty(img, where, "img");
  require(!head.empty(), where, "head", "must be a non-empty rectangle", head.width);
  const index_t w = img.width(), h = img.height();
  appearance_models m;
  m.head_region = detail::clip_rect(head, w, h);
  require(!m.head_region.empty(), where, "head", "must overlap the image", head.x);

  const rgb_binning rgb{o.rgb_bins};
  const hs_binning hs{o.hue_bins, o.saturation_bins};
  // Masks: head ellipse, skin in the head, clothing box, background band.
  image<std::uint8_t> head_mask = image<std::uint8_t>::Zero(h, w);
  image<std::uint8_t> head_skin = image<std::uint8_t>::Zero(h, w);
  const double cx = static_cast<double>(head.x) + 0.5 * static_cast<double>(head.width);
  const double cy = static_cast<double>(head.y) + 0.5 * static_cast<double>(head.height);
  const double rx = 0.45 * static_cast<double>(head.width),
               ry = 0.45 * static_cast<double>(head.height);
  for (index_t y = m.head_region.y; y < m.head_region.bottom(); ++y)
    for (index_t x = m.head_region.x; x < m.head_region.right(); ++x) {
      const double dx = (static_cast<double>(x) + 0.5 - cx) / rx,
                   dy = (static_cast<double>(y) + 0.5 - cy) / ry;
      if (dx * dx + dy * dy > 1.0) continue;
      head_mask(y, x) = 1;
      ++m.head_pixels;
      const rgb8 c = img(x, y);
      if (skin_colour_prior(c)) {
        head_skin(y, x) = 1;
        ++m.head_skin_pixels;
      } else if (hair_colour_prior(c)) {
        ++m.head_hair_pixels;
      }
    }
  const rect cloth{head.x + head.width / 2 - (12 * head.width) / 10,
                   head.bottom() + (3 * head.height) / 10, (24 * head.width) / 10,
                   (22 * head.height) / 10};
  m.clothing_region = detail::clip_rect(cloth, w, h);
  image<std::uint8_t> cloth_mask = image<std::uint8_t>::Zero(h, w);
  for (index_t y = m.clothing_region.y; y < m.clothing_region.bottom(); ++y)
    for (index_t x = m.clothing_region.x; x < m.clothing_region.right(); ++x)
      if (!skin_colour_prior(img(x, y))) cloth_mask(y, x) = 1;
  const index_t band = std::max<index_t>(
      1, static_cast<index_t>(o.border_fraction * static_cast<double>(std::min(w, h))));
  image<std::uint8_t> bkg_mask = image<std::uint8_t>::Zero(h, w);
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x)
      if ((y < band || x < band || x >= w - band) && head_mask(y, x) == 0) bkg_mask(y, x) = 1;

  rgb_histogram_model head_h(rgb), cloth_h(rgb), bkg_h(rgb);
  hs_histogram_model skin_h(hs), bkg_hs(hs);
  head_h.train(img, head_mask);
  m.clothing_pixels = cloth_h.train(img, cloth_mask);
  m.background_pixels = bkg_h.train(img, bkg_mask);
  bkg_hs.train(img, bkg_mask);
  if (m.head_skin_pixels >= o.min_skin_pixels) {
    m.skin_pixels = skin_h.train(img, head_skin);
    m.skin_from_head = true;
  } else {
    image<std::uint8_t> all_skin(h, w);
    for (index_t y = 0; y < h; ++y)
      for (index_t x = 0; x < w; ++x) all_skin(y, x) = skin_colour_prior(img(x, y)) ? 1 : 0;
    m.skin_pixels = skin_h.train(img, all_skin);
  }
  detail::apply_table(img, hs, detail::log_ratio_table(skin_h, bkg_hs, o.smoothing, o.ratio_clamp),
                      m.skin);
  detail::apply_table(img, rgb, detail::log_ratio_table(head_h, bkg_h, o.smoothing, o.ratio_clamp),
                      m.head);
  detail::apply_table(img, rgb, detail::log_ratio_table(cloth_h, bkg_h, o.smoothing, o.ratio_clamp),
                      m.clothing);
  if (m.skin_pixels == 0) m.skin.setConstant(static_cast<float>(o.ratio_clamp));
  if (m.clothing_pixels == 0) m.clothing.setConstant(static_cast<float>(o.ratio_clamp));
  m.limb = m.clothing.min(m.skin);
  return m;
}

}  // namespace articulate
