#pragma once
// Colour pixels and RGB <-> HSV conversion, for the hue-saturation skin model of
// sec. 3.2.1 (colour_histogram.hpp).
//
// rgb8 is three packed bytes (no padding), so a host's interleaved RGB buffer is
// viewed without a copy: image_view<const rgb8>(reinterpret_cast<const rgb8*>(buf), w, h).
// HSV follows the usual hexcone model: hue in radians [0, 2 pi) (0 = red, 2 pi / 3 =
// green), saturation and value in [0, 1]; grey pixels (saturation 0) have hue 0.

#include <articulate/core/error.hpp>
#include <articulate/core/image.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <type_traits>

namespace articulate {

/// An 8-bit RGB pixel, layout-compatible with 3 packed bytes.
struct rgb8 {
  std::uint8_t r = 0;
  std::uint8_t g = 0;
  std::uint8_t b = 0;
  friend constexpr bool operator==(const rgb8&, const rgb8&) = default;
};
static_assert(sizeof(rgb8) == 3 && alignof(rgb8) == 1 && std::is_standard_layout_v<rgb8> &&
                  std::is_trivially_copyable_v<rgb8>,
              "rgb8 must be three packed bytes");

/// A colour in HSV: hue in radians [0, 2 pi), saturation and value in [0, 1].
struct hsv {
  float h = 0;
  float s = 0;
  float v = 0;
};

/// HSV of an 8-bit RGB colour (exact hexcone formulas in float).
[[nodiscard]] inline hsv rgb_to_hsv(rgb8 c) noexcept {
  const int r = c.r, g = c.g, b = c.b;
  const int hi = std::max({r, g, b}), lo = std::min({r, g, b});
  const int delta = hi - lo;
  hsv out;
  out.v = static_cast<float>(hi) / 255.0f;
  if (delta == 0) return out;  // grey: hue 0, saturation 0
  out.s = static_cast<float>(delta) / static_cast<float>(hi);
  // Sector offset (0, 2, 4 for red, green, blue maximum) plus position in the sector.
  float sector = 0;
  if (hi == r) {
    sector = static_cast<float>(g - b) / static_cast<float>(delta);  // in [-1, 1]
    if (sector < 0) sector += 6.0f;
  } else if (hi == g) {
    sector = 2.0f + static_cast<float>(b - r) / static_cast<float>(delta);
  } else {
    sector = 4.0f + static_cast<float>(r - g) / static_cast<float>(delta);
  }
  constexpr float radians_per_sector = std::numbers::pi_v<float> / 3.0f;
  out.h = sector * radians_per_sector;
  if (out.h >= 2.0f * std::numbers::pi_v<float>) out.h = 0.0f;
  return out;
}

/// RGB of an HSV colour, rounded to the nearest 8-bit value. Hue is taken modulo
/// 2 pi; saturation and value are clamped to [0, 1]; NaN components read as 0.
[[nodiscard]] inline rgb8 hsv_to_rgb(hsv c) noexcept {
  const auto clamp01 = [](float x) { return x > 0.0f ? (x < 1.0f ? x : 1.0f) : 0.0f; };  // NaN -> 0
  const float s = clamp01(c.s), v = clamp01(c.v);
  float h = std::isfinite(c.h) ? c.h : 0.0f;
  constexpr float two_pi = 2.0f * std::numbers::pi_v<float>;
  h = std::fmod(h, two_pi);
  if (h < 0) h += two_pi;
  float sector = h / (std::numbers::pi_v<float> / 3.0f);
  if (!(sector < 6.0f)) sector = 0.0f;
  const int i = std::min(5, static_cast<int>(sector));
  const float f = sector - static_cast<float>(i);
  const float p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  float r = v, g = t, b = p;
  switch (i) {
    case 0:
      r = v;
      g = t;
      b = p;
      break;
    case 1:
      r = q;
      g = v;
      b = p;
      break;
    case 2:
      r = p;
      g = v;
      b = t;
      break;
    case 3:
      r = p;
      g = q;
      b = v;
      break;
    case 4:
      r = t;
      g = p;
      b = v;
      break;
    default:
      r = v;
      g = p;
      b = q;
      break;
  }
  const auto to8 = [](float x) { return static_cast<std::uint8_t>(std::lround(x * 255.0f)); };
  return rgb8{to8(r), to8(g), to8(b)};
}

/// Converts an RGB image or view into `out` (same size).
template <image_like In>
void rgb_to_hsv(const In& input, image_view<hsv> out) {
  const image_view<const rgb8> in = as_const_view(input);
  constexpr std::string_view where = "articulate::rgb_to_hsv";
  require_non_empty(in, where, "input");
  require_same_size(in, image_view<const hsv>(out), where, "out");
  for (index_t y = 0; y < in.height(); ++y) {
    const rgb8* src = in.row(y);
    hsv* dst = out.row(y);
    for (index_t x = 0; x < in.width(); ++x) dst[x] = rgb_to_hsv(src[x]);
  }
}

/// Converts an HSV image or view into `out` (same size).
template <image_like In>
void hsv_to_rgb(const In& input, image_view<rgb8> out) {
  const image_view<const hsv> in = as_const_view(input);
  constexpr std::string_view where = "articulate::hsv_to_rgb";
  require_non_empty(in, where, "input");
  require_same_size(in, image_view<const rgb8>(out), where, "out");
  for (index_t y = 0; y < in.height(); ++y) {
    const hsv* src = in.row(y);
    rgb8* dst = out.row(y);
    for (index_t x = 0; x < in.width(); ++x) dst[x] = hsv_to_rgb(src[x]);
  }
}

}  // namespace articulate
