#include <articulate/core/image.hpp>
#include <articulate/core/random.hpp>
#include <articulate/core/simd_dispatch.hpp>
#include <articulate/render/raster.hpp>

#include "test_support.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

using namespace articulate;
using raster::fixed_point;

namespace {
// Oracle: the tie rule evaluated directly per pixel centre, in exact integers, with
// no spans and no division: inside iff E(p + eps) > 0 on every edge for the nudge
// eps = (-delta, -delta^2), delta -> 0+, with the interior on the left (E > 0).
bool inside_edge(const fixed_point& a, const fixed_point& b, std::int64_t px, std::int64_t py) {
  const std::int64_t dx = b.x - a.x, dy = b.y - a.y;
  const std::int64_t e = dx * (py - a.y) - dy * (px - a.x);
  if (e != 0) return e > 0;
  if (dy != 0) return dy > 0;  // dE/d(eps) ~ dy * delta dominates
  return dx < 0;               // then -dx * delta^2
}
bool inside_triangle(fixed_point a, fixed_point b, fixed_point c, index_t x, index_t y) {
  const std::int64_t area2 = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
  if (area2 == 0) return false;
  if (area2 < 0) std::swap(b, c);
  const std::int64_t px = x * raster::subpixel_scale, py = y * raster::subpixel_scale;
  return inside_edge(a, b, px, py) && inside_edge(b, c, px, py) && inside_edge(c, a, px, py);
}

fixed_point random_vertex(random_engine& g, double lo, double hi, bool on_grid) {
  fixed_point p;
  const double x = uniform(g, lo, hi), y = uniform(g, lo, hi);
  if (on_grid) {  // integer and half-integer coordinates: many exact ties
    p.x = static_cast<std::int64_t>(std::lround(x * 2)) * raster::subpixel_scale / 2;
    p.y = static_cast<std::int64_t>(std::lround(y * 2)) * raster::subpixel_scale / 2;
  } else {
    REQUIRE(raster::snap(x, y, p));
  }
  return p;
}

void accumulate(image<int>& count, fixed_point a, fixed_point b, fixed_point c, const rect& clip) {
  raster::rasterize_triangle(a, b, c, clip, [&](index_t y, index_t x0, index_t x1) {
    REQUIRE(x0 < x1);
    REQUIRE(clip.contains(x0, y));
    REQUIRE(clip.contains(x1 - 1, y));
    for (index_t x = x0; x < x1; ++x) ++count(y, x);
  });
}
}  // namespace

TEST_CASE("raster: floor and ceil division") {
  CHECK(raster::floor_div(7, 2) == 3);
  CHECK(raster::floor_div(-7, 2) == -4);
  CHECK(raster::floor_div(-8, 2) == -4);
  CHECK(raster::ceil_div(7, 2) == 4);
  CHECK(raster::ceil_div(-7, 2) == -3);
  CHECK(raster::ceil_div(8, 2) == 4);
}

TEST_CASE("raster: triangles reaching the guard band match the oracle inside the image") {
  random_engine g(5);
  const index_t w = 24, h = 20;
  const double far = 0.999 * raster::guard_band;
  for (int k = 0; k < 300; ++k) {
    // One to three vertices far outside the image, the others inside or near it.
    fixed_point v[3];
    for (auto& p : v) {
      const bool is_far = uniform01(g) < 0.6;
      REQUIRE(raster::snap(is_far ? uniform(g, -far, far) : uniform(g, -3.0, 27.0),
                           is_far ? uniform(g, -far, far) : uniform(g, -3.0, 23.0), p));
    }
    image<int> count = image<int>::Zero(h, w);
    accumulate(count, v[0], v[1], v[2], rect{0, 0, w, h});
    for (index_t y = 0; y < h; ++y)
      for (index_t x = 0; x < w; ++x)
        REQUIRE(count(y, x) == (inside_triangle(v[0], v[1], v[2], x, y) ? 1 : 0));
  }
}

TEST_CASE("raster: triangles match the per-pixel edge-function oracle") {
  random_engine g(3);
  const index_t w = 40, h = 30;
  for (int k = 0; k < 400; ++k) {
    const bool grid = k % 2 == 0;
    const fixed_point a = random_vertex(g, -5, 45, grid), b = random_vertex(g, -5, 45, grid),
                      c = random_vertex(g, -5, 45, grid);
    image<int> count = image<int>::Zero(h, w);
    accumulate(count, a, b, c, rect{0, 0, w, h});
    for (index_t y = 0; y < h; ++y)
      for (index_t x = 0; x < w; ++x)
        REQUIRE(count(y, x) == (inside_triangle(a, b, c, x, y) ? 1 : 0));
  }
}

