// Benchmarks of the colour-photograph pose estimator (estimators/image_pose_estimator.hpp)
// on a generated 640x480 scene: a person facing the camera (skin head with a hair cap,
// shirt, bare forearms), head 40 px wide, on blocky textured clutter. One thread.
// BM_estimate_image_learned/640x480 adds the bundled ch. 5 part detectors
// (examples/data/detectors/part_detectors.txt) to the colour costs, as estimate_image does.
#include <articulate/core/random.hpp>
#include <articulate/detect/colour_head_finder.hpp>
#include <articulate/detect/silhouette_head_finder.hpp>
#include <articulate/estimators/image_pose_estimator.hpp>
#include <articulate/imgproc/appearance_models.hpp>

#include <benchmark/benchmark.h>

#include "common/part_detector_text.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <string>

using namespace articulate;

namespace {

void fill_segment(image<rgb8>& img, const point2d& a, const point2d& b, double width, rgb8 c) {
  const point2d d = b - a;
  const double len2 = std::max(1e-9, d.squaredNorm());
  const double r = width / 2;
  const auto x0 = static_cast<index_t>(std::max(0.0, std::min(a.x(), b.x()) - r));
  const auto x1 = static_cast<index_t>(
      std::min(static_cast<double>(img.cols() - 1), std::max(a.x(), b.x()) + r));
  const auto y0 = static_cast<index_t>(std::max(0.0, std::min(a.y(), b.y()) - r));
  const auto y1 = static_cast<index_t>(
      std::min(static_cast<double>(img.rows() - 1), std::max(a.y(), b.y()) + r));
  for (index_t y = y0; y <= y1; ++y)
    for (index_t x = x0; x <= x1; ++x) {
      const point2d p(static_cast<double>(x), static_cast<double>(y));
      const double t = std::clamp((p - a).dot(d) / len2, 0.0, 1.0);
      if ((a + t * d - p).norm() <= r) img(y, x) = c;
    }
}

image<rgb8> person_scene() {
  const index_t w = 640, h = 480;
  image<rgb8> img(h, w);
  random_engine g(11);
  // 16x16 blocks of random muted colours (no skin hue), with per-pixel noise.
  std::vector<rgb8> blocks(static_cast<std::size_t>((w / 16) * (h / 16)));
  for (auto& b : blocks) {
    const double u = uniform01(g);
    const double v = uniform01(g);
    b = rgb8{static_cast<std::uint8_t>(80 + 60 * u), static_cast<std::uint8_t>(110 + 80 * v),
             static_cast<std::uint8_t>(120 + 100 * u)};
  }
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x) {
      const rgb8 b = blocks[static_cast<std::size_t>((y / 16) * (w / 16) + x / 16)];
      const double n = 20.0 * (uniform01(g) - 0.5);
      auto c = [&](std::uint8_t v) {
        return static_cast<std::uint8_t>(std::clamp(static_cast<double>(v) + n, 0.0, 255.0));
      };
      img(y, x) = rgb8{c(b.r), c(b.g), c(b.b)};
    }
  const double hw = 40, cx = 320, top = 70;
  const rgb8 skin{220, 170, 140}, hair{40, 30, 25}, shirt{170, 40, 40};
  const point2d neck(cx, top + 1.55 * hw), pelvis(cx, top + 5.75 * hw);
  const point2d sl = neck + point2d(1.1 * hw, 0.3 * hw), sr = neck + point2d(-1.1 * hw, 0.3 * hw);
  const point2d el = sl + point2d(1.3 * hw, 1.7 * hw), er = sr + point2d(-1.8 * hw, 1.2 * hw);
  const point2d hl = el + point2d(1.4 * hw, -1.3 * hw), hr = er + point2d(0.3 * hw, 1.9 * hw);
  fill_segment(img, neck, pelvis, 2.3 * hw, shirt);
  fill_segment(img, neck, sl, 0.7 * hw, shirt);
  fill_segment(img, neck, sr, 0.7 * hw, shirt);
  fill_segment(img, sl, el, 0.75 * hw, shirt);
  fill_segment(img, sr, er, 0.75 * hw, shirt);
  fill_segment(img, el, hl, 0.55 * hw, skin);
  fill_segment(img, er, hr, 0.55 * hw, skin);
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x) {
      const double dx = (static_cast<double>(x) - cx) / (0.5 * hw);
      const double dy = (static_cast<double>(y) - (top + 0.625 * hw)) / (0.625 * hw);
      if (dx * dx + dy * dy <= 1.0) img(y, x) = dy < -0.45 ? hair : skin;
    }
  return img;
}

void BM_estimate_image(benchmark::State& state) {
  const image<rgb8> img = person_scene();
  const image_pose_estimator<> estimator;
  std::size_t people = 0;
  for (auto _ : state) {
    const auto r = estimator.estimate(img);
    people = r.people.size();
    benchmark::DoNotOptimize(people);
  }
  state.counters["people"] = static_cast<double>(people);
}
BENCHMARK(BM_estimate_image)->Name("BM_estimate_image/640x480")->Unit(benchmark::kMillisecond);

void BM_estimate_image_learned(benchmark::State& state) {
  const image<rgb8> img = person_scene();
  io::part_detector_file f;
  try {
    f = io::load_part_detectors(std::string(ARTICULATE_SOURCE_DIR) +
                                "/examples/data/detectors/part_detectors.txt");
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  const image_pose_estimator<no_face_source, detect::colour_head_finder, learned_colour_costs>
      estimator({}, {}, learned_colour_costs(f.detectors));
  std::size_t people = 0;
  for (auto _ : state) {
    const auto r = estimator.estimate(img);
    people = r.people.size();
    benchmark::DoNotOptimize(people);
  }
  state.counters["people"] = static_cast<double>(people);
}
BENCHMARK(BM_estimate_image_learned)
    ->Name("BM_estimate_image_learned/640x480")
    ->Unit(benchmark::kMillisecond);

void BM_colour_head_finder(benchmark::State& state) {
  const image<rgb8> img = person_scene();
  const detect::colour_head_finder finder;
  for (auto _ : state) benchmark::DoNotOptimize(finder(img));
}
BENCHMARK(BM_colour_head_finder)
    ->Name("BM_colour_head_finder/640x480")
    ->Unit(benchmark::kMillisecond);

void BM_silhouette_head_finder(benchmark::State& state) {
  const image<rgb8> img = person_scene();
  const detect::silhouette_head_finder finder;
  for (auto _ : state) benchmark::DoNotOptimize(finder(img));
}
BENCHMARK(BM_silhouette_head_finder)
    ->Name("BM_silhouette_head_finder/640x480")
    ->Unit(benchmark::kMillisecond);

void BM_appearance_models(benchmark::State& state) {
  const image<rgb8> img = person_scene();
  for (auto _ : state)
    benchmark::DoNotOptimize(learn_appearance_models(img, rect{300, 70, 40, 50}));
}
BENCHMARK(BM_appearance_models)
    ->Name("BM_appearance_models/640x480")
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
