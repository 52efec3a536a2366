// Real AdaBoost against its definition (Schapire & Singer 1999; thesis eq. 5.2, sec. 5.6.4).
#include <articulate/core/execution.hpp>
#include <articulate/core/random.hpp>
#include <articulate/learn/adaboost.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <vector>

#include "test_support.hpp"

using namespace articulate;

namespace {

// Row-major samples x features data set.
struct data_set {
  std::size_t n = 0;
  std::size_t m = 0;
  std::vector<float> x;
  std::vector<int> y;
  [[nodiscard]] dense_feature_pool pool() const { return {x, n, m}; }
};

double accuracy(const boosted_classifier& model, const data_set& d) {
  const auto pool = d.pool();
  std::size_t right = 0;
  for (std::size_t i = 0; i < d.n; ++i) right += model.classify(pool.row(i)) == d.y[i] ? 1u : 0u;
  return static_cast<double>(right) / static_cast<double>(d.n);
}

// Inner disc (r < 1) positive, surrounding ring (1.3 < r < 2) negative; features x and y.
// An additive model f(x) + g(y) ~ x^2 + y^2 separates it; one stump cannot.
data_set rings(std::size_t n, std::uint64_t seed) {
  random_engine g(seed);
  data_set d{n, 2, {}, {}};
  for (std::size_t i = 0; i < n; ++i) {
    const bool positive = i % 2 == 0;
    const double r = positive ? std::sqrt(uniform01(g)) : uniform(g, 1.3, 2.0);
    const double a = uniform(g, 0.0, 2.0 * std::numbers::pi);
    d.x.push_back(static_cast<float>(r * std::cos(a)));
    d.x.push_back(static_cast<float>(r * std::sin(a)));
    d.y.push_back(positive ? 1 : -1);
  }
  return d;
}

}  // namespace

TEST_CASE("first round equals the hand computation") {
  // Feature 0 splits 3:1 / 1:3 at its median; feature 1's halves are 2:2 / 2:2.
  data_set d{8, 2, {}, {}};
  const float f0[8] = {0, 1, 2, 3, 4, 5, 6, 7};
  const float f1[8] = {0, 4, 1, 5, 2, 6, 3, 7};
  const int y[8] = {1, 1, 1, -1, -1, -1, -1, 1};
  for (int i = 0; i < 8; ++i) {
    d.x.push_back(f0[i]);
    d.x.push_back(f1[i]);
    d.y.push_back(y[i]);
  }
  boost_options o;
  o.rounds = 1;
  o.bins = 2;
  o.smoothing = 0.5;  // eps = 0.5 / 8 = 1/16
  const auto r = train_adaboost(d.pool(), d.y, o);
  REQUIRE(r.model.weak.size() == 1);
  const auto& h = r.model.weak[0];
  CHECK(h.feature == 0);
  REQUIRE(h.thresholds.size() == 1);
  CHECK(h.thresholds[0] == 3.5f);  // halfway between the 4th and 5th sorted values
  // W+_0 = 3/8, W-_0 = 1/8, W+_1 = 1/8, W-_1 = 3/8.
  const double eps = 1.0 / 16.0;
  const double h0 = 0.5 * std::log((3.0 / 8 + eps) / (1.0 / 8 + eps));  // = ln(7/3) / 2
  REQUIRE(h.outputs.size() == 2);
  CHECK(h.outputs[0] == doctest::Approx(h0).epsilon(1e-12));
  CHECK(h.outputs[1] == doctest::Approx(-h0).epsilon(1e-12));
  CHECK(h0 == doctest::Approx(0.5 * std::log(7.0 / 3.0)));
  CHECK(r.z[0] == doctest::Approx(std::sqrt(3.0) / 2.0).epsilon(1e-12));  // 2 * 2 sqrt(3/64)
  const double norm = 2.0 * (3.0 / 8 * std::exp(-h0) + 1.0 / 8 * std::exp(h0));
  CHECK(r.normalizer[0] == doctest::Approx(norm).epsilon(1e-12));
  CHECK(r.normalizer[0] >= r.z[0]);                          // smoothing only loosens the optimum
  CHECK(r.training_error[0] == doctest::Approx(2.0 / 8.0));  // samples 3 and 7 wrong
  CHECK(r.status == boost_status::completed);

  // The second round reweights: misclassified samples 3 and 7 gain weight.
  o.rounds = 2;
  const auto r2 = train_adaboost(d.pool(), d.y, o);
  REQUIRE(r2.model.weak.size() >= 1);
  CHECK(r2.model.weak[0] == h);
  // H and P as defined: H = sum h_k, P = e^H / (1 + e^H).
  const std::vector<float> x = {1.0f, 6.0f};
  const double H = r2.model.score(std::span<const float>(x));
  double manual = 0.0;
  for (const auto& w : r2.model.weak) manual += w(x[w.feature]);
  CHECK(H == doctest::Approx(manual));
  CHECK(r2.model.probability(std::span<const float>(x)) ==
        doctest::Approx(std::exp(H) / (1.0 + std::exp(H))));
}

