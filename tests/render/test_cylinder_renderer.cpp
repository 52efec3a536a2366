#include <articulate/core/random.hpp>
#include <articulate/render/cylinder_renderer.hpp>
#include <articulate/render/depth_renderer.hpp>

#include "render/cylinder_ray_cast.hpp"
#include "test_support.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

using namespace articulate;

namespace {
constexpr double pi = 3.14159265358979323846;

// A body whose left forearm is the cylinder under test.
upper_body single_forearm(const Eigen::Vector3d& elbow, const Eigen::Vector3d& hand, double width) {
  upper_body body;
  body.pose.lower_neck = {0, 0, -10};
  body.pose.elbow_r = {0.3, 0, -10};
  body.pose.hand_r = {0.3, 0.3, -10};
  body.pose.elbow_l = elbow;
  body.pose.hand_l = hand;
  body.shape.forearm_width = width;
  return body;
}

// Renders only the left forearm and (optionally) the left hand square.
void render_forearm(const cylinder_renderer& renderer, const upper_body& body,
                    const pinhole_camera& cam, image<float>& depth, bool with_hand = true) {
  const auto parts = renderer.project(body, cam);
  depth.setConstant(no_model_depth);
  cylinder_renderer::draw(parts[static_cast<std::size_t>(body_part::forearm_l)], view(depth),
                          rect{0, 0, cam.width, cam.height});
  if (with_hand)
    cylinder_renderer::draw(parts[static_cast<std::size_t>(body_part::hand_l)], view(depth),
                            rect{0, 0, cam.width, cam.height});
}

}  // namespace

static_assert(depth_renderer<cylinder_renderer>);
static_assert(!depth_renderer<int>);
struct not_a_renderer {  // has the types but no draw()
  using body_type = upper_body;
  using parts_type = std::array<depth_part, 2>;
  parts_type project(const upper_body&, const pinhole_camera&) const { return {}; }
  static rect bounds(const depth_part&) { return {}; }
};
static_assert(!depth_renderer<not_a_renderer>);

TEST_CASE(
    "cylinder_renderer: a forearm pointing at the camera shows its end cap; the hand square "
    "covers it") {
  const pinhole_camera cam = pinhole_camera::from_horizontal_fov(176, 144, 47.5 * pi / 180);
  const cylinder_renderer renderer;
  image<float> depth(cam.height, cam.width);
  random_engine g(4);
  for (int k = 0; k < 20; ++k) {
    const double z = uniform(g, 1.0, 2.0), r = uniform(g, 0.035, 0.06);
    const double hx = uniform(g, -0.2, 0.2), hy = uniform(g, -0.2, 0.2);
    const Eigen::Vector3d hand(hx * z, hy * z, z);
    // Elbow straight behind the hand along the viewing ray: no straight outline, the hand's
    // cap alone, which the hand square holds.
    const Eigen::Vector3d elbow = hand * (1.0 + 0.28 / hand.norm());
    render_forearm(renderer, single_forearm(elbow, hand, 2 * r), cam, depth);
    index_t oracle = 0, covered = 0;
    const rect region = articulate::test::oracle_region(cam, elbow, hand, r);
    for (index_t y = region.y; y < region.bottom(); ++y)
      for (index_t x = region.x; x < region.right(); ++x)
        if (articulate::test::ray_cast(cam, x, y, elbow, hand, r)) {
          ++oracle;
          covered += has_depth(depth(y, x)) ? 1 : 0;
        }
    INFO("k=", k, " oracle=", oracle, " covered=", covered);
    CHECK(oracle > 10);
    CHECK(covered == oracle);
  }
}

namespace {
// A neutral body at a random depth in [z0, z1] with every parameter perturbed by sigma.
upper_body random_body(random_engine& g, double z0, double z1, double sigma) {
  upper_body body;
  body.pose = neutral_pose(body.shape, uniform(g, z0, z1));
  upper_body_parameters v = to_parameters(body.pose);
  for (Eigen::Index i = 0; i < v.size(); ++i) v[i] += normal(g, 0.0, sigma);
  body.pose = from_parameters(v);
  body.pose.shoulder_separation = std::fabs(body.pose.shoulder_separation);
  return body;
}
}  // namespace

