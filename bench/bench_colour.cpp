// The colour-video estimators (thesis ch. 3 and sec. 4.7) at 640x480 on drawn frames (a
// skin-coloured head and forearms, shirt-coloured torso and upper arms, a textured wall):
//  - BM_forearm_track_frame/640x480: a tracked frame of both arms, the head found near
//    the previous head by the default head source (the whole-frame search excluded: it
//    ran before the loop);
//  - BM_forearm_detect/640x480: the features of one arm's search region and the eq. 3.2
//    detection, both arms;
//  - BM_tree_sequence_frame/640x480: a frame of the sequence estimator (part costs,
//    motion mask, windows, the partial update), the head given.
#include <articulate/core/random.hpp>
#include <articulate/estimators/forearm_tracker.hpp>
#include <articulate/estimators/tree_sequence_estimator.hpp>
#include <articulate/search/limb_template.hpp>

#include <benchmark/benchmark.h>

#include <cmath>

using namespace articulate;

namespace {

constexpr rgb8 skin_c{200, 140, 110}, shirt_c{40, 70, 160};

image<rgb8> scene(double wave) {
  image<rgb8> img(480, 640);
  random_engine g(11);
  for (index_t y = 0; y < 480; ++y)
    for (index_t x = 0; x < 640; ++x) {
      const bool odd = ((x / 24) + (y / 24)) % 2 != 0;
      const auto n = static_cast<int>(uniform(g, -4.0, 4.0));
      const int base = odd ? 150 : 120;
      img(y, x) =
          rgb8{static_cast<std::uint8_t>(base + n), static_cast<std::uint8_t>(base + 10 + n),
               static_cast<std::uint8_t>(base - 10 + n)};
    }
  const auto seg = [&](point2d a, point2d b, double w, rgb8 c) {
    search::for_each_limb_span(a, b, w, 640, 480, [&](index_t y, index_t x0, index_t x1) {
      for (index_t x = x0; x <= x1; ++x) img(y, x) = c;
    });
  };
  const point2d neck(320, 190), pelvis(320, 313), sl(362, 200), sr(278, 200);
  const point2d el(398 + wave, 263), er(209, 222), hl(460 + 2 * wave, 328 - wave), hr(145, 192);
  seg(neck, pelvis, 90, shirt_c);
  seg(sl, el, 20, shirt_c);
  seg(sr, er, 20, shirt_c);
  seg(el, hl + 0.3 * (hl - el).normalized() * 21.0, 18, skin_c);
  seg(er, hr + 0.3 * (hr - er).normalized() * 21.0, 18, skin_c);
  for (index_t y = 114; y < 175; ++y)
    for (index_t x = 298; x < 341; ++x) img(y, x) = skin_c;
  return img;
}

void BM_forearm_track_frame(benchmark::State& state) {
  const image<rgb8> a = scene(0), b = scene(3);
  forearm_tracker<> t;
  (void)t.track(a);  // the whole-frame head search and the detections
  for (int k = 0; k < 6; ++k) (void)t.track(k % 2 ? a : b);
  int k = 0, tracked = 0;
  for (auto _ : state) {
    const auto r = t.track(++k % 2 ? a : b);
    tracked += r.arms[0].state == arm_state::tracking ? 1 : 0;
    benchmark::DoNotOptimize(r.arms.data());
  }
  state.counters["tracking_share"] = k > 0 ? double(tracked) / double(k) : 0;
  state.counters["fps"] = benchmark::Counter(double(k), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_forearm_track_frame)
    ->Name("BM_forearm_track_frame/640x480")
    ->Unit(benchmark::kMillisecond);

void BM_forearm_detect(benchmark::State& state) {
  const image<rgb8> a = scene(0);
  const rect head{298, 114, 43, 61};
  skin_lookup skin;
  skin.learn(view(a), head);
  const colour_forearm_options o;
  colour_features f;
  std::size_t placements = 0;
  for (auto _ : state) {
    for (const arm_side s : {arm_side::left, arm_side::right}) {
      compute_colour_features(view(a), forearm_search_region(head, s, o), skin, head, 61, o, f);
      const auto d = detect_colour_forearm(f, head, s, o);
      placements = d.placements;
      benchmark::DoNotOptimize(d.score);
    }
  }
  state.counters["placements_per_arm"] = static_cast<double>(placements);
}
BENCHMARK(BM_forearm_detect)->Name("BM_forearm_detect/640x480")->Unit(benchmark::kMillisecond);

void BM_tree_sequence_frame(benchmark::State& state) {
  const image<rgb8> a = scene(0), b = scene(3);
  tree_sequence_estimator<tree_sequence_policies<given_head>> est;
  est.policies().head.box = rect{298, 114, 43, 61};
  (void)est.track(a);  // the anchored full search
  (void)est.track(b);
  int k = 0;
  std::size_t evals = 0;
  for (auto _ : state) {
    const auto r = est.track(++k % 2 ? a : b);
    evals = r.psi_evals;
    benchmark::DoNotOptimize(r.candidates.data());
  }
  state.counters["psi_evals"] = static_cast<double>(evals);
}
BENCHMARK(BM_tree_sequence_frame)
    ->Name("BM_tree_sequence_frame/640x480")
    ->Unit(benchmark::kMillisecond);

}  // namespace
BENCHMARK_MAIN();
