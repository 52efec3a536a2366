// Bad arguments at the learning layer's entry points: an exception naming the parameter,
// never an out-of-range access.
#include <articulate/learn/boosted_classifier.hpp>
#include <articulate/learn/feature_pool.hpp>

#include "test_support.hpp"

#include <cstddef>
#include <span>
#include <vector>

using namespace articulate;

TEST_CASE("boosted_classifier::score: a sample shorter than the selected features is rejected") {
  const boosted_classifier model{5, {weak_hypothesis{4, {0.0f}, {-1.0, 2.0}}}};
  const std::vector<float> one{1.0f};
  CHECK_THROWS_NAMING(model.score(std::span<const float>(one)), "features");
  CHECK_THROWS_NAMING(model.classify(std::span<const float>(one)), "features");
  const std::vector<float> full{0, 0, 0, 0, 1.0f};
  CHECK(model.score(std::span<const float>(full)) == 2.0);
}

TEST_CASE("dense_feature_pool: samples x features that wraps around is rejected") {
  const std::size_t big = std::size_t{1} << 32;
  CHECK_THROWS_NAMING(dense_feature_pool(std::span<const float>(), big, big), "samples * features");
  const std::vector<float> six(6, 0.5f);
  const dense_feature_pool pool(six, 2, 3);
  CHECK(pool.sample_count() == 2);
  CHECK_THROWS_NAMING(dense_feature_pool(six, 4, 3), "values");
}
