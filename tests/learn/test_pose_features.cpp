// Model-based features (sec. 5.3, eq. 5.4-5.9) against direct computation and invariance.
#include <articulate/core/random.hpp>
#include <articulate/imgproc/canny.hpp>
#include <articulate/learn/feature_maps.hpp>
#include <articulate/learn/pose_feature_pool.hpp>
#include <articulate/learn/pose_features.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <vector>

#include "test_support.hpp"

using namespace articulate;

namespace {

// Brute-force distance from p (rounded to its pixel) to the nearest nonzero pixel of e.
double brute_distance(const image<std::uint8_t>& e, const point2d& p) {
  const double px = std::floor(p.x() + 0.5), py = std::floor(p.y() + 0.5);
  double best = std::numeric_limits<double>::infinity();
  for (index_t y = 0; y < e.rows(); ++y)
    for (index_t x = 0; x < e.cols(); ++x)
      if (e(y, x))
        best = std::min(best, std::hypot(static_cast<double>(x) - px, static_cast<double>(y) - py));
  return best;
}

// Sobel by definition (interior pixels only).
point2d brute_sobel(const image<std::uint8_t>& g, index_t x, index_t y) {
  const auto v = [&](index_t dx, index_t dy) { return static_cast<double>(g(y + dy, x + dx)); };
  const double sx = (v(1, -1) + 2 * v(1, 0) + v(1, 1)) - (v(-1, -1) + 2 * v(-1, 0) + v(-1, 1));
  const double sy = (v(-1, 1) + 2 * v(0, 1) + v(1, 1)) - (v(-1, -1) + 2 * v(0, -1) + v(1, -1));
  return {sx, sy};
}

template <class T>
double brute_disc(const image<T>& m, const point2d& c, double r) {
  double s = 0;
  for (index_t y = 0; y < m.rows(); ++y)
    for (index_t x = 0; x < m.cols(); ++x)
      if (std::hypot(static_cast<double>(x) - c.x(), static_cast<double>(y) - c.y()) < r)
        s += static_cast<double>(m(y, x));
  return s;
}

pose_feature make(pose_feature_kind k, point2d p, double threshold = 40, double angle = 0,
                  double radius = 4, point2d p2 = {0, 0}) {
  pose_feature f;
  f.kind = k;
  f.point = p;
  f.threshold = threshold;
  f.angle = angle;
  f.radius = radius;
  f.point2 = p2;
  return f;
}

// A scene: bright rotated rectangle and a disc on a dark background, foreground = both,
// skin = a graded blob. Content centred at (cx, cy) of a w x h canvas.
struct scene {
  image<std::uint8_t> grey;
  image<std::uint8_t> foreground;
  image<float> skin;
};
scene make_scene(index_t w, index_t h, double cx, double cy) {
  scene s{image<std::uint8_t>::Constant(h, w, 30), image<std::uint8_t>::Zero(h, w),
          image<float>::Zero(h, w)};
  const double c = std::cos(0.5), sn = std::sin(0.5);
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x) {
      const double dx = static_cast<double>(x) - cx, dy = static_cast<double>(y) - cy;
      const double u = c * dx + sn * dy, v = -sn * dx + c * dy;
      const bool in_rect = std::abs(u) < 18 && std::abs(v) < 6;
      const bool in_disc = std::hypot(dx - 5, dy + 14) < 7;
      if (in_rect || in_disc) {
        s.grey(y, x) = in_disc ? 220 : 160;
        s.foreground(y, x) = 1;
      }
      const double r2 = (dx + 10) * (dx + 10) + (dy - 10) * (dy - 10);
      s.skin(y, x) = static_cast<float>(std::exp(-r2 / 60.0));
    }
  return s;
}

std::vector<pair_feature> pool_features(std::uint64_t seed, std::size_t positions) {
  random_engine g(seed);
  pose_feature_pool_options o;
  o.positions = positions;
  const joint_pair pairs[] = {{0, 1}};
  return generate_pose_features(pairs, o, g);
}

}  // namespace

