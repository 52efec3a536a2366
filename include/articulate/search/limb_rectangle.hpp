#pragma once
// Sums of a per-pixel image over the fixed-width limb rectangle Rect(x^i, x^j, w^ij)
// (thesis Fig. 4.1c, eq. 4.8, 4.11 and P_limb of sec. 4.7.2).
//
// Design: a limb rectangle is rotated, so an axis-aligned integral image cannot sum it
// with four look-ups. We rasterise it into one horizontal span per image row (the pixels
// whose centres lie inside the rectangle, found by intersecting the row with the four
// half-planes) and sum each span with a per-row prefix sum (a 1-D integral image per row,
// [88]'s idea along one axis). That is exact — it equals direct summation over the pixel
// centres inside — needs no angle discretisation and no per-angle tables, and costs
// O(rows crossed) = O(length + width) per rectangle. Pixels outside the image contribute
// nothing.

#include <articulate/core/coordinates.hpp>
#include <articulate/core/error.hpp>
#include <articulate/core/image.hpp>
#include <articulate/core/simd_dispatch.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace articulate::search {

/// Calls f(y, x0, x1) for every row y with pixel centres (x, y), x0 <= x <= x1, inside the
/// rectangle of width w whose centre line runs from a to b, clipped to [0,width)x[0,height).
template <class F>
void for_each_limb_span(const point2d& a, const point2d& b, double w, index_t width, index_t height, F&& f) {
  const point2d d = b - a;
  const double len = d.norm();
  const point2d e = len > 1e-12 ? point2d(d / len) : point2d(1.0, 0.0);
  const point2d nrm(-e.y(), e.x());
  const double hw = 0.5 * w;
  // Corners, for the row range.
  const point2d c0 = a + nrm * hw, c1 = a - nrm * hw, c2 = b + nrm * hw, c3 = b - nrm * hw;
  const double ylo = std::min({c0.y(), c1.y(), c2.y(), c3.y()});
  const double yhi = std::max({c0.y(), c1.y(), c2.y(), c3.y()});
  const index_t y0 = std::max<index_t>(0, static_cast<index_t>(std::ceil(ylo - 1e-9)));
  const index_t y1 = std::min<index_t>(height - 1, static_cast<index_t>(std::floor(yhi + 1e-9)));
  constexpr double eps = 1e-9;
  for (index_t y = y0; y <= y1; ++y) {
    const double ry = static_cast<double>(y) - a.y();
    double lo = -1e300, hi = 1e300;
    // lo_c <= k * x' + m <= hi_c for x' = x - a.x: u = x' e.x + ry e.y, v = x' n.x + ry n.y.
    auto clip = [&](double k, double m, double lo_c, double hi_c) {
      if (std::abs(k) < 1e-12) {
        if (m < lo_c - eps || m > hi_c + eps) hi = -1e300;
        return;
      }
      double t0 = (lo_c - m) / k, t1 = (hi_c - m) / k;
      if (t0 > t1) std::swap(t0, t1);
      lo = std::max(lo, t0);
      hi = std::min(hi, t1);
    };
    clip(e.x(), ry * e.y(), 0.0, len);
    clip(nrm.x(), ry * nrm.y(), -hw, hw);
    if (hi < lo) continue;
    const index_t x0 = std::max<index_t>(0, static_cast<index_t>(std::ceil(lo + a.x() - eps)));
    const index_t x1 = std::min<index_t>(width - 1, static_cast<index_t>(std::floor(hi + a.x() + eps)));
    if (x0 <= x1) f(y, x0, x1);
  }
}

/// One row of a rasterised limb rectangle, relative to the parent joint's pixel.
struct limb_span {
  index_t dy, dx0, dx1;
};

/// The spans of the limb from integer pixel p to p + offset, relative to p. Because p is a
/// pixel, translating by it keeps pixel-centre membership exact: one template per offset
/// serves every parent position (the search binds them once per edge).
[[nodiscard]] inline std::vector<limb_span> limb_span_template(const point2i& offset, double w) {
  std::vector<limb_span> out;
  const index_t reach = std::abs(offset.x()) + std::abs(offset.y()) + static_cast<index_t>(std::ceil(w)) + 2;
  // Rasterise in a virtual image whose origin is shifted so every span is in range.
  const point2d a(static_cast<double>(reach), static_cast<double>(reach));
  for_each_limb_span(a, a + offset.cast<double>(), w, 2 * reach + 1, 2 * reach + 1,
                     [&](index_t y, index_t x0, index_t x1) { out.push_back({y - reach, x0 - reach, x1 - reach}); });
  return out;
}

