#pragma once
// Per-row and per-column prefix sums of a per-pixel image, and sums over the fixed-width
// limb rectangle Rect(x^i, x^j, w^ij) from them (thesis Fig. 4.1c, eq. 4.8, 4.11 and P_limb
// of sec. 4.7.2): one template's runs (limb_template.hpp) at one parent, or for many
// parents at once (detail/prefix_sum_kernels.hpp). Pixels outside the image contribute
// nothing.

#include <articulate/core/coordinates.hpp>
#include <articulate/core/error.hpp>
#include <articulate/core/image.hpp>
#include <articulate/core/simd_dispatch.hpp>
#include <articulate/search/detail/prefix_sum_kernels.hpp>
#include <articulate/search/limb_sum_plan.hpp>
#include <articulate/search/limb_template.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace articulate::search {

/// Per-row and per-column prefix sums of an image (1-D integral images along each axis):
/// the sum of any row or column run in O(1). Storage is one of:
///  - double: sums of the input as doubles (row_prefix_sums);
///  - std::uint32_t: 32-bit fixed point (fixed_row_prefix_sums). Each pixel is rounded
///    to a multiple of quantum() = 2^-k, with k the largest (<= 24) for which the whole
///    image's sum of |value| / quantum stays below 2^31; e.g. k = 9 (quantum ~0.002) for
///    |values| <= 10 at 640x480. Every prefix, run and template sum then fits in 32 bits
///    and is exact: the sum of the rounded values, in any order (the unsigned lanes only
///    keep the vector arithmetic free of signed overflow). A sum over n pixels is within
///    n quantum / 2 of the input's; a non-finite pixel throws. Half the memory of
///    doubles, so the search's template kernels, which stream prefix sums from the L2
///    cache, read half the bytes (sec. 4.5's part costs are most of the search time).
template <class Storage>
class basic_row_prefix_sums {
  static_assert(std::is_same_v<Storage, double> || std::is_same_v<Storage, std::uint32_t>);
  static constexpr bool fixed = std::is_same_v<Storage, std::uint32_t>;

