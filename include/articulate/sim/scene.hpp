#pragma once
// A synthetic scene: a room (back wall, floor, one piece of furniture, wall clutter) and a
// posed body, with exact ray casting and the surface properties sensors need (near-infra-
// red reflectivity for depth sensors, colour albedo and texture for colour cameras).
//
// The camera sits at the origin of its own frame looking along +z with +y down
// (camera.hpp); the floor is the plane y = camera_height. Randomness (the clutter's
// placement and colours) comes only from the engine passed to make_room.

#include <articulate/core/camera.hpp>
#include <articulate/core/error.hpp>
#include <articulate/core/random.hpp>
#include <articulate/sim/body.hpp>
#include <articulate/sim/primitives.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace articulate::sim {

/// The room around the subject.
struct room_options {
  /// The back wall is the plane z = wall_distance: metres, default 4, range (0.5, 20).
  /// Behind a subject at 2.5 m and beyond D_max, so the wall is background.
  double wall_distance = 4.0;
  /// Camera above the floor (the floor is y = camera_height): metres, default 1.25 (about
  /// chest height), range (0.1, 5).
  double camera_height = 1.25;
  bool furniture = true;  ///< a cabinet beside and behind the subject; default true
  /// Textured clutter rectangles on the wall (colour only): count, default 6, range
  /// [0, 64].
  int posters = 6;

  void validate(std::string_view where = "articulate::sim::room_options") const {
    require(std::isfinite(wall_distance) && wall_distance > 0.5 && wall_distance < 20, where,
            "wall_distance", "must be in (0.5, 20) m", wall_distance);
    require(std::isfinite(camera_height) && camera_height > 0.1 && camera_height < 5, where,
            "camera_height", "must be in (0.1, 5) m", camera_height);
    require(posters >= 0 && posters <= 64, where, "posters", "must be in [0, 64]", posters);
  }
};

/// A rectangle on the wall with a pattern (stripes or checks) of two colours.
struct poster {
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;  ///< extent on the wall (camera x and y, metres)
  Eigen::Vector3d colour_a = Eigen::Vector3d::Ones(), colour_b = Eigen::Vector3d::Zero();
  double period = 0.05;  ///< pattern period (m)
  bool checks = false;
};

struct room {
  half_space wall;
  half_space floor;
  std::vector<tagged<oriented_box>> furniture;
  std::vector<poster> posters;
  room_options options;
};

/// Builds the room; the engine places and colours the clutter.
template <bit_engine Engine>
[[nodiscard]] room make_room(const room_options& o, Engine& engine) {
  o.validate("articulate::sim::make_room");
  room r;
  r.options = o;
  r.wall = half_space{-Eigen::Vector3d::UnitZ(), -o.wall_distance};
  r.floor = half_space{-Eigen::Vector3d::UnitY(), -o.camera_height};
  if (o.furniture) {
    // A cabinet 0.8 m high, 0.9 m wide, 0.45 m deep against the wall, left of centre.
    const double h = 0.8, z = o.wall_distance - 0.3;
    const double x = -0.42 * z;  // in view for any wall distance (47 deg FOV)
    oriented_box cabinet{Eigen::Vector3d(x, o.camera_height - 0.5 * h, z),
                         Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.45, 0.5 * h, 0.225)};
    r.furniture.push_back({cabinet, material::furniture, body_part::none});
    // A box on top of it (a monitor or a stack of books).
    oriented_box box{Eigen::Vector3d(x + 0.15, o.camera_height - h - 0.15, z + 0.05),
                     Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()).toRotationMatrix(),
                     Eigen::Vector3d(0.18, 0.15, 0.12)};
    r.furniture.push_back({box, material::clutter, body_part::none});
  }
  const double half_width = 0.6 * o.wall_distance;
  for (int i = 0; i < o.posters; ++i) {
    poster p;
    const double w = uniform(engine, 0.25, 0.8), h = uniform(engine, 0.25, 0.7);
    p.x0 = uniform(engine, -half_width, half_width - w);
    p.x1 = p.x0 + w;
    p.y0 = uniform(engine, -1.0, o.camera_height - 0.3 - h);
    p.y1 = p.y0 + h;
    for (int c = 0; c < 3; ++c) {
      p.colour_a[c] = uniform(engine, 0.05, 0.95);
      p.colour_b[c] = uniform(engine, 0.05, 0.95);
    }
    p.period = uniform(engine, 0.02, 0.12);
    p.checks = uniform01(engine) < 0.5;
    r.posters.push_back(p);
  }
  return r;
}

/// A posed body in a room.
struct scene {
  room space;
  body_solids body;
};

/// The first surface a ray meets.
struct scene_hit {
  double t = std::numeric_limits<double>::infinity();  ///< ray parameter (depth for camera rays)
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  material what = material::none;
  body_part part = body_part::none;
  [[nodiscard]] bool hit() const noexcept { return std::isfinite(t); }
};

namespace detail {
/// The first boundary crossing of a convex solid after t_min (entry, or exit when the
/// origin is inside), or +inf.
inline double first_crossing(const ray_interval& i, double t_min) {
  if (!i.hit()) return std::numeric_limits<double>::infinity();
  if (i.t_in > t_min) return i.t_in;
  if (i.t_out > t_min && std::isfinite(i.t_out)) return i.t_out;
  return std::numeric_limits<double>::infinity();
}
}  // namespace detail

