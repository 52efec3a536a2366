#pragma once
// Canny edge detection (Gaussian smoothing, 3x3 Sobel gradient, non-maximum
// suppression along the quantised gradient direction, hysteresis with two
// thresholds) on 8-bit and on float (depth) images.
//
// The thesis uses Canny edges of the colour image for the forearm score of eq. 3.1
// (sec. 3.2.1), edges feed the distance transforms of eq. 5.6-5.7, and the head
// detector of sec. 7.3.3.1 (eq. 7.12) runs Canny on the depth image.
//
// Threshold units: both thresholds apply to the Sobel gradient magnitude of the
// (smoothed) input, in input units: |S| = 8 s on a ramp of slope s per pixel and 4 h
// next to a step of height h (sobel.hpp). For 8-bit images they are the numbers
// cv::Canny takes; for depth in metres a step of 0.1 m gives |S| ~ 0.4 unsmoothed
// (smoothing spreads a step, lowering the peak: ~0.4 * 0.8 for sigma = 1).
//
// Depth holes: for floating-point input, pixels without a measurement (NaN, +-inf,
// and, when zero_is_hole, values <= 0: has_depth() in core) are first replaced by
// `hole_fill`, by default the farthest valid depth plus 1 (metres), so holes read as
// far background: a subject in front of a removed background keeps its silhouette
// edge, and no NaN reaches the gradient. An image with no valid pixel has no edges.
// Integer inputs are used as they are.
//
// Speed: the 8-bit path is compiled twice, as is and for AVX2 (core/simd_dispatch.hpp),
// and picked at run time; both are exact integer code with the same result.
//
// Borders: the Sobel derivatives read pixels outside the image as copies of the edge
// pixel (sobel_border::replicate), as cv::Canny does, and the magnitude outside the
// image is 0 for the non-maximum suppression. So 8-bit input with sigma = 0 gives
// cv::Canny's edge map (L1 or L2, same thresholds, aperture 3) pixel for pixel,
// including the one-pixel image border.
//
// 8-bit input without smoothing runs entirely in exact integer arithmetic (int16
// gradients, int32 magnitudes), like cv::Canny, streamed row by row: it allocates only a
// few row buffers and the hysteresis stack, and labels straight into `edges`. Everything
// else runs in float and allocates the gradient, magnitude and label buffers (about 21
// bytes per pixel). Edge pixels are 255 in `edges`, all others 0.

#include <articulate/core/coordinates.hpp>
#include <articulate/core/error.hpp>
#include <articulate/core/image.hpp>
#include <articulate/core/simd_dispatch.hpp>
#include <articulate/imgproc/gaussian.hpp>
#include <articulate/imgproc/sobel.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace articulate {

/// Canny parameters. The thesis does not state its thresholds (it used OpenCV's
/// Canny); the defaults are common 8-bit values with a 1:2.5 ratio, and sigma = 1 is
/// Canny's classic pre-smoothing. sigma = 0 reproduces cv::Canny (no smoothing).
struct canny_options {
  /// Hysteresis: weak edges, |grad| > low. Sobel units of the input, default 40, range
  /// [0, high_threshold].
  double low_threshold = 40.0;
  /// Hysteresis: seeds, |grad| > high. Sobel units of the input, default 100, range
  /// [low_threshold, inf).
  double high_threshold = 100.0;
  /// Gaussian pre-smoothing sigma: pixels, default 1, range [0, 1000]; 0 = none.
  double sigma = 1.0;
  /// |grad| = sqrt(gx^2 + gy^2) (default true); false: |gx| + |gy|.
  bool l2_gradient = true;
  /// Float input: values <= 0 are "no measurement" (default true).
  bool zero_is_hole = true;
  /// Float input: value for holes, in the input's unit; default -1, any finite value;
  /// < 0 = the farthest valid value + 1.
  double hole_fill = -1.0;
};

