// Distance transforms: ours against OpenCV's, single thread, same binary, same input.
//
// Input: Canny edges (articulate::canny) of a procedurally generated natural-like image
// (smooth random blobs, texture, a person-like figure; fixed seed), at 640x480 and
// 176x144 (BM_edt_sparse: isolated random feature pixels instead, the sparse end).
// OpenCV's distanceTransform measures the distance to the nearest ZERO pixel, so it gets
// the inverted edge map; before timing, main() checks once that our exact
// distances equal OpenCV's DIST_MASK_PRECISE ones (to 1e-3) so the comparison is fair.
// At the end the ratios ours / OpenCV are printed.
//
// Counters: ns_per_px, CPU ns per pixel; x_memcpy (the exact transforms), the time over
// that of one memcpy of the transform's output (4 bytes a pixel, 8 with the nearest map)
// on this machine: the memory floor of writing the result. BM_edt/sweep/N runs the
// exact EDT from 128x96 to 2048x1536 (N = width) and fits the growth (->Complexity).
// BM_edt/* also report, from the distances (outside the timing), mean_distance_px, the
// mean distance to the nearest edge pixel, and offsets_per_block, the column offsets the
// row pass searches per 16-pixel block (pairs of offsets until k^2 exceeds the block's
// largest squared distance, at most 128): the input's scale, which the row pass's cost
// follows.
#include <articulate/core/image.hpp>
#include <articulate/core/random.hpp>
#include <articulate/distance/chamfer_distance_transform.hpp>
#include <articulate/distance/euclidean_distance_transform.hpp>
#include <articulate/distance/generalized_distance_transform.hpp>
#include <articulate/imgproc/canny.hpp>

#include <benchmark/benchmark.h>

#if defined(ARTICULATE_HAVE_OPENCV)
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#endif

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

using namespace articulate;

namespace {

// A deterministic natural-like grey image: smooth blobs of random brightness, fine
// value-noise texture, and a bright figure (head, torso, two arms) in front.
image<std::uint8_t> make_scene(index_t w, index_t h, std::uint64_t seed) {
  random_engine engine(seed);
  image<float> img = image<float>::Constant(h, w, 110.0f);
  const double s = static_cast<double>(w) / 640.0;  // features scale with the image
  for (int i = 0; i < 120; ++i) {
    const double cx = uniform(engine, 0, static_cast<double>(w)),
                 cy = uniform(engine, 0, static_cast<double>(h));
    // Soft-edged discs (objects) and wide Gaussian bumps (shading).
    const double r = uniform(engine, 8, 80) * s, amp = uniform(engine, -70, 70);
    const bool disc = i % 2 == 0;
    for (index_t y = 0; y < h; ++y)
      for (index_t x = 0; x < w; ++x) {
        const double dx = static_cast<double>(x) - cx, dy = static_cast<double>(y) - cy;
        const double rr = std::sqrt(dx * dx + dy * dy);
        if (disc)
          img(y, x) += static_cast<float>(amp / (1.0 + std::exp((rr - r) / 1.5)));
        else if (rr < 3 * r)
          img(y, x) += static_cast<float>(amp * std::exp(-rr * rr / (r * r)));
      }
  }
  // Texture: bilinear value noise on a 5-pixel lattice plus per-pixel grain.
  const index_t gw = w / 5 + 2, gh = h / 5 + 2;
  image<float> lattice(gh, gw);
  for (index_t i = 0; i < lattice.size(); ++i)
    lattice.data()[i] = static_cast<float>(uniform(engine, -45, 45));
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x) {
      const index_t gx = x / 5, gy = y / 5;
      const float fx = static_cast<float>(x % 5) / 5.0f, fy = static_cast<float>(y % 5) / 5.0f;
      const float v = (1 - fy) * ((1 - fx) * lattice(gy, gx) + fx * lattice(gy, gx + 1)) +
                      fy * ((1 - fx) * lattice(gy + 1, gx) + fx * lattice(gy + 1, gx + 1));
      img(y, x) += v + static_cast<float>(uniform(engine, -4, 4));
    }
  // The figure: an elliptical head, a torso and two arm segments.
  auto segment_distance = [](double px, double py, double ax, double ay, double bx, double by) {
    const double vx = bx - ax, vy = by - ay;
    const double t = std::clamp(((px - ax) * vx + (py - ay) * vy) / (vx * vx + vy * vy), 0.0, 1.0);
    return std::hypot(px - ax - t * vx, py - ay - t * vy);
  };
  const double W = static_cast<double>(w), H = static_cast<double>(h);
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x) {
      const double px = static_cast<double>(x), py = static_cast<double>(y);
      const double head = std::hypot((px - 0.5 * W) / (0.06 * W), (py - 0.22 * H) / (0.1 * H));
      const bool torso = std::abs(px - 0.5 * W) < 0.12 * W && py > 0.33 * H && py < 0.95 * H;
      const bool arm_l =
          segment_distance(px, py, 0.38 * W, 0.38 * H, 0.22 * W, 0.62 * H) < 0.03 * W ||
          segment_distance(px, py, 0.22 * W, 0.62 * H, 0.30 * W, 0.45 * H) < 0.025 * W;
      const bool arm_r =
          segment_distance(px, py, 0.62 * W, 0.38 * H, 0.80 * W, 0.30 * H) < 0.03 * W;
      if (head < 1.0)
        img(y, x) = 200.0f + 10.0f * static_cast<float>(head);
      else if (torso || arm_l || arm_r)
        img(y, x) = 0.6f * img(y, x) + 70.0f;
    }
  return img.max(0.0f).min(255.0f).cast<std::uint8_t>();
}

