#pragma once
// Colour histogram models trained from the pixels under a mask and back-projected to
// a likelihood image: the skin model of sec. 3.2.1, "initialised [from] the colour
// information in the image region of the detected face" as a hue-saturation
// histogram, then used "to assign each pixel in the entire image a likelihood of
// being a skin pixel". The likelihood of a pixel is the probability mass of its bin,
// count(bin) / total; skin.hpp normalises it and neg_log_likelihood.hpp turns it into
// the -log P_skin term of eq. 3.1.
//
// The binning is a policy (concept colour_binning): hs_binning (hue x saturation,
// the thesis's model, which ignores brightness) and rgb_binning (a cube in RGB) are
// shipped; any type with bin_count() and bin(rgb8) works.

#include <articulate/core/error.hpp>
#include <articulate/core/image.hpp>
#include <articulate/imgproc/colour.hpp>

#include <algorithm>
#include <concepts>
#include <cstdint>
#include <numbers>
#include <string_view>
#include <utility>
#include <vector>

namespace articulate {

/// Maps a colour to one of bin_count() bins (0 <= bin < bin_count()).
template <class B>
concept colour_binning = requires(const B& b, rgb8 c) {
  { b.bin_count() } -> std::convertible_to<index_t>;
  { b.bin(c) } -> std::convertible_to<index_t>;
};

/// Hue x saturation bins (brightness is ignored, which makes the model robust to
/// shading). The thesis does not give bin counts; 30 x 32 is the usual choice for
/// face-initialised skin models (e.g. OpenCV's CamShift demo).
struct hs_binning {
  index_t hue_bins = 30;         ///< bins over hue [0, 2 pi): default 30, range [1, 4096]
  index_t saturation_bins = 32;  ///< bins over saturation [0, 1]: default 32, range [1, 4096]

  [[nodiscard]] index_t bin_count() const noexcept { return hue_bins * saturation_bins; }
  [[nodiscard]] index_t bin(rgb8 c) const noexcept {
    const hsv p = rgb_to_hsv(c);
    constexpr float inv_two_pi = 0.5f / std::numbers::pi_v<float>;
    const auto hb = std::min(hue_bins - 1,
                             static_cast<index_t>(p.h * inv_two_pi * static_cast<float>(hue_bins)));
    const auto sb = std::min(saturation_bins - 1,
                             static_cast<index_t>(p.s * static_cast<float>(saturation_bins)));
    return hb * saturation_bins + sb;
  }
  void validate(std::string_view where) const {
    require(hue_bins >= 1 && hue_bins <= 4096, where, "hue_bins", "must be in [1, 4096]", hue_bins);
    require(saturation_bins >= 1 && saturation_bins <= 4096, where, "saturation_bins",
            "must be in [1, 4096]", saturation_bins);
  }
};

/// bins_per_channel^3 bins over the RGB cube (channel value v falls in bin
/// v * bins_per_channel / 256).
struct rgb_binning {
  index_t bins_per_channel = 16;  ///< default 16 (4096 bins), range [1, 256]

  [[nodiscard]] index_t bin_count() const noexcept {
    return bins_per_channel * bins_per_channel * bins_per_channel;
  }
  [[nodiscard]] index_t bin(rgb8 c) const noexcept {
    const index_t n = bins_per_channel;
    return ((index_t(c.r) * n >> 8) * n + (index_t(c.g) * n >> 8)) * n + (index_t(c.b) * n >> 8);
  }
  void validate(std::string_view where) const {
    require(bins_per_channel >= 1 && bins_per_channel <= 256, where, "bins_per_channel",
            "must be in [1, 256]", bins_per_channel);
  }
};

static_assert(colour_binning<hs_binning>);
static_assert(colour_binning<rgb_binning>);
static_assert(!colour_binning<int>);
static_assert(!colour_binning<rgb8>);

/// A colour histogram with the binning policy B. Counts are doubles so weighted and
/// very large training sets are exact enough.
template <colour_binning B>
class colour_histogram {
 public:
  using binning_type = B;

  /// An empty model (no training pixels: every likelihood is 0).
  explicit colour_histogram(B binning = {}) : binning_(std::move(binning)) {
    if constexpr (requires(const B& b) { b.validate(std::string_view{}); })
      binning_.validate("articulate::colour_histogram");
    const index_t n = binning_.bin_count();
    require(n >= 1, "articulate::colour_histogram", "binning", "must have at least one bin", n);
    counts_.assign(static_cast<std::size_t>(n), 0.0);
  }