namespace detail {

// Labels in the padded label map (one pixel of border, labelled "none").
inline constexpr std::uint8_t canny_weak = 0;    // a local maximum above low
inline constexpr std::uint8_t canny_none = 1;    // not an edge
inline constexpr std::uint8_t canny_strong = 2;  // an edge

// Non-maximum suppression and hysteresis from Sobel responses gx, gy (w x h,
// contiguous) and the magnitude `mag` in a padded (w + 2) x (h + 2) buffer whose
// border is 0. G is int16 or float; M is int32 or float (squared for L2).
template <class G, class M>
void canny_suppress_and_link(const G* gx, const G* gy, const M* mag, index_t w, index_t h, M low,
                             M high, image_view<std::uint8_t> edges) {
  const index_t stride = w + 2;
  std::vector<std::uint8_t> labels(static_cast<std::size_t>(stride * (h + 2)), canny_none);
  std::vector<index_t> stack;
  stack.reserve(static_cast<std::size_t>(std::max<index_t>(w * h / 16, 64)));
  for (index_t y = 0; y < h; ++y) {
    const G* rx = gx + y * w;
    const G* ry = gy + y * w;
    const M* m = mag + (y + 1) * stride + 1;
    std::uint8_t* lab = labels.data() + (y + 1) * stride + 1;
    for (index_t x = 0; x < w; ++x) {
      const M v = m[x];
      if (!(v > low)) continue;
      const G dx = rx[x], dy = ry[x];
      // Quantise the gradient direction to 0, 45, 90 or 135 degrees:
      // |dy| < tan(22.5) |dx| -> horizontal, |dy| > tan(67.5) |dx| -> vertical.
      bool horizontal = false, vertical = false;
      if constexpr (std::is_integral_v<G>) {
        constexpr std::int32_t tan22 = 13573;  // round(tan(22.5 deg) * 2^15)
        const std::int32_t ax = std::abs(std::int32_t{dx});
        const std::int32_t ay = std::abs(std::int32_t{dy}) * 32768;
        const std::int32_t t22 = ax * tan22;
        horizontal = ay < t22;
        vertical = ay > t22 + ax * 65536;  // tan(67.5) = tan(22.5) + 2
      } else {
        const float ax = std::abs(float(dx)), ay = std::abs(float(dy));
        horizontal = ay < 0.41421356f * ax;
        vertical = ay > 2.41421356f * ax;
      }
      const M* p = m + x;
      bool is_max = false;
      if (horizontal) {
        is_max = v > p[-1] && v >= p[1];
      } else if (vertical) {
        is_max = v > p[-stride] && v >= p[stride];
      } else {
        // Same signs: the gradient points along (1, 1) (y down), neighbours are
        // (x-1, y-1) and (x+1, y+1); opposite signs: (x+1, y-1) and (x-1, y+1).
        const index_t s = ((dx < 0) != (dy < 0)) ? -1 : 1;
        is_max = v > p[-stride - s] && v > p[stride + s];
      }
      if (!is_max) continue;
      if (v > high) {
        lab[x] = canny_strong;
        stack.push_back((y + 1) * stride + 1 + x);
      } else {
        lab[x] = canny_weak;
      }
    }
  }
  // Hysteresis: grow the strong edges through 8-connected weak maxima.
  std::uint8_t* const L = labels.data();
  const index_t offsets[8] = {-stride - 1, -stride,    -stride + 1, -1,
                              1,           stride - 1, stride,      stride + 1};
  while (!stack.empty()) {
    const index_t p = stack.back();
    stack.pop_back();
    for (const index_t o : offsets) {
      if (L[p + o] == canny_weak) {
        L[p + o] = canny_strong;
        stack.push_back(p + o);
      }
    }
  }
  for (index_t y = 0; y < h; ++y) {
    const std::uint8_t* lab = L + (y + 1) * stride + 1;
    std::uint8_t* out = edges.row(y);
    for (index_t x = 0; x < w; ++x)
      out[x] = static_cast<std::uint8_t>(lab[x] == canny_strong ? 255 : 0);
  }
}

// Zeroes the one-pixel border of a padded (w + 2) x (h + 2) buffer.
template <class M>
void zero_border(M* padded, index_t w, index_t h) {
  const index_t stride = w + 2;
  std::fill(padded, padded + stride, M(0));
  std::fill(padded + (h + 1) * stride, padded + (h + 2) * stride, M(0));
  for (index_t y = 1; y <= h; ++y) {
    padded[y * stride] = M(0);
    padded[y * stride + w + 1] = M(0);
  }
}

template <class G, class M>
void canny_magnitude(const G* gx, const G* gy, index_t w, index_t h, bool l2, M* mag) {
  const index_t stride = w + 2;
  for (index_t y = 0; y < h; ++y) {
    const G* rx = gx + y * w;
    const G* ry = gy + y * w;
    M* m = mag + (y + 1) * stride + 1;
    if (l2) {
      for (index_t x = 0; x < w; ++x) m[x] = M(rx[x]) * M(rx[x]) + M(ry[x]) * M(ry[x]);
    } else {
      for (index_t x = 0; x < w; ++x) {
        const M ax = M(rx[x]) < M(0) ? M(-M(rx[x])) : M(rx[x]);
        const M ay = M(ry[x]) < M(0) ? M(-M(ry[x])) : M(ry[x]);
        m[x] = ax + ay;
      }
    }
  }
}

// One row of non-maximum suppression for the streaming 8-bit path: rows y - 1, y, y + 1
// of the squared (or L1) magnitude, padded with one 0 on each side, the row's Sobel
// responses, and its labels (0 none, 1 weak, 255 strong; `lab` is all 0 on entry).
// Strong pixels are pushed as (x, y) for the hysteresis.
ARTICULATE_ALWAYS_INLINE void canny_u8_suppress_row(
    const std::int32_t* prev, const std::int32_t* cur, const std::int32_t* next,
    const std::int16_t* rx, const std::int16_t* ry, index_t w, index_t y, std::int32_t low,
    std::int32_t high, std::uint8_t* lab,
    std::vector<std::pair<std::int32_t, std::int32_t>>& stack) {
  const std::int32_t* m = cur + 1;
  for (index_t x0 = 0; x0 < w; x0 += 16) {
    const index_t x1 = std::min<index_t>(x0 + 16, w);
    if (x1 - x0 == 16) {
      // Most pixels are below the low threshold: test 16 at once (vectorised).
#if defined(__SSE2__)
      const __m128i t = _mm_set1_epi32(low);
      const auto* b = reinterpret_cast<const __m128i*>(m + x0);
      const __m128i a01 = _mm_or_si128(_mm_cmpgt_epi32(_mm_loadu_si128(b), t),
                                       _mm_cmpgt_epi32(_mm_loadu_si128(b + 1), t));
      const __m128i a23 = _mm_or_si128(_mm_cmpgt_epi32(_mm_loadu_si128(b + 2), t),
                                       _mm_cmpgt_epi32(_mm_loadu_si128(b + 3), t));
      if (_mm_movemask_epi8(_mm_or_si128(a01, a23)) == 0) continue;
#else
      bool any = false;
      for (index_t k = 0; k < 16; ++k) any |= m[x0 + k] > low;
      if (!any) continue;
#endif
    }
    for (index_t x = x0; x < x1; ++x) {
      const std::int32_t v = m[x];
      if (v <= low) continue;
      const std::int32_t dx = rx[x], dy = ry[x];
      // The direction quantisation of canny_suppress_and_link (tan 22.5 in Q15).
      constexpr std::int32_t tan22 = 13573;
      const std::int32_t ax = std::abs(dx);
      const std::int32_t ay = std::abs(dy) * 32768;
      const std::int32_t t22 = ax * tan22;
      bool is_max;
      if (ay < t22) {
        is_max = v > m[x - 1] && v >= m[x + 1];
      } else if (ay > t22 + ax * 65536) {
        is_max = v > prev[x + 1] && v >= next[x + 1];
      } else {
        const index_t s = ((dx < 0) != (dy < 0)) ? -1 : 1;
        is_max = v > prev[x + 1 - s] && v > next[x + 1 + s];
      }
      if (!is_max) continue;
      if (v > high) {
        lab[x] = 255;
        stack.emplace_back(static_cast<std::int32_t>(x), static_cast<std::int32_t>(y));
      } else {
        lab[x] = 1;
      }
    }
  }
}

// The 8-bit, unsmoothed Canny (cv::Canny's case), streamed row by row: each row's Sobel
// responses (replicated borders, exact int16) and magnitude are computed once into a
// ring of three rows, suppressed as soon as the row below exists, and labelled straight
// into `edges`, so no image-sized buffer is allocated. Thresholds are squared for L2.
ARTICULATE_ALWAYS_INLINE void canny_u8_body(image_view<const std::uint8_t> in,
                                            image_view<std::uint8_t> edges, bool l2,
                                            std::int32_t low, std::int32_t high) {
  const index_t w = in.width(), h = in.height();
  const index_t ws = w + 2;
  std::vector<std::int32_t> mag(static_cast<std::size_t>(3 * ws), 0);
  std::vector<std::int16_t> grad(static_cast<std::size_t>(6 * w));
  std::vector<std::int16_t> scratch(static_cast<std::size_t>(2 * ws));
  std::vector<std::pair<std::int32_t, std::int32_t>> stack;
  stack.reserve(static_cast<std::size_t>(std::max<index_t>(w * h / 32, 64)));
  auto mag_row = [&](index_t r) { return mag.data() + ((r + 3) % 3) * ws; };
  auto gx_row = [&](index_t r) { return grad.data() + (r % 3) * w; };
  auto gy_row = [&](index_t r) { return grad.data() + (3 + r % 3) * w; };
  auto compute = [&](index_t r) {
    std::int16_t* gx = gx_row(r);
    std::int16_t* gy = gy_row(r);
    sobel_row(in, r, scratch.data(), scratch.data() + ws, gx, gy, sobel_border::replicate);
    std::int32_t* m = mag_row(r) + 1;
    if (l2) {
      for (index_t x = 0; x < w; ++x)
        m[x] = std::int32_t{gx[x]} * gx[x] + std::int32_t{gy[x]} * gy[x];
    } else {
      for (index_t x = 0; x < w; ++x)
        m[x] = std::abs(std::int32_t{gx[x]}) + std::abs(std::int32_t{gy[x]});
    }
  };
  compute(0);
  for (index_t y = 0; y < h; ++y) {
    // Row y + 1 first: its Sobel window reads input row y, which labels of row y may
    // overwrite when `edges` and the input share storage.
    if (y + 1 < h) {
      compute(y + 1);
    } else {
      std::fill(mag_row(y + 1), mag_row(y + 1) + ws, std::int32_t{0});
    }
    std::uint8_t* lab = edges.row(y);
    std::fill(lab, lab + w, std::uint8_t{0});
    // Row -1 is the zero row left in ring slot 2 by the initialisation.
    canny_u8_suppress_row(mag_row(y - 1), mag_row(y), mag_row(y + 1), gx_row(y), gy_row(y), w, y,
                          low, high, lab, stack);
  }
  // Hysteresis: grow the strong edges through 8-connected weak maxima.
  while (!stack.empty()) {
    const auto [x, y] = stack.back();
    stack.pop_back();
    for (std::int32_t dy = -1; dy <= 1; ++dy) {
      const std::int32_t ny = y + dy;
      if (ny < 0 || ny >= h) continue;
      std::uint8_t* row = edges.row(ny);
      for (std::int32_t dx = -1; dx <= 1; ++dx) {
        const std::int32_t nx = x + dx;
        if (nx < 0 || nx >= w || row[nx] != 1) continue;
        row[nx] = 255;
        stack.emplace_back(nx, ny);
      }
    }
  }
  for (index_t y = 0; y < h; ++y) {
    std::uint8_t* row = edges.row(y);
    for (index_t x = 0; x < w; ++x) row[x] = row[x] == 255 ? std::uint8_t{255} : std::uint8_t{0};
  }
}

#if ARTICULATE_AVX2_DISPATCH
ARTICULATE_TARGET_AVX2 inline void canny_u8_avx2(image_view<const std::uint8_t> in,
                                                 image_view<std::uint8_t> edges, bool l2,
                                                 std::int32_t low, std::int32_t high) {
  canny_u8_body(in, edges, l2, low, high);
}
#endif

inline void canny_u8(image_view<const std::uint8_t> in, image_view<std::uint8_t> edges, bool l2,
                     std::int32_t low, std::int32_t high) {
#if ARTICULATE_AVX2_DISPATCH
  if (use_avx2()) {
    canny_u8_avx2(in, edges, l2, low, high);
    return;
  }
#endif
  canny_u8_body(in, edges, l2, low, high);
}

}  // namespace detail

