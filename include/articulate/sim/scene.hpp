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
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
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

/// The nearest surface beyond t_min among the room and the body solids that
/// `for_each_solid(visit)` hands to `visit(is_cone, index)`, cones before ellipsoids and each
/// kind in the scene's order; `body_possible` false skips the body. A solid left out must be
/// one the ray's line misses, so that the result is the same as with every solid tested.
template <class ForEachSolid>
[[nodiscard]] scene_hit cast_through(const scene& s, const ray& r, double t_min, bool body_possible,
                                     const ForEachSolid& for_each_solid) {
  scene_hit best;
  auto offer = [&](const ray_interval& i, material what, body_part part) {
    const double t = first_crossing(i, t_min);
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
  if (body_possible) {
    const ray_interval bound = s.body.bound.intersect(r);
    if (bound.hit() && bound.t_out > t_min && bound.t_in < best.t) {  // the whole body
      for_each_solid([&](bool is_cone, std::size_t i) {
        if (is_cone) {
          const auto& c = s.body.cones[i];
          if (!line_misses(c.bound, r)) offer(c.solid.intersect(r), c.what, c.part);
        } else {
          const auto& e = s.body.ellipsoids[i];
          if (!line_misses(e.bound, r)) offer(e.solid.intersect(r), e.what, e.part);
        }
      });
    }
  }
  if (best.hit()) best.point = r.at(best.t);
  return best;
}
}  // namespace detail

/// Casts a ray into the scene; the nearest surface beyond t_min wins.
[[nodiscard]] inline scene_hit cast(const scene& s, const ray& r, double t_min = 1e-9) {
  return detail::cast_through(s, r, t_min, true, [&](const auto& visit) {
    for (std::size_t i = 0; i < s.body.cones.size(); ++i) visit(true, i);
    for (std::size_t i = 0; i < s.body.ellipsoids.size(); ++i) visit(false, i);
  });
}

/// The part of the image a ball can cover, in normalised image coordinates (x/z, y/z of its
/// points): the line of a camera ray (origin 0, direction (x, y, 1)) with x or y outside
/// the extent misses the ball. For a ball not wholly in front of the camera (z > 0), or one
/// that is not a ball (a centre not finite, a radius negative or NaN), the extent is the
/// whole plane. Each bound is padded by `margin` (default 1e-7) times the larger of 1 and its
/// size, far above the rounding of the division, so that rounding never makes a ray inside
/// the ball look outside.
struct image_extent {
  double x_lo = -std::numeric_limits<double>::infinity();
  double x_hi = std::numeric_limits<double>::infinity();
  double y_lo = -std::numeric_limits<double>::infinity();
  double y_hi = std::numeric_limits<double>::infinity();
  [[nodiscard]] bool excludes(double x, double y) const noexcept {
    return x < x_lo || x > x_hi || y < y_lo || y > y_hi;
  }
};

[[nodiscard]] inline image_extent image_extent_of(const sphere& b, double margin = 1e-7) {
  image_extent e;
  const double near = b.centre.z() - b.radius, far = b.centre.z() + b.radius;
  if (!b.centre.allFinite() || !(b.radius >= 0) || !(near > 0) || !std::isfinite(far)) return e;
  // Over the ball, u = p.x / p.z with p.x in [c.x - r, c.x + r] and p.z in [near, far]: the
  // largest u has the largest numerator over the smallest positive denominator when the
  // numerator is positive, the largest denominator when it is negative (and likewise down).
  auto pad = [&](double bound) { return margin * std::max(1.0, std::abs(bound)); };
  auto upper = [&](double top) {
    const double u = top >= 0 ? top / near : top / far;
    return u + pad(u);
  };
  auto lower = [&](double bottom) {
    const double u = bottom <= 0 ? bottom / near : bottom / far;
    return u - pad(u);
  };
  e.x_lo = lower(b.centre.x() - b.radius);
  e.x_hi = upper(b.centre.x() + b.radius);
  e.y_lo = lower(b.centre.y() - b.radius);
  e.y_hi = upper(b.centre.y() + b.radius);
  return e;
}

/// A scene prepared for casting every pixel's rays of one camera: the image is cut into
/// tiles of 8x8 pixels, and each tile lists the body solids whose bounding ball's image
/// extent (padded by a pixel) reaches it, so that a ray tests only those. `cast` returns
/// exactly what `sim::cast` returns for the same ray: rays that are not camera rays (origin
/// 0, direction z = 1) or that pass outside the image are cast unfiltered. The view refers
/// to the scene, which must outlive it and stay unchanged.
class camera_view {
 public:
  static constexpr index_t tile = 8;  ///< tile side in pixels

