#pragma once
// A colour camera for the colour chapters (ch. 3-5): skin-coloured face, forearms and
// hands with short sleeves (the forearm detector of ch. 3 assumes bare forearms), or
// long sleeves that leave only face and hands; shirt colours, hair, textured clutter in
// the background (posters, a cabinet with wood grain, floor tiles) and illumination that
// changes between frames (gain and light direction), the conditions ch. 3-5 must survive.
//
// Shading is Lambertian with an ambient term; textures are pure functions of the surface
// point (hashed lattice noise through core/random.hpp's splitmix64), so a frame depends
// only on the scene, the illumination and the engine that draws the pixel noise.

#include <articulate/core/camera.hpp>
#include <articulate/core/error.hpp>
#include <articulate/core/image.hpp>
#include <articulate/core/random.hpp>
#include <articulate/sim/scene.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string_view>

namespace articulate::sim {

/// An 8-bit RGB pixel.
struct colour8 {
  std::uint8_t r = 0, g = 0, b = 0;
  friend bool operator==(const colour8&, const colour8&) = default;
};

/// What the subject wears and looks like (linear RGB albedo in [0, 1]).
struct appearance {
  Eigen::Vector3d skin{0.80, 0.56, 0.45};
  Eigen::Vector3d shirt{0.15, 0.30, 0.65};
  Eigen::Vector3d trousers{0.18, 0.18, 0.22};
  Eigen::Vector3d hair{0.15, 0.10, 0.07};
  bool long_sleeves = false;   ///< forearms covered (shirt colour) instead of skin
  bool striped_shirt = false;  ///< horizontal stripes of a darker shirt colour
  /// Paint a face on the head (face_albedo: eyes in shadowed sockets, brows, a lit nose
  /// bridge with shaded sides and nostrils, lips, a hairline and hair over the sides), so
  /// that face detectors trained on photographs (a Viola-Jones frontal cascade) fire on a
  /// frontal head. Default false: the head is skin with hair on top and back only.
  bool facial_features = false;
};

/// The light of one frame.
struct illumination {
  /// Overall brightness factor: default 1, range [0, inf).
  double gain = 1.0;
  /// Ambient share of the light (the rest is Lambertian): default 0.35, range [0, 1].
  double ambient = 0.35;
  /// Direction the light travels, camera frame (any length): default from above, behind
  /// and left of the camera; finite and non-zero.
  Eigen::Vector3d direction{0.4, 0.6, 0.7};
  /// Light colour, linear RGB factors: default a slightly warm white.
  Eigen::Vector3d tint{1.0, 0.97, 0.92};
};

struct colour_options {
  index_t width = 320;   ///< pixels, default 320, range [1, 4096]
  index_t height = 240;  ///< pixels, default 240, range [1, 4096]
  /// Horizontal field of view: radians, default 55 degrees (a webcam-like lens), range
  /// (0, 3).
  double horizontal_fov = 55 * std::numbers::pi / 180;
  /// Gaussian sensor noise sigma: 8-bit levels, default 2, range [0, inf).
  double pixel_noise = 2.0;
  /// Where the optical axis meets the image, as a fraction of the height from the top:
  /// default 0.5 (the centre), range [0, 1]. Above 0.5 the view looks upward, so that with a
  /// narrow lens (a close-up of the upper body, faces 24-80 px across at 640x480) the head
  /// stays in the frame.
  double principal_y = 0.5;

