// Bad arguments at the search layer's entry points: an exception naming the parameter,
// never an out-of-range access or an allocation of gigabytes.
#include <articulate/search/part_cost.hpp>
#include <articulate/search/tree_search.hpp>
#include <articulate/search/upper_body_model.hpp>

#include "test_support.hpp"

#include <cmath>
#include <vector>

using namespace articulate;
using namespace articulate::search;

TEST_CASE("per_edge_part_costs: fewer costs than joints is rejected by the search") {
  const auto model =
      make_upper_body_model(root_locations::at(point2i(30, 8)), upper_body_options{0.2});
  const per_edge_part_costs<zero_part_cost> three{std::vector<zero_part_cost>(3)};
  CHECK_THROWS_NAMING(search_tree(model, three, 64, 48), "costs");
  const per_edge_part_costs<zero_part_cost> all{
      std::vector<zero_part_cost>(static_cast<std::size_t>(model.tree.size()))};
  CHECK(search_tree(model, all, 64, 48).status == tree_search_status::ok);
}

TEST_CASE("make_upper_body_model: a scale or grid that would allocate gigabytes is rejected") {
  const auto root = root_locations::at(point2i(30, 8));
  CHECK_THROWS_NAMING(make_upper_body_model(root, upper_body_options{1e6}), "scale");
  CHECK_THROWS_NAMING(make_upper_body_model(root, upper_body_options{0.0}), "scale");
  CHECK_THROWS_NAMING(make_upper_body_model(root, upper_body_options{std::nan("")}), "scale");
  upper_body_options zero_step;
  zero_step.grid_step = 0;
  CHECK_THROWS_NAMING(make_upper_body_model(root, zero_step), "grid_step");
  upper_body_options no_angles;
  no_angles.hand_angles = 0;
  CHECK_THROWS_NAMING(make_upper_body_model(root, no_angles), "hand_angles");
  CHECK_THROWS_NAMING(make_upper_body_model(root, upper_body_options{4.5}), "scale");
  CHECK(make_upper_body_model(root, upper_body_options{1.0}).tree.size() == 10);
}
