// Bad arguments at the stochastic layer's entry points: each gets an exception naming the
// parameter, never an out-of-range access (without the checks each case is an ASan report).
#include <articulate/core/random.hpp>
#include <articulate/stochastic/annealed_particle_filter.hpp>
#include <articulate/stochastic/metropolis_hastings.hpp>
#include <articulate/stochastic/perturbation.hpp>
#include <articulate/stochastic/proposal.hpp>
#include <articulate/stochastic/resampling.hpp>
#include <articulate/stochastic/schedule.hpp>

#include "test_support.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <limits>
#include <vector>

using namespace articulate;

TEST_CASE("residual_resampler: denormal weights resample like their normalised values") {
  // n / sum overflows to infinity for these weights; each must still get one copy of 2.
  const std::vector<double> weights{1e-310, 1e-310};
  std::vector<std::size_t> ancestors(2);
  random_engine g(1);
  residual_resampler{}(weights, ancestors, g);
  CHECK(ancestors[0] == 0);
  CHECK(ancestors[1] == 1);
  // Finite weights whose sum overflows are rejected by every resampler.
  const std::vector<double> huge{1e308, 1e308};
  CHECK_THROWS_NAMING(residual_resampler{}(huge, ancestors, g), "weights");
  CHECK_THROWS_NAMING(systematic_resampler{}(huge, ancestors, g), "weights");
  CHECK_THROWS_NAMING(multinomial_resampler{}(huge, ancestors, g), "weights");
}

TEST_CASE("gaussian_random_walk: sigma and group indices must address the state") {
  const Eigen::VectorXd x = Eigen::VectorXd::Zero(9);
  random_engine g(2);
  const move_context all{};
  CHECK_THROWS_NAMING((gaussian_random_walk{Eigen::VectorXd::Constant(2, 0.1)}(x, all, g)),
                      "sigma");
  CHECK_THROWS_NAMING((gaussian_random_walk{Eigen::VectorXd()}(x, all, g)), "sigma");
  const parameter_group outside{"g", {2, 50}};
  const move_context in_outside{&outside, 0, 0};
  CHECK_THROWS_NAMING((gaussian_random_walk{Eigen::VectorXd::Constant(1, 0.1)}(x, in_outside, g)),
                      "group.parameters");
  // One sigma for all and a group inside the state: only the group moves.
  const parameter_group inside{"g", {1, 8}};
  const move_context in_inside{&inside, 0, 0};
  const auto p = gaussian_random_walk{Eigen::VectorXd::Constant(1, 0.1)}(x, in_inside, g);
  CHECK(p.state[0] == 0.0);
  CHECK(p.state[1] != 0.0);
  CHECK(p.state[8] != 0.0);
  CHECK(p.changed == change_set::of({1, 8}));
}

TEST_CASE("change_set: a negative index maps to the shared last bit, not a negative shift") {
  CHECK(change_set::bit(-1) == change_set::bit(63));
  CHECK(change_set::bit(100) == change_set::bit(63));
  CHECK(change_set::bit(0) == 1u);
}

TEST_CASE("metropolis_hastings: schedule group indices must address the initial state") {
  proposal_mixture<Eigen::VectorXd> moves;
  moves.add("walk", 1.0, gaussian_random_walk{Eigen::VectorXd::Constant(1, 0.1)});
  const auto target = [](const Eigen::VectorXd& v) { return -v.squaredNorm(); };
  const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(3);
  random_engine g(3);
  for (const index_t bad : {index_t{50}, index_t{3}, index_t{-1}}) {
    CAPTURE(bad);
    mh_schedule s;
    s.groups = {parameter_group{"arm", {0, bad}}};
    s.steps = {{"arm", 5}};
    CHECK_THROWS_NAMING(metropolis_hastings(x0, target, moves, s, g), "schedule.groups.parameters");
  }
  mh_schedule ok;
  ok.groups = {parameter_group{"arm", {0, 2}}};
  ok.steps = {{"arm", 5}};
  const auto r = metropolis_hastings(x0, target, moves, ok, g);
  CHECK(r.state[1] == 0.0);  // outside the group: never moved
}

TEST_CASE("annealed_particle_filter: particles of different sizes are rejected") {
  const auto objective = [](const Eigen::VectorXd& v) { return -v.squaredNorm(); };
  annealed_particle_filter<decltype(objective), gaussian_perturbation> apf{
      objective, gaussian_perturbation{Eigen::VectorXd::Constant(4, 0.1)}};
  apf.options.layers = 2;
  std::vector<Eigen::VectorXd> particles(8, Eigen::VectorXd::Zero(4));
  particles[5] = Eigen::VectorXd::Zero(2);
  random_engine g(4);
  CHECK_THROWS_NAMING(apf.run(particles, g), "particles");
  particles[5] = Eigen::VectorXd::Zero(4);
  CHECK(apf.run(particles, g).best_state.size() == 4);
}
