#pragma once
// Joint localisation in an image sequence (thesis sec. 4.7):
//  (a) motion continuity (4.7.1): a joint is admitted only inside a window W about its
//      position in any of the M previous candidates (eq. 4.9: |I| becomes |M W|);
//  (b) motion discontinuities (4.7.2): a joint outside every window is still admitted when
//      P_limb, the occupancy of its limb rectangle in the frame-difference mask F_n
//      (eq. 4.10), exceeds a threshold (1/2 in sec. 4.8);
//  (c) partial update (4.7.3): first the head and torso with the arms left out (windows
//      only), then the whole tree with the head/torso joints locked to the positions found
//      in the first stage and the arms free within windows or the motion mask.
// Every admitted configuration is scored by the same search_tree as a single image.

#include <articulate/core/error.hpp>
#include <articulate/core/rect.hpp>
#include <articulate/search/part_detectors.hpp>
#include <articulate/search/tree_search.hpp>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

namespace articulate::search {

struct sequence_options {
  tree_search_options search{};   ///< M = 10, sigma = 40 px (sec. 4.6)
  index_t window = 30;            ///< W side: 30 px with the motion mask, 60 without (sec. 4.8)
  double motion_threshold = 0.5;  ///< admit when P_limb > 1/2 (sec. 4.8)
  /// Joints updated first with the others left out (head and torso, sec. 4.7.3); must
  /// contain the root and be closed under parent. Empty: no partial update.
  std::vector<index_t> first_stage{};
};

/// Admission for sec. 4.7: inside a window about a previous position of the joint, or (for
/// non-root joints, when a motion mask is given) P_limb > threshold. Joints with a lock list
/// are admitted only at those exact positions.
struct sequence_admission {
  std::vector<std::vector<rect>> windows;    ///< per joint
  std::vector<std::vector<point2i>> locked;  ///< per joint; empty = not locked
  const limb_occupancy* motion = nullptr;    ///< F_n, or none
  double threshold = 0.5;