TEST_CASE("the joint-pair frame is eq. 5.4-5.5") {
  const joint_pair_frame f(point2d(0, 0), point2d(10, 0));
  CHECK(f.to_image(point2d(0.5, 0)).isApprox(point2d(10, 0)));
  CHECK(f.to_image(point2d(-0.5, 0)).norm() < 1e-12);
  CHECK(f.to_image(point2d(0, 3)).isApprox(point2d(5, 3)));  // across: pixels, not scaled
  // Child straight below the parent (image y down): angle 90 deg, R(90) D(10, 1) (0, 3) = (-3, 0).
  const joint_pair_frame r(point2d(0, 0), point2d(0, 10));
  CHECK(r.angle == doctest::Approx(std::numbers::pi / 2));
  CHECK(r.to_image(point2d(0, 3)).isApprox(point2d(-3, 5)));
  CHECK(r.to_image(point2d(0.25, 0)).isApprox(point2d(0, 7.5)));
  CHECK(r.to_image(0.1) == doctest::Approx(std::numbers::pi / 2 + 0.1));
  const joint_pair_frame d(point2d(4, 4), point2d(4, 4));  // degenerate: image axes
  CHECK(d.to_image(point2d(0.3, 2)).isApprox(point2d(4, 6)));
}

TEST_CASE("edge features against a known step edge") {
  // Dark left (x < 30), bright right: Canny finds a vertical edge at x = 29 or 30.
  image<std::uint8_t> grey = image<std::uint8_t>::Constant(48, 64, 20);
  grey.rightCols(34).setConstant(200);
  const image<std::uint8_t> none;
  const auto maps = make_feature_maps(grey, none, none);
  const auto edges = canny(grey);
  // A horizontal limb from (10, 24) to (50, 24): p_im = (30 + 40 u, 24 + v).
  const point2d a(10, 24), b(50, 24);
  for (double u : {-0.45, -0.2, -0.05, 0.1, 0.3}) {
    for (double v : {-6.0, 0.0, 7.0}) {
      const point2d p(30 + 40 * u, 24 + v);
      const double d = brute_distance(edges, p);
      INFO("u ", u, " v ", v);
      CHECK(evaluate(make(pose_feature_kind::edge_distance, {u, v}, 80), maps, a, b) ==
            doctest::Approx(d));
      CHECK(evaluate(make(pose_feature_kind::edge_distance, {u, v}, 5), maps, a, b) ==
            doctest::Approx(std::min(d, 5.0)));
      // Steered along x (theta 0): S_x at the nearest edge = 4 * 180; along y: 0.
      const double sx =
          evaluate(make(pose_feature_kind::steered_edge, {u, v}, 80, 0.0), maps, a, b);
      const double sy = evaluate(
          make(pose_feature_kind::steered_edge, {u, v}, 80, std::numbers::pi / 2), maps, a, b);
      const auto ex = static_cast<index_t>(std::floor(p.x() + 0.5) > 29.5 ? 30 : 29);
      const point2d s = brute_sobel(grey, edges(24, 29) ? 29 : ex, static_cast<index_t>(p.y()));
      CHECK(sx == doctest::Approx(s.x()));
      CHECK(sx == doctest::Approx(720.0));
      CHECK(std::abs(sy) < 1e-9);
      const double diag = evaluate(
          make(pose_feature_kind::steered_edge, {u, v}, 80, std::numbers::pi / 4), maps, a, b);
      CHECK(diag == doctest::Approx(720.0 * std::sqrt(0.5)));
      // Beyond the threshold: the constant 0 of eq. 5.7.
      if (d >= 5.0)
        CHECK(evaluate(make(pose_feature_kind::steered_edge, {u, v}, 5), maps, a, b) == 0.0);
    }
  }
  // Outside the image: no edge.
  CHECK(evaluate(make(pose_feature_kind::edge_distance, {3, 0}, 33), maps, a, b) == 33.0);
  CHECK(evaluate(make(pose_feature_kind::steered_edge, {3, 0}, 33), maps, a, b) == 0.0);
  // A blank image has no edge anywhere.
  const image<std::uint8_t> blank = image<std::uint8_t>::Constant(20, 20, 7);
  const auto bm = make_feature_maps(blank, none, none);
  CHECK(evaluate(make(pose_feature_kind::edge_distance, {0, 0}, 25), bm, point2d(5, 5),
                 point2d(15, 5)) == 25.0);
  CHECK(evaluate(make(pose_feature_kind::steered_edge, {0, 0}, 25), bm, point2d(5, 5),
                 point2d(15, 5)) == 0.0);
}

