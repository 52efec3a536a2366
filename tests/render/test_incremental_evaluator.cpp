#include <articulate/core/random.hpp>
#include <articulate/render/cylinder_renderer.hpp>
#include <articulate/render/incremental_evaluator.hpp>
#include <articulate/render/range_likelihood.hpp>

#include "test_support.hpp"

#include <cmath>
#include <limits>

using namespace articulate;

namespace {
constexpr double pi = 3.14159265358979323846;

pinhole_camera sr3000() { return pinhole_camera::from_horizontal_fov(176, 144, 47.5 * pi / 180); }

// The observation: a slightly different pose rendered, plus noise and holes.
image<float> observe(const upper_body& truth, const pinhole_camera& cam, random_engine& g) {
  image<float> depth(cam.height, cam.width);
  render_depth(cylinder_renderer{}, truth, cam, view(depth));
  for (index_t i = 0; i < depth.size(); ++i) {
    if (!has_depth(depth(i))) depth(i) = static_cast<float>(4.0 + normal(g, 0.0, 0.01));  // wall
    depth(i) += static_cast<float>(normal(g, 0.0, 0.01));
    if (uniform01(g) < 0.03) depth(i) = 0.0f;
  }
  return depth;
}

// A random move of one or more parameter groups, sometimes a width (chapter 8), sometimes
// a large jump, sometimes nothing.
upper_body move(const upper_body& b, random_engine& g) {
  upper_body c = b;
  upper_body_parameters v = to_parameters(b.pose);
  const auto kind = uniform_index(g, 10);
  const double sigma = kind == 0 ? 0.3 : 0.03;
  const auto perturb = [&](body_group grp) {
    const parameter_range r = range_of(grp);
    // One joint (3 numbers) or the whole group.
    const bool whole = uniform01(g) < 0.3;
    const std::size_t first = whole ? r.offset : r.offset + 3 * uniform_index(g, r.count / 3);
    const std::size_t n = whole ? r.count : 3;
    for (std::size_t i = first; i < first + n; ++i)
      v[static_cast<Eigen::Index>(i)] += normal(g, 0.0, sigma);
  };
  if (kind == 1) {
    c.shape.forearm_width = std::fabs(c.shape.forearm_width + normal(g, 0.0, 0.01)) + 0.02;
  } else if (kind == 2) {
    // no change
  } else if (kind == 3) {  // multi-limb
    perturb(body_group::left_arm);
    perturb(body_group::right_arm);
  } else {
    perturb(static_cast<body_group>(uniform_index(g, 3)));
  }
  v[9] = std::fabs(v[9]);
  c.pose = from_parameters(v);
  return c;
}

// The cylinder renderer seen only through the plain depth_renderer interface (no
// coverage runs, no part reuse): exercises the evaluator's bounding-rectangle path.
struct rect_only_renderer {
  using body_type = upper_body;
  using parts_type = cylinder_renderer::parts_type;
  cylinder_renderer inner;
  [[nodiscard]] parts_type project(const upper_body& b, const pinhole_camera& c) const {
    return inner.project(b, c);
  }
  static rect bounds(const depth_part& p) { return cylinder_renderer::bounds(p); }
  static void draw(const depth_part& p, image_view<float> depth, const rect& clip) {
    cylinder_renderer::draw(p, depth, clip);
  }
};
static_assert(depth_renderer<rect_only_renderer> && !span_renderer<rect_only_renderer>);
static_assert(span_renderer<cylinder_renderer>);
}  // namespace