TEST_CASE("three quantile bins: thresholds and outputs by hand") {
  // 6 samples, one feature: bins {0,1}, {2,3}, {4,5}; labels ++ / +- / --.
  data_set d{6, 1, {0, 1, 2, 3, 4, 5}, {1, 1, 1, -1, -1, -1}};
  boost_options o;
  o.rounds = 1;
  o.bins = 3;
  o.smoothing = 0.6;  // eps = 0.1
  const auto r = train_adaboost(d.pool(), d.y, o);
  const auto& h = r.model.weak.at(0);
  REQUIRE(h.thresholds.size() == 2);
  CHECK(h.thresholds[0] == 1.5f);
  CHECK(h.thresholds[1] == 3.5f);
  const double s = 1.0 / 6.0;
  CHECK(h.outputs[0] == doctest::Approx(0.5 * std::log((2 * s + 0.1) / 0.1)));
  CHECK(h.outputs[1] == doctest::Approx(0.0).epsilon(1e-12));
  CHECK(h.outputs[2] == doctest::Approx(-0.5 * std::log((2 * s + 0.1) / 0.1)));
  CHECK(r.z[0] == doctest::Approx(2.0 * std::sqrt(s * s)));  // only the middle bin is mixed
}

TEST_CASE("training error is non-increasing and bounded by the product of Z") {
  // Separable by an additive model: y = +1 iff x0 > 0.5 and x1 > 0.5, plus three noise
  // features. prod Z_t bounding the error is S&S's Theorem 1; the error falling
  // monotonically is not a theorem, but holds on such data, for every seed tried.
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    random_engine g(seed);
    data_set d{600, 5, {}, {}};
    for (std::size_t i = 0; i < d.n; ++i) {
      double v[5];
      for (double& a : v) a = uniform01(g);
      for (double a : v) d.x.push_back(static_cast<float>(a));
      d.y.push_back(v[0] > 0.5 && v[1] > 0.5 ? 1 : -1);
    }
    boost_options o;
    o.rounds = 60;
    o.bins = 32;
    o.smoothing = 1e-3;
    const auto r = train_adaboost(d.pool(), d.y, o);
    REQUIRE(r.training_error.size() >= 20);
    double bound = 1.0;
    for (std::size_t t = 0; t < r.training_error.size(); ++t) {
      bound *= r.normalizer[t];
      CHECK(r.training_error[t] <= bound + 1e-12);  // S&S Theorem 1
      CHECK(r.z[t] <= 1.0 + 1e-12);                 // Cauchy-Schwarz
      CHECK(r.normalizer[t] >= r.z[t] - 1e-12);     // Z of the exact optimum is the minimum
      if (t > 0) CHECK(r.training_error[t] <= r.training_error[t - 1]);
    }
    CHECK(r.training_error.back() == 0.0);
    CHECK(accuracy(r.model, d) == doctest::Approx(1.0 - r.training_error.back()));
  }
}

TEST_CASE("rings: boosting beats a single stump by a wide margin") {
  const auto train = rings(2000, 1);
  const auto test = rings(2000, 2);
  boost_options o;
  o.rounds = 100;
  o.bins = 32;
  const auto r = train_adaboost(train.pool(), train.y, o);
  const double boosted = accuracy(r.model, test);
  const double stump = accuracy(r.model.truncated(1), test);
  INFO("boosted ", boosted, " stump ", stump);
  CHECK(boosted > 0.93);
  CHECK(boosted > stump + 0.15);
}

TEST_CASE("early stops: separated and converged") {
  // Feature 1 separates perfectly -> every bin pure -> Z = 0.
  data_set s{4, 2, {5, 0, 5, 1, 5, 2, 5, 3}, {-1, -1, 1, 1}};
  boost_options o;
  o.bins = 2;
  const auto r = train_adaboost(s.pool(), s.y, o);
  CHECK(r.status == boost_status::separated);
  CHECK(r.model.weak.size() == 1);
  CHECK(r.model.weak[0].feature == 1);
  CHECK(r.training_error.back() == 0.0);
  // A constant feature carries nothing: round 1 learns the class prior (Z < 1 for
  // unequal classes), after which the weights are (nearly, eps shifts h) balanced and
  // Z -> 1 geometrically.
  data_set c{5, 1, {2, 2, 2, 2, 2}, {1, -1, -1, -1, 1}};
  const auto rc = train_adaboost(c.pool(), c.y, o);
  CHECK(rc.status == boost_status::converged);
  CHECK(rc.model.weak.size() <= 6);
  CHECK(rc.z[0] == doctest::Approx(2.0 * std::sqrt(0.4 * 0.6)));
  CHECK(rc.z.back() > 1.0 - o.min_gain);
}

