#pragma once
// Metropolis-Hastings driver for data-driven MCMC search (thesis Fig. 7.2, eq. 7.2,
// sec. 7.3.5).
//
//   proposal_mixture<Eigen::VectorXd> moves;
//   moves.add("walk", 0.7, gaussian_random_walk{sigma}).add("snap_head", 0.3, snap, {"head"});
//   auto r = metropolis_hastings(x0, log_target, moves, schedule, engine);
//   r.best_state; r.moves[i].accepted;
//
// Each iteration of a schedule step: pick a move allowed in the step's group with
// probability proportional to its weight, propose x' (with log q(x|x') - log q(x'|x)),
// evaluate the log-target, keep x' as the best state if it beats the best seen (Fig. 7.2
// tracks the maximum of the samples, accepted or not), and accept with probability
//     A = min(1, exp((log p(x') - log p(x)) / T + log q(x|x') - log q(x'|x)))   (eq. 7.2)
// (T = options.temperature, 1 in the thesis). Fig. 7.2's pseudo-code prints the accept
// test reversed ("if u < A then X^i = X^{i-1}"); this is the standard rule it means.
//
// NaN: a NaN log-target (or NaN Hastings term) rejects the proposal; it never becomes the
// current or the best state. A NaN initial log-target counts as -inf, so the first
// finite proposal is accepted. -inf (an impossible pose, sec. 7.3's prior) is rejected
// unless the current state is impossible too (then -inf - -inf is NaN: rejected).
//
// The target is called as target(x', changed) when it accepts a change_set (incremental
// evaluation), else target(x'). An incremental target learns what was accepted from the
// observer's mh_step_info (accepted flag), once per iteration.

#include <articulate/core/error.hpp>
#include <articulate/core/execution.hpp>
#include <articulate/core/random.hpp>
#include <articulate/stochastic/observer.hpp>
#include <articulate/stochastic/proposal.hpp>
#include <articulate/stochastic/schedule.hpp>
#include <articulate/stochastic/state.hpp>

#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace articulate {

/// A log-target: double(const State&, const change_set&) or double(const State&).
template <class T, class State>
concept log_target = std::is_invocable_r_v<double, T&, const State&, const change_set&> ||
                     std::is_invocable_r_v<double, T&, const State&>;

struct mh_options {
  /// T of eq. 7.2: divides log-target differences (tempering). Dimensionless, default 1
  /// (eq. 7.2 as printed), range (0, inf); above 1 the chain accepts worse states more
  /// often.
  double temperature = 1.0;
  /// A schedule step ends early once this many consecutive iterations of it have not
  /// raised the best log-target of the run so far: a heuristic for a chain that has
  /// stalled, whose remaining iterations would mostly propose states no better than the
  /// best it keeps (Fig. 7.2 returns the best sample). The chain's current state at the cut
  /// goes on into the next step. Counted from the step's start, so a step runs at least
  /// min(patience, its iterations). Iterations; default 0: every step runs all its
  /// iterations (the thesis's fixed schedule); any value. After a cut, mh_step_info and
  /// move_context count the iterations run, not positions in the schedule.
  std::size_t patience = 0;
};

enum class mh_status {
  ok,               ///< at least one finite log-target was seen
  no_finite_target  ///< every evaluation was -inf or NaN; best_state is the initial state
};

/// Per-move counters: how often each move was proposed, accepted, and gave a
/// new best state.
struct move_statistics {
  std::string name;
  std::size_t proposed = 0;
  std::size_t accepted = 0;
  std::size_t improved_best = 0;
  [[nodiscard]] double acceptance_rate() const noexcept {
    return proposed == 0 ? 0.0 : static_cast<double>(accepted) / static_cast<double>(proposed);
  }
};

/// One iteration, as the observer sees it.
template <class State>
struct mh_step_info {
  std::size_t iteration = 0;  ///< 0-based over the whole run
  std::size_t step = 0;       ///< schedule step index
  std::size_t move = 0;       ///< index of the move in the mixture
  std::string_view move_name;
  bool accepted = false;
  bool improved_best = false;
  double proposed_log_target = 0.0;
  double log_target = 0.0;  ///< of the current state after the decision
  const State& proposed;
  const State& current;  ///< after the decision
};