  [[nodiscard]] const B& binning() const noexcept { return binning_; }
  [[nodiscard]] index_t bin_count() const noexcept { return static_cast<index_t>(counts_.size()); }
  [[nodiscard]] double count(index_t bin) const {
    return counts_.at(static_cast<std::size_t>(bin));
  }
  [[nodiscard]] double total() const noexcept { return total_; }
  [[nodiscard]] bool empty() const noexcept { return total_ == 0; }

  void clear() noexcept {
    std::fill(counts_.begin(), counts_.end(), 0.0);
    total_ = 0;
  }

  /// Adds every pixel of `pixels`; returns how many were added.
  template <image_like In>
  index_t add(const In& pixels) {
    const image_view<const rgb8> in = as_const_view(pixels);
    for (index_t y = 0; y < in.height(); ++y)
      for (index_t x = 0; x < in.width(); ++x)
        counts_[static_cast<std::size_t>(binning_.bin(in(x, y)))] += 1.0;
    total_ += static_cast<double>(in.size());
    return in.size();
  }

  /// Adds the pixels whose mask value is non-zero (mask: same size, 8-bit).
  template <image_like In, image_like Mask>
  index_t add(const In& pixels, const Mask& mask) {
    const image_view<const rgb8> in = as_const_view(pixels);
    const image_view<const std::uint8_t> m = as_const_view(mask);
    require_same_size(in, m, "articulate::colour_histogram::add", "mask");
    index_t added = 0;
    for (index_t y = 0; y < in.height(); ++y)
      for (index_t x = 0; x < in.width(); ++x)
        if (m(x, y) != 0) {
          counts_[static_cast<std::size_t>(binning_.bin(in(x, y)))] += 1.0;
          ++added;
        }
    total_ += static_cast<double>(added);
    return added;
  }

  /// Replaces the model by the histogram of `pixels` (all of them); returns the count.
  template <image_like In>
  index_t train(const In& pixels) {
    clear();
    return add(pixels);
  }
  /// Replaces the model by the histogram of the pixels under `mask`; returns the count
  /// (0 leaves an empty model whose likelihoods are all 0: a status, not an error).
  template <image_like In, image_like Mask>
  index_t train(const In& pixels, const Mask& mask) {
    clear();
    return add(pixels, mask);
  }

  /// P(colour | model) = count(bin) / total, 0 for an empty model.
  [[nodiscard]] float likelihood(rgb8 c) const noexcept {
    if (total_ == 0) return 0.0f;
    return static_cast<float>(counts_[static_cast<std::size_t>(binning_.bin(c))] / total_);
  }

  /// Back-projection: the likelihood of every pixel of `pixels` into `out` (same size).
  template <image_like In>
  void back_project(const In& pixels, image_view<float> out) const {
    const image_view<const rgb8> in = as_const_view(pixels);
    constexpr std::string_view where = "articulate::colour_histogram::back_project";
    require_non_empty(in, where, "pixels");
    require_same_size(in, image_view<const float>(out), where, "out");
    // Per-bin probabilities once, then one look-up per pixel.
    std::vector<float> p(counts_.size(), 0.0f);
    if (total_ > 0)
      for (std::size_t i = 0; i < p.size(); ++i) p[i] = static_cast<float>(counts_[i] / total_);
    for (index_t y = 0; y < in.height(); ++y) {
      const rgb8* src = in.row(y);
      float* dst = out.row(y);
      for (index_t x = 0; x < in.width(); ++x)
        dst[x] = p[static_cast<std::size_t>(binning_.bin(src[x]))];
    }
  }
  /// Convenience: the likelihood image as a new image.
  template <image_like In>
  [[nodiscard]] image<float> back_project(const In& pixels) const {
    const image_view<const rgb8> in = as_const_view(pixels);
    image<float> out(in.height(), in.width());
    back_project(in, view(out));
    return out;
  }

 private:
  B binning_;
  std::vector<double> counts_;
  double total_ = 0;
};

/// The thesis's skin model: a hue-saturation histogram (sec. 3.2.1).
using hs_histogram_model = colour_histogram<hs_binning>;
/// An RGB-cube histogram model.
using rgb_histogram_model = colour_histogram<rgb_binning>;

}  // namespace articulate
