#pragma once
// The likelihood and move-set policies of the chapter-7 range tracker
// (estimators/range_tracker.hpp), and the default likelihood policy (eq. 7.3-7.9).

#include <articulate/core/camera.hpp>
#include <articulate/core/coordinates.hpp>
#include <articulate/core/image.hpp>
#include <articulate/core/random.hpp>
#include <articulate/estimators/range_moves.hpp>
#include <articulate/estimators/range_tracker_options.hpp>
#include <articulate/render/pixel_likelihood.hpp>
#include <articulate/render/range_likelihood.hpp>
#include <articulate/stochastic/proposal.hpp>

#include <Eigen/Core>

#include <memory>
#include <type_traits>

namespace articulate {

/// The likelihood policy of range_tracker: f(depth, camera, max_depth, row_step) returns
/// the frame's pixel_likelihood (render/pixel_likelihood.hpp) for `depth` (metres, 0/NaN =
/// none; `camera`'s size) with D_max = max_depth, the tracker's per-frame foreground
/// threshold, over every row_step-th row: it scores renderings from
/// camera.sampled_rows(row_step) (range_tracker_options::likelihood_row_step).
template <class F>
concept range_likelihood_policy =
    std::is_invocable_v<const F&, image_view<const float>, const pinhole_camera&, double, index_t> &&
    pixel_likelihood<std::invoke_result_t<const F&, image_view<const float>, const pinhole_camera&, double, index_t>>;

/// The default likelihood policy: eq. 7.3-7.9 (range_likelihood) with these options and
/// the frame's D_max.
struct range_likelihood_default {
  range_likelihood_options options = range_tracker_likelihood_defaults();
  [[nodiscard]] range_likelihood operator()(image_view<const float> depth, const pinhole_camera& camera,
                                            double max_depth, index_t row_step) const {
    range_likelihood_options o = options;
    o.max_depth = max_depth;
    range_likelihood l(o);
    l.set_frame(depth, camera, row_step);
    return l;
  }
};

/// The move-set policy of range_tracker: m.add_moves(mixture, data) adds the frame's
/// moves (mh_move functors, stochastic/proposal.hpp) to a proposal_mixture over the
/// 25-number body vector, reading the frame's detections from `data`.
template <class M>
concept range_move_policy =
    requires(const M& m, proposal_mixture<Eigen::VectorXd, random_engine>& mixture,
             const std::shared_ptr<const range_move_data>& data) { m.add_moves(mixture, data); };

}  // namespace articulate
