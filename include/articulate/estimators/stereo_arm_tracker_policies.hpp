#pragma once
// The policies of the chapter-6 stereo arm tracker (estimators/stereo_arm_tracker.hpp):
// their concepts, the defaults, and stereo_arm_tracker_policies, the one bundle
// stereo_arm_tracker<Policies> takes.
//
// A bundle names three policies, each defaulted to the thesis's choice:
//   Objective  stereo_objective_policy      unique_point_objective (sec. 6.3.2)
//   Postures   stereo_posture_policy        generated_postures (sec. 6.3.3, Fig. 6.6)
//   Heads      stereo_head_source           depth_head_source (sec. 7.3.3.1 on stereo depth);
//                                           stereo_colour_head_source (the colour head finder of
//                                           detect/colour_head_finder.hpp) for frames
//                                           with a left colour image
// Swapping one takes one line:
//   using my_policies = stereo_arm_tracker_policies<>::with_heads<my_colour_heads>;
//   stereo_arm_tracker<my_policies> tracker(camera, options);
// The execution policy is not part of the bundle: it is an argument of track(), which
// runs the particles' objective through it.
//
// Construction rule (the same for all three): policy P is built as P(options) when it
// has a constructor from const stereo_arm_tracker_options&, else P{} when it is an empty
// class; anything else is a compile error, so a policy with state never silently ignores
// the options. A policy built at run time is passed to the tracker's constructor.

#include <articulate/body/stereo_arm_model.hpp>
#include <articulate/core/camera.hpp>
#include <articulate/core/image.hpp>
#include <articulate/detect/colour_head_finder.hpp>
#include <articulate/detect/depth_features.hpp>
#include <articulate/detect/head_detector.hpp>
#include <articulate/detect/non_torso_points.hpp>
#include <articulate/estimators/stereo_arm_tracker_options.hpp>
#include <articulate/imgproc/colour.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <optional>
#include <type_traits>
#include <utility>
#include <vector>

namespace articulate {

/// One stereo frame as the tracker's policies see it.
struct stereo_frame {
  image_view<const float> depth_m;  ///< metres, 0 or NaN = no match (a hole)
  image_view<const rgb8> left;      ///< the left (reference) colour image; empty when absent
};

/// What the objective scores a state against: the frame's non-torso points, the head
/// anchor, the camera and the model's geometry.
struct stereo_objective_frame {
  const non_torso_points* points = nullptr;
  head_anchor head;
  pinhole_camera camera;
  stereo_arm_geometry geometry;
};

/// The objective policy: f(state, frame) returns phi, the saliency of the model in state
/// `state` (larger is better, finite, >= 0 for the default); the APF uses it as log Psi,
/// so the weights are exp(beta phi) and the annealing schedule sets beta. Called
/// concurrently from the execution policy's threads: must be const and thread-safe.
template <class F>
concept stereo_objective_policy =
    requires(const F& f, const stereo_arm_state& s, const stereo_objective_frame& frame) {
      { f(s, frame) } -> std::convertible_to<double>;
    };

/// The posture policy: p(options) returns the predefined postures (at least one), built
/// once when the tracker is made.
template <class P>
concept stereo_posture_policy = requires(const P& p, const stereo_arm_tracker_options& o) {
  { p(o) } -> std::convertible_to<std::vector<stereo_arm_state>>;
};

/// The head source: h(frame, camera, previous) returns the head in the left image (its
/// centre and image radius), or nothing; `previous` is the last frame's head when there
/// was one. Called once per frame on the calling thread.
template <class H>
concept stereo_head_source =
    requires(const H& h, const stereo_frame& frame, const pinhole_camera& camera,
             const std::optional<head_observation>& previous) {
      { h(frame, camera, previous) } -> std::convertible_to<std::optional<head_observation>>;
    };

/// The default objective (sec. 6.3.2): the fixtures along the four limbs projected into
/// the image, and the number of distinct non-torso points within the search radius in the
/// image and the depth tolerance of them (non_torso_points::count_unique), less the small
/// tie-breaking terms of stereo_objective_options (bend_weight, rest_weight; 0 turns them
/// off, leaving the thesis's count; the default bend_weight adds the bend term). A fixture
/// behind the camera reaches nothing.
struct unique_point_objective {
  stereo_objective_options options{};
  unique_point_objective() = default;
  explicit unique_point_objective(const stereo_objective_options& o) : options(o) {}
  explicit unique_point_objective(const stereo_arm_tracker_options& o) : options(o.objective) {}

