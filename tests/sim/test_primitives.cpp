// Ray casting against analytic cases and a marching oracle.
#include "test_support.hpp"

#include <articulate/core/random.hpp>
#include <articulate/sim/scene.hpp>

#include <cmath>
#include <functional>

using namespace articulate;
using namespace articulate::sim;

namespace {

// Oracle: first parameter where inside(p) becomes true, by marching in small steps and
// bisecting; +inf when never inside up to t_max.
double march(const ray& r, const std::function<bool(const Eigen::Vector3d&)>& inside,
             double t_max = 3.6) {
  const double step =
      5e-3;  // solids here are > 5 cm thick; grazes thinner than this are not compared
  if (inside(r.origin)) return 0;
  for (double t = step; t < t_max; t += step) {
    if (inside(r.at(t))) {
      double lo = t - step, hi = t;
      for (int k = 0; k < 60; ++k) {
        const double mid = 0.5 * (lo + hi);
        (inside(r.at(mid)) ? hi : lo) = mid;
      }
      return hi;
    }
  }
  return std::numeric_limits<double>::infinity();
}

// Inside the hull of two balls: some point of the axis is near enough, i.e. the convex
// function g(s) = |p - c(s)| - r(s) has a minimum <= 0 on [0, 1] (ternary search).
bool inside_round_cone(const round_cone& c, const Eigen::Vector3d& p) {
  auto g = [&](double s) {
    return (p - (c.a + s * (c.b - c.a))).norm() - (c.radius_a + s * (c.radius_b - c.radius_a));
  };
  double lo = 0, hi = 1;
  for (int k = 0; k < 40; ++k) {
    const double m1 = lo + (hi - lo) / 3, m2 = hi - (hi - lo) / 3;
    (g(m1) < g(m2) ? hi : lo) = (g(m1) < g(m2) ? m2 : m1);
  }
  return g(0.5 * (lo + hi)) <= 0;
}

scene empty_scene(double wall) {
  scene s;
  random_engine e(1);
  room_options o;
  o.wall_distance = wall;
  o.camera_height = 4;  // the floor stays out of view
  o.furniture = false;
  o.posters = 0;
  s.space = make_room(o, e);
  s.body.bound = sphere{Eigen::Vector3d(0, 0, -100), 0};
  return s;
}

// A point drawn uniformly in the box [lo, hi], one coordinate after the other (so the draw
// order does not depend on the compiler's order of evaluating constructor arguments).
Eigen::Vector3d uniform_vector(random_engine& e, const Eigen::Vector3d& lo,
                               const Eigen::Vector3d& hi) {
  Eigen::Vector3d v;
  for (int k = 0; k < 3; ++k) v[k] = uniform(e, lo[k], hi[k]);
  return v;
}

}  // namespace

TEST_CASE("sphere: depth and silhouette of a rendered ball match the analytic answer") {
  const pinhole_camera cam = pinhole_camera::from_horizontal_fov(64, 48, 0.8);
  scene s = empty_scene(5);
  const Eigen::Vector3d centre(0.1, -0.05, 2.0);
  const double radius = 0.3;
  s.body.ellipsoids.push_back(
      {{centre, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Constant(radius)},
       material::skin,
       body_part::head});
  s.body.bound = sphere{centre, radius + 0.01};
  const ideal_frame f = render_ideal(cam, s);
  int inside = 0;
  for (index_t y = 0; y < cam.height; ++y)
    for (index_t x = 0; x < cam.width; ++x) {
      const Eigen::Vector3d d((static_cast<double>(x) - cam.cx) / cam.fx,
                              (static_cast<double>(y) - cam.cy) / cam.fy, 1);
      // Analytic: the ray hits the ball iff its distance to the centre is below the radius.
      const double dist = d.normalized().cross(centre).norm();
      if (std::abs(dist - radius) < 1e-6) continue;  // grazing
      const bool hits = dist < radius;
      CHECK((f.part(y, x) == static_cast<std::uint8_t>(body_part::head)) == hits);
      if (hits) {
        ++inside;
        // Near intersection of |t d - c| = r, solved by hand.
        const double a = d.squaredNorm(), b = d.dot(centre),
                     c = centre.squaredNorm() - radius * radius;
        const double t = (b - std::sqrt(b * b - a * c)) / a;
        CHECK(f.depth(y, x) == doctest::Approx(t).epsilon(1e-6));
      } else {
        CHECK(f.depth(y, x) == doctest::Approx(5.0).epsilon(1e-6));  // the wall
      }
    }
  CHECK(inside > 100);
}

TEST_CASE("round cone: interval matches a marching oracle, capsules included") {
  random_engine e(42);
  int hits = 0;
  for (int trial = 0; trial < 40; ++trial) {
    round_cone c;
    c.a = uniform_vector(e, {-0.2, -0.2, 1.5}, {0.2, 0.2, 2.5});
    c.b = c.a + uniform_vector(e, {-0.4, -0.4, -0.4}, {0.4, 0.4, 0.4});
    c.radius_a = uniform(e, 0.03, 0.12);
    c.radius_b = trial % 3 == 0 ? c.radius_a : uniform(e, 0.03, 0.12);  // every third a capsule
    // Aim near the middle of the axis so that about half the rays hit.
    const Eigen::Vector3d aim =
        0.5 * (c.a + c.b) + uniform_vector(e, {-0.1, -0.1, 0}, {0.1, 0.1, 0});
    const ray r{Eigen::Vector3d::Zero(), aim / aim.z()};
    const ray_interval i = c.intersect(r);
    const double oracle =
        march(r, [&](const Eigen::Vector3d& p) { return inside_round_cone(c, p); });
    if (std::isinf(oracle)) {
      CHECK_FALSE((i.hit() && i.t_out - i.t_in > 2 * 5e-3));  // at most a graze
      continue;
    }
    ++hits;
    REQUIRE(i.hit());
    CHECK(i.t_in == doctest::Approx(oracle).epsilon(1e-4));
    CHECK(i.normal_in.norm() == doctest::Approx(1.0));
    CHECK(i.normal_in.dot(r.direction) <= 1e-9);  // entering
  }
  CHECK(hits >= 15);
}

