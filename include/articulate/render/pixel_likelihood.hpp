#pragma once
// The likelihood policy of the incremental evaluator: an energy (negative log of
// p_obs, eq. 7.3) that is a sum of per-pixel terms, so a change confined to a
// rectangle changes the sum by that rectangle's contribution only.
//
// terms_type must add and subtract *exactly* (integers or fixed point): the evaluator
// keeps a running total, and "total - old region + new region" must equal a fresh full
// sum bit for bit, whatever the order of the updates.

#include <articulate/core/image.hpp>
#include <articulate/core/rect.hpp>
#include <articulate/render/row_spans.hpp>

#include <concepts>

namespace articulate {

/// L scores a rendered depth buffer (camera-sized, no_model_depth where nothing is
/// drawn) against its current observed frame:
///  - l.empty_terms(): the terms of a buffer with nothing drawn;
///  - l.score_delta(rendered, region): the sum over `region` of (pixel terms of the
///    rendered depth) - (pixel terms with nothing drawn); 0 where nothing is drawn;
///  - l.energy(terms): the energy lambda . phi (lower is better);
///  - l.width(), l.height(): the frame size.
template <class L>
concept pixel_likelihood = requires(const L& l, const typename L::terms_type& t,
                                    image_view<const float> rendered, const rect& region) {
  { l.empty_terms() } -> std::same_as<typename L::terms_type>;
  { l.score_delta(rendered, region) } -> std::same_as<typename L::terms_type>;
  { l.energy(t) } -> std::convertible_to<double>;
  { t + t } -> std::same_as<typename L::terms_type>;
  { t - t } -> std::same_as<typename L::terms_type>;
  { t == t } -> std::convertible_to<bool>;
  { l.width() } -> std::convertible_to<index_t>;
  { l.height() } -> std::convertible_to<index_t>;
};

/// Optional refinement: L can keep the per-pixel terms of a rendering (for the
/// evaluator's committed one), so a change is scored from the new pixels alone:
///  - l.make_pixel_terms(): frame-sized per-pixel terms of an empty rendering;
///  - l.store_terms(rendered, region, terms): score_delta(rendered, region), writing
///    each pixel's terms over the region into `terms`;
///  - l.score_change(terms, after, region): score_delta(after, region) minus the sum
///    of the stored `terms` over the region.
/// region is a rect or a row_spans.
template <class L>
concept cached_pixel_likelihood =
    pixel_likelihood<L> &&
    requires(const L& l, typename L::pixel_terms& terms, const typename L::pixel_terms& stored,
             image_view<const float> rendered, const rect& box, const row_spans& spans) {
      { l.make_pixel_terms() } -> std::same_as<typename L::pixel_terms>;
      { l.store_terms(rendered, box, terms) } -> std::same_as<typename L::terms_type>;
      { l.store_terms(rendered, spans, terms) } -> std::same_as<typename L::terms_type>;
      { l.score_change(stored, rendered, box) } -> std::same_as<typename L::terms_type>;
      { l.score_change(stored, rendered, spans) } -> std::same_as<typename L::terms_type>;
    };

}  // namespace articulate