 public:
  basic_row_prefix_sums() = default;
  /// In fixed point, a non-finite pixel throws naming `parameter` of `where` (a caller
  /// that builds the sums from its own argument passes its names).
  template <class T>
  explicit basic_row_prefix_sums(
      image_view<const T> in, std::string_view where = "articulate::search::fixed_row_prefix_sums",
      std::string_view parameter = "in")
      : rows_(in.height(), in.width() + 1), cols_(in.height() + 1, in.width()) {
    if constexpr (fixed) {
      double largest = 0.0;
      if constexpr (std::is_integral_v<T>) {  // always finite; the extremes in T (vectorises)
        if (in.width() > 0 && in.height() > 0) {
          T lo = in(0, 0), hi = lo;
          for (index_t y = 0; y < in.height(); ++y) {
            const T* row = in.row(y);
            for_each_index_in_blocks<16>(in.width(), [&](index_t x) {
              lo = row[x] < lo ? row[x] : lo;
              hi = row[x] > hi ? row[x] : hi;
            });
          }
          largest =
              std::max(std::fabs(static_cast<double>(lo)), std::fabs(static_cast<double>(hi)));
        }
      } else {
        // |v| < inf for every pixel first (branch-free), the culprit only on failure.
        bool finite = true;
        for (index_t y = 0; y < in.height(); ++y) {
          const T* row = in.row(y);
          for (index_t x = 0; x < in.width(); ++x) {
            const double a = std::fabs(static_cast<double>(row[x]));
            finite = finite && a <= std::numeric_limits<double>::max();
            largest = a > largest ? a : largest;
          }
        }
        if (!finite)
          for (index_t y = 0; y < in.height(); ++y)
            for (index_t x = 0; x < in.width(); ++x)
              require(std::isfinite(static_cast<double>(in(x, y))), where, parameter,
                      "must hold finite values only", static_cast<double>(in(x, y)));
      }
      // sum |q| <= w h (largest 2^k + 1/2) < 2^31.
      const double pixels = static_cast<double>(in.width()) * static_cast<double>(in.height());
      const double room = std::ldexp(1.0, 31) / pixels - 0.5;
      int k = 24;
      while (k > -1000 && largest * std::ldexp(1.0, k) >= room) --k;
      scale_ = std::ldexp(1.0, k);
      quantum_ = std::ldexp(1.0, -k);
    }
    // Integer pixels with an integer scale (e.g. a 0/1 motion mask) are stored exactly as
    // v * 2^k, an integer product instead of a rounded double one (the same value).
    if constexpr (fixed && std::is_integral_v<T>) {
      if (scale_ >= 1.0) {
        const auto mul = static_cast<std::int64_t>(scale_);
        fill([&](T v) { return static_cast<Storage>(static_cast<std::int64_t>(v) * mul); }, in);
        return;
      }
    }
    fill([&](T v) { return stored(v); }, in);
  }
  [[nodiscard]] index_t width() const noexcept { return rows_.cols() - 1; }
  [[nodiscard]] index_t height() const noexcept { return rows_.rows(); }
  /// The value of one unit of Storage: 1 for doubles, 2^-k in fixed point.
  [[nodiscard]] double quantum() const noexcept { return quantum_; }
  [[nodiscard]] double span(index_t y, index_t x0, index_t x1) const noexcept {
    return value(rows_(y, x1 + 1) - rows_(y, x0));
  }
  /// Sum over a row-span template placed at pixel p, and the number of in-image pixels.
  [[nodiscard]] std::pair<double, index_t> template_sum(const std::vector<limb_span>& t,
                                                        const point2i& p) const {
    index_t count = 0;
    const Storage s = raw_span_sum(t, p, &count);
    return {value(s), count};
  }
  /// Sum over a limb template placed at pixel p (pixels outside the image add nothing).
  [[nodiscard]] double template_sum(const limb_template& t, const point2i& p) const {
    return value(raw_template_sum(t, p));
  }
  /// A limb template compiled for this image's layout (see compiled_limb).
  using compiled_template = compiled_limb;
  [[nodiscard]] compiled_template compile(const limb_template& t) const {
    compiled_template c{t.by_columns, t.lo_x, t.hi_x, t.lo_y, t.hi_y, {}};
    c.taps.reserve(2 * t.runs.size());
    append_taps(t.by_columns, t.runs, false, c.taps);
    return c;
  }
  /// A difference compiled the same way: plus runs add, minus runs subtract (their two
  /// indices swapped), and the box is both templates'.
  [[nodiscard]] compiled_template compile(const limb_difference& d) const {
    compiled_template c{d.by_columns, d.lo_x, d.hi_x, d.lo_y, d.hi_y, {}};
    c.taps.reserve(2 * (d.plus.size() + d.minus.size()));
    append_taps(d.by_columns, d.plus, false, c.taps);
    append_taps(d.by_columns, d.minus, true, c.taps);
    return c;
  }
  /// An edge's templates and its plan's differences compiled for this image.
  using compiled_set = compiled_limb_set;
  [[nodiscard]] compiled_set compile(const limb_template_set& set) const {
    compiled_set c;
    c.templates.reserve(set.templates.size());
    for (const auto& t : set.templates) c.templates.push_back(compile(t));
    c.differences.reserve(set.plan.diff.size());
    for (const auto& d : set.plan.diff) c.differences.push_back(compile(d));
    return c;
  }
  /// compile(set), made once per set and layout (limb_template_set::derived): what a
  /// sequence's per-frame detectors use.
  [[nodiscard]] std::shared_ptr<const compiled_set> compiled(const limb_template_set& set) const {
    return set.derived<compiled_set>({rows_.cols(), cols_.cols()}, [&] { return compile(set); });
  }
  /// template_sum(t, p0 + (k, 0)) cast to float, for k < count, into out[k * stride]; `c` is
  /// compile(t). Bit for bit the same numbers: each pixel adds the same differences in the
  /// same order, only many parent pixels are processed side by side (detail::row_chunk).
  /// Parents whose rectangle leaves the image take template_sum.
  void template_row(const limb_template& t, const compiled_template& c, const point2i& p0,
                    index_t count, float* out, std::ptrdiff_t stride = 1) const {
    template_row_impl(t, c, p0, count, out, stride);
  }
  /// The same sums as doubles (out[k] = template_sum(t, p0 + (k, 0))).
  void template_row_sums(const limb_template& t, const compiled_template& c, const point2i& p0,
                         index_t count, double* out) const {
    template_row_impl(t, c, p0, count, out, 1);
  }
  /// Every template of an edge at once: out[k * stride + l] = template_row of
  /// set.templates[l] at parent p0 + (k, 0), for every l and k < count; `c` is compile(set)
  /// and `scratch` has room for block_scratch(set, count) sums. The same floats as
  /// template_row, with less work per sum:
  ///  - templates are summed in the set's plan order, each from its base's sums and its
  ///    difference where the plan says so (exact in fixed point);
  ///  - one template's runs go along the whole row of parents before the next template's,
  ///    so neighbouring chunks of parents share the prefix-sum cache lines they read;
  ///  - eight offsets at a time are converted and stored transposed in vector registers
  ///    instead of by one strided scalar store per value.
  /// With `wanted` (one flag per template), only the flagged templates are summed, each
  /// from its base only when that is flagged too; the other entries of out get
  /// unspecified values.
  void template_block(const limb_template_set& set, const compiled_set& c, const point2i& p0,
                      index_t count, float* out, std::ptrdiff_t stride, Storage* scratch,
                      const std::uint8_t* wanted = nullptr) const {
    template_block_sums(set, c, p0, count, scratch, wanted);
    const std::size_t L = set.templates.size();
    const index_t padded = block_padding(count);
    const auto row = [&](std::size_t l) { return scratch + l * static_cast<std::size_t>(padded); };
    for (index_t k = 0; k < count; k += detail::row_lanes)
      for (std::size_t l0 = 0; l0 < L; l0 += 8) {
        const std::size_t nl = std::min<std::size_t>(8, L - l0);
        if constexpr (fixed) {
          // float(i) * 2^-k equals float(i * 2^-k) while 2^-k and |i| 2^-k < 2^31 2^-k are
          // normal floats: -96 <= -k <= 24 (k <= 24 always).
          if (nl == 8 && k + detail::row_lanes <= count && quantum_ <= 0x1p96) {
            detail::store_transposed(row(l0) + k, padded, static_cast<float>(quantum_),
                                     out + k * stride + static_cast<std::ptrdiff_t>(l0), stride);
            continue;
          }
        }
        for (index_t i = k; i < std::min(count, k + detail::row_lanes); ++i)
          for (std::size_t j = 0; j < nl; ++j)
            out[i * stride + static_cast<std::ptrdiff_t>(l0 + j)] =
                static_cast<float>(value(row(l0 + j)[i]));
      }
  }
  /// template_block's first half, in Storage units: the sums of template l (every l, or
  /// every flagged one) at the parents p0 + (k, 0), k < count, into scratch +
  /// l * block_padding(count) + k. Exact integers in fixed point: value() of each is
  /// template_sum's number (for users who compare counts, e.g. P_limb's).
  void template_block_sums(const limb_template_set& set, const compiled_set& c, const point2i& p0,
                           index_t count, Storage* scratch,
                           const std::uint8_t* wanted = nullptr) const {
    constexpr std::string_view where =
        "articulate::search::basic_row_prefix_sums::template_block_sums";
    const std::size_t L = set.templates.size();
    require(c.templates.size() == L, where, "c", "must be compile(set)",
            static_cast<double>(c.templates.size()));
    require(count >= 0, where, "count", "must be >= 0", static_cast<double>(count));
    const index_t padded = block_padding(count);
    const auto row = [&](std::size_t l) { return scratch + l * static_cast<std::size_t>(padded); };
    const bool planned =
        set.plan.order.size() == L && set.plan.base.size() == L && c.differences.size() == L;
    for (std::size_t i = 0; i < L; ++i) {
      const std::size_t l = planned ? set.plan.order[i] : i;
      if (wanted != nullptr && wanted[l] == 0) continue;
      const std::int32_t b = planned ? set.plan.base[l] : -1;
      // A difference is exact only in integers, and needs its base's sums.
      const bool derived = fixed && b >= 0 && (wanted == nullptr || wanted[b] != 0);
      const compiled_template& ct = derived ? c.differences[l] : c.templates[l];
      const Storage* init = derived ? row(static_cast<std::size_t>(b)) : nullptr;
      for (index_t k = 0; k < count; k += detail::row_lanes)
        raw_row(set.templates[l], ct, point2i(p0.x() + k, p0.y()),
                std::min(detail::row_lanes, count - k), row(l) + k,
                init != nullptr ? init + k : nullptr);
    }
  }
  /// A Storage sum back to its number (exact: an integer count for 0/1 pixels).
  [[nodiscard]] double value(Storage s) const noexcept {
    if constexpr (fixed)
      return static_cast<double>(static_cast<std::int32_t>(s)) *
             quantum_;  // the exact sum fits in int32
    else
      return s;
  }
  /// The parents a row of template_block sums takes: count rounded up to whole chunks.
  [[nodiscard]] static index_t block_padding(index_t count) {
    return (std::max<index_t>(count, 0) + detail::row_lanes - 1) / detail::row_lanes *
           detail::row_lanes;
  }
  /// The scratch template_block needs: count rounded up to whole chunks, per template.
  [[nodiscard]] static std::size_t block_scratch(const limb_template_set& set, index_t count) {
    return set.templates.size() * static_cast<std::size_t>(block_padding(count));
  }
  /// Sum over the limb rectangle and the number of pixels it covers inside the image.
  [[nodiscard]] std::pair<double, index_t> limb_sum(const point2d& a, const point2d& b,
                                                    double w) const {
    Storage s = 0;
    index_t count = 0;
    for_each_limb_span(a, b, w, width(), height(), [&](index_t y, index_t x0, index_t x1) {
      s += rows_(y, x1 + 1) - rows_(y, x0);
      count += x1 - x0 + 1;
    });
    return {value(s), count};
  }

