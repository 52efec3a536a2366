#pragma once
// The fixed-width limb rectangle Rect(x^i, x^j, w^ij) of thesis Fig. 4.1c rasterised into
// runs of pixels, relative to the parent joint's pixel: what the search's part costs sum
// (row_prefix_sums.hpp) and P_limb counts (sec. 4.7.2).
//
// Design: a limb rectangle is rotated, so an axis-aligned integral image cannot sum it
// with four look-ups. We rasterise it into one horizontal span per image row (the pixels
// whose centres lie inside the rectangle, found by intersecting the row with the four
// half-planes) and sum each span with a per-row prefix sum (a 1-D integral image per row,
// [88]'s idea along one axis). That is exact — it equals direct summation over the pixel
// centres inside — needs no angle discretisation and no per-angle tables, and costs
// O(rows crossed) = O(length + width) per rectangle.

#include <articulate/core/coordinates.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <utility>
#include <vector>

namespace articulate::search {

/// Calls f(y, x0, x1) for every row y with pixel centres (x, y), x0 <= x <= x1, inside the
/// rectangle of width w whose centre line runs from a to b, clipped to [0,width)x[0,height).
template <class F>
void for_each_limb_span(const point2d& a, const point2d& b, double w, index_t width, index_t height,
                        F&& f) {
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
    const index_t x1 =
        std::min<index_t>(width - 1, static_cast<index_t>(std::floor(hi + a.x() + eps)));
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
  const index_t reach =
      std::abs(offset.x()) + std::abs(offset.y()) + static_cast<index_t>(std::ceil(w)) + 2;
  // Rasterise in a virtual image whose origin is shifted so every span is in range.
  const point2d a(static_cast<double>(reach), static_cast<double>(reach));
  for_each_limb_span(a, a + offset.cast<double>(), w, 2 * reach + 1, 2 * reach + 1,
                     [&](index_t y, index_t x0, index_t x1) {
                       out.push_back({y - reach, x0 - reach, x1 - reach});
                     });
  return out;
}

/// A rasterised limb as runs along rows, or along columns when that needs fewer runs (a
/// steep limb crosses many rows but few columns): the same pixel set either way.
struct limb_template {
  bool by_columns = false;
  std::vector<limb_span> runs;  // by rows: (dy, dx0, dx1); by columns: (dx, dy0, dy1)
  index_t lo_x = 0, hi_x = 0, lo_y = 0, hi_y = 0;  // bounding box relative to the parent

  /// The pixels the limb covers (placed anywhere, borders aside).
  [[nodiscard]] index_t pixel_count() const noexcept {
    index_t n = 0;
    for (const auto& r : runs) n += r.dx1 - r.dx0 + 1;
    return n;
  }
};

/// The same pixels along the other axis: `runs` are one run per line (dy, dx0, dx1) in
/// increasing line order within lines [line_lo, line_hi], of a set convex along both axes
/// (as a rasterised rectangle is). Returns, for each cross coordinate lo..hi, the first
/// and last line whose run covers it (first > last where none does). A coordinate's first
/// line is the last one written going up and its last line the last one written going
/// down, so both are plain fills.
[[nodiscard]] inline std::vector<std::pair<index_t, index_t>> cross_runs(
    const std::vector<limb_span>& runs, index_t lo, index_t hi, index_t line_lo, index_t line_hi) {
  const auto n = static_cast<std::size_t>(std::max<index_t>(0, hi - lo + 1));
  std::vector<index_t> first(n, line_hi + 1), last(n, line_lo - 1);
  for (auto it = runs.rbegin(); it != runs.rend(); ++it)
    std::fill(first.begin() + (it->dx0 - lo), first.begin() + (it->dx1 - lo + 1), it->dy);
  for (const auto& r : runs)
    std::fill(last.begin() + (r.dx0 - lo), last.begin() + (r.dx1 - lo + 1), r.dy);
  std::vector<std::pair<index_t, index_t>> out(n);
  for (std::size_t c = 0; c < n; ++c) out[c] = {first[c], last[c]};
  return out;
}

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
  const auto columns = cross_runs(rows, t.lo_x, t.hi_x, t.lo_y, t.hi_y);
  t.by_columns = true;
  for (index_t k = 0; k < ncols; ++k) {
    const auto [first, last] = columns[static_cast<std::size_t>(k)];
    if (first <= last) t.runs.push_back({t.lo_x + k, first, last});
  }
  return t;
}

}  // namespace articulate::search