  [[nodiscard]] double operator()(const stereo_arm_state& s,
                                  const stereo_objective_frame& f) const {
    if (f.points == nullptr || f.points->empty()) return 0.0;
    const joint_positions j = stereo_arm_joints(s, f.head.centre, f.geometry, f.head.torso_yaw);
    constexpr std::size_t most = 4 * 32;
    std::array<point3d, most> fixtures;
    std::array<image_point, most> projected;
    const std::size_t n = 4 * options.fixtures_per_limb;
    stereo_arm_fixtures(j, options.fixtures_per_limb, std::span<point3d>(fixtures.data(), n));
    for (std::size_t i = 0; i < n; ++i) {
      const point3d& p = fixtures[i];
      const double z = p.z();
      if (!(z > 1e-3)) {
        projected[i] = image_point{std::numeric_limits<float>::quiet_NaN(), 0, 0};
        continue;
      }
      const point2d uv = f.camera.project(p);
      projected[i] = image_point{static_cast<float>(uv.x()), static_cast<float>(uv.y()),
                                 static_cast<float>(z - options.surface_offset)};
    }
    const auto count = static_cast<double>(
        f.points->count_unique(std::span<const image_point>(projected.data(), n),
                               options.radius_px(f.camera.width), options.depth_tolerance));
    return count - tie_break(s);
  }

  /// bend_weight * (the elbows' bends) + rest_weight * (the upper arms' elevations).
  [[nodiscard]] double tie_break(const stereo_arm_state& s) const {
    double t = 0;
    for (const Eigen::Index e : {left_upper_elevation, right_upper_elevation}) {
      const double side = e == left_upper_elevation ? 1.0 : -1.0;
      const Eigen::Vector3d upper = stereo_limb_direction(s[e], s[e + 1], side);
      const Eigen::Vector3d fore = stereo_limb_direction(s[e + 2], s[e + 3], side);
      t += options.bend_weight * std::acos(std::clamp(upper.dot(fore), -1.0, 1.0)) +
           options.rest_weight * s[e];
    }
    return t;
  }
};

/// The default postures: stereo_arm_postures(options.postures, options.bounds).
struct generated_postures {
  [[nodiscard]] std::vector<stereo_arm_state> operator()(
      const stereo_arm_tracker_options& o) const {
    return stereo_arm_postures(o.postures, o.bounds);
  }
};

/// The default head source: the depth head detector (detect_heads, sec. 7.3.3.1) on the
/// frame's depth, foreground nearer than options.max_depth. Of the candidates with little
/// at their depth above them (clear_above), the topmost is the head (the subject is
/// upright, sec. 6.1), except that with a previous head the best-scoring candidate within
/// keep_radius head radii of it wins (the head moves little between frames). The image radius is
/// half the detector's head width at the candidate's depth.
struct depth_head_source {
  stereo_depth_head_options options{};
  depth_head_source() = default;
  explicit depth_head_source(const stereo_depth_head_options& o) : options(o) {}
  explicit depth_head_source(const stereo_arm_tracker_options& o) : options(o.heads) {}

  [[nodiscard]] std::optional<head_observation> operator()(
      const stereo_frame& frame, const pinhole_camera& camera,
      const std::optional<head_observation>& previous) const {
    depth_features_options fo;
    fo.max_depth = options.max_depth;
    const depth_features features = compute_depth_features(frame.depth_m, camera, fo);
    const std::vector<head_candidate> all = detect_heads(features, options.detector);
    std::vector<const head_candidate*> found;
    for (const head_candidate& c : all)
      if (clear_above(frame.depth_m, camera, c)) found.push_back(&c);
    if (found.empty()) return std::nullopt;
    // The topmost: the shoulders also fit the outline and have little above them.
    const head_candidate* pick = *std::min_element(
        found.begin(), found.end(),
        [](const head_candidate* p, const head_candidate* q) { return p->top.y() < q->top.y(); });
    if (previous && options.keep_radius > 0)
      for (const head_candidate* c : found)
        if ((c->centre - previous->centre).norm() <= options.keep_radius * previous->radius_px) {
          pick = c;
          break;
        }
    head_observation h;
    h.centre = pick->centre;
    h.radius_px = radius_px(camera, *pick);
    return h;
  }