 private:
  // The row and column prefix sums of `in`, each pixel converted by to_storage.
  template <class T, class ToStorage>
  void fill(const ToStorage& to_storage, image_view<const T> in) {
    const index_t w = in.width(), h = in.height();
    // One row at a time: converted once (vectorises, at -O2 too), then its running sum (serial) and
    // the column sums (cols_(y, x) = sum of column x above row y, stored row-major by y so
    // the same run at consecutive parent columns reads consecutive memory, template_row).
    std::vector<Storage> converted(static_cast<std::size_t>(w));
    Storage* ARTICULATE_RESTRICT q = converted.data();
    cols_.row(0).setZero();
    for (index_t y = 0; y < h; ++y) {
      const T* ARTICULATE_RESTRICT src = in.row(y);
      for_each_index_in_blocks<16>(w, [&](index_t x) { q[x] = to_storage(src[x]); });
      Storage* ARTICULATE_RESTRICT r = rows_.data() + y * rows_.cols();
      Storage acc = 0;
      r[0] = 0;
      for (index_t x = 0; x < w; ++x) {
        acc += q[x];
        r[x + 1] = acc;
      }
      const Storage* ARTICULATE_RESTRICT above = cols_.data() + y * cols_.cols();
      Storage* ARTICULATE_RESTRICT below = cols_.data() + (y + 1) * cols_.cols();
      for_each_index_in_blocks<16>(w, [&](index_t x) { below[x] = above[x] + q[x]; });
    }
  }
  // template_sum in Storage units (row spans; count += in-image pixels when asked).
  [[nodiscard]] Storage raw_span_sum(const std::vector<limb_span>& t, const point2i& p,
                                     index_t* count = nullptr) const {
    Storage s = 0;
    const index_t w = width(), h = height();
    for (const auto& r : t) {
      const index_t y = p.y() + r.dy;
      if (y < 0 || y >= h) continue;
      const index_t x0 = std::max<index_t>(0, p.x() + r.dx0),
                    x1 = std::min<index_t>(w - 1, p.x() + r.dx1);
      if (x0 > x1) continue;
      s += rows_(y, x1 + 1) - rows_(y, x0);
      if (count != nullptr) *count += x1 - x0 + 1;
    }
    return s;
  }
  [[nodiscard]] Storage raw_template_sum(const limb_template& t, const point2i& p) const {
    const index_t w = width(), h = height();
    const bool inside =
        p.x() + t.lo_x >= 0 && p.y() + t.lo_y >= 0 && p.x() + t.hi_x < w && p.y() + t.hi_y < h;
    Storage s = 0;
    if (!t.by_columns) {
      if (!inside) return raw_span_sum(t.runs, p);
      const Storage* base = rows_.data() + p.y() * rows_.cols() + p.x() + 1;
      const index_t stride = rows_.cols();
      for (const auto& r : t.runs) {
        const Storage* row = base + r.dy * stride;
        s += row[r.dx1] - row[r.dx0 - 1];
      }
      return s;
    }
    if (inside) {
      for (const auto& r : t.runs) {  // r = (dx, dy0, dy1)
        const index_t x = p.x() + r.dy;
        s += cols_(p.y() + r.dx1 + 1, x) - cols_(p.y() + r.dx0, x);
      }
      return s;
    }
    for (const auto& r : t.runs) {
      const index_t x = p.x() + r.dy;
      if (x < 0 || x >= w) continue;
      const index_t y0 = std::max<index_t>(0, p.y() + r.dx0),
                    y1 = std::min<index_t>(h - 1, p.y() + r.dx1);
      if (y0 <= y1) s += cols_(y1 + 1, x) - cols_(y0, x);
    }
    return s;
  }
  // A pixel value in Storage units (value() converts a sum of them back).
  template <class T>
  [[nodiscard]] Storage stored(T v) const noexcept {
    if constexpr (fixed) {
      const double q = static_cast<double>(v) * scale_;
      return static_cast<Storage>(
          static_cast<std::int32_t>(q >= 0 ? q + 0.5 : q - 0.5));  // two's complement
    } else {
      return static_cast<double>(v);
    }
  }

