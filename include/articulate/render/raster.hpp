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
//
// Ellipses (the images of a cylinder's end caps) are scan-converted row by row in double
// precision: a row's run is the interval between the two roots of the conic's quadratic
// in x. rasterize_quad_and_ellipses() gives the convex hull of a quad and two ellipses
// (a capped cylinder's silhouette) as one run per row.

#include <articulate/core/coordinates.hpp>
#include <articulate/core/rect.hpp>
#include <articulate/core/simd_dispatch.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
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
  // Rounded inline (coordinates.hpp: std::lround is a library call, and snapping is on the
  // per-proposal path).
  out.x = nearest_index(x * static_cast<double>(subpixel_scale));
  out.y = nearest_index(y * static_cast<double>(subpixel_scale));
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

// Rows of the intersection of the edges' covered half-planes, clipped to `box`.
// Edge e covers x where step * x + base(y) >= threshold, base(y) = dx (256 y - ay) + c0:
//  step > 0 (a left edge):  x >= ceil((threshold - base) / step)
//  step < 0 (a right edge): x <  floor((base - threshold) / -step) + 1
//  step = 0 (horizontal):   a condition on y alone, which narrows the rows.
// Each bound is floor(n(y) / d) of a numerator affine in y. It is kept as quotient and
// remainder and advanced row by row without dividing (Bresenham's exact stepping: add
// the quotient and remainder of the increment, propagate one carry), so a primitive
// costs one division per edge, none per row. The loops run over all N edges with
// branch-free selects, which keeps the state in registers.
// No widening: rows hold the edges' coverage alone.
struct no_widen {
  static constexpr bool active = false;
  void operator()(std::int64_t, std::int64_t&, std::int64_t&) const noexcept {}
};
// The edges' stepping state for the row loop: four lanes of 64-bit integers (N <= 4
// edges; a missing edge is a lane that bounds nothing), stepped together in vector
// registers (GNU vector extensions, which GCC and Clang have; the library needs their
// builtins elsewhere too, core/rect.hpp).
using edge_lanes = ::articulate::detail::vector_of<std::int64_t, 32>::type;
// The largest lane of v (overwritten). By reference: a 32-byte vector by value changes
// the ABI without AVX.
ARTICULATE_ALWAYS_INLINE std::int64_t max_lane(edge_lanes& v) noexcept {
#if ARTICULATE_HAS_SHUFFLEVECTOR
  edge_lanes t = __builtin_shufflevector(v, v, 2, 3, 0, 1);
  v = v > t ? v : t;
  t = __builtin_shufflevector(v, v, 1, 0, 3, 2);
  v = v > t ? v : t;
  return v[0];
#else
  return std::max(std::max(v[0], v[1]), std::max(v[2], v[3]));
#endif
}
template <std::size_t N, class Widen, class Span>
ARTICULATE_ALWAYS_INLINE void rasterize_edges_body(const edge (&edges)[N], rect box,
                                                   const Widen& widen, Span& span) {
  std::int64_t q[N], r[N], dq[N], dr[N], d[N];
  bool left[N], right[N];
  std::int64_t y_begin = box.y, y_end = box.bottom();
  const std::int64_t Y0 = static_cast<std::int64_t>(box.y) * subpixel_scale;
  for (std::size_t i = 0; i < N; ++i) {
    const edge& e = edges[i];
    const std::int64_t base = e.dx * (Y0 - e.ay) + e.c0, rise = e.dx * subpixel_scale;
    std::int64_t n = 0, inc = 0;
    left[i] = e.step > 0;
    right[i] = e.step < 0;
    if (left[i]) {
      n = e.threshold - base + e.step - 1;
      inc = -rise;
      d[i] = e.step;
    } else if (right[i]) {
      n = base - e.threshold;
      inc = rise;
      d[i] = -e.step;
    } else {  // covered rows: dx (256 y - ay) + c0 >= threshold, i.e. dx 256 y >= m
      d[i] = 1;
      const std::int64_t m = e.threshold - e.c0 + e.dx * e.ay, scale = e.dx * subpixel_scale;
      if (scale > 0)
        y_begin = std::max(y_begin, -floor_div(-m, scale));  // ceil
      else if (scale < 0)
        y_end = std::min(y_end, floor_div(-m, -scale) + 1);  // y <= m / scale
      else if (m > 0)
        y_end = y_begin;  // degenerate edge that covers nothing
    }
    q[i] = floor_div(n, d[i]);
    r[i] = n - q[i] * d[i];
    dq[i] = floor_div(inc, d[i]);
    dr[i] = inc - dq[i] * d[i];
  }
  // Widen::active: every row of the box is visited and widen(y, lo, hi) may grow the
  // edges' run [lo, hi) (empty when lo >= hi) to a run of the box.
  const std::int64_t y_last = Widen::active ? std::int64_t{box.bottom()} : y_end;
  const auto emit = [&](std::int64_t y, std::int64_t lo, std::int64_t hi) {
    if constexpr (Widen::active) {
      if (y < y_begin || y >= y_end) hi = lo;
      widen(y, lo, hi);
      if (lo < hi)
        span(static_cast<index_t>(y), static_cast<index_t>(lo), static_cast<index_t>(hi));
    } else if (y >= y_begin && lo < hi) {
      span(static_cast<index_t>(y), static_cast<index_t>(lo), static_cast<index_t>(hi));
    }
  };
  static_assert(N <= 4);
  // Lane i: edge i's quotient and remainder, their steps and the divisor less one (a
  // carry is r > d - 1). A left edge's lane bounds the run from below by q, a right
  // edge's from above by q + 1, held negated so that a maximum over the lanes finds
  // either bound. Lanes without an edge (or with a horizontal one) bound nothing.
  constexpr std::int64_t none = std::numeric_limits<std::int64_t>::min();
  edge_lanes vq{}, vr{}, vdq{}, vdr{}, vd{}, vleft{}, vright{};
  for (std::size_t i = 0; i < N; ++i) {
    vq[i] = q[i];
    vr[i] = r[i];
    vdq[i] = dq[i];
    vdr[i] = dr[i];
    vd[i] = d[i];
    vleft[i] = left[i] ? -1 : 0;
    vright[i] = right[i] ? -1 : 0;
  }
  for (std::size_t i = N; i < 4; ++i) vd[i] = 1;
  const edge_lanes vd1 = vd - 1;
  const edge_lanes lower_fill = (edge_lanes{} + none) & ~vleft;
  const edge_lanes upper_fill = (edge_lanes{} + none) & ~vright;
  for (std::int64_t y = box.y; y < y_last; ++y) {
    edge_lanes lower_lanes = (vq & vleft) | lower_fill;
    edge_lanes upper_lanes = (-(vq + 1) & vright) | upper_fill;
    const std::int64_t lower = max_lane(lower_lanes), upper = max_lane(upper_lanes);
    const std::int64_t lo = std::max<std::int64_t>(box.x, lower);
    const std::int64_t hi =
        upper == none ? std::int64_t{box.right()} : std::min<std::int64_t>(box.right(), -upper);
    vq += vdq;
    vr += vdr;
    const edge_lanes carry = vr > vd1;  // -1 where it carries
    vq -= carry;
    vr -= vd & carry;
    emit(y, lo, hi);
  }
}
#if ARTICULATE_AVX2_DISPATCH
template <std::size_t N, class Widen, class Span>
ARTICULATE_TARGET_AVX2 void rasterize_edges_avx2(const edge (&edges)[N], rect box,
                                                 const Widen& widen, Span& span) {
  rasterize_edges_body(edges, box, widen, span);
}
#endif
// rasterize_edges_body, compiled for AVX2 when the CPU has it (simd_dispatch.hpp): the
// same integers either way.
template <std::size_t N, class Widen, class Span>
void rasterize_edges(const edge (&edges)[N], rect box, const Widen& widen, Span&& span) {
#if ARTICULATE_AVX2_DISPATCH
  if (use_avx2()) return rasterize_edges_avx2(edges, box, widen, span);
#endif
  rasterize_edges_body(edges, box, widen, span);
}
constexpr std::int64_t cross(const fixed_point& o, const fixed_point& a,
                             const fixed_point& b) noexcept {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}
}  // namespace detail