/// Canny edges of `input` (8-bit or float image or view) into `edges` (same size):
/// 255 on edge pixels, 0 elsewhere. See the header comment for units and holes.
template <image_like In>
void canny(const In& input, image_view<std::uint8_t> edges, const canny_options& options = {}) {
  using T = pixel_type_t<In>;
  static_assert(std::is_arithmetic_v<T>, "canny: pixels must be numbers");
  const image_view<const T> in = as_const_view(input);
  constexpr std::string_view where = "articulate::canny";
  require_non_empty(in, where, "input");
  require_same_size(in, image_view<const std::uint8_t>(edges), where, "edges");
  require_finite(options.low_threshold, where, "low_threshold");
  require_finite(options.high_threshold, where, "high_threshold");
  require(options.low_threshold >= 0, where, "low_threshold", "must be >= 0",
          options.low_threshold);
  require(options.low_threshold <= options.high_threshold, where, "low_threshold",
          "must be <= high_threshold (" + std::to_string(options.high_threshold) + ")",
          options.low_threshold);
  require_finite(options.sigma, where, "sigma");
  require(options.sigma >= 0 && options.sigma <= 1000, where, "sigma", "must be in [0, 1000]",
          options.sigma);
  require(std::isfinite(options.hole_fill), where, "hole_fill", "must be finite",
          options.hole_fill);

  const index_t w = in.width(), h = in.height();
  const auto n = static_cast<std::size_t>(w * h);
  const auto padded = static_cast<std::size_t>((w + 2) * (h + 2));
  const double low = options.low_threshold, high = options.high_threshold;

  if constexpr (std::is_same_v<T, std::uint8_t>) {
    if (options.sigma == 0) {
      // Exact integer path. m > t <=> m > floor(t) for integer m.
      const auto to_int = [](double t) {
        return static_cast<std::int32_t>(std::min(std::floor(t), 2147483647.0));
      };
      const std::int32_t lo = to_int(options.l2_gradient ? low * low : low);
      const std::int32_t hi = to_int(options.l2_gradient ? high * high : high);
      detail::canny_u8(in, edges, options.l2_gradient, lo, hi);
      return;
    }
  }
  // Float path: copy (filling holes), smooth, differentiate.
  image<float> work(h, w);
  if constexpr (std::is_floating_point_v<T>) {
    const auto is_hole = [&](T v) {
      return options.zero_is_hole ? !has_depth(v) : !std::isfinite(v);
    };
    double fill = options.hole_fill;
    if (fill < 0) {
      double farthest = -std::numeric_limits<double>::infinity();
      for (index_t y = 0; y < h; ++y)
        for (index_t x = 0; x < w; ++x)
          if (!is_hole(in(x, y))) farthest = std::max(farthest, double(in(x, y)));
      fill = std::isfinite(farthest) ? farthest + 1.0 : 1.0;
    }
    for (index_t y = 0; y < h; ++y)
      for (index_t x = 0; x < w; ++x) {
        const T v = in(x, y);
        work(y, x) = is_hole(v) ? static_cast<float>(fill) : static_cast<float>(v);
      }
  } else {
    work = in.map().template cast<float>();
  }
  if (options.sigma > 0) {
    image<float> smoothed(h, w);
    gaussian_blur(view(std::as_const(work)), view(smoothed), options.sigma);
    work.swap(smoothed);
  }
  std::vector<float> gx(n), gy(n);
  sobel(work, image_view<float>(gx.data(), w, h), image_view<float>(gy.data(), w, h),
        sobel_border::replicate);
  std::vector<float> mag(padded, 0.0f);
  detail::canny_magnitude(gx.data(), gy.data(), w, h, options.l2_gradient, mag.data());
  const auto lo = static_cast<float>(options.l2_gradient ? low * low : low);
  const auto hi = static_cast<float>(options.l2_gradient ? high * high : high);
  detail::canny_suppress_and_link(gx.data(), gy.data(), mag.data(), w, h, lo, hi, edges);
}

/// Convenience: the edge map as a new image.
template <image_like In>
[[nodiscard]] image<std::uint8_t> canny(const In& input, const canny_options& options = {}) {
  const auto in = as_const_view(input);
  image<std::uint8_t> edges(in.height(), in.width());
  canny(in, view(edges), options);
  return edges;
}

}  // namespace articulate