  /// The candidate's head radius in the image, pixels.
  [[nodiscard]] double radius_px(const pinhole_camera& camera, const head_candidate& c) const {
    return 0.5 * camera.fx * options.detector.head_width / c.depth;
  }

  /// True when the strip above the candidate's crown (three head radii high and wide) holds less
  /// than clear_fraction of points within 0.3 m of the candidate's depth: the head is the top of an
  /// upright subject (sec. 6.1), which rejects outlines fitted to the chest or a hand below the
  /// head.
  template <image_like Depth>
  [[nodiscard]] bool clear_above(const Depth& depth_m, const pinhole_camera& camera,
                                 const head_candidate& c) const {
    const auto d = as_const_view(depth_m);
    const double r = radius_px(camera, c);
    const auto x0 = static_cast<index_t>(std::floor(c.top.x() - r));
    const auto x1 = static_cast<index_t>(std::ceil(c.top.x() + r));
    const auto y0 = static_cast<index_t>(std::floor(c.top.y() - 3.0 * r));
    const auto y1 = static_cast<index_t>(std::floor(c.top.y() - 0.15 * r));
    std::size_t near = 0, total = 0;
    for (index_t y = y0; y <= y1; ++y)
      for (index_t x = x0; x <= x1; ++x) {
        ++total;
        if (!d.contains(x, y)) continue;
        const float z = d(x, y);
        near +=
            std::isfinite(z) && z > 0 && std::abs(static_cast<double>(z) - c.depth) < 0.3 ? 1 : 0;
      }
    return total == 0 ||
           static_cast<double>(near) < options.clear_fraction * static_cast<double>(total);
  }
};

/// The colour head finder (detect/colour_head_finder.hpp, sec. 6.3.1: the head "found in
/// one of the stereo cameras") on the left image: the best-scoring head box whose centre
/// has depth (a head the stereo cannot see is no anchor) no farther than heads.max_depth
/// (the depth detector's foreground) and little at that depth above it
/// (depth_head_source::clear_above), preferring, with a previous head, the best within keep_radius
/// head radii of it. The head's centre is the box's centre, its image radius half the box's width.
/// A frame without a left image, or (depth_when_none) whose image gives no such box, falls back
/// to the depth head detector.
struct stereo_colour_head_source {
  detect::colour_head_finder finder{};
  depth_head_source fallback{};
  /// When the left image gives no head box that passes the tests above (the finder saw no
  /// face: a turned or small head, a hand before it), the depth head detector's head.
  /// Default true: the depth detector is the tracker's main head source (sec. 6.3.1), so a
  /// frame the colour finder misses is not lost; false: no head on that frame.
  bool depth_when_none = true;
  stereo_colour_head_source() = default;
  explicit stereo_colour_head_source(const stereo_arm_tracker_options& o) : fallback(o) {}

