#pragma once
// Exact Euclidean distance transform of a binary feature map, with the nearest-feature
// map: D_dist of eq. 3.3 and 5.6 and P_dist of eq. 5.7 (the closest Canny edge pixel,
// whose Sobel response the steered-edge feature reads).
//
// Algorithm: separable, in exact integer arithmetic (thesis ref. [26] for the second
// step's lower envelope):
//  1. per column, the row of the nearest feature above and then below each pixel, by
//     a forward and a backward sweep over whole ROWS (contiguous, vectorisable);
//  2. per row, right after that row's backward sweep (still in cache), the minimum over
//     columns q of g(q)^2 + (p - q)^2, g(q) being the column distance: a vector search
//     of the nearest columns first for blocks of 16 pixels, which ends as soon as no
//     farther column can win, and the lower envelope of the parabolas (Felzenszwalb and
//     Huttenlocher) for blocks whose features are 64 pixels or more away, so the cost
//     stays linear in pixels, sparse features or dense. Envelope breakpoints are compared as exact
//     rationals (64-bit cross products). Nothing is rounded: the squared distances are exact
//     integers (stored as float, exact below 2^24, i.e. for any image up to 2896 x 2896; larger
//     distances are rounded once, at the store). Images up to 23170 pixels on a side.
//
// A pixel != 0 is a feature (NaN counts as a feature). With no feature at all, every
// distance is +infinity and every nearest index is -1. `nearest` holds the linear index
// y * width + x of a nearest feature; of equally near ones, the one in the smallest
// column, then the smallest row (a fixed rule, so the map is reproducible).
//
// Output policies (distance_output) transform the squared distance in the same store,
// so the Euclidean distance or the truncation min(D, d_thresh) of eq. 5.6 cost nothing
// extra. Allocates a few row buffers per call (the first sweep's rows are parked in the
// output).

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
  // Pass 2, per row: D(p) = min_q f(q) + (p - q)^2, f(q) = g(q)^2 the column distance
  // (2^30, "far", for a column without any feature).
  //  - Blocks of 16 pixels search the columns p, p -+ 1, p -+ 2, ... and stop at the
  //    first offset k with k^2 > D of every pixel of the block (no column farther away
  //    can win or tie): whole vectors, no dependency chain, a few offsets on natural edge
  //    maps. The search runs in int16 on f clamped to 16383 and k <= 128, so every sum
  //    fits (<= 32767); it is exact when D < 16383, which the row below guarantees when
  //    its D there was <= 4096 (D(p, y) <= (sqrt(D(p, y + 1)) + 1)^2 = 4225). The search
  //    costs about k / 2 vector tests a block, growing with the distance, the envelope
  //    about a constant a pixel: past some 64 pixels (isolated features) the envelope is
  //    the cheaper.
  //  - Other blocks (distances of 64 pixels or more, and blocks of the first row whose
  //    search did not end) are finished from the row's lower envelope of the parabolas,
  //    built once for the row when first needed, so the cost stays linear in pixels
  //    however sparse the features.
  // Ties: the smallest column q wins (then, within a column, the feature above, from
  // pass 1b), in both methods, so the nearest map does not depend on which one ran.
  constexpr std::int32_t far = 1 << 30;
  constexpr index_t block = 16;
  constexpr std::int16_t clamp16 = 16383;
  constexpr std::int32_t max_offset = 128;     // 128^2 + 16383 = 32767
  constexpr std::int32_t predicted_ok = 4096;  // 64^2: (sqrt(4096) + 1)^2 < 16383
  constexpr index_t pad = max_offset + block;
  const index_t padded = w + 2 * pad;
  auto below = uninitialised_buffer<std::int32_t>(w);  // nearest feature row at or below
  std::fill(below.get(), below.get() + w, none_below);
  auto fbuf = uninitialised_buffer<std::int32_t>(w);         // f(q)
  auto f16buf = uninitialised_buffer<std::int16_t>(padded);  // min(f(q), 16383) at [pad + q]
  std::fill(f16buf.get(), f16buf.get() + padded, clamp16);
  auto ibuf = uninitialised_buffer<std::int32_t>(WithNearest ? w : 1);  // its feature's row
  std::int32_t* const fcol = fbuf.get();
  std::int16_t* const f16 = f16buf.get() + pad;
  std::int32_t* const icol = ibuf.get();
  const index_t blocks = (w + block - 1) / block;
  auto largest_below = uninitialised_buffer<std::int32_t>(blocks);  // max D of the block, row y + 1
  auto stacks = uninitialised_buffer<std::int32_t>(2 * (w + 2));    // the envelope, from [2]
  auto starts = uninitialised_buffer<std::int32_t>(w + 4);          // first pixel of a parabola
  // Pass 1b for row y: merge with the nearest feature below, f(q) and the row of q's
  // nearest feature (out of range where there is none).
  const auto column_pass = [&](index_t y) {
    const T* ARTICULATE_RESTRICT in = features.row(y);
    const park_t* ARTICULATE_RESTRICT above = park_row(y);
    std::int32_t* ARTICULATE_RESTRICT below_row = below.get();
    std::int32_t* ARTICULATE_RESTRICT fr = fcol;
    std::int16_t* ARTICULATE_RESTRICT fr16 = f16;
    std::int32_t* ARTICULATE_RESTRICT ir = icol;
    const auto yy = static_cast<std::int32_t>(y);
    for (index_t x = 0; x < w; ++x) {
      const std::int32_t b = in[x] != T{} ? yy : below_row[x];
      below_row[x] = b;
      const auto a = static_cast<std::int32_t>(above[x]);
      const std::int32_t r = (b - yy) < (yy - a) ? b : a;
      const std::int32_t g = r - yy;
      fr[x] = static_cast<std::uint32_t>(r) < static_cast<std::uint32_t>(h) ? g * g : far;
      if constexpr (WithNearest) ir[x] = r;
    }
    // A loop of its own: with the narrowing store in the loop above, GCC 12 does not
    // always vectorise that loop.
    for (index_t x = 0; x < w; ++x)
      fr16[x] = static_cast<std::int16_t>(std::min<std::int32_t>(fr[x], clamp16));
  };
  // y' w + q of column q's nearest feature (y' < h, and the image has < 2^31 pixels).
  const auto linear_index = [&](index_t q) {
    return static_cast<std::int32_t>(static_cast<index_t>(icol[q]) * w + q);
  };
  // The row's lower envelope of h(q) - 2pq (+p^2), h(q) = f(q) + q^2, over the columns
  // with a feature (q0 the first); parabolas q < r meet at (h(r) - h(q)) / (2 (r - q)),
  // kept as the exact rational zn / zd (see envelope_push). Element 0 has the sentinel
  // breakpoint -infinity. Then start_j = floor(z_j) + 1, the first pixel parabola j owns
  // (it owns z_j < p <= z_(j+1)); starts never decrease.
  index_t q0 = -1;  // the first column with a feature, found with the first row
  index_t env_k = 0;
  const std::int32_t* const sq = stacks.get() + 2;
  const std::int32_t* const sh = sq + (w + 2);
  const auto build_envelope = [&] {
    envelope_lane L;
    L.sq = stacks.get() + 2;
    L.sh = L.sq + (w + 2);
    L.k = 0;
    L.q = static_cast<std::int32_t>(q0);
    L.h = fcol[q0] + L.q * L.q;
    L.sq[0] = L.sq[-1] = L.sq[-2] = L.q;
    L.sh[0] = L.h;
    L.sh[-1] = L.sh[-2] = L.h + 1;
    for (index_t q = q0 + 1; q < w; ++q) {
      if (fcol[q] == far) continue;
      const auto qq = static_cast<std::int32_t>(q);
      envelope_push(L, qq, fcol[q] + qq * qq);
    }
    env_k = L.k;
    // floor(zn / zd), zd > 0: the double quotient is exact enough never to cross an
    // integer (|zn| < 2^30, zd < 2^16), so truncate and correct negatives. Every term
    // fits int32 (|t zd| <= |zn| + zd < 2^31).
    std::int32_t* ARTICULATE_RESTRICT first = starts.get();
    for (index_t j = 1; j <= env_k; ++j) {
      const std::int32_t n = sh[j] - sh[j - 1], dd = 2 * (sq[j] - sq[j - 1]);
      auto t = static_cast<std::int32_t>(static_cast<double>(n) / static_cast<double>(dd));
      t -= (t * dd > n) ? 1 : 0;
      first[j] = t + 1;
    }
  };
  // Pixels [p0, p1) of row y from the envelope; `owner` is the parabola of the previous
  // pixel finished this way in the row (pixels come in increasing order). Returns the
  // largest squared distance.
  const auto finish_from_envelope = [&](float* o, std::int32_t* nr, index_t p0, index_t p1,
                                        index_t& owner) {
    const std::int32_t* first = starts.get();
    std::int32_t largest = 0;
    for (index_t p = p0; p < p1; ++p) {
      while (owner < env_k && first[owner + 1] <= p) ++owner;
      const auto pp = static_cast<std::int32_t>(p);
      // d^2(p) = (p - v)^2 + g(v)^2 = p (p - 2 v) + h(v), exact in int32: p (p - 2 v)
      // lies in [-v^2, p^2], h(v) < 2^30, and the result in [0, 2^30).
      const std::int32_t d2 = pp * (pp - 2 * sq[owner]) + sh[owner];
      largest = std::max(largest, d2);
      o[p] = output(static_cast<float>(d2));
      if constexpr (WithNearest) nr[p] = linear_index(sq[owner]);
    }
    return largest;
  };
  for (index_t y = h - 1; y >= 0; --y) {
    column_pass(y);
    if (q0 < 0) {
      q0 = 0;
      while (fcol[q0] == far) ++q0;
    }
    float* o = out.row(y);
    std::int32_t* nr = WithNearest ? nearest.row(y) : nullptr;
    bool have_envelope = false;
    index_t owner = 0;
    const auto from_envelope = [&](index_t b, index_t p0, index_t n) {
      if (!have_envelope) build_envelope();
      have_envelope = true;
      largest_below[b] = finish_from_envelope(o, nr, p0, p0 + n, owner);
    };
#if defined(__GNUC__)
    using v16 = detail::vector_of<std::int16_t, 2 * block>::type;
    // Passed by reference, not returned: a vector return would change the ABI of the
    // baseline instance.
    const auto load = [](v16& v, const std::int16_t* p) { std::memcpy(&v, p, sizeof v); };
    const auto any = [](const v16& m) {
      std::uint64_t u[sizeof(v16) / 8];
      std::memcpy(u, &m, sizeof m);
      std::uint64_t r = 0;
      for (const std::uint64_t e : u) r |= e;
      return r != 0;
    };
    for (index_t b = 0, p0 = 0; p0 < w; ++b, p0 += block) {
      const index_t n = std::min(block, w - p0);
      if (y != h - 1 && largest_below[b] > predicted_ok) {
        from_envelope(b, p0, n);
        continue;
      }
      v16 best, off{};  // off: the winning column's offset from p
      load(best, f16 + p0);
      if (n < block) {  // lanes past the row: done at once
        v16 lane;
        for (index_t i = 0; i < block; ++i) lane[i] = static_cast<std::int16_t>(i);
        best &= lane < static_cast<std::int16_t>(n);
      }
      // Column p - k is left of every column tried so far: it wins ties; p + k loses them.
      const auto offset = [&](std::int32_t k) {
        const auto kk = static_cast<std::int16_t>(k * k);
        v16 a, c;
        load(a, f16 + p0 - k);
        load(c, f16 + p0 + k);
        a += kk;
        c += kk;
        const v16 ma = a <= best;
        best = (a & ma) | (best & ~ma);
        const v16 mc = c < best;
        best = (c & mc) | (best & ~mc);
        if constexpr (WithNearest) {
          const auto kl = static_cast<std::int16_t>(-k), kr = static_cast<std::int16_t>(k);
          off = (ma & kl) | (off & ~ma);
          off = (mc & kr) | (off & ~mc);
        }
      };
      // Two offsets per test (the test costs as much as an offset); max_offset is even.
      for (std::int32_t k = 1; k < max_offset; k += 2) {
        if (!any(best >= static_cast<std::int16_t>(k * k))) break;
        offset(k);
        offset(k + 1);
      }
      // A lane left at 16383 has no column within 128 (or D >= 16383): not exact in
      // int16. Only in the first row, or where the row below was as far.
      if (any(best >= static_cast<std::int16_t>(clamp16))) {
        from_envelope(b, p0, n);
        continue;
      }
      std::int32_t largest = 0;
      for (index_t i = 0; i < n; ++i) {
        largest = std::max<std::int32_t>(largest, best[i]);
        o[p0 + i] = output(static_cast<float>(best[i]));
      }
      if constexpr (WithNearest)
        for (index_t i = 0; i < n; ++i) nr[p0 + i] = linear_index(p0 + i + off[i]);
      largest_below[b] = largest;
    }
#else
    for (index_t b = 0, p0 = 0; p0 < w; ++b, p0 += block)
      from_envelope(b, p0, std::min(block, w - p0));
#endif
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
