// Round trip of the examples' text format for trained boosted classifiers.
#include <articulate/core/random.hpp>
#include <articulate/learn/adaboost.hpp>
#include <common/boost_model_text.hpp>

#include <sstream>
#include <stdexcept>
#include <vector>

#include "test_support.hpp"

using namespace articulate;

TEST_CASE("a trained model survives save and load exactly") {
  random_engine g(5);
  const std::size_t n = 300, m = 4;
  std::vector<float> x;
  std::vector<int> y;
  for (std::size_t i = 0; i < n; ++i) {
    float s = 0;
    for (std::size_t j = 0; j < m; ++j) {
      const auto v = static_cast<float>(normal(g));
      x.push_back(v);
      s += v * v;
    }
    y.push_back(s < 3.5f ? 1 : -1);
  }
  boost_options o;
  o.rounds = 25;
  const auto r = train_adaboost(dense_feature_pool(x, n, m), y, o);
  std::stringstream text;
  io::write_boost_model(text, r.model);
  const auto back = io::read_boost_model(text);
  CHECK(back == r.model);
  const dense_feature_pool pool(x, n, m);
  for (std::size_t i = 0; i < n; i += 37)
    CHECK(back.score(pool.row(i)) == r.model.score(pool.row(i)));
}

TEST_CASE("malformed model text is rejected") {
  const auto reject = [](const std::string& s) {
    std::istringstream in(s);
    CHECK_THROWS_AS(io::read_boost_model(in), std::runtime_error);
  };
  reject("");
  reject("articulate-boost 2\n");
  reject("articulate-boost 1\nfeatures 2\nweak 1\n5 2 0.5 1 -1\n");         // feature out of range
  reject("articulate-boost 1\nfeatures 2\nweak 1\n0 3 0.5 0.25 1 0 -1\n");  // not ascending
  reject("articulate-boost 1\nfeatures 2\nweak 1\n0 2 0.5 1\n");            // truncated
  reject("articulate-boost 1\nfeatures 2\nweak 1\n0 2 0.5x 1 -1\n");        // bad number
  std::istringstream ok("articulate-boost 1\nfeatures 2\nweak 1\n1 2 0.5 1 -1\n");
  const auto m = io::read_boost_model(ok);
  CHECK(m.weak.at(0).feature == 1);
  CHECK(m.weak[0].thresholds == std::vector<float>{0.5f});
}