  [[nodiscard]] std::optional<head_observation> operator()(
      const stereo_frame& frame, const pinhole_camera& camera,
      const std::optional<head_observation>& previous) const {
    if (frame.left.empty()) return fallback(frame, camera, previous);
    const std::vector<detect::head_hypothesis> found = finder(frame.left);
    std::optional<head_observation> best, near;
    for (const detect::head_hypothesis& hh : found) {
      head_observation h;
      h.centre = point2d(static_cast<double>(hh.box.x) + 0.5 * static_cast<double>(hh.box.width),
                         static_cast<double>(hh.box.y) + 0.5 * static_cast<double>(hh.box.height));
      h.radius_px = 0.5 * static_cast<double>(hh.box.width);
      const auto x = static_cast<index_t>(std::lround(h.centre.x()));
      const auto y = static_cast<index_t>(std::lround(h.centre.y()));
      // A head has depth, within the depth detector's foreground (not a face-like patch
      // on the wall behind the user).
      if (!frame.depth_m.contains(x, y) || !(frame.depth_m(x, y) > 0) ||
          !(static_cast<double>(frame.depth_m(x, y)) <= fallback.options.max_depth))
        continue;
      // The same test as the depth detector's: nothing of the subject above the crown.
      head_candidate c;
      c.centre = h.centre;
      c.top = point2d(h.centre.x(), static_cast<double>(hh.box.y));
      c.depth = static_cast<double>(frame.depth_m(x, y));
      if (!fallback.clear_above(frame.depth_m, camera, c)) continue;
      if (!best) best = h;
      if (previous && !near && fallback.options.keep_radius > 0 &&
          (h.centre - previous->centre).norm() <=
              fallback.options.keep_radius * previous->radius_px)
        near = h;
    }
    if (near) return near;
    if (best || !depth_when_none) return best;
    return fallback(frame, camera, previous);
  }
};

static_assert(stereo_objective_policy<unique_point_objective>);
static_assert(stereo_posture_policy<generated_postures>);
static_assert(stereo_head_source<depth_head_source>);
static_assert(stereo_head_source<stereo_colour_head_source>);

/// How the tracker builds policy P from its options (see the header comment).
template <class P>
concept stereo_policy_buildable = std::constructible_from<P, const stereo_arm_tracker_options&> ||
                                  (std::is_empty_v<P> && std::default_initializable<P>);

template <class P>
  requires stereo_policy_buildable<P>
[[nodiscard]] P build_stereo_policy(const stereo_arm_tracker_options& o) {
  if constexpr (std::constructible_from<P, const stereo_arm_tracker_options&>) {
    return P(o);
  } else {
    (void)o;
    return P{};
  }
}

/// The stereo arm tracker's policy bundle: three policy types and one object of each.
///  - with_objective<O>, with_postures<P>, with_heads<H>: the bundle with one swapped;
///  - stereo_arm_tracker_policies(options): each built by the rule above;
///  - stereo_arm_tracker_policies(objective, postures, heads): all three given.
template <stereo_objective_policy Objective = unique_point_objective,
          stereo_posture_policy Postures = generated_postures,
          stereo_head_source Heads = depth_head_source>
struct stereo_arm_tracker_policies {
  using objective_policy = Objective;
  using posture_policy = Postures;
  using head_policy = Heads;
  template <stereo_objective_policy O>
  using with_objective = stereo_arm_tracker_policies<O, Postures, Heads>;
  template <stereo_posture_policy P>
  using with_postures = stereo_arm_tracker_policies<Objective, P, Heads>;
  template <stereo_head_source H>
  using with_heads = stereo_arm_tracker_policies<Objective, Postures, H>;

  Objective objective;
  Postures postures;
  Heads heads;

  stereo_arm_tracker_policies(Objective o, Postures p, Heads h)
      : objective(std::move(o)), postures(std::move(p)), heads(std::move(h)) {}
  explicit stereo_arm_tracker_policies(const stereo_arm_tracker_options& o)
    requires stereo_policy_buildable<Objective> && stereo_policy_buildable<Postures> &&
             stereo_policy_buildable<Heads>
      : stereo_arm_tracker_policies(build_stereo_policy<Objective>(o),
                                    build_stereo_policy<Postures>(o),
                                    build_stereo_policy<Heads>(o)) {}
};

/// What stereo_arm_tracker requires of its Policies.
template <class B>
concept stereo_arm_tracker_policy_bundle =
    stereo_objective_policy<typename B::objective_policy> &&
    stereo_posture_policy<typename B::posture_policy> &&
    stereo_head_source<typename B::head_policy> && requires(const B& b) {
      { b.objective } -> std::convertible_to<const typename B::objective_policy&>;
      { b.postures } -> std::convertible_to<const typename B::posture_policy&>;
      { b.heads } -> std::convertible_to<const typename B::head_policy&>;
    };

static_assert(stereo_arm_tracker_policy_bundle<stereo_arm_tracker_policies<>>);

}  // namespace articulate
