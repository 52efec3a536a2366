#pragma once
// The default renderer of sec. 7.2 / Fig. 7.1 for the chapter-7 upper body.
//
// Each cylinder (head, torso, upper arms, forearms; fixed width, length following the
// joints) is a closed cylinder with flat end caps: the side surface between the two end
// points and a disc across the axis at each of them. The end points are the joints, except
// that an upper arm starts options.shoulder_cap of its radii beyond the shoulder, on the
// axis from the elbow through the shoulder (the surface over the shoulder joint). A round
// limb's section is a circle of its radius r; the torso's is the ellipse of its section as
// the camera sees it (torso_section_seen in upper_body.hpp): semi-axis half_width sideways
// (n = u x e1, u the axis direction, e1 the unit vector from the camera centre to the axis,
// perpendicular to it) and half_depth along e1.
//
// Every pixel a cylinder covers gets the depth of the nearest point of that closed
// surface on the pixel centre's ray: the ray t w, w = ((x - cx)/fx, (y - cy)/fy, 1) (so
// depth = t), enters the infinite elliptic tube at
//   t_side = C / (d p + sqrt(b^2 p^2 - (b/a)^2 C q^2)),  C = d^2 - b^2,
// (p = w . e1, q = w . n, d the axis' distance from the centre, a = half_width,
// b = half_depth) and the slab between the caps at t_cap = (g > 0 ? k_a : k_b) / g
// (g = w . u, k_a and k_b the end points' coordinates along u); it meets the surface first
// at max(t_side, t_cap), which is what is drawn (clamped to the cylinder's depth range, so
// rounding at the outline stays within it). p, q and g are affine in (x, y): a pixel
// costs a division and a square root, in float, 8 pixels a vector.
//
// Coverage is the cylinder's exact silhouette, the convex hull of its end caps' images
// (raster.hpp, rasterize_quad_and_ellipses): the quad between the two occluding boundary
// segments, whose end points are the tangent points seen from the camera centre (for
// the section ellipse, shifted b^2/d towards the camera and a sqrt(1 - b^2/d^2)
// sideways), and the two caps' ellipses. A camera inside the tube (d <= b: a limb
// pointing at it) sees only the near cap; the quad is then absent.
//
// Hands are squares at the hand joint's single depth sized by the projected forearm
// width: the exact image bounding box of the sphere of the forearm's radius at the hand
// (half-size ~ f r / z). A forearm pointing at the camera shows its flat end cap at the
// hand, at the hand's depth (Fig. 7.1).
//
// Nothing is drawn closer than options.near_plane: cylinder axes are clipped at
// z = near_plane + 2 R (R the larger semi-axis; every cap point stays in front of
// near_plane + R, where a clipped end gets its cap), a hand square needs z >= near_plane
// + r. A body entirely behind the camera renders nothing. A part whose projection leaves
// the +-2^21 pixel guard band of raster.hpp is not drawn.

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
#include <string_view>

#if defined(__GNUC__) && defined(__SSE__)
#include <xmmintrin.h>
#endif

namespace articulate {

/// One screen-space primitive: a capped cylinder or a hand's square.
struct depth_part {
  enum class kind : unsigned char { none, cylinder, square };
  kind type = kind::none;
  bool has_quad = false;  ///< cylinder: the silhouette has its straight middle part
  std::array<raster::fixed_point, 4> vertices{};  ///< quad A+, B+, B-, A- (snapped)
  std::array<raster::ellipse, 2> caps{};          ///< cylinder: the end caps' images (A, B)
  /// cylinder: which surfaces the camera can see (the header comment): the side alone
  /// (the camera between the caps' planes), the side and one cap, or one cap alone (the
  /// camera inside the tube).
  enum class seen_surfaces : unsigned char { side, side_and_cap, cap };
  seen_surfaces seen = seen_surfaces::side;
  /// cylinder shading: the affine forms b p, q and g of the pixel, each as {x coefficient,
  /// y coefficient, constant}; (b/a)^2 C, d / b, C and 1 / C; the seen cap's k and 1 / k.
  std::array<float, 3> p{}, q{}, g{};
  float m = 0, d_over_b = 0, c = 0, inv_c = 0, k = 0, inv_k = 0;
  float z_min = 0, z_max = 0;  ///< cylinder: depth range; square: z_min is its depth
  rect pixels{};               ///< square: covered pixels (unclipped)
  rect bounds{};               ///< every pixel draw() can write, inside the image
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

