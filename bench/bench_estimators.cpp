// Frames per second of the chapter-7 range tracker on a bundled 176x144 sequence
// (the full sec. 7.3.5 schedule, 4200 evaluations per frame), with the time split.
//
// threads:1 runs one chain of 4200 iterations; threads:2 runs two chains of 2100 on two
// threads (the same number of evaluations per frame, split across cores). Results of a
// given configuration never depend on the thread count (tests/estimators). Both use the
// default options, whose likelihood sums every 3rd row (likelihood_row_step);
// BM_range_tracker_row_step/176x144/row_step:k runs one chain with every k-th row
// (k = 1: every row, eq. 7.3 as the thesis sums it).
// BM_range_tracker_iteration_scale/176x144/percent:p runs one chain with p % of every
// schedule step's iterations (range_tracker_options::iteration_scale = p / 100).
// BM_range_tracker_step_patience/176x144/patience:n runs one chain whose schedule steps end
// after n iterations without a new best pose (range_tracker_options::step_patience).
// Shape estimation (chapter 8) runs as by default: the timed frames of
// BM_range_tracker_frame come after the calibration frames (with the default
// shape_estimation_options::refine_every = 0 the shape is then fixed);
// BM_range_tracker_calibration_frame/176x144 times calibration frames only (the pose
// schedule, the width chain and the running mean), one chain.
#include <articulate/core/execution.hpp>
#include <articulate/estimators/range_tracker.hpp>

#include "common/pnm.hpp"
#include "common/sequence_io.hpp"

#include <benchmark/benchmark.h>

#include <string>
#include <vector>

namespace {

using namespace articulate;

struct bundled_sequence {
  pinhole_camera camera;
  std::vector<image<float>> frames;
};

const bundled_sequence& sequence() {
  static const bundled_sequence s = [] {
    const std::string dir = std::string(ARTICULATE_SOURCE_DIR) + "/examples/data/depth/TAM_slow_A";
    bundled_sequence b;
    b.camera = io::read_camera(dir + "/camera.txt");
    for (int f = 0; f < io::count_frames(dir, "depth", ".pgm"); ++f)
      b.frames.push_back(
          io::depth_from_millimetres(io::read_pgm(io::frame_path(dir, "depth", f, ".pgm"))));
    return b;
  }();
  return s;
}

// A tracked frame of the 4200-iteration schedule (times iteration_scale, its steps ended by
// step_patience when set) on `threads` chains, with the likelihood over every row_step-th
// row (0: the default options).
void track_frames(benchmark::State& state, unsigned threads, index_t row_step,
                  bool calibrating = false, double iteration_scale = 1.0,
                  index_t step_patience = 0) {
  const bundled_sequence& s = sequence();
  range_tracker_options o;
  if (calibrating) o.shape_estimation.calibration_frames = 100000;  // every frame calibrates
  if (row_step > 0) o.likelihood_row_step = row_step;
  o.chains = threads;
  o.iteration_scale = iteration_scale / static_cast<double>(threads);
  o.step_patience = step_patience;
  range_tracker<> tracker(s.camera, o);
  const thread_execution exec{threads};
  // The initialisation frame (3x iterations, 4 chains) is not a tracked frame: run it
  // before timing, so every timed frame is tracked from the previous pose.
  (void)tracker.track(image_view<const float>(s.frames[0]), exec);
  // Then a second's worth of tracked frames untimed: a tracker runs for minutes, and the
  // first benchmark of a run otherwise pays for the machine's warm-up (it read 3-6 % under
  // the same configuration measured later in the run).
  std::size_t frame = 1;
  for (int warm = 0; warm < 100; ++warm, frame = (frame + 1) % s.frames.size())
    (void)tracker.track(image_view<const float>(s.frames[frame]), exec);
  double detect = 0, mcmc = 0, other = 0, evaluations = 0, pixels = 0, shape_frames = 0;
  for (auto _ : state) {
    const range_frame_result r = tracker.track(image_view<const float>(s.frames[frame]), exec);
    shape_frames += r.calibrating ? 1 : 0;
    benchmark::DoNotOptimize(r.energy);
    detect += r.timing.detect_ms;
    mcmc += r.timing.mcmc_ms;
    other += r.timing.other_ms;
    evaluations += static_cast<double>(r.evaluations);
    pixels += static_cast<double>(r.dirty_pixels);
    frame = (frame + 1) % s.frames.size();
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["fps"] = benchmark::Counter(n, benchmark::Counter::kIsRate);
  state.counters["detect_ms"] = detect / n;
  state.counters["mcmc_ms"] = mcmc / n;
  state.counters["other_ms"] = other / n;
  state.counters["evaluations"] = evaluations / n;
  state.counters["dirty_px_per_eval"] = evaluations > 0 ? pixels / evaluations : 0.0;
  state.counters["shape_frames"] = shape_frames / n;  // the fraction that ran shape moves
}

void BM_range_tracker_frame(benchmark::State& state) {
  track_frames(state, static_cast<unsigned>(state.range(0)), 0);
}

// One core, every frame a calibration frame.
void BM_range_tracker_calibration_frame(benchmark::State& state) {
  track_frames(state, 1, 0, true);
}

// One core, the likelihood over every row (the thesis's eq. 7.3), every 2nd or 3rd row.
void BM_range_tracker_row_step(benchmark::State& state) { track_frames(state, 1, state.range(0)); }

// One core, a fraction of the schedule's iterations.
void BM_range_tracker_iteration_scale(benchmark::State& state) {
  track_frames(state, 1, 0, false, static_cast<double>(state.range(0)) / 100.0);
}

// One core, schedule steps ended after n iterations without a new best pose.
void BM_range_tracker_step_patience(benchmark::State& state) {
  track_frames(state, 1, 0, false, 1.0, static_cast<index_t>(state.range(0)));
}

}  // namespace

BENCHMARK(BM_range_tracker_frame)
    ->Name("BM_range_tracker_frame/176x144")
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_range_tracker_calibration_frame)
    ->Name("BM_range_tracker_calibration_frame/176x144")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_range_tracker_iteration_scale)
    ->Name("BM_range_tracker_iteration_scale/176x144")
    ->ArgName("percent")
    ->Arg(50)
    ->Arg(55)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_range_tracker_step_patience)
    ->Name("BM_range_tracker_step_patience/176x144")
    ->ArgName("patience")
    ->Arg(100)
    ->Arg(200)
    ->Arg(400)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_range_tracker_row_step)
    ->Name("BM_range_tracker_row_step/176x144")
    ->ArgName("row_step")
    ->Arg(1)
    ->Arg(2)
    ->Arg(3)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK_MAIN();