/// Casts a ray into the scene; the nearest surface beyond t_min wins.
[[nodiscard]] inline scene_hit cast(const scene& s, const ray& r, double t_min = 1e-9) {
  scene_hit best;
  auto offer = [&](const ray_interval& i, material what, body_part part) {
    const double t = detail::first_crossing(i, t_min);
    if (t < best.t) {
      best.t = t;
      best.normal = t == i.t_in ? i.normal_in : Eigen::Vector3d(-i.normal_in);
      best.what = what;
      best.part = part;
    }
  };
  offer(s.space.wall.intersect(r), material::wall, body_part::none);
  offer(s.space.floor.intersect(r), material::floor, body_part::none);
  for (const auto& f : s.space.furniture)
    if (!line_misses(f.bound, r)) offer(f.solid.intersect(r), f.what, f.part);
  const ray_interval bound = s.body.bound.intersect(r);
  if (bound.hit() && bound.t_out > t_min && bound.t_in < best.t) {  // the whole body
    for (const auto& c : s.body.cones)
      if (!line_misses(c.bound, r)) offer(c.solid.intersect(r), c.what, c.part);
    for (const auto& e : s.body.ellipsoids)
      if (!line_misses(e.bound, r)) offer(e.solid.intersect(r), e.what, e.part);
  }
  if (best.hit()) best.point = r.at(best.t);
  return best;
}

/// True when a solid crosses the open segment from `from` to `to` (shadow and occlusion
/// tests: a projector or a second camera that cannot see the point).
[[nodiscard]] inline bool segment_blocked(const scene& s, const Eigen::Vector3d& from,
                                          const Eigen::Vector3d& to, double margin = 1e-6) {
  const ray r{from, to - from};
  const double lo = margin, hi = 1 - margin;
  auto blocks = [&](const ray_interval& i) {
    const double t = detail::first_crossing(i, lo);
    return t < hi;
  };
  for (const auto& f : s.space.furniture)
    if (!line_misses(f.bound, r) && blocks(f.solid.intersect(r))) return true;
  const ray_interval bound = s.body.bound.intersect(r);
  if (!bound.hit() || bound.t_out <= lo || bound.t_in >= hi) return false;
  for (const auto& c : s.body.cones)
    if (!line_misses(c.bound, r) && blocks(c.solid.intersect(r))) return true;
  for (const auto& e : s.body.ellipsoids)
    if (!line_misses(e.bound, r) && blocks(e.solid.intersect(r))) return true;
  return false;
}

/// The camera ray through the centre of pixel (x, y) (sub-pixel offsets allowed):
/// direction (x', y', 1), so the hit's t is its depth z.
[[nodiscard]] inline ray camera_ray(const pinhole_camera& c, double x, double y) {
  return ray{Eigen::Vector3d::Zero(), Eigen::Vector3d((x - c.cx) / c.fx, (y - c.cy) / c.fy, 1.0)};
}

/// True when the surface is part of the person.
[[nodiscard]] constexpr bool is_body(body_part p) noexcept { return p != body_part::none; }

/// Near-infrared reflectivity (0-1) of a material, for the depth sensors' amplitude.
[[nodiscard]] constexpr double ir_reflectivity(material m) noexcept {
  switch (m) {
    case material::skin:
      return 0.55;
    case material::shirt:
      return 0.65;
    case material::trousers:
      return 0.45;
    case material::hair:
      return 0.30;
    case material::wall:
      return 0.85;
    case material::floor:
      return 0.40;
    case material::furniture:
      return 0.55;
    case material::clutter:
      return 0.70;
    default:
      return 0.0;
  }
}

/// Pixel depth z of every pixel centre, with no sensor effects (0 where nothing is hit),
/// and the body-part label image: the "ideal sensor", used by tests and as ground truth.
struct ideal_frame {
  Eigen::Array<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> depth;
  Eigen::Array<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> part;
};

[[nodiscard]] inline ideal_frame render_ideal(const pinhole_camera& c, const scene& s) {
  c.validate("articulate::sim::render_ideal");
  ideal_frame f;
  f.depth.resize(c.height, c.width);
  f.part.resize(c.height, c.width);
  for (index_t y = 0; y < c.height; ++y)
    for (index_t x = 0; x < c.width; ++x) {
      const scene_hit h = cast(s, camera_ray(c, static_cast<double>(x), static_cast<double>(y)));
      f.depth(y, x) = h.hit() ? static_cast<float>(h.t) : 0.0f;
      f.part(y, x) = static_cast<std::uint8_t>(h.part);
    }
  return f;
}

/// Ground truth in the joints.csv convention: (u, v) pixels and z metres per joint.
[[nodiscard]] inline std::array<Eigen::Vector3d, joint_count> project_joints(
    const pinhole_camera& c, const joint_positions& j) {
  std::array<Eigen::Vector3d, joint_count> out{};
  for (std::size_t i = 0; i < joint_count; ++i) {
    const point2d uv = c.project(j[i]);
    out[i] = Eigen::Vector3d(uv.x(), uv.y(), j[i].z());
  }
  return out;
}

}  // namespace articulate::sim