TEST_CASE("cylinder_renderer: bounds hold every drawn pixel; clipped draws agree") {
  const pinhole_camera cam = pinhole_camera::from_horizontal_fov(176, 144, 47.5 * pi / 180);
  const cylinder_renderer renderer;
  random_engine g(8);
  for (int k = 0; k < 30; ++k) {
    const upper_body body = random_body(g, 1.0, 3.0, 0.15);
    const auto parts = renderer.project(body, cam);
    for (const depth_part& part : parts) {
      image<float> a = image<float>::Constant(cam.height, cam.width, no_model_depth);
      cylinder_renderer::draw(part, view(a), rect{0, 0, cam.width, cam.height});
      for (index_t y = 0; y < cam.height; ++y)
        for (index_t x = 0; x < cam.width; ++x)
          if (has_depth(a(y, x))) REQUIRE(part.bounds.contains(x, y));
      // Drawing in two halves gives the same pixels, bit for bit.
      image<float> b = image<float>::Constant(cam.height, cam.width, no_model_depth);
      cylinder_renderer::draw(part, view(b), rect{0, 0, 60, cam.height});
      cylinder_renderer::draw(part, view(b), rect{60, 0, cam.width - 60, cam.height});
      CHECK((a == b).all());
    }
  }
}

TEST_CASE(
    "cylinder_renderer: coverage runs are exactly the drawn pixels; reuse equals projection") {
  const pinhole_camera cam = pinhole_camera::from_horizontal_fov(176, 144, 47.5 * pi / 180);
  const cylinder_renderer renderer;
  random_engine g(81);
  for (int k = 0; k < 40; ++k) {
    const upper_body body = random_body(g, 0.5, 3.0, 0.2);
    const auto parts = renderer.project(body, cam);
    for (const depth_part& part : parts) {
      image<float> drawn = image<float>::Constant(cam.height, cam.width, no_model_depth);
      cylinder_renderer::draw(part, view(drawn), rect{0, 0, cam.width, cam.height});
      // Runs: in row order, disjoint, and together exactly the pixels draw() wrote;
      // shading them gives the same depths bit for bit.
      image<int> count = image<int>::Zero(cam.height, cam.width);
      image<float> shaded = image<float>::Constant(cam.height, cam.width, no_model_depth);
      cylinder_renderer::for_each_span(part, part.bounds, [&](index_t y, index_t x0, index_t x1) {
        REQUIRE(x0 < x1);
        for (index_t x = x0; x < x1; ++x) ++count(y, x);
        cylinder_renderer::shade(part, &shaded(y, 0), y, x0, x1);
      });
      CHECK((count == drawn.unaryExpr([](float z) { return has_depth(z) ? 1 : 0; })).all());
      CHECK((shaded == drawn).all());
      // A row_spans clip draws exactly the clipped pixels.
      row_spans clip;
      clip.reset(rect{0, 0, cam.width, cam.height});
      for (index_t y = 0; y < cam.height; y += 2) clip.add(y, y % 40, y % 40 + 50);
      image<float> clipped = image<float>::Constant(cam.height, cam.width, no_model_depth);
      cylinder_renderer::draw(part, view(clipped), clip);
      index_t wrong = 0;
      for (index_t y = 0; y < cam.height; ++y)
        for (index_t x = 0; x < cam.width; ++x) {
          const bool inside = y % 2 == 0 && x >= y % 40 && x < y % 40 + 50;
          wrong += clipped(y, x) == (inside ? drawn(y, x) : no_model_depth) ? 0 : 1;
        }
      CHECK(wrong == 0);
    }
    // Reusing unchanged parts of another body's projection gives the fresh projection.
    upper_body other = body;
    if (k % 2 == 0) other.pose.hand_l += Eigen::Vector3d(0.02, 0.01, 0.0);
    if (k % 3 == 0) other.pose.lower_neck.x() += 0.01;
    if (k % 5 == 0) other = random_body(g, 0.5, 3.0, 0.2);
    const auto fresh = renderer.project(other, cam);
    CHECK(renderer.project(other, cam, parts) == fresh);
    // project_changes writes exactly the parts that differ and flags them: out[i] is the
    // fresh part where flagged and left untouched (here a marker) elsewhere.
    cylinder_renderer::parts_type out;
    depth_part marker;
    marker.z_min = -1.0f;
    out.fill(marker);
    std::array<unsigned char, body_part_count> changed{};
    changed.fill(2);
    const std::size_t n = renderer.project_changes(other, cam, parts, out, changed.data());
    std::size_t differ = 0;
    for (std::size_t i = 0; i < body_part_count; ++i) {
      const bool d = !(fresh[i] == parts[i]);
      differ += d ? 1 : 0;
      REQUIRE(changed[i] == (d ? 1 : 0));
      REQUIRE((d ? out[i] == fresh[i] : out[i] == marker));
    }
    CHECK(n == differ);
    if (k % 5 == 0) CHECK(n > 0);
  }
}

