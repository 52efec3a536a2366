#pragma once
// Integral images (summed-area tables) with rectangle and disc sums.
//
// The table holds S(x, y) = sum of pixels in columns [0, x) and rows [0, y), so a
// rectangle sum is four look-ups and a disc sum is one row-span difference per row
// of the disc (O(radius) per query, independent of the area). The disc sums are
// the foreground / skin "dot" features of eq. 5.8 (and the pair contrast of eq. 5.9):
// f_fgdot = sum over pixels p with |p - c| < r of Fg(p), "computed efficiently using an
// integral image" (sec. 5.3.3). Rectangle occupancies give P_limb of sec. 4.7.2.
//
// Every query is clipped to the image, and a matching *_count returns the number of
// pixels actually summed so that occupancies can be normalised near the borders.
//
// Accumulator: double (default) is exact for 8-bit input up to 2^53 / 65025 pixels
// even for squared sums (a 4K frame is 8.3 Mpixel), int64 likewise; narrower types are
// the caller's risk. Squared = true accumulates pixel^2 (for variances).
// Building allocates (width + 1) x (height + 1) accumulators; queries allocate nothing.
//
// Speed: for 8-bit input into double or int32 tables (plain or squared) the build runs a
// vector kernel on CPUs with AVX-512 or AVX2 (core/simd_dispatch.hpp): each block's prefix
// sum is formed in registers by shift-and-add, and the running row total is carried
// across blocks in a vector register, so the serial dependency is one integer add per
// block (16 or 32 pixels). It computes the same exact integers as the scalar build (bit-identical
// tables).

#include <articulate/core/error.hpp>
#include <articulate/core/image.hpp>
#include <articulate/core/rect.hpp>
#include <articulate/core/simd_dispatch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && \
    (ARTICULATE_AVX2_DISPATCH || defined(__AVX2__))
#define ARTICULATE_INTEGRAL_AVX2 1
#include <immintrin.h>
#else
#define ARTICULATE_INTEGRAL_AVX2 0
#endif

