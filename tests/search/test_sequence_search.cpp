// Sequence mode (sec. 4.7): windows, motion-mask admission and partial update.
#include <articulate/search/sequence_search.hpp>

#include "test_support.hpp"

#include <cstdint>
#include <vector>

using namespace articulate;
using namespace articulate::search;

namespace {

constexpr index_t W = 72, H = 56;

// Root r with children a and d; a has child b.
tree_model chain_model() {
  joint_tree t({"r", "a", "b", "d"}, {no_parent, 0, 1, 0});
  std::vector<limb> limbs(4);
  limbs[1] = {offsets(rect_grid{4, -6, 17, 17, 4}), 3.0f};
  limbs[2] = {offsets(rect_grid{-14, -12, 29, 25, 4}), 3.0f};
  limbs[3] = {offsets(rect_grid{-16, 2, 13, 13, 4}), 3.0f};
  return make_tree_model(std::move(t), std::move(limbs),
                         root_locations::in_rectangle(rect{12, 12, 30, 24}));
}

std::vector<point2i> pose(index_t dx, index_t dy, bool jumped) {
  const point2i r(24 + dx, 22 + dy), a = r + point2i(12, 6);
  const point2i b = a + (jumped ? point2i(-10, 12) : point2i(10, -8));
  return {r, a, b, r + point2i(-12, 10)};
}

// Per limb j: -1 on that drawn limb, +0.5 elsewhere (eq. 4.8 with a likelihood ratio; each
// limb its own colour, so a limb cannot fold back onto another).
image<float> render(const std::vector<point2i>& x, std::size_t j) {
  image<float> img = image<float>::Constant(H, W, 0.5f);
  const std::size_t p = j == 2 ? 1 : 0;
  for_each_limb_span(x[p].cast<double>(), x[j].cast<double>(), 3.0, W, H,
                     [&](index_t y, index_t x0, index_t x1) {
                       for (index_t xx = x0; xx <= x1; ++xx) img(y, xx) = -1.0f;
                     });
  return img;
}
image<float> render(const std::vector<point2i>& x) {
  return render(x, 1) + render(x, 2) + render(x, 3);
}

per_edge_part_costs<rectangle_colour_cost> costs_for(const std::vector<point2i>& x) {
  const auto a = render(x, 1);
  return per_edge_part_costs<rectangle_colour_cost>{
      {rectangle_colour_cost(a), rectangle_colour_cost(a), rectangle_colour_cost(render(x, 2)),
       rectangle_colour_cost(render(x, 3))}};
}

// Eq. 4.10 with L = 2: changed against both n-1 and n-2.
image<std::uint8_t> motion(const image<float>& n, const image<float>& n1, const image<float>& n2) {
  image<std::uint8_t> m(H, W);
  for (index_t y = 0; y < H; ++y)
    for (index_t x = 0; x < W; ++x)
      m(y, x) =
          (std::abs(n(y, x) - n1(y, x)) > 0.1f && std::abs(n(y, x) - n2(y, x)) > 0.1f) ? 1 : 0;
  return m;
}

}  // namespace

TEST_CASE("sequence mode: smooth motion gives the full search's top-1 with fewer Psi evaluations") {
  const auto model = chain_model();
  const tree_search_options so{5, 6.0};
  auto prev = search_tree(model, costs_for(pose(0, 0, false)), W, H, so);
  REQUIRE(prev.status == tree_search_status::ok);
  for (index_t f = 1; f <= 3; ++f) {
    const auto cost = costs_for(pose(2 * f, f, false));
    const auto full = search_tree(model, cost, W, H, so);
    sequence_options o;
    o.search = so;
    o.window = 8;
    const auto seq = search_sequence_frame(model, cost, W, H, prev.candidates, {}, o);
    o.first_stage = {0, 1};
    const auto part = search_sequence_frame(model, cost, W, H, prev.candidates, {}, o);
    REQUIRE(seq.status == tree_search_status::ok);
    REQUIRE(part.status == tree_search_status::ok);
    CHECK(seq.candidates[0].joints == full.candidates[0].joints);
    CHECK(part.candidates[0].joints == full.candidates[0].joints);
    CHECK(seq.candidates[0].joints == pose(2 * f, f, false));
    CHECK(seq.psi_evals * 4 < full.psi_evals);
    prev = seq;
  }
}

TEST_CASE("sequence mode: a jump outside the windows is recovered by the motion mask only") {
  const auto model = chain_model();
  const tree_search_options so{5, 6.0};
  const auto i0 = render(pose(0, 0, false)), i1 = render(pose(2, 1, false)),
             i2 = render(pose(4, 2, true));
  const auto prev = search_tree(model, costs_for(pose(2, 1, false)), W, H, so);
  REQUIRE(prev.candidates[0].joints == pose(2, 1, false));
  const auto cost = costs_for(pose(4, 2, true));
  const auto truth = pose(4, 2, true);
  const auto full = search_tree(model, cost, W, H, so);
  REQUIRE(full.candidates[0].joints == truth);
  sequence_options o;
  o.search = so;
  o.window = 8;
  const auto windows_only = search_sequence_frame(model, cost, W, H, prev.candidates, {}, o);
  REQUIRE(windows_only.status == tree_search_status::ok);
  CHECK(windows_only.candidates[0].joints[2] != truth[2]);
  const auto mask = motion(i2, i1, i0);
  const auto with_motion = search_sequence_frame(model, cost, W, H, prev.candidates, mask, o);
  REQUIRE(with_motion.status == tree_search_status::ok);
  CHECK(with_motion.candidates[0].joints == truth);
  o.first_stage = {0, 1, 3};
  const auto partial = search_sequence_frame(model, cost, W, H, prev.candidates, mask, o);
  CHECK(partial.candidates[0].joints == truth);
}

TEST_CASE("sequence mode: bad input names the problem") {
  const auto model = chain_model();
  const same_part_cost cost{zero_part_cost{}};
  const std::vector<tree_candidate> prev{tree_candidate{pose(0, 0, false), 0.0}};
  CHECK_THROWS_NAMING(search_sequence_frame(model, cost, W, H, {}), "previous");
  CHECK_THROWS_NAMING(
      search_sequence_frame(model, cost, W, H, {tree_candidate{{point2i(1, 1)}, 0.0}}), "previous");
  sequence_options o;
  o.window = 0;
  CHECK_THROWS_NAMING(search_sequence_frame(model, cost, W, H, prev, {}, o), "window");
  const image<std::uint8_t> small = image<std::uint8_t>::Zero(3, 3);
  CHECK_THROWS_NAMING(search_sequence_frame(model, cost, W, H, prev, small), "motion_mask");
  o = {};
  o.first_stage = {1};
  CHECK_THROWS_NAMING(search_sequence_frame(model, cost, W, H, prev, {}, o), "first_stage");
  o.first_stage = {0, 2};
  CHECK_THROWS_NAMING(search_sequence_frame(model, cost, W, H, prev, {}, o), "first_stage");
  o = {};
  o.search.m = 0;
  CHECK_THROWS_NAMING(search_sequence_frame(model, cost, W, H, prev, {}, o), "m");
}