TEST_CASE("cylinder_renderer: shade_in_blocks shades exactly the run, as shade() does") {
  // Random runs (any start and length, inside and across blocks) of random parts over a
  // random background, in rows padded to whole blocks: the run's pixels get shade()'s
  // values bit for bit, every other pixel of the padded row keeps its value.
  const pinhole_camera cam = pinhole_camera::from_horizontal_fov(61, 48, 47.5 * pi / 180);
  constexpr index_t block = cylinder_renderer::shade_block;
  const index_t padded = (cam.width + block - 1) / block * block;
  const cylinder_renderer renderer;
  random_engine g(8);
  int runs = 0;
  for (int k = 0; k < 60; ++k) {
    const auto parts = renderer.project(random_body(g, 0.5, 3.0, 0.2), cam);
    for (const depth_part& part : parts) {
      if (part.bounds.empty()) continue;
      for (int r = 0; r < 20; ++r, ++runs) {
        const index_t y = part.bounds.y + static_cast<index_t>(uniform_index(
                                              g, static_cast<std::uint64_t>(part.bounds.height)));
        const index_t x0 =
            static_cast<index_t>(uniform_index(g, static_cast<std::uint64_t>(cam.width)));
        const index_t x1 =
            x0 + 1 +
            static_cast<index_t>(uniform_index(g, static_cast<std::uint64_t>(cam.width - x0)));
        std::vector<float> row(static_cast<std::size_t>(padded));
        for (float& d : row)
          d = uniform01(g) < 0.2 ? no_model_depth : static_cast<float>(0.5 + 3.0 * uniform01(g));
        std::vector<float> expected = row, blocks = row;
        cylinder_renderer::shade(part, expected.data(), y, x0, x1);
        cylinder_renderer::shade_in_blocks(part, blocks.data(), y, x0, x1);
        REQUIRE(blocks == expected);
        // shade() itself: each pixel of the run is the lower of its old value and the
        // part's depth there, which lies in [z_min, z_max]; the others keep theirs.
        for (index_t x = 0; x < padded; ++x) {
          const float old = row[static_cast<std::size_t>(x)],
                      got = expected[static_cast<std::size_t>(x)];
          if (x < x0 || x >= x1) {
            REQUIRE(got == old);
            continue;
          }
          std::vector<float> alone(static_cast<std::size_t>(padded), no_model_depth);
          cylinder_renderer::shade(part, alone.data(), y, x, x + 1);
          const float z = alone[static_cast<std::size_t>(x)];
          REQUIRE(z >= part.z_min);
          REQUIRE(z <= part.z_max);
          REQUIRE(got == std::min(old, z));
        }
      }
    }
  }
  CHECK(runs > 2000);
  // A run starting before the row's first pixel shades from pixel 0 and writes nothing
  // before the row (a guard block in front of it stays untouched).
  const auto parts = renderer.project(random_body(g, 1.0, 2.5, 0.1), cam);
  for (const depth_part& part : parts) {
    if (part.bounds.empty()) continue;
    const index_t y = part.bounds.y;
    std::vector<float> guarded(static_cast<std::size_t>(block + padded), 7.0f);
    std::vector<float> expected = guarded;
    cylinder_renderer::shade(part, expected.data() + block, y, 0, 20);
    cylinder_renderer::shade_in_blocks(part, guarded.data() + block, y, -13, 20);
    CHECK(guarded == expected);
  }
}

