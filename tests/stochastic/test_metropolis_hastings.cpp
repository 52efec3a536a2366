// Metropolis-Hastings driver (thesis Fig. 7.2, eq. 7.2, sec. 7.3.5).
#include <articulate/core/execution.hpp>
#include <articulate/core/random.hpp>
#include <articulate/stochastic/metropolis_hastings.hpp>

#include "test_support.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

using namespace articulate;
using Eigen::VectorXd;

namespace {

// Target: 0.3 N((-2,-1), 0.6^2 I) + 0.7 N((1.5, 1), 0.8^2 I), known in closed form.
struct component {
  double w, mx, my, s;
};
constexpr std::array<component, 2> mixture{{{0.3, -2.0, -1.0, 0.6}, {0.7, 1.5, 1.0, 0.8}}};

double log_mixture(const VectorXd& x) {
  double p = 0.0;
  for (const auto& c : mixture) {
    const double dx = (x[0] - c.mx) / c.s, dy = (x[1] - c.my) / c.s;
    p += c.w * std::exp(-0.5 * (dx * dx + dy * dy)) / (2.0 * std::numbers::pi * c.s * c.s);
  }
  return std::log(p);
}

double normal_cdf(double z) { return 0.5 * std::erfc(-z / std::numbers::sqrt2); }

// Probability of the box [x0,x1) x [y0,y1) under the mixture (exact).
double box_probability(double x0, double x1, double y0, double y1) {
  double p = 0.0;
  for (const auto& c : mixture)
    p += c.w * (normal_cdf((x1 - c.mx) / c.s) - normal_cdf((x0 - c.mx) / c.s)) *
         (normal_cdf((y1 - c.my) / c.s) - normal_cdf((y0 - c.my) / c.s));
  return p;
}

// Independence proposal g = N((0.5, 0), diag(2.5, 2.0)^2): asymmetric, off-centre.
struct independence_move {
  bool correct_hastings = true;
  static double log_g(const VectorXd& x) {
    const double dx = (x[0] - 0.5) / 2.5, dy = x[1] / 2.0;
    return -0.5 * (dx * dx + dy * dy);  // constants cancel in the ratio
  }
  proposal<VectorXd> operator()(const VectorXd& x, const move_context&, random_engine& g) const {
    VectorXd y(2);
    y << normal(g, 0.5, 2.5), normal(g, 0.0, 2.0);
    const double lh = correct_hastings ? log_g(x) - log_g(y) : 0.0;  // log q(x|y) - log q(y|x)
    return {y, lh, change_set::everything()};
  }
};

struct chi_square_outcome {
  double chi2 = 0.0;
  int dof = 0;
  double mean_x = 0.0, mean_y = 0.0, var_x = 0.0;
  double acceptance = 0.0;
};

// Runs the chain, thins it (every 10th state) so that the samples are close to
// independent, and compares an 8x8 histogram (plus one bin for the outside) with the
// exact bin probabilities.
chi_square_outcome run_mixture_chain(bool correct_hastings, std::size_t iterations) {
  proposal_mixture<VectorXd> moves;
  moves.add("independence", 0.5, independence_move{correct_hastings})
      .add("walk", 0.5, gaussian_random_walk{VectorXd::Constant(1, 0.7)});
  random_engine engine(20261214);
  constexpr int bins = 8;
  constexpr double x0 = -4.0, x1 = 4.0, y0 = -3.5, y1 = 3.5;
  std::vector<double> counts(bins * bins + 1, 0.0);
  double n = 0, sx = 0, sy = 0, sxx = 0;
  std::size_t t = 0;
  auto collect = [&](const mh_step_info<VectorXd>& info) {
    if (++t % 10 != 0) return;
    const double x = info.current[0], y = info.current[1];
    const int bx = static_cast<int>(std::floor((x - x0) / (x1 - x0) * bins));
    const int by = static_cast<int>(std::floor((y - y0) / (y1 - y0) * bins));
    const bool inside = bx >= 0 && bx < bins && by >= 0 && by < bins;
    counts[inside ? static_cast<std::size_t>(by * bins + bx) : counts.size() - 1] += 1.0;
    n += 1;
    sx += x;
    sy += y;
    sxx += x * x;
  };
  VectorXd start(2);
  start << 0.0, 0.0;
  const auto r = metropolis_hastings(start, log_mixture, moves, single_step_schedule(iterations),
                                     engine, {}, collect);
  chi_square_outcome out;
  double inside_p = 0.0;
  for (int by = 0; by < bins; ++by)
    for (int bx = 0; bx < bins; ++bx) {
      const double w = (x1 - x0) / bins, h = (y1 - y0) / bins;
      const double p =
          box_probability(x0 + bx * w, x0 + (bx + 1) * w, y0 + by * h, y0 + (by + 1) * h);
      inside_p += p;
      const double expected = p * n;
      if (expected < 5.0) continue;  // too sparse for the chi-square approximation
      const double d = counts[static_cast<std::size_t>(by * bins + bx)] - expected;
      out.chi2 += d * d / expected;
      ++out.dof;
    }
  const double outside = (1.0 - inside_p) * n;
  if (outside >= 5.0) {
    const double d = counts.back() - outside;
    out.chi2 += d * d / outside;
    ++out.dof;
  }
  out.dof -= 1;
  out.mean_x = sx / n;
  out.mean_y = sy / n;
  out.var_x = sxx / n - out.mean_x * out.mean_x;
  out.acceptance = r.acceptance_rate();
  return out;
}

constexpr std::size_t mixture_iterations = 200000;  // 20000 thinned samples

}  // namespace

