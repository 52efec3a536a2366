#pragma once
// The policies of the chapter-4 tree sequence estimator.
//
// Head source: a colour_head_source (detect/colour_head_source.hpp, shared with the
// forearm tracker; default isolated_skin_head): it anchors the first search and
// re-anchors the sequence when it disagrees with the candidates.
// Part costs: called once a frame as
//   void costs(image_view<const rgb8> frame, const rect& head, image<float>& skin,
//              image<float>& shirt)
// filling two per-pixel cost images in [-1, 1] (low = part-like): the skin cost of the
// head and forearm limbs (the Fig. 4.3 limbs ending at lower_neck and the hands) and the
// clothing cost of the torso, shoulders and upper arms, as the bare-forearm assumption of
// ch. 3 has it.
//  - colour_part_costs: skin from the face-learned model (detect/colour_forearm.hpp), the
//    shirt as the likelihood ratio of an RGB histogram of a box below the head against
//    the whole frame's.

#include <articulate/detect/colour_forearm.hpp>
#include <articulate/detect/colour_head_source.hpp>
#include <articulate/estimators/detail/policy_from_options.hpp>
#include <articulate/estimators/tree_sequence_estimator_options.hpp>
#include <articulate/imgproc/colour_histogram.hpp>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <vector>

namespace articulate {

template <class C>
concept tree_part_cost_policy = requires(C& c, image_view<const rgb8> frame, const rect& head,
                                         image<float>& img) { c(frame, head, img, img); };

struct colour_part_costs {
  double shirt_cost_scale = 2;
  colour_part_costs() = default;
  explicit colour_part_costs(const tree_sequence_estimator_options& o)
      : shirt_cost_scale(o.shirt_cost_scale) {}

  void operator()(image_view<const rgb8> frame, const rect& head, image<float>& skin,
                  image<float>& shirt) {
    const index_t w = frame.width(), h = frame.height();
    skin.resize(h, w);
    shirt.resize(h, w);
    if (!skin_.trained() || ++frames_since_ >= 10) {  // relearn from the face now and then
      skin_lookup fresh;
      if (fresh.learn(frame, head)) skin_ = std::move(fresh);
      const index_t hh = head.height;
      const rect torso = intersect(
          rect{head.x - hh / 4, head.y + hh * 3 / 2, head.width + hh / 2, hh}, frame.bounds());
      rgb_histogram_model shirt_model(rgb_binning{16}), all(rgb_binning{16});
      if (!torso.empty()) shirt_model.add(frame.sub(torso));
      for (index_t y = 0; y < h; y += 2)
        for (index_t x = 0; x < w; x += 2) all.add(frame.sub(rect{x, y, 1, 1}));
      shirt_table_.assign(static_cast<std::size_t>(shirt_model.bin_count()), 1.0f);
      for (index_t b = 0; b < shirt_model.bin_count(); ++b) {
        const double ps = shirt_model.total() > 0 ? shirt_model.count(b) / shirt_model.total() : 0;
        const double pa = all.total() > 0 ? all.count(b) / all.total() : 0;
        const double ratio = (ps + 1e-4) / (pa + 1e-4);
        shirt_table_[static_cast<std::size_t>(b)] =
            static_cast<float>(std::clamp(-std::log(ratio) / shirt_cost_scale, -1.0, 1.0));
      }
      frames_since_ = 0;
    }
    const rgb_binning bins{16};
    for (index_t y = 0; y < h; ++y) {
      const rgb8* src = frame.row(y);
      for (index_t x = 0; x < w; ++x) {
        skin(y, x) = 1.0f - 2.0f * skin_(src[x]);
        shirt(y, x) = shirt_table_[static_cast<std::size_t>(bins.bin(src[x]))];
      }
    }
  }

 private:
  skin_lookup skin_;
  std::vector<float> shirt_table_;
  int frames_since_ = 0;
};

static_assert(tree_part_cost_policy<colour_part_costs>);

/// The bundle: head source and part costs, each built from the options.
template <colour_head_source Head = isolated_skin_head,
          tree_part_cost_policy Costs = colour_part_costs>
struct tree_sequence_policies {
  template <colour_head_source H>
  using with_head = tree_sequence_policies<H, Costs>;
  template <tree_part_cost_policy C>
  using with_costs = tree_sequence_policies<Head, C>;
  Head head;
  Costs costs;
  explicit tree_sequence_policies(const tree_sequence_estimator_options& o = {})
      : head(detail::policy_from_options<Head>(o)), costs(detail::policy_from_options<Costs>(o)) {}
};

}  // namespace articulate
