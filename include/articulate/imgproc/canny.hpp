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
// 8-bit input without smoothing runs entirely in exact integer arithmetic (int16
// gradients, int32 magnitudes), like cv::Canny; everything else in float.
// Allocates the gradient, magnitude and label buffers (about 9 bytes per pixel for
// 8-bit input). Edge pixels are 255 in `edges`, all others 0.

#include <articulate/core/coordinates.hpp>
#include <articulate/core/error.hpp>
#include <articulate/core/image.hpp>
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
      // Buffers are left uninitialised (every element is written before it is read,
      // except the magnitude's border, zeroed below): no memset of ~2 MB per VGA frame.
      const std::unique_ptr<std::int16_t[]> gx(new std::int16_t[n]), gy(new std::int16_t[n]);
      sobel(in, image_view<std::int16_t>(gx.get(), w, h), image_view<std::int16_t>(gy.get(), w, h));
      const std::unique_ptr<std::int32_t[]> mag(new std::int32_t[padded]);
      detail::zero_border(mag.get(), w, h);
      detail::canny_magnitude(gx.get(), gy.get(), w, h, options.l2_gradient, mag.get());
      const auto to_int = [](double t) {
        return static_cast<std::int32_t>(std::min(std::floor(t), 2147483647.0));
      };
      const std::int32_t lo = to_int(options.l2_gradient ? low * low : low);
      const std::int32_t hi = to_int(options.l2_gradient ? high * high : high);
      detail::canny_suppress_and_link(gx.get(), gy.get(), mag.get(), w, h, lo, hi, edges);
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
  sobel(work, image_view<float>(gx.data(), w, h), image_view<float>(gy.data(), w, h));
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