TEST_CASE("cylinder_renderer: behind the camera and clipping at the near plane") {
  const pinhole_camera cam = pinhole_camera::from_horizontal_fov(176, 144, 47.5 * pi / 180);
  const cylinder_renderer renderer;
  image<float> depth(cam.height, cam.width);
  upper_body body;
  body.pose = neutral_pose(body.shape, -2.0);
  render_depth(renderer, body, cam, view(depth));
  CHECK((depth == no_model_depth).all());
  for (const depth_part& p : renderer.project(body, cam)) CHECK(p.bounds.empty());
  // A forearm crossing the camera plane draws only what is in front of the near plane.
  const upper_body crossing = single_forearm({0.05, 0.0, -0.5}, {0.05, 0.0, 1.0}, 0.08);
  render_forearm(renderer, crossing, cam, depth);
  index_t drawn = 0;
  for (index_t y = 0; y < cam.height; ++y)
    for (index_t x = 0; x < cam.width; ++x)
      if (has_depth(depth(y, x))) {
        ++drawn;
        CHECK(depth(y, x) >= renderer.options().near_plane);
      }
  CHECK(drawn > 0);
}

TEST_CASE("cylinder_renderer: the torso is as wide as its elliptic section looks from the camera") {
  // A torso at 2 m on the optical axis, its shoulder line turned out of the image plane
  // by phi: its middle row spans 2 f r / z pixels for the seen half width r (exact for
  // the orthographic silhouette; perspective adds under a pixel here), from 0.16 m
  // facing the camera down to 0.10 m in profile. A round torso never changes.
  const pinhole_camera cam = pinhole_camera::from_horizontal_fov(176, 144, 47.5 * pi / 180);
  const cylinder_renderer renderer;
  image<float> depth(cam.height, cam.width);
  upper_body body;
  body.pose = neutral_pose(body.shape, 2.0);
  body.pose.lower_neck = Eigen::Vector3d(0, -0.275, 2.0);  // the torso's middle on the axis
  const auto torso_row_width = [&](const upper_body& b) {
    const auto parts = renderer.project(b, cam);
    depth.setConstant(no_model_depth);
    cylinder_renderer::draw(parts[static_cast<std::size_t>(body_part::torso)], view(depth),
                            rect{0, 0, cam.width, cam.height});
    const auto row = static_cast<index_t>(std::lround(cam.cy));
    index_t n = 0;
    for (index_t x = 0; x < cam.width; ++x) n += has_depth(depth(row, x)) ? 1 : 0;
    return static_cast<double>(n);
  };
  upper_body round = body;
  round.shape.torso_depth = round.shape.torso_width;
  const double facing = torso_row_width(body);
  CHECK(std::fabs(facing - 2 * cam.fx * 0.16 / 2.0) <= 1.5);
  for (const double phi : {pi / 6, pi / 4, pi / 3, pi / 2}) {
    body.pose.shoulder_phi = round.pose.shoulder_phi = phi;
    const double r = torso_section_seen(body.pose, body.shape).half_width;
    INFO("phi=", phi, " r=", r);
    CHECK(std::fabs(torso_row_width(body) - 2 * cam.fx * r / 2.0) <= 1.5);
    CHECK(torso_row_width(round) == facing);
  }
  CHECK(torso_row_width(body) <= 2 * cam.fx * 0.10 / 2.0 + 1.5);  // in profile: the chest's depth
}

