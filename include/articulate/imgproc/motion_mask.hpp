#pragma once
// Frame-differencing motion mask of eq. 4.10 (sec. 4.7.2):
//   F_n = D(I_n, I_{n-1}, sigma_TH)  AND  D(I_n, I_{n-L}, sigma_TH),
// where D marks the pixels whose difference exceeds the threshold. A pixel is in the
// mask only when it differs from both earlier frames, which suppresses the "ghost"
// a moving object leaves where it was in frame n-1 (the thesis typically uses L = 1;
// the caller passes the frame n-L it wants). Rectangle occupancies of the mask
// (integral_image.hpp) give P_limb of sec. 4.7.2.
//
// Pixels: numbers (grey levels, or depth in metres) or rgb8, where the difference is
// the largest absolute channel difference. For floating-point frames a NaN in any of
// the three frames compares false, so a pixel without a measurement never moves.
// Output: 255 in the mask, 0 elsewhere. No allocation.

#include <articulate/core/error.hpp>
#include <articulate/core/image.hpp>
#include <articulate/imgproc/colour.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <type_traits>

namespace articulate {

namespace detail {
template <class T>
double frame_difference(const T& a, const T& b) noexcept {
  if constexpr (std::is_same_v<T, rgb8>) {
    return double(std::max({std::abs(int(a.r) - int(b.r)), std::abs(int(a.g) - int(b.g)),
                            std::abs(int(a.b) - int(b.b))}));
  } else {
    return std::abs(double(a) - double(b));
  }
}
}  // namespace detail

/// Writes F_n of eq. 4.10 into `out_mask`: 255 where |I_n - I_{n-1}| > threshold and
/// |I_n - I_{n-L}| > threshold, else 0. All frames and the mask must have one size;
/// threshold must be finite and >= 0.
template <image_like Frame, image_like FrameA, image_like FrameB>
void motion_mask(const Frame& frame_n, const FrameA& frame_n_minus_1, const FrameB& frame_n_minus_L,
                 double threshold, image_view<std::uint8_t> out_mask) {
  using T = pixel_type_t<Frame>;
  static_assert(std::is_same_v<T, pixel_type_t<FrameA>> && std::is_same_v<T, pixel_type_t<FrameB>>,
                "motion_mask: the three frames must have the same pixel type");
  static_assert(std::is_arithmetic_v<T> || std::is_same_v<T, rgb8>,
                "motion_mask: pixels must be numbers or rgb8");
  const image_view<const T> a = as_const_view(frame_n), b = as_const_view(frame_n_minus_1),
                            c = as_const_view(frame_n_minus_L);
  constexpr std::string_view where = "articulate::motion_mask";
  require_non_empty(a, where, "frame_n");
  require_same_size(a, b, where, "frame_n_minus_1");
  require_same_size(a, c, where, "frame_n_minus_L");
  require_same_size(a, image_view<const std::uint8_t>(out_mask), where, "out_mask");
  require_finite(threshold, where, "threshold");
  require(threshold >= 0, where, "threshold", "must be >= 0", threshold);
  for (index_t y = 0; y < a.height(); ++y) {
    const T* pa = a.row(y);
    const T* pb = b.row(y);
    const T* pc = c.row(y);
    std::uint8_t* out = out_mask.row(y);
    for (index_t x = 0; x < a.width(); ++x) {
      const bool moved = detail::frame_difference(pa[x], pb[x]) > threshold &&
                         detail::frame_difference(pa[x], pc[x]) > threshold;
      out[x] = static_cast<std::uint8_t>(moved ? 255 : 0);
    }
  }
}

/// Convenience: the mask as a new image.
template <image_like Frame, image_like FrameA, image_like FrameB>
[[nodiscard]] image<std::uint8_t> motion_mask(const Frame& frame_n, const FrameA& frame_n_minus_1,
                                              const FrameB& frame_n_minus_L, double threshold) {
  const auto in = as_const_view(frame_n);
  image<std::uint8_t> out(in.height(), in.width());
  motion_mask(frame_n, frame_n_minus_1, frame_n_minus_L, threshold, view(out));
  return out;
}

}  // namespace articulate
