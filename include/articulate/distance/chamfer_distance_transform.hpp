#pragma once
// Distance transforms of cost images with a non-squared metric (eq. 3.4):
//
//   F(y) = min_x ||x - y|| + f(x)
//
// used to turn the skin score -alpha log P_skin into a smooth basin for the
// Levenberg-Marquardt tracker of sec. 3.2.3 (thesis Fig. 3.5). A binary feature map is
// the special case f = 0 on features, +infinity elsewhere.
//
// Metrics, all computed by one forward and one backward raster pass over a padded copy
// (Borgefors' two-pass chamfer algorithm, which is exact for the mask's own path metric):
//   l1              city block |dx| + |dy|: EXACT (4-neighbour steps of cost 1);
//   chamfer_3_4     steps 1 (axial) and 4/3 (diagonal);
//   chamfer_5_7_11  steps 1, 7/5 and 11/5 (knight's move).
// Axial distances are exact for every metric. Relative to the Euclidean distance, for
// every displacement (worked out from the mask: for 0 <= dy <= dx the 3-4 distance is
// dx + dy/3, the 5-7-11 distance dx + dy/5 for dy <= dx/2 and (4 dx + 3 dy)/5 above):
//   chamfer_3_4:    0.94281 ||d|| <= d_3_4 <= 1.05409 ||d||  (-5.72% .. +5.41%)
//   chamfer_5_7_11: 0.98387 ||d|| <= d_5_7_11 <= 1.01980 ||d||  (-1.61% .. +1.98%)
//   l1:             ||d|| <= d_1 <= 1.41422 ||d||
// and, for a cost image with f >= 0, the same factors bound F against the exact
// Euclidean F (metric_bounds() returns them; the tests check them).
//
// d_thresh (eq. 5.6) truncates in the final store: min(F, d_thresh) at no extra cost.
// +infinity costs never win; NaN costs are treated as +infinity. Allocates one padded
// float copy of the image per call; works on strided views; out may alias cost.

#include <articulate/core/error.hpp>
#include <articulate/core/image.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string_view>
#include <vector>