struct input_set {
  image<std::uint8_t> edges;  // 1 = feature
  image<float> cost;          // a float cost image for the generalized DT
#if defined(ARTICULATE_HAVE_OPENCV)
  cv::Mat inverted;  // 0 = feature, for cv::distanceTransform
#endif
};

#if defined(ARTICULATE_HAVE_OPENCV)
// 0 at the features, 255 elsewhere: OpenCV's distanceTransform measures to zero pixels.
cv::Mat inverted(const image<std::uint8_t>& edges) {
  cv::Mat m(static_cast<int>(edges.rows()), static_cast<int>(edges.cols()), CV_8UC1);
  for (index_t y = 0; y < edges.rows(); ++y)
    for (index_t x = 0; x < edges.cols(); ++x)
      m.at<std::uint8_t>(static_cast<int>(y), static_cast<int>(x)) = edges(y, x) != 0 ? 0 : 255;
  return m;
}
#endif

const input_set& inputs(index_t w, index_t h) {
  static std::map<std::pair<index_t, index_t>, input_set> cache;
  auto it = cache.find({w, h});
  if (it != cache.end()) return it->second;
  input_set in;
  const image<std::uint8_t> scene = make_scene(w, h, 20261214);
  image<std::uint8_t> edges(h, w);
  canny(scene, view(edges), canny_options{});
  in.edges = (edges != 0).cast<std::uint8_t>();
  // Cost: the truncated edge distance plus texture, impossible (+inf) in a border band,
  // as a stand-in for a part-detector response map.
  image<float> d(h, w);
  distance_transform(in.edges, view(d), truncated_output{12.0f});
  in.cost = d + scene.cast<float>() * 0.05f;
  in.cost.leftCols(std::max<index_t>(1, w / 20))
      .setConstant(std::numeric_limits<float>::infinity());
#if defined(ARTICULATE_HAVE_OPENCV)
  in.inverted = inverted(in.edges);
#endif
  return cache.emplace(std::pair{w, h}, std::move(in)).first->second;
}

// CPU ns of one memcpy of `bytes` bytes between two buffers (the fastest of several
// batches), cached per size: the memory floor the x_memcpy counter compares with.
double memcpy_ns(std::size_t bytes) {
  static std::map<std::size_t, double> cache;
  const auto it = cache.find(bytes);
  if (it != cache.end()) return it->second;
  std::vector<unsigned char> a(bytes, 1), b(bytes, 2);
  const int copies = static_cast<int>(std::max<std::size_t>(8, (std::size_t{64} << 20) / bytes));
  double best = 1e300;
  for (int batch = 0; batch < 5; ++batch) {
    const std::clock_t start = std::clock();
    for (int i = 0; i < copies; ++i) {
      std::memcpy(i % 2 ? a.data() : b.data(), i % 2 ? b.data() : a.data(), bytes);
      benchmark::ClobberMemory();
    }
    best = std::min(best, 1e9 * static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC /
                              static_cast<double>(copies));
  }
  return cache[bytes] = best;
}

