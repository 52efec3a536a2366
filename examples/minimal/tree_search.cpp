// Minimal example: the bottom-up top-M tree search (search/tree_search.hpp) on a three
// joint chain, shoulder -> elbow -> wrist, in a 32 x 24 image. Each limb's cost is the
// squared distance of its two ends from where a "detector" saw those joints, so the best
// configuration is exactly the detections, with score 0.
#include <articulate/search/tree_model.hpp>
#include <articulate/search/tree_search.hpp>

#include <cstdio>
#include <vector>

using namespace articulate;
using namespace articulate::search;

int main() {
  const std::vector<point2i> seen = {{10, 8}, {16, 12}, {22, 10}};  // shoulder, elbow, wrist
  std::vector<point2i> offsets;  // R: the child anywhere within 8 px of its parent
  for (index_t dy = -8; dy <= 8; ++dy)
    for (index_t dx = -8; dx <= 8; ++dx) offsets.emplace_back(dx, dy);
  std::vector<limb> limbs(3, limb{offsets, 3.0f});
  const tree_model model =
      make_tree_model(joint_tree({"shoulder", "elbow", "wrist"}, {no_parent, 0, 1}), limbs,
                      root_locations::in_rectangle(rect{4, 4, 12, 10}));
  // costs(child joint, parent position, child position, limb width)
  auto costs = [&](index_t j, const point2i& parent, const point2i& child, float) {
    const point2i dp = parent - seen[static_cast<std::size_t>(j - 1)];
    const point2i dc = child - seen[static_cast<std::size_t>(j)];
    return static_cast<float>(dp.squaredNorm() + dc.squaredNorm());
  };

  const tree_search_result r = search_tree(model, costs, 32, 24, tree_search_options{3, 2.0});
  if (r.status != tree_search_status::ok || r.candidates.empty()) {
    std::printf("FAILED: no candidate\n");
    return 1;
  }
  for (const tree_candidate& c : r.candidates)
    std::printf("score %5.1f: shoulder (%ld, %ld) elbow (%ld, %ld) wrist (%ld, %ld)\n", c.score,
                static_cast<long>(c.joints[0].x()), static_cast<long>(c.joints[0].y()),
                static_cast<long>(c.joints[1].x()), static_cast<long>(c.joints[1].y()),
                static_cast<long>(c.joints[2].x()), static_cast<long>(c.joints[2].y()));
  const bool ok = r.candidates[0].joints == seen && r.candidates[0].score == 0.0;
  std::printf("%s: the best of %zu candidates is the detections\n", ok ? "ok" : "FAILED",
              r.candidates.size());
  return ok ? 0 : 1;
}
