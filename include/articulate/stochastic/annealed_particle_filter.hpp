#pragma once
// Annealed particle filter (thesis sec. 6.2 and Fig. 6.3, after Deutscher, Blake and
// Reid 2000): a stochastic optimiser that perturbs a particle set, weights it by a
// sharpened objective Psi^beta, resamples, and raises beta layer by layer until the
// particles gather on the global optimum.
//
//   annealed_particle_filter apf{.log_objective = f, .perturb = gaussian_perturbation{s}};
//   auto r = apf.run(initial_particles, engine);   // r.best_state, r.particles
// or, on a compiler without C++20 aggregate deduction (Clang before 17),
//   auto apf = make_annealed_particle_filter(f, gaussian_perturbation{s});
//
// Each layer m = 0 .. layers-1 does, in the order of Fig. 6.3:
//   1. perturb every particle (noise shrinking with m),
//   2. evaluate log Psi for every particle (a NaN counts as -inf: weight 0),
//   3. pick beta_m with the schedule, weight w_k = exp(beta_m (log Psi_k - max)),
//   4. keep the best particle seen in any layer, resample N particles,
//   5. call the observer, then the stopping rule.
// Steps 1-2 run through an execution policy. Particle slot k perturbs with its own
// stream make_stream(seed, k), where seed is one 64-bit draw from the caller's engine,
// and resampling uses the caller's engine on the calling thread, so the result is the
// same for any number of threads. The objective must then be safe to call concurrently.
//
// Warm start and restarts (sec. 6.3.3): run() takes any particle set, so a tracker
// passes the previous frame's result.particles, or the predefined postures every
// `period` frames (see restart.hpp).

#include <articulate/core/error.hpp>
#include <articulate/core/execution.hpp>
#include <articulate/core/random.hpp>
#include <articulate/stochastic/annealing_schedule.hpp>
#include <articulate/stochastic/observer.hpp>
#include <articulate/stochastic/perturbation.hpp>
#include <articulate/stochastic/resampling.hpp>
#include <articulate/stochastic/state.hpp>
#include <articulate/stochastic/stopping_rule.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <type_traits>
#include <utility>
#include <vector>

namespace articulate {

struct apf_options {
  /// Layer budget M: layers, default 10, range >= 1 (run() throws for 0); a stopping
  /// rule may end the run earlier. Deutscher, Blake and Reid (2000) anneal over 10
  /// layers; the thesis (sec. 6.2) keeps their scheme.
  std::size_t layers = 10;
};

enum class apf_status {
  ok,               ///< all requested layers ran (or the stopping rule ended the run)
  no_valid_weights  ///< a layer had no finite log-objective; the run stopped there
};

/// One layer, as the observer sees it.
template <class State>
struct apf_layer_info {
  std::size_t layer = 0;
  double beta = 0.0;
  double survival_rate = 0.0;             ///< effective sample ratio of this layer's weights
  double best_log_objective = 0.0;        ///< best value seen so far
  std::span<const State> perturbed;       ///< the weighted (pre-resampling) set
  std::span<const double> log_objective;  ///< log Psi of `perturbed`
  std::span<const State> resampled;       ///< the set the next layer starts from
};

template <class State>
struct apf_result {
  std::vector<State> particles;       ///< final resampled set (warm start for the next frame)
  std::vector<double> log_objective;  ///< log Psi of each final particle
  State best_state{};                 ///< best particle evaluated in any layer
  double best_log_objective = -std::numeric_limits<double>::infinity();
  std::size_t layers = 0;              ///< layers run
  std::size_t evaluations = 0;         ///< objective calls
  std::vector<double> betas;           ///< beta of each layer run
  std::vector<double> survival_rates;  ///< survival rate of each layer run
  apf_status status = apf_status::ok;
};

/// The APF with its policies. Aggregate: set what you need by designated initialiser.
template <class LogObjective, class Perturb, class Schedule = survival_rate_schedule,
          class Resampler = systematic_resampler, class Stop = run_all_layers>
struct annealed_particle_filter {
  LogObjective log_objective;  ///< State -> double (log Psi; larger is better)
  Perturb perturb;             ///< (State&, perturbation_context, random_engine&)
  Schedule schedule{};         ///< beta per layer
  Resampler resample{};        ///< ancestors from weights
  Stop stop{};                 ///< early stopping on the resampled set
  apf_options options{};

