// Subjects, motions and whole-frame generation: ground truth lies on the silhouette,
// generation is bit-identical for a seed, motion speeds are in their stated ranges.
#include "test_support.hpp"

#include <articulate/core/random.hpp>
#include <articulate/sim/generator.hpp>
#include <articulate/sim/tof_sensor.hpp>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

using namespace articulate;
using namespace articulate::sim;

namespace {

scene_generator make_generator(char who, motion_kind kind, motion_pace pace, std::uint64_t seed) {
  random_engine e(seed);
  motion_options o;
  o.kind = kind;
  o.pace = pace;
  if (kind == motion_kind::walk_across) o.lateral = -0.6;
  if (kind == motion_kind::walk_toward) o.distance = 3.0;
  const subject_shape shape = subject(who);
  motion m(o, shape, e);
  return scene_generator(shape, m, make_room({}, e));
}

// What the camera sees at the centre of the pixel nearest to (u, v): one ray instead of
// a whole rendered frame (the frame's pixel would be cast exactly the same way).
scene_hit seen_at(const pinhole_camera& cam, const scene& s, const Eigen::Vector3d& uvz) {
  return cast(s, camera_ray(cam, std::round(uvz.x()), std::round(uvz.y())));
}

}  // namespace

TEST_CASE("subjects: five distinct shapes, D the most slender and E the broadest") {
  std::vector<subject_shape> all;
  for (const char c : {'A', 'B', 'C', 'D', 'E'}) {
    all.push_back(subject(c));
    CHECK_NOTHROW(all.back().validate());
  }
  for (std::size_t i = 0; i < all.size(); ++i) {
    CHECK(all[3].upper_arm_radius <= all[i].upper_arm_radius);
    CHECK(all[3].torso_half_width <= all[i].torso_half_width);
    CHECK(all[4].torso_half_width >= all[i].torso_half_width);
    CHECK(all[4].shoulder_width >= all[i].shoulder_width);
  }
  CHECK_THROWS_NAMING(subject('F'), "name");
}

TEST_CASE("ground truth joints project onto the body's silhouette") {
  const tof_options tof;
  const pinhole_camera cam = tof.camera();
  int checked = 0;
  for (const char who : {'A', 'B', 'C', 'D', 'E'})
    for (const motion_kind kind : all_motions) {
      const scene_generator g = make_generator(who, kind, motion_pace::fast, 5);
      for (const double t : {0.0, 0.37, 0.81, 1.3, 2.2}) {
        const scene f = g.scene_at(t);
        const auto uvz = project_joints(cam, g.joints_at(t));
        for (const joint j :
             {joint::hand_l, joint::hand_r, joint::elbow_l, joint::elbow_r, joint::shoulder_l,
              joint::shoulder_r, joint::lower_neck, joint::pelvis}) {
          INFO("subject ", who, " motion ", short_name(kind), " t ", t, " joint ", name_of(j));
          if (!cam.in_image(uvz[index_of(j)].head<2>())) continue;  // out of view (walking, waving)
          CHECK(is_body(seen_at(cam, f, uvz[index_of(j)]).part));
          ++checked;
        }
        // The top of the head is on the head's outline: a point a tenth of the way down
        // to the neck is inside it.
        const Eigen::Vector3d head =
            0.85 * uvz[index_of(joint::top_head)] + 0.15 * uvz[index_of(joint::lower_neck)];
        if (cam.in_image(head.head<2>())) CHECK(seen_at(cam, f, head).part == body_part::head);
        // z is the joint's camera depth and it is near the rendered surface (within a limb's
        // depth).
        const auto hand = uvz[index_of(joint::hand_r)];
        if (!cam.in_image(hand.head<2>())) continue;
        CHECK(std::abs(seen_at(cam, f, hand).t - hand.z()) < 0.25);
      }
    }
  CHECK(checked > 1000);  // 5 subjects x 6 motions x 5 instants x 8 joints, minus out of view
}

TEST_CASE("generation is bit-identical for a seed and differs for another seed") {
  tof_options o;
  o.width = 88;
  o.height = 72;
  o.subpixels = 1;
  auto frame = [&](std::uint64_t seed) {
    const scene_generator g = make_generator('B', motion_kind::two_arm, motion_pace::slow, seed);
    random_engine noise = make_stream(seed, 100);
    const auto scenes = g.exposure(0.4, o.subframes, 0.03);
    return render_tof(o, scenes, noise).depth;
  };
  const image<float> a = frame(17), b = frame(17), c = frame(18);
  CHECK((a == b).all());
  CHECK((a != c).count() > 1000);  // of 6336 pixels: the noise differs everywhere
  // Ground truth too.
  const auto ja = make_generator('B', motion_kind::two_arm, motion_pace::slow, 17).joints_at(0.4);
  const auto jb = make_generator('B', motion_kind::two_arm, motion_pace::slow, 17).joints_at(0.4);
  const auto jc = make_generator('B', motion_kind::two_arm, motion_pace::slow, 18).joints_at(0.4);
  CHECK(ja == jb);
  CHECK(ja != jc);
}