TEST_CASE("cylinder_renderer: an upper arm reaches shoulder_cap radii beyond the shoulder") {
  // The left upper arm hanging and raised sideways, at 2 m: the point t radii from the
  // shoulder joint, away from the elbow along the arm's axis, is in the arm's coverage
  // when t < shoulder_cap and outside it when t > shoulder_cap (t 0.4 and 1.6 keep the
  // flat end's ellipse, under 1.5 px here, clear of the test pixels). The elbow end and
  // the other parts do not move.
  const pinhole_camera cam = pinhole_camera::from_horizontal_fov(320, 240, 57.0 * pi / 180);
  image<float> depth(cam.height, cam.width);
  for (const bool raised : {false, true}) {
    upper_body body;
    body.pose = neutral_pose(body.shape, 2.0);
    const Eigen::Vector3d shoulder = body.pose.shoulder_l();
    if (raised) body.pose.elbow_l = shoulder + Eigen::Vector3d(body.shape.upper_arm_length, 0, 0);
    const Eigen::Vector3d away = (shoulder - body.pose.elbow_l).normalized();
    const double r = 0.5 * body.shape.upper_arm_width;
    const auto covered = [&](double cap, double t) {
      cylinder_renderer_options o;
      o.shoulder_cap = cap;
      const auto parts = cylinder_renderer(o).project(body, cam);
      depth.setConstant(no_model_depth);
      cylinder_renderer::draw(parts[static_cast<std::size_t>(body_part::upper_arm_l)], view(depth),
                              rect{0, 0, cam.width, cam.height});
      const point2d q = cam.project(shoulder + t * r * away);
      const auto x = static_cast<index_t>(std::floor(q.x())),
                 y = static_cast<index_t>(std::floor(q.y()));
      REQUIRE(rect{0, 0, cam.width, cam.height}.contains(x, y));
      return has_depth(depth(y, x));
    };
    INFO("raised=", raised);
    CHECK(covered(0.0, -0.5));  // inside the arm, below the joint
    CHECK_FALSE(covered(0.0, 0.4));
    CHECK(covered(1.0, 0.4));
    CHECK_FALSE(covered(1.0, 1.6));
    CHECK(covered(2.0, 1.6));
    CHECK(covered(cylinder_renderer_options{}.shoulder_cap, 0.4));  // the default is 1
    CHECK_FALSE(covered(cylinder_renderer_options{}.shoulder_cap, 1.6));
    // Only the upper arms' shoulder ends change.
    cylinder_renderer_options plain;
    plain.shoulder_cap = 0;
    const auto a = cylinder_renderer(plain).project(body, cam),
               b = cylinder_renderer{}.project(body, cam);
    for (std::size_t i = 0; i < body_part_count; ++i) {
      const bool arm = i == static_cast<std::size_t>(body_part::upper_arm_l) ||
                       i == static_cast<std::size_t>(body_part::upper_arm_r);
      CHECK((a[i].source == b[i].source) != arm);
      for (std::size_t k = 3; k < 8; ++k)
        CHECK(a[i].source[k] == b[i].source[k]);  // elbow end, radii
    }
  }
}

TEST_CASE("cylinder_renderer: bad input throws naming the parameter") {
  const pinhole_camera cam = pinhole_camera::from_horizontal_fov(176, 144, 47.5 * pi / 180);
  const cylinder_renderer renderer;
  upper_body body;
  body.pose.elbow_r.y() = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_NAMING(renderer.project(body, cam), "elbow_r");
  body = upper_body{};
  body.shape.head_width = 0;
  CHECK_THROWS_NAMING(renderer.project(body, cam), "head_width");
  body = upper_body{};
  body.shape.upper_arm_width = -0.1;
  CHECK_THROWS_NAMING(renderer.project(body, cam), "upper_arm_width");
  pinhole_camera bad = cam;
  bad.fx = 0;
  CHECK_THROWS_NAMING(renderer.project(upper_body{}, bad), "fx");
  {  // project_changes validates like project() and then writes nothing
    const auto previous = renderer.project(upper_body{}, cam);
    auto out = previous;
    std::array<unsigned char, body_part_count> changed{};
    body = upper_body{};
    body.pose.hand_l.x() = std::numeric_limits<double>::infinity();
    CHECK_THROWS_NAMING((void)renderer.project_changes(body, cam, previous, out, changed.data()),
                        "hand_l");
    CHECK_THROWS_NAMING(
        (void)renderer.project_changes(upper_body{}, bad, previous, out, changed.data()), "fx");
    CHECK(out == previous);
  }
  image<float> wrong(100, 100);
  CHECK_THROWS_NAMING(render_depth(renderer, upper_body{}, cam, view(wrong)), "depth");
  CHECK_THROWS_NAMING(cylinder_renderer(cylinder_renderer_options{0.0}), "near_plane");
  for (const double cap : {-0.1, 4.5, std::nan("")}) {
    cylinder_renderer_options o;
    o.shoulder_cap = cap;
    CHECK_THROWS_NAMING(cylinder_renderer(o), "shoulder_cap");
  }
}