TEST_CASE("raster: two triangles of a quad neither crack nor overlap") {
  // Coverage count on random convex and non-convex quads split along a diagonal, and
  // on both diagonals of convex ones: every pixel is covered 0 or 1 times, and the
  // union equals the oracle's coverage of the two triangles.
  random_engine g(5);
  const index_t w = 48, h = 36;
  std::int64_t shared_edge_pixels = 0;
  for (int k = 0; k < 600; ++k) {
    const bool grid = k % 3 != 0;
    const fixed_point v0 = random_vertex(g, -6, 54, grid), v1 = random_vertex(g, -6, 54, grid),
                      v2 = random_vertex(g, -6, 54, grid), v3 = random_vertex(g, -6, 54, grid);
    image<int> count = image<int>::Zero(h, w);
    const rect full{0, 0, w, h};
    accumulate(count, v0, v1, v2, full);
    accumulate(count, v0, v2, v3, full);
    for (index_t y = 0; y < h; ++y)
      for (index_t x = 0; x < w; ++x) {
        const bool t1 = inside_triangle(v0, v1, v2, x, y), t2 = inside_triangle(v0, v2, v3, x, y);
        // Triangles (v0 v1 v2) and (v0 v2 v3) overlap only if the quad folds over; for
        // a simple quad (opposite sides of the diagonal) the count is 0 or 1.
        REQUIRE(count(y, x) == (t1 ? 1 : 0) + (t2 ? 1 : 0));
        const std::int64_t s1 = (v2.x - v0.x) * (v1.y - v0.y) - (v2.y - v0.y) * (v1.x - v0.x);
        const std::int64_t s3 = (v2.x - v0.x) * (v3.y - v0.y) - (v2.y - v0.y) * (v3.x - v0.x);
        if ((s1 > 0 && s3 < 0) || (s1 < 0 && s3 > 0)) {
          REQUIRE(count(y, x) <= 1);
          // A pixel centre exactly on the shared diagonal is covered exactly once.
          const std::int64_t px = x * raster::subpixel_scale, py = y * raster::subpixel_scale;
          const std::int64_t e = (v2.x - v0.x) * (py - v0.y) - (v2.y - v0.y) * (px - v0.x);
          // Independent of the tie rule: a centre strictly inside the quad's outline
          // (all four outline edge functions of one sign; the diagonal is not one of
          // them) must be covered, so the diagonal has no crack.
          const fixed_point q[4] = {v0, v1, v2, v3};
          int positive = 0, negative = 0;
          for (int i = 0; i < 4; ++i) {
            const fixed_point &a = q[i], &b = q[(i + 1) % 4];
            const std::int64_t ei = (b.x - a.x) * (py - a.y) - (b.y - a.y) * (px - a.x);
            positive += ei > 0;
            negative += ei < 0;
          }
          if (positive == 4 || negative == 4) {
            REQUIRE(count(y, x) == 1);
            if (e == 0) ++shared_edge_pixels;
          }
        }
      }
  }
  CHECK(shared_edge_pixels > 50);  // the grid vertices do produce exact ties
}

TEST_CASE("raster: rasterize_quad covers exactly the two triangles") {
  random_engine g(13);
  const index_t w = 48, h = 36;
  int convex = 0;
  for (int k = 0; k < 1500; ++k) {
    const bool grid = k % 2 == 0;
    const fixed_point v0 = random_vertex(g, -6, 54, grid), v1 = random_vertex(g, -6, 54, grid),
                      v2 = random_vertex(g, -6, 54, grid), v3 = random_vertex(g, -6, 54, grid);
    image<int> tris = image<int>::Zero(h, w), quad = image<int>::Zero(h, w);
    const rect clip{2, 1, w - 5, h - 3};
    accumulate(tris, v0, v1, v2, clip);
    accumulate(tris, v0, v2, v3, clip);
    raster::rasterize_quad(v0, v1, v2, v3, clip, [&](index_t y, index_t x0, index_t x1) {
      REQUIRE(x0 < x1);
      for (index_t x = x0; x < x1; ++x) ++quad(y, x);
    });
    const std::int64_t a = (v1.x - v0.x) * (v2.y - v0.y) - (v1.y - v0.y) * (v2.x - v0.x);
    const std::int64_t b = (v2.x - v0.x) * (v3.y - v0.y) - (v2.y - v0.y) * (v3.x - v0.x);
    if ((a > 0 && b > 0) || (a < 0 && b < 0)) ++convex;  // same winding: a simple quad
    REQUIRE((tris == quad).all());
  }
  CHECK(convex > 300);
}