namespace articulate {

namespace detail {

/// The half-open span [lo, lo + len) clipped to [0, n) as [first, last), without forming
/// lo + len (which may overflow for a huge len). False when nothing of it is inside.
[[nodiscard]] constexpr bool clip_span(index_t lo, index_t len, index_t n, index_t& first,
                                       index_t& last) noexcept {
  if (len <= 0 || n <= 0 || lo >= n) return false;
  using u64 = std::uint64_t;
  first = lo < 0 ? 0 : lo;
  // first - lo as an unsigned number: exact, since the true difference is in [0, 2^63].
  const u64 skipped = static_cast<u64>(first) - static_cast<u64>(lo);
  if (skipped >= static_cast<u64>(len)) return false;
  const u64 rest = static_cast<u64>(len) - skipped;
  last = first + static_cast<index_t>(std::min<u64>(rest, static_cast<u64>(n - first)));
  return true;
}

#if ARTICULATE_INTEGRAL_AVX2
// The vector builds' last columns [x, w) of a table row (out = row y + 1 from column 1,
// above = row y), scalar, from `run`, the row's total before column x. The same integers
// as the vector lanes: int32 totals, wrapping in an int32 table like them (the table's
// overflow is the caller's risk).
template <class Acc, bool Squared>
ARTICULATE_ALWAYS_INLINE void integral_u8_row_tail(const std::uint8_t* in,
                                                   const Acc* ARTICULATE_RESTRICT above,
                                                   Acc* ARTICULATE_RESTRICT out, index_t x,
                                                   index_t w, std::int32_t run) noexcept {
  for (; x < w; ++x) {
    const std::int32_t v = in[x];
    run += Squared ? v * v : v;
    if constexpr (std::is_same_v<Acc, double>) {
      out[x] = above[x] + static_cast<double>(run);
    } else {
      out[x] = static_cast<std::int32_t>(static_cast<std::uint32_t>(above[x]) +
                                         static_cast<std::uint32_t>(run));
    }
  }
}

// Rows [0, h) of the table of an 8-bit image (table rows y + 1, columns 1..w; column 0
// and row 0 are written by the caller). Acc is double or int32. The in-block prefix is
// exact in 16 bits for plain sums (<= 8 * 255) and formed in 32 bits for squares; the
// row's running total stays in int32 (the caller checks that a row cannot overflow it).
template <class Acc, bool Squared>
ARTICULATE_TARGET_AVX2 void integral_u8_avx2(const std::uint8_t* src, index_t src_stride,
                                             Acc* table, index_t w, index_t h) noexcept {
  const index_t ts = w + 1;
  const __m256i seven = _mm256_set1_epi32(7);
  const __m256i three = _mm256_setr_epi32(0, 0, 0, 0, 3, 3, 3, 3);
  const __m256i zero = _mm256_setzero_si256();
  // Broadcasts element 3 of each lane's first 64-bit group into its second group (and
  // zeros the first): the carry from pixels 0-3 into 4-7 of each 8-pixel group.
  const __m256i spread3 = _mm256_setr_epi8(-1, -1, -1, -1, -1, -1, -1, -1, 6, 7, 6, 7, 6, 7, 6, 7,
                                           -1, -1, -1, -1, -1, -1, -1, -1, 6, 7, 6, 7, 6, 7, 6, 7);
  for (index_t y = 0; y < h; ++y) {
    const std::uint8_t* in = src + y * src_stride;
    const Acc* ARTICULATE_RESTRICT above = table + y * ts + 1;
    Acc* ARTICULATE_RESTRICT out = table + (y + 1) * ts + 1;
    out[-1] = Acc(0);
    __m256i carry = zero;
    index_t x = 0;
    for (; x + 16 <= w; x += 16) {
      const __m128i bytes = _mm_loadu_si128(reinterpret_cast<const __m128i*>(in + x));
      __m256i v = _mm256_cvtepu8_epi16(bytes);
      __m256i a, c;
      if constexpr (Squared) {
        v = _mm256_mullo_epi16(v, v);  // <= 65025: exact as unsigned 16 bits
        a = _mm256_cvtepu16_epi32(_mm256_castsi256_si128(v));
        c = _mm256_cvtepu16_epi32(_mm256_extracti128_si256(v, 1));
        a = _mm256_add_epi32(a, _mm256_slli_si256(a, 4));
        c = _mm256_add_epi32(c, _mm256_slli_si256(c, 4));
        a = _mm256_add_epi32(a, _mm256_slli_si256(a, 8));
        c = _mm256_add_epi32(c, _mm256_slli_si256(c, 8));
        a = _mm256_add_epi32(a,
                             _mm256_blend_epi32(zero, _mm256_permutevar8x32_epi32(a, three), 0xF0));
        c = _mm256_add_epi32(c,
                             _mm256_blend_epi32(zero, _mm256_permutevar8x32_epi32(c, three), 0xF0));
      } else {
        // Within each 64-bit group of four by bit shifts, then across the two groups of
        // each 128-bit lane by one byte shift.
        v = _mm256_add_epi16(v, _mm256_slli_epi64(v, 16));
        v = _mm256_add_epi16(v, _mm256_slli_epi64(v, 32));
        v = _mm256_add_epi16(v, _mm256_shuffle_epi8(v, spread3));
        a = _mm256_cvtepu16_epi32(_mm256_castsi256_si128(v));
        c = _mm256_cvtepu16_epi32(_mm256_extracti128_si256(v, 1));
      }
      // a, c: prefix sums within pixels 0-7 and 8-15 of the block.
      const __m256i ta = _mm256_permutevar8x32_epi32(a, seven);
      const __m256i tc = _mm256_permutevar8x32_epi32(c, seven);
      a = _mm256_add_epi32(a, carry);
      c = _mm256_add_epi32(c, _mm256_add_epi32(carry, ta));
      carry = _mm256_add_epi32(carry, _mm256_add_epi32(ta, tc));
      if constexpr (std::is_same_v<Acc, double>) {
        const __m256d p0 = _mm256_cvtepi32_pd(_mm256_castsi256_si128(a));
        const __m256d p1 = _mm256_cvtepi32_pd(_mm256_extracti128_si256(a, 1));
        const __m256d p2 = _mm256_cvtepi32_pd(_mm256_castsi256_si128(c));
        const __m256d p3 = _mm256_cvtepi32_pd(_mm256_extracti128_si256(c, 1));
        _mm256_storeu_pd(out + x, _mm256_add_pd(_mm256_loadu_pd(above + x), p0));
        _mm256_storeu_pd(out + x + 4, _mm256_add_pd(_mm256_loadu_pd(above + x + 4), p1));
        _mm256_storeu_pd(out + x + 8, _mm256_add_pd(_mm256_loadu_pd(above + x + 8), p2));
        _mm256_storeu_pd(out + x + 12, _mm256_add_pd(_mm256_loadu_pd(above + x + 12), p3));
      } else {
        static_assert(std::is_same_v<Acc, std::int32_t>);
        auto* o = reinterpret_cast<__m256i*>(out + x);
        const auto* u = reinterpret_cast<const __m256i*>(above + x);
        _mm256_storeu_si256(o, _mm256_add_epi32(_mm256_loadu_si256(u), a));
        _mm256_storeu_si256(o + 1, _mm256_add_epi32(_mm256_loadu_si256(u + 1), c));
      }
    }
    integral_u8_row_tail<Acc, Squared>(in, above, out, x, w,
                                       static_cast<std::int32_t>(_mm256_cvtsi256_si32(carry)));
  }
}
#endif

#if ARTICULATE_INTEGRAL_AVX2 && ARTICULATE_AVX512_DISPATCH
// The AVX-512 build of integral_u8_avx2: 32 pixels a step (the same exact integers).
// GCC 12's AVX-512 headers start unmasked operations from _mm512_undefined_*(), which
// its own -Wuninitialized flags inside always-inline intrinsics: silenced here only.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
template <class Acc, bool Squared>
ARTICULATE_TARGET_AVX512 void integral_u8_avx512(const std::uint8_t* src, index_t src_stride,
                                                 Acc* table, index_t w, index_t h) noexcept {
  const index_t ts = w + 1;
  const __m512i idx7 = _mm512_set1_epi32(7), idx15 = _mm512_set1_epi32(15);
  const __m512i idx3 = _mm512_setr_epi32(0, 0, 0, 0, 3, 3, 3, 3, 0, 0, 0, 0, 11, 11, 11, 11);
  const __m512i spread3 =
      _mm512_broadcast_i32x4(_mm_setr_epi8(-1, -1, -1, -1, -1, -1, -1, -1, 6, 7, 6, 7, 6, 7, 6, 7));
  for (index_t y = 0; y < h; ++y) {
    const std::uint8_t* in = src + y * src_stride;
    const Acc* ARTICULATE_RESTRICT above = table + y * ts + 1;
    Acc* ARTICULATE_RESTRICT out = table + (y + 1) * ts + 1;
    out[-1] = Acc(0);
    __m512i carry = _mm512_setzero_si512();
    index_t x = 0;
    for (; x + 32 <= w; x += 32) {
      const __m256i bytes = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(in + x));
      __m512i v = _mm512_cvtepu8_epi16(bytes);
      __m512i a, c;
      if constexpr (Squared) {
        v = _mm512_mullo_epi16(v, v);
        a = _mm512_cvtepu16_epi32(_mm512_castsi512_si256(v));
        c = _mm512_cvtepu16_epi32(_mm512_extracti64x4_epi64(v, 1));
        a = _mm512_add_epi32(a, _mm512_bslli_epi128(a, 4));
        c = _mm512_add_epi32(c, _mm512_bslli_epi128(c, 4));
        a = _mm512_add_epi32(a, _mm512_bslli_epi128(a, 8));
        c = _mm512_add_epi32(c, _mm512_bslli_epi128(c, 8));
        a = _mm512_add_epi32(a, _mm512_maskz_permutexvar_epi32(0xF0F0, idx3, a));
        c = _mm512_add_epi32(c, _mm512_maskz_permutexvar_epi32(0xF0F0, idx3, c));
      } else {
        v = _mm512_add_epi16(v, _mm512_slli_epi64(v, 16));
        v = _mm512_add_epi16(v, _mm512_slli_epi64(v, 32));
        v = _mm512_add_epi16(v, _mm512_shuffle_epi8(v, spread3));
        a = _mm512_cvtepu16_epi32(_mm512_castsi512_si256(v));
        c = _mm512_cvtepu16_epi32(_mm512_extracti64x4_epi64(v, 1));
      }
      // a, c: prefix sums within each 8-pixel group; join the two groups of each.
      a = _mm512_add_epi32(a, _mm512_maskz_permutexvar_epi32(0xFF00, idx7, a));
      c = _mm512_add_epi32(c, _mm512_maskz_permutexvar_epi32(0xFF00, idx7, c));
      const __m512i ta = _mm512_permutexvar_epi32(idx15, a);
      const __m512i tc = _mm512_permutexvar_epi32(idx15, c);
      a = _mm512_add_epi32(a, carry);
      c = _mm512_add_epi32(c, _mm512_add_epi32(carry, ta));
      carry = _mm512_add_epi32(carry, _mm512_add_epi32(ta, tc));
      if constexpr (std::is_same_v<Acc, double>) {
        const __m512d p0 = _mm512_cvtepi32_pd(_mm512_castsi512_si256(a));
        const __m512d p1 = _mm512_cvtepi32_pd(_mm512_extracti64x4_epi64(a, 1));
        const __m512d p2 = _mm512_cvtepi32_pd(_mm512_castsi512_si256(c));
        const __m512d p3 = _mm512_cvtepi32_pd(_mm512_extracti64x4_epi64(c, 1));
        _mm512_storeu_pd(out + x, _mm512_add_pd(_mm512_loadu_pd(above + x), p0));
        _mm512_storeu_pd(out + x + 8, _mm512_add_pd(_mm512_loadu_pd(above + x + 8), p1));
        _mm512_storeu_pd(out + x + 16, _mm512_add_pd(_mm512_loadu_pd(above + x + 16), p2));
        _mm512_storeu_pd(out + x + 24, _mm512_add_pd(_mm512_loadu_pd(above + x + 24), p3));
      } else {
        static_assert(std::is_same_v<Acc, std::int32_t>);
        _mm512_storeu_si512(out + x, _mm512_add_epi32(_mm512_loadu_si512(above + x), a));
        _mm512_storeu_si512(out + x + 16, _mm512_add_epi32(_mm512_loadu_si512(above + x + 16), c));
      }
    }
    integral_u8_row_tail<Acc, Squared>(
        in, above, out, x, w,
        static_cast<std::int32_t>(_mm_cvtsi128_si32(_mm512_castsi512_si128(carry))));
  }
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#endif

}  // namespace detail

/// Summed-area table of an image (Squared = false) or of its squared pixels (true).
template <class Accumulator = double, bool Squared = false>
class integral_image {
  static_assert(std::is_arithmetic_v<Accumulator>, "integral_image: accumulator must be a number");