TEST_CASE("MH samples a 2-D Gaussian mixture: histogram chi-square and moments") {
  const auto o = run_mixture_chain(true, mixture_iterations);
  // Analytic moments: E[x] = 0.3*-2 + 0.7*1.5 = 0.45, E[y] = 0.4,
  // Var[x] = sum w (s^2 + mx^2) - E[x]^2 = 0.3*(0.36+4) + 0.7*(0.64+2.25) - 0.2025 = 3.1285.
  INFO("chi2 = ", o.chi2, " dof = ", o.dof, " acceptance = ", o.acceptance);
  CHECK(o.dof > 30);
  // For independent samples chi2 / dof has mean 1 and sd sqrt(2/dof) ~ 0.2; thinning
  // leaves a little autocorrelation, so the bound is 1.8 (about 4 sd even with 20 %
  // inflation of the variance by residual correlation).
  CHECK(o.chi2 / o.dof < 1.8);
  // Standard error of the means ~ 1.7 / sqrt(20000) = 0.012; tolerance 0.06.
  CHECK(std::abs(o.mean_x - 0.45) < 0.06);
  CHECK(std::abs(o.mean_y - 0.40) < 0.06);
  CHECK(std::abs(o.var_x - 3.1285) < 0.15);
}

TEST_CASE("a wrong Hastings term makes the same chi-square test fail (the test has teeth)") {
  // Without log g(x) - log g(x') the independence move samples p*g instead of p.
  const auto o = run_mixture_chain(false, mixture_iterations);
  INFO("chi2 = ", o.chi2, " dof = ", o.dof);
  CHECK(o.chi2 / o.dof > 5.0);  // far beyond the 1.8 acceptance bound above
}