TEST_CASE("raster: the SSE2 and AVX2 instances of the edge stepping match the oracle") {
  // Triangles (three edge lanes and an empty one) and quads (four), with many exact ties
  // on the grid and vertices out to the guard band, through the baseline instance and
  // the AVX2 one: every pixel as the per-pixel edge-function oracle says.
  random_engine g(41);
  const index_t w = 36, h = 28;
  const double far = 0.999 * raster::guard_band;
  for (const bool avx2 : {false, true}) {
    allow_avx2(avx2);
    if (avx2 && !use_avx2()) MESSAGE("this CPU has no AVX2: its instance is the baseline's");
    for (int k = 0; k < 600; ++k) {
      const bool grid = k % 3 != 0, is_far = k % 5 == 0;
      fixed_point v[4];
      for (auto& p : v) {
        if (is_far && uniform01(g) < 0.5) {
          const double x = uniform(g, -far, far), y = uniform(g, -far, far);
          REQUIRE(raster::snap(x, y, p));
        } else {
          p = random_vertex(g, -4, 40, grid);
        }
      }
      const rect clip{1, 2, w - 3, h - 4};
      image<int> tri = image<int>::Zero(h, w), quad = image<int>::Zero(h, w);
      accumulate(tri, v[0], v[1], v[2], clip);
      raster::rasterize_quad(v[0], v[1], v[2], v[3], clip, [&](index_t y, index_t x0, index_t x1) {
        REQUIRE(x0 < x1);
        REQUIRE(clip.contains(x0, y));
        REQUIRE(clip.contains(x1 - 1, y));
        for (index_t x = x0; x < x1; ++x) ++quad(y, x);
      });
      for (index_t y = 0; y < h; ++y)
        for (index_t x = 0; x < w; ++x) {
          const bool in_clip = clip.contains(x, y);
          REQUIRE(tri(y, x) == (in_clip && inside_triangle(v[0], v[1], v[2], x, y) ? 1 : 0));
          const int quad_oracle = (inside_triangle(v[0], v[1], v[2], x, y) ? 1 : 0) +
                                  (inside_triangle(v[0], v[2], v[3], x, y) ? 1 : 0);
          REQUIRE(quad(y, x) == (in_clip ? quad_oracle : 0));
        }
    }
  }
  allow_avx2(true);
}

TEST_CASE("raster: a triangle fan around a shared vertex tiles its polygon once") {
  // A regular polygon on the half-pixel grid, centred on a pixel centre, cut into a fan
  // of triangles from the centre: every pixel is covered at most once, and the centre
  // pixel (on every shared edge) exactly once.
  const index_t w = 41, h = 41;
  for (int n = 3; n <= 12; ++n) {
    image<int> count = image<int>::Zero(h, w);
    const fixed_point centre{20 * raster::subpixel_scale, 20 * raster::subpixel_scale};
    std::vector<fixed_point> ring;
    for (int i = 0; i < n; ++i) {
      const double a = 2 * 3.14159265358979 * i / n;
      fixed_point p;
      REQUIRE(raster::snap(20 + 15 * std::cos(a), 20 + 15 * std::sin(a), p));
      ring.push_back(p);
    }
    for (int i = 0; i < n; ++i)
      accumulate(count, centre, ring[static_cast<std::size_t>(i)],
                 ring[static_cast<std::size_t>((i + 1) % n)], rect{0, 0, w, h});
    CHECK(count.maxCoeff() == 1);
    CHECK(count(20, 20) == 1);
  }
}

TEST_CASE("raster: clipping returns exactly the clipped coverage") {
  random_engine g(9);
  const index_t w = 40, h = 30;
  for (int k = 0; k < 200; ++k) {
    const fixed_point a = random_vertex(g, -5, 45, false), b = random_vertex(g, -5, 45, false),
                      c = random_vertex(g, -5, 45, false);
    const index_t cx = static_cast<index_t>(uniform_index(g, 30)),
                  cy = static_cast<index_t>(uniform_index(g, 20));
    const rect clip{cx, cy, static_cast<index_t>(1 + uniform_index(g, 10)),
                    static_cast<index_t>(1 + uniform_index(g, 10))};
    image<int> full = image<int>::Zero(h, w), clipped = image<int>::Zero(h, w);
    accumulate(full, a, b, c, rect{0, 0, w, h});
    accumulate(clipped, a, b, c, clip);
    for (index_t y = 0; y < h; ++y)
      for (index_t x = 0; x < w; ++x)
        REQUIRE(clipped(y, x) == (clip.contains(x, y) ? full(y, x) : 0));
    // The bounds hold every covered pixel.
    const rect bounds = raster::triangle_bounds(a, b, c);
    for (index_t y = 0; y < h; ++y)
      for (index_t x = 0; x < w; ++x)
        if (full(y, x) != 0) REQUIRE(bounds.contains(x, y));
  }
}

