// Resamplers and the survival-rate schedule (thesis Fig. 6.3; Deutscher et al. 2000).
#include <articulate/core/random.hpp>
#include <articulate/stochastic/annealing_schedule.hpp>
#include <articulate/stochastic/resampling.hpp>

#include "test_support.hpp"

#include <cmath>
#include <limits>
#include <vector>

using namespace articulate;

namespace {
const std::vector<double> test_weights{0.05, 0.3, 0.0, 0.125, 0.4, 0.025, 0.1};  // sums to 1

struct copy_moments {
  std::vector<double> mean, var;
  std::vector<std::size_t> min, max;
};

template <class R>
copy_moments replicate(const R& resample, std::size_t n, std::size_t replicates) {
  random_engine g(123);
  const std::size_t m = test_weights.size();
  copy_moments out{std::vector<double>(m, 0.0), std::vector<double>(m, 0.0),
                   std::vector<std::size_t>(m, n), std::vector<std::size_t>(m, 0)};
  std::vector<std::size_t> ancestors(n);
  std::vector<double> sum(m, 0.0), sum_sq(m, 0.0);
  for (std::size_t r = 0; r < replicates; ++r) {
    resample(std::span<const double>(test_weights), std::span<std::size_t>(ancestors), g);
    std::vector<std::size_t> copies(m, 0);
    for (const auto a : ancestors) {
      if (a >= m) FAIL("ancestor out of range: ", a);
      ++copies[a];
    }
    for (std::size_t i = 0; i < m; ++i) {
      const auto c = static_cast<double>(copies[i]);
      sum[i] += c;
      sum_sq[i] += c * c;
      out.min[i] = std::min(out.min[i], copies[i]);
      out.max[i] = std::max(out.max[i], copies[i]);
    }
  }
  const auto reps = static_cast<double>(replicates);
  for (std::size_t i = 0; i < m; ++i) {
    out.mean[i] = sum[i] / reps;
    out.var[i] = sum_sq[i] / reps - out.mean[i] * out.mean[i];
  }
  return out;
}

// Unbiased: E[copies_i] = N w_i. The multinomial variance N w (1 - w) bounds all three,
// so |mean - N w| < 5 sqrt(N w (1 - w) / replicates) is a 5-sigma tolerance.
template <class R>
copy_moments check_unbiased(const R& resample) {
  constexpr std::size_t n = 10, replicates = 20000;
  const auto mom = replicate(resample, n, replicates);
  for (std::size_t i = 0; i < test_weights.size(); ++i) {
    const double w = test_weights[i], expected = static_cast<double>(n) * w;
    const double tol = 5.0 * std::sqrt(static_cast<double>(n) * w * (1.0 - w) / replicates) + 1e-12;
    INFO("particle ", i, " mean copies ", mom.mean[i], " expected ", expected);
    CHECK(std::abs(mom.mean[i] - expected) <= tol);
  }
  CHECK(mom.max[2] == 0);  // zero weight is never copied
  return mom;
}
}  // namespace

TEST_CASE("multinomial resampling is unbiased with multinomial variance") {
  const auto mom = check_unbiased(multinomial_resampler{});
  // Var = N w (1 - w) within 10 % (20000 replicates: relative sd of a variance ~1 %).
  for (std::size_t i = 0; i < test_weights.size(); ++i) {
    const double w = test_weights[i];
    if (w == 0.0) continue;
    CHECK(mom.var[i] == doctest::Approx(10.0 * w * (1.0 - w)).epsilon(0.1));
  }
}

TEST_CASE("systematic resampling is unbiased and gives floor or ceil of N w copies") {
  const auto mom = check_unbiased(systematic_resampler{});
  for (std::size_t i = 0; i < test_weights.size(); ++i) {
    const double nw = 10.0 * test_weights[i];
    CHECK(static_cast<double>(mom.min[i]) >= std::floor(nw));
    CHECK(static_cast<double>(mom.max[i]) <= std::ceil(nw));
    // Low variance: frac(Nw)(1 - frac(Nw)) <= N w (1 - w), strictly less here.
    CHECK(mom.var[i] <= 10.0 * test_weights[i] * (1.0 - test_weights[i]) + 1e-12);
  }
}

TEST_CASE("residual resampling is unbiased and keeps floor(N w) copies") {
  const auto mom = check_unbiased(residual_resampler{});
  for (std::size_t i = 0; i < test_weights.size(); ++i) {
    const double nw = 10.0 * test_weights[i];
    CHECK(static_cast<double>(mom.min[i]) >= std::floor(nw));
    CHECK(mom.var[i] <= 10.0 * test_weights[i] * (1.0 - test_weights[i]) + 1e-12);
  }
  // Heavy particle (w = 0.4, N w = 4): the multinomial variance is 2.4; residual and
  // systematic need no draws for it at all.
  CHECK(mom.var[4] < 1e-12);
}

