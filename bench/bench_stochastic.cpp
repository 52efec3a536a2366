// Stochastic drivers: overhead per MH step and per APF particle-layer with a trivial
// target, to show that the drivers cost nothing next to a likelihood evaluation (the
// range tracker's render + score is ~10 us), and the 11-D APF on Rastrigin as a whole run.
#include <articulate/core/random.hpp>
#include <articulate/stochastic/annealed_particle_filter.hpp>
#include <articulate/stochastic/metropolis_hastings.hpp>

#include <benchmark/benchmark.h>

#include <Eigen/Core>

#include <cmath>
#include <numbers>
#include <vector>

using namespace articulate;
using Eigen::VectorXd;

namespace {
// Trivial target: one multiply-add per coordinate.
double trivial_log_target(const VectorXd& x) { return -x.squaredNorm(); }

std::vector<VectorXd> start_set(std::size_t n, Eigen::Index dims) {
  random_engine g(1);
  std::vector<VectorXd> p(n, VectorXd(dims));
  for (auto& x : p)
    for (Eigen::Index d = 0; d < dims; ++d) x[d] = uniform(g, -1.0, 1.0);
  return p;
}
}  // namespace

// One MH iteration: choose a move among two, propose (11-D Gaussian walk on a group of
// 4 parameters, like an arm), evaluate, accept/reject, update statistics and best.
static void BM_mh_step_overhead(benchmark::State& state) {
  proposal_mixture<VectorXd> moves;
  moves.add("walk", 0.7, gaussian_random_walk{VectorXd::Constant(1, 0.1)})
      .add("walk_wide", 0.3, gaussian_random_walk{VectorXd::Constant(1, 0.5)});
  mh_schedule schedule{{{"arm", {4, 5, 6, 7}}}, {{"arm", 1000}}};
  random_engine g(2);
  const VectorXd x0 = VectorXd::Constant(11, 0.5);
  std::size_t steps = 0;
  for (auto _ : state) {
    auto r = metropolis_hastings(x0, trivial_log_target, moves, schedule, g);
    benchmark::DoNotOptimize(r.best_log_target);
    steps += r.iterations;
  }
  // kIsRate | kInvert: seconds per step; shown in the counter's own unit (s, ms, us, ns).
  state.counters["per_step"] = benchmark::Counter(
      static_cast<double>(steps), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetItemsProcessed(static_cast<int64_t>(steps));
}
BENCHMARK(BM_mh_step_overhead)->Unit(benchmark::kMicrosecond);

// One particle in one layer: perturb (11-D Gaussian), evaluate, weight, resample, copy.
static void BM_apf_particle_layer_overhead(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  constexpr std::size_t layers = 10;
  annealed_particle_filter apf{.log_objective = trivial_log_target,
                               .perturb = gaussian_perturbation{VectorXd::Constant(11, 0.1)},
                               .options = {layers}};
  const auto init = start_set(n, 11);
  random_engine g(3);
  std::size_t particle_layers = 0;
  for (auto _ : state) {
    auto r = apf.run(init, g);
    benchmark::DoNotOptimize(r.best_log_objective);
    particle_layers += r.layers * n;
  }
  state.counters["per_particle_layer"] =
      benchmark::Counter(static_cast<double>(particle_layers),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetItemsProcessed(static_cast<int64_t>(particle_layers));
}
BENCHMARK(BM_apf_particle_layer_overhead)->Arg(200)->Arg(2000)->Unit(benchmark::kMicrosecond);

// The same with a perturbation that does nothing: what the driver itself costs
// (weighting, schedule, resampling, copies), without the 11 Gaussian draws.
static void BM_apf_particle_layer_driver_only(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  auto no_noise = [](VectorXd&, const perturbation_context&, random_engine&) {};
  annealed_particle_filter apf{
      .log_objective = trivial_log_target, .perturb = no_noise, .options = {10}};
  const auto init = start_set(n, 11);
  random_engine g(3);
  std::size_t particle_layers = 0;
  for (auto _ : state) {
    auto r = apf.run(init, g);
    benchmark::DoNotOptimize(r.best_log_objective);
    particle_layers += r.layers * n;
  }
  state.counters["per_particle_layer"] =
      benchmark::Counter(static_cast<double>(particle_layers),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_apf_particle_layer_driver_only)->Arg(200)->Unit(benchmark::kMicrosecond);

// Whole run: 11-D Rastrigin, 5000 particles x 80 layers (the test's budget).
static void BM_apf_rastrigin_11d(benchmark::State& state) {
  auto rastrigin = [](const VectorXd& x) {
    double f = 10.0 * static_cast<double>(x.size());
    for (Eigen::Index d = 0; d < x.size(); ++d)
      f += x[d] * x[d] - 10.0 * std::cos(2.0 * std::numbers::pi * x[d]);
    return -f;
  };
  annealed_particle_filter apf{.log_objective = rastrigin,
                               .perturb = gaussian_perturbation{VectorXd::Constant(11, 0.8), 0.95},
                               .options = {80}};
  auto init = start_set(5000, 11);
  for (auto& x : init) x *= 5.12;
  random_engine g(2026);
  double best = 0;
  for (auto _ : state) {
    auto r = apf.run(init, g);
    best = -r.best_log_objective;
    benchmark::DoNotOptimize(best);
  }
  state.counters["best_f"] = best;
}
BENCHMARK(BM_apf_rastrigin_11d)->Unit(benchmark::kMillisecond)->Iterations(3);

BENCHMARK_MAIN();