 public:
  using accumulator_type = Accumulator;

  /// An empty table (0 x 0 image): every sum is 0.
  integral_image() : table_(image<Accumulator>::Zero(1, 1)) {}

  /// Builds the table of `input` (any image or view of numbers; may be empty).
  template <image_like Input>
  explicit integral_image(const Input& input) {
    assign(input);
  }

  /// Rebuilds the table for `input`, reusing the storage when the size is unchanged
  /// (no allocation per frame in a tracking loop).
  template <image_like Input>
  void assign(const Input& input) {
    using T = pixel_type_t<Input>;
    static_assert(std::is_arithmetic_v<T>, "integral_image: pixels must be numbers");
    static_assert(std::is_floating_point_v<Accumulator> || std::is_integral_v<T>,
                  "integral_image: an integer accumulator needs integer pixels");
    const image_view<const T> in = as_const_view(input);
    const index_t w = in.width(), h = in.height();
    table_.resize(h + 1, w + 1);
    table_.row(0).setZero();
    if constexpr (std::is_integral_v<T>) {
      // Exact integer row prefix sums, in 32 bits when a row cannot overflow them.
      const double max_pixel = std::max(std::abs(double(std::numeric_limits<T>::max())),
                                        std::abs(double(std::numeric_limits<T>::lowest())));
      const double max_term = Squared ? max_pixel * max_pixel : max_pixel;
      if (max_term * double(w) < 2147483647.0) {
        build_integral<std::int32_t>(in);
      } else {
        build_integral<std::int64_t>(in);
      }
    } else {
      build_real(in);
    }
  }