TEST_CASE("dot features against a disc of foreground") {
  image<std::uint8_t> grey = image<std::uint8_t>::Constant(48, 64, 0);
  image<std::uint8_t> fg = image<std::uint8_t>::Zero(48, 64);
  image<float> skin(48, 64);
  random_engine g(3);
  for (index_t y = 0; y < 48; ++y)
    for (index_t x = 0; x < 64; ++x) {
      fg(y, x) =
          std::hypot(static_cast<double>(x) - 30.0, static_cast<double>(y) - 20.0) < 8.0 ? 1 : 0;
      skin(y, x) = static_cast<float>(uniform01(g));
    }
  const auto maps = make_feature_maps(grey, fg, skin);
  // Limb from (30, 40) up to (30, 0): angle -90 deg; p_m = (u, v) -> (30 + v, 20 - 40 u).
  const point2d a(30, 40), b(30, 0);
  const point2d centre_m(0, 0);
  CHECK(evaluate(make(pose_feature_kind::foreground_dot, centre_m, 40, 0, 4), maps, a, b) ==
        doctest::Approx(brute_disc(fg, point2d(30, 20), 4)));
  CHECK(brute_disc(fg, point2d(30, 20), 4) == 45.0);  // lattice points with x^2 + y^2 < 16
  for (const point2d& m : {point2d(0.1, 3.3), point2d(-0.2, -6.1), point2d(0.45, 1.0)}) {
    const point2d p(30 + m.y(), 20 - 40 * m.x());
    for (double r : {2.0, 4.0, 6.0}) {
      CHECK(evaluate(make(pose_feature_kind::foreground_dot, m, 40, 0, r), maps, a, b) ==
            doctest::Approx(brute_disc(fg, p, r)));
      CHECK(evaluate(make(pose_feature_kind::skin_dot, m, 40, 0, r), maps, a, b) ==
            doctest::Approx(brute_disc(skin, p, r)).epsilon(1e-6));
      const point2d m2(-0.3, 2.0);
      const point2d p2(30 + m2.y(), 20 - 40 * m2.x());
      CHECK(evaluate(make(pose_feature_kind::foreground_pair, m, 40, 0, r, m2), maps, a, b) ==
            doctest::Approx(0.5 * std::abs(brute_disc(fg, p, r) - brute_disc(fg, p2, r))));
    }
  }
  // Without a foreground/skin cue the dots read 0.
  const image<std::uint8_t> none;
  const auto bare = make_feature_maps(grey, none, none);
  CHECK(evaluate(make(pose_feature_kind::foreground_dot, centre_m), bare, a, b) == 0.0);
  CHECK(evaluate(make(pose_feature_kind::skin_dot, centre_m), bare, a, b) == 0.0);
}

TEST_CASE("invariance: translating joints and image together (exact)") {
  const auto s1 = make_scene(120, 120, 60, 60);
  const auto s2 = make_scene(140, 130, 67, 65);  // the same content shifted by (7, 5)
  const auto m1 = make_feature_maps(s1.grey, s1.foreground, s1.skin);
  const auto m2 = make_feature_maps(s2.grey, s2.foreground, s2.skin);
  const auto features = pool_features(9, 40);
  const point2d shift(7, 5);
  random_engine g(4);
  std::size_t compared = 0;
  for (int k = 0; k < 5; ++k) {
    const double ay = uniform(g, 45, 75);  // one draw per statement, y first (see
    const double ax = uniform(g, 45, 75);  // test_bootstrap.cpp's random_limb)
    const point2d a(ax, ay);
    const double ang = uniform(g, 0, 2 * std::numbers::pi);
    const point2d b = a + 35.0 * point2d(std::cos(ang), std::sin(ang));
    for (const auto& f : features) {
      const double v1 = evaluate(f.feature, m1, a, b);
      const double v2 = evaluate(f.feature, m2, a + shift, b + shift);
      CHECK(v2 == doctest::Approx(v1).epsilon(1e-9).scale(1.0));
      ++compared;
    }
  }
  CHECK(compared == 5 * features.size());
}

TEST_CASE("invariance: rotating joints and maps by 90 degrees (exact)") {
  const auto s = make_scene(100, 90, 50, 45);
  const auto m = make_feature_maps(s.grey, s.foreground, s.skin);
  // Rotate +90 deg: pixel (x, y) -> (H - 1 - y, x); vectors (vx, vy) -> (-vy, vx).
  const index_t w = m.width(), h = m.height();
  const auto rot = [&](const point2d& p) {
    return point2d(static_cast<double>(h - 1) - p.y(), p.x());
  };
  feature_maps r;
  r.edge_distance.resize(w, h);
  r.nearest_edge.resize(w, h);
  r.sobel_x.resize(w, h);
  r.sobel_y.resize(w, h);
  image<std::uint8_t> fg(w, h);
  image<float> skin(w, h);
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x) {
      const index_t xr = h - 1 - y, yr = x;
      r.edge_distance(yr, xr) = m.edge_distance(y, x);
      const std::int32_t e = m.nearest_edge(y, x);
      r.nearest_edge(yr, xr) =
          e < 0 ? -1 : static_cast<std::int32_t>((e % w) * h + (h - 1 - e / w));
      r.sobel_x(yr, xr) = -m.sobel_y(y, x);
      r.sobel_y(yr, xr) = m.sobel_x(y, x);
      fg(yr, xr) = s.foreground(y, x);
      skin(yr, xr) = s.skin(y, x);
    }
  r.foreground = integral_image<double>(fg);
  r.skin = integral_image<double>(skin);
  const auto features = pool_features(10, 40);
  random_engine g(5);
  for (int k = 0; k < 5; ++k) {
    const double ay = uniform(g, 35, 55);  // one draw per statement, y first
    const double ax = uniform(g, 35, 60);
    const point2d a(ax, ay);
    const double ang = uniform(g, 0, 2 * std::numbers::pi);
    const point2d b = a + 30.0 * point2d(std::cos(ang), std::sin(ang));
    for (const auto& f : features) {
      const double v1 = evaluate(f.feature, m, a, b);
      const double v2 = evaluate(f.feature, r, rot(a), rot(b));
      CHECK(v2 == doctest::Approx(v1).epsilon(1e-6).scale(1.0));
    }
  }
}

