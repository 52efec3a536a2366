// Annealed particle filter (thesis sec. 6.2, Fig. 6.3; sec. 6.3.3 restarts).
#include <articulate/core/execution.hpp>
#include <articulate/core/random.hpp>
#include <articulate/stochastic/annealed_particle_filter.hpp>
#include <articulate/stochastic/restart.hpp>

#include "test_support.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <type_traits>
#include <vector>

using namespace articulate;
using Eigen::VectorXd;

namespace {

constexpr Eigen::Index dims = 11;  // the ch. 6 arm model's degrees of freedom

double rastrigin(const VectorXd& x) {
  double f = 10.0 * static_cast<double>(x.size());
  for (Eigen::Index d = 0; d < x.size(); ++d)
    f += x[d] * x[d] - 10.0 * std::cos(2.0 * std::numbers::pi * x[d]);
  return f;
}

double ackley(const VectorXd& x) {
  const double n = static_cast<double>(x.size());
  double c = 0.0;
  for (Eigen::Index d = 0; d < x.size(); ++d) c += std::cos(2.0 * std::numbers::pi * x[d]);
  return -20.0 * std::exp(-0.2 * std::sqrt(x.squaredNorm() / n)) - std::exp(c / n) + 20.0 +
         std::numbers::e;
}

std::vector<VectorXd> uniform_box(std::size_t n, double half_width, random_engine& g) {
  std::vector<VectorXd> p(n, VectorXd(dims));
  for (auto& x : p)
    for (Eigen::Index d = 0; d < dims; ++d) x[d] = uniform(g, -half_width, half_width);
  return p;
}

template <class F>
apf_result<VectorXd> optimise(F f, std::size_t particles, std::size_t layers, double half_width,
                              double sigma0, double decay, std::uint64_t seed) {
  random_engine g(seed);
  const auto apf = make_annealed_particle_filter(
      [f](const VectorXd& x) { return -f(x); },
      gaussian_perturbation{VectorXd::Constant(dims, sigma0), decay}, apf_options{layers});
  return apf.run(uniform_box(particles, half_width, g), g);
}

}  // namespace

TEST_CASE("APF on 11-D Rastrigin: into the global basin in most coordinates") {
  // Budget: 5000 particles x 80 layers (400k evaluations), survival rate 0.5.
  // Rastrigin's local minima sit near integer points with f ~ (number of coordinates
  // off by one well); a random start has f ~ 200. Over seeds 1..10 this budget ends at
  // f in [1.1, 3.2]: the plain APF (noise + resampling, no MCMC moves) leaves one to
  // three coordinates in a neighbouring well. So the stated tolerance is: f < 3.5 and
  // at least 8 of 11 coordinates within 0.1 of the optimum. (Ackley, below, is solved.)
  const auto r = optimise(rastrigin, 5000, 80, 5.12, 0.8, 0.95, 2026);
  const Eigen::Index in_basin = (r.best_state.array().abs() < 0.1).count();
  INFO("best f = ", -r.best_log_objective, " coordinates in the global basin = ", in_basin);
  CHECK(r.status == apf_status::ok);
  CHECK(r.layers == 80);
  CHECK(r.evaluations == 5000 * 80);
  CHECK(-r.best_log_objective < 3.5);
  CHECK(in_basin >= 8);
  CHECK(-r.best_log_objective == doctest::Approx(rastrigin(r.best_state)));
}

TEST_CASE("APF finds the global optimum of 11-D Ackley") {
  // Budget: 400 particles x 60 layers (24000 evaluations), from U[-32.768, 32.768]^11.
  const auto r = optimise(ackley, 400, 60, 32.768, 4.0, 0.9, 7);
  INFO("best f = ", -r.best_log_objective, " |x|inf = ", r.best_state.cwiseAbs().maxCoeff());
  CHECK(-r.best_log_objective < 0.1);
  CHECK(r.best_state.cwiseAbs().maxCoeff() < 0.05);
}

namespace {
double sphere_log(const VectorXd& x) { return -x.squaredNorm(); }

auto small_apf(std::size_t layers = 8) {
  return make_annealed_particle_filter(
      sphere_log, gaussian_perturbation{VectorXd::Constant(dims, 0.3)}, apf_options{layers});
}
}  // namespace

TEST_CASE("APF determinism: same seed same result; 1 and 2 threads identical") {
  const auto apf = small_apf();
  random_engine i1(4);
  const auto init = uniform_box(64, 2.0, i1);
  random_engine a(10), b(10), c(10);
  const auto ra = apf.run(init, a);
  const auto rb = apf.run(init, b, thread_execution{1});
  const auto rc = apf.run(init, c, thread_execution{2});
  CHECK(ra.particles == rb.particles);
  CHECK(ra.particles == rc.particles);
  CHECK(ra.best_state == rc.best_state);
  CHECK(ra.betas == rc.betas);
  CHECK(a == c);  // the caller's engine advanced identically
  random_engine d(11);
  CHECK(apf.run(init, d).best_state != ra.best_state);
}