  /// Takes every limb's rasterised rectangles (the model's when it has them, else made
  /// here once; joints locked by then are skipped, identical edges share them), so P_limb
  /// costs O(rows) look-ups per candidate; and paints each joint's windows into a map, so
  /// the window test is one look-up. Call after setting the fields.
  void bind(const tree_model& model) {
    const auto n = static_cast<std::size_t>(model.tree.size());
    window_box_.assign(n, rect{});
    window_map_.assign(n, {});
    for (std::size_t j = 0; j < std::min(n, windows.size()); ++j) {
      rect box{};
      for (const auto& r : windows[j]) box = unite(box, r);
      window_box_[j] = box;
      window_map_[j].assign(static_cast<std::size_t>(box.area()), 0);
      for (const auto& r : windows[j])
        for (index_t y = r.y; y < r.bottom(); ++y)
          std::fill_n(window_map_[j].begin() + (y - box.y) * box.width + (r.x - box.x), r.width,
                      std::uint8_t{1});
    }
    sets_.assign(n, {});
    compiled_.assign(n, {});
    if (motion == nullptr) return;
    for (index_t j = 0; j < model.tree.size(); ++j) {
      const auto ju = static_cast<std::size_t>(j);
      if (j == model.tree.root() || (!locked.empty() && !locked[ju].empty())) continue;
      const auto& lb = model.limbs[ju];
      bool shared = false;
      for (index_t k = 0; k < j && !shared; ++k) {
        const auto& lk = model.limbs[static_cast<std::size_t>(k)];
        if (sets_[static_cast<std::size_t>(k)] && lk.width == lb.width &&
            lk.offsets == lb.offsets) {
          sets_[ju] = sets_[static_cast<std::size_t>(k)];
          compiled_[ju] = compiled_[static_cast<std::size_t>(k)];
          shared = true;
        }
      }
      if (shared) continue;
      sets_[ju] = limb_templates_for(lb.templates, lb.offsets,
                                     static_cast<double>(lb.width));  // the model's, made once
      compiled_[ju] = motion->compiled(*sets_[ju]);
    }
    pixels_.assign(n, {});
    enough_.assign(n, {});
    for (std::size_t j = 0; j < n; ++j)
      for (const auto& t : limb_templates(j)) {
        const index_t c = t.pixel_count();
        pixels_[j].push_back(c);
        enough_[j].push_back(c > 0 ? limb_occupancy::least_exceeding(c, threshold) : 0);
      }
  }
  /// P_limb > threshold, with the O(1) bound first (see limb_occupancy::may_exceed).
  [[nodiscard]] bool moving(std::size_t j, std::size_t l, const point2i& p) const {
    // bind() with the motion mask set made joint j's limbs (also catches "bound, then set").
    require(has_limbs(j), "articulate::search::sequence_admission", "motion",
            "needs bind(model) after it is set", "not bound with it");
    require(l < sets_[j]->templates.size(), "articulate::search::sequence_admission", "l",
            "must index joint j's relative locations", l);
    const auto& t = sets_[j]->templates[l];
    if (!motion->may_exceed(t, pixels_[j][l], p, threshold)) return false;
    return motion->occupancy(t, p) > threshold;
  }
  [[nodiscard]] bool in_window(std::size_t j, const point2i& q) const {
    if (j >= window_box_.size()) {  // not bound: test the rectangles
      for (const auto& r : windows[j])
        if (r.contains(q.x(), q.y())) return true;
      return false;
    }
    const rect& b = window_box_[j];
    return b.contains(q.x(), q.y()) &&
           window_map_[j][static_cast<std::size_t>((q.y() - b.y) * b.width + (q.x() - b.x))] != 0;
  }
  [[nodiscard]] bool operator()(index_t j, const point2i& p, const point2i& q,
                                std::size_t l) const {
    const auto ju = static_cast<std::size_t>(j);
    if (!locked.empty() && !locked[ju].empty())
      return std::find(locked[ju].begin(), locked[ju].end(), q) != locked[ju].end();
    if (in_window(ju, q)) return true;
    if (motion == nullptr || l == root_offset) return false;
    return moving(ju, l, p);
  }
  /// out[k * |offsets| + l] = (*this)(j, p, p + offsets[l], l) for the parents p = p0 + (k, 0),
  /// k < count, and every offset (see block_admission; `offsets` is joint j's R of the bound
  /// model): the window maps' rows copied per offset, P_limb for all offsets at once
  /// (limb_occupancy::exceeding_block).
  void admit_block(index_t j, const point2i& p0, const std::vector<point2i>& offsets, index_t count,
                   std::uint8_t* out) const {
    constexpr std::string_view where = "articulate::search::sequence_admission::admit_block";
    require(j >= 0 && static_cast<std::size_t>(j) < windows.size(), where, "j",
            "must be a joint with windows", j);
    require(count >= 0, where, "count", "must be >= 0", count);
    const auto ju = static_cast<std::size_t>(j);
    const std::size_t L = offsets.size();
    if (has_limbs(ju))
      require(L == sets_[ju]->templates.size(), where, "offsets",
              "must be joint j's relative locations (bind's)", L);
    const auto at = [&](index_t k, std::size_t l) -> std::uint8_t& {
      return out[static_cast<std::size_t>(k) * L + l];
    };
    // One pair at a time when locked, not bound, or with a motion mask but no limbs (the
    // pair answer then says why).
    if ((!locked.empty() && !locked[ju].empty()) || ju >= window_box_.size() ||
        (motion != nullptr && !has_limbs(ju))) {
      for (index_t k = 0; k < count; ++k) {
        const point2i p(p0.x() + k, p0.y());
        for (std::size_t l = 0; l < L; ++l)
          at(k, l) = (*this)(j, p, point2i(p + offsets[l]), l) ? 1 : 0;
      }
      return;
    }
    std::fill(out, out + static_cast<std::size_t>(count) * L, std::uint8_t{0});
    const rect& b = window_box_[ju];
    for (std::size_t l = 0; l < L; ++l) {
      const point2i q0 = p0 + offsets[l];  // the children q0 + (k, 0) lie on one row
      if (q0.y() < b.y || q0.y() >= b.bottom()) continue;
      const index_t k0 = std::clamp<index_t>(b.x - q0.x(), 0, count),
                    k1 = std::clamp<index_t>(b.right() - q0.x(), k0, count);
      const std::uint8_t* row = window_map_[ju].data() + (q0.y() - b.y) * b.width + (q0.x() - b.x);
      for (index_t k = k0; k < k1; ++k) at(k, l) = row[k];
    }
    if (motion == nullptr) return;
    motion->exceeding_block(*sets_[ju], *compiled_[ju], enough_[ju].data(), threshold, p0, count,
                            out, static_cast<std::ptrdiff_t>(L), block_scratch_);
  }