TEST_CASE_TEMPLATE(
    "incremental_evaluator: incremental score equals the full score over 10,000 moves", Renderer,
    cylinder_renderer, rect_only_renderer) {
  // Half the SR3000 resolution (88x72) keeps 10,000 full reference evaluations fast in
  // Debug; the body still spans ~30x45 pixels.
  const pinhole_camera cam = sr3000().scaled(0.5);
  random_engine g(2024);
  upper_body truth;
  truth.pose = neutral_pose(truth.shape, 2.0);
  range_likelihood l;
  const image<float> observed = observe(truth, cam, g);
  l.set_frame(view(observed), cam);
  incremental_evaluator<Renderer> ev(cam, l);
  upper_body state = truth;
  state.pose.hand_l += Eigen::Vector3d(0.05, -0.1, 0.05);
  ev.reset(state);
  CHECK(ev.energy() == ev.evaluate(state).energy);
  int accepted = 0, changed_nothing = 0;
  for (int i = 0; i < 10000; ++i) {
    const upper_body proposal = move(state, g);
    const auto inc = ev.propose_result(proposal);
    const auto full = ev.evaluate(proposal);
    REQUIRE(inc.terms == full.terms);  // exact: integer terms
    REQUIRE(inc.energy == full.energy);
    if (i % 100 == 0) {  // evaluate() against the independent path: render_depth + whole-frame sum
      image<float> fresh(cam.height, cam.width);
      render_depth(cylinder_renderer{}, proposal, cam, view(fresh));
      REQUIRE(full.terms ==
              l.empty_terms() + l.score_delta(view(fresh), rect{0, 0, cam.width, cam.height}));
      index_t drawn = 0;  // a full evaluation's pixels hold every drawn pixel
      for (index_t k = 0; k < fresh.size(); ++k) drawn += fresh(k) != no_model_depth ? 1 : 0;
      REQUIRE(drawn <= full.pixels);
      REQUIRE(full.pixels <= full.region.area());
    }
    if (inc.changed_parts == 0) ++changed_nothing;
    // pixels: the dirty region's area, inside its bounds (all of them on the rectangle
    // path), 0 when nothing changed; every pixel whose depth changes is counted in it.
    REQUIRE(inc.pixels <= inc.region.area());
    if (!span_renderer<Renderer>) REQUIRE(inc.pixels == inc.region.area());
    if (inc.changed_parts == 0) REQUIRE(inc.pixels == 0);
    const image<float> before = to_image(ev.rendered());
    if (uniform01(g) < 0.5) {
      ev.accept();
      const image<float> after = to_image(ev.rendered());
      index_t differ = 0;
      for (index_t k = 0; k < after.size(); ++k) differ += before(k) != after(k) ? 1 : 0;
      REQUIRE(differ <= inc.pixels);
      state = proposal;
      ++accepted;
    } else {
      ev.reject();
    }
    if (i % 10 == 0) REQUIRE(ev.energy() == ev.evaluate(state).energy);
    if (i % 1000 == 0) {  // the committed buffer is bit-identical to a fresh render
      image<float> fresh(cam.height, cam.width);
      render_depth(cylinder_renderer{}, state, cam, view(fresh));
      REQUIRE((fresh == to_image(ev.rendered())).all());
    }
  }
  CHECK(accepted > 4000);
  CHECK(changed_nothing > 500);
  // The true pose scores better than a perturbed one.
  CHECK(ev.evaluate(truth).energy < ev.evaluate(move(move(truth, g), g)).energy + 1e-9);
}

TEST_CASE(
    "incremental_evaluator: exact at the right image edge of a width that is not whole column "
    "blocks") {
  // 93 columns: the last column block is partial, and the renderer's whole-vector shading
  // touches the padding after it. The body stands at the right edge, half out of frame.
  const pinhole_camera cam = pinhole_camera::from_horizontal_fov(93, 70, 47.5 * pi / 180);
  random_engine g(93);
  upper_body truth;
  truth.pose = neutral_pose(truth.shape, 2.0);
  const Eigen::Vector3d right(0.75, 0.0, 0.0);
  for (Eigen::Vector3d* j : {&truth.pose.lower_neck, &truth.pose.elbow_l, &truth.pose.elbow_r,
                             &truth.pose.hand_l, &truth.pose.hand_r})
    *j += right;  // head, pelvis and shoulders are offsets from the lower neck
  range_likelihood l;
  const image<float> observed = observe(truth, cam, g);
  l.set_frame(view(observed), cam);
  incremental_evaluator<> ev(cam, l);
  upper_body state = truth;
  ev.reset(state);
  index_t edge_moves = 0;
  for (int i = 0; i < 2000; ++i) {
    const upper_body proposal = move(state, g);
    const auto inc = ev.propose_result(proposal);
    REQUIRE(inc.terms == ev.evaluate(proposal).terms);
    if (inc.region.right() == cam.width) ++edge_moves;
    if (uniform01(g) < 0.5) {
      ev.accept();
      state = proposal;
    } else {
      ev.reject();
    }
  }
  image<float> fresh(cam.height, cam.width);
  render_depth(cylinder_renderer{}, state, cam, view(fresh));
  CHECK((fresh == to_image(ev.rendered())).all());
  CHECK(ev.energy() == ev.evaluate(state).energy);
  CHECK(edge_moves > 200);  // the partial block was exercised
}

