#pragma once
// The default renderer of sec. 7.2 / Fig. 7.1 for the chapter-7 upper body.
//
// Each cylinder (head, torso, upper arms, forearms; fixed width, length following the
// joints; the torso's elliptic section as the camera sees it, torso_section_seen in
// upper_body.hpp) is drawn as the planar quad between its two occluding boundary
// segments, split into two triangles (raster.hpp: exact fill rule, no cracks, no
// overlap). The boundary segments are the exact tangent lines seen from the camera
// centre: for an axis at distance D from the centre, the tangent points are shifted
// r^2/D towards the camera and r sqrt(1 - r^2/D^2) sideways. Both lines lie in the plane
// e1 . P = D - r^2/D (e1 the unit vector from the centre to the axis, perpendicular to
// it). The thesis draws that plane's depth, up to r behind the cylinder's front surface;
// we draw the parallel plane pi/4 t nearer the camera (t = r for a round limb, the
// section's half depth towards the camera for the torso): the mean depth of the visible
// surface across the silhouette (a half-disc's mean height is pi/4 of its radius), so a
// limb fitted to measured depths has its axis, where the joints are, at the right depth
// rather than up to r too far. Depth is interpolated
// perspective-correctly: 1/z is affine in (x, y) on that plane, and is clamped to the
// quad's vertex depths moved onto it.
//
// Hands are squares at the hand joint's single depth sized by the projected forearm
// width: the exact image bounding box of the sphere of the forearm's radius at the hand
// (half-size ~ f r / z), so a forearm pointing at the camera, whose quad degenerates,
// still renders and its end disc is covered (Fig. 7.1).
//
// Nothing is drawn closer than options.near_plane: cylinder axes are clipped at
// z = near_plane + 2 r (so the tangent points stay in front of it), a hand square needs
// z >= near_plane + r. A body entirely behind the camera renders nothing. A part whose
// projection leaves the +-2^21 pixel guard band of raster.hpp is not drawn.

#include <articulate/body/upper_body.hpp>
#include <articulate/core/camera.hpp>
#include <articulate/core/error.hpp>
#include <articulate/core/image.hpp>
#include <articulate/core/rect.hpp>
#include <articulate/core/simd_dispatch.hpp>
#include <articulate/render/depth_renderer.hpp>
#include <articulate/render/raster.hpp>
#include <articulate/render/row_spans.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <string_view>

namespace articulate {

/// One screen-space primitive: a cylinder's quad or a hand's square.
struct depth_part {
  enum class kind : unsigned char { none, quad, square };
  kind type = kind::none;
  std::array<raster::fixed_point, 4> vertices{};  ///< quad A+, B+, B-, A- (snapped)
  float inv_a = 0, inv_b = 0, inv_c = 0;          ///< quad: 1/z = inv_a x + inv_b y + inv_c
  float z_min = 0, z_max = 0;                     ///< quad: clamp range; square: z_min is its depth
  rect pixels{};                                  ///< square: covered pixels (unclipped)
  rect bounds{};  ///< every pixel draw() can write, inside the image
  /// What the part was projected from: the axis end points, radius and half depth of a
  /// cylinder (hand and radius of a square), so an unchanged input is recognised without
  /// projecting it again.
  std::array<double, 8> source{};
  friend bool operator==(const depth_part&, const depth_part&) = default;
};

/// The eight parts of the chapter-7 body, in the order of cylinder_renderer's parts.
enum class body_part : unsigned char {
  head,
  torso,
  upper_arm_l,
  upper_arm_r,
  forearm_l,
  forearm_r,
  hand_l,
  hand_r
};
inline constexpr std::size_t body_part_count = 8;

struct cylinder_renderer_options {
  /// Nothing nearer than this is drawn. Metres, default 0.05, range (0, inf): depth
  /// sensors see nothing this close, and it keeps 1/z finite.
  double near_plane = 0.05;
};

class cylinder_renderer {
 public:
  using body_type = upper_body;
  using parts_type = std::array<depth_part, body_part_count>;

  cylinder_renderer() = default;
  explicit cylinder_renderer(const cylinder_renderer_options& options) : options_(options) {
    require(std::isfinite(options.near_plane) && options.near_plane > 0,
            "articulate::cylinder_renderer", "near_plane", "must be finite and > 0",
            options.near_plane);
  }
  [[nodiscard]] const cylinder_renderer_options& options() const noexcept { return options_; }

  /// The parts of `body` seen by `camera`. Throws naming the bad parameter for a
  /// non-finite joint, a width that is not > 0, or an invalid camera.
  [[nodiscard]] parts_type project(const upper_body& body, const pinhole_camera& camera) const {
    return project(body, camera, nullptr);
  }