TEST_CASE("round cone: a ray along a capsule's axis enters at the cap") {
  const round_cone c{Eigen::Vector3d(0, 0, 2), Eigen::Vector3d(0, 0, 3), 0.1, 0.1};
  const ray_interval i = c.intersect(ray{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ()});
  CHECK(i.t_in == doctest::Approx(1.9));
  CHECK(i.t_out == doctest::Approx(3.1));
  // Side view: the silhouette half-width at the middle is the radius.
  const ray side{Eigen::Vector3d(0.099, 0, 0), Eigen::Vector3d::UnitZ()};
  CHECK(c.intersect(side).hit());
  CHECK_FALSE(round_cone{Eigen::Vector3d(0, 0, 2), Eigen::Vector3d(0, 1, 2), 0.1, 0.1}
                  .intersect(ray{Eigen::Vector3d(0.101, 0.5, 0), Eigen::Vector3d::UnitZ()})
                  .hit());
}

TEST_CASE("ellipsoid and box: intervals match marching oracles") {
  random_engine e(7);
  for (int trial = 0; trial < 30; ++trial) {
    const double angle = uniform(e, 0, 3);
    const Eigen::Vector3d axis = uniform_vector(e, {-1, -1, 1}, {1, 1, 1}).normalized();
    const Eigen::Matrix3d rot = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
    const Eigen::Vector3d centre = uniform_vector(e, {-0.1, -0.1, 1.5}, {0.1, 0.1, 2.5});
    const Eigen::Vector3d size = uniform_vector(e, {0.05, 0.05, 0.05}, {0.3, 0.3, 0.3});
    const Eigen::Vector3d aim = centre + uniform_vector(e, {-0.2, -0.2, 0}, {0.2, 0.2, 0});
    const ray r{Eigen::Vector3d::Zero(), aim / aim.z()};
    const ellipsoid el{centre, rot, size};
    const double oe = march(r, [&](const Eigen::Vector3d& p) {
      return (rot.transpose() * (p - centre)).cwiseQuotient(size).squaredNorm() <= 1;
    });
    const ray_interval ie = el.intersect(r);
    if (std::isfinite(oe)) {
      REQUIRE(ie.hit());
      CHECK(ie.t_in == doctest::Approx(oe).epsilon(1e-4));
      CHECK(ie.normal_in.dot(r.direction) <= 1e-9);
    } else {
      CHECK_FALSE((ie.hit() && ie.t_out - ie.t_in > 2 * 5e-3));
    }
    const oriented_box bx{centre, rot, size};
    const double ob = march(r, [&](const Eigen::Vector3d& p) {
      return ((rot.transpose() * (p - centre)).cwiseAbs() - size).maxCoeff() <= 0;
    });
    const ray_interval ib = bx.intersect(r);
    if (std::isfinite(ob)) {
      REQUIRE(ib.hit());
      CHECK(ib.t_in == doctest::Approx(ob).epsilon(1e-4));
    } else {
      CHECK_FALSE((ib.hit() && ib.t_out - ib.t_in > 2 * 5e-3));
    }
  }
}

TEST_CASE("scene: the nearest surface wins, and segment_blocked sees occluders") {
  scene s = empty_scene(4);
  const round_cone arm{Eigen::Vector3d(-0.3, 0, 2), Eigen::Vector3d(0.3, 0, 2), 0.05, 0.04};
  s.body.cones.push_back({arm, material::skin, body_part::forearm_l});
  s.body.bound = sphere{Eigen::Vector3d(0, 0, 2), 0.5};
  const scene_hit h = cast(s, ray{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ()});
  CHECK(h.part == body_part::forearm_l);
  CHECK(h.t < 2.0);
  const scene_hit w = cast(s, ray{Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0.2, 1)});
  CHECK(w.what == material::wall);
  CHECK(w.t == doctest::Approx(4.0));
  CHECK(segment_blocked(s, Eigen::Vector3d(0, 0, 4), Eigen::Vector3d::Zero()));
  CHECK_FALSE(segment_blocked(s, Eigen::Vector3d(0, 0.5, 4), Eigen::Vector3d::Zero()));
  // The floor: rays going down meet the plane y = camera_height.
  const scene_hit f = cast(s, ray{Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 2, 1)});
  CHECK(f.what == material::floor);
  CHECK(f.t == doctest::Approx(2.0));
}

TEST_CASE("render_ideal and make_room reject bad input naming the parameter") {
  scene s = empty_scene(4);
  pinhole_camera bad = pinhole_camera::from_horizontal_fov(8, 8, 1.0);
  bad.fx = -1;
  CHECK_THROWS_NAMING(render_ideal(bad, s), "fx");
  random_engine e(1);
  room_options o;
  o.wall_distance = std::nan("");
  CHECK_THROWS_NAMING(make_room(o, e), "wall_distance");
  o = {};
  o.camera_height = -1;
  CHECK_THROWS_NAMING(make_room(o, e), "camera_height");
  o = {};
  o.posters = -2;
  CHECK_THROWS_NAMING(make_room(o, e), "posters");
}