namespace articulate {

/// The path metric of a cost-image distance transform.
enum class chamfer_metric {
  l1,             ///< exact city-block distance
  chamfer_3_4,    ///< 3x3 mask, axial 1, diagonal 4/3
  chamfer_5_7_11  ///< 5x5 mask, axial 1, diagonal 7/5, knight 11/5 (closest to Euclidean)
};

/// chamfer distance / Euclidean distance lies in [lower, upper] for every displacement.
struct metric_bounds_t {
  double lower;
  double upper;
};

/// Tight ratio bounds of a metric against the Euclidean distance (see the header comment).
[[nodiscard]] inline metric_bounds_t metric_bounds(chamfer_metric metric) noexcept {
  switch (metric) {
    case chamfer_metric::l1:
      return {1.0, std::sqrt(2.0)};
    case chamfer_metric::chamfer_3_4:
      // min at the diagonal (4/3)/sqrt(2); max at dy/dx = 1/3: sqrt(1 + 1/9).
      return {4.0 / (3.0 * std::sqrt(2.0)), std::sqrt(10.0 / 9.0)};
    case chamfer_metric::chamfer_5_7_11:
      // min at dy/dx = 1/2: 1.1 / sqrt(1.25); max at dy/dx = 1/5: sqrt(1.04).
      return {1.1 / std::sqrt(1.25), std::sqrt(1.04)};
  }
  return {1.0, 1.0};
}

/// Options of cost_distance_transform. Default: the 5-7-11 chamfer approximation of the
/// Euclidean metric of eq. 3.4, no truncation.
struct cost_transform_options {
  /// The step metric: default chamfer_5_7_11 (within about 2% of Euclidean, see above).
  chamfer_metric metric = chamfer_metric::chamfer_5_7_11;
  /// Outputs are min(F, d_thresh) (eq. 5.6): in the cost image's unit, default +infinity
  /// (no truncation), range [0, inf].
  float d_thresh = std::numeric_limits<float>::infinity();
};

namespace detail {

// One raster sweep (forward when Dir = +1, backward when Dir = -1) over the padded
// buffer `b` of `pw` columns and `ph` rows with `pad` rows/columns of +infinity around
// the interior. The terms from the previous rows are vectorisable and done first for the
// whole row; the same-row term is a sequential scan.
template <int Dir>
void chamfer_sweep(float* b, index_t pw, index_t ph, index_t pad, chamfer_metric metric,
                   std::vector<float>& tmp) {
  float a = 1.0f, diag = 0.0f, knight = 0.0f;
  if (metric == chamfer_metric::chamfer_3_4) diag = 4.0f / 3.0f;
  if (metric == chamfer_metric::chamfer_5_7_11) {
    diag = 1.4f;
    knight = 2.2f;
  }
  const index_t x0 = pad, x1 = pw - pad;  // interior columns [x0, x1)
  float* t = tmp.data();
  for (index_t i = 0; i < ph - 2 * pad; ++i) {
    const index_t y = Dir > 0 ? pad + i : ph - 1 - pad - i;
    float* cur = b + y * pw;
    const float* p1 = cur - Dir * pw;  // previous row in sweep order
    if (metric == chamfer_metric::l1) {
      for (index_t x = x0; x < x1; ++x) t[x] = std::min(cur[x], p1[x] + a);
    } else {
      for (index_t x = x0; x < x1; ++x) {
        const float m = std::min(p1[x] + a, std::min(p1[x - 1], p1[x + 1]) + diag);
        t[x] = std::min(cur[x], m);
      }
      if (metric == chamfer_metric::chamfer_5_7_11) {
        const float* p2 = cur - 2 * Dir * pw;
        for (index_t x = x0; x < x1; ++x) {
          const float m =
              std::min(std::min(p2[x - 1], p2[x + 1]), std::min(p1[x - 2], p1[x + 2])) + knight;
          t[x] = std::min(t[x], m);
        }
      }
    }
    // Same-row term: left neighbour going forward, right neighbour going backward.
    if constexpr (Dir > 0) {
      float left = cur[x0 - 1];
      for (index_t x = x0; x < x1; ++x) {
        left = std::min(t[x], left + a);
        cur[x] = left;
      }
    } else {
      float right = cur[x1];
      for (index_t x = x1 - 1; x >= x0; --x) {
        right = std::min(t[x], right + a);
        cur[x] = right;
      }
    }
  }
}

}  // namespace detail

/// F(y) = min_x d(x, y) + cost(x) for the metric d of `options` (eq. 3.4), truncated at
/// options.d_thresh, into `out` (same size as `cost`; may be the same memory).
inline void cost_distance_transform(image_view<const float> cost, image_view<float> out,
                                    const cost_transform_options& options = {}) {
  constexpr std::string_view where = "articulate::cost_distance_transform";
  require_non_empty(cost, where, "cost");
  require_same_size(cost, image_view<const float>(out), where, "out");
  require(!std::isnan(options.d_thresh) && options.d_thresh >= 0.0f, where, "d_thresh",
          "must be >= 0", options.d_thresh);
  require(options.metric == chamfer_metric::l1 || options.metric == chamfer_metric::chamfer_3_4 ||
              options.metric == chamfer_metric::chamfer_5_7_11,
          where, "metric", "must be a chamfer_metric enumerator", static_cast<int>(options.metric));
  constexpr float inf = std::numeric_limits<float>::infinity();
  const index_t pad = options.metric == chamfer_metric::chamfer_5_7_11 ? 2 : 1;
  const index_t w = cost.width(), h = cost.height();
  const index_t pw = w + 2 * pad, ph = h + 2 * pad;
  std::vector<float> b(static_cast<std::size_t>(pw * ph), inf);
  std::vector<float> tmp(static_cast<std::size_t>(pw), inf);
  for (index_t y = 0; y < h; ++y) {
    const float* in = cost.row(y);
    float* dst = b.data() + (y + pad) * pw + pad;
    for (index_t x = 0; x < w; ++x) dst[x] = std::isnan(in[x]) ? inf : in[x];
  }
  detail::chamfer_sweep<+1>(b.data(), pw, ph, pad, options.metric, tmp);
  detail::chamfer_sweep<-1>(b.data(), pw, ph, pad, options.metric, tmp);
  const float cap = options.d_thresh;
  for (index_t y = 0; y < h; ++y) {
    const float* src = b.data() + (y + pad) * pw + pad;
    float* o = out.row(y);
    for (index_t x = 0; x < w; ++x) o[x] = std::min(src[x], cap);
  }
}

/// Convenience: the transform as a new image.
[[nodiscard]] inline image<float> cost_distance_transform(
    image_view<const float> cost, const cost_transform_options& options = {}) {
  image<float> out(cost.height(), cost.width());
  cost_distance_transform(cost, view(out), options);
  return out;
}

}  // namespace articulate