  /// The same, reusing each part of `previous` whose inputs (end points and radius) are
  /// unchanged: what an MCMC move that changes one limb needs. `previous` must come from
  /// project() with the same camera (the incremental evaluator's use).
  [[nodiscard]] parts_type project(const upper_body& body, const pinhole_camera& camera,
                                   const parts_type& previous) const {
    return project(body, camera, &previous);
  }

  [[nodiscard]] static rect bounds(const depth_part& part) noexcept { return part.bounds; }

  /// Calls f(y, x0, x1) for every run [x0, x1) of row y that `part` covers inside
  /// `clip` (a rect or row_spans): the exact coverage of raster.hpp, clipped.
  template <class Region, class F>
  static void for_each_span(const depth_part& part, const Region& clip, F&& f) {
    const rect r = intersect(part.bounds, region_bounds(clip));
    if (r.empty()) return;
    const auto clipped = [&](index_t y, index_t x0, index_t x1) {
      const auto [c0, c1] = region_row(clip, y);
      x0 = std::max(x0, c0);
      x1 = std::min(x1, c1);
      if (x0 < x1) f(y, x0, x1);
    };
    if (part.type == depth_part::kind::square) {
      for (index_t y = r.y; y < r.bottom(); ++y) clipped(y, r.x, r.right());
    } else if (part.type == depth_part::kind::quad) {
      const auto& v = part.vertices;
      // The pair of triangles (v0 v1 v2), (v0 v2 v3) of sec. 7.2, in one pass.
      raster::rasterize_quad(v[0], v[1], v[2], v[3], r, clipped);
    }
  }

  /// Min-depth shading of the run [x0, x1) of row y (pointer to the row's first pixel):
  /// the square's constant depth, or the quad's plane 1/z = a x + b y + c clamped to
  /// its vertex depths. A pixel's value depends only on the part and the pixel.
  static void shade(const depth_part& part, float* row, index_t y, index_t x0,
                    index_t x1) noexcept {
    const auto begin = static_cast<int>(x0), end = static_cast<int>(x1);
    const std::int32_t lo = std::bit_cast<std::int32_t>(part.z_min),
                       hi = std::bit_cast<std::int32_t>(part.z_max);
    if (part.type == depth_part::kind::square) {
      for (int x = begin; x < end; ++x) row[x] = lower(row[x], lo);
      return;
    }
    const float a = part.inv_a, base = part.inv_b * static_cast<float>(y) + part.inv_c;
    // int loop index and plain selects keep this loop vectorisable. Depths compare as
    // their bit patterns (integer order is float order for non-negative floats and
    // +inf; a negative or NaN 1/z, never expected, lands on a clamp bound).
    for (int x = begin; x < end; ++x) {
      std::int32_t z = std::bit_cast<std::int32_t>(1.0f / (a * static_cast<float>(x) + base));
      z = z > lo ? z : lo;
      z = z < hi ? z : hi;
      row[x] = lower(row[x], z);
    }
  }

  /// Pixels per block of shade_in_blocks().
  static constexpr index_t shade_block = 8;  // the lane count of the vectors below

  /// shade() of the run [x0, x1), which may read and rewrite unchanged every pixel of the
  /// blocks of shade_block pixels it touches, columns [x0 rounded down, x1 rounded up to a
  /// multiple of shade_block): they must be addressable and not written concurrently.
  /// Columns before 0 are not in the row and are left out. Whole masked vectors, without the
  /// scalar remainders that cost more than the pixels on a limb's short runs; the same
  /// values as shade().
  ARTICULATE_ALWAYS_INLINE static void shade_in_blocks(const depth_part& part, float* row,
                                                       index_t y, index_t x0, index_t x1) noexcept {
    x0 = std::max<index_t>(x0, 0);
#if defined(__GNUC__)
    using vf = detail::vector_of<float, 4 * shade_block>::type;
    using vi = detail::vector_of<std::int32_t, 4 * shade_block>::type;
    const bool quad = part.type == depth_part::kind::quad;
    const float a = part.inv_a, base = part.inv_b * static_cast<float>(y) + part.inv_c;
    const std::int32_t lo = std::bit_cast<std::int32_t>(part.z_min),
                       hi = std::bit_cast<std::int32_t>(part.z_max);
    for (index_t b = x0 / shade_block * shade_block; b < x1; b += shade_block) {
      const vi columns = vi{0, 1, 2, 3, 4, 5, 6, 7} + static_cast<std::int32_t>(b);
      const vi out =
          (columns < static_cast<std::int32_t>(x0)) | (columns >= static_cast<std::int32_t>(x1));
      vi z = vi{} + lo;
      if (quad) {  // the operations of shade(), lane by lane
        z = reinterpret_cast<vi>(1.0f / (a * __builtin_convertvector(columns, vf) + base));
        z = z > lo ? z : lo;
        z = z < hi ? z : hi;
      }
      z |= out & 0x7fffffff;  // above every depth: leaves the pixel
      vi d;
      std::memcpy(&d, row + b, sizeof d);
      d = d < z ? d : z;
      std::memcpy(row + b, &d, sizeof d);
    }
#else
    shade(part, row, y, x0, x1);
#endif
  }

