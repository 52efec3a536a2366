#pragma once
// The reference upper-body model of thesis Fig. 4.3 and sec. 4.6: a virtual root (where
// the head is expected: an anchor, a rectangle or a mask), then top_head, lower_neck,
// pelvis, the shoulders, elbows and hand tips. Elbows lie on a polar grid of 6 lengths x
// 20 angles over 90 degrees about the shoulder, hands on 6 lengths x 32 angles over 360
// degrees about the elbow, the other joints on 4-pixel rectangular grids (sec. 4.6).
// Sizes are in pixels for a person about 300 px from head to pelvis (a 640x480 frame);
// `scale` resizes everything. Search defaults M = 10, sigma = 40 px are tree_search_options'.

#include <articulate/core/error.hpp>
#include <articulate/core/joints.hpp>
#include <articulate/search/location_sets.hpp>
#include <articulate/search/tree_model.hpp>

#include <array>
#include <cmath>
#include <initializer_list>
#include <numbers>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace articulate::search {

struct upper_body_options {
  /// Multiplies every length, extent and width: default 1 (a 640x480 frame), range (0, 4]
  /// (a 2560x1920 frame; the offset sets and the search's tables grow with scale^2, so a
  /// larger scale would take minutes and gigabytes to build).
  double scale = 1.0;
  index_t grid_step = 4;      ///< rectangular-grid spacing, 4 px (sec. 4.6)
  index_t elbow_lengths = 6;  ///< sec. 4.6
  index_t elbow_angles = 20;  ///< over 90 degrees (sec. 4.6)
  index_t hand_lengths = 6;   ///< sec. 4.6
  index_t hand_angles = 32;   ///< over 360 degrees (sec. 4.6)
};

/// Model joint indices: 0 = root, then the core joints in their enum order (index_of + 1).
[[nodiscard]] constexpr index_t upper_body_index(joint j) noexcept {
  return static_cast<index_t>(index_of(j)) + 1;
}

/// The Fig. 4.3 model with the given root location set.
[[nodiscard]] inline tree_model make_upper_body_model(root_locations root,
                                                      const upper_body_options& o = {}) {
  constexpr std::string_view where = "articulate::search::make_upper_body_model";
  require(std::isfinite(o.scale) && o.scale > 0.0 && o.scale <= 4.0, where, "scale",
          "must be finite and in (0, 4]", o.scale);
  require(o.grid_step >= 1 && o.grid_step <= 1024, where, "grid_step", "must be in [1, 1024]",
          o.grid_step);
  for (const auto& [name, count] :
       {std::pair<std::string_view, index_t>{"elbow_lengths", o.elbow_lengths},
        {"elbow_angles", o.elbow_angles},
        {"hand_lengths", o.hand_lengths},
        {"hand_angles", o.hand_angles}})
    require(count >= 1 && count <= 1024, where, name, "must be in [1, 1024]", count);
  const double s = o.scale;
  auto px = [&](double v) { return static_cast<index_t>(std::lround(v * s)); };
  auto grid = [&](double x0, double y0, double w, double h) {
    return offsets(rect_grid{px(x0), px(y0), std::max<index_t>(1, px(w)),
                             std::max<index_t>(1, px(h)), o.grid_step});
  };
  auto wid = [&](double w) { return static_cast<float>(w * s); };
  constexpr double deg = std::numbers::pi / 180.0;
  std::vector<std::string> names{"root"};
  for (joint j : all_joints) names.emplace_back(name_of(j));
  const index_t root_i = 0, head = upper_body_index(joint::top_head),
                neck = upper_body_index(joint::lower_neck);
  const index_t sl = upper_body_index(joint::shoulder_l), sr = upper_body_index(joint::shoulder_r);
  const index_t el = upper_body_index(joint::elbow_l), er = upper_body_index(joint::elbow_r);
  std::vector<index_t> parents(names.size(), root_i);
  parents[0] = no_parent;
  parents[static_cast<std::size_t>(head)] = root_i;
  parents[static_cast<std::size_t>(neck)] = head;
  parents[static_cast<std::size_t>(upper_body_index(joint::pelvis))] = neck;
  parents[static_cast<std::size_t>(sl)] = neck;
  parents[static_cast<std::size_t>(sr)] = neck;
  parents[static_cast<std::size_t>(el)] = sl;
  parents[static_cast<std::size_t>(er)] = sr;
  parents[static_cast<std::size_t>(upper_body_index(joint::hand_l))] = el;
  parents[static_cast<std::size_t>(upper_body_index(joint::hand_r))] = er;
  std::vector<limb> limbs(names.size());
  // The subject's left is the image's right for a person facing the camera.
  limbs[static_cast<std::size_t>(head)] = {grid(-20, -20, 40, 40), wid(30)};  // the gray rectangle
  limbs[static_cast<std::size_t>(neck)] = {grid(-12, 48, 25, 25), wid(40)};   // head
  limbs[static_cast<std::size_t>(upper_body_index(joint::pelvis))] = {grid(-16, 140, 33, 41),
                                                                      wid(80)};  // torso
  limbs[static_cast<std::size_t>(sl)] = {grid(28, 4, 25, 21), wid(20)};
  limbs[static_cast<std::size_t>(sr)] = {grid(-52, 4, 25, 21), wid(20)};
  const polar_grid elbow{55.0 * s, 105.0 * s, o.elbow_lengths, 0.0, 90.0 * deg, o.elbow_angles};
  polar_grid elbow_l = elbow, elbow_r = elbow;
  elbow_l.start_angle = 0.0 * deg;  // from horizontal-outward to straight down
  elbow_r.start_angle = 90.0 * deg;
  limbs[static_cast<std::size_t>(el)] = {offsets(elbow_l), wid(26)};
  limbs[static_cast<std::size_t>(er)] = {offsets(elbow_r), wid(26)};
  const polar_grid hand{45.0 * s, 95.0 * s, o.hand_lengths, 0.0, 360.0 * deg, o.hand_angles};
  limbs[static_cast<std::size_t>(upper_body_index(joint::hand_l))] = {offsets(hand), wid(20)};
  limbs[static_cast<std::size_t>(upper_body_index(joint::hand_r))] = {offsets(hand), wid(20)};
  return make_tree_model(joint_tree(names, parents), std::move(limbs), std::move(root));
}

}  // namespace articulate::search
