#pragma once
// -log likelihood images with a floor, for the skin term of eq. 3.1,
//   lambda * sum_{x in SP} -log P_skin(R(theta) x + t),
// where a pixel of zero likelihood (the 40% zeroed by skin.hpp, or a colour never seen
// in the face) would give log 0 = -inf: every likelihood is first raised to `floor`,
// so the cost is at most -log(floor) and the sums of eq. 3.1 stay finite. NaN, infinite and
// negative likelihoods read as the floor.

#include <articulate/core/error.hpp>
#include <articulate/core/image.hpp>

#include <cmath>
#include <limits>

namespace articulate {

/// out = -log(max(likelihood, floor)) per pixel (out may be the input view).
/// Throws unless floor is finite and > 0. Non-finite likelihoods read as floor.
inline void neg_log_likelihood(image_view<const float> likelihood, image_view<float> out,
                               float floor) {
  constexpr std::string_view where = "articulate::neg_log_likelihood";
  require_non_empty(likelihood, where, "likelihood");
  require_same_size(likelihood, image_view<const float>(out), where, "out");
  require(std::isfinite(floor) && floor > 0, where, "floor", "must be finite and > 0", floor);
  constexpr float max_finite = std::numeric_limits<float>::max();
  for (index_t y = 0; y < likelihood.height(); ++y) {
    const float* src = likelihood.row(y);
    float* dst = out.row(y);
    for (index_t x = 0; x < likelihood.width(); ++x) {
      const float v = src[x];
      // !(v > floor) also catches NaN; +inf would give a -inf cost, so it reads as floor too.
      dst[x] = -std::log(v > floor && v <= max_finite ? v : floor);
    }
  }
}

/// Convenience: the cost image as a new image.
[[nodiscard]] inline image<float> neg_log_likelihood(image_view<const float> likelihood,
                                                     float floor) {
  image<float> out(likelihood.height(), likelihood.width());
  neg_log_likelihood(likelihood, view(out), floor);
  return out;
}

}  // namespace articulate