  /// Min-depth draw of `part` into the pixels of `clip` (a rect or row_spans inside
  /// `depth`). A pixel's value does not depend on the clip.
  template <class Region>
  static void draw(const depth_part& part, image_view<float> depth, const Region& clip) {
    for_each_span(part, clip,
                  [&](index_t y, index_t x0, index_t x1) { shade(part, depth.row(y), y, x0, x1); });
  }

 private:
  // min(depth, the depth whose bit pattern is z), on the bit patterns.
  static float lower(float depth, std::int32_t z) noexcept {
    const auto d = std::bit_cast<std::int32_t>(depth);
    return std::bit_cast<float>(d < z ? d : z);
  }

  [[nodiscard]] parts_type project(const upper_body& body, const pinhole_camera& camera,
                                   const parts_type* previous) const {
    constexpr std::string_view where = "articulate::cylinder_renderer::project";
    body.validate(where);
    camera.validate(where);
    const upper_body_pose& p = body.pose;
    const body_shape& s = body.shape;
    const rect image{0, 0, camera.width, camera.height};
    const auto [sl, sr] = p.shoulders();
    parts_type parts;
    // half_depth: how far the section's front lies before the axis (the radius of a round one).
    const auto make = [&](std::size_t i, const Eigen::Vector3d& a, const Eigen::Vector3d* b,
                          double radius, double half_depth) {
      const std::array<double, 8> source = {
          a.x(),  a.y(),     a.z(), b ? b->x() : 0.0, b ? b->y() : 0.0, b ? b->z() : 0.0,
          radius, half_depth};
      if (previous && (*previous)[i].source == source) {
        parts[i] = (*previous)[i];
        return;
      }
      parts[i] =
          b ? cylinder(a, *b, radius, half_depth, camera, image) : square(a, radius, camera, image);
      parts[i].source = source;
    };
    const Eigen::Vector3d top = p.top_head(), pelvis = p.pelvis();
    const auto round_part = [&](std::size_t i, const Eigen::Vector3d& a, const Eigen::Vector3d* b,
                                double radius) { make(i, a, b, radius, radius); };
    round_part(0, top, &p.lower_neck, 0.5 * s.head_width);
    // The torso's section in whole millimetres: a small shoulder move that leaves it within
    // a millimetre (a tenth of a pixel at 2 m and 176x144) reuses the torso instead of
    // redrawing it.
    const torso_section torso = torso_section_seen(p, s);
    const auto millimetres = [](double v) {
      return std::max(0.001, 0.001 * std::round(1000.0 * v));
    };
    make(1, p.lower_neck, &pelvis, millimetres(torso.half_width), millimetres(torso.half_depth));
    round_part(2, sl, &p.elbow_l, 0.5 * s.upper_arm_width);
    round_part(3, sr, &p.elbow_r, 0.5 * s.upper_arm_width);
    round_part(4, p.elbow_l, &p.hand_l, 0.5 * s.forearm_width);
    round_part(5, p.elbow_r, &p.hand_r, 0.5 * s.forearm_width);
    round_part(6, p.hand_l, nullptr, 0.5 * s.forearm_width);
    round_part(7, p.hand_r, nullptr, 0.5 * s.forearm_width);
    return parts;
  }