TEST_CASE("APF layer records, survival rates, observer, warm start") {
  const auto apf = small_apf(6);
  random_engine g(1);
  std::size_t calls = 0;
  bool spans_ok = true;
  auto observer = [&](const apf_layer_info<VectorXd>& info) {
    ++calls;
    spans_ok = spans_ok && info.perturbed.size() == 50 && info.resampled.size() == 50 &&
               info.log_objective.size() == 50 && info.layer + 1 == calls;
  };
  const auto r = apf.run(uniform_box(50, 2.0, g), g, sequential_execution{}, observer);
  CHECK(calls == 6);
  CHECK(spans_ok);
  REQUIRE(r.betas.size() == 6);
  for (std::size_t m = 1; m < 6; ++m) CHECK(r.betas[m] >= r.betas[m - 1]);  // monotone
  // The first layer's beta is chosen freely, so it hits the 0.5 target.
  CHECK(r.survival_rates[0] == doctest::Approx(0.5).epsilon(1e-6));
  for (std::size_t k = 0; k < r.particles.size(); ++k)
    CHECK(r.log_objective[k] == sphere_log(r.particles[k]));
  // Warm start from the previous frame's particles: it stays near the optimum, far
  // tighter than the uniform start (spread of U[-2, 2] is 1.15).
  const auto r2 = apf.run(r.particles, g);
  CHECK(particle_spread(std::span<const VectorXd>(r2.particles)) < 0.5);
  CHECK(r2.best_log_objective >= r.best_log_objective - 0.05);
}

TEST_CASE("APF fixed beta ladder and spread stopping rule") {
  const auto apf = make_annealed_particle_filter(
      sphere_log, gaussian_perturbation{VectorXd::Constant(dims, 0.3)}, apf_options{200},
      fixed_beta_ladder({1.0, 2.0, 4.0}), residual_resampler{}, spread_below{0.05});
  random_engine g(2);
  const auto r = apf.run(uniform_box(100, 1.0, g), g);
  REQUIRE(r.layers >= 3);
  CHECK(r.layers < 200);  // the spread rule ended it
  CHECK(r.betas[0] == 1.0);
  CHECK(r.betas[1] == 2.0);
  CHECK(r.betas.back() == 4.0);
  CHECK(particle_spread(std::span<const VectorXd>(r.particles)) < 0.05);
  CHECK_THROWS_NAMING(fixed_beta_ladder({}), "betas");
  CHECK_THROWS_NAMING(fixed_beta_ladder({1.0, -1.0}), "betas");
}

namespace {
// A user struct state: an 11-DOF arm (two lengths, shoulder width, 8 angles) as named
// fields, perturbed by its own policy.
struct arm11 {
  std::array<double, 11> q{};
};
struct arm11_noise {
  void operator()(arm11& x, const perturbation_context& ctx, random_engine& g) const {
    const double s = 0.5 * std::pow(0.8, static_cast<double>(ctx.layer));
    for (auto& v : x.q) v += normal(g, 0.0, s);
  }
};
}  // namespace

static_assert(stochastic_state<arm11>);
static_assert(perturbation<arm11_noise, arm11>);
static_assert(!perturbation<arm11_noise, VectorXd>);
static_assert(stopping_rule<run_all_layers, arm11>);
static_assert(stopping_rule<spread_below, VectorXd>);
static_assert(!stopping_rule<int, VectorXd>);

TEST_CASE("APF with a user struct state") {
  auto objective = [](const arm11& x) {
    double f = 0.0;
    for (std::size_t d = 0; d < 11; ++d)
      f += (x.q[d] - 0.1 * static_cast<double>(d)) * (x.q[d] - 0.1 * static_cast<double>(d));
    return -f;
  };
  const auto apf = make_annealed_particle_filter(objective, arm11_noise{}, apf_options{25});
  random_engine g(5);
  std::vector<arm11> init(200);
  const auto r = apf.run(init, g, thread_execution{2});
  CHECK(r.best_log_objective > -0.05);
}

TEST_CASE("APF NaN objective counts as zero weight; all invalid gives a status") {
  auto half_nan = [](const VectorXd& x) {
    return x[0] > 0.0 ? std::numeric_limits<double>::quiet_NaN() : -x.squaredNorm();
  };
  const auto apf = make_annealed_particle_filter(
      half_nan, gaussian_perturbation{VectorXd::Constant(dims, 0.2)}, apf_options{5});
  random_engine g(6);
  const auto r = apf.run(uniform_box(100, 1.0, g), g);
  CHECK(r.status == apf_status::ok);
  CHECK(r.best_state[0] <= 0.0);
  CHECK(std::isfinite(r.best_log_objective));

  const auto none = make_annealed_particle_filter(
      [](const VectorXd&) { return std::numeric_limits<double>::quiet_NaN(); },
      gaussian_perturbation{VectorXd::Constant(dims, 0.2)});
  const auto r2 = none.run(uniform_box(10, 1.0, g), g);
  CHECK(r2.status == apf_status::no_valid_weights);
  CHECK(r2.layers == 0);
  CHECK(r2.particles.size() == 10);
}