template <class State>
struct mh_result {
  State state{};  ///< final state of the chain
  double log_target = -std::numeric_limits<double>::infinity();
  State best_state{};  ///< best state seen (initial or any proposal)
  double best_log_target = -std::numeric_limits<double>::infinity();
  std::size_t iterations = 0;
  std::size_t accepted = 0;
  std::size_t evaluations = 0;         ///< target calls, including the initial state
  std::vector<move_statistics> moves;  ///< one per mixture entry, same order
  mh_status status = mh_status::ok;
  [[nodiscard]] double acceptance_rate() const noexcept {
    return iterations == 0 ? 0.0 : static_cast<double>(accepted) / static_cast<double>(iterations);
  }
};

namespace detail {

template <class State, class Target>
double evaluate_log_target(Target& target, const State& x, const change_set& changed) {
  if constexpr (std::is_invocable_r_v<double, Target&, const State&, const change_set&>)
    return static_cast<double>(target(x, changed));
  else
    return static_cast<double>(target(x));
}

struct step_plan {
  const parameter_group* group = nullptr;
  std::vector<std::size_t> moves;  ///< eligible move indices
  std::vector<double> cumulative;  ///< cumulative probabilities
};

template <class State, class Engine>
std::vector<step_plan> plan_schedule(const proposal_mixture<State, Engine>& moves,
                                     const mh_schedule& schedule, const mh_options& options) {
  constexpr const char* where = "articulate::metropolis_hastings";
  require(!moves.empty(), where, "moves", "must hold at least one move", moves.size());
  require(!schedule.steps.empty(), where, "schedule.steps", "must not be empty",
          schedule.steps.size());
  require(std::isfinite(options.temperature) && options.temperature > 0.0, where,
          "options.temperature", "must be finite and > 0", options.temperature);
  for (const auto& g : schedule.groups)
    for (const index_t i : g.parameters)
      require(i >= 0, where, "schedule.groups.parameters", "must be >= 0", i);
  std::vector<step_plan> plans;
  plans.reserve(schedule.steps.size());
  for (const auto& s : schedule.steps) {
    require(s.iterations >= 1, where, "iterations", "of every schedule step must be >= 1",
            s.iterations);
    step_plan plan;
    plan.group = schedule.find_group(s.group);
    require(s.group.empty() || plan.group != nullptr, where, "schedule.steps.group",
            "must name a group of the schedule", s.group);
    double total = 0.0;
    for (std::size_t m = 0; m < moves.size(); ++m) {
      const double p = moves[m].probability;
      require(std::isfinite(p) && p >= 0.0, where, "probability", "must be finite and >= 0", p);
      if (p > 0.0 && moves.applies_to(m, s.group)) {
        total += p;
        plan.moves.push_back(m);
        plan.cumulative.push_back(total);
      }
    }
    require(total > 0.0, where, "moves.probability",
            "of the moves allowed in a schedule step must sum to > 0 (step group)", s.group);
    plans.push_back(std::move(plan));
  }
  return plans;
}

}  // namespace detail

/// Runs the chain from `initial` through every step of `schedule`. Throws
/// articulate::invalid_argument for an empty mixture or schedule, a step with zero
/// iterations or an unknown group, a group index < 0 (or, for a State with size(), not
/// below the initial state's size), a step whose allowed moves' probabilities do not sum
/// to a positive number, or a bad temperature. State is taken from the mixture, so
/// `initial` may be any expression convertible to it. Moves must change nothing outside
/// move_context::group (the shipped gaussian_random_walk does not).
template <stochastic_state State, log_target<State> Target, bit_engine Engine,
          class Observer = no_observer>