/// A rasterised limb as runs along rows, or along columns when that needs fewer runs (a
/// steep limb crosses many rows but few columns): the same pixel set either way.
struct limb_template {
  bool by_columns = false;
  std::vector<limb_span> runs;  // by rows: (dy, dx0, dx1); by columns: (dx, dy0, dy1)
  index_t lo_x = 0, hi_x = 0, lo_y = 0, hi_y = 0;  // bounding box relative to the parent
};

[[nodiscard]] inline limb_template make_limb_template(const point2i& offset, double w) {
  limb_template t;
  const auto rows = limb_span_template(offset, w);
  if (rows.empty()) return t;
  t.lo_y = rows.front().dy;
  t.hi_y = rows.back().dy;
  t.lo_x = rows.front().dx0;
  t.hi_x = rows.front().dx1;
  for (const auto& r : rows) {
    t.lo_x = std::min(t.lo_x, r.dx0);
    t.hi_x = std::max(t.hi_x, r.dx1);
  }
  const index_t ncols = t.hi_x - t.lo_x + 1;
  if (ncols >= static_cast<index_t>(rows.size())) {
    t.runs = rows;
    return t;
  }
  // The pixel set is convex along both axes, so each column is one run.
  // Rows come in increasing dy, so a column's first row is the last one written going
  // up and its last row the last one written going down (min / max by plain fills).
  std::vector<index_t> c0(static_cast<std::size_t>(ncols), t.hi_y + 1), c1(static_cast<std::size_t>(ncols), t.lo_y - 1);
  for (auto it = rows.rbegin(); it != rows.rend(); ++it)
    std::fill(c0.begin() + (it->dx0 - t.lo_x), c0.begin() + (it->dx1 - t.lo_x + 1), it->dy);
  for (const auto& r : rows) std::fill(c1.begin() + (r.dx0 - t.lo_x), c1.begin() + (r.dx1 - t.lo_x + 1), r.dy);
  t.by_columns = true;
  for (index_t k = 0; k < ncols; ++k)
    if (c0[static_cast<std::size_t>(k)] <= c1[static_cast<std::size_t>(k)])
      t.runs.push_back({t.lo_x + k, c0[static_cast<std::size_t>(k)], c1[static_cast<std::size_t>(k)]});
  return t;
}

/// The templates of every offset of one edge (make_limb_template(offsets[l], width)),
/// with the geometry they were made from: a model builds them once (make_tree_model) and
/// every search and detector bound to it reuses them, instead of rasterising each limb
/// again per frame and per stage.
struct limb_template_set {
  std::vector<point2i> offsets;
  double width = 0.0;
  std::vector<limb_template> templates;

  limb_template_set() = default;
  limb_template_set(std::vector<point2i> offs, double w) : offsets(std::move(offs)), width(w) {
    templates.reserve(offsets.size());
    for (const auto& o : offsets) templates.push_back(make_limb_template(o, width));
  }
  /// True when these are the templates of (offs, w).
  [[nodiscard]] bool matches(const std::vector<point2i>& offs, double w) const { return w == width && offs == offsets; }
};

/// The templates of (offsets, w): `shared` when it holds exactly those, else made now.
[[nodiscard]] inline std::shared_ptr<const limb_template_set> limb_templates_for(
    const std::shared_ptr<const limb_template_set>& shared, const std::vector<point2i>& offsets, double w) {
  if (shared && shared->matches(offsets, w)) return shared;
  return std::make_shared<const limb_template_set>(offsets, w);
}

