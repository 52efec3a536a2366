// The chapter-6 stereo arm tracker (estimators/stereo_arm_tracker.hpp) on 320x240 stereo
// frames generated as make_data --stereo-eval makes them (a two-arm motion at 2.4 m, the
// disparity rounded to 1/16 px as the PGM files store it), with the published
// configuration (default options: 600 particles, 8 layers, a restart every 10 frames) on
// one core. A timed frame is one track() call: the depth head detector, the anchor, the
// box removal and the APF; the frames cycle through a 20-frame sequence, so restarts (one
// frame in 10) are in the average as they are in a run. The first frame (from nothing, more
// layers) is untimed.
//
//   build/release/bench/bench_stereo --benchmark_filter=BM_stereo_tracker_frame
//       --benchmark_min_time=2 --benchmark_repetitions=5

#include <articulate/core/execution.hpp>
#include <articulate/detect/non_torso_points.hpp>
#include <articulate/estimators/stereo_arm_tracker.hpp>
#include <articulate/sim/colour_camera.hpp>
#include <articulate/sim/generator.hpp>
#include <articulate/sim/stereo.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace {

using namespace articulate;

struct stereo_sequence {
  pinhole_camera camera;
  std::vector<image<float>> depth;
};

const stereo_sequence& sequence() {
  static const stereo_sequence s = [] {
    const sim::subject_shape shape = sim::subject('C');
    const std::uint64_t seed = 6403;
    random_engine motion_engine = make_stream(seed, 0);
    random_engine room_engine = make_stream(seed, 1);
    sim::motion_options mo;
    mo.kind = sim::motion_kind::two_arm;
    mo.distance = 2.4;
    const sim::scene_generator gen(shape, sim::motion(mo, shape, motion_engine),
                                   sim::make_room({}, room_engine));
    sim::colour_options colour;
    colour.width = 320;
    colour.height = 240;
    const sim::stereo_options stereo;
    stereo_sequence out;
    out.camera = colour.camera();
    for (int i = 0; i < 20; ++i) {
      const double t = static_cast<double>(i) / 15.0;
      random_engine noise = make_stream(seed, 100 + static_cast<std::uint64_t>(i));
      image<float> d = sim::render_disparity(stereo, colour, gen.scene_at(t), sim::appearance{},
                                             sim::illumination{}, noise);
      for (index_t k = 0; k < d.size(); ++k)
        d.data()[k] = std::round(std::clamp(d.data()[k] * 16.0f, 0.0f, 65535.0f)) / 16.0f;
      out.depth.push_back(depth_from_disparity(d, out.camera, stereo.baseline));
    }
    return out;
  }();
  return s;
}

void BM_stereo_tracker_frame(benchmark::State& state) {
  const stereo_sequence& s = sequence();
  stereo_arm_tracker<> tracker(s.camera);
  (void)tracker.track({s.depth.front(), {}});  // from nothing: untimed
  std::size_t f = 1, frames = 0;
  double evaluations = 0, points = 0, poses = 0, head_ms = 0, apf_ms = 0;
  for (auto _ : state) {
    const stereo_arm_frame_result r = tracker.track({s.depth[f], {}});
    benchmark::DoNotOptimize(r.best.score);
    f = (f + 1) % s.depth.size();
    ++frames;
    evaluations += static_cast<double>(r.evaluations);
    points += static_cast<double>(r.non_torso_points);
    poses += r.has_pose() ? 1 : 0;
    head_ms += r.head_ms;
    apf_ms += r.apf_ms;
  }
  const double n = static_cast<double>(std::max<std::size_t>(frames, 1));
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
  state.counters["evaluations"] = evaluations / n;
  state.counters["points"] = points / n;
  state.counters["pose_rate"] = poses / n;
  state.counters["head_ms"] = head_ms / n;
  state.counters["apf_ms"] = apf_ms / n;
}

}  // namespace

BENCHMARK(BM_stereo_tracker_frame)
    ->Name("BM_stereo_tracker_frame/320x240")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK_MAIN();