 private:
  std::vector<rect> window_box_;
  std::vector<std::vector<std::uint8_t>> window_map_;
  // Joint j's rasterised limbs, one per offset (empty for joints without P_limb).
  [[nodiscard]] const std::vector<limb_template>& limb_templates(std::size_t j) const {
    static const std::vector<limb_template> none;
    return sets_[j] ? sets_[j]->templates : none;
  }
  // bind() made joint j's limbs for P_limb (a mask was set, j is not the root or locked).
  [[nodiscard]] bool has_limbs(std::size_t j) const noexcept {
    return j < sets_.size() && sets_[j] != nullptr;
  }
  std::vector<std::shared_ptr<const limb_template_set>> sets_;  // per joint (with motion)
  std::vector<std::shared_ptr<const fixed_row_prefix_sums::compiled_set>> compiled_;
  std::vector<std::vector<index_t>> pixels_;  // per joint and offset: the template's pixel count
  std::vector<std::vector<std::int64_t>> enough_;  // and least_exceeding(pixels, threshold)
  mutable limb_occupancy::block_scratch
      block_scratch_;  // of admit_block (one search at a time per object)
};
static_assert(location_admission<sequence_admission>);

namespace detail {

inline std::vector<std::vector<rect>> windows_about(const std::vector<tree_candidate>& previous,
                                                    index_t n, index_t side) {
  std::vector<std::vector<rect>> w(static_cast<std::size_t>(n));
  const index_t half = side / 2;
  for (const auto& c : previous)
    for (index_t j = 0; j < n; ++j) {
      const auto& p = c.joints[static_cast<std::size_t>(j)];
      w[static_cast<std::size_t>(j)].push_back(
          rect{p.x() - half, p.y() - half, side + 1, side + 1});
    }
  return w;
}

// A cost set seen through a joint renumbering (the stage-1 sub-tree), keeping the fast path.
template <part_cost_set Costs>
struct remapped_costs {
  const Costs* costs;
  const std::vector<index_t>* old_of;
  [[nodiscard]] float operator()(index_t j, const point2i& p, const point2i& q, float w) const {
    return static_cast<float>((*costs)((*old_of)[static_cast<std::size_t>(j)], p, q, w));
  }
  [[nodiscard]] auto bind(index_t j, const std::vector<point2i>& offsets, float w,
                          const std::shared_ptr<const limb_template_set>& templates = {}) const {
    return bind_edge(*costs, (*old_of)[static_cast<std::size_t>(j)], offsets, w, templates);
  }
};

}  // namespace detail

/// One tracked frame: the top-M candidates given the previous frame's candidates and, when
/// `motion_mask` is non-empty, the frame-difference mask F_n (non-zero = moving). The root
/// location set is the windows about the previous roots. Counters sum over both stages.
/// Throws naming 'previous' (empty, or a candidate with the wrong joint count),
/// 'window' (< 1), 'motion_threshold' (not finite), 'motion_mask' (wrong size),
/// 'first_stage' (no root or not closed under parent) and whatever search_tree names.
template <part_cost_set Costs>
[[nodiscard]] tree_search_result search_sequence_frame(
    const tree_model& model, const Costs& costs, index_t width, index_t height,
    const std::vector<tree_candidate>& previous, image_view<const std::uint8_t> motion_mask = {},
    const sequence_options& o = {}) {
  constexpr std::string_view where = "articulate::search::search_sequence_frame";
  const index_t n = model.tree.size();
  require(!previous.empty(), where, "previous", "must hold at least one candidate", 0);
  for (const auto& c : previous)
    require(static_cast<index_t>(c.joints.size()) == n, where, "previous",
            "candidates must have one position per joint (" + std::to_string(n) + ")",
            c.joints.size());
  require(o.window >= 1, where, "window", "must be >= 1", o.window);
  require(std::isfinite(o.motion_threshold), where, "motion_threshold", "must be finite",
          o.motion_threshold);
  if (!motion_mask.empty())
    require(motion_mask.width() == width && motion_mask.height() == height, where, "motion_mask",
            "must be " + std::to_string(width) + "x" + std::to_string(height),
            std::to_string(motion_mask.width()) + "x" + std::to_string(motion_mask.height()));
  std::vector<bool> in_first(static_cast<std::size_t>(n), false);
  for (index_t j : o.first_stage) {
    require(j >= 0 && j < n, where, "first_stage", "must hold joint indices", j);
    in_first[static_cast<std::size_t>(j)] = true;
  }
  if (!o.first_stage.empty()) {
    require(in_first[static_cast<std::size_t>(model.tree.root())], where, "first_stage",
            "must contain the root", model.tree.root());
    for (index_t j : o.first_stage)
      require(j == model.tree.root() || in_first[static_cast<std::size_t>(model.tree.parent(j))],
              where, "first_stage", "must be closed under parent", model.tree.name(j));
  }

  std::optional<limb_occupancy> motion;
  if (!motion_mask.empty()) motion.emplace(motion_mask);
  sequence_admission admit;
  admit.windows = detail::windows_about(previous, n, o.window);
  admit.threshold = o.motion_threshold;
  admit.motion = motion ? &*motion : nullptr;

  tree_model m = model;
  rect root_box{};
  for (const auto& r : admit.windows[static_cast<std::size_t>(model.tree.root())])
    root_box = unite(root_box, r);
  m.root = root_locations::in_rectangle(root_box);

  tree_search_result first;
  if (!o.first_stage.empty()) {
    // Stage 1 (sec. 4.7.3): the head/torso sub-tree alone, windows only.
    std::vector<index_t> old_of, new_of(static_cast<std::size_t>(n), no_parent);
    for (index_t j = 0; j < n; ++j)
      if (in_first[static_cast<std::size_t>(j)]) {
        new_of[static_cast<std::size_t>(j)] = static_cast<index_t>(old_of.size());
        old_of.push_back(j);
      }
    std::vector<std::string> names;
    std::vector<index_t> parents;
    std::vector<limb> limbs;
    std::vector<std::optional<image<std::uint8_t>>> masks;
    for (index_t j : old_of) {
      names.push_back(model.tree.name(j));
      parents.push_back(j == model.tree.root()
                            ? no_parent
                            : new_of[static_cast<std::size_t>(model.tree.parent(j))]);
      limbs.push_back(model.limbs[static_cast<std::size_t>(j)]);
      if (!model.masks.empty()) masks.push_back(model.masks[static_cast<std::size_t>(j)]);
    }
    tree_model sub = make_tree_model(joint_tree(names, parents), limbs, m.root);
    sub.masks = masks;
    sequence_admission sub_admit;
    for (index_t j : old_of)
      sub_admit.windows.push_back(admit.windows[static_cast<std::size_t>(j)]);
    sub_admit.bind(sub);
    const detail::remapped_costs<Costs> sub_costs{&costs, &old_of};
    first = search_tree(sub, sub_costs, width, height, o.search, sub_admit);
    if (first.status == tree_search_status::ok) {
      admit.locked.assign(static_cast<std::size_t>(n), {});
      for (const auto& c : first.candidates)
        for (std::size_t k = 0; k < old_of.size(); ++k) {
          auto& lk = admit.locked[static_cast<std::size_t>(old_of[k])];
          if (std::find(lk.begin(), lk.end(), c.joints[k]) == lk.end()) lk.push_back(c.joints[k]);
        }
    }
  }
  // Stage 2 (or the only stage): the whole tree.
  admit.bind(model);
  tree_search_result r = search_tree(m, costs, width, height, o.search, admit);
  r.psi_evals += first.psi_evals;
  r.wprune_inputs += first.wprune_inputs;
  r.partials_stored += first.partials_stored;
  r.table_bytes = std::max(r.table_bytes, first.table_bytes);
  return r;
}

}  // namespace articulate::search