  void validate(std::string_view where = "articulate::sim::colour_options") const {
    require(width > 0 && width <= 4096, where, "width", "must be in [1, 4096]", width);
    require(height > 0 && height <= 4096, where, "height", "must be in [1, 4096]", height);
    require(std::isfinite(horizontal_fov) && horizontal_fov > 0 && horizontal_fov < 3, where,
            "horizontal_fov", "must be in (0, 3) radians", horizontal_fov);
    require(std::isfinite(pixel_noise) && pixel_noise >= 0, where, "pixel_noise",
            "must be finite and >= 0", pixel_noise);
    require(std::isfinite(principal_y) && principal_y >= 0 && principal_y <= 1, where,
            "principal_y", "must be in [0, 1]", principal_y);
  }
  [[nodiscard]] pinhole_camera camera() const {
    pinhole_camera c = pinhole_camera::from_horizontal_fov(width, height, horizontal_fov);
    if (principal_y != 0.5) c.cy = principal_y * static_cast<double>(height - 1);
    return c;
  }
};

namespace detail {
/// Deterministic value in [0, 1) for an integer lattice point.
inline double lattice_hash(std::int64_t i, std::int64_t j, std::uint64_t salt) {
  splitmix64 m{static_cast<std::uint64_t>(i) * 0x9e3779b97f4a7c15ULL ^
               static_cast<std::uint64_t>(j) * 0xc2b2ae3d27d4eb4fULL ^ salt};
  return static_cast<double>(m() >> 11) * 0x1.0p-53;
}
/// Smooth value noise in [0, 1) on a lattice of the given cell size.
inline double value_noise(double u, double v, double cell, std::uint64_t salt) {
  const double fu = u / cell, fv = v / cell;
  const double iu = std::floor(fu), iv = std::floor(fv);
  const double a = fu - iu, b = fv - iv;
  const double sa = a * a * (3 - 2 * a), sb = b * b * (3 - 2 * b);
  const auto i = static_cast<std::int64_t>(iu), j = static_cast<std::int64_t>(iv);
  const double n00 = lattice_hash(i, j, salt), n10 = lattice_hash(i + 1, j, salt);
  const double n01 = lattice_hash(i, j + 1, salt), n11 = lattice_hash(i + 1, j + 1, salt);
  return (n00 * (1 - sa) + n10 * sa) * (1 - sb) + (n01 * (1 - sa) + n11 * sa) * sb;
}
}  // namespace detail

/// The albedo of the head at `p` when appearance::facial_features is set. The face is laid
/// out on the head ellipsoid's unit sphere (u to the subject's left, v up, w to the front,
/// each divided by the ellipsoid's radius; the chin at v = -1), in proportions of an adult
/// face: eyes at v = 0.08, 0.4 of the half-width from the middle; brows 0.17 above them; the
/// nose from the eyes down to v = -0.33; the mouth at v = -0.55; the hairline at v = 0.40.
[[nodiscard]] inline Eigen::Vector3d face_albedo(const scene& s, const Eigen::Vector3d& p,
                                                 const appearance& a) {
  const ellipsoid* head = nullptr;
  for (const auto& e : s.body.ellipsoids)
    if (e.part == body_part::head) head = &e.solid;
  if (head == nullptr) return a.skin;
  const Eigen::Vector3d q =
      (head->axes.transpose() * (p - head->centre)).cwiseQuotient(head->radii);
  const double u = q.x(), v = q.y(), w = q.z();
  // Hair: above the hairline, over the back, and down the sides to the ears.
  if (v > 0.40 - 0.08 * u * u || w < 0.0 || (w < 0.38 && v > -0.2)) return a.hair;
  const Eigen::Vector3d skin = a.skin;
  const auto sq = [](double x) { return x * x; };
  // Eyes, each in a shadowed socket: white, with a dark iris in the middle.
  for (const double ex : {-0.40, 0.40}) {
    const double ey = 0.08;
    if (sq((u - ex) / 0.14) + sq((v - ey) / 0.055) < 1) {
      if (sq(u - ex) + sq(v - ey) < sq(0.06)) return Eigen::Vector3d(0.08, 0.06, 0.04);
      return Eigen::Vector3d(0.55, 0.53, 0.50);
    }
    // Brows: a slightly arched band of hair colour.
    const double t = (u - ex) / 0.22;
    const double arch = ey + 0.17 - 0.06 * t * t;
    if (std::abs(t) < 1 && v > arch && v < arch + 0.09) return a.hair;
    if (sq((u - ex) / 0.24) + sq((v - ey) / 0.15) < 1) return 0.60 * skin;
  }
  // Nose: a lit bridge, shaded sides, dark nostrils.
  if (sq((std::abs(u) - 0.085) / 0.05) + sq((v + 0.33) / 0.03) < 1) return 0.30 * skin;
  if (v > -0.32 && v < 0.0) {
    if (std::abs(u) < 0.07) return (1.12 * skin).cwiseMin(1.0);
    if (std::abs(u) < 0.16) return 0.78 * skin;
  }
  // Mouth: darker red lips with a dark line between them.
  if (sq(u / 0.28) + sq((v + 0.55) / 0.075) < 1) {
    if (std::abs(v + 0.55) < 0.018) return 0.25 * skin;
    return skin.cwiseProduct(Eigen::Vector3d(0.80, 0.45, 0.45));
  }
  // Shadow under the jaw line.
  if (v < -0.82) return 0.80 * skin;
  return skin;
}

/// The albedo (linear RGB) at a hit, with the textures of the room and the clothes.
[[nodiscard]] inline Eigen::Vector3d surface_albedo(const scene& s, const scene_hit& h,
                                                    const appearance& a) {
  const Eigen::Vector3d& p = h.point;
  switch (h.what) {
    case material::skin: {
      if (h.part == body_part::head && a.facial_features) return face_albedo(s, p, a);
      if (h.part == body_part::head) {
        // Hair on the top and back of the head: the face looks toward the camera.
        const double up = h.normal.dot(s.body.head_axes.col(1));
        const double front = h.normal.dot(s.body.head_axes.col(2));
        if (up > 0.55 || front < -0.25) return a.hair;
      }
      return a.skin;
    }
    case material::shirt: {
      if (a.long_sleeves && (h.part == body_part::forearm_l || h.part == body_part::forearm_r))
        return a.shirt;
      if (a.striped_shirt && std::fmod(std::abs(p.y()) * 12.0, 1.0) < 0.35) return 0.5 * a.shirt;
      return a.shirt;
    }
    case material::trousers:
      return a.trousers;
    case material::hair:
      return a.hair;
    case material::wall: {
      for (const poster& q : s.space.posters)
        if (p.x() >= q.x0 && p.x() < q.x1 && p.y() >= q.y0 && p.y() < q.y1) {
          const double u = (p.x() - q.x0) / q.period, v = (p.y() - q.y0) / q.period;
          const bool odd =
              q.checks
                  ? ((static_cast<long>(std::floor(u)) + static_cast<long>(std::floor(v))) & 1) != 0
                  : (static_cast<long>(std::floor(u)) & 1) != 0;
          return odd ? q.colour_a : q.colour_b;
        }
      // Plain paint with faint blotches: too little texture for stereo matching (ch. 6).
      const double n = detail::value_noise(p.x(), p.y(), 0.3, 11);
      return Eigen::Vector3d(0.78, 0.76, 0.70) * (0.96 + 0.04 * n);
    }
    case material::floor: {
      const bool odd = ((static_cast<long>(std::floor(p.x() / 0.3)) +
                         static_cast<long>(std::floor(p.z() / 0.3))) &
                        1) != 0;
      const double n = detail::value_noise(p.x(), p.z(), 0.05, 23);
      return (odd ? Eigen::Vector3d(0.45, 0.40, 0.35) : Eigen::Vector3d(0.30, 0.26, 0.22)) *
             (0.85 + 0.3 * n);
    }
    case material::furniture: {
      // Wood grain: stretched noise along x.
      const double n = detail::value_noise(p.x() * 0.2, p.y() * 4.0 + p.z() * 4.0, 0.02, 37);
      return Eigen::Vector3d(0.50, 0.32, 0.18) * (0.75 + 0.45 * n);
    }
    case material::clutter: {
      const double n = detail::value_noise(p.x() + p.z(), p.y(), 0.03, 41);
      return Eigen::Vector3d(0.2 + 0.6 * n, 0.25, 0.8 - 0.6 * n);
    }
    default:
      return Eigen::Vector3d::Zero();
  }
}

/// Renders a colour frame. The forearms' material follows `a.long_sleeves` only through
/// the body solids (pose_solids(..., long_sleeves)); surface_albedo handles both.
template <bit_engine Engine>
[[nodiscard]] image<colour8> render_colour(const colour_options& o, const scene& s,
                                           const appearance& a, const illumination& light,
                                           Engine& engine) {
  constexpr std::string_view where = "articulate::sim::render_colour";
  o.validate(where);
  require(std::isfinite(light.gain) && light.gain >= 0, where, "light.gain",
          "must be finite and >= 0", light.gain);
  require(std::isfinite(light.ambient) && light.ambient >= 0 && light.ambient <= 1, where,
          "light.ambient", "must be in [0, 1]", light.ambient);
  require(light.direction.allFinite() && light.direction.norm() > 0, where, "light.direction",
          "must be finite and non-zero", light.direction.norm());
  const pinhole_camera cam = o.camera();
  const Eigen::Vector3d toward_light = -light.direction.normalized();
  image<colour8> out(o.height, o.width);
  const camera_view view(s, cam);
  for (index_t y = 0; y < o.height; ++y)
    for (index_t x = 0; x < o.width; ++x) {
      const scene_hit h =
          view.cast(camera_ray(cam, static_cast<double>(x), static_cast<double>(y)));
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      if (h.hit()) {
        const double diffuse = std::max(0.0, h.normal.dot(toward_light));
        const double shade = light.gain * (light.ambient + (1 - light.ambient) * diffuse);
        c = surface_albedo(s, h, a).cwiseProduct(light.tint) * shade;
      }
      std::uint8_t v[3];
      for (int k = 0; k < 3; ++k) {
        const double level = 255.0 * c[k] + o.pixel_noise * normal(engine);
        v[k] = static_cast<std::uint8_t>(std::clamp(std::round(level), 0.0, 255.0));
      }
      out(y, x) = colour8{v[0], v[1], v[2]};
    }
  return out;
}

}  // namespace articulate::sim
