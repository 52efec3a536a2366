#pragma once
// 3x3 Sobel derivatives and gradient magnitude, on 8-bit or float images.
//
//   Sx = [-1 0 1; -2 0 2; -1 0 1],  Sy = Sx^T  (x to the right, y down)
//
// computed separably: a vertical [1 2 1] smoothing and [-1 0 1] difference per row,
// then the horizontal pass. Borders use reflect-101 (border.hpp) by default, like
// cv::Sobel; sobel_border::replicate repeats the edge pixel instead, as cv::Canny does
// for its own derivatives (canny.hpp uses it so that its edge maps equal cv::Canny's).
// Used by Canny, the steered-edge feature of eq. 5.7, and the depth-edge weights
// w_i = 1 / (1 + alpha |Sobel(depth)|_i) of sec. 7.3.1 (eq. 7.6).
//
// Gain: on a ramp of slope s per pixel |S| = 8 s; next to a step of height h, |S| = 4 h.
// Outputs go into caller-provided views of the input's size; nothing is allocated
// but two row buffers. Works on any view (strided, sub-views). NaN input pixels give
// NaN responses around them (Canny fills depth holes first, see canny.hpp).
//
// Two output depths: float (any numeric input), and int16 for 8-bit input, which is
// exact (|S| <= 4 * 255) and is what Canny uses on 8-bit images. The inner loops are
// branch-free over contiguous rows so GCC vectorises them at -O3.

#include <articulate/core/error.hpp>
#include <articulate/core/image.hpp>
#include <articulate/core/simd_dispatch.hpp>
#include <articulate/imgproc/border.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <vector>

namespace articulate {

/// How the 3x3 Sobel window reads pixels outside the image.
enum class sobel_border {
  reflect101,  ///< ... 2 1 | 0 1 2 ...: OpenCV's default (cv::Sobel); the default here
  replicate    ///< ... 0 0 | 0 1 2 ...: the edge pixel repeated (cv::Canny's derivatives)
};

namespace detail {

// One output row y of the Sobel responses. `s` and `d` are scratch rows of w + 2
// elements (one of border each side). Work = type of the intermediate row sums
// (int16 is exact for 8-bit input).
template <class Work, class T, class Out>
ARTICULATE_ALWAYS_INLINE void sobel_row(image_view<const T> in, index_t y, Work* s, Work* d,
                                        Out* ox, Out* oy,
                                        sobel_border border = sobel_border::reflect101) {
  const index_t w = in.width(), h = in.height();
  const bool rep = border == sobel_border::replicate;
  ++s;
  ++d;
  const T* above = in.row(rep ? std::max<index_t>(y - 1, 0) : reflect101(y - 1, h));
  const T* centre = in.row(y);
  const T* below = in.row(rep ? std::min<index_t>(y + 1, h - 1) : reflect101(y + 1, h));
  for (index_t x = 0; x < w; ++x) {
    const Work a = static_cast<Work>(above[x]), c = static_cast<Work>(centre[x]),
               b = static_cast<Work>(below[x]);
    s[x] = static_cast<Work>(a + c + c + b);
    d[x] = static_cast<Work>(b - a);
  }
  const index_t left = rep ? 0 : reflect101(-1, w), right = rep ? w - 1 : reflect101(w, w);
  s[-1] = s[left];
  d[-1] = d[left];
  s[w] = s[right];
  d[w] = d[right];
  for (index_t x = 0; x < w; ++x) {
    ox[x] = static_cast<Out>(s[x + 1] - s[x - 1]);
    oy[x] = static_cast<Out>(d[x - 1] + d[x] + d[x] + d[x + 1]);
  }
}

template <class Work, class T, class Out>
void sobel_kernel(image_view<const T> in, image_view<Out> gx, image_view<Out> gy,
                  sobel_border border) {
  const auto n = static_cast<std::size_t>(in.width() + 2);
  std::vector<Work> smooth(n), diff(n);
  for (index_t y = 0; y < in.height(); ++y)
    sobel_row(in, y, smooth.data(), diff.data(), gx.row(y), gy.row(y), border);
}

}  // namespace detail

/// Sobel x and y responses of `input` (an image or view of numbers) into `gx` and `gy`
/// (same size as the input). Output pixels are float, or int16 for 8-bit input (exact).
/// `border`: how pixels outside the image are read (default reflect-101).
template <image_like Input, class Out>
  requires std::is_same_v<Out, float> || std::is_same_v<Out, std::int16_t>
void sobel(const Input& input, image_view<Out> gx, image_view<Out> gy,
           sobel_border border = sobel_border::reflect101) {
  using T = pixel_type_t<Input>;
  const image_view<const T> in = as_const_view(input);
  static_assert(std::is_arithmetic_v<T>, "sobel: pixels must be numbers");
  static_assert(std::is_same_v<Out, float> || std::is_same_v<T, std::uint8_t>,
                "sobel: int16 outputs are only exact for 8-bit input");
  constexpr std::string_view where = "articulate::sobel";
  require_non_empty(in, where, "in");
  require_same_size(in, image_view<const Out>(gx), where, "gx");
  require_same_size(in, image_view<const Out>(gy), where, "gy");
  if constexpr (std::is_same_v<T, std::uint8_t>) {
    detail::sobel_kernel<std::int16_t>(in, gx, gy, border);
  } else {
    detail::sobel_kernel<float>(in, gx, gy, border);
  }
}

/// Overload for owning output images.
template <image_like Input, class Out>
void sobel(const Input& input, image<Out>& gx, image<Out>& gy,
           sobel_border border = sobel_border::reflect101) {
  sobel(input, view(gx), view(gy), border);
}

/// Gradient magnitude sqrt(Sx^2 + Sy^2) of `input` into `magnitude` (same size).
template <image_like Input>
void sobel_magnitude(const Input& input, image_view<float> magnitude) {
  const auto in = as_const_view(input);
  constexpr std::string_view where = "articulate::sobel_magnitude";
  require_non_empty(in, where, "in");
  require_same_size(in, image_view<const float>(magnitude), where, "magnitude");
  image<float> gx(in.height(), in.width()), gy(in.height(), in.width());
  sobel(in, view(gx), view(gy));
  // std::sqrt, not Eigen's array sqrt: with EIGEN_FAST_MATH (its default) Eigen 3.4
  // computes float square roots from the CPU's approximate rsqrt, whose last bits
  // differ between CPU models (even sqrt(16) need not come out as 4); the depth-edge
  // weights of the range tracker must be the same on every machine.
  for (index_t y = 0; y < in.height(); ++y) {
    float* out = magnitude.row(y);
    for (index_t x = 0; x < in.width(); ++x)
      out[x] = std::sqrt(gx(y, x) * gx(y, x) + gy(y, x) * gy(y, x));
  }
}

/// Convenience: the gradient magnitude as a new image.
template <image_like Input>
[[nodiscard]] image<float> sobel_magnitude(const Input& input) {
  const auto in = as_const_view(input);
  image<float> magnitude(in.height(), in.width());
  sobel_magnitude(in, view(magnitude));
  return magnitude;
}

}  // namespace articulate