namespace detail {
inline constexpr index_t row_lanes = 32;
/// The prefix-sum kernels: out[i] = sum over runs r, in order, of base[i + taps[2r]] -
/// base[i + taps[2r + 1]] for row_lanes consecutive parents i. Each lane adds the same
/// differences in the same order as the one-parent loop (so doubles are identical; the
/// 32-bit fixed-point sums are exact anyway), lanes side by side. T is double or
/// std::uint32_t (fixed point, wrapping: see fixed_row_prefix_sums).
template <class T, int VectorBytes>
ARTICULATE_ALWAYS_INLINE void row_chunk_body(const T* base, const std::ptrdiff_t* taps, std::size_t ntaps, T* out) {
#if defined(__GNUC__)
  // GCC/Clang vector extensions: plain IEEE double or wrapping unsigned lanes.
  typedef T vec __attribute__((vector_size(VectorBytes)));
  constexpr int lanes = VectorBytes / static_cast<int>(sizeof(T));
  // At most 8 accumulators per pass over the taps: with the loads they fill the 16
  // vector registers of SSE2 / AVX2 without spilling.
  constexpr int nv = std::min(8, static_cast<int>(row_lanes) / lanes);
  for (int pass = 0; pass < static_cast<int>(row_lanes); pass += nv * lanes) {
    vec acc[nv] = {};
    for (std::size_t r = 0; r < ntaps; r += 2) {
      const T* hi = base + taps[r] + pass;
      const T* lo = base + taps[r + 1] + pass;
#pragma GCC unroll 8
      for (int v = 0; v < nv; ++v) {
        vec h, l;
        std::memcpy(&h, hi + lanes * v, sizeof h);
        std::memcpy(&l, lo + lanes * v, sizeof l);
        acc[v] += h - l;
      }
    }
    for (int v = 0; v < nv; ++v)
      for (int i = 0; i < lanes; ++i) out[pass + lanes * v + i] = acc[v][i];
  }
#else
  T acc[row_lanes] = {};
  for (std::size_t r = 0; r < ntaps; r += 2)
    for (index_t i = 0; i < row_lanes; ++i) acc[i] += base[taps[r] + i] - base[taps[r + 1] + i];
  for (index_t i = 0; i < row_lanes; ++i) out[i] = acc[i];
#endif
}
/// The SSE2 instance: 16-byte lanes.
template <class T>
inline void row_chunk_portable(const T* base, const std::ptrdiff_t* taps, std::size_t ntaps, T* out) {
  row_chunk_body<T, 16>(base, taps, ntaps, out);
}
#if ARTICULATE_AVX2_DISPATCH
/// The AVX2 instance: 32-byte lanes, for x86-64 CPUs that have AVX2 (the library is built
/// for baseline x86-64, so this is picked at run time, simd_dispatch.hpp). Same adds in the
/// same order.
template <class T>
ARTICULATE_TARGET_AVX2 inline void row_chunk_avx2(const T* base, const std::ptrdiff_t* taps, std::size_t ntaps, T* out) {
  row_chunk_body<T, 32>(base, taps, ntaps, out);
}
#endif

/// The same sums for the last count < row_lanes parents of a row.
template <class T>
inline void row_tail(const T* base, const std::ptrdiff_t* taps, std::size_t ntaps, index_t count, T* out) {
  T acc[row_lanes] = {};
  for (std::size_t r = 0; r < ntaps; r += 2) {
    const T* hi = base + taps[r];
    const T* lo = base + taps[r + 1];
    for (index_t i = 0; i < count; ++i) acc[i] += hi[i] - lo[i];
  }
  for (index_t i = 0; i < count; ++i) out[i] = acc[i];
}

/// row_lanes parents' sums (see row_chunk_body), with the widest lanes the CPU has.
template <class T>
inline void row_chunk(const T* base, const std::ptrdiff_t* taps, std::size_t ntaps, T* out) {
#if ARTICULATE_AVX2_DISPATCH
  if (use_avx2()) return row_chunk_avx2(base, taps, ntaps, out);
#endif
  row_chunk_portable(base, taps, ntaps, out);
}
}  // namespace detail

/// Per-row and per-column prefix sums of an image (1-D integral images along each axis):
/// the sum of any row or column run in O(1). Storage is one of:
///  - double: sums of the input as doubles (row_prefix_sums);
///  - std::uint32_t: 32-bit fixed point (fixed_row_prefix_sums). Each pixel is rounded
///    to a multiple of quantum() = 2^-k, with k the largest (<= 24) for which the whole
///    image's sum of |value| / quantum stays below 2^31; e.g. k = 9 (quantum ~0.002) for
///    |values| <= 10 at 640x480. Every prefix, run and template sum then fits in 32 bits
///    and is exact: the sum of the rounded values, in any order (the unsigned lanes only
///    keep the vector arithmetic free of signed overflow). A sum over n pixels is within
///    n quantum / 2 of the input's; a non-finite pixel throws. Half the memory
///    of doubles, so the search's template kernels, which stream prefix sums from the L2
///    cache, run twice as fast (sec. 4.5's part costs are most of the search time).
template <class Storage>
class basic_row_prefix_sums {
  static_assert(std::is_same_v<Storage, double> || std::is_same_v<Storage, std::uint32_t>);
  static constexpr bool fixed = std::is_same_v<Storage, std::uint32_t>;