// Records CPU ns per pixel (process CPU time of the timed loop / iterations / pixels; CPU
// rather than wall time because the shared machine is often overloaded) as ns_per_px, and
// with output_bytes > 0 the time over that of a memcpy of the output as x_memcpy.
template <class F>
void timed(benchmark::State& state, index_t pixels, F&& body, std::size_t output_bytes = 0) {
  const std::clock_t start = std::clock();
  for (auto _ : state) body();
  const double ns = 1e9 * static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
  state.counters["ns_per_px"] =
      benchmark::Counter(ns / static_cast<double>(pixels), benchmark::Counter::kAvgIterations);
  if (output_bytes > 0)
    state.counters["x_memcpy"] =
        benchmark::Counter(ns / memcpy_ns(output_bytes), benchmark::Counter::kAvgIterations);
  state.SetItemsProcessed(state.iterations() * pixels);
}

// The mean_distance_px and offsets_per_block counters of a squared distance image.
void distance_counters(benchmark::State& state, const image<float>& d2) {
  const index_t w = d2.cols(), h = d2.rows();
  double distance = 0, offsets = 0, blocks = 0;
  for (index_t y = 0; y < h; ++y)
    for (index_t x0 = 0; x0 < w; x0 += 16) {
      float largest = 0;
      for (index_t x = x0; x < std::min(w, x0 + 16); ++x) {
        largest = std::max(largest, d2(y, x));
        distance += std::sqrt(static_cast<double>(d2(y, x)));
      }
      int k = 1;
      while (k < 128 && static_cast<float>(k * k) <= largest) k += 2;
      offsets += k - 1;
      blocks += 1;
    }
  state.counters["mean_distance_px"] = distance / static_cast<double>(w * h);
  state.counters["offsets_per_block"] = offsets / blocks;
}

// A sparse input: isolated feature pixels at random, one per 10,000 pixels (mean distance
// about 50 px, as on a depth image's few edges), fixed seed. The row pass's cost follows
// the distances, so this is its other end from the dense Canny scene.
const input_set& sparse_inputs(index_t w, index_t h) {
  static std::map<std::pair<index_t, index_t>, input_set> cache;
  auto it = cache.find({w, h});
  if (it != cache.end()) return it->second;
  input_set in;
  in.edges = image<std::uint8_t>::Zero(h, w);
  random_engine engine(20261224);
  const index_t count = std::max<index_t>(1, w * h / 10000);
  for (index_t i = 0; i < count; ++i) {
    const double x = uniform(engine, 0, static_cast<double>(w));
    const double y = uniform(engine, 0, static_cast<double>(h));
    in.edges(static_cast<index_t>(y), static_cast<index_t>(x)) = 1;
  }
#if defined(ARTICULATE_HAVE_OPENCV)
  in.inverted = inverted(in.edges);
#endif
  return cache.emplace(std::pair{w, h}, std::move(in)).first->second;
}

// The exact EDT of `source`'s edges (inputs: the dense scene; sparse_inputs).
void bm_edt(benchmark::State& state, index_t w, index_t h,
            const input_set& (*source)(index_t, index_t)) {
  const input_set& in = source(w, h);
  image<float> out(h, w);
  timed(
      state, w * h,
      [&] {
        squared_distance_transform(in.edges, view(out));
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
      },
      static_cast<std::size_t>(w * h) * sizeof(float));
  distance_counters(state, out);
}

void bm_edt_nearest(benchmark::State& state, index_t w, index_t h) {
  const input_set& in = inputs(w, h);
  image<float> out(h, w);
  image<std::int32_t> nearest(h, w);
  timed(
      state, w * h,
      [&] {
        squared_distance_transform(in.edges, view(out), view(nearest));
        benchmark::DoNotOptimize(out.data());
        benchmark::DoNotOptimize(nearest.data());
        benchmark::ClobberMemory();
      },
      static_cast<std::size_t>(w * h) * (sizeof(float) + sizeof(std::int32_t)));
}