TEST_CASE("invariance: any rotation about a disc (within rasterisation tolerance)") {
  // A bright foreground disc is its own rotated image; a limb rotated about its centre by
  // any angle must see the same features up to pixel rounding: edge distances within
  // 1.5 px, dot sums within the pixels a disc boundary can gain or lose, steered edges
  // within 35 % (90 % of them within 10 %) of the edge strength |S| = 8 * 60 on the
  // 60-levels-per-pixel rim (Sobel and the rounding of the rim are not isotropic).
  const index_t n = 101;
  image<std::uint8_t> grey = image<std::uint8_t>::Constant(n, n, 20);
  image<std::uint8_t> fg = image<std::uint8_t>::Zero(n, n);
  for (index_t y = 0; y < n; ++y)
    for (index_t x = 0; x < n; ++x) {
      // A soft rim (a 3 px ramp) keeps the Sobel direction radial, not staircased.
      const double rr = std::hypot(static_cast<double>(x) - 50.0, static_cast<double>(y) - 50.0);
      const double a = std::clamp((25.0 - rr) / 3.0 + 0.5, 0.0, 1.0);
      grey(y, x) = static_cast<std::uint8_t>(std::lround(20.0 + 180.0 * a));
      fg(y, x) = rr < 25.0 ? 1 : 0;
    }
  const image<float> none;
  const auto maps = make_feature_maps(grey, fg, none);
  const auto features = pool_features(12, 60);
  const point2d c(50, 50);
  const point2d a0(50, 62), b0(50, 88);  // a "forearm" crossing the disc's rim
  const auto rotate = [&](const point2d& p, double t) {
    const point2d d = p - c;
    return point2d(c.x() + std::cos(t) * d.x() - std::sin(t) * d.y(),
                   c.y() + std::sin(t) * d.x() + std::cos(t) * d.y());
  };
  const double strength = 8 * 60.0;
  std::size_t checked = 0, steered = 0, close = 0;
  for (double t : {0.3, 1.1, 2.0, 4.4}) {
    for (const auto& pf : features) {
      const auto& f = pf.feature;
      const double v0 = evaluate(f, maps, a0, b0);
      const double v1 = evaluate(f, maps, rotate(a0, t), rotate(b0, t));
      switch (f.kind) {
        case pose_feature_kind::edge_distance:
          CHECK(std::abs(v1 - v0) <= 1.5);
          break;
        case pose_feature_kind::steered_edge:
          // Skip points whose nearest edge flips at the threshold.
          if (v0 != 0.0 && v1 != 0.0) {
            INFO(v0, " ", v1, " t ", t);
            CHECK(std::abs(v1 - v0) <= 0.35 * strength);
            ++steered;
            close += std::abs(v1 - v0) <= 0.1 * strength ? 1u : 0u;
          }
          break;
        case pose_feature_kind::foreground_dot:
        case pose_feature_kind::foreground_pair:
          CHECK(std::abs(v1 - v0) <= 2.0 * std::numbers::pi * f.radius + 2.0);
          break;
        case pose_feature_kind::skin_dot:
          CHECK(v1 == 0.0);
          break;
      }
      ++checked;
    }
  }
  CHECK(checked == 4 * features.size());
  CHECK(steered > 100);
  CHECK(static_cast<double>(close) >= 0.9 * static_cast<double>(steered));
}