[[nodiscard]] mh_result<State> metropolis_hastings(const std::type_identity_t<State>& initial,
                                                   Target&& target,
                                                   const proposal_mixture<State, Engine>& moves,
                                                   const mh_schedule& schedule, Engine& engine,
                                                   const mh_options& options = {},
                                                   Observer&& observer = {}) {
  const auto plans = detail::plan_schedule(moves, schedule, options);
  if constexpr (requires { initial.size(); }) {
    // A state with a size (an Eigen vector): every group index must address it.
    for (const auto& g : schedule.groups)
      for (const index_t i : g.parameters)
        require(i < static_cast<index_t>(initial.size()), "articulate::metropolis_hastings",
                "schedule.groups.parameters", "must be indices into the initial state", i);
  }
  constexpr double minus_inf = -std::numeric_limits<double>::infinity();
  const double inv_t = 1.0 / options.temperature;

  mh_result<State> r;
  r.moves.resize(moves.size());
  for (std::size_t m = 0; m < moves.size(); ++m) r.moves[m].name = moves[m].name;
  r.state = initial;
  r.log_target = detail::evaluate_log_target(target, r.state, change_set::everything());
  if (std::isnan(r.log_target)) r.log_target = minus_inf;
  r.evaluations = 1;
  r.best_state = initial;
  r.best_log_target = r.log_target;

  std::size_t iteration = 0;
  for (std::size_t s = 0; s < plans.size(); ++s) {
    const auto& plan = plans[s];
    const double total = plan.cumulative.back();
    const move_context ctx_base{plan.group, s, 0};
    std::size_t stalled = 0;  // consecutive iterations of this step without a new best
    for (std::size_t it = 0; it < schedule.steps[s].iterations; ++it, ++iteration) {
      if (options.patience != 0 && stalled >= options.patience) break;
      std::size_t pick = 0;
      if (plan.moves.size() > 1) {
        const double u = uniform01(engine) * total;
        while (pick + 1 < plan.moves.size() && u >= plan.cumulative[pick]) ++pick;
      }
      const std::size_t m = plan.moves[pick];
      move_context ctx = ctx_base;
      ctx.iteration = iteration;
      proposal<State> p = moves[m].move(r.state, ctx, engine);
      const double lp = detail::evaluate_log_target(target, std::as_const(p.state), p.changed);
      ++r.evaluations;
      auto& stats = r.moves[m];
      ++stats.proposed;
      const bool improved = lp > r.best_log_target;  // false for NaN
      stalled = improved ? 0 : stalled + 1;
      if (improved) {
        r.best_state = p.state;
        r.best_log_target = lp;
        ++stats.improved_best;
      }
      const double log_alpha = (lp - r.log_target) * inv_t + p.log_hastings;
      bool accept = false;
      if (!std::isnan(lp) && !std::isnan(log_alpha))
        accept = log_alpha >= 0.0 || std::log(uniform01(engine)) < log_alpha;
      if (accept) {
        ++stats.accepted;
        ++r.accepted;
        r.log_target = lp;
      }
      if constexpr (!std::is_same_v<std::remove_cvref_t<Observer>, no_observer>) {
        if (accept) r.state = p.state;
        observer(mh_step_info<State>{iteration, s, m, moves[m].name, accept, improved, lp,
                                     r.log_target, p.state, r.state});
      } else {
        if (accept) r.state = std::move(p.state);
      }
    }
  }
  r.iterations = iteration;
  if (!(r.best_log_target > minus_inf)) r.status = mh_status::no_finite_target;
  return r;
}

/// Result of independent chains: one mh_result per chain and the chain with the best state.
template <class State>
struct mh_chains_result {
  std::vector<mh_result<State>> chains;
  std::size_t best_chain = 0;
  [[nodiscard]] const mh_result<State>& best() const { return chains[best_chain]; }
};

/// Runs one chain per initial state through `exec`. Chain c draws from
/// make_stream(seed, c), seed being one 64-bit draw from `engine`, so the result does not
/// depend on the number of threads. With a threaded policy the target and the moves are
/// called concurrently and must be safe for that. Throws for an empty `initial`.
template <stochastic_state State, log_target<State> Target, bit_engine Engine,
          execution_policy Exec = sequential_execution>
[[nodiscard]] mh_chains_result<State> metropolis_hastings_chains(
    std::span<const State> initial, const Target& target,
    const proposal_mixture<State, random_engine>& moves, const mh_schedule& schedule,
    Engine& engine, const Exec& exec = {}, const mh_options& options = {}) {
  require(!initial.empty(), "articulate::metropolis_hastings_chains", "initial",
          "must hold at least one state", initial.size());
  (void)detail::plan_schedule(moves, schedule, options);  // throw here, not in a worker
  const std::uint64_t seed = random_bits64(engine);
  mh_chains_result<State> out;
  out.chains.resize(initial.size());
  exec.for_each_index(initial.size(), [&](std::size_t c) {
    random_engine stream = make_stream(seed, c);
    out.chains[c] = metropolis_hastings(initial[c], target, moves, schedule, stream, options);
  });
  for (std::size_t c = 1; c < out.chains.size(); ++c)
    if (out.chains[c].best_log_target > out.chains[out.best_chain].best_log_target)
      out.best_chain = c;
  return out;
}

}  // namespace articulate