TEST_CASE("incremental_evaluator: a body behind the camera renders nothing and scores all missed") {
  const pinhole_camera cam = sr3000();
  random_engine g(5);
  upper_body truth;
  truth.pose = neutral_pose(truth.shape, 2.0);
  range_likelihood l;
  const image<float> observed = observe(truth, cam, g);
  l.set_frame(view(observed), cam);
  incremental_evaluator<> ev(cam, l);
  upper_body behind;
  behind.pose = neutral_pose(behind.shape, -2.0);
  const auto r = ev.evaluate(behind);
  CHECK(r.terms == l.empty_terms());
  CHECK(r.region.empty());
  // "All missed": phi_dt is the sum of the weights of every measured pixel.
  double weights = 0;
  for (index_t y = 0; y < cam.height; ++y)
    for (index_t x = 0; x < cam.width; ++x)
      if (has_depth(observed(y, x))) weights += l.weight(x, y);
  CHECK(l.phi_dt(r.terms) == doctest::Approx(weights).epsilon(1e-6));
  ev.reset(behind);
  CHECK((to_image(ev.rendered()) == no_model_depth).all());
  // Moving from behind the camera into view and back stays exact.
  CHECK(ev.propose(truth) == ev.evaluate(truth).energy);
  ev.accept();
  CHECK(ev.propose(behind) == r.energy);
  CHECK(ev.evaluate(truth).energy < r.energy);
}

TEST_CASE("incremental_evaluator: a new frame rescores the committed body") {
  const pinhole_camera cam = sr3000();
  random_engine g(6);
  upper_body truth;
  truth.pose = neutral_pose(truth.shape, 2.0);
  range_likelihood l1, l2;
  const image<float> o1 = observe(truth, cam, g), o2 = observe(truth, cam, g);
  l1.set_frame(view(o1), cam);
  l2.set_frame(view(o2), cam);
  incremental_evaluator<> ev(cam, l1);
  ev.reset(truth);
  const double e2 = ev.set_likelihood(l2);
  incremental_evaluator<> fresh(cam, l2);
  CHECK(e2 == fresh.reset(truth));
}

TEST_CASE("incremental_evaluator: bad input throws naming the parameter") {
  const pinhole_camera cam = sr3000();
  range_likelihood l;
  const image<float> depth = make_image<float>(176, 144, 2.0f);
  l.set_frame(view(depth), cam);
  // Likelihood frame and camera sizes disagree.
  CHECK_THROWS_NAMING(incremental_evaluator<>(cam.scaled(2.0), l), "likelihood");
  incremental_evaluator<> ev(cam, l);
  upper_body b;
  CHECK_THROWS_NAMING(ev.propose(b), "state");  // reset() first
  CHECK_THROWS_NAMING(ev.accept(), "proposal");
  ev.reset(b);
  upper_body bad = b;
  bad.pose.lower_neck.z() = std::numeric_limits<double>::infinity();
  CHECK_THROWS_NAMING(ev.propose(bad), "lower_neck");
  CHECK_THROWS_NAMING(ev.reset(bad), "lower_neck");
  bad = b;
  bad.shape.torso_width = 0;
  CHECK_THROWS_NAMING(ev.evaluate(bad), "torso_width");
  bad = b;
  bad.shape.forearm_width = -0.05;
  CHECK_THROWS_NAMING(ev.propose(bad), "forearm_width");
  // A failed proposal leaves the committed state usable and nothing to accept.
  CHECK_THROWS_NAMING(ev.accept(), "proposal");
  CHECK(ev.propose(b) == ev.energy());
  ev.accept();
}
