#include <articulate/core/execution.hpp>
#include <articulate/core/progress.hpp>
#include <articulate/core/random.hpp>

#include "test_support.hpp"

#include <stdexcept>
#include <vector>

using namespace articulate;

template <class Policy>
std::vector<double> run_streams(const Policy& policy, std::size_t n) {
  std::vector<double> out(n);
  policy.for_each_index(n, [&](std::size_t i) {
    random_engine engine = make_stream(11, i);
    double s = 0;
    for (int k = 0; k < 100; ++k) s += normal(engine);
    out[i] = s;
  });
  return out;
}

TEST_CASE("thread count does not change results") {
  const auto one = run_streams(sequential_execution{}, 37);
  CHECK(run_streams(thread_execution{1}, 37) == one);
  CHECK(run_streams(thread_execution{2}, 37) == one);
  CHECK(run_streams(thread_execution{5}, 37) == one);
  CHECK(run_streams(thread_execution{3}, 0).empty());
}

TEST_CASE("every index runs exactly once; exceptions propagate") {
  std::vector<int> hits(1000, 0);
  thread_execution{4}.for_each_index(hits.size(), [&](std::size_t i) { ++hits[i]; });
  for (const int h : hits) CHECK(h == 1);
  CHECK_THROWS_AS(thread_execution{2}.for_each_index(100,
                                                     [](std::size_t i) {
                                                       if (i == 50) throw std::runtime_error("x");
                                                     }),
                  std::runtime_error);
  CHECK_THROWS_NAMING(thread_execution{0}, "threads");
}

TEST_CASE("progress reports") {
  std::vector<double> fractions;
  const progress_callback callback = [&](const progress& p) { fractions.push_back(p.fraction()); };
  for (std::size_t i = 1; i <= 4; ++i) report(callback, "work", i, 4);
  report(progress_callback{}, "nobody listens", 1, 2);  // an empty callback is allowed
  CHECK(fractions == std::vector<double>{0.25, 0.5, 0.75, 1.0});
  CHECK(progress{"x", 3, 0}.fraction() == 0.0);
}