void bm_gdt(benchmark::State& state, index_t w, index_t h) {
  const input_set& in = inputs(w, h);
  image<float> out(h, w);
  image<std::int32_t> arg(h, w);
  const gdt_options options{0.05f, 0.2f, 0.08f, -0.1f};  // a deformation cost as in sec. 3.2.2
  timed(state, w * h, [&] {
    generalized_distance_transform(in.cost, view(out), view(arg), options);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  });
}

void bm_chamfer(benchmark::State& state, index_t w, index_t h, chamfer_metric metric) {
  const input_set& in = inputs(w, h);
  image<float> out(h, w);
  const cost_transform_options options{metric};
  timed(state, w * h, [&] {
    cost_distance_transform(in.cost, view(out), options);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  });
}

// The ->Complexity() sweep of the exact EDT over image sizes (4:3, side w).
void bm_edt_sweep(benchmark::State& state) {
  const index_t w = state.range(0), h = w * 3 / 4;
  const input_set& in = inputs(w, h);
  image<float> out(h, w);
  timed(
      state, w * h,
      [&] {
        squared_distance_transform(in.edges, view(out));
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
      },
      static_cast<std::size_t>(w * h) * sizeof(float));
  distance_counters(state, out);
  state.SetComplexityN(w * h);
}

#if defined(ARTICULATE_HAVE_OPENCV)
void bm_opencv_edt(benchmark::State& state, index_t w, index_t h, int mask,
                   const input_set& (*source)(index_t, index_t)) {
  const input_set& in = source(w, h);
  cv::Mat out;
  timed(
      state, w * h,
      [&] {
        cv::distanceTransform(in.inverted, out, cv::DIST_L2, mask, CV_32F);
        benchmark::DoNotOptimize(out.data);
        benchmark::ClobberMemory();
      },
      static_cast<std::size_t>(w * h) * sizeof(float));
}

void bm_opencv_edt_labels(benchmark::State& state, index_t w, index_t h) {
  const input_set& in = inputs(w, h);
  cv::Mat out, labels;
  timed(
      state, w * h,
      [&] {
        cv::distanceTransform(in.inverted, out, labels, cv::DIST_L2, 5, cv::DIST_LABEL_PIXEL);
        benchmark::DoNotOptimize(out.data);
        benchmark::DoNotOptimize(labels.data);
        benchmark::ClobberMemory();
      },
      static_cast<std::size_t>(w * h) * (sizeof(float) + sizeof(std::int32_t)));
}

// Our exact distances must equal OpenCV's precise transform, or the timings compare
// different things.
bool check_against_opencv(index_t w, index_t h) {
  const input_set& in = inputs(w, h);
  image<float> ours(h, w);
  distance_transform(in.edges, view(ours), euclidean_output{});
  cv::Mat theirs;
  cv::distanceTransform(in.inverted, theirs, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  double worst = 0;
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x)
      worst = std::max(worst, std::abs(static_cast<double>(ours(y, x)) -
                                       theirs.at<float>(static_cast<int>(y), static_cast<int>(x))));
  const double density =
      static_cast<double>(in.edges.cast<double>().sum()) / static_cast<double>(w * h);
  std::fprintf(stderr, "input %ldx%ld: %.2f%% edge pixels; max |ours - OpenCV precise| = %.2g px\n",
               static_cast<long>(w), static_cast<long>(h), 100.0 * density, worst);
  return worst <= 1e-3;
}
#endif

