#pragma once
// Exact Euclidean distance transform of a binary feature map, with the nearest-feature
// map: D_dist of eq. 3.3 and 5.6 and P_dist of eq. 5.7 (the closest Canny edge pixel,
// whose Sobel response the steered-edge feature reads).
//
// Algorithm: the separable lower-envelope method of Felzenszwalb and Huttenlocher
// (thesis ref. [26]) specialised to a binary input, in exact integer arithmetic:
//  1. per column, the row of the nearest feature above and then below each pixel, by
//     a forward and a backward sweep over whole ROWS (contiguous, vectorisable);
//  2. per row, right after that row's backward sweep (still in cache), the lower
//     envelope of the parabolas g(q)^2 + (p - q)^2, g(q) being the column distance.
// Envelope breakpoints are compared as exact rationals (64-bit cross products), so
// there is no division and no rounding: the squared distances are exact integers
// (stored as float, exact below 2^24, i.e. for any image up to 2896 x 2896; larger
// distances are rounded once, at the store). Images up to 23170 pixels on a side.
//
// A pixel != 0 is a feature (NaN counts as a feature). With no feature at all, every
// distance is +infinity and every nearest index is -1. `nearest` holds the linear index
// y * width + x of a nearest feature (ties: any one of them).
//
// Output policies (distance_output) transform the squared distance in the same store,
// so the Euclidean distance or the truncation min(D, d_thresh) of eq. 5.6 cost nothing
// extra. Allocates one int32 width*height buffer and a few row buffers per call.

#include <articulate/core/coordinates.hpp>
#include <articulate/core/error.hpp>
#include <articulate/core/image.hpp>
#include <articulate/core/simd_dispatch.hpp>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <type_traits>