TEST_CASE("motion speeds are within the stated realistic ranges") {
  for (const motion_kind kind : {motion_kind::single_arm_profile, motion_kind::single_arm_pointing,
                                 motion_kind::two_arm, motion_kind::body_arm})
    for (const motion_pace pace : {motion_pace::slow, motion_pace::fast})
      for (const std::uint64_t seed : {1u, 2u}) {
        const scene_generator g = make_generator('A', kind, pace, seed);
        double peak = 0;
        const double dt = 1.0 / 120;
        joint_positions previous = g.joints_at(0);
        for (double t = dt; t < 6.0; t += dt) {
          const joint_positions now = g.joints_at(t);
          for (const joint j : {joint::hand_l, joint::hand_r})
            peak = std::max(peak, (now[index_of(j)] - previous[index_of(j)]).norm() / dt);
          // Joint positions are continuous: no jump over 5 cm within 1/120 s.
          for (std::size_t k = 0; k < joint_count; ++k) CHECK((now[k] - previous[k]).norm() < 0.05);
          previous = now;
        }
        INFO(short_name(kind), pace == motion_pace::slow ? " slow" : " fast", " peak hand speed ",
             peak);
        if (pace == motion_pace::slow) {
          CHECK(peak >= hand_speed_slow_min);
          CHECK(peak <= hand_speed_slow_max);
        } else {
          CHECK(peak >= hand_speed_fast_min);
          CHECK(peak <= hand_speed_fast_max);
        }
      }
}

TEST_CASE("walking: joints move continuously and hands stay below the fast limit") {
  for (const motion_kind kind : {motion_kind::walk_toward, motion_kind::walk_across})
    for (const motion_pace pace : {motion_pace::slow, motion_pace::fast}) {
      const scene_generator g = make_generator('C', kind, pace, 4);
      const double dt = 1.0 / 120;
      joint_positions previous = g.joints_at(0);
      double peak = 0;
      for (double t = dt; t < 4.0; t += dt) {  // through the stop at the end of the path
        const joint_positions now = g.joints_at(t);
        for (std::size_t k = 0; k < joint_count; ++k)
          peak = std::max(peak, (now[k] - previous[k]).norm() / dt);
        previous = now;
      }
      CHECK(peak < hand_speed_fast_max);
    }
}

TEST_CASE("walking moves the pelvis at the stated pace toward or across the camera") {
  for (const motion_pace pace : {motion_pace::slow, motion_pace::fast}) {
    const double speed = pace == motion_pace::slow ? 0.5 : 0.9;
    const scene_generator toward = make_generator('A', motion_kind::walk_toward, pace, 3);
    const Eigen::Vector3d a = toward.joints_at(0.0)[index_of(joint::pelvis)];
    const Eigen::Vector3d b = toward.joints_at(1.0)[index_of(joint::pelvis)];
    CHECK(a.z() - b.z() == doctest::Approx(speed).epsilon(0.01));
    CHECK(std::abs(a.x() - b.x()) < 1e-9);
    const scene_generator across = make_generator('A', motion_kind::walk_across, pace, 3);
    const Eigen::Vector3d c = across.joints_at(0.0)[index_of(joint::pelvis)];
    const Eigen::Vector3d d = across.joints_at(1.0)[index_of(joint::pelvis)];
    CHECK(d.x() - c.x() == doctest::Approx(speed).epsilon(0.01));
    CHECK(std::abs(c.z() - d.z()) < 1e-9);
  }
}

TEST_CASE("limb lengths of the posed skeleton are the subject's") {
  const subject_shape s = subject('E');
  const scene_generator g = make_generator('E', motion_kind::body_arm, motion_pace::fast, 9);
  for (const double t : {0.0, 0.5, 1.3}) {
    const joint_positions j = g.joints_at(t);
    CHECK((j[index_of(joint::shoulder_l)] - j[index_of(joint::shoulder_r)]).norm() ==
          doctest::Approx(s.shoulder_width));
    CHECK((j[index_of(joint::elbow_r)] - j[index_of(joint::shoulder_r)]).norm() ==
          doctest::Approx(s.upper_arm_length));
    CHECK((j[index_of(joint::hand_l)] - j[index_of(joint::elbow_l)]).norm() ==
          doctest::Approx(s.forearm_length + 0.5 * s.hand_length));
    CHECK((j[index_of(joint::lower_neck)] - j[index_of(joint::pelvis)]).norm() ==
          doctest::Approx(s.torso_length));
  }
}