// Console output plus, at the end, the ratio ours / OpenCV of each compared pair.
class ratio_reporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    // With --benchmark_repetitions the median is used, otherwise the single run.
    for (const Run& run : runs) {
      const std::string name = run.run_name.str();
      const bool median = run.run_type == Run::RT_Aggregate && run.aggregate_name == "median";
      if (median || (run.run_type == Run::RT_Iteration && !medians_.count(name))) {
        times_[name] = {run.GetAdjustedRealTime(), run.GetAdjustedCPUTime()};
        if (median) medians_.insert(name);
      }
    }
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    const std::pair<const char*, const char*> pairs[] = {
        {"BM_edt", "BM_opencv_edt"},
        {"BM_edt_nearest", "BM_opencv_edt_labels"},
        {"BM_edt_sparse", "BM_opencv_edt_sparse"},
        {"BM_chamfer_5_7_11", "BM_opencv_edt_mask5"},
        {"BM_chamfer_3_4", "BM_opencv_edt_mask3"}};
    bool header = false;
    for (const char* size : {"640x480", "176x144"})
      for (const auto& [ours, theirs] : pairs) {
        const auto a = times_.find(std::string(ours) + "/" + size);
        const auto b = times_.find(std::string(theirs) + "/" + size);
        if (a == times_.end() || b == times_.end()) continue;
        if (!header) std::printf("\nratio ours / OpenCV (same run; real time, CPU time):\n");
        header = true;
        std::printf("  %-26s / %-28s real %.3f  cpu %.3f\n",
                    (std::string(ours) + "/" + size).c_str(),
                    (std::string(theirs) + "/" + size).c_str(), a->second.first / b->second.first,
                    a->second.second / b->second.second);
      }
  }

 private:
  std::map<std::string, std::pair<double, double>> times_;  // real, CPU
  std::set<std::string> medians_;
};

}  // namespace

int main(int argc, char** argv) {
  const std::pair<index_t, index_t> sizes[] = {{640, 480}, {176, 144}};
#if defined(ARTICULATE_HAVE_OPENCV)
  cv::setNumThreads(1);
  for (const auto& [w, h] : sizes)
    if (!check_against_opencv(w, h)) {
      std::fprintf(stderr,
                   "our EDT differs from OpenCV's precise transform: comparison is not fair\n");
      return 1;
    }
#endif
  for (const auto& [w, h] : sizes) {
    const std::string size = std::to_string(w) + "x" + std::to_string(h);
    benchmark::RegisterBenchmark(("BM_edt/" + size).c_str(), bm_edt, w, h, inputs);
    benchmark::RegisterBenchmark(("BM_edt_nearest/" + size).c_str(), bm_edt_nearest, w, h);
    benchmark::RegisterBenchmark(("BM_edt_sparse/" + size).c_str(), bm_edt, w, h, sparse_inputs);
    benchmark::RegisterBenchmark(("BM_gdt/" + size).c_str(), bm_gdt, w, h);
    benchmark::RegisterBenchmark(("BM_l1/" + size).c_str(), bm_chamfer, w, h, chamfer_metric::l1);
    benchmark::RegisterBenchmark(("BM_chamfer_3_4/" + size).c_str(), bm_chamfer, w, h,
                                 chamfer_metric::chamfer_3_4);
    benchmark::RegisterBenchmark(("BM_chamfer_5_7_11/" + size).c_str(), bm_chamfer, w, h,
                                 chamfer_metric::chamfer_5_7_11);
#if defined(ARTICULATE_HAVE_OPENCV)
    benchmark::RegisterBenchmark(("BM_opencv_edt/" + size).c_str(), bm_opencv_edt, w, h,
                                 cv::DIST_MASK_PRECISE, inputs);
    benchmark::RegisterBenchmark(("BM_opencv_edt_labels/" + size).c_str(), bm_opencv_edt_labels, w,
                                 h);
    benchmark::RegisterBenchmark(("BM_opencv_edt_sparse/" + size).c_str(), bm_opencv_edt, w, h,
                                 cv::DIST_MASK_PRECISE, sparse_inputs);
    benchmark::RegisterBenchmark(("BM_opencv_edt_mask3/" + size).c_str(), bm_opencv_edt, w, h, 3,
                                 inputs);
    benchmark::RegisterBenchmark(("BM_opencv_edt_mask5/" + size).c_str(), bm_opencv_edt, w, h, 5,
                                 inputs);
#endif
  }
  benchmark::RegisterBenchmark("BM_edt/sweep", bm_edt_sweep)
      ->RangeMultiplier(2)
      ->Range(128, 2048)
      ->Complexity(benchmark::oN);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  ratio_reporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
