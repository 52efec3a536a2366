#pragma once
// The policies of the chapter-7 range tracker (estimators/range_tracker.hpp): their
// concepts, the rule that builds them from range_tracker_options, the defaults, and
// range_tracker_policies, the one bundle range_tracker<Policies> takes.
//
// A bundle names four policies, each defaulted to the thesis's choice:
//   Renderer    depth_renderer (render/depth_renderer.hpp)   cylinder_renderer (sec. 7.2)
//   Prior       pose_prior_policy (body/pose_prior.hpp)      pose_prior (eq. 7.10-7.11)
//   Likelihood  range_likelihood_policy (below)              range_likelihood_default (eq. 7.3-7.9)
//   Moves       range_move_policy (below)                    range_default_moves (sec. 7.3.4)
// Swapping one of them takes one line:
//   using my_policies = range_tracker_policies<>::with_likelihood<my_likelihood>;
//   range_tracker<my_policies> tracker(camera, options);
// The execution policy is not part of the bundle: as everywhere in the library it is an
// argument of the call that runs the work, range_tracker::track(depth, exec).
//
// Construction rule (the same for all four): the tracker builds policy P from its options
// as range_policy_traits<P>::from(options), which unless specialised is
//   P(options)  when P has a constructor from const range_tracker_options& (where it reads
//               its own member of the options), else
//   P{}         when P is stateless (an empty class): it has no numbers to lose.
// A type with state and neither a constructor from the options nor a specialisation of
// range_policy_traits (for a type that cannot be changed) fails range_policy_buildable at
// compile time: no option is dropped silently.
// A policy whose state is known only at run time is handed over built:
//   range_tracker<my_policies> tracker(camera, options, my_policies::from(options, my_prior{v}));
// builds every other policy of the bundle by the rule.

#include <articulate/body/pose_prior.hpp>
#include <articulate/core/camera.hpp>
#include <articulate/core/coordinates.hpp>
#include <articulate/core/image.hpp>
#include <articulate/core/random.hpp>
#include <articulate/estimators/range_moves.hpp>
#include <articulate/estimators/range_tracker_options.hpp>
#include <articulate/render/cylinder_renderer.hpp>
#include <articulate/render/depth_renderer.hpp>
#include <articulate/render/pixel_likelihood.hpp>
#include <articulate/render/range_likelihood.hpp>
#include <articulate/stochastic/proposal.hpp>

#include <Eigen/Core>

#include <concepts>
#include <memory>
#include <type_traits>
#include <utility>

namespace articulate {

/// The likelihood policy: f(depth, camera, max_depth, row_step) returns the frame's
/// pixel_likelihood (render/pixel_likelihood.hpp).
///  - depth: the frame in metres (0 or NaN = no measurement), `camera`'s size, with the
///    lower body already cut away (lower_body_cut.hpp).
///  - max_depth: D_max of eq. 7.5, metres, > 0: the frame's foreground threshold.
///  - row_step: >= 1; the likelihood scores renderings from camera.sampled_rows(row_step)
///    (range_tracker_options::likelihood_row_step).
template <class F>
concept range_likelihood_policy =
    std::is_invocable_v<const F&, image_view<const float>, const pinhole_camera&, double,
                        index_t> &&
    pixel_likelihood<std::invoke_result_t<const F&, image_view<const float>, const pinhole_camera&,
                                          double, index_t>>;

/// The move-set policy: m.add_moves(mixture, data) adds the frame's moves (mh_move
/// functors, stochastic/proposal.hpp) on the 25-number body vector to `mixture`, reading
/// the frame's detections from `data`. Called once per schedule phase and chain; must be
/// safe to call concurrently (const).
template <class M>
concept range_move_policy =
    requires(const M& m, proposal_mixture<Eigen::VectorXd, random_engine>& mixture,
             const std::shared_ptr<const range_move_data>& data) { m.add_moves(mixture, data); };

/// How the tracker builds policy P from its options (see the header comment). Specialise
/// it for a policy type that cannot be given a constructor from range_tracker_options.
template <class P>
struct range_policy_traits {
  [[nodiscard]] static P from(const range_tracker_options& options)
    requires std::constructible_from<P, const range_tracker_options&> ||
             (std::is_empty_v<P> && std::default_initializable<P>)
  {
    if constexpr (std::constructible_from<P, const range_tracker_options&>) {
      return P(options);
    } else {
      (void)options;
      return P{};
    }
  }
};

/// cylinder_renderer: range_tracker_options holds no renderer options; the near plane and
/// the shoulder cap keep their defaults (range_tracker_policies::from(options, renderer)
/// takes one built with others, e.g. shoulder_cap = 0 for the thesis's joint-to-joint
/// upper arms).
template <>
struct range_policy_traits<cylinder_renderer> {
  [[nodiscard]] static cylinder_renderer from(const range_tracker_options&) { return {}; }
};

/// pose_prior (eq. 7.10-7.11) from options.shape and options.prior.
template <>
struct range_policy_traits<pose_prior> {
  [[nodiscard]] static pose_prior from(const range_tracker_options& o) {
    return pose_prior(o.shape, o.prior);
  }
};

/// range_default_moves (sec. 7.3.4) from options.move_probabilities.
template <>
struct range_policy_traits<range_default_moves> {
  [[nodiscard]] static range_default_moves from(const range_tracker_options& o) {
    return range_default_moves{o.move_probabilities};
  }
};

/// P can be built from the options by the rule above.
template <class P>
concept range_policy_buildable = requires(const range_tracker_options& o) {
  { range_policy_traits<P>::from(o) } -> std::same_as<P>;
};

/// The default likelihood policy: eq. 7.3-7.9 (range_likelihood) with `options` and the
/// frame's D_max. Built from range_tracker_options::likelihood.
struct range_likelihood_default {
  /// The weights and thresholds of eq. 7.3-7.9; max_depth is replaced by each frame's.
  range_likelihood_options options = range_tracker_likelihood_defaults();