TEST_CASE("uniform bins, thread count, progress and copies") {
  const auto d = rings(500, 3);
  boost_options o;
  o.rounds = 20;
  const auto a = train_adaboost(d.pool(), d.y, o, uniform_bins{});
  const auto b = train_adaboost(d.pool(), d.y, o, uniform_bins{}, thread_execution{2});
  CHECK(a.model == b.model);  // bit-identical for any thread count
  CHECK(a.z == b.z);
  std::size_t calls = 0;
  progress_callback cb = [&](const progress& p) {
    ++calls;
    CHECK(p.total == o.rounds);
  };
  const auto c = train_adaboost(d.pool(), d.y, o, quantile_bins{}, sequential_execution{}, cb);
  CHECK(calls == c.model.weak.size());
  auto copy = c.model;
  CHECK(copy == c.model);
  copy.weak[0].outputs[0] += 1.0;
  CHECK_FALSE(copy == c.model);
  // uniform bins split [min, max] evenly
  std::vector<float> v = {0, 1, 2, 10};
  const auto e = uniform_bins{}.edges(v, 5);
  REQUIRE(e.size() == 4);
  CHECK(e[0] == 2.0f);
  CHECK(e[3] == 8.0f);
}

TEST_CASE("bin_of and quantile edges with ties") {
  std::vector<float> v = {1, 1, 1, 1, 2, 3};
  // Quantiles 1..4 of 6 fall inside the run of ones -> moved to the first change of
  // value and merged; quantile 5 splits 2 | 3.
  const auto e = quantile_bins{}.edges(v, 6);
  REQUIRE(e.size() == 2);
  CHECK(e[0] == 1.5f);
  CHECK(e[1] == 2.5f);
  CHECK(bin_of(e, 0.0f) == 0);
  CHECK(bin_of(e, 1.5f) == 1);  // a threshold belongs to the upper bin
  CHECK(bin_of(e, 9.0f) == 2);
  CHECK(bin_of(e, std::numeric_limits<float>::quiet_NaN()) == 0);
  std::vector<float> same = {4, 4, 4};
  CHECK(quantile_bins{}.edges(same, 8).empty());
  CHECK(uniform_bins{}.edges(same, 8).empty());
}

TEST_CASE("bad input throws naming the parameter") {
  data_set d{4, 1, {0, 1, 2, 3}, {1, 1, -1, -1}};
  const boost_options o;
  const dense_feature_pool empty(std::span<const float>{}, 0, 0);
  CHECK_THROWS_NAMING(train_adaboost(empty, std::span<const int>{}, o), "pool");
  const std::vector<int> one_class = {1, 1, 1, 1};
  CHECK_THROWS_NAMING(train_adaboost(d.pool(), one_class, o), "labels");
  const std::vector<int> zero_label = {1, 0, -1, -1};
  CHECK_THROWS_NAMING(train_adaboost(d.pool(), zero_label, o), "labels");
  const std::vector<int> short_labels = {1, -1};
  CHECK_THROWS_NAMING(train_adaboost(d.pool(), short_labels, o), "labels");
  data_set nan = d;
  nan.x[2] = std::numeric_limits<float>::quiet_NaN();
  CHECK_THROWS_NAMING(train_adaboost(nan.pool(), nan.y, o), "pool");
  data_set inf = d;
  inf.x[1] = std::numeric_limits<float>::infinity();
  CHECK_THROWS_NAMING(train_adaboost(inf.pool(), inf.y, o), "pool");
  boost_options bad = o;
  bad.bins = 0;
  CHECK_THROWS_NAMING(train_adaboost(d.pool(), d.y, bad), "bins");
  bad = o;
  bad.bins = 257;
  CHECK_THROWS_NAMING(train_adaboost(d.pool(), d.y, bad), "bins");
  bad = o;
  bad.rounds = 0;
  CHECK_THROWS_NAMING(train_adaboost(d.pool(), d.y, bad), "rounds");
  bad = o;
  bad.smoothing = 0;
  CHECK_THROWS_NAMING(train_adaboost(d.pool(), d.y, bad), "smoothing");
  bad = o;
  bad.min_gain = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_NAMING(train_adaboost(d.pool(), d.y, bad), "min_gain");
  CHECK_THROWS_NAMING(bin_features(d.pool(), 0), "bins");
  CHECK_THROWS_NAMING(dense_feature_pool(d.x, 3, 1), "values");
  const binned_features none;
  CHECK_THROWS_NAMING(train_adaboost(none, d.y, o), "data");
  // One bin is legal: every hypothesis is a constant (the prior), then Z = 1 stops it.
  bad = o;
  bad.bins = 1;
  const auto r = train_adaboost(d.pool(), d.y, bad);
  CHECK(r.status == boost_status::converged);
}

TEST_CASE("bin_of equals std::upper_bound") {
  random_engine g(8);
  for (std::size_t size = 0; size < 40; ++size) {
    std::vector<float> t;
    for (std::size_t k = 0; k < size; ++k)
      t.push_back(static_cast<float>(k) + 0.5f * static_cast<float>(uniform01(g)));
    for (int q = 0; q < 60; ++q) {
      const float v = static_cast<float>(uniform(g, -2.0, static_cast<double>(size) + 2.0));
      const auto expected =
          static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), v) - t.begin());
      CHECK(bin_of(t, v) == expected);
      if (!t.empty()) {
        const float on = t[static_cast<std::size_t>(q) % t.size()];  // exactly on a threshold
        CHECK(bin_of(t, on) ==
              static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), on) - t.begin()));
      }
    }
  }
}