  [[nodiscard]] index_t width() const noexcept { return table_.cols() - 1; }
  [[nodiscard]] index_t height() const noexcept { return table_.rows() - 1; }
  /// The (height + 1) x (width + 1) table: table()(y, x) = sum over [0, x) x [0, y).
  [[nodiscard]] const image<Accumulator>& table() const noexcept { return table_; }

  /// Sum over the rectangle r clipped to the image (0 when they do not meet).
  /// Any rectangle is accepted, however far outside or however large (the clipping
  /// never forms x + width or y + height, so it cannot overflow).
  [[nodiscard]] Accumulator sum(const rect& r) const noexcept {
    index_t x0 = 0, x1 = 0, y0 = 0, y1 = 0;
    if (!detail::clip_span(r.x, r.width, width(), x0, x1) ||
        !detail::clip_span(r.y, r.height, height(), y0, y1))
      return Accumulator(0);
    return static_cast<Accumulator>(table_(y1, x1) - table_(y0, x1) - table_(y1, x0) +
                                    table_(y0, x0));
  }
  /// Number of pixels of r inside the image (any r, as for sum).
  [[nodiscard]] index_t count(const rect& r) const noexcept {
    index_t x0 = 0, x1 = 0, y0 = 0, y1 = 0;
    if (!detail::clip_span(r.x, r.width, width(), x0, x1) ||
        !detail::clip_span(r.y, r.height, height(), y0, y1))
      return 0;
    return (x1 - x0) * (y1 - y0);
  }
  /// Mean over the clipped rectangle (0 when it is empty).
  [[nodiscard]] double mean(const rect& r) const noexcept {
    const index_t n = count(r);
    return n == 0 ? 0.0 : static_cast<double>(sum(r)) / static_cast<double>(n);
  }