namespace {
double log_gauss6(const VectorXd& x) { return -0.5 * x.squaredNorm(); }

// A data-driven move restricted by the mixture to group "b": a deterministic jump of
// parameter 3 to a "detected" value, which it reports as changed.
struct snap_move {
  proposal<VectorXd> operator()(const VectorXd& x, const move_context& ctx, random_engine&) const {
    REQUIRE(ctx.group != nullptr);
    REQUIRE(ctx.group->name == "b");
    proposal<VectorXd> p{x, 0.0, change_set::of({3})};
    p.state[3] = 0.25;
    return p;
  }
};

mh_schedule groups_schedule() {
  mh_schedule s;
  s.groups = {{"a", {0, 1}}, {"b", {2, 3, 4}}};
  s.steps = {{"a", 300}, {"b", 300}, {"a", 100}, {"", 100}};
  return s;
}
}  // namespace

TEST_CASE("a schedule restricts moves to their group; parameters outside never change") {
  proposal_mixture<VectorXd> moves;
  moves.add("walk", 0.8, gaussian_random_walk{VectorXd::Constant(6, 0.5)})
      .add("snap", 0.2, snap_move{}, {"b"});
  const auto schedule = groups_schedule();
  VectorXd start = VectorXd::LinSpaced(6, 1.0, 6.0);
  VectorXd previous = start;
  std::size_t violations = 0, snap_outside_b = 0, mask_mismatch = 0, seen = 0;
  auto check = [&](const mh_step_info<VectorXd>& info) {
    ++seen;
    const auto* group = schedule.find_group(schedule.steps[info.step].group);
    for (Eigen::Index i = 0; i < 6; ++i) {
      const bool inside =
          group == nullptr || std::find(group->parameters.begin(), group->parameters.end(), i) !=
                                  group->parameters.end();
      if (!inside && info.proposed[i] != previous[i]) ++violations;
      if (!inside && info.current[i] != previous[i]) ++violations;
    }
    if (info.move == 1 && (group == nullptr || group->name != "b")) ++snap_outside_b;
    previous = info.current;
  };
  // The target takes the change set (incremental evaluation): the driver passes the
  // move's mask, never "everything" here, and never a bit outside groups a and b
  // except during the all-parameter step (parameter 5).
  std::size_t masks_seen = 0;
  auto target = [&](const VectorXd& x, const change_set& changed) {
    if (!changed.is_everything())
      ++masks_seen;
    else
      ++mask_mismatch;
    return log_gauss6(x);
  };
  random_engine engine(7);
  const auto r = metropolis_hastings(start, target, moves, schedule, engine, {}, check);
  CHECK(seen == 800);
  CHECK(r.iterations == 800);
  CHECK(violations == 0);
  CHECK(snap_outside_b == 0);
  CHECK(mask_mismatch == 1);  // only the initial evaluation gets "everything"
  CHECK(masks_seen == 800);
  CHECK(r.moves[1].proposed > 0);
  CHECK(r.moves[0].proposed + r.moves[1].proposed == 800);
  // The snap only runs in the 300 "b" iterations: about 0.2 of them.
  CHECK(r.moves[1].proposed < 300);
  // Parameter 5 is in no group and only the last 100 all-parameter iterations move it.
  CHECK(r.state[5] != start[5]);
  // The best state's target is the maximum over everything evaluated.
  CHECK(r.best_log_target >= r.log_target);
  CHECK(r.best_log_target == log_gauss6(r.best_state));
  CHECK(r.moves[0].improved_best + r.moves[1].improved_best > 0);
}

TEST_CASE("the walk's change set is the active group") {
  parameter_group g{"b", {2, 4}};
  random_engine engine(1);
  const auto p = gaussian_random_walk{VectorXd::Constant(1, 1.0)}(VectorXd::Zero(6),
                                                                  move_context{&g, 0, 0}, engine);
  CHECK(p.changed == g.mask());
  CHECK(p.changed.may_have_changed(2));
  CHECK_FALSE(p.changed.may_have_changed(3));
  CHECK(p.state[3] == 0.0);
  CHECK(p.state[2] != 0.0);
  CHECK(change_set::of({70}).may_have_changed(63));  // high indices share the last bit
  CHECK(change_set::everything().is_everything());
}