/// Calls span(y, x0, x1) for every row y in `clip` with the half-open run of pixel
/// centres [x0, x1) (x0 < x1, inside `clip`) covered by the triangle abc, in either
/// winding. A degenerate (zero-area) triangle covers nothing.
template <class Span>
void rasterize_triangle(fixed_point a, fixed_point b, fixed_point c, const rect& clip,
                        Span&& span) {
  const std::int64_t area2 = detail::cross(a, b, c);
  if (area2 == 0 || clip.empty()) return;
  if (area2 < 0) std::swap(b, c);  // interior on the left of every edge: E > 0
  const detail::edge edges[3] = {detail::make_edge(a, b), detail::make_edge(b, c),
                                 detail::make_edge(c, a)};
  detail::rasterize_edges(edges, intersect(triangle_bounds(a, b, c), clip), detail::no_widen{},
                          span);
}

/// The union of the triangles (v0 v1 v2) and (v0 v2 v3) in one pass. For a convex quad
/// this is the same coverage as the two rasterize_triangle calls, pixel for pixel: the
/// tie rule gives a centre on the shared diagonal to exactly one of the two triangles
/// iff it is inside the quad after the nudge, which is the quad's own rule. A quad
/// that snapping made non-convex (or degenerate) is drawn as the two triangles.
template <class Span>
void rasterize_quad(fixed_point v0, fixed_point v1, fixed_point v2, fixed_point v3,
                    const rect& clip, Span&& span) {
  if (clip.empty()) return;
  const std::int64_t c0 = detail::cross(v0, v1, v2), c1 = detail::cross(v1, v2, v3),
                     c2 = detail::cross(v2, v3, v0), c3 = detail::cross(v3, v0, v1);
  const bool convex =
      (c0 > 0 && c1 > 0 && c2 > 0 && c3 > 0) || (c0 < 0 && c1 < 0 && c2 < 0 && c3 < 0);
  if (!convex) {
    rasterize_triangle(v0, v1, v2, clip, span);
    rasterize_triangle(v0, v2, v3, clip, span);
    return;
  }
  if (c0 < 0) std::swap(v1, v3);  // counter-clockwise in (x right, y down): E > 0 inside
  const detail::edge edges[4] = {detail::make_edge(v0, v1), detail::make_edge(v1, v2),
                                 detail::make_edge(v2, v3), detail::make_edge(v3, v0)};
  const rect box = intersect(unite(triangle_bounds(v0, v1, v2), triangle_bounds(v0, v2, v3)), clip);
  detail::rasterize_edges(edges, box, detail::no_widen{}, span);
}