  range_likelihood_default() = default;
  explicit range_likelihood_default(const range_likelihood_options& likelihood)
      : options(likelihood) {}
  explicit range_likelihood_default(const range_tracker_options& o) : options(o.likelihood) {}

  [[nodiscard]] range_likelihood operator()(image_view<const float> depth,
                                            const pinhole_camera& camera, double max_depth,
                                            index_t row_step) const {
    range_likelihood_options o = options;
    o.max_depth = max_depth;
    range_likelihood l(o);
    l.set_frame(depth, camera, row_step);
    return l;
  }
};

template <depth_renderer Renderer = cylinder_renderer, pose_prior_policy Prior = pose_prior,
          range_likelihood_policy Likelihood = range_likelihood_default,
          range_move_policy Moves = range_default_moves>
struct range_tracker_policies;

namespace detail {
template <class T, class... Given>
inline constexpr std::size_t given_count =
    (std::size_t{0} + ... + std::is_same_v<std::remove_cvref_t<Given>, T>);

template <class T, class U>
T* if_same(U& u) noexcept {
  if constexpr (std::is_same_v<T, U>)
    return &u;
  else
    return nullptr;
}

/// The object of type T among `given` (the caller's own copies), moved; else T built by
/// the rule.
template <class T, class... Given>
T given_or_built(const range_tracker_options& o, Given&... given) {
  if constexpr (given_count<T, Given...> == 0) {
    static_assert(range_policy_buildable<T>,
                  "this policy has no constructor from const range_tracker_options& and no "
                  "range_policy_traits specialisation: pass it built, or give it one");
    return range_policy_traits<T>::from(o);
  } else {
    (void)o;
    T* found = nullptr;
    ((found = found != nullptr ? found : if_same<T>(given)), ...);
    return T(std::move(*found));
  }
}
}  // namespace detail

/// The range tracker's policy bundle: four policy types and one object of each.
///  - with_renderer<R>, with_prior<P>, with_likelihood<L>, with_moves<M>: the bundle with
///    one policy swapped, the others kept.
///  - range_tracker_policies(options): every policy built by the rule of the header
///    comment (requires range_policy_buildable of all four).
///  - from(options, given...): the given policy objects (each of a different policy
///    type of the bundle) used as they are, the others built by the rule.
///  - range_tracker_policies(renderer, prior, likelihood, moves): all four given.
template <depth_renderer Renderer, pose_prior_policy Prior, range_likelihood_policy Likelihood,
          range_move_policy Moves>
struct range_tracker_policies {
  using renderer_policy = Renderer;
  using prior_policy = Prior;
  using likelihood_policy = Likelihood;
  using move_policy = Moves;

  template <depth_renderer R>
  using with_renderer = range_tracker_policies<R, Prior, Likelihood, Moves>;
  template <pose_prior_policy P>
  using with_prior = range_tracker_policies<Renderer, P, Likelihood, Moves>;
  template <range_likelihood_policy L>
  using with_likelihood = range_tracker_policies<Renderer, Prior, L, Moves>;
  template <range_move_policy M>
  using with_moves = range_tracker_policies<Renderer, Prior, Likelihood, M>;

  Renderer renderer;
  Prior prior;
  Likelihood likelihood;
  Moves moves;

  range_tracker_policies(Renderer r, Prior p, Likelihood l, Moves m)
      : renderer(std::move(r)),
        prior(std::move(p)),
        likelihood(std::move(l)),
        moves(std::move(m)) {}

  explicit range_tracker_policies(const range_tracker_options& o)
    requires range_policy_buildable<Renderer> && range_policy_buildable<Prior> &&
             range_policy_buildable<Likelihood> && range_policy_buildable<Moves>
      : range_tracker_policies(
            range_policy_traits<Renderer>::from(o), range_policy_traits<Prior>::from(o),
            range_policy_traits<Likelihood>::from(o), range_policy_traits<Moves>::from(o)) {}

  template <class... Given>
  [[nodiscard]] static range_tracker_policies from(const range_tracker_options& o, Given... given) {
    static_assert(((detail::given_count<Given, Renderer, Prior, Likelihood, Moves> == 1) && ...),
                  "each given object must be of exactly one of the bundle's policy types");
    static_assert(((detail::given_count<Given, Given...> == 1) && ...),
                  "at most one object of each policy type");
    return range_tracker_policies(detail::given_or_built<Renderer>(o, given...),
                                  detail::given_or_built<Prior>(o, given...),
                                  detail::given_or_built<Likelihood>(o, given...),
                                  detail::given_or_built<Moves>(o, given...));
  }
};

/// What range_tracker requires of its Policies: the four policy types and objects of a
/// range_tracker_policies.
template <class B>
concept range_tracker_policy_bundle =
    depth_renderer<typename B::renderer_policy> && pose_prior_policy<typename B::prior_policy> &&
    range_likelihood_policy<typename B::likelihood_policy> &&
    range_move_policy<typename B::move_policy> && requires(const B& b) {
      { b.renderer } -> std::convertible_to<const typename B::renderer_policy&>;
      { b.prior } -> std::convertible_to<const typename B::prior_policy&>;
      { b.likelihood } -> std::convertible_to<const typename B::likelihood_policy&>;
      { b.moves } -> std::convertible_to<const typename B::move_policy&>;
    };

static_assert(range_tracker_policy_bundle<range_tracker_policies<>>);
static_assert(range_policy_buildable<flat_pose_prior>);  // stateless
static_assert(std::constructible_from<range_tracker_policies<>, const range_tracker_options&>);

}  // namespace articulate
