#include <articulate/core/random.hpp>
#include <articulate/imgproc/neg_log_likelihood.hpp>
#include <articulate/imgproc/skin.hpp>

#include "test_support.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

using namespace articulate;

namespace {
// Oracle: sort the positive values, zero the longest prefix of tie groups whose share
// stays within the fraction.
double oracle_threshold(const image<float>& in, double fraction, bool by_mass) {
  std::vector<float> v;
  for (index_t i = 0; i < in.size(); ++i)
    if (std::isfinite(in.data()[i]) && in.data()[i] > 0) v.push_back(in.data()[i]);
  std::sort(v.begin(), v.end());
  double total = 0;
  for (const float x : v) total += by_mass ? double(x) : 1.0;
  double below = 0, threshold = 0;
  for (std::size_t i = 0; i < v.size();) {
    std::size_t j = i;
    double tie = 0;
    while (j < v.size() && v[j] == v[i]) tie += by_mass ? double(v[j++]) : (++j, 1.0);
    if (below + tie > fraction * total) break;
    below += tie;
    threshold = v[i];
    i = j;
  }
  return threshold;
}
}  // namespace

TEST_CASE("skin normalisation zeroes the least likely 40% and rescales to [0, 1]") {
  random_engine g(31);
  for (const bool by_mass : {true, false}) {
    for (const int levels : {0, 5, 40}) {  // 0: continuous values; else few distinct (a histogram)
      CAPTURE(by_mass);
      CAPTURE(levels);
      image<float> in(37, 41);
      for (index_t i = 0; i < in.size(); ++i) {
        const double u = uniform01(g);
        in.data()[i] =
            u < 0.3
                ? 0.0f
                : static_cast<float>(
                      levels == 0 ? uniform01(g) * 0.02
                                  : double(1 + uniform_index(g, std::uint64_t(levels))) / 1000.0);
      }
      in(3, 3) = std::numeric_limits<float>::quiet_NaN();
      in(4, 4) = -1.0f;
      image<float> out(37, 41);
      skin_normalisation_options o;
      o.by_mass = by_mass;
      const skin_normalisation_result r = normalise_skin(in, view(out), o);
      CHECK(r.any_skin);
      const double t = oracle_threshold(in, 0.4, by_mass);
      CHECK(r.threshold == static_cast<float>(t));
      CHECK(r.discarded_share <= 0.4);
      CHECK(r.discarded_share > (levels == 5 ? 0.15 : 0.35));  // ties can stop the cut early
      const float mx = in.unaryExpr([](float v) { return std::isfinite(v) ? v : 0.0f; }).maxCoeff();
      CHECK(r.maximum == mx);
      for (index_t i = 0; i < in.size(); ++i) {
        const float v = std::isfinite(in.data()[i]) ? std::max(in.data()[i], 0.0f) : 0.0f;
        const float expected = double(v) <= t ? 0.0f : v / mx;
        REQUIRE(out.data()[i] == doctest::Approx(expected).epsilon(1e-6));
      }
      CHECK(out.maxCoeff() == 1.0f);
      CHECK(out.minCoeff() == 0.0f);
      // In place gives the same.
      image<float> same = in;
      normalise_skin(same, view(same), o);
      CHECK((same == out).all());
    }
  }
}

TEST_CASE("skin normalisation of an image without skin, and bad input") {
  image<float> zero = image<float>::Zero(4, 5), out(4, 5);
  const auto r = normalise_skin(zero, view(out));
  CHECK_FALSE(r.any_skin);
  CHECK(out.maxCoeff() == 0.0f);
  skin_normalisation_options o;
  o.discard_fraction = 1.0;
  CHECK_THROWS_NAMING(normalise_skin(zero, view(out), o), "discard_fraction");
  o.discard_fraction = std::nan("");
  CHECK_THROWS_NAMING(normalise_skin(zero, view(out), o), "discard_fraction");
  image<float> small(3, 5);
  CHECK_THROWS_NAMING(normalise_skin(zero, view(small)), "out");
  CHECK_THROWS_NAMING(normalise_skin(image_view<const float>(), view(out)), "likelihood");
  // discard_fraction = 0 keeps everything.
  image<float> one = image<float>::Constant(2, 2, 0.25f);
  o.discard_fraction = 0;
  CHECK(normalise_skin(one, view(one), o).zeroed == 0);
  CHECK(one.minCoeff() == 1.0f);
}

TEST_CASE("-log likelihood with a floor never produces infinities or NaN") {
  image<float> p(1, 6);
  p << 1.0f, 0.5f, 0.0f, std::numeric_limits<float>::quiet_NaN(),
      std::numeric_limits<float>::infinity(), 1e-9f;
  const image<float> c = neg_log_likelihood(p, 1e-4f);
  CHECK(c(0, 0) == 0.0f);
  CHECK(c(0, 1) == doctest::Approx(std::log(2.0)));
  const float cap = -std::log(1e-4f);
  CHECK(c(0, 2) == cap);
  CHECK(c(0, 3) == cap);
  CHECK(c(0, 4) == cap);
  CHECK(c(0, 5) == cap);
  CHECK(c.allFinite());
  CHECK_THROWS_NAMING(neg_log_likelihood(p, 0.0f), "floor");
  CHECK_THROWS_NAMING(neg_log_likelihood(p, std::nanf("")), "floor");
  image<float> wrong(2, 6);
  CHECK_THROWS_NAMING(neg_log_likelihood(p, view(wrong), 0.1f), "out");
}