TEST_CASE("bad input throws naming the parameter") {
  random_engine e(1);
  subject_shape s;
  s.torso_length = -0.5;
  CHECK_THROWS_NAMING(s.validate(), "torso_length");
  s = {};
  s.hand_length = std::nan("");
  CHECK_THROWS_NAMING(motion(motion_options{}, s, e), "hand_length");
  motion_options o;
  o.distance = std::nan("");
  CHECK_THROWS_NAMING(motion(o, subject('A'), e), "distance");
  o = {};
  o.kind = motion_kind::walk_toward;
  o.distance = 1.5;
  o.walk_length = 1.2;
  CHECK_THROWS_NAMING(motion(o, subject('A'), e), "walk_length");
  const scene_generator g = make_generator('A', motion_kind::two_arm, motion_pace::slow, 1);
  CHECK_THROWS_NAMING(g.exposure(0.0, 0, 0.01), "subframes");
  CHECK_THROWS_NAMING(g.exposure(0.0, 3, -1), "exposure_time");
  CHECK_THROWS_NAMING(g.scene_at(std::nan("")), "t");
  CHECK_THROWS_NAMING(g.joints_at(std::numeric_limits<double>::infinity()), "t");
}

TEST_CASE("image_extent_of: every point of a ball lies inside, lines outside miss it") {
  random_engine e(17);
  int culled = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const double cx = uniform(e, -1.5, 1.5);
    const double cy = uniform(e, -1.5, 1.5);
    const double cz = uniform(e, 0.3, 5.0);
    const double radius = uniform(e, 0.01, 0.6);
    const sphere b{Eigen::Vector3d(cx, cy, cz), radius};
    const image_extent x = image_extent_of(b);
    if (b.centre.z() - b.radius <= 0) {  // a ball reaching behind the camera: no bound
      CHECK_FALSE(std::isfinite(x.x_lo));
      CHECK_FALSE(std::isfinite(x.x_hi));
      CHECK_FALSE(std::isfinite(x.y_lo));
      CHECK_FALSE(std::isfinite(x.y_hi));
      continue;
    }
    // Points of the ball (its surface and inside) project inside the extent.
    for (int k = 0; k < 50; ++k) {
      const double nx = normal(e), ny = normal(e), nz = normal(e);
      const double scale =
          std::cbrt(uniform01(e)) * b.radius / std::sqrt(nx * nx + ny * ny + nz * nz);
      const Eigen::Vector3d p = b.centre + scale * Eigen::Vector3d(nx, ny, nz);
      CHECK_FALSE(x.excludes(p.x() / p.z(), p.y() / p.z()));
    }
    // Camera rays outside the extent miss the ball's line (the culling's premise).
    for (int k = 0; k < 50; ++k) {
      const double u = uniform(e, x.x_lo - 0.5, x.x_hi + 0.5);
      const double v = uniform(e, x.y_lo - 0.5, x.y_hi + 0.5);
      if (!x.excludes(u, v)) continue;
      ++culled;
      CHECK(line_misses(b, ray{Eigen::Vector3d::Zero(), Eigen::Vector3d(u, v, 1)}));
    }
  }
  CHECK(culled > 1000);
  // Not a ball (negative or NaN radius, centre not finite): the whole plane.
  for (const sphere& bad :
       {sphere{Eigen::Vector3d(0, 0, 2), -0.1}, sphere{Eigen::Vector3d(0, 0, 2), std::nan("")},
        sphere{Eigen::Vector3d(std::nan(""), 0, 2), 0.1}}) {
    const image_extent x = image_extent_of(bad);
    CHECK_FALSE(x.excludes(0.3, -0.2));
    CHECK_FALSE(x.excludes(-5, 5));
  }
}