  // Storage sums of template t at the parents p0 + (k, 0), k < count <= row_lanes, into
  // out[k]. `c` is compile(t), or with `init` (the base's sums at the same parents) the
  // compiled difference from that base. The kernel serves parents whose box (c's) lies
  // inside the image, template_sum of t the others.
  void raw_row(const limb_template& t, const compiled_template& c, const point2i& p0, index_t count,
               Storage* out, const Storage* init = nullptr) const {
    const index_t w = width(), h = height();
    index_t k0 = count, k1 = count;  // [k0, k1): parents whose rectangle lies inside
    if (p0.y() + c.lo_y >= 0 && p0.y() + c.hi_y < h) {
      k0 = std::clamp<index_t>(-c.lo_x - p0.x(), 0, count);
      k1 = std::clamp<index_t>(w - c.hi_x - p0.x(), k0, count);
    }
    for (index_t k = 0; k < k0; ++k) out[k] = raw_template_sum(t, point2i(p0.x() + k, p0.y()));
    const Storage* base = c.by_columns ? cols_.data() + p0.y() * cols_.cols() + p0.x()
                                       : rows_.data() + p0.y() * rows_.cols() + p0.x();
    const std::size_t ntaps = c.taps.size();
    const Storage* from = init != nullptr ? init + k0 : nullptr;
    if (k1 - k0 == detail::row_lanes)
      detail::row_chunk(base + k0, c.taps.data(), ntaps, from, out + k0);
    else if (k1 > k0)
      detail::row_tail(base + k0, c.taps.data(), ntaps, k1 - k0, from, out + k0);
    for (index_t k = k1; k < count; ++k) out[k] = raw_template_sum(t, point2i(p0.x() + k, p0.y()));
  }
  // Taps of runs (hi, lo), or (lo, hi) to subtract them.
  void append_taps(bool by_columns, const std::vector<limb_span>& runs, bool subtract,
                   std::vector<std::ptrdiff_t>& taps) const {
    const index_t rs = rows_.cols(), cs = cols_.cols();
    for (const auto& r : runs) {
      const std::ptrdiff_t hi = by_columns ? (r.dx1 + 1) * cs + r.dy : r.dy * rs + r.dx1 + 1;
      const std::ptrdiff_t lo = by_columns ? r.dx0 * cs + r.dy : r.dy * rs + r.dx0;
      taps.push_back(subtract ? lo : hi);
      taps.push_back(subtract ? hi : lo);
    }
  }

  template <class Out>
  void template_row_impl(const limb_template& t, const compiled_template& c, const point2i& p0,
                         index_t count, Out* out, std::ptrdiff_t stride) const {
    Storage chunk[detail::row_lanes];
    for (index_t k = 0; k < count; k += detail::row_lanes) {
      const index_t n = std::min(detail::row_lanes, count - k);
      raw_row(t, c, point2i(p0.x() + k, p0.y()), n, chunk);
      for (index_t i = 0; i < n; ++i) out[(k + i) * stride] = static_cast<Out>(value(chunk[i]));
    }
  }

  // rows_(y, x) = sum of row y before x; cols_(y, x) = of column x above y
  Eigen::Array<Storage, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rows_, cols_;
  double scale_ = 1.0, quantum_ = 1.0;  // fixed point: 2^k and 2^-k
};

/// Prefix sums in doubles (see basic_row_prefix_sums).
using row_prefix_sums = basic_row_prefix_sums<double>;
/// Prefix sums in 32-bit fixed point, for the search's part costs (see basic_row_prefix_sums).
using fixed_row_prefix_sums = basic_row_prefix_sums<std::uint32_t>;

}  // namespace articulate::search