/// An affine function of the pixel position (x, y): x_coef x + y_coef y + constant.
struct affine_form {
  double x_coef = 0, y_coef = 0, constant = 0;
  [[nodiscard]] constexpr double operator()(double x, double y) const noexcept {
    return x_coef * x + y_coef * y + constant;
  }
  friend constexpr bool operator==(const affine_form&, const affine_form&) = default;
};

/// A filled ellipse of the image: the pixel centres (x, y) with U^2 + V^2 <= G^2 for three
/// affine forms U, V, G (the image of a flat disc in front of the camera: U, V its in-plane
/// coordinates and G the ray's rate across its plane, all times the ray parameter). Kept as
/// the quadratic in x of each row, in coordinates relative to an origin (ox, oy) near the
/// centre, which keeps the per-row roots accurate far from the image origin:
///   F = alpha X^2 + 2 beta(Y) X + gamma(Y), X = x - ox, Y = y - oy,
///   beta(Y) = b1 Y + b0, discriminant beta^2 - alpha gamma = (d2 Y + 2 d1) Y + d0.
struct ellipse {
  double ox = 0, oy = 0;
  double inv_alpha = 0;  ///< 1 / alpha (alpha > 0 for a bounded ellipse)
  double b1 = 0, b0 = 0;
  double d2 = 0, d1 = 0, d0 = 0;
  rect pixels{};  ///< holds every pixel it covers (not clipped); empty: it covers none
  friend constexpr bool operator==(const ellipse&, const ellipse&) = default;
};