 public:
  basic_row_prefix_sums() = default;
  /// In fixed point, a non-finite pixel throws naming `parameter` of `where` (a caller
  /// that builds the sums from its own argument passes its names).
  template <class T>
  explicit basic_row_prefix_sums(image_view<const T> in,
                                 std::string_view where = "articulate::search::fixed_row_prefix_sums",
                                 std::string_view parameter = "in")
      : rows_(in.height(), in.width() + 1), cols_(in.height() + 1, in.width()) {
    if constexpr (fixed) {
      double largest = 0.0;
      if constexpr (std::is_integral_v<T>) {  // always finite; the extremes in T (vectorises)
        if (in.width() > 0 && in.height() > 0) {
          T lo = in(0, 0), hi = lo;
          for (index_t y = 0; y < in.height(); ++y)
            for (index_t x = 0; x < in.width(); ++x) {
              lo = std::min(lo, in(x, y));
              hi = std::max(hi, in(x, y));
            }
          largest = std::max(std::fabs(static_cast<double>(lo)), std::fabs(static_cast<double>(hi)));
        }
      } else {
        for (index_t y = 0; y < in.height(); ++y)
          for (index_t x = 0; x < in.width(); ++x) {
            const double v = static_cast<double>(in(x, y));
            require(std::isfinite(v), where, parameter, "must hold finite values only", v);
            largest = std::max(largest, std::fabs(v));
          }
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
  [[nodiscard]] std::pair<double, index_t> template_sum(const std::vector<limb_span>& t, const point2i& p) const {
    Storage s = 0;
    index_t count = 0;
    const index_t w = width(), h = height();
    for (const auto& r : t) {
      const index_t y = p.y() + r.dy;
      if (y < 0 || y >= h) continue;
      const index_t x0 = std::max<index_t>(0, p.x() + r.dx0), x1 = std::min<index_t>(w - 1, p.x() + r.dx1);
      if (x0 > x1) continue;
      s += rows_(y, x1 + 1) - rows_(y, x0);
      count += x1 - x0 + 1;
    }
    return {value(s), count};
  }
  /// Sum over a limb template placed at pixel p (pixels outside the image add nothing).
  [[nodiscard]] double template_sum(const limb_template& t, const point2i& p) const {
    const index_t w = width(), h = height();
    const bool inside = p.x() + t.lo_x >= 0 && p.y() + t.lo_y >= 0 && p.x() + t.hi_x < w && p.y() + t.hi_y < h;
    Storage s = 0;
    if (!t.by_columns) {
      if (inside) {
        const Storage* base = rows_.data() + p.y() * rows_.cols() + p.x() + 1;
        const index_t stride = rows_.cols();
        for (const auto& r : t.runs) {
          const Storage* row = base + r.dy * stride;
          s += row[r.dx1] - row[r.dx0 - 1];
        }
        return value(s);
      }
      return template_sum(t.runs, p).first;
    }
    if (inside) {
      for (const auto& r : t.runs) {  // r = (dx, dy0, dy1)
        const index_t x = p.x() + r.dy;
        s += cols_(p.y() + r.dx1 + 1, x) - cols_(p.y() + r.dx0, x);
      }
      return value(s);
    }
    for (const auto& r : t.runs) {
      const index_t x = p.x() + r.dy;
      if (x < 0 || x >= w) continue;
      const index_t y0 = std::max<index_t>(0, p.y() + r.dx0), y1 = std::min<index_t>(h - 1, p.y() + r.dx1);
      if (y0 <= y1) s += cols_(y1 + 1, x) - cols_(y0, x);
    }
    return value(s);
  }
  /// A limb template compiled for this image's layout: per run the flat indices of the two
  /// prefix sums it subtracts, relative to the parent pixel (same runs, same order).
  struct compiled_template {
    bool by_columns = false;
    index_t lo_x = 0, hi_x = 0, lo_y = 0, hi_y = 0;
    std::vector<std::ptrdiff_t> taps;  // hi_0, lo_0, hi_1, lo_1, ...
  };
  [[nodiscard]] compiled_template compile(const limb_template& t) const {
    compiled_template c{t.by_columns, t.lo_x, t.hi_x, t.lo_y, t.hi_y, {}};
    c.taps.reserve(2 * t.runs.size());
    const index_t rs = rows_.cols(), cs = cols_.cols();
    for (const auto& r : t.runs) {
      if (!t.by_columns) {
        c.taps.push_back(r.dy * rs + r.dx1 + 1);
        c.taps.push_back(r.dy * rs + r.dx0);
      } else {
        c.taps.push_back((r.dx1 + 1) * cs + r.dy);
        c.taps.push_back(r.dx0 * cs + r.dy);
      }
    }
    return c;
  }
  /// template_sum(t, p0 + (k, 0)) cast to float, for k < count, into out[k * stride]; `c` is
  /// compile(t). Bit for bit the same numbers: each pixel adds the same differences in the
  /// same order, only many parent pixels are processed side by side (detail::row_chunk).
  /// Parents whose rectangle leaves the image take template_sum.
  void template_row(const limb_template& t, const compiled_template& c, const point2i& p0, index_t count,
                    float* out, std::ptrdiff_t stride = 1) const {
    template_row_impl(t, c, p0, count, out, stride);
  }
  /// The same sums as doubles (out[k] = template_sum(t, p0 + (k, 0))).
  void template_row_sums(const limb_template& t, const compiled_template& c, const point2i& p0, index_t count,
                         double* out) const {
    template_row_impl(t, c, p0, count, out, 1);
  }
  /// Sum over the limb rectangle and the number of pixels it covers inside the image.
  [[nodiscard]] std::pair<double, index_t> limb_sum(const point2d& a, const point2d& b, double w) const {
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
    for (index_t y = 0; y < in.height(); ++y) {
      Storage acc = 0;
      rows_(y, 0) = 0;
      for (index_t x = 0; x < in.width(); ++x) {
        acc += to_storage(in(x, y));
        rows_(y, x + 1) = acc;
      }
    }
    // Column sums stored row-major by y (cols_(y, x) = sum of column x above row y), so the
    // same run at consecutive parent columns reads consecutive memory (see template_row).
    cols_.row(0).setZero();
    for (index_t y = 0; y < in.height(); ++y)
      for (index_t x = 0; x < in.width(); ++x) cols_(y + 1, x) = cols_(y, x) + to_storage(in(x, y));
  }
  // A pixel value in Storage units, and a sum of them back to a number.
  template <class T>
  [[nodiscard]] Storage stored(T v) const noexcept {
    if constexpr (fixed) {
      const double q = static_cast<double>(v) * scale_;
      return static_cast<Storage>(static_cast<std::int32_t>(q >= 0 ? q + 0.5 : q - 0.5));  // two's complement
    } else {
      return static_cast<double>(v);
    }
  }
  [[nodiscard]] double value(Storage s) const noexcept {
    if constexpr (fixed)
      return static_cast<double>(static_cast<std::int32_t>(s)) * quantum_;  // the exact sum fits in int32
    else
      return s;
  }

  template <class Out>
  void template_row_impl(const limb_template& t, const compiled_template& c, const point2i& p0, index_t count,
                         Out* out, std::ptrdiff_t stride) const {
    const index_t w = width(), h = height();
    index_t k0 = count, k1 = count;  // [k0, k1): parents whose rectangle lies inside
    if (p0.y() + c.lo_y >= 0 && p0.y() + c.hi_y < h) {
      k0 = std::clamp<index_t>(-c.lo_x - p0.x(), 0, count);
      k1 = std::clamp<index_t>(w - c.hi_x - p0.x(), k0, count);
    }
    for (index_t k = 0; k < k0; ++k) out[k * stride] = static_cast<Out>(template_sum(t, point2i(p0.x() + k, p0.y())));
    const Storage* base = c.by_columns ? cols_.data() + p0.y() * cols_.cols() + p0.x()
                                       : rows_.data() + p0.y() * rows_.cols() + p0.x();
    const std::size_t ntaps = c.taps.size();
    index_t k = k0;
    Storage chunk[detail::row_lanes];
    for (; k + detail::row_lanes <= k1; k += detail::row_lanes) {
      detail::row_chunk(base + k, c.taps.data(), ntaps, chunk);
      for (index_t i = 0; i < detail::row_lanes; ++i) out[(k + i) * stride] = static_cast<Out>(value(chunk[i]));
    }
    if (k < k1) {
      detail::row_tail(base + k, c.taps.data(), ntaps, k1 - k, chunk);
      for (index_t i = 0; i < k1 - k; ++i) out[(k + i) * stride] = static_cast<Out>(value(chunk[i]));
    }
    for (k = k1; k < count; ++k) out[k * stride] = static_cast<Out>(template_sum(t, point2i(p0.x() + k, p0.y())));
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