TEST_CASE("raster: snap refuses non-finite points and the guard band; squares") {
  fixed_point p;
  CHECK_FALSE(raster::snap(std::numeric_limits<double>::quiet_NaN(), 0, p));
  CHECK_FALSE(raster::snap(0, std::numeric_limits<double>::infinity(), p));
  CHECK_FALSE(raster::snap(3e6, 0, p));
  CHECK(raster::snap(-1.5, 2.25, p));
  CHECK(p == fixed_point{-384, 576});
  // Snapping rounds to the nearest 1/256 pixel as std::llround does, halves away from zero,
  // on halves and on random points in the guard band.
  for (const double v :
       {0.5, -0.5, 1.5, -1.5, 2.5, -2.5, 0.0, -0.0, 3.0, -7.25, 0.49999999999999994}) {
    REQUIRE(raster::snap(v / 256.0, 0.0, p));
    CHECK(p.x == std::llround(v));
  }
  random_engine g(3);
  for (int i = 0; i < 10000; ++i) {
    const double x = uniform(g, -raster::guard_band, raster::guard_band),
                 y = uniform(g, -raster::guard_band, raster::guard_band);
    REQUIRE(raster::snap(x, y, p));
    REQUIRE(p.x == std::llround(x * 256.0));
    REQUIRE(p.y == std::llround(y * 256.0));
  }
  // Square [1.5, 4.5) x [2, 3): centres x = 2, 3, 4 and y = 2.
  CHECK(raster::square_pixels(3.0, 2.5, 1.5, 0.5) == rect{2, 2, 3, 1});
  CHECK(raster::square_pixels(0, 0, std::numeric_limits<double>::quiet_NaN(), 1).empty());
  CHECK(raster::square_pixels(0, 0, 1e9, 1).empty());
  CHECK(raster::square_pixels(0, 0, 0.0, 0.0).empty());
}

namespace {
// The ellipse of centre (cx, cy), semi-axes ra, rb, turned by angle t, as U^2 + V^2 <= G^2.
struct test_ellipse {
  double cx, cy, ra, rb, t;
  [[nodiscard]] raster::affine_form u() const {
    const double c = std::cos(t) / ra, s = std::sin(t) / ra;
    return {c, s, -c * cx - s * cy};
  }
  [[nodiscard]] raster::affine_form v() const {
    const double c = std::cos(t) / rb, s = std::sin(t) / rb;
    return {-s, c, s * cx - c * cy};
  }
  // F = U^2 + V^2 - 1 at (x, y).
  [[nodiscard]] double f(double x, double y) const {
    const double a = u()(x, y), b = v()(x, y);
    return a * a + b * b - 1.0;
  }
};
}  // namespace

TEST_CASE("raster: ellipses cover exactly the pixel centres inside them") {
  // Random ellipses (semi-axes 0.3-30 px, any angle), held relative to origins near or far
  // from their centres: each row's run is the centres with F < 0 (centres within 1e-9 of
  // the outline may go either way), inside pixels.
  random_engine g(31);
  const raster::affine_form one{0, 0, 1};
  for (int k = 0; k < 300; ++k) {
    const test_ellipse e{uniform(g, -10, 70), uniform(g, -10, 50), uniform(g, 0.3, 30),
                         uniform(g, 0.3, 30), uniform(g, 0, 6.3)};
    const double ox = e.cx + (k % 3 == 0 ? uniform(g, -100, 100) : uniform(g, -1, 1));
    const double oy = e.cy + (k % 3 == 0 ? uniform(g, -100, 100) : uniform(g, -1, 1));
    raster::ellipse el;
    REQUIRE(raster::make_ellipse(e.u(), e.v(), one, ox, oy, el));
    index_t inside = 0;
    for (index_t y = -50; y < 100; ++y) {
      std::int64_t lo = 0, hi = 0;
      raster::ellipse_row(el, y, lo, hi);
      for (index_t x = -50; x < 130; ++x) {
        const double f = e.f(static_cast<double>(x), static_cast<double>(y));
        const bool covered = x >= lo && x < hi;
        if (covered) REQUIRE(el.pixels.contains(x, y));
        inside += f < 0 ? 1 : 0;
        if (std::fabs(f) > 1e-9) REQUIRE(covered == (f < 0));
      }
    }
    if (std::min(e.ra, e.rb) > 2) CHECK(inside > 0);
  }
  // No area (G = 0: only U = V = 0) or unbounded (G larger than U, V far out): nothing.
  raster::ellipse el;
  REQUIRE(raster::make_ellipse({1, 0, -3}, {0, 1, -4}, {0, 0, 0}, 3, 4, el));
  for (index_t y = -10; y < 20; ++y) {
    std::int64_t lo = 0, hi = 0;
    raster::ellipse_row(el, y, lo, hi);
    CHECK(lo >= hi);
  }
  REQUIRE(raster::make_ellipse({1, 0, 0}, {0, 0, 1}, {0, 1, 0}, 0, 0, el));  // a hyperbola
  CHECK(el.pixels.empty());
  // Beyond the guard band: refused.
  const test_ellipse far{3e6, 0, 5, 5, 0};
  CHECK_FALSE(raster::make_ellipse(far.u(), far.v(), one, 3e6, 0, el));
  CHECK(el.pixels.empty());
}