TEST_CASE("the range tracker schedule of sec. 7.3.5 has 4200 iterations") {
  const auto s = range_tracker_schedule({"head_torso", {0, 1, 2}}, {"left_arm", {3, 4}},
                                        {"right_arm", {5, 6}});
  CHECK(s.total_iterations() == 4200);
  CHECK(s.steps.size() == 11);
  CHECK(s.steps[2].group == "both_arms");
  REQUIRE(s.find_group("both_arms") != nullptr);
  CHECK(s.find_group("both_arms")->parameters == std::vector<index_t>{3, 4, 5, 6});
}

TEST_CASE("MH determinism: same seed, same result; chains identical for 1 and 2 threads") {
  proposal_mixture<VectorXd> moves;
  moves.add("independence", 0.3, independence_move{})
      .add("walk", 0.7, gaussian_random_walk{VectorXd::Constant(1, 0.5)});
  const auto schedule = single_step_schedule(500);
  VectorXd start = VectorXd::Zero(2);
  random_engine a(99), b(99);
  const auto ra = metropolis_hastings(start, log_mixture, moves, schedule, a);
  const auto rb = metropolis_hastings(start, log_mixture, moves, schedule, b);
  CHECK(ra.state == rb.state);
  CHECK(ra.best_state == rb.best_state);
  CHECK(ra.accepted == rb.accepted);

  std::vector<VectorXd> starts(5, start);
  random_engine s1(5), s2(5);
  const auto c1 = metropolis_hastings_chains(std::span<const VectorXd>(starts), log_mixture, moves,
                                             schedule, s1, sequential_execution{});
  const auto c2 = metropolis_hastings_chains(std::span<const VectorXd>(starts), log_mixture, moves,
                                             schedule, s2, thread_execution{2});
  REQUIRE(c1.chains.size() == 5);
  for (std::size_t c = 0; c < 5; ++c) {
    CHECK(c1.chains[c].state == c2.chains[c].state);
    CHECK(c1.chains[c].best_log_target == c2.chains[c].best_log_target);
    CHECK(c1.chains[c].moves[0].accepted == c2.chains[c].moves[0].accepted);
  }
  CHECK(c1.best_chain == c2.best_chain);
  CHECK(c1.chains[0].state != c1.chains[1].state);  // independent streams
}

namespace {
// A user struct state (no Eigen): two joint angles.
struct arm_pose {
  double shoulder = 0.0;
  double elbow = 0.0;
};
struct arm_walk {
  proposal<arm_pose> operator()(const arm_pose& x, const move_context& ctx,
                                random_engine& g) const {
    proposal<arm_pose> p{x, 0.0, change_set::nothing()};
    const bool all = ctx.group == nullptr;
    for (const index_t i : all ? std::vector<index_t>{0, 1} : ctx.group->parameters) {
      (i == 0 ? p.state.shoulder : p.state.elbow) += normal(g, 0.0, 0.3);
      p.changed.add(i);
    }
    return p;
  }
};
}  // namespace

static_assert(stochastic_state<arm_pose>);
static_assert(mh_move<arm_walk, arm_pose>);
static_assert(log_target<double (*)(const VectorXd&), VectorXd>);
static_assert(!log_target<int, VectorXd>);