  /// Sum over the pixels p with |p - c| < radius (eq. 5.8; pixel centres at integers),
  /// clipped to the image. Throws unless the centre is finite and radius >= 0.
  [[nodiscard]] Accumulator disc_sum(double centre_x, double centre_y, double radius) const {
    Accumulator total(0);
    for_each_disc_span(centre_x, centre_y, radius, "articulate::integral_image::disc_sum",
                       [&](index_t y, index_t x0, index_t x1) {
                         total =
                             static_cast<Accumulator>(total + table_(y + 1, x1) - table_(y, x1) -
                                                      table_(y + 1, x0) + table_(y, x0));
                       });
    return total;
  }
  /// Number of pixels the matching disc_sum adds up.
  [[nodiscard]] index_t disc_count(double centre_x, double centre_y, double radius) const {
    index_t n = 0;
    for_each_disc_span(centre_x, centre_y, radius, "articulate::integral_image::disc_count",
                       [&](index_t, index_t x0, index_t x1) { n += x1 - x0; });
    return n;
  }
  /// Mean over the clipped disc (0 when no pixel of it lies in the image): the
  /// occupancy of eq. 5.8 for a 0/1 mask.
  [[nodiscard]] double disc_mean(double centre_x, double centre_y, double radius) const {
    double total = 0;
    index_t n = 0;
    for_each_disc_span(centre_x, centre_y, radius, "articulate::integral_image::disc_mean",
                       [&](index_t y, index_t x0, index_t x1) {
                         total += static_cast<double>(table_(y + 1, x1) - table_(y, x1) -
                                                      table_(y + 1, x0) + table_(y, x0));
                         n += x1 - x0;
                       });
    return n == 0 ? 0.0 : total / static_cast<double>(n);
  }

