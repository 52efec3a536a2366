#pragma once
// Exact scan conversion of triangles and axis-aligned squares (sec. 7.2 rendering).
//
// Vertices are snapped to a fixed-point grid of 1/256 pixel and every coverage decision
// is an exact 64-bit integer test of the pixel centre (coordinates.hpp: pixel (x, y) is
// sampled at (x, y)) against the three edge functions. A pixel centre exactly on an
// edge belongs to the triangle for which it lies inside after an infinitesimal nudge
// towards (-1, -epsilon): the tie rule "dy > 0, or dy == 0 and dx < 0" for an edge
// a -> b with the interior on its left (E > 0). The rule flips with the edge's
// direction, so two triangles sharing an edge (or a fan sharing a vertex) cover every
// pixel centre exactly once: no cracks, no double coverage.
//
// Each row is converted to one span [x0, x1) by exact integer division, so the cost
// is per covered pixel, not per pixel of the bounding box. Spans are clipped to a
// caller rectangle; nothing outside it is visited.
//
// Range: snapped coordinates must lie within +-2^21 pixels (the guard band) so that
// every edge-function product fits in 62 bits; snap() refuses points outside it.

#include <articulate/core/coordinates.hpp>
#include <articulate/core/rect.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>

namespace articulate::raster {

inline constexpr int subpixel_bits = 8;
inline constexpr std::int64_t subpixel_scale = std::int64_t{1} << subpixel_bits;
/// Largest |coordinate| in pixels that snap() accepts.
inline constexpr double guard_band = static_cast<double>(std::int64_t{1} << 21);

/// A vertex on the 1/256-pixel grid.
struct fixed_point {
  std::int64_t x = 0;
  std::int64_t y = 0;
  friend constexpr bool operator==(const fixed_point&, const fixed_point&) = default;
};

/// floor(a / b) for b > 0.
[[nodiscard]] constexpr std::int64_t floor_div(std::int64_t a, std::int64_t b) noexcept {
  const std::int64_t q = a / b;
  return (a % b != 0 && a < 0) ? q - 1 : q;
}
/// ceil(a / b) for b > 0.
[[nodiscard]] constexpr std::int64_t ceil_div(std::int64_t a, std::int64_t b) noexcept {
  const std::int64_t q = a / b;
  return (a % b != 0 && a > 0) ? q + 1 : q;
}

/// Snaps an image point to the fixed-point grid; false when it is not finite or lies
/// outside the guard band.
[[nodiscard]] inline bool snap(double x, double y, fixed_point& out) noexcept {
  if (!(std::fabs(x) < guard_band) || !(std::fabs(y) < guard_band)) return false;
  out.x = std::llround(x * static_cast<double>(subpixel_scale));
  out.y = std::llround(y * static_cast<double>(subpixel_scale));
  return true;
}

/// A pixel rectangle holding every pixel centre the triangle can cover (not clipped).
[[nodiscard]] constexpr rect triangle_bounds(const fixed_point& a, const fixed_point& b,
                                             const fixed_point& c) noexcept {
  const std::int64_t x0 = std::min({a.x, b.x, c.x}), x1 = std::max({a.x, b.x, c.x});
  const std::int64_t y0 = std::min({a.y, b.y, c.y}), y1 = std::max({a.y, b.y, c.y});
  const std::int64_t px0 = ceil_div(x0, subpixel_scale), px1 = floor_div(x1, subpixel_scale) + 1;
  const std::int64_t py0 = ceil_div(y0, subpixel_scale), py1 = floor_div(y1, subpixel_scale) + 1;
  return rect{static_cast<index_t>(px0), static_cast<index_t>(py0), static_cast<index_t>(px1 - px0),
              static_cast<index_t>(py1 - py0)};
}

namespace detail {
struct edge {
  std::int64_t step;  // E(x + 1) - E(x) along a row
  std::int64_t dx, ay, c0;
  std::int64_t threshold;  // E >= threshold covers (0 on a tie-winning edge, else 1)
};
// Edge p -> q with the interior on its left (E > 0).
// E(X, Y) = dx (Y - p.y) - dy (X - p.x); at X = x * 256: step * x + dx (Y - p.y) + dy p.x.
constexpr edge make_edge(const fixed_point& p, const fixed_point& q) noexcept {
  const std::int64_t dx = q.x - p.x, dy = q.y - p.y;
  const bool wins_tie = dy > 0 || (dy == 0 && dx < 0);
  return edge{-dy * subpixel_scale, dx, p.y, dy * p.x, wins_tie ? 0 : 1};
}

// floor(n / d) (d > 0) of a numerator n that grows by a fixed amount each row, kept as
// quotient and remainder and advanced without dividing: the quotient and remainder of
// the increment are added and one carry is propagated (Bresenham's exact stepping).
struct stepped_quotient {
  std::int64_t q = 0, r = 0;    // n = q d + r, 0 <= r < d
  std::int64_t dq = 0, dr = 0;  // increment = dq d + dr, 0 <= dr < d
  std::int64_t d = 1;
  stepped_quotient() = default;
  stepped_quotient(std::int64_t n, std::int64_t increment, std::int64_t divisor) noexcept
      : q(floor_div(n, divisor)), dq(floor_div(increment, divisor)), d(divisor) {
    r = n - q * d;
    dr = increment - dq * d;
  }
  void advance() noexcept {
    q += dq;
    r += dr;
    if (r >= d) {
      ++q;
      r -= d;
    }
  }
};

// Rows of the intersection of the edges' covered half-planes, clipped to `box`.
// Edge e covers x where step * x + base(y) >= threshold, base(y) = dx (256 y - ay) + c0:
//  step > 0: x >= ceil((threshold - base) / step) = floor((threshold - base + step - 1) / step)
//  step < 0: x <  floor((base - threshold) / -step) + 1
// Both numerators are affine in y, so each bound is one stepped_quotient: one exact
// division per edge per primitive, none per row.
template <std::size_t N, class Span>
void rasterize_edges(const edge (&edges)[N], const rect& box, Span&& span) {
  if (box.empty()) return;
  stepped_quotient lower[N], upper[N];
  const edge* level[N];  // step 0 (horizontal edges): E is constant along each row
  std::size_t n_lower = 0, n_upper = 0, n_level = 0;
  const std::int64_t Y0 = static_cast<std::int64_t>(box.y) * subpixel_scale;
  for (const edge& e : edges) {
    const std::int64_t base = e.dx * (Y0 - e.ay) + e.c0, rise = e.dx * subpixel_scale;
    if (e.step > 0)
      lower[n_lower++] = stepped_quotient(e.threshold - base + e.step - 1, -rise, e.step);
    else if (e.step < 0)
      upper[n_upper++] = stepped_quotient(base - e.threshold, rise, -e.step);
    else
      level[n_level++] = &e;
  }
  for (index_t y = box.y; y < box.bottom(); ++y) {
    std::int64_t lo = box.x, hi = box.right();
    for (std::size_t i = 0; i < n_lower; ++i) {
      lo = std::max(lo, lower[i].q);
      lower[i].advance();
    }
    for (std::size_t i = 0; i < n_upper; ++i) {
      hi = std::min(hi, upper[i].q + 1);
      upper[i].advance();
    }
    for (std::size_t i = 0; i < n_level; ++i)
      if (level[i]->dx * (static_cast<std::int64_t>(y) * subpixel_scale - level[i]->ay) + level[i]->c0 <
          level[i]->threshold)
        hi = lo;
    if (lo < hi) span(y, static_cast<index_t>(lo), static_cast<index_t>(hi));
  }
}
constexpr std::int64_t cross(const fixed_point& o, const fixed_point& a, const fixed_point& b) noexcept {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}
}  // namespace detail

/// Calls span(y, x0, x1) for every row y in `clip` with the half-open run of pixel
/// centres [x0, x1) (x0 < x1, inside `clip`) covered by the triangle abc, in either
/// winding. A degenerate (zero-area) triangle covers nothing.
template <class Span>
void rasterize_triangle(fixed_point a, fixed_point b, fixed_point c, const rect& clip, Span&& span) {
  const std::int64_t area2 = detail::cross(a, b, c);
  if (area2 == 0 || clip.empty()) return;
  if (area2 < 0) std::swap(b, c);  // interior on the left of every edge: E > 0
  const detail::edge edges[3] = {detail::make_edge(a, b), detail::make_edge(b, c),
                                 detail::make_edge(c, a)};
  detail::rasterize_edges(edges, intersect(triangle_bounds(a, b, c), clip), span);
}

/// The union of the triangles (v0 v1 v2) and (v0 v2 v3) in one pass. For a convex quad
/// this is the same coverage as the two rasterize_triangle calls, pixel for pixel: the
/// tie rule gives a centre on the shared diagonal to exactly one of the two triangles
/// iff it is inside the quad after the nudge, which is the quad's own rule. A quad
/// that snapping made non-convex (or degenerate) is drawn as the two triangles.
template <class Span>
void rasterize_quad(fixed_point v0, fixed_point v1, fixed_point v2, fixed_point v3, const rect& clip,
                    Span&& span) {
  if (clip.empty()) return;
  const std::int64_t c0 = detail::cross(v0, v1, v2), c1 = detail::cross(v1, v2, v3),
                     c2 = detail::cross(v2, v3, v0), c3 = detail::cross(v3, v0, v1);
  const bool convex = (c0 > 0 && c1 > 0 && c2 > 0 && c3 > 0) || (c0 < 0 && c1 < 0 && c2 < 0 && c3 < 0);
  if (!convex) {
    rasterize_triangle(v0, v1, v2, clip, span);
    rasterize_triangle(v0, v2, v3, clip, span);
    return;
  }
  if (c0 < 0) std::swap(v1, v3);  // counter-clockwise in (x right, y down): E > 0 inside
  const detail::edge edges[4] = {detail::make_edge(v0, v1), detail::make_edge(v1, v2),
                                 detail::make_edge(v2, v3), detail::make_edge(v3, v0)};
  const rect box = intersect(unite(triangle_bounds(v0, v1, v2), triangle_bounds(v0, v2, v3)), clip);
  detail::rasterize_edges(edges, box, span);
}

/// The pixels whose centres lie in [cx - hx, cx + hx) x [cy - hy, cy + hy) (not clipped).
/// Empty when the square is not finite or leaves the guard band.
[[nodiscard]] inline rect square_pixels(double cx, double cy, double hx, double hy) noexcept {
  const double x0 = std::ceil(cx - hx), x1 = std::ceil(cx + hx);
  const double y0 = std::ceil(cy - hy), y1 = std::ceil(cy + hy);
  if (!(std::fabs(x0) < guard_band && std::fabs(x1) < guard_band && std::fabs(y0) < guard_band &&
        std::fabs(y1) < guard_band) ||
      !(x1 > x0) || !(y1 > y0))
    return rect{};
  return rect{static_cast<index_t>(x0), static_cast<index_t>(y0), static_cast<index_t>(x1 - x0),
              static_cast<index_t>(y1 - y0)};
}

}  // namespace articulate::raster
