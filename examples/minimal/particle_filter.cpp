// Minimal example: the annealed particle filter (stochastic/annealed_particle_filter.hpp)
// maximising a smooth 2-D function whose peak is at (1.5, -0.5), from particles spread
// uniformly over [-5, 5]^2.
#include <articulate/core/random.hpp>
#include <articulate/stochastic/annealed_particle_filter.hpp>

#include <Eigen/Core>

#include <cstdio>
#include <vector>

using namespace articulate;

int main() {
  const Eigen::Vector2d peak(1.5, -0.5);
  // log Psi: larger is better, highest at the peak.
  auto log_objective = [&](const Eigen::VectorXd& x) { return -(x - peak).squaredNorm(); };

  random_engine engine(42);
  std::vector<Eigen::VectorXd> particles;
  for (int k = 0; k < 200; ++k) {
    const double x = uniform(engine, -5.0, 5.0);
    const double y = uniform(engine, -5.0, 5.0);
    particles.push_back(Eigen::Vector2d(x, y));
  }

  // Template arguments spelt out: Clang 16 cannot deduce them for an aggregate (GCC can).
  annealed_particle_filter<decltype(log_objective), gaussian_perturbation> apf{
      .log_objective = log_objective,
      .perturb = gaussian_perturbation{Eigen::VectorXd::Constant(2, 1.0), 0.7},
      .options = {10}};  // 10 layers
  const apf_result<Eigen::VectorXd> r = apf.run(particles, engine);

  const double error = (r.best_state - peak).norm();
  std::printf("best state (%.3f, %.3f) after %zu layers, %zu evaluations; error %.3f\n",
              r.best_state[0], r.best_state[1], r.layers, r.evaluations, error);
  const bool ok = r.status == apf_status::ok && error < 0.1;
  std::printf("%s\n", ok ? "ok" : "FAILED: not at the peak");
  return ok ? 0 : 1;
}