namespace detail {
// ceil(v) for a finite v well inside the int64 range.
[[nodiscard]] inline std::int64_t ceil_index(double v) noexcept {
  const auto i = static_cast<std::int64_t>(v);  // rounds towards zero
  return static_cast<double>(i) < v ? i + 1 : i;
}
// The interval [lo, hi] of t where (a2 t + 2 a1) t + a0 >= 0 for a2 < 0; false if none.
[[nodiscard]] inline bool quadratic_support(double a2, double a1, double a0, double& lo,
                                            double& hi) noexcept {
  const double disc = a1 * a1 - a2 * a0;
  if (!(a2 < 0) || !(disc >= 0)) return false;
  const double s = std::sqrt(disc);
  lo = (-a1 + s) / a2;  // a2 < 0: the smaller root
  hi = (-a1 - s) / a2;
  return std::isfinite(lo) && std::isfinite(hi);
}
}  // namespace detail

/// The ellipse U^2 + V^2 <= G^2 (forms in pixel coordinates), held relative to the origin
/// (ox, oy). An ellipse that is degenerate (no area) or unbounded (not the image of a disc
/// wholly in front of the camera) covers nothing. False when it reaches outside the guard
/// band (then `out` is empty).
[[nodiscard]] inline bool make_ellipse(const affine_form& u, const affine_form& v,
                                       const affine_form& g, double ox, double oy,
                                       ellipse& out) noexcept {
  out = ellipse{};
  out.ox = ox;
  out.oy = oy;
  // The forms' values at the origin: the constants of the local coordinates.
  const double uc = u(ox, oy), vc = v(ox, oy), gc = g(ox, oy);
  const double alpha = u.x_coef * u.x_coef + v.x_coef * v.x_coef - g.x_coef * g.x_coef;
  const double c2 = u.y_coef * u.y_coef + v.y_coef * v.y_coef - g.y_coef * g.y_coef;
  const double b1 = u.x_coef * u.y_coef + v.x_coef * v.y_coef - g.x_coef * g.y_coef;
  const double b0 = u.x_coef * uc + v.x_coef * vc - g.x_coef * gc;
  const double c1 = u.y_coef * uc + v.y_coef * vc - g.y_coef * gc;
  const double c0 = uc * uc + vc * vc - gc * gc;
  if (!(alpha > 0) || !(c2 > 0)) return true;
  // Rows: where the discriminant of the row's quadratic is >= 0; columns likewise with
  // the roles of x and y exchanged.
  const double d2 = b1 * b1 - alpha * c2;
  double y0 = 0, y1 = 0, x0 = 0, x1 = 0;
  if (!detail::quadratic_support(d2, b1 * b0 - alpha * c1, b0 * b0 - alpha * c0, y0, y1) ||
      !detail::quadratic_support(d2, b1 * c1 - c2 * b0, c1 * c1 - c2 * c0, x0, x1))
    return true;
  x0 += ox;
  x1 += ox;
  y0 += oy;
  y1 += oy;
  if (!(std::fabs(x0) < guard_band && std::fabs(x1) < guard_band && std::fabs(y0) < guard_band &&
        std::fabs(y1) < guard_band))
    return false;
  // One pixel of margin on each side for the rounding of the per-row roots, which are
  // clamped to this rectangle.
  const std::int64_t px0 = detail::ceil_index(x0) - 1, px1 = detail::ceil_index(x1) + 1;
  const std::int64_t py0 = detail::ceil_index(y0) - 1, py1 = detail::ceil_index(y1) + 1;
  out.inv_alpha = 1.0 / alpha;
  out.b1 = b1;
  out.b0 = b0;
  out.d2 = d2;
  out.d1 = b1 * b0 - alpha * c1;
  out.d0 = b0 * b0 - alpha * c0;
  out.pixels = rect{static_cast<index_t>(px0), static_cast<index_t>(py0),
                    static_cast<index_t>(px1 - px0), static_cast<index_t>(py1 - py0)};
  return true;
}