TEST_CASE("patience ends a schedule step after that many iterations without a new best") {
  proposal_mixture<VectorXd> moves;
  moves.add("walk", 1.0, gaussian_random_walk{VectorXd::Constant(2, 0.4)});
  const mh_schedule schedule{{}, {{"", 300}, {"", 120}, {"", 40}, {"", 300}}};
  const VectorXd start = VectorXd::Constant(2, 3.0);
  // A flat target never gives a new best: every step runs exactly `patience` iterations.
  {
    mh_options o;
    o.patience = 25;
    std::vector<std::size_t> per_step(4, 0);
    random_engine engine(3);
    const auto r = metropolis_hastings(
        start, [](const VectorXd&) { return 0.0; }, moves, schedule, engine, o,
        [&](const mh_step_info<VectorXd>& info) { ++per_step[info.step]; });
    CHECK(r.iterations == 100);
    CHECK(r.evaluations == 101);
    CHECK(per_step == std::vector<std::size_t>{25, 25, 25, 25});
  }
  // On the mixture, replayed from the observer: a step ends at its full length or right
  // after `patience` consecutive iterations without a new best, never before.
  for (const std::size_t patience : {5, 30, 80}) {
    mh_options o;
    o.patience = patience;
    std::vector<std::vector<bool>> improved(4);
    random_engine engine(11);
    const auto r = metropolis_hastings(start, log_mixture, moves, schedule, engine, o,
                                       [&](const mh_step_info<VectorXd>& info) {
                                         improved[info.step].push_back(info.improved_best);
                                       });
    std::size_t total = 0, cut = 0;
    for (std::size_t s = 0; s < 4; ++s) {
      std::size_t run = 0, longest_before_end = 0;
      for (std::size_t i = 0; i < improved[s].size(); ++i) {
        run = improved[s][i] ? 0 : run + 1;
        if (i + 1 < improved[s].size()) longest_before_end = std::max(longest_before_end, run);
      }
      CAPTURE(patience);
      CAPTURE(s);
      CHECK(longest_before_end < patience);  // never stopped late
      const bool full = improved[s].size() == schedule.steps[s].iterations;
      CHECK((full || run == patience));  // never stopped early
      cut += full ? 0 : 1;
      total += improved[s].size();
    }
    CHECK(r.iterations == total);
    if (patience == 5) CHECK(cut >= 3);  // the rule did end steps
  }
  // Patience at least every step's length is the full schedule (the default, patience 0),
  // bit for bit.
  random_engine a(5), b(5);
  mh_options longer;
  longer.patience = 300;
  const auto full = metropolis_hastings(start, log_mixture, moves, schedule, a);
  const auto same = metropolis_hastings(start, log_mixture, moves, schedule, b, longer);
  CHECK(full.iterations == 760);
  CHECK(same.iterations == 760);
  CHECK(same.best_state == full.best_state);
  CHECK(same.best_log_target == full.best_log_target);
  CHECK(same.state == full.state);
  CHECK(same.accepted == full.accepted);
}

TEST_CASE("MH works with a user struct state and finds the mode") {
  proposal_mixture<arm_pose> moves;
  moves.add("walk", 1.0, arm_walk{});
  auto target = [](const arm_pose& x) {
    return -((x.shoulder - 0.5) * (x.shoulder - 0.5) + (x.elbow + 1.0) * (x.elbow + 1.0)) / 0.01;
  };
  mh_schedule s;
  s.groups = {{"shoulder", {0}}, {"elbow", {1}}};
  s.steps = {{"shoulder", 300}, {"elbow", 300}};
  random_engine engine(3);
  const auto r = metropolis_hastings(arm_pose{}, target, moves, s, engine);
  CHECK(r.status == mh_status::ok);
  CHECK(std::abs(r.best_state.shoulder - 0.5) < 0.05);
  CHECK(std::abs(r.best_state.elbow + 1.0) < 0.05);
}