TEST_CASE("the feature pool of sec. 5.6.1") {
  random_engine g1(1), g2(1);
  pose_feature_pool_options o;
  const joint_pair pairs[] = {{0, 1}, {1, 2}};
  const auto a = generate_pose_features(pairs, o, g1);
  const auto b = generate_pose_features(pairs, o, g2);
  CHECK(a == b);  // same seed, same pool
  // Per position: 4 thresholds + 4 orientations + 3 radii x (fg dot, fg pair, skin dot).
  CHECK(a.size() == 2 * 200 * (4 + 4 + 9));
  std::size_t steered = 0;
  for (const auto& f : a) {
    CHECK(f.feature.point.x() >= o.along_min);
    CHECK(f.feature.point.x() <= o.along_max);
    CHECK(std::abs(f.feature.point.y()) <= o.across_max);
    if (f.feature.kind == pose_feature_kind::steered_edge) {
      ++steered;
      CHECK(f.feature.threshold >= 20.0);
      CHECK(f.feature.threshold <= 80.0);
    }
  }
  CHECK(steered == 2 * 200 * 4);
  CHECK(a.front().pair == joint_pair{0, 1});
  CHECK(a.back().pair == joint_pair{1, 2});
  o.skin = false;
  o.foreground = false;
  random_engine g3(1);
  CHECK(generate_pose_features(pairs, o, g3).size() == 2 * 200 * 8);
  pose_feature_pool_options bad;
  bad.radii.clear();
  CHECK_THROWS_NAMING(generate_pose_features(pairs, bad, g3), "options");
  bad = {};
  bad.thresholds = {0.0};
  CHECK_THROWS_NAMING(generate_pose_features(pairs, bad, g3), "options");
  bad = {};
  bad.along_min = 1;
  bad.along_max = 0;
  CHECK_THROWS_NAMING(generate_pose_features(pairs, bad, g3), "options");
}

TEST_CASE("pose_feature_pool evaluates and validates") {
  const auto s = make_scene(100, 100, 50, 50);
  std::vector<feature_maps> images;
  images.push_back(make_feature_maps(s.grey, s.foreground, s.skin));
  const auto features = pool_features(2, 5);
  std::vector<pose_sample> samples = {{0, {point2d(40, 45), point2d(70, 60)}},
                                      {0, {point2d(55, 50), point2d(50, 20)}}};
  const pose_feature_pool pool(features, samples, images);
  CHECK(pool.feature_count() == features.size());
  CHECK(pool.sample_count() == 2);
  for (std::size_t j = 0; j < features.size(); ++j)
    CHECK(pool(j, 1) == static_cast<float>(evaluate(features[j].feature, images[0],
                                                    samples[1].joints[0], samples[1].joints[1])));
  auto bad = samples;
  bad[0].image = 3;
  CHECK_THROWS_NAMING(pose_feature_pool(features, bad, images), "samples");
  bad = samples;
  bad[1].joints.resize(1);
  CHECK_THROWS_NAMING(pose_feature_pool(features, bad, images), "samples");
  bad = samples;
  bad[1].joints[0].x() = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_NAMING(pose_feature_pool(features, bad, images), "samples");
  auto bad_features = features;
  bad_features[0].feature.threshold = -1;
  CHECK_THROWS_NAMING(pose_feature_pool(bad_features, samples, images), "features");
  bad_features = features;
  bad_features[0].feature.radius = std::numeric_limits<double>::infinity();
  CHECK_THROWS_NAMING(pose_feature_pool(bad_features, samples, images), "features");
  auto bad_images = images;
  bad_images[0].sobel_x.resize(3, 3);
  CHECK_THROWS_NAMING(pose_feature_pool(features, samples, bad_images), "images");
  bad_images = images;
  bad_images[0] = feature_maps{};
  CHECK_THROWS_NAMING(pose_feature_pool(features, samples, bad_images), "images");
}

TEST_CASE("make_feature_maps: bad input") {
  const image<std::uint8_t> empty;
  const image<std::uint8_t> g = image<std::uint8_t>::Zero(10, 12);
  const image<std::uint8_t> wrong = image<std::uint8_t>::Zero(10, 11);
  CHECK_THROWS_NAMING(make_feature_maps(empty, empty, empty), "grey");
  CHECK_THROWS_NAMING(make_feature_maps(g, wrong, empty), "foreground");
  CHECK_THROWS_NAMING(make_feature_maps(g, empty, wrong), "skin");
  const auto m = make_feature_maps(g, g, empty);
  CHECK(m.width() == 12);
  CHECK(m.height() == 10);
  CHECK(m.nearest_edge(3, 3) == -1);
  INFO(m.edge_distance(3, 3));
  CHECK(std::isinf(m.edge_distance(3, 3)));
}