  /// How far each upper arm's cylinder reaches beyond its shoulder joint, along the arm's
  /// axis away from the elbow, in the upper arm's radii. Dimensionless, default 1, range
  /// [0, 4]; 0 = the thesis's cylinder from joint to joint. Reason: the surface over a
  /// shoulder (the deltoid) lies about one arm radius beyond the joint's centre, as a
  /// capsule's end does; a cylinder that stops at the joint leaves it unexplained, and
  /// the fitted shoulders then move up and inwards to cover it, which makes the upper arm
  /// long and the shoulders narrow in the estimated shape. Not in the thesis.
  double shoulder_cap = 1.0;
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
    require(std::isfinite(options.shoulder_cap) && options.shoulder_cap >= 0 &&
                options.shoulder_cap <= 4,
            "articulate::cylinder_renderer", "shoulder_cap", "must be in [0, 4]",
            options.shoulder_cap);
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

  /// project(body, camera, previous) written only where it differs from `previous`: sets
  /// changed[i] (an array of parts_type's size) to whether part i's inputs changed, writes
  /// out[i] only for those parts (out[i] of an unchanged part is left as it was) and
  /// returns their count. A changed part's projection differs from previous[i] (it holds
  /// its inputs), an unchanged one's equals it, so changed[i] is !(project(...)[i] ==
  /// previous[i]). Saves copying and comparing the unchanged parts: what an MCMC move that
  /// changes one limb needs. `previous` must come from project() with the same camera and
  /// must not be `out`. Throws as project().
  std::size_t project_changes(const upper_body& body, const pinhole_camera& camera,
                              const parts_type& previous, parts_type& out,
                              unsigned char* changed) const {
    return project_into(body, camera, &previous, out, changed);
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
    } else if (part.type == depth_part::kind::cylinder) {
      const auto& v = part.vertices;
      raster::rasterize_quad_and_ellipses(part.has_quad, v[0], v[1], v[2], v[3], part.caps[0],
                                          part.caps[1], r, clipped);
    }
  }