/// Row y's run [lo, hi) of the ellipse: the pixel centres x_lo <= x < x_hi between the
/// roots, inside e.pixels; lo >= hi when the row holds none.
inline void ellipse_row(const ellipse& e, std::int64_t y, std::int64_t& lo,
                        std::int64_t& hi) noexcept {
  lo = hi = 0;
  if (y < e.pixels.y || y >= e.pixels.bottom()) return;
  const double t = static_cast<double>(y) - e.oy;
  const double delta = (e.d2 * t + 2.0 * e.d1) * t + e.d0;
  if (!(delta >= 0)) return;
  const double s = std::sqrt(delta), beta = e.b1 * t + e.b0;
  const auto left = static_cast<double>(e.pixels.x), right = static_cast<double>(e.pixels.right());
  const double x0 = std::clamp(e.ox - (beta + s) * e.inv_alpha, left, right);
  const double x1 = std::clamp(e.ox + (s - beta) * e.inv_alpha, left, right);
  lo = detail::ceil_index(x0);
  hi = detail::ceil_index(x1);
}

namespace detail {
// Widens a row's run to the hull of it and the ellipses' runs, clipped to [x0, x1).
struct ellipses_widen {
  static constexpr bool active = true;
  const ellipse* e0;
  const ellipse* e1;
  std::int64_t x0, x1;
  // Inlined into every row loop (the loop's state stays in registers across the call).
  ARTICULATE_ALWAYS_INLINE void operator()(std::int64_t y, std::int64_t& lo,
                                           std::int64_t& hi) const noexcept {
    for (const ellipse* e : {e0, e1}) {
      std::int64_t a = 0, b = 0;
      ellipse_row(*e, y, a, b);
      a = std::max(a, x0);
      b = std::min(b, x1);
      if (a >= b) continue;
      const bool had = lo < hi;
      lo = had ? std::min(lo, a) : a;
      hi = had ? std::max(hi, b) : b;
    }
  }
};
}  // namespace detail

/// The silhouette of a capped cylinder: calls span(y, x0, x1) for every row y of `clip`
/// with the run [x0, x1) (x0 < x1, inside `clip`) of the convex hull of the quad
/// v0 v1 v2 v3 (when `quad`) and the ellipses e0, e1 (its end caps' images). The quad's
/// edges v0 v1 and v2 v3 are the outline's two straight parts; its corners v0, v3 lie on
/// e0's outline and v1, v2 on e1's, so the hull is the union of the three and a row's run
/// is the span of their runs in that row (the quad's by the exact rule of
/// rasterize_quad, the ellipses' by ellipse_row). Without the quad (the camera inside the
/// cylinder's tube, where the near cap's ellipse holds the far one's), or with one that
/// snapping made non-convex (degenerate to within the 1/256-pixel grid), a row's run spans
/// the ellipses' runs alone.
template <class Span>
void rasterize_quad_and_ellipses(bool quad, fixed_point v0, fixed_point v1, fixed_point v2,
                                 fixed_point v3, const ellipse& e0, const ellipse& e1,
                                 const rect& clip, Span&& span) {
  if (clip.empty()) return;
  const rect caps = unite(e0.pixels, e1.pixels);
  if (quad) {
    const std::int64_t c0 = detail::cross(v0, v1, v2), c1 = detail::cross(v1, v2, v3),
                       c2 = detail::cross(v2, v3, v0), c3 = detail::cross(v3, v0, v1);
    quad = (c0 > 0 && c1 > 0 && c2 > 0 && c3 > 0) || (c0 < 0 && c1 < 0 && c2 < 0 && c3 < 0);
    if (quad && c0 < 0) std::swap(v1, v3);  // counter-clockwise: E > 0 inside
  }
  const rect box = intersect(
      quad ? unite(unite(triangle_bounds(v0, v1, v2), triangle_bounds(v0, v2, v3)), caps) : caps,
      clip);
  if (box.empty()) return;
  const detail::ellipses_widen widen{&e0, &e1, box.x, box.right()};
  if (quad) {
    const detail::edge edges[4] = {detail::make_edge(v0, v1), detail::make_edge(v1, v2),
                                   detail::make_edge(v2, v3), detail::make_edge(v3, v0)};
    detail::rasterize_edges(edges, box, widen, span);
    return;
  }
  for (std::int64_t y = box.y; y < box.bottom(); ++y) {
    std::int64_t lo = 0, hi = 0;
    widen(y, lo, hi);
    if (lo < hi) span(static_cast<index_t>(y), static_cast<index_t>(lo), static_cast<index_t>(hi));
  }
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
