#pragma once
// Feature pools: what the booster sees of the training data (sec. 5.4, 5.6.1).
//
// The learner knows nothing about images or joints. A pool is anything that says how
// many samples and features it has and evaluates feature j on sample i; the model-based
// pose features of sec. 5.3 are one such pool (pose_feature_pool.hpp), a dense matrix of
// precomputed values is another. Evaluation order is feature-major (all samples of one
// feature, then the next), which is how the booster bins each feature once up front.

#include <articulate/core/error.hpp>

#include <concepts>
#include <cstddef>
#include <limits>
#include <span>
#include <utility>

namespace articulate {

/// A pool of `feature_count()` features over `sample_count()` samples; `p(j, i)` is the
/// value of feature j on sample i. Values must be finite (training checks).
template <class P>
concept feature_pool = requires(const P& p, std::size_t j, std::size_t i) {
  { p.feature_count() } -> std::convertible_to<std::size_t>;
  { p.sample_count() } -> std::convertible_to<std::size_t>;
  { p(j, i) } -> std::convertible_to<float>;
};

/// The default pool: a dense row-major samples x features matrix of float values that
/// the caller owns (row i = sample i). Does not copy.
class dense_feature_pool {
 public:
  dense_feature_pool(std::span<const float> values, std::size_t samples, std::size_t features)
      : values_(values), samples_(samples), features_(features) {
    // samples * features must not wrap around: 2^32 x 2^32 would pass as 0 values.
    require(features == 0 || samples <= std::numeric_limits<std::size_t>::max() / features,
            "articulate::dense_feature_pool", "samples * features", "must fit in std::size_t",
            samples);
    require(values.size() == samples * features, "articulate::dense_feature_pool", "values",
            "must hold samples * features = " + std::to_string(samples * features) + " values",
            values.size());
  }
  [[nodiscard]] std::size_t feature_count() const noexcept { return features_; }
  [[nodiscard]] std::size_t sample_count() const noexcept { return samples_; }
  [[nodiscard]] float operator()(std::size_t j, std::size_t i) const noexcept {
    return values_[i * features_ + j];
  }
  /// Sample i's feature vector (for evaluating a trained model).
  [[nodiscard]] std::span<const float> row(std::size_t i) const noexcept {
    return values_.subspan(i * features_, features_);
  }

 private:
  std::span<const float> values_;
  std::size_t samples_ = 0;
  std::size_t features_ = 0;
};

/// A pool computed on demand by a callable f(j, i) -> float (e.g. a feature evaluated on
/// an image-pose pair); holds the callable by value.
template <class F>
  requires std::invocable<const F&, std::size_t, std::size_t>
class function_feature_pool {
 public:
  function_feature_pool(F f, std::size_t samples, std::size_t features)
      : f_(std::move(f)), samples_(samples), features_(features) {}
  [[nodiscard]] std::size_t feature_count() const noexcept { return features_; }
  [[nodiscard]] std::size_t sample_count() const noexcept { return samples_; }
  [[nodiscard]] float operator()(std::size_t j, std::size_t i) const {
    return static_cast<float>(f_(j, i));
  }

 private:
  F f_;
  std::size_t samples_ = 0;
  std::size_t features_ = 0;
};

static_assert(feature_pool<dense_feature_pool>);
static_assert(!feature_pool<int>);
static_assert(!feature_pool<std::span<const float>>);

}  // namespace articulate