  /// Runs the filter from `particles` (the initial set; its size is the particle count).
  /// Throws articulate::invalid_argument for an empty set, options.layers == 0, or (with a
  /// perturbation that validates a dimension) particles of different sizes.
  template <stochastic_state State, bit_engine Engine, execution_policy Exec = sequential_execution,
            class Observer = no_observer>
  [[nodiscard]] apf_result<State> run(std::vector<State> particles, Engine& engine,
                                      const Exec& exec = {}, Observer&& observer = {}) const {
    static_assert(std::is_invocable_r_v<double, const LogObjective&, const State&>,
                  "log_objective must be callable as double(const State&)");
    static_assert(perturbation<Perturb, State>,
                  "perturb must be callable as (State&, perturbation_context, random_engine&)");
    static_assert(annealing_schedule<Schedule>);
    static_assert(resampler<Resampler>);
    static_assert(stopping_rule<Stop, State>);
    constexpr const char* where = "articulate::annealed_particle_filter::run";
    require(!particles.empty(), where, "particles", "must not be empty", particles.size());
    require(options.layers >= 1, where, "options.layers", "must be >= 1", options.layers);
    if constexpr (requires { perturb.validate(particles.front().size()); }) {
      // Every particle, not only the first: the perturbation indexes each by its sigma.
      for (const auto& particle : particles)
        require(particle.size() == particles.front().size(), where, "particles",
                "must all have the first particle's dimension", particle.size());
      perturb.validate(particles.front().size());
    }

    const std::size_t n = particles.size();
    const std::uint64_t seed = random_bits64(engine);
    std::vector<random_engine> streams;
    streams.reserve(n);
    for (std::size_t k = 0; k < n; ++k) streams.push_back(make_stream(seed, k));

    apf_result<State> result;
    result.best_state = particles.front();
    std::vector<double> values(n), weights(n);
    std::vector<std::size_t> ancestors(n);
    std::vector<State> next(n);
    double beta = 0.0;

    for (std::size_t layer = 0; layer < options.layers; ++layer) {
      const perturbation_context pctx{layer, options.layers};
      exec.for_each_index(n, [&](std::size_t k) {
        perturb(particles[k], pctx, streams[k]);
        const double v = static_cast<double>(log_objective(std::as_const(particles[k])));
        values[k] = std::isnan(v) ? -std::numeric_limits<double>::infinity() : v;
      });
      result.evaluations += n;

      double top = -std::numeric_limits<double>::infinity();
      std::size_t arg_top = 0;
      for (std::size_t k = 0; k < n; ++k)
        if (values[k] > top) top = values[k], arg_top = k;
      if (!(top > -std::numeric_limits<double>::infinity())) {
        result.status = apf_status::no_valid_weights;
        break;
      }
      if (top > result.best_log_objective) {
        result.best_log_objective = top;
        result.best_state = particles[arg_top];
      }
      if (top == std::numeric_limits<double>::infinity()) {
        // Psi = +inf somewhere: those particles take all the weight.
        for (std::size_t k = 0; k < n; ++k) weights[k] = values[k] == top ? 1.0 : 0.0;
      } else {
        beta = static_cast<double>(schedule(annealing_context{layer, options.layers, beta},
                                            std::span<const double>(values)));
        for (std::size_t k = 0; k < n; ++k)  // -inf stays 0 even at beta = 0 (0 * inf is NaN)
          weights[k] = values[k] == -std::numeric_limits<double>::infinity()
                           ? 0.0
                           : std::exp(beta * (values[k] - top));
      }
      result.betas.push_back(beta);
      result.survival_rates.push_back(survival_rate(values, beta));

      resample(std::span<const double>(weights), std::span<std::size_t>(ancestors), engine);
      for (std::size_t k = 0; k < n; ++k) next[k] = particles[ancestors[k]];
      for (std::size_t k = 0; k < n; ++k) weights[k] = values[ancestors[k]];  // reuse as buffer
      result.layers = layer + 1;
      observer(apf_layer_info<State>{layer, beta, result.survival_rates.back(),
                                     result.best_log_objective, std::span<const State>(particles),
                                     std::span<const double>(values),
                                     std::span<const State>(next)});
      std::swap(particles, next);
      std::swap(values, weights);
      if (stop(std::span<const State>(particles))) break;
    }
    result.particles = std::move(particles);
    result.log_objective = std::move(values);  // matches `particles` on every exit path
    return result;
  }
};

/// The filter from its two required policies and its options, the other policies defaulted
/// or given: annealed_particle_filter without spelling its template arguments. Equivalent
/// to the designated-initialiser form `annealed_particle_filter{.log_objective = f,
/// .perturb = p, .options = o}`, whose class template argument deduction needs a compiler
/// with C++20 aggregate deduction (GCC 11, Clang 17 or later); this works on any C++20
/// compiler.
template <class LogObjective, class Perturb, class Schedule = survival_rate_schedule,
          class Resampler = systematic_resampler, class Stop = run_all_layers>
[[nodiscard]] annealed_particle_filter<LogObjective, Perturb, Schedule, Resampler, Stop>
make_annealed_particle_filter(LogObjective log_objective, Perturb perturb,
                              const apf_options& options = {}, Schedule schedule = {},
                              Resampler resample = {}, Stop stop = {}) {
  return {std::move(log_objective), std::move(perturb), std::move(schedule),
          std::move(resample),      std::move(stop),    options};
}

}  // namespace articulate