  [[nodiscard]] depth_part cylinder(Eigen::Vector3d a, Eigen::Vector3d b, double radius,
                                    double half_depth, const pinhole_camera& cam,
                                    const rect& image) const {
    depth_part part;
    // Clip the axis to the near limit.
    const double z_clip = options_.near_plane + 2.0 * radius;
    if (a.z() < z_clip && b.z() < z_clip) return part;
    if (a.z() < z_clip) a = b + (a - b) * ((b.z() - z_clip) / (b.z() - a.z()));
    if (b.z() < z_clip) b = a + (b - a) * ((a.z() - z_clip) / (a.z() - b.z()));
    const Eigen::Vector3d axis = b - a;
    const double length = axis.norm();
    if (!(length > 1e-9)) return part;  // no length: the hand square covers it
    const Eigen::Vector3d u = axis / length;
    const Eigen::Vector3d q = a - a.dot(u) * u;  // foot of the perpendicular from the centre
    const double d = q.norm();
    if (!(d > radius * (1.0 + 1e-9))) return part;  // camera inside the cylinder / pointing
    const Eigen::Vector3d e1 = q / d;
    const Eigen::Vector3d n = u.cross(e1);
    const Eigen::Vector3d in = -(radius * radius / d) * e1;
    const Eigen::Vector3d side = radius * std::sqrt(1.0 - (radius / d) * (radius / d)) * n;
    const std::array<Eigen::Vector3d, 4> corners = {a + in + side, b + in + side, b + in - side,
                                                    a + in - side};
    double z_min = corners[0].z(), z_max = corners[0].z();
    rect bounds{};
    for (std::size_t i = 0; i < 4; ++i) {
      const point2d pix = cam.project(corners[i]);
      if (!raster::snap(pix.x(), pix.y(), part.vertices[i])) return depth_part{};
      z_min = std::min(z_min, corners[i].z());
      z_max = std::max(z_max, corners[i].z());
    }
    const auto& v = part.vertices;
    bounds =
        unite(raster::triangle_bounds(v[0], v[1], v[2]), raster::triangle_bounds(v[0], v[2], v[3]));
    part.bounds = intersect(bounds, image);
    if (part.bounds.empty()) return depth_part{};
    // Plane e1 . P = h: the tangent points' plane h0 = d - r^2/d, moved pi/4 of the half
    // depth towards the camera (the header comment), at most halfway to the centre so a
    // part hugging the near limit keeps a plane in front; P = z ((x - cx)/fx, (y - cy)/fy, 1).
    // A ray meets the two planes at points whose depths scale by h / h0.
    const double h0 = d - radius * radius / d;
    const double h = std::max(0.5 * h0, h0 - 0.25 * std::numbers::pi * half_depth);
    z_min *= h / h0;
    z_max *= h / h0;
    part.inv_a = static_cast<float>(e1.x() / (cam.fx * h));
    part.inv_b = static_cast<float>(e1.y() / (cam.fy * h));
    part.inv_c =
        static_cast<float>((e1.z() - e1.x() * cam.cx / cam.fx - e1.y() * cam.cy / cam.fy) / h);
    part.z_min = static_cast<float>(z_min);
    part.z_max = static_cast<float>(z_max);
    part.type = depth_part::kind::quad;
    return part;
  }

  /// Image interval [lo, hi] covered by the projection of a sphere of radius r centred
  /// at (c, z) in one image axis: the two planes through the camera centre tangent to
  /// the sphere, k = (c z +- r sqrt(c^2 + z^2 - r^2)) / (z^2 - r^2); needs z > r.
  static void sphere_extent(double c, double z, double r, double f, double principal, double& lo,
                            double& hi) noexcept {
    const double den = z * z - r * r, root = r * std::sqrt(c * c + z * z - r * r);
    lo = principal + f * (c * z - root) / den;
    hi = principal + f * (c * z + root) / den;
  }

  [[nodiscard]] depth_part square(const Eigen::Vector3d& hand, double radius,
                                  const pinhole_camera& cam, const rect& image) const {
    depth_part part;
    if (!(hand.z() >= options_.near_plane + radius)) return part;
    // The square is the image bounding box of the hand's sphere of the forearm's
    // radius: it holds the projection of any disc of that radius centred at the hand,
    // so the end of a forearm pointing at the camera is always covered. On the optical
    // axis its half-size is f r / sqrt(z^2 - r^2) ~ the projected forearm radius.
    double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
    sphere_extent(hand.x(), hand.z(), radius, cam.fx, cam.cx, x0, x1);
    sphere_extent(hand.y(), hand.z(), radius, cam.fy, cam.cy, y0, y1);
    part.pixels =
        raster::square_pixels(0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.5 * (x1 - x0), 0.5 * (y1 - y0));
    part.bounds = intersect(part.pixels, image);
    if (part.bounds.empty()) return depth_part{};
    part.z_min = part.z_max = static_cast<float>(hand.z());
    part.type = depth_part::kind::square;
    return part;
  }

  cylinder_renderer_options options_{};
};

static_assert(depth_renderer<cylinder_renderer>);
static_assert(span_renderer<cylinder_renderer>);

}  // namespace articulate