  camera_view(const scene& s, const pinhole_camera& c) : scene_(&s), camera_(c) {
    c.validate("articulate::sim::camera_view");
    // Tile counts stay far inside index_t.
    require(c.width <= pinhole_camera::max_side, "articulate::sim::camera_view", "width",
            "must be at most pinhole_camera::max_side", c.width);
    require(c.height <= pinhole_camera::max_side, "articulate::sim::camera_view", "height",
            "must be at most pinhole_camera::max_side", c.height);
    tiles_x_ = (c.width + tile - 1) / tile;
    tiles_y_ = (c.height + tile - 1) / tile;
    const std::size_t cones = s.body.cones.size();
    const std::size_t solids = cones + s.body.ellipsoids.size();
    // The tiles a solid's extent reaches, as inclusive ranges; a solid is listed in a tile's
    // run in id order (cones 0..n-1, then ellipsoids), the order sim::cast tests them.
    std::vector<std::array<index_t, 4>> reach(solids);
    for (std::size_t id = 0; id < solids; ++id) {
      const sphere& b = id < cones ? s.body.cones[id].bound : s.body.ellipsoids[id - cones].bound;
      reach[id] = tiles_of(image_extent_of(b));
    }
    std::vector<std::size_t> count(static_cast<std::size_t>(tiles_x_ * tiles_y_) + 1, 0);
    for (const auto& t : reach)
      for (index_t ty = t[2]; ty <= t[3]; ++ty)
        for (index_t tx = t[0]; tx <= t[1]; ++tx) ++count[tile_index(tx, ty) + 1];
    for (std::size_t i = 1; i < count.size(); ++i) count[i] += count[i - 1];
    first_ = count;
    ids_.resize(first_.back());
    for (std::size_t id = 0; id < solids; ++id) {
      const auto& t = reach[id];
      for (index_t ty = t[2]; ty <= t[3]; ++ty)
        for (index_t tx = t[0]; tx <= t[1]; ++tx)
          ids_[count[tile_index(tx, ty)]++] = static_cast<std::uint32_t>(id);
    }
  }
  camera_view(const scene&&, const pinhole_camera&) = delete;  // it would outlive its scene

  /// The body solids a camera ray through image point (u, v) (pixels, inside the image)
  /// may meet: ids in the order sim::cast tests them, cones 0..n-1 then ellipsoid i as
  /// n + i. Every solid whose bounding ball the line of camera_ray(camera, u', v') meets,
  /// for any (u', v') in the same tile or less than a pixel from it, is among them (the lists are
  /// padded by a pixel, which covers the rounding when `cast` recomputes (u, v) from a
  /// ray's direction).
  [[nodiscard]] std::span<const std::uint32_t> solids_at(double u, double v) const {
    require(u >= 0 && u < static_cast<double>(camera_.width), "articulate::sim::camera_view", "u",
            "must be in [0, width)", u);
    require(v >= 0 && v < static_cast<double>(camera_.height), "articulate::sim::camera_view", "v",
            "must be in [0, height)", v);
    return tile_solids(u, v);
  }

  [[nodiscard]] scene_hit cast(const ray& r, double t_min = 1e-9) const {
    if (!(r.origin.isZero(0) && r.direction.z() == 1)) return sim::cast(*scene_, r, t_min);
    const double u = camera_.fx * r.direction.x() + camera_.cx;
    const double v = camera_.fy * r.direction.y() + camera_.cy;
    if (!(u >= 0 && v >= 0 && u < static_cast<double>(camera_.width) &&
          v < static_cast<double>(camera_.height)))
      return sim::cast(*scene_, r, t_min);
    const std::span<const std::uint32_t> ids = tile_solids(u, v);
    const std::size_t cones = scene_->body.cones.size();
    return detail::cast_through(*scene_, r, t_min, !ids.empty(), [&](const auto& visit) {
      for (const std::uint32_t id : ids) visit(id < cones, id < cones ? id : id - cones);
    });
  }

 private:
  [[nodiscard]] std::size_t tile_index(index_t tx, index_t ty) const {
    return static_cast<std::size_t>(ty * tiles_x_ + tx);
  }

  // solids_at without the checks, for (u, v) inside the image.
  [[nodiscard]] std::span<const std::uint32_t> tile_solids(double u, double v) const {
    const std::size_t t =
        tile_index(static_cast<index_t>(u) / tile, static_cast<index_t>(v) / tile);
    return std::span<const std::uint32_t>(ids_).subspan(first_[t], first_[t + 1] - first_[t]);
  }

  // The inclusive tile ranges {x0, x1, y0, y1} an extent reaches, padded by a pixel each
  // way (the ray's pixel position is recomputed from its direction, with rounding).
  [[nodiscard]] std::array<index_t, 4> tiles_of(const image_extent& e) const {
    auto range = [](double lo, double hi, index_t tiles) -> std::array<index_t, 2> {
      const double last = static_cast<double>(tiles * tile - 1);
      if (!(hi >= -1) || !(lo <= last + 1)) return {1, 0};  // empty
      const double a = std::clamp(lo, 0.0, last), b = std::clamp(hi, 0.0, last);
      return {static_cast<index_t>(a) / tile, static_cast<index_t>(b) / tile};
    };
    const auto x =
        range(camera_.fx * e.x_lo + camera_.cx - 1, camera_.fx * e.x_hi + camera_.cx + 1, tiles_x_);
    const auto y =
        range(camera_.fy * e.y_lo + camera_.cy - 1, camera_.fy * e.y_hi + camera_.cy + 1, tiles_y_);
    if (x[0] > x[1] || y[0] > y[1]) return {1, 0, 1, 0};
    return {x[0], x[1], y[0], y[1]};
  }

  const scene* scene_;
  pinhole_camera camera_;
  index_t tiles_x_ = 0, tiles_y_ = 0;
  std::vector<std::size_t> first_;  // tile t lists ids_[first_[t] .. first_[t + 1])
  std::vector<std::uint32_t> ids_;
};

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
  const camera_view view(s, c);
  for (index_t y = 0; y < c.height; ++y)
    for (index_t x = 0; x < c.width; ++x) {
      const scene_hit h = view.cast(camera_ray(c, static_cast<double>(x), static_cast<double>(y)));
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
