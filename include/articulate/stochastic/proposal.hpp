#pragma once
// Proposals for the Metropolis-Hastings driver (thesis Fig. 7.2 and eq. 7.2).
//
// A move maps the current state x to a proposal x' and reports
//     log_hastings = log q(x | x') - log q(x' | x),
// the log of the proposal-density ratio in eq. 7.2, so asymmetric and data-driven moves
// (snap to a detected head or forearm, sec. 7.3.4) keep the chain's target correct. A
// symmetric move (a Gaussian random walk) reports 0. A deterministic jump has no density:
// report the term of the move it is paired with (the thesis snaps, then adds Gaussian
// noise) or 0 and accept that the chain then optimises rather than samples, which is how
// Fig. 7.2 uses it (it keeps the best state seen).
//
// A move may also say which parameters it changed (change_set), so an expensive target
// (render + score, ch. 7) can re-evaluate incrementally; it is a 64-bit mask, cheap to
// build and to test, and "everything" by default.
//
// Moves are grouped into a proposal_mixture: named moves with probabilities, each
// optionally restricted to some parameter groups of the schedule (schedule.hpp). Choosing
// a move at random with state-independent probabilities and then applying that move's own
// Hastings term is a mixture of valid MH kernels, so the mixture is valid too.

#include <articulate/core/coordinates.hpp>
#include <articulate/core/error.hpp>
#include <articulate/core/random.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace articulate {

/// Which parameters a proposal may have changed: bit min(i, 63) stands for parameter i
/// (parameters 63 and up share the last bit, so the mask stays one word).
struct change_set {
  std::uint64_t bits = ~std::uint64_t{0};

  [[nodiscard]] static constexpr change_set everything() noexcept { return {}; }
  [[nodiscard]] static constexpr change_set nothing() noexcept { return change_set{0}; }
  [[nodiscard]] static constexpr std::uint64_t bit(index_t i) noexcept {
    return std::uint64_t{1} << (i >= 0 && i < 63 ? i : 63);
  }
  template <class Range>
  [[nodiscard]] static constexpr change_set of(const Range& parameters) noexcept {
    change_set c = nothing();
    for (const auto i : parameters) c.add(static_cast<index_t>(i));
    return c;
  }
  [[nodiscard]] static constexpr change_set of(std::initializer_list<index_t> parameters) noexcept {
    change_set c = nothing();
    for (const auto i : parameters) c.add(i);
    return c;
  }
  constexpr void add(index_t i) noexcept { bits |= bit(i); }
  [[nodiscard]] constexpr bool may_have_changed(index_t i) const noexcept {
    return (bits & bit(i)) != 0;
  }
  [[nodiscard]] constexpr bool is_everything() const noexcept { return bits == ~std::uint64_t{0}; }
  friend constexpr bool operator==(const change_set&, const change_set&) = default;
};

/// A named set of parameter indices (sec. 7.3.5: head/torso/shoulders, left arm, right
/// arm). What an index means is up to the state and its moves.
struct parameter_group {
  std::string name;
  std::vector<index_t> parameters;
  [[nodiscard]] change_set mask() const noexcept { return change_set::of(parameters); }
};

/// What the driver tells a move about the current iteration.
struct move_context {
  const parameter_group* group = nullptr;  ///< active group; nullptr = all parameters
  std::size_t step = 0;                    ///< index of the schedule step
  std::size_t iteration = 0;               ///< iteration count over the whole run
};

/// A proposed state with its log Hastings term and the parameters it changed.
template <class State>
struct proposal {
  State state;
  double log_hastings = 0.0;  ///< log q(x | x') - log q(x' | x); 0 for symmetric moves
  change_set changed{};       ///< default: everything may have changed
};

/// A move: proposal<State> m(const State& current, const move_context&, Engine&).
template <class M, class State, class Engine = random_engine>
concept mh_move = requires(M& m, const State& x, const move_context& c, Engine& g) {
  { m(x, c, g) } -> std::convertible_to<proposal<State>>;
};

/// Named moves with probabilities, each optionally restricted to named groups.
template <class State, class Engine = random_engine>
class proposal_mixture {
 public:
  using move_function = std::function<proposal<State>(const State&, const move_context&, Engine&)>;

  struct entry {
    std::string name;
    double probability = 0.0;         ///< relative weight (need not sum to 1)
    std::vector<std::string> groups;  ///< groups it may run in; empty = any group
    move_function move;
  };

  /// Adds a move; throws unless `probability` is finite and >= 0.
  template <mh_move<State, Engine> Move>
  proposal_mixture& add(std::string name, double probability, Move move,
                        std::vector<std::string> groups = {}) {
    require(std::isfinite(probability) && probability >= 0.0, "articulate::proposal_mixture::add",
            "probability", "must be finite and >= 0", probability);
    entries_.push_back(
        entry{std::move(name), probability, std::move(groups), move_function(std::move(move))});
    return *this;
  }

  [[nodiscard]] std::size_t size() const noexcept { return entries_.size(); }
  [[nodiscard]] bool empty() const noexcept { return entries_.empty(); }
  [[nodiscard]] const entry& operator[](std::size_t i) const { return entries_[i]; }
  [[nodiscard]] std::span<const entry> entries() const noexcept { return entries_; }

  /// True when move i may run in a step on group `group` ("" = the all-parameter step).
  [[nodiscard]] bool applies_to(std::size_t i, const std::string& group) const {
    const auto& g = entries_[i].groups;
    return g.empty() || std::find(g.begin(), g.end(), group) != g.end();
  }

 private:
  std::vector<entry> entries_;
};

/// Gaussian random walk on the active group of an Eigen vector state (symmetric:
/// log_hastings = 0): x'_i = x_i + N(0, sigma_i^2) for i in the group, all i without one.
/// `sigma` holds one value per parameter, or a single value for all; the group's
/// indices must lie in [0, x.size()). Throws articulate::invalid_argument otherwise
/// (checked per call: a few comparisons beside the target's evaluation).
struct gaussian_random_walk {
  Eigen::VectorXd sigma;

  template <bit_engine G>
  proposal<Eigen::VectorXd> operator()(const Eigen::VectorXd& x, const move_context& ctx,
                                       G& engine) const {
    constexpr const char* where = "articulate::gaussian_random_walk";
    require(sigma.size() == 1 || sigma.size() == x.size(), where, "sigma",
            "must hold one value or one per parameter of the state", sigma.size());
    if (ctx.group != nullptr)
      for (const index_t i : ctx.group->parameters)
        require(i >= 0 && i < x.size(), where, "group.parameters", "must be indices into the state",
                i);
    proposal<Eigen::VectorXd> p{x, 0.0, change_set::nothing()};
    auto step = [&](index_t i) {
      const double s = sigma.size() == 1 ? sigma[0] : sigma[i];
      p.state[i] += s * normal(engine);
      p.changed.add(i);
    };
    if (ctx.group != nullptr) {
      for (const index_t i : ctx.group->parameters) step(i);
    } else {
      for (index_t i = 0; i < x.size(); ++i) step(i);
    }
    return p;
  }
};

static_assert(mh_move<gaussian_random_walk, Eigen::VectorXd>);
static_assert(!mh_move<int, Eigen::VectorXd>);

}  // namespace articulate
