#pragma once
// The policies of the chapter-3 forearm tracker (estimators/forearm_tracker.hpp).
//
// Head source (sec. 3.2.1: the face is found first; its box anchors the arm model and
// trains the skin model): a colour_head_source (detect/colour_head_source.hpp: given_head,
// isolated_skin_head, the default, skin_blob_head or colour_head_finder_source).
//
// Detector (sec. 3.2.2): called for an arm to (re-)detect as
//   colour_forearm_detection detect(const colour_features&, const rect& head, arm_side)
//  - colour_forearm_detector: detect_colour_forearm with the tracker's feature options.
//
// The bundle forearm_tracker_policies<Head, Detector> builds each policy from the options
// (estimators/detail/policy_from_options.hpp).

#include <articulate/detect/colour_forearm.hpp>
#include <articulate/detect/colour_head_source.hpp>
#include <articulate/estimators/detail/policy_from_options.hpp>
#include <articulate/estimators/forearm_tracker_options.hpp>

#include <concepts>
#include <utility>

namespace articulate {

template <class D>
concept forearm_detector_policy =
    requires(const D& d, const colour_features& f, const rect& head, arm_side side) {
      { d(f, head, side) } -> std::convertible_to<colour_forearm_detection>;
    };

/// The eq. 3.2 detector with the tracker's feature options.
struct colour_forearm_detector {
  colour_forearm_options options{};
  colour_forearm_detector() = default;
  explicit colour_forearm_detector(const forearm_tracker_options& o) : options(o.features) {}
  [[nodiscard]] colour_forearm_detection operator()(const colour_features& f, const rect& head,
                                                    arm_side side) const {
    return detect_colour_forearm(f, head, side, options);
  }
};

static_assert(forearm_detector_policy<colour_forearm_detector>);
static_assert(!forearm_detector_policy<given_head>);

/// The policy bundle: forearm_tracker<forearm_tracker_policies<given_head>> takes the
/// head from the caller.
template <colour_head_source Head = isolated_skin_head,
          forearm_detector_policy Detector = colour_forearm_detector>
struct forearm_tracker_policies {
  template <colour_head_source H>
  using with_head = forearm_tracker_policies<H, Detector>;
  template <forearm_detector_policy D>
  using with_detector = forearm_tracker_policies<Head, D>;

  Head head;
  Detector detector;

  explicit forearm_tracker_policies(const forearm_tracker_options& o = {})
      : head(detail::policy_from_options<Head>(o)),
        detector(detail::policy_from_options<Detector>(o)) {}
  forearm_tracker_policies(Head h, Detector d) : head(std::move(h)), detector(std::move(d)) {}
};

}  // namespace articulate