TEST_CASE("raster: a stadium (quad and two discs) covers one run per row, exactly") {
  // Two discs of radius R at p0, p1 and the quad between their tangent points: the
  // silhouette of a capped cylinder seen from the side, the centres within R of the segment
  // p0 p1. Every row gets one run, the oracle's, whatever the clip, through the baseline
  // instance of the edge stepping and the AVX2 one.
  random_engine g(32);
  const raster::affine_form one{0, 0, 1};
  for (int k = 0; k < 600; ++k) {
    allow_avx2(k % 2 == 1);
    const double u0 = uniform(g, 0, 60), v0 = uniform(g, 0, 40);
    const double u1 = uniform(g, 0, 60), v1 = uniform(g, 0, 40);
    const point2d p0(u0, v0), p1(u1, v1);
    const double radius = uniform(g, 0.5, 12);
    const point2d dir = (p1 - p0).normalized(), n(-dir.y(), dir.x());
    fixed_point v[4];
    const point2d corners[4] = {p0 + radius * n, p1 + radius * n, p1 - radius * n, p0 - radius * n};
    for (int i = 0; i < 4; ++i) REQUIRE(raster::snap(corners[i].x(), corners[i].y(), v[i]));
    raster::ellipse e0, e1;
    const test_ellipse c0{p0.x(), p0.y(), radius, radius, 0}, c1{p1.x(), p1.y(), radius, radius, 0};
    REQUIRE(raster::make_ellipse(c0.u(), c0.v(), one, p0.x(), p0.y(), e0));
    REQUIRE(raster::make_ellipse(c1.u(), c1.v(), one, p1.x(), p1.y(), e1));
    const rect frame{-15, -15, 90, 70};
    const index_t cx = static_cast<index_t>(uniform_index(g, 60)),
                  cy = static_cast<index_t>(uniform_index(g, 40));
    const rect clip{cx, cy, static_cast<index_t>(1 + uniform_index(g, 30)),
                    static_cast<index_t>(1 + uniform_index(g, 30))};
    for (const rect& r : {frame, clip}) {
      image<int> count = image<int>::Zero(frame.height, frame.width);
      index_t last_row = frame.y - 1;
      raster::rasterize_quad_and_ellipses(true, v[0], v[1], v[2], v[3], e0, e1, r,
                                          [&](index_t y, index_t x0, index_t x1) {
                                            REQUIRE(y > last_row);  // one run per row, in order
                                            last_row = y;
                                            REQUIRE(x0 < x1);
                                            REQUIRE(r.contains(x0, y));
                                            REQUIRE(r.contains(x1 - 1, y));
                                            for (index_t x = x0; x < x1; ++x)
                                              ++count(y - frame.y, x - frame.x);
                                          });
      for (index_t y = frame.y; y < frame.bottom(); ++y)
        for (index_t x = frame.x; x < frame.right(); ++x) {
          const point2d p(static_cast<double>(x), static_cast<double>(y));
          const double s = std::clamp((p - p0).dot(p1 - p0) / (p1 - p0).squaredNorm(), 0.0, 1.0);
          const double dist = (p - (p0 + s * (p1 - p0))).norm();
          if (std::fabs(dist - radius) < 0.01) continue;  // the 1/256-pixel snapping of the quad
          REQUIRE(count(y - frame.y, x - frame.x) == (r.contains(x, y) && dist < radius ? 1 : 0));
        }
    }
  }
  allow_avx2(true);
}
