// The reference model of Fig. 4.3 / sec. 4.6.
#include <articulate/search/tree_search.hpp>
#include <articulate/search/upper_body_model.hpp>

#include "test_support.hpp"

#include <cmath>
#include <numbers>

using namespace articulate;
using namespace articulate::search;

TEST_CASE("upper-body model: tree of Fig. 4.3 and the grids of sec. 4.6") {
  const auto m = make_upper_body_model(root_locations::at(point2i(100, 40)));
  REQUIRE(m.tree.size() == 10);
  CHECK(m.tree.name(0) == "root");
  CHECK(m.tree.root() == 0);
  const auto idx = [](joint j) { return static_cast<std::size_t>(upper_body_index(j)); };
  CHECK(m.tree.name(static_cast<index_t>(idx(joint::hand_l))) == "hand_l");
  CHECK(m.tree.parent(static_cast<index_t>(idx(joint::hand_l))) ==
        upper_body_index(joint::elbow_l));
  CHECK(m.tree.parent(static_cast<index_t>(idx(joint::elbow_r))) ==
        upper_body_index(joint::shoulder_r));
  CHECK(m.tree.children(upper_body_index(joint::lower_neck)).size() == 3);
  CHECK(m.limbs[idx(joint::elbow_l)].offsets.size() == 6 * 20);
  CHECK(m.limbs[idx(joint::hand_r)].offsets.size() == 6 * 32);
  // Elbows within 90 degrees; the other joints on 4-px grids.
  for (const auto& o : m.limbs[idx(joint::elbow_l)].offsets) {
    CHECK(o.x() >= 0);
    CHECK(o.y() >= 0);
  }
  for (const auto& o : m.limbs[idx(joint::elbow_r)].offsets) CHECK(o.x() <= 0);
  for (joint j : {joint::top_head, joint::lower_neck, joint::pelvis, joint::shoulder_l}) {
    const auto& offs = m.limbs[idx(j)].offsets;
    REQUIRE(offs.size() > 1);
    for (const auto& o : offs) {
      CHECK((o.x() - offs[0].x()) % 4 == 0);
      CHECK((o.y() - offs[0].y()) % 4 == 0);
    }
  }
  CHECK_NOTHROW(m.validate(640, 480));
  // Thesis search defaults.
  CHECK(tree_search_options{}.m == 10);
  CHECK(tree_search_options{}.sigma == 40.0);
}

TEST_CASE("upper-body model: a half-scale search returns M distinct candidates") {
  upper_body_options o;
  o.scale = 0.25;
  o.hand_angles = 8;
  o.elbow_angles = 5;
  const auto m = make_upper_body_model(root_locations::at(point2i(40, 12)), o);
  const auto r =
      search_tree(m, same_part_cost{zero_part_cost{}}, 80, 60, tree_search_options{4, 10.0});
  REQUIRE(r.status == tree_search_status::ok);
  CHECK(r.candidates.size() == 4);
  for (std::size_t a = 0; a < r.candidates.size(); ++a)
    for (std::size_t b = 0; b < a; ++b)
      CHECK(max_joint_distance(r.candidates[a].joints, r.candidates[b].joints) >= 10.0);
}