 private:
  template <class Prefix, class T>
  void build_integral(image_view<const T> in) {
    // Two passes per row: a serial integer prefix sum along the row (exact, a 1-cycle
    // dependency), then table row = row above + prefix, which GCC vectorises (at -O2 too).
    const index_t w = in.width(), h = in.height();
#if ARTICULATE_INTEGRAL_AVX2
    if constexpr (std::is_same_v<T, std::uint8_t> && std::is_same_v<Prefix, std::int32_t> &&
                  (std::is_same_v<Accumulator, double> ||
                   std::is_same_v<Accumulator, std::int32_t>)) {
#if ARTICULATE_AVX512_DISPATCH
      if (use_avx512()) {
        detail::integral_u8_avx512<Accumulator, Squared>(in.data(), in.stride(), table_.data(), w,
                                                         h);
        return;
      }
#endif
#if ARTICULATE_AVX2_DISPATCH
      if (use_avx2()) {
        detail::integral_u8_avx2<Accumulator, Squared>(in.data(), in.stride(), table_.data(), w, h);
        return;
      }
#else
      detail::integral_u8_avx2<Accumulator, Squared>(in.data(), in.stride(), table_.data(), w, h);
      return;
#endif
    }
#endif
    std::vector<Prefix> prefix(static_cast<std::size_t>(w));
    Prefix* const ARTICULATE_RESTRICT p = prefix.data();
    for (index_t y = 0; y < h; ++y) {
      const T* src = in.row(y);
      Prefix run(0);
      for (index_t x = 0; x < w; ++x) {
        if constexpr (Squared) {
          run = static_cast<Prefix>(run + Prefix(src[x]) * Prefix(src[x]));
        } else {
          run = static_cast<Prefix>(run + Prefix(src[x]));
        }
        p[x] = run;
      }
      // Rows y and y + 1 of the table never overlap.
      const Accumulator* ARTICULATE_RESTRICT above = table_.data() + y * (w + 1) + 1;
      Accumulator* ARTICULATE_RESTRICT out = table_.data() + (y + 1) * (w + 1) + 1;
      out[-1] = Accumulator(0);
      for_each_index_in_blocks<16>(w, [&](index_t x) {
        out[x] = static_cast<Accumulator>(above[x] + static_cast<Accumulator>(p[x]));
      });
    }
  }

  template <class T>
  void build_real(image_view<const T> in) {
    const index_t w = in.width(), h = in.height();
    for (index_t y = 0; y < h; ++y) {
      const T* src = in.row(y);
      const Accumulator* above = table_.data() + y * (w + 1);
      Accumulator* out = table_.data() + (y + 1) * (w + 1);
      out[0] = Accumulator(0);
      Accumulator run(0);
      for (index_t x = 0; x < w; ++x) {
        const auto v = static_cast<Accumulator>(src[x]);
        if constexpr (Squared) {
          run += v * v;
        } else {
          run += v;
        }
        out[x + 1] = static_cast<Accumulator>(above[x + 1] + run);
      }
    }
  }

  // Calls f(y, x0, x1) for each image row y the disc meets, with the half-open column
  // span [x0, x1) of pixels strictly inside the disc, clipped to the image.
  template <class F>
  void for_each_disc_span(double cx, double cy, double radius, std::string_view where,
                          F&& f) const {
    require_finite(cx, where, "centre_x");
    require_finite(cy, where, "centre_y");
    require_finite(radius, where, "radius");
    require(radius >= 0, where, "radius", "must be >= 0", radius);
    const index_t w = width(), h = height();
    if (w == 0 || h == 0 || radius == 0) return;
    const double r2 = radius * radius;
    // Clip in double first so a huge centre or radius cannot overflow index_t.
    const double y_lo = std::max(std::floor(cy - radius), 0.0);
    const double y_hi = std::min(std::ceil(cy + radius), double(h - 1));
    if (y_lo > y_hi) return;
    const auto inside = [&](index_t x, double dy2) {
      const double dx = double(x) - cx;
      return dx * dx + dy2 < r2;
    };
    for (auto y = static_cast<index_t>(y_lo); y <= static_cast<index_t>(y_hi); ++y) {
      const double dy = double(y) - cy;
      const double dy2 = dy * dy;
      if (dy2 >= r2) continue;
      const double half = std::sqrt(r2 - dy2);
      // Candidate span from the square root, then exact correction against the
      // predicate so rounding can never add or drop a pixel.
      double lo = std::max(std::ceil(cx - half), 0.0);
      double hi = std::min(std::floor(cx + half), double(w - 1));
      if (lo > hi + 1) continue;
      auto x0 = static_cast<index_t>(lo), x1 = static_cast<index_t>(hi);
      while (x0 <= x1 && !inside(x0, dy2)) ++x0;
      while (x1 >= x0 && !inside(x1, dy2)) --x1;
      while (x0 > 0 && inside(x0 - 1, dy2)) --x0;
      while (x1 < w - 1 && inside(x1 + 1, dy2)) ++x1;
      if (x0 > x1) continue;
      f(y, x0, x1 + 1);
    }
  }

  image<Accumulator> table_;
};

/// Summed-area table of squared pixels, for local variances: var = E[x^2] - E[x]^2.
template <class Accumulator = double>
using squared_integral_image = integral_image<Accumulator, true>;

}  // namespace articulate