TEST_CASE("APF bad input throws naming the parameter") {
  auto apf = small_apf();
  random_engine g(1);
  CHECK_THROWS_NAMING(apf.run(std::vector<VectorXd>{}, g), "particles");
  apf.options.layers = 0;
  CHECK_THROWS_NAMING(apf.run(uniform_box(5, 1.0, g), g), "options.layers");
  apf.options.layers = 3;
  apf.perturb.sigma = VectorXd::Constant(3, 0.1);  // wrong dimension
  CHECK_THROWS_NAMING(apf.run(uniform_box(5, 1.0, g), g), "sigma");
  apf.perturb.sigma = VectorXd::Constant(dims, 0.1);
  apf.perturb.coordinate_probability = 0.0;
  CHECK_THROWS_NAMING(apf.run(uniform_box(5, 1.0, g), g), "coordinate_probability");
  apf.perturb.coordinate_probability = 1.0;
  apf.schedule.rate = 1.5;
  CHECK_THROWS_NAMING(apf.run(uniform_box(5, 1.0, g), g), "rate");
}

TEST_CASE("restarts from predefined postures every 10 frames (sec. 6.3.3)") {
  std::vector<VectorXd> predefined;
  for (int k = 0; k < 20; ++k) predefined.push_back(VectorXd::Constant(2, k));
  std::vector<VectorXd> previous(8, VectorXd::Constant(2, -1.0));
  random_engine g(1);
  const auto p = std::span<const VectorXd>(predefined);
  const auto prev = std::span<const VectorXd>(previous);
  // Frame 0 and 10: from the predefined set; 8 of 20 drawn without replacement.
  for (const std::size_t frame : {0u, 10u, 20u}) {
    const auto init = initial_particles(frame, prev, p, 8, g);
    REQUIRE(init.size() == 8);
    std::vector<double> firsts;
    for (const auto& x : init) firsts.push_back(x[0]);
    std::sort(firsts.begin(), firsts.end());
    CHECK(std::adjacent_find(firsts.begin(), firsts.end()) == firsts.end());
    CHECK(firsts.front() >= 0.0);
  }
  // Other frames: the previous particles (warm start).
  CHECK(initial_particles(3, prev, p, 8, g) == previous);
  // No previous set: restart anyway. More particles than postures: all of them appear.
  const auto all = initial_particles(5, std::span<const VectorXd>{}, p, 30, g);
  CHECK(all.size() == 30);
  CHECK(std::equal(predefined.begin(), predefined.end(), all.begin()));
  CHECK(is_restart_frame(20, {}));
  CHECK_FALSE(is_restart_frame(21, {}));
  CHECK_THROWS_NAMING(initial_particles(0, prev, std::span<const VectorXd>{}, 8, g), "predefined");
  CHECK_THROWS_NAMING(initial_particles(0, prev, p, 0, g), "count");
  CHECK_THROWS_NAMING(initial_particles(0, prev, p, 8, g, apf_restart_options{0}),
                      "options.period");
}

TEST_CASE("make_annealed_particle_filter builds the filter the designated initialisers build") {
  const auto made = make_annealed_particle_filter(
      sphere_log, gaussian_perturbation{VectorXd::Constant(dims, 0.3)}, apf_options{7},
      fixed_beta_ladder({1.0, 3.0}), residual_resampler{}, spread_below{0.01});
  static_assert(std::is_same_v<std::remove_cvref_t<decltype(made.schedule)>, fixed_beta_ladder>);
  static_assert(std::is_same_v<std::remove_cvref_t<decltype(made.stop)>, spread_below>);
  CHECK(made.options.layers == 7);
#if !defined(__clang__) || __clang_major__ >= 17  // aggregate deduction
  const annealed_particle_filter designated{
      .log_objective = sphere_log,
      .perturb = gaussian_perturbation{VectorXd::Constant(dims, 0.3)},
      .schedule = fixed_beta_ladder({1.0, 3.0}),
      .resample = residual_resampler{},
      .stop = spread_below{0.01},
      .options = {7}};
  random_engine g1(9), g2(9);
  const auto a = made.run(uniform_box(50, 1.0, g1), g1);
  const auto b = designated.run(uniform_box(50, 1.0, g2), g2);
  CHECK(a.layers == b.layers);
  CHECK(a.best_log_objective == b.best_log_objective);
  CHECK(a.best_state == b.best_state);
#endif
}
