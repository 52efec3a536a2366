// Part detectors from a boosted saliency (eq. 5.1-5.3).
#include <articulate/core/random.hpp>
#include <articulate/learn/adaboost.hpp>
#include <articulate/learn/part_detector.hpp>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <limits>
#include <vector>

#include "test_support.hpp"

using namespace articulate;

namespace {

// Bright bars (limbs) on a dark background; foreground = the bars.
struct bar_image {
  image<std::uint8_t> grey, fg;
};
bar_image draw_bars(index_t w, index_t h, const std::vector<std::pair<point2d, point2d>>& bars) {
  bar_image b{image<std::uint8_t>::Constant(h, w, 30), image<std::uint8_t>::Zero(h, w)};
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x) {
      const point2d p(static_cast<double>(x), static_cast<double>(y));
      for (const auto& [a, c] : bars) {
        const point2d d = c - a;
        const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
        if ((a + t * d - p).norm() < 4.0) {
          b.grey(y, x) = 200;
          b.fg(y, x) = 1;
        }
      }
    }
  return b;
}

}  // namespace

static_assert(std::invocable<const learned_part_cost&, const point2f&, const point2f&, float>);
static_assert(std::is_convertible_v<
              std::invoke_result_t<const learned_part_cost&, const point2f&, const point2f&, float>,
              float>);
static_assert(!std::invocable<const learned_part_cost&, const point2f&, float>);

TEST_CASE("H splits into per-pair detectors that sum to H (eq. 5.1)") {
  const auto img =
      draw_bars(80, 80, {{point2d(20, 20), point2d(50, 30)}, {point2d(50, 30), point2d(60, 60)}});
  std::vector<feature_maps> images;
  const image<std::uint8_t> none;
  images.push_back(make_feature_maps(img.grey, img.fg, none));
  random_engine g(1);
  pose_feature_pool_options po;
  po.positions = 15;
  po.skin = false;
  const std::vector<joint_pair> pairs = {{0, 1}, {1, 2}};
  const auto pool = generate_pose_features(pairs, po, g);
  // Positives near the truth, negatives anywhere.
  std::vector<pose_sample> samples;
  std::vector<int> labels;
  const std::vector<point2d> truth = {point2d(20, 20), point2d(50, 30), point2d(60, 60)};
  for (int i = 0; i < 200; ++i) {
    pose_sample s{0, truth};
    const bool positive = i % 2 == 0;
    const double r = positive ? 3.0 : 25.0;
    for (auto& p : s.joints) {
      const double dy = uniform(g, -r, r);  // one draw per statement, y first (the order
      const double dx = uniform(g, -r, r);  // GCC gave point2d(uniform(), uniform()))
      p += point2d(dx, dy);
    }
    samples.push_back(s);
    labels.push_back(positive ? 1 : -1);
  }
  const pose_feature_pool fp(pool, samples, images);
  boost_options o;
  o.rounds = 30;
  const auto r = train_adaboost(fp, labels, o);
  const auto parts = split_by_pair(r.model, pool, pairs);
  REQUIRE(parts.size() == 2);
  CHECK(parts[0].model.weak.size() + parts[1].model.weak.size() == r.model.weak.size());
  CHECK(parts[0].model.weak.size() > 0);
  for (const auto& d : parts)
    for (const auto& w : d.model.weak) CHECK(w.feature < d.features.size());
  for (std::size_t i = 0; i < samples.size(); i += 7) {
    const double full = r.model.score([&](std::size_t j) { return fp(j, i); });
    const auto& s = samples[i];
    const double sum = parts[0].score(images[0], s.joints[0], s.joints[1]) +
                       parts[1].score(images[0], s.joints[1], s.joints[2]);
    CHECK(sum == doctest::Approx(full).epsilon(1e-5));
    // As search costs: -H splits the same way; -log P is the logistic loss of H_ij.
    const learned_part_cost c0(parts[0], images[0]);
    const learned_part_cost c1(parts[1], images[0], learned_cost_form::negative_log_probability);
    const point2f a = s.joints[0].cast<float>(), b = s.joints[1].cast<float>();
    const double h0 = parts[0].score(images[0], a.cast<double>(), b.cast<double>());
    CHECK(c0(a, b, 5.0f) == doctest::Approx(-h0).epsilon(1e-5));
    const double h1 = parts[1].score(images[0], s.joints[1].cast<float>().cast<double>(),
                                     s.joints[2].cast<float>().cast<double>());
    const float l1 = c1(s.joints[1].cast<float>(), s.joints[2].cast<float>(), 5.0f);
    CHECK(l1 == doctest::Approx(-std::log(std::exp(h1) / (1 + std::exp(h1)))).epsilon(1e-5));
    CHECK(l1 >= 0.0f);
  }
  // The truth is cheaper than far-off limbs.
  const learned_part_cost cost(parts[0], images[0]);
  CHECK(cost(point2f(20, 20), point2f(50, 30), 5) < cost(point2f(20, 60), point2f(40, 75), 5));
  // Huge scores stay finite as -log P.
  part_detector big = parts[0];
  for (auto& w : big.model.weak)
    for (auto& h : w.outputs) h *= 1e4;
  const learned_part_cost lp(big, images[0], learned_cost_form::negative_log_probability);
  CHECK(std::isfinite(lp(point2f(20, 20), point2f(50, 30), 5)));
  CHECK(std::isfinite(lp(point2f(5, 70), point2f(10, 75), 5)));
}

TEST_CASE("part detectors: bad input") {
  const std::vector<pair_feature> pool(3);
  boosted_classifier m{5, {weak_hypothesis{4, {}, {0.5}}}};
  CHECK_THROWS_NAMING(restrict_to_pair(m, pool, {0, 0}), "model");
  const part_detector d;
  const feature_maps empty;
  CHECK_THROWS_NAMING(learned_part_cost(d, empty), "maps");
  part_detector broken;
  broken.model.weak.push_back(weak_hypothesis{2, {}, {1.0}});
  const image<std::uint8_t> g = image<std::uint8_t>::Zero(8, 8), none;
  const auto maps = make_feature_maps(g, none, none);
  CHECK_THROWS_NAMING(learned_part_cost(broken, maps), "detector");
  // An empty detector costs 0 everywhere.
  CHECK(learned_part_cost(d, maps)(point2f(1, 1), point2f(5, 5), 3) == 0.0f);
}