TEST_CASE("resamplers accept unnormalised weights and any output length") {
  random_engine g(1);
  const std::vector<double> w{2.0, 0.0, 6.0};
  std::vector<std::size_t> a(8);
  systematic_resampler{}(std::span<const double>(w), std::span<std::size_t>(a), g);
  std::size_t last = 0;
  for (const auto i : a) last += i == 2 ? 1 : 0;
  CHECK(last == 6);
  residual_resampler{}(std::span<const double>(w), std::span<std::size_t>(a), g);
  last = 0;
  for (const auto i : a) last += i == 2 ? 1 : 0;
  CHECK(last == 6);
}

TEST_CASE("resamplers reject bad weights naming the parameter") {
  random_engine g(1);
  std::vector<std::size_t> a(3);
  const std::vector<double> empty, zero{0.0, 0.0}, negative{1.0, -0.5},
      nan{1.0, std::numeric_limits<double>::quiet_NaN()};
  for (const auto* w : {&empty, &zero, &negative, &nan}) {
    CHECK_THROWS_NAMING(
        multinomial_resampler{}(std::span<const double>(*w), std::span<std::size_t>(a), g),
        "weights");
    CHECK_THROWS_NAMING(
        systematic_resampler{}(std::span<const double>(*w), std::span<std::size_t>(a), g),
        "weights");
    CHECK_THROWS_NAMING(
        residual_resampler{}(std::span<const double>(*w), std::span<std::size_t>(a), g), "weights");
  }
}

namespace {
// The definition, written out independently: alpha = (sum w)^2 / (N sum w^2), w = Psi^beta.
double survival_by_definition(const std::vector<double>& psi, double beta) {
  double s = 0, s2 = 0;
  for (const double p : psi) {
    const double w = std::pow(p, beta);
    s += w;
    s2 += w * w;
  }
  return s * s / (static_cast<double>(psi.size()) * s2);
}
}  // namespace

TEST_CASE("the survival-rate schedule picks the beta of its definition") {
  random_engine g(8);
  std::vector<double> psi(200), log_psi(200);
  for (std::size_t i = 0; i < psi.size(); ++i) {
    psi[i] = 0.01 + uniform01(g);  // objective values Psi in (0, 1]
    log_psi[i] = std::log(psi[i]);
  }
  for (const double alpha : {0.1, 0.25, 0.5, 0.8, 0.95}) {
    const double beta = beta_for_survival_rate(log_psi, alpha);
    INFO("alpha ", alpha, " beta ", beta);
    CHECK(beta > 0.0);
    CHECK(survival_by_definition(psi, beta) == doctest::Approx(alpha).epsilon(1e-6));
    CHECK(survival_rate(log_psi, beta) == doctest::Approx(survival_by_definition(psi, beta)));
  }
  CHECK(survival_rate(log_psi, 0.0) == doctest::Approx(1.0));
  // The schedule object gives the same beta, monotone when asked.
  const survival_rate_schedule s{0.5};
  const double b = s(annealing_context{0, 10, 0.0}, log_psi);
  CHECK(b == beta_for_survival_rate(log_psi, 0.5));
  CHECK(s(annealing_context{1, 10, 1e6}, log_psi) == 1e6);
  CHECK(survival_rate_schedule{0.5, false}(annealing_context{1, 10, 1e6}, log_psi) == b);
  // Shift invariance: multiplying Psi by a constant changes nothing.
  std::vector<double> shifted = log_psi;
  for (auto& l : shifted) l += 123.0;
  CHECK(beta_for_survival_rate(shifted, 0.5) == doctest::Approx(b).epsilon(1e-9));
  // Degenerate sets: all equal -> +inf (nothing to sharpen); mostly invalid -> 0.
  const std::vector<double> flat(10, -1.0);
  CHECK(std::isinf(beta_for_survival_rate(flat, 0.5)));
  std::vector<double> invalid(10, -std::numeric_limits<double>::infinity());
  invalid[0] = 0.0;
  CHECK(beta_for_survival_rate(invalid, 0.5) == 0.0);
  CHECK(survival_rate(std::vector<double>(3, -std::numeric_limits<double>::infinity()), 1.0) ==
        0.0);
  CHECK_THROWS_NAMING(beta_for_survival_rate(log_psi, 0.0), "rate");
  CHECK_THROWS_NAMING(beta_for_survival_rate(log_psi, 1.0), "rate");
  CHECK_THROWS_NAMING(beta_for_survival_rate(std::vector<double>{}, 0.5), "log_objective");
}