  /// Min-depth shading of the run [x0, x1) of row y (pointer to the row's first pixel):
  /// the square's constant depth, or the depth where the pixel's ray first meets the
  /// cylinder (the header comment), clamped to [z_min, z_max]. A pixel's value depends
  /// only on the part and the pixel.
  static void shade(const depth_part& part, float* row, index_t y, index_t x0,
                    index_t x1) noexcept {
    const auto begin = static_cast<int>(x0), end = static_cast<int>(x1);
    const std::int32_t lo = std::bit_cast<std::int32_t>(part.z_min),
                       hi = std::bit_cast<std::int32_t>(part.z_max);
    if (part.type == depth_part::kind::square) {
      for (int x = begin; x < end; ++x) row[x] = lower(row[x], lo);
      return;
    }
    const row_forms f(part, y);
    for (int x = begin; x < end; ++x) {
      const float fx = static_cast<float>(x);
      const float g = part.g[0] * fx + f.g;
      float t = part.k / g;  // the cap's plane
      if (part.seen != depth_part::seen_surfaces::cap) {
        const float p = part.p[0] * fx + f.p, q = part.q[0] * fx + f.q;
        float disc = p * p - part.m * (q * q);
        disc = std::bit_cast<std::int32_t>(disc) > 0 ? disc : 0.0f;
        const float den = part.d_over_b * p + std::sqrt(disc);
        if (part.seen == depth_part::seen_surfaces::side) {
          t = part.c / den;
        } else {
          // The later entry: the smaller of the positive reciprocals c / den and g / k,
          // compared as unsigned bit patterns (a negative one, a ray's rounding at the
          // outline, counts as larger than any).
          const std::uint32_t side = std::bit_cast<std::uint32_t>(den * part.inv_c),
                              cap = std::bit_cast<std::uint32_t>(g * part.inv_k);
          t = 1.0f / std::bit_cast<float>(side < cap ? side : cap);
        }
      }
      // Depths compare as their bit patterns (integer order is float order for
      // non-negative floats and +inf; a negative depth lands on z_min, a NaN one, never
      // expected, on z_max).
      std::int32_t z = std::bit_cast<std::int32_t>(t);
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
    const block_shader<false> shader(part);
    shader(row, y, x0, x1);
  }

  /// shade_in_blocks() of one part over any number of runs, with the part's numbers held
  /// in vectors across them (a limb's runs are one to three blocks, so broadcasting the
  /// numbers per run costs about as much as shading). The same values as shade().
  /// Wide = true takes the 8-lane square root in one AVX instruction: only for code
  /// compiled for AVX2 (inside an ARTICULATE_TARGET_AVX2 function; with GCC, as the
  /// instruction is written as inline assembly), where it gives the same IEEE results.
  template <bool Wide = false>
  class block_shader {
   public:
    ARTICULATE_ALWAYS_INLINE explicit block_shader(const depth_part& part) noexcept : part_(part) {
#if defined(__GNUC__)
      cylinder_ = part.type == depth_part::kind::cylinder;
      seen_ = part.seen;
      lo_ = std::bit_cast<std::int32_t>(part.z_min);
      hi_ = std::bit_cast<std::int32_t>(part.z_max);
      pa_ = vf{} + part.p[0];
      qa_ = vf{} + part.q[0];
      ga_ = vf{} + part.g[0];
      m_ = vf{} + part.m;
      d_over_b_ = vf{} + part.d_over_b;
      c_ = vf{} + part.c;
      inv_c_ = vf{} + part.inv_c;
      k_ = vf{} + part.k;
      inv_k_ = vf{} + part.inv_k;
#endif
    }

    /// shade_in_blocks(part, row, y, x0, x1).
    ARTICULATE_ALWAYS_INLINE void operator()(float* row, index_t y, index_t x0,
                                             index_t x1) const noexcept {
      x0 = std::max<index_t>(x0, 0);
#if defined(__GNUC__)
      // The row's forms, as shade() computes them; the row's stores may alias the part as
      // far as the compiler knows, so everything else comes from the members.
      const row_forms f(part_, y);
      const vf pr = vf{} + f.p, qr = vf{} + f.q, gr = vf{} + f.g;
      const std::int32_t lo = lo_, hi = hi_;
      for (index_t b = x0 / shade_block * shade_block; b < x1; b += shade_block) {
        const vi columns = vi{0, 1, 2, 3, 4, 5, 6, 7} + static_cast<std::int32_t>(b);
        const vi out =
            (columns < static_cast<std::int32_t>(x0)) | (columns >= static_cast<std::int32_t>(x1));
        vi z = vi{} + lo;
        if (cylinder_) {  // the operations of shade(), lane by lane
          const vf fx = __builtin_convertvector(columns, vf);
          const vf g = ga_ * fx + gr;
          vf t = k_ / g;
          if (seen_ != depth_part::seen_surfaces::cap) {
            const vf p = pa_ * fx + pr, q = qa_ * fx + qr;
            vi disc = reinterpret_cast<vi>(p * p - m_ * (q * q));
            disc = disc > 0 ? disc : vi{};
            vf root = reinterpret_cast<vf>(disc);
            sqrt_lanes(root);
            const vf den = d_over_b_ * p + root;
            if (seen_ == depth_part::seen_surfaces::side) {
              t = c_ / den;
            } else {
              const vu side = reinterpret_cast<vu>(den * inv_c_),
                       cap = reinterpret_cast<vu>(g * inv_k_);
              t = 1.0f / reinterpret_cast<vf>(side < cap ? side : cap);
            }
          }
          z = reinterpret_cast<vi>(t);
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
      shade(part_, row, y, x0, x1);
#endif
    }

   private:
    const depth_part& part_;
#if defined(__GNUC__)
    using vf = detail::vector_of<float, 4 * shade_block>::type;
    using vi = detail::vector_of<std::int32_t, 4 * shade_block>::type;
    using vu = detail::vector_of<std::uint32_t, 4 * shade_block>::type;
    // The square root of every lane in place (IEEE, correctly rounded: the values of
    // std::sqrt). By reference: a 32-byte vector by value changes the ABI without AVX.
    ARTICULATE_ALWAYS_INLINE static void sqrt_lanes(vf& v) noexcept {
#if defined(__x86_64__) && !defined(__clang__)
      if constexpr (Wide) {
        asm("vsqrtps %1, %0" : "=x"(v) : "x"(v));
        return;
      }
#endif
#if defined(__SSE__)
      // Two 4-lane halves in registers (a 4-lane square root is baseline x86-64).
      __m128 lo = __builtin_shufflevector(v, v, 0, 1, 2, 3),
             hi = __builtin_shufflevector(v, v, 4, 5, 6, 7);
      lo = _mm_sqrt_ps(lo);
      hi = _mm_sqrt_ps(hi);
      v = __builtin_shufflevector(lo, hi, 0, 1, 2, 3, 4, 5, 6, 7);
#else
      for (int i = 0; i < 8; ++i) v[i] = std::sqrt(v[i]);
#endif
    }
    bool cylinder_ = false;
    depth_part::seen_surfaces seen_ = depth_part::seen_surfaces::side;
    std::int32_t lo_ = 0, hi_ = 0;
    vf pa_, qa_, ga_, m_, d_over_b_, c_, inv_c_, k_, inv_k_;
#endif
  };

  /// Min-depth draw of `part` into the pixels of `clip` (a rect or row_spans inside
  /// `depth`). A pixel's value does not depend on the clip.
  template <class Region>
  static void draw(const depth_part& part, image_view<float> depth, const Region& clip) {
    for_each_span(part, clip,
                  [&](index_t y, index_t x0, index_t x1) { shade(part, depth.row(y), y, x0, x1); });
  }

 private:
  // The shading forms' values at x = 0 of row y.
  struct row_forms {
    float p, q, g;
    row_forms(const depth_part& part, index_t y) noexcept {
      const auto fy = static_cast<float>(y);
      p = part.p[1] * fy + part.p[2];
      q = part.q[1] * fy + part.q[2];
      g = part.g[1] * fy + part.g[2];
    }
  };
  // min(depth, the depth whose bit pattern is z), on the bit patterns.
  static float lower(float depth, std::int32_t z) noexcept {
    const auto d = std::bit_cast<std::int32_t>(depth);
    return std::bit_cast<float>(d < z ? d : z);
  }

  [[nodiscard]] parts_type project(const upper_body& body, const pinhole_camera& camera,
                                   const parts_type* previous) const {
    parts_type parts;
    (void)project_into(body, camera, previous, parts, nullptr);
    return parts;
  }

  // The shoulders and the torso's section seen (the trigonometry of the head / torso /
  // shoulders group), with the bit patterns of what they are computed from.
  struct body_frame {
    std::array<std::uint64_t, 12> key{};
    bool valid = false;
    Eigen::Vector3d shoulder_l, shoulder_r;
    torso_section torso;
  };
  // body_frame of `body` (validated), remembered per thread for the last inputs seen: most
  // MCMC moves change an arm and leave this group as it was. A pure function of the
  // inputs' bits, so the values never depend on what was projected before.
  [[nodiscard]] static const body_frame& frame_of(const upper_body& body) {
    const upper_body_pose& p = body.pose;
    const std::array<double, 12> inputs = {
        p.lower_neck.x(),    p.lower_neck.y(),    p.lower_neck.z(),       p.pelvis_offset.x(),
        p.pelvis_offset.y(), p.pelvis_offset.z(), p.shoulder_separation,  p.shoulder_theta,
        p.shoulder_phi,      p.shoulder_drop,     body.shape.torso_width, body.shape.torso_depth};
    const auto key = std::bit_cast<std::array<std::uint64_t, 12>>(inputs);
    static thread_local body_frame last;
    if (!last.valid || last.key != key) {
      last.valid = false;  // stays so if the computation throws
      const auto [sl, sr] = p.shoulders();
      last.shoulder_l = sl;
      last.shoulder_r = sr;
      last.torso = torso_section_seen(p, body.shape);
      last.key = key;
      last.valid = true;
    }
    return last;
  }

  // Projects `body` into `parts`. With `previous`, a part whose inputs equal those of
  // previous[i] is reused: copied when `changed` is null, else left as it is in `parts`
  // with changed[i] = 0 (changed[i] = 1 for the others). Returns the parts projected anew.
  std::size_t project_into(const upper_body& body, const pinhole_camera& camera,
                           const parts_type* previous, parts_type& parts,
                           unsigned char* changed) const {
    constexpr std::string_view where = "articulate::cylinder_renderer::project";
    body.validate(where);
    camera.validate(where);
    const upper_body_pose& p = body.pose;
    const body_shape& s = body.shape;
    const rect image{0, 0, camera.width, camera.height};
    const body_frame& frame = frame_of(body);
    const Eigen::Vector3d &sl = frame.shoulder_l, &sr = frame.shoulder_r;
    std::size_t projected = 0;
    // half_depth: how far the section's front lies before the axis (the radius of a round one).
    const auto make = [&](std::size_t i, const Eigen::Vector3d& a, const Eigen::Vector3d* b,
                          double radius, double half_depth) {
      const std::array<double, 8> source = {
          a.x(),  a.y(),     a.z(), b ? b->x() : 0.0, b ? b->y() : 0.0, b ? b->z() : 0.0,
          radius, half_depth};
      if (previous && (*previous)[i].source == source) {
        if (changed)
          changed[i] = 0;
        else
          parts[i] = (*previous)[i];
        return;
      }
      // Built in place: a part is about 460 bytes, and a returned one is copied.
      parts[i] = depth_part{};
      if (b)
        cylinder(a, *b, radius, half_depth, camera, image, parts[i]);
      else
        square(a, radius, camera, image, parts[i]);
      parts[i].source = source;
      if (changed) changed[i] = 1;
      ++projected;
    };
    const Eigen::Vector3d top = p.top_head(), pelvis = p.pelvis();
    const auto round_part = [&](std::size_t i, const Eigen::Vector3d& a, const Eigen::Vector3d* b,
                                double radius) { make(i, a, b, radius, radius); };
    round_part(0, top, &p.lower_neck, 0.5 * s.head_width);
    // The torso's section in whole millimetres: a small shoulder move that leaves it within
    // a millimetre (a tenth of a pixel at 2 m and 176x144) reuses the torso instead of
    // redrawing it.
    const torso_section& torso = frame.torso;
    const auto millimetres = [](double v) {
      return std::max(0.001, 0.001 * std::round(1000.0 * v));
    };
    make(1, p.lower_neck, &pelvis, millimetres(torso.half_width), millimetres(torso.half_depth));
    // The upper arms start options.shoulder_cap radii beyond the shoulder joint.
    const double arm_radius = 0.5 * s.upper_arm_width;
    const auto arm_start = [&](const Eigen::Vector3d& shoulder, const Eigen::Vector3d& elbow) {
      const Eigen::Vector3d away = shoulder - elbow;
      const double n = away.norm();
      if (!(n > 0) || !(options_.shoulder_cap > 0)) return shoulder;
      return Eigen::Vector3d(shoulder + away * (options_.shoulder_cap * arm_radius / n));
    };
    const Eigen::Vector3d start_l = arm_start(sl, p.elbow_l), start_r = arm_start(sr, p.elbow_r);
    round_part(2, start_l, &p.elbow_l, arm_radius);
    round_part(3, start_r, &p.elbow_r, arm_radius);
    round_part(4, p.elbow_l, &p.hand_l, 0.5 * s.forearm_width);
    round_part(5, p.elbow_r, &p.hand_r, 0.5 * s.forearm_width);
    round_part(6, p.hand_l, nullptr, 0.5 * s.forearm_width);
    round_part(7, p.hand_r, nullptr, 0.5 * s.forearm_width);
    return projected;
  }

  // half_width: the section's semi-axis sideways (the radius of a round one); half_depth:
  // along the line of sight (the header comment).
  // Writes into `part`, which must be a default depth_part (left so for a part that
  // draws nothing).
  void cylinder(Eigen::Vector3d a, Eigen::Vector3d b, double half_width, double half_depth,
                const pinhole_camera& cam, const rect& image, depth_part& part) const {
    const double big = std::max(half_width, half_depth);
    // Clip the axis to the near limit.
    const double z_clip = options_.near_plane + 2.0 * big;
    if (a.z() < z_clip && b.z() < z_clip) return;
    if (a.z() < z_clip) a = b + (a - b) * ((b.z() - z_clip) / (b.z() - a.z()));
    if (b.z() < z_clip) b = a + (b - a) * ((a.z() - z_clip) / (a.z() - b.z()));
    const Eigen::Vector3d axis = b - a;
    const double length = axis.norm();
    if (!(length > 1e-9)) return;  // no length: the hand square covers it
    const Eigen::Vector3d u = axis / length;
    const Eigen::Vector3d foot = a - a.dot(u) * u;  // of the perpendicular from the centre
    const double d = foot.norm();
    // e1: from the centre towards the axis; any direction across it for an axis through
    // the centre (whose section is then seen end-on).
    Eigen::Vector3d e1 = foot / d;
    if (!(d > 1e-12 * (1.0 + a.norm()))) {
      const Eigen::Vector3d other =
          std::fabs(u.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
      e1 = u.cross(other).normalized();
    }
    const Eigen::Vector3d n = u.cross(e1);
    const double wa = half_width, wb = half_depth;
    // v . w as an affine form of the pixel, w = ((x - cx)/fx, (y - cy)/fy, 1).
    const auto form = [&](const Eigen::Vector3d& v) {
      return raster::affine_form{v.x() / cam.fx, v.y() / cam.fy,
                                 v.z() - v.x() * cam.cx / cam.fx - v.y() * cam.cy / cam.fy};
    };
    const raster::affine_form pe = form(e1), qn = form(n), gu = form(u);
    const double k_a = a.dot(u), k_b = b.dot(u), c = d * d - wb * wb;
    // The straight part of the outline: the tangent generators, seen from outside the tube.
    if (d > wb * (1.0 + 1e-9)) {
      const Eigen::Vector3d in = -(wb * wb / d) * e1;
      const Eigen::Vector3d side = wa * std::sqrt(1.0 - (wb / d) * (wb / d)) * n;
      const std::array<Eigen::Vector3d, 4> corners = {a + in + side, b + in + side, b + in - side,
                                                      a + in - side};
      for (std::size_t i = 0; i < 4; ++i) {
        const point2d pix = cam.project(corners[i]);
        if (!raster::snap(pix.x(), pix.y(), part.vertices[i])) return fail(part);
      }
      part.has_quad = true;
    }
    // The caps: the ray meets the plane of the cap at end e (coordinate k along u) at
    // t = k / g, at section coordinates (t p - d, t q): inside iff
    // ((k p - d g) / b)^2 + (k q / a)^2 <= g^2.
    const Eigen::Vector3d ends[2] = {a, b};
    const double ks[2] = {k_a, k_b};
    for (std::size_t i = 0; i < 2; ++i) {
      const double k = ks[i];
      const raster::affine_form cu{(k * pe.x_coef - d * gu.x_coef) / wb,
                                   (k * pe.y_coef - d * gu.y_coef) / wb,
                                   (k * pe.constant - d * gu.constant) / wb};
      const raster::affine_form cv{k * qn.x_coef / wa, k * qn.y_coef / wa, k * qn.constant / wa};
      const point2d centre = cam.project(ends[i]);
      if (!(std::fabs(centre.x()) < raster::guard_band &&
            std::fabs(centre.y()) < raster::guard_band) ||
          !raster::make_ellipse(cu, cv, gu, centre.x(), centre.y(), part.caps[i]))
        return fail(part);
    }
    rect bounds = unite(part.caps[0].pixels, part.caps[1].pixels);
    if (part.has_quad) {
      const auto& v = part.vertices;
      bounds = unite(bounds, unite(raster::triangle_bounds(v[0], v[1], v[2]),
                                   raster::triangle_bounds(v[0], v[2], v[3])));
    }
    part.bounds = intersect(bounds, image);
    if (part.bounds.empty()) return fail(part);
    const auto to_float = [](const raster::affine_form& f, double scale) {
      return std::array<float, 3>{static_cast<float>(scale * f.x_coef),
                                  static_cast<float>(scale * f.y_coef),
                                  static_cast<float>(scale * f.constant)};
    };
    part.p = to_float(pe, wb);
    part.q = to_float(qn, 1.0);
    part.g = to_float(gu, 1.0);
    part.m = static_cast<float>((wb / wa) * (wb / wa) * c);
    part.d_over_b = static_cast<float>(d / wb);
    part.c = static_cast<float>(c);
    part.inv_c = static_cast<float>(1.0 / c);
    // The camera sees cap A from beyond its plane (k_a > 0), cap B likewise (k_b < 0), at
    // most one of them (k_a < k_b); from inside the tube (c <= 0) only that cap.
    const double k_seen = k_a > 0 ? k_a : k_b;
    part.k = static_cast<float>(k_seen);
    part.inv_k = static_cast<float>(1.0 / k_seen);
    part.seen = !(c > 0)             ? depth_part::seen_surfaces::cap
                : k_a > 0 || k_b < 0 ? depth_part::seen_surfaces::side_and_cap
                                     : depth_part::seen_surfaces::side;
    part.z_min = static_cast<float>(std::min(a.z(), b.z()) - big);
    part.z_max = static_cast<float>(std::max(a.z(), b.z()) + big);
    part.type = depth_part::kind::cylinder;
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

  // As cylinder(): writes into the default depth_part `part`.
  void square(const Eigen::Vector3d& hand, double radius, const pinhole_camera& cam,
              const rect& image, depth_part& part) const {
    if (!(hand.z() >= options_.near_plane + radius)) return;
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
    if (part.bounds.empty()) return fail(part);
    part.z_min = part.z_max = static_cast<float>(hand.z());
    part.type = depth_part::kind::square;
  }

  // A part that draws nothing.
  static void fail(depth_part& part) noexcept { part = depth_part{}; }

  cylinder_renderer_options options_{};
};

static_assert(depth_renderer<cylinder_renderer>);
static_assert(span_renderer<cylinder_renderer>);

}  // namespace articulate