namespace {
// Casts every half pixel of the camera's image through sim::cast and through a camera_view;
// counts the rays whose hits differ in any field, and the (ray, solid) pairs where the ray's
// line meets the solid's bounding ball but the ray's tile does not list the solid.
struct view_comparison {
  long compared = 0, on_body = 0, differ = 0, missing = 0;
};
view_comparison compare_view(const scene& s, const pinhole_camera& c) {
  view_comparison out;
  const camera_view view(s, c);
  const std::size_t cones = s.body.cones.size();
  for (double y = -0.5; y < static_cast<double>(c.height); y += 0.5)
    for (double x = -0.5; x < static_cast<double>(c.width); x += 0.5) {
      const ray r = camera_ray(c, x, y);
      const scene_hit a = cast(s, r), b = view.cast(r);
      ++out.compared;
      out.on_body += is_body(a.part);
      out.differ += !(a.t == b.t && a.part == b.part && a.what == b.what && a.normal == b.normal);
      if (x < 0 || y < 0) continue;
      const auto ids = view.solids_at(x, y);
      for (std::size_t id = 0; id < cones + s.body.ellipsoids.size(); ++id) {
        const sphere& ball =
            id < cones ? s.body.cones[id].bound : s.body.ellipsoids[id - cones].bound;
        if (!line_misses(ball, r))
          out.missing += std::find(ids.begin(), ids.end(), id) == ids.end();
      }
    }
  return out;
}
}  // namespace

TEST_CASE("camera_view casts exactly what cast does") {
  // Every half pixel of frames of three subjects in two motions (one walking near the
  // camera): the same hit as the unfiltered cast, bit for bit.
  const tof_options tof;
  const pinhole_camera cam = tof.camera();
  // A second camera of another size, whose tiles do not divide the image evenly.
  const pinhole_camera wide = pinhole_camera::from_horizontal_fov(203, 150, 1.1);
  for (const char who : {'A', 'C', 'E'})
    for (const motion_kind kind : {motion_kind::two_arm, motion_kind::walk_toward}) {
      CAPTURE(who);
      const scene_generator g = make_generator(who, kind, motion_pace::fast, 9);
      const view_comparison v = compare_view(g.scene_at(0.7), who == 'C' ? wide : cam);
      CHECK(v.differ == 0);
      CHECK(v.missing == 0);
      CHECK(v.on_body > v.compared / 20);
    }
  const scene_generator g =
      make_generator('B', motion_kind::single_arm_pointing, motion_pace::slow, 3);
  const scene s = g.scene_at(0.2);
  // Bounding balls that reach behind the camera (every tile lists them), and a principal
  // point far left of the image (extents beyond the image's left edge).
  scene straddling = s;
  for (auto& c : straddling.body.cones) c.bound = sphere{Eigen::Vector3d(0, 0, 0.05), 3.0};
  const view_comparison behind = compare_view(straddling, cam);
  CHECK(behind.differ == 0);
  CHECK(behind.missing == 0);
  const camera_view straddling_view(straddling, cam);
  for (const auto& [u, v] : {std::pair{0.0, 0.0}, std::pair{175.5, 143.5}})
    CHECK(straddling_view.solids_at(u, v).size() >= straddling.body.cones.size());
  pinhole_camera shifted = cam;
  shifted.cx = -300;
  const view_comparison off = compare_view(s, shifted);
  CHECK(off.differ == 0);
  CHECK(off.missing == 0);
  // A ray that is not a camera ray (it starts beside the camera, straight at a hand the
  // tile of its direction does not list) is cast unfiltered: it meets the hand.
  const camera_view view(s, cam);
  const std::size_t cones = s.body.cones.size();
  std::size_t hand = 0;
  while (hand < s.body.ellipsoids.size() && s.body.ellipsoids[hand].part != body_part::hand_r)
    ++hand;
  REQUIRE(hand < s.body.ellipsoids.size());
  const Eigen::Vector3d centre = s.body.ellipsoids[hand].solid.centre;
  const auto listed = view.solids_at(cam.cx, cam.cy);
  REQUIRE(std::find(listed.begin(), listed.end(), cones + hand) == listed.end());
  const ray side{Eigen::Vector3d(centre.x(), centre.y(), 0), Eigen::Vector3d(0, 0, 1)};
  REQUIRE(cast(s, side).part == body_part::hand_r);
  CHECK(view.cast(side).t == cast(s, side).t);
  CHECK(view.cast(side).part == body_part::hand_r);
  CHECK_THROWS_NAMING((void)view.solids_at(-1, 3), "u");
  CHECK_THROWS_NAMING((void)view.solids_at(3, static_cast<double>(cam.height)), "v");
  pinhole_camera huge = cam;
  huge.width = pinhole_camera::max_side + 1;
  CHECK_THROWS_NAMING(camera_view(s, huge), "width");
}