TEST_CASE("a NaN log-target rejects the proposal; all -inf gives a status") {
  proposal_mixture<VectorXd> moves;
  moves.add("walk", 1.0, gaussian_random_walk{VectorXd::Constant(1, 1.0)});
  // NaN whenever x0 > 0: the chain never enters that half, never keeps it as best.
  auto target = [](const VectorXd& x) {
    return x[0] > 0.0 ? std::numeric_limits<double>::quiet_NaN() : -0.5 * x.squaredNorm();
  };
  VectorXd start(1);
  start << -1.0;
  double max_x = -1e9;
  auto watch = [&](const mh_step_info<VectorXd>& i) {
    max_x = std::max(max_x, i.current[0]);
    if (std::isnan(i.proposed_log_target)) CHECK_FALSE(i.accepted);
  };
  random_engine engine(11);
  const auto r =
      metropolis_hastings(start, target, moves, single_step_schedule(2000), engine, {}, watch);
  CHECK(max_x <= 0.0);
  CHECK(r.best_state[0] <= 0.0);
  CHECK(std::isfinite(r.best_log_target));
  CHECK(r.moves[0].accepted < r.moves[0].proposed);

  auto impossible = [](const VectorXd&) { return -std::numeric_limits<double>::infinity(); };
  const auto r2 = metropolis_hastings(start, impossible, moves, single_step_schedule(10), engine);
  CHECK(r2.status == mh_status::no_finite_target);
  CHECK(r2.accepted == 0);
  CHECK(r2.best_state == start);

  // A NaN initial target counts as -inf: the first finite proposal is accepted.
  int calls = 0;
  auto nan_first = [&](const VectorXd& x) {
    return calls++ == 0 ? std::numeric_limits<double>::quiet_NaN() : -x.squaredNorm();
  };
  const auto r3 = metropolis_hastings(start, nan_first, moves, single_step_schedule(1), engine);
  CHECK(r3.accepted == 1);
  CHECK(r3.status == mh_status::ok);
}

TEST_CASE("MH bad input throws naming the parameter") {
  proposal_mixture<VectorXd> moves;
  moves.add("walk", 1.0, gaussian_random_walk{VectorXd::Constant(1, 1.0)});
  random_engine engine(1);
  const VectorXd x = VectorXd::Zero(2);
  CHECK_THROWS_NAMING(metropolis_hastings(x, log_mixture, proposal_mixture<VectorXd>{},
                                          single_step_schedule(10), engine),
                      "moves");
  CHECK_THROWS_NAMING(metropolis_hastings(x, log_mixture, moves, single_step_schedule(0), engine),
                      "iterations");
  CHECK_THROWS_NAMING(metropolis_hastings(x, log_mixture, moves, mh_schedule{}, engine),
                      "schedule.steps");
  mh_schedule unknown{{}, {{"nope", 5}}};
  CHECK_THROWS_NAMING(metropolis_hastings(x, log_mixture, moves, unknown, engine),
                      "schedule.steps.group");
  CHECK_THROWS_NAMING(
      metropolis_hastings(x, log_mixture, moves, single_step_schedule(5), engine, mh_options{0.0}),
      "options.temperature");
  // Probabilities that do not sum to a positive number.
  proposal_mixture<VectorXd> zero;
  zero.add("walk", 0.0, gaussian_random_walk{VectorXd::Constant(1, 1.0)});
  CHECK_THROWS_NAMING(metropolis_hastings(x, log_mixture, zero, single_step_schedule(5), engine),
                      "moves.probability");
  // A move allowed only in group "b" leaves an "a" step with nothing to run.
  proposal_mixture<VectorXd> only_b;
  only_b.add("walk", 1.0, gaussian_random_walk{VectorXd::Constant(1, 1.0)}, {"b"});
  CHECK_THROWS_NAMING(metropolis_hastings(x, log_mixture, only_b, groups_schedule(), engine),
                      "moves.probability");
  // Negative and NaN probabilities are refused when added.
  proposal_mixture<VectorXd> bad;
  CHECK_THROWS_NAMING(bad.add("w", -1.0, gaussian_random_walk{}), "probability");
  CHECK_THROWS_NAMING(
      bad.add("w", std::numeric_limits<double>::quiet_NaN(), gaussian_random_walk{}),
      "probability");
  CHECK(bad.empty());
  std::vector<VectorXd> none;
  CHECK_THROWS_NAMING(metropolis_hastings_chains(std::span<const VectorXd>(none), log_mixture,
                                                 moves, single_step_schedule(5), engine),
                      "initial");
}