namespace articulate {

/// What a distance transform stores per pixel, given the exact squared distance d2
/// (+infinity when there is no feature). Applied in the final store, so it is free.
template <class P>
concept distance_output =
    std::is_nothrow_copy_constructible_v<P> && requires(const P& p, float d2) {
      { p(d2) } -> std::convertible_to<float>;
    };

/// Stores the squared Euclidean distance (the default; exact integers).
struct squared_output {
  [[nodiscard]] float operator()(float d2) const noexcept { return d2; }
};
/// Stores the Euclidean distance sqrt(d2).
struct euclidean_output {
  [[nodiscard]] float operator()(float d2) const noexcept { return std::sqrt(d2); }
};
/// Stores min(sqrt(d2), d_thresh): the truncated edge distance of eq. 5.6.
struct truncated_output {
  float d_thresh = std::numeric_limits<float>::infinity();  ///< pixels; default: no truncation
  [[nodiscard]] float operator()(float d2) const noexcept {
    return std::min(std::sqrt(d2), d_thresh);
  }
};
/// Stores min(d2, d_thresh^2): eq. 5.6 in squared units, without a square root.
struct truncated_squared_output {
  float d_thresh = std::numeric_limits<float>::infinity();  ///< pixels; default: no truncation
  [[nodiscard]] float operator()(float d2) const noexcept {
    return std::min(d2, d_thresh * d_thresh);
  }
};

static_assert(distance_output<squared_output>);
static_assert(distance_output<euclidean_output>);
static_assert(distance_output<truncated_output>);
static_assert(distance_output<truncated_squared_output>);
static_assert(!distance_output<int*>);
namespace detail {
struct void_output_check {
  void operator()(float) const noexcept {}
};
}  // namespace detail
static_assert(!distance_output<detail::void_output_check>);  // must return a distance

namespace detail {

template <class T>
std::unique_ptr<T[]> uninitialised_buffer(index_t n) {
  return std::unique_ptr<T[]>(new T[static_cast<std::size_t>(n > 0 ? n : 1)]);
}

template <class P>
void validate_output_policy(const P& policy, std::string_view where) {
  if constexpr (std::is_same_v<P, truncated_output> ||
                std::is_same_v<P, truncated_squared_output>) {
    require(!std::isnan(policy.d_thresh) && policy.d_thresh >= 0.0f, where, "d_thresh",
            "must be >= 0", policy.d_thresh);
  }
}

// One row's lower envelope under construction. The stack holds each parabola's column
// q and h(q) = g(q)^2 + q^2 (two int32 arrays, entries 0..k); the breakpoint where
// entry j starts to be lowest is zn / zd = (h_j - h_(j-1)) / (2 (q_j - q_(j-1))), never
// stored: the top's (q, h, zn, zd) live in registers and a pop recomputes the new top's
// from the two entries below. Entry -1 is (q_0, h_0 + 1), so entry 0's breakpoint is
// -1 / 0, the sentinel -infinity for which the pop test always fails; entry -2 exists
// so that the select-based first pop may read below entry 0.
struct envelope_lane {
  std::int32_t* sq = nullptr;
  std::int32_t* sh = nullptr;
  index_t k = 0;
  std::int32_t q = 0, h = 0, zn = -1, zd = 0;  // the top
  const std::int32_t* g2 = nullptr;
};

// True when the top (starting at zn / zd) is hidden by a new parabola whose breakpoint
// with it is num / den: the new breakpoint is at or left of the top's own one. |zn|,
// |num| < 2^30 and zd, den < 2^16, so the cross products are exact in int64.
ARTICULATE_ALWAYS_INLINE bool envelope_hides(std::int32_t zn, std::int32_t zd, std::int32_t num,
                                             std::int32_t den) noexcept {
  return static_cast<std::int64_t>(num) * zd <= static_cast<std::int64_t>(zn) * den;
}

// Pushes column qq with h(qq) = hq onto the envelope, popping the parabolas it hides.
// The first pop is a select rather than a branch: whether a new parabola hides the top
// one (none or exactly one pop) is close to a coin flip on natural images, so a branch
// would mispredict often; second and later pops are rare and take a branch.
ARTICULATE_ALWAYS_INLINE void envelope_push(envelope_lane& L, std::int32_t qq,
                                            std::int32_t hq) noexcept {
  std::int32_t num = hq - L.h, den = 2 * (qq - L.q);
  {
    const std::int32_t uq = L.sq[L.k - 1], uh = L.sh[L.k - 1];
    const std::int32_t vq = L.sq[L.k - 2], vh = L.sh[L.k - 2];
    const bool pop = envelope_hides(L.zn, L.zd, num, den);
    L.k -= pop ? 1 : 0;
    L.zn = pop ? uh - vh : L.zn;
    L.zd = pop ? 2 * (uq - vq) : L.zd;
    L.q = pop ? uq : L.q;
    L.h = pop ? uh : L.h;
    num = hq - L.h;
    den = 2 * (qq - L.q);
  }
  while (envelope_hides(L.zn, L.zd, num, den)) {
    --L.k;
    L.q = L.sq[L.k];
    L.h = L.sh[L.k];
    L.zn = L.h - L.sh[L.k - 1];
    L.zd = 2 * (L.q - L.sq[L.k - 1]);
    num = hq - L.h;
    den = 2 * (qq - L.q);
  }
  ++L.k;
  L.sq[L.k] = qq;
  L.sh[L.k] = hq;
  L.q = qq;
  L.h = hq;
  L.zn = num;
  L.zd = den;
}

template <bool WithNearest, class T, class Output>
ARTICULATE_ALWAYS_INLINE void edt_binary_body(image_view<const T> features, image_view<float> out,
                                              image_view<std::int32_t> nearest,
                                              const Output& output) {
  const index_t w = features.width(), h = features.height();
  // Row of the nearest feature above (pass 1) for every pixel; "none" is a large
  // negative row so that y - up is huge but stays exact (in int32 and in float). It is
  // parked in the output itself (the nearest map when there is one, else the distance
  // image: rows are < 2^24, exact as floats), so pass 1 allocates nothing and the lines
  // it touches are the ones the final store writes anyway.
  constexpr std::int32_t none_above = -(1 << 30);
  constexpr std::int32_t none_below = (1 << 30);
  using park_t = std::conditional_t<WithNearest, std::int32_t, float>;
  auto park_row = [&](index_t y) -> park_t* {
    if constexpr (WithNearest)
      return nearest.row(y);
    else
      return out.row(y);
  };
  {
    // Distinct rows never overlap; saying so (restrict) lets the compiler vectorise
    // although an 8-bit mask could alias anything.
    const park_t* prev = nullptr;
    for (index_t y = 0; y < h; ++y) {
      const T* ARTICULATE_RESTRICT in = features.row(y);
      park_t* ARTICULATE_RESTRICT cur = park_row(y);
      const park_t* ARTICULATE_RESTRICT before = prev;
      const auto yy = static_cast<park_t>(y);
      if (before == nullptr) {
        for (index_t x = 0; x < w; ++x)
          cur[x] = in[x] != T{} ? yy : static_cast<park_t>(none_above);
      } else {
        for (index_t x = 0; x < w; ++x) {
          const park_t carried = before[x];  // loaded unconditionally: a blend, not a branch
          cur[x] = in[x] != T{} ? yy : carried;
        }
      }
      prev = cur;
    }
  }
  bool any_feature = false;
  {
    const park_t* last = park_row(h - 1);
    for (index_t x = 0; x < w; ++x) any_feature |= last[x] >= park_t{0};
  }
  if (!any_feature) {
    const float none = output(std::numeric_limits<float>::infinity());
    for (index_t y = 0; y < h; ++y) {
      std::fill(out.row(y), out.row(y) + w, none);
      if constexpr (WithNearest) std::fill(nearest.row(y), nearest.row(y) + w, std::int32_t{-1});
    }
    return;
  }
  // Rows are finished in pairs: the envelope of a row is one long dependency chain
  // (each parabola's pop test needs the previous one's outcome), so the two rows' chains
  // are interleaved column by column to overlap their latencies.
  constexpr index_t lanes = 2;
  auto below = uninitialised_buffer<std::int32_t>(w);  // nearest feature row at or below
  std::fill(below.get(), below.get() + w, none_below);
  auto g2 = uninitialised_buffer<std::int32_t>(lanes * w);        // f(q) + q^2 of column q
  auto src_rows = uninitialised_buffer<std::int32_t>(lanes * w);  // row of q's nearest feature
  auto stacks = uninitialised_buffer<std::int32_t>(2 * lanes * (w + 2));  // envelopes, from [2]
  auto owner = uninitialised_buffer<std::int32_t>(w);       // first envelope index owning p
  auto starts = uninitialised_buffer<std::int32_t>(w + 4);  // first pixel of each parabola
  auto iv = uninitialised_buffer<std::int32_t>(WithNearest ? w : 1);  // its nearest index
  // Pass 1b for row y: merge with the nearest feature below; h(q) = g(q)^2 + q^2 (int32:
  // the sides are limited to 23170 so that h < 2^30). Columns without any feature get
  // h = 0 and an out-of-range source row, and are skipped by the envelope.
  const auto column_pass = [&](index_t y, std::int32_t* ARTICULATE_RESTRICT src,
                               std::int32_t* ARTICULATE_RESTRICT g2_row) {
    const T* ARTICULATE_RESTRICT in = features.row(y);
    const park_t* ARTICULATE_RESTRICT above = park_row(y);
    std::int32_t* ARTICULATE_RESTRICT below_row = below.get();
    const auto yy = static_cast<std::int32_t>(y);
    for (index_t x = 0; x < w; ++x) {
      const std::int32_t b = in[x] != T{} ? yy : below_row[x];
      below_row[x] = b;
      const auto a = static_cast<std::int32_t>(above[x]);
      const std::int32_t r = (b - yy) < (yy - a) ? b : a;
      src[x] = r;
      const std::int32_t g =
          static_cast<std::uint32_t>(r) < static_cast<std::uint32_t>(h) ? r - yy : 0;
      const auto xx = static_cast<std::int32_t>(x);
      g2_row[x] = g * g + xx * xx;
    }
  };
  // A column has a feature in some row iff its source row is in range (in every row).
  const auto has_feature = [&](const std::int32_t* src, index_t q) {
    return static_cast<std::uint32_t>(src[q]) < static_cast<std::uint32_t>(h);
  };
  // Store of row y from its envelope: columns sq[0..k], their h(q) sh[0..k].
  const auto finish_row = [&](index_t y, const std::int32_t* src, const std::int32_t* sq,
                              const std::int32_t* sh, index_t k) {
    float* o = out.row(y);
    std::int32_t* nr = WithNearest ? nearest.row(y) : nullptr;
    // Parabola j owns the pixels p with z_j < p <= z_(j+1), i.e. from
    // start_j = floor(z_j) + 1 on; starts never decrease. Mark each start with its
    // parabola (a later one overwrites an earlier, empty one), then a running maximum
    // gives every pixel its owner without a data-dependent branch.
    std::fill(owner.get(), owner.get() + w, std::int32_t{0});
    // floor(zn / zd), zd > 0: the double quotient is exact enough never to cross an
    // integer (|zn| < 2^30, zd < 2^16), so truncate and correct negatives. Every term
    // fits int32 (|t zd| <= |zn| + zd < 2^31). The quotients are independent: four at a
    // time, so the divisions overlap (they cost more than the rest of the store).
    std::int32_t* ARTICULATE_RESTRICT first = starts.get();
    const auto breakpoint_start = [&](index_t i) {
      const std::int32_t n = sh[i] - sh[i - 1], dd = 2 * (sq[i] - sq[i - 1]);
      auto t = static_cast<std::int32_t>(static_cast<double>(n) / static_cast<double>(dd));
      t -= (t * dd > n) ? 1 : 0;
      first[i] = t + 1;
    };
    index_t j = 1;
#if defined(__GNUC__)
    using vd = detail::vector_of<double, 32>::type;
    using v4 = detail::vector_of<std::int32_t, 16>::type;
    for (; j + 4 <= k + 1; j += 4) {  // the lanes of breakpoint_start, the same operations
      v4 h1, h0, q1, q0;
      std::memcpy(&h1, sh + j, sizeof h1);
      std::memcpy(&h0, sh + j - 1, sizeof h0);
      std::memcpy(&q1, sq + j, sizeof q1);
      std::memcpy(&q0, sq + j - 1, sizeof q0);
      const v4 n = h1 - h0, dd = 2 * (q1 - q0);
      v4 t = __builtin_convertvector(
          __builtin_convertvector(n, vd) / __builtin_convertvector(dd, vd), v4);
      t += (t * dd > n);  // a true comparison is -1
      t += 1;
      std::memcpy(first + j, &t, sizeof t);
    }
#endif
    for (; j <= k; ++j) breakpoint_start(j);
    for (j = 1; j <= k; ++j)
      if (first[j] < w) owner[first[j] < 0 ? 0 : first[j]] = static_cast<std::int32_t>(j);
    if constexpr (WithNearest) {
      for (j = 0; j <= k; ++j)
        iv[j] = static_cast<std::int32_t>(static_cast<index_t>(src[sq[j]]) * w + sq[j]);
    }
    // d^2(p) = (p - v)^2 + g(v)^2 = p (p - 2 v) + h(v), rounded once. Exact in int32:
    // p (p - 2 v) lies in [-v^2, p^2], h(v) < 2^30, and the result in [0, 2^30).
    std::int32_t cur = 0;
    for (index_t p = 0; p < w; ++p) {
      cur = std::max(cur, owner[p]);
      const auto pp = static_cast<std::int32_t>(p);
      const std::int32_t d2 = pp * (pp - 2 * sq[cur]) + sh[cur];
      o[p] = output(static_cast<float>(d2));
      if constexpr (WithNearest) nr[p] = iv[cur];
    }
  };
  index_t q0 = 0;  // the first column with a feature (one exists)
  {
    column_pass(h - 1, src_rows.get(), g2.get());
    while (!has_feature(src_rows.get(), q0)) ++q0;
  }
  // Pass 2, per row: lower envelope of the parabolas h(q) - 2pq (+p^2). Parabolas q < r
  // meet at s = (h(r) - h(q)) / (2 (r - q)), kept as the exact rational zn / zd (see
  // envelope_push). Element 0 is column q0 with the sentinel breakpoint -infinity.
  for (index_t y = h - 1; y >= 0; y -= lanes) {
    const index_t rows = std::min<index_t>(lanes, y + 1);
    envelope_lane lane[lanes];
    for (index_t l = 0; l < rows; ++l) {
      std::int32_t* src = src_rows.get() + l * w;
      std::int32_t* g2_row = g2.get() + l * w;
      if (y != h - 1 || l != 0) column_pass(y - l, src, g2_row);
      envelope_lane& L = lane[l];
      L.g2 = g2_row;
      L.sq = stacks.get() + 2 * l * (w + 2) + 2;
      L.sh = L.sq + (w + 2);
      L.k = 0;
      L.q = static_cast<std::int32_t>(q0);
      L.h = g2_row[q0];
      L.zn = -1;
      L.zd = 0;
      L.sq[0] = L.sq[-1] = L.sq[-2] = L.q;
      L.sh[0] = L.h;
      L.sh[-1] = L.sh[-2] = L.h + 1;
    }
    const std::int32_t* src0 = src_rows.get();
    if (rows == 2) {
      envelope_lane a = lane[0], b = lane[1];
      for (index_t q = q0 + 1; q < w; ++q) {
        if (!has_feature(src0, q)) continue;
        const auto qq = static_cast<std::int32_t>(q);
        envelope_push(a, qq, a.g2[q]);
        envelope_push(b, qq, b.g2[q]);
      }
      lane[0] = a;
      lane[1] = b;
    } else {
      envelope_lane a = lane[0];
      for (index_t q = q0 + 1; q < w; ++q) {
        if (!has_feature(src0, q)) continue;
        envelope_push(a, static_cast<std::int32_t>(q), a.g2[q]);
      }
      lane[0] = a;
    }
    for (index_t l = 0; l < rows; ++l)
      finish_row(y - l, src_rows.get() + l * w, lane[l].sq, lane[l].sh, lane[l].k);
  }
}

// The transform compiled twice, as is and for AVX2 (core/simd_dispatch.hpp; no FMA, so
// the same IEEE operations and the same results), picked at run time.
#if ARTICULATE_AVX2_DISPATCH
template <bool WithNearest, class T, class Output>
ARTICULATE_TARGET_AVX2 void edt_binary_avx2(image_view<const T> features, image_view<float> out,
                                            image_view<std::int32_t> nearest,
                                            const Output& output) {
  edt_binary_body<WithNearest>(features, out, nearest, output);
}
#endif

template <bool WithNearest, class T, class Output>
void edt_binary(image_view<const T> features, image_view<float> out,
                image_view<std::int32_t> nearest, const Output& output) {
#if ARTICULATE_AVX2_DISPATCH
  if (use_avx2()) {
    edt_binary_avx2<WithNearest>(features, out, nearest, output);
    return;
  }
#endif
  edt_binary_body<WithNearest>(features, out, nearest, output);
}

template <class T>
void validate_edt(image_view<const T> features, image_view<const float> distance,
                  std::string_view where) {
  static_assert(std::is_arithmetic_v<T>, "distance transform: mask pixels must be numbers");
  require_non_empty(features, where, "features");
  require(features.width() <= 23170 && features.height() <= 23170, where, "features",
          "must be at most 23170 pixels on a side",
          std::to_string(features.width()) + "x" + std::to_string(features.height()));
  require(features.size() <= std::numeric_limits<std::int32_t>::max(), where, "features",
          "must have fewer than 2^31 pixels", features.size());
  require_same_size(features, distance, where, "squared_distance");
}

}  // namespace detail

/// Euclidean distance transform of the feature map (pixel != 0 is a feature) into
/// `distance`, stored through `output` (default: squared distance). With no feature
/// every stored value is output(+infinity).
template <image_like Mask, distance_output Output = squared_output>
void distance_transform(const Mask& features, image_view<float> distance, Output output = {}) {
  const auto in = as_const_view(features);
  constexpr std::string_view where = "articulate::distance_transform";
  detail::validate_edt(in, image_view<const float>(distance), where);
  detail::validate_output_policy(output, where);
  detail::edt_binary<false>(in, distance, image_view<std::int32_t>(), output);
}

/// As above, and `nearest(x, y)` = y' * width + x' of a nearest feature pixel (x', y'),
/// -1 when there is no feature.
template <image_like Mask, distance_output Output = squared_output>
void distance_transform(const Mask& features, image_view<float> distance,
                        image_view<std::int32_t> nearest, Output output = {}) {
  const auto in = as_const_view(features);
  constexpr std::string_view where = "articulate::distance_transform";
  detail::validate_edt(in, image_view<const float>(distance), where);
  require_same_size(in, image_view<const std::int32_t>(nearest), where, "nearest");
  detail::validate_output_policy(output, where);
  detail::edt_binary<true>(in, distance, nearest, output);
}

/// Exact squared Euclidean distance to the nearest feature (pixel != 0); +infinity
/// everywhere when there is no feature.
template <image_like Mask>
void squared_distance_transform(const Mask& features, image_view<float> squared_distance) {
  distance_transform(features, squared_distance, squared_output{});
}

/// Exact squared distance and the linear index y * width + x of a nearest feature
/// (-1 and +infinity when there is no feature).
template <image_like Mask>
void squared_distance_transform(const Mask& features, image_view<float> squared_distance,
                                image_view<std::int32_t> nearest) {
  distance_transform(features, squared_distance, nearest, squared_output{});
}

/// Squared distances and nearest-feature indices as new images.
struct edt_result {
  image<float> squared_distance;
  image<std::int32_t> nearest;  ///< y * width + x of a nearest feature, -1 if none
};

/// Convenience: the squared distance transform as a new image.
template <image_like Mask>
[[nodiscard]] image<float> squared_distance_transform(const Mask& features) {
  const auto in = as_const_view(features);
  image<float> d(in.height(), in.width());
  squared_distance_transform(in, view(d));
  return d;
}

/// Convenience: squared distances and the nearest-feature map as new images.
template <image_like Mask>
[[nodiscard]] edt_result nearest_feature_transform(const Mask& features) {
  const auto in = as_const_view(features);
  edt_result r{image<float>(in.height(), in.width()), image<std::int32_t>(in.height(), in.width())};
  squared_distance_transform(in, view(r.squared_distance), view(r.nearest));
  return r;
}

/// Column x and row y of a linear nearest index y * width + x. Throws
/// articulate::invalid_argument naming `width` when it is not > 0 and `index` when it is
/// negative (the -1 of a pixel with no feature has no position).
[[nodiscard]] inline point2i nearest_point(std::int32_t index, index_t width) {
  constexpr std::string_view where = "articulate::nearest_point";
  require(width > 0, where, "width", "must be > 0", width);
  require(index >= 0, where, "index", "must be >= 0 (-1 means no feature)", index);
  return point2i(static_cast<index_t>(index) % width, static_cast<index_t>(index) / width);
}

}  // namespace articulate
