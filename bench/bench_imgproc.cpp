// Image measurements: Canny, Sobel and integral images, and (when OpenCV is found)
// cv::Canny, cv::Sobel and cv::integral on the identical input in the same binary,
// single-threaded. At exit the binary prints the ratio ours / OpenCV per benchmark
// (CPU time, which a shared machine disturbs less than wall time).
//
// Input: a procedurally generated natural-like 8-bit image (smooth random blobs,
// multi-octave value-noise texture, and a person-like figure), fixed seed.
// Comparisons use the same output semantics:
//  - Canny: no pre-smoothing (sigma = 0), L2 gradient, thresholds 50 / 150, 3x3 Sobel;
//    the counter `agree` is the fraction of edge pixels (union) both detectors mark.
//  - Sobel: dx and dy of the 8-bit image into float (CV_32F), both derivatives.
//    BM_sobel_s16 / BM_opencv_sobel_s16 time the exact int16 output (CV_16S).
//  - integral: 8-bit input into a double table (CV_64F), BM_integral_int32 into an int32
//    table (CV_32S), BM_integral_squared the plain and the squared double tables (what
//    cv::integral(src, sum, sqsum, CV_64F, CV_64F) computes in one call; ours builds the
//    two tables one after the other).
//  - Canny: the counter `differ` is the number of pixels where the two edge maps differ
//    (0 = identical).
#include <articulate/core/random.hpp>
#include <articulate/imgproc/canny.hpp>
#include <articulate/imgproc/colour_histogram.hpp>
#include <articulate/imgproc/integral_image.hpp>
#include <articulate/imgproc/sobel.hpp>
#include <articulate/imgproc/thinning.hpp>

#include <benchmark/benchmark.h>

#if defined(ARTICULATE_HAVE_OPENCV)
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#endif

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace {

using namespace articulate;

// Bilinearly interpolated lattice noise in [0, 1] with `cell` pixels per lattice cell.
image<float> value_noise(random_engine& g, index_t w, index_t h, index_t cell) {
  const index_t gw = w / cell + 2, gh = h / cell + 2;
  image<float> lattice(gh, gw);
  for (index_t i = 0; i < lattice.size(); ++i) lattice.data()[i] = static_cast<float>(uniform01(g));
  image<float> out(h, w);
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x) {
      const double fx = double(x) / double(cell), fy = double(y) / double(cell);
      const auto ix = static_cast<index_t>(fx), iy = static_cast<index_t>(fy);
      const double tx = fx - double(ix), ty = fy - double(iy);
      const double sx = tx * tx * (3 - 2 * tx), sy = ty * ty * (3 - 2 * ty);  // smoothstep
      const double top = lattice(iy, ix) * (1 - sx) + lattice(iy, ix + 1) * sx;
      const double bottom = lattice(iy + 1, ix) * (1 - sx) + lattice(iy + 1, ix + 1) * sx;
      out(y, x) = static_cast<float>(top * (1 - sy) + bottom * sy);
    }
  return out;
}

// A natural-like test image: background blobs + texture + a figure (head, torso, arms).
image<std::uint8_t> natural_image(index_t w, index_t h, std::uint64_t seed = 2024) {
  random_engine g(seed);
  image<double> acc = image<double>::Constant(h, w, 110.0);
  const double scale = double(w) / 640.0;
  for (int b = 0; b < 40; ++b) {  // smooth random blobs
    const double cx = uniform(g, 0, double(w)), cy = uniform(g, 0, double(h));
    const double s = uniform(g, 15, 90) * scale, a = uniform(g, -60, 60);
    for (index_t y = 0; y < h; ++y)
      for (index_t x = 0; x < w; ++x) {
        const double dx = double(x) - cx, dy = double(y) - cy;
        acc(y, x) += a * std::exp(-(dx * dx + dy * dy) / (2 * s * s));
      }
  }
  const image<float> n1 = value_noise(g, w, h, std::max<index_t>(2, index_t(32 * scale)));
  const image<float> n2 = value_noise(g, w, h, std::max<index_t>(2, index_t(8 * scale)));
  const image<float> n3 = value_noise(g, w, h, 2);
  acc += 40.0 * (n1.cast<double>() - 0.5) + 20.0 * (n2.cast<double>() - 0.5) +
         12.0 * (n3.cast<double>() - 0.5);
  // The figure: head (ellipse), torso (rounded box), two arms (thick segments).
  const double cx = 0.5 * double(w), top = 0.18 * double(h);
  const auto inside_segment = [](double x, double y, double x0, double y0, double x1, double y1,
                                 double r) {
    const double vx = x1 - x0, vy = y1 - y0;
    const double t = std::clamp(((x - x0) * vx + (y - y0) * vy) / (vx * vx + vy * vy), 0.0, 1.0);
    const double dx = x - x0 - t * vx, dy = y - y0 - t * vy;
    return dx * dx + dy * dy < r * r;
  };
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x) {
      const double X = double(x), Y = double(y);
      const double hx = (X - cx) / (0.055 * double(w)), hy = (Y - top) / (0.09 * double(h));
      if (hx * hx + hy * hy < 1) {
        acc(y, x) = 190 + 15 * hx;  // shaded face
      } else if (std::abs(X - cx) < 0.12 * double(w) && Y > top + 0.1 * double(h) &&
                 Y < 0.95 * double(h)) {
        acc(y, x) = 60 + 25 * n2(y, x);  // dark shirt with texture
      } else if (inside_segment(X, Y, cx - 0.11 * double(w), top + 0.14 * double(h),
                                cx - 0.25 * double(w), 0.45 * double(h), 0.03 * double(w)) ||
                 inside_segment(X, Y, cx - 0.25 * double(w), 0.45 * double(h), cx - 0.2 * double(w),
                                0.2 * double(h), 0.025 * double(w)) ||
                 inside_segment(X, Y, cx + 0.11 * double(w), top + 0.14 * double(h),
                                cx + 0.2 * double(w), 0.7 * double(h), 0.03 * double(w))) {
        acc(y, x) = 175 + 20 * n1(y, x);  // bare arms
      }
    }
  return acc.round().max(0.0).min(255.0).cast<std::uint8_t>();
}

constexpr index_t sizes[2][2] = {{640, 480}, {176, 144}};

canny_options bench_canny_options() {
  canny_options o;
  o.sigma = 0;
  o.l2_gradient = true;
  o.low_threshold = 50;
  o.high_threshold = 150;
  return o;
}

void per_pixel(benchmark::State& state, index_t w, index_t h) {
  state.SetItemsProcessed(state.iterations() * w * h);
  state.counters["ns_per_pixel"] = benchmark::Counter(
      double(state.iterations() * w * h), benchmark::Counter::kIsRate | benchmark::Counter::kInvert,
      benchmark::Counter::OneK::kIs1000);
}

void bm_canny(benchmark::State& state, index_t w, index_t h) {
  const image<std::uint8_t> img = natural_image(w, h);
  image<std::uint8_t> edges(h, w);
  const canny_options o = bench_canny_options();
  for (auto _ : state) {
    canny(img, view(edges), o);
    benchmark::DoNotOptimize(edges.data());
    benchmark::ClobberMemory();
  }
  state.counters["edge_fraction"] = double((edges.cast<int>() > 0).count()) / double(w * h);
  per_pixel(state, w, h);
}

void bm_sobel(benchmark::State& state, index_t w, index_t h) {
  const image<std::uint8_t> img = natural_image(w, h);
  image<float> gx(h, w), gy(h, w);
  for (auto _ : state) {
    sobel(img, view(gx), view(gy));
    benchmark::DoNotOptimize(gx.data());
    benchmark::DoNotOptimize(gy.data());
    benchmark::ClobberMemory();
  }
  per_pixel(state, w, h);
}

void bm_sobel_s16(benchmark::State& state, index_t w, index_t h) {
  const image<std::uint8_t> img = natural_image(w, h);
  image<std::int16_t> gx(h, w), gy(h, w);
  for (auto _ : state) {
    sobel(img, view(gx), view(gy));
    benchmark::DoNotOptimize(gx.data());
    benchmark::DoNotOptimize(gy.data());
    benchmark::ClobberMemory();
  }
  per_pixel(state, w, h);
}

template <class Accumulator>
void bm_integral(benchmark::State& state, index_t w, index_t h) {
  const image<std::uint8_t> img = natural_image(w, h);
  integral_image<Accumulator> table;
  for (auto _ : state) {
    table.assign(img);  // reuses the table, as cv::integral reuses `sum`
    benchmark::DoNotOptimize(table.table().data());
    benchmark::ClobberMemory();
  }
  per_pixel(state, w, h);
}
void bm_integral_squared(benchmark::State& state, index_t w, index_t h) {
  const image<std::uint8_t> img = natural_image(w, h);
  integral_image<double> table;
  squared_integral_image<double> squared;
  for (auto _ : state) {
    table.assign(img);
    squared.assign(img);
    benchmark::DoNotOptimize(table.table().data());
    benchmark::DoNotOptimize(squared.table().data());
    benchmark::ClobberMemory();
  }
  per_pixel(state, w, h);
}

// Growth with size: square-ish images of n pixels (4:3), for ->Complexity().
void BM_canny_scaling(benchmark::State& state) {
  const auto w = static_cast<index_t>(state.range(0)), h = w * 3 / 4;
  const image<std::uint8_t> img = natural_image(w, h);
  image<std::uint8_t> edges(h, w);
  const canny_options o = bench_canny_options();
  for (auto _ : state) {
    canny(img, view(edges), o);
    benchmark::DoNotOptimize(edges.data());
  }
  state.SetComplexityN(w * h);
  per_pixel(state, w, h);
}
BENCHMARK(BM_canny_scaling)->Arg(160)->Arg(320)->Arg(640)->Arg(1280)->Complexity(benchmark::oN);

void BM_integral_scaling(benchmark::State& state) {
  const auto w = static_cast<index_t>(state.range(0)), h = w * 3 / 4;
  const image<std::uint8_t> img = natural_image(w, h);
  integral_image<double> table;
  for (auto _ : state) {
    table.assign(img);
    benchmark::DoNotOptimize(table.table().data());
  }
  state.SetComplexityN(w * h);
  per_pixel(state, w, h);
}
BENCHMARK(BM_integral_scaling)->Arg(160)->Arg(320)->Arg(640)->Arg(1280)->Complexity(benchmark::oN);

// Disc sums of eq. 5.8 at the feature radii of ch. 5 (r = 4 .. 16 px at 176x144 scale).
void BM_disc_sum(benchmark::State& state) {
  const image<std::uint8_t> img = natural_image(176, 144);
  const integral_image<double> table(img);
  const double r = double(state.range(0));
  double total = 0;
  index_t i = 0;
  for (auto _ : state) {
    total += table.disc_sum(double(20 + i % 130), double(10 + (i / 130) % 120), r);
    ++i;
  }
  benchmark::DoNotOptimize(total);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_disc_sum)->Arg(4)->Arg(8)->Arg(16);

// Skeleton of a person-like silhouette (the bright figure of natural_image) at
// 176x144, the hand-candidate step of sec. 7.3.3.2.
void BM_thin(benchmark::State& state) {
  const index_t w = state.range(0), h = state.range(1);
  const image<std::uint8_t> img = natural_image(w, h);
  const image<std::uint8_t> mask = (img.cast<int>() > 170).cast<std::uint8_t>();
  image<std::uint8_t> skeleton(h, w);
  thinning_result r;
  for (auto _ : state) {
    r = thin(mask, view(skeleton));
    benchmark::DoNotOptimize(skeleton.data());
  }
  state.counters["iterations"] = double(r.iterations);
  per_pixel(state, w, h);
}
BENCHMARK(BM_thin)->Args({176, 144})->Args({640, 480});

// Back-projection of a hue-saturation skin model (sec. 3.2.1).
void BM_back_project_hs(benchmark::State& state) {
  const index_t w = state.range(0), h = state.range(1);
  const image<std::uint8_t> grey = natural_image(w, h);
  image<rgb8> img(h, w);
  for (index_t i = 0; i < img.size(); ++i) {
    const int v = grey.data()[i];
    img.data()[i] = rgb8{std::uint8_t(v), std::uint8_t(v * 3 / 4), std::uint8_t(v / 2)};
  }
  hs_histogram_model model;
  model.train(view(img).sub(w / 3, 0, w / 3, h / 3));
  image<float> out(h, w);
  for (auto _ : state) {
    model.back_project(img, view(out));
    benchmark::DoNotOptimize(out.data());
  }
  per_pixel(state, w, h);
}
BENCHMARK(BM_back_project_hs)->Args({176, 144})->Args({640, 480});

#if defined(ARTICULATE_HAVE_OPENCV)
cv::Mat as_mat(const image<std::uint8_t>& img) {
  return cv::Mat(int(img.rows()), int(img.cols()), CV_8UC1, const_cast<std::uint8_t*>(img.data()));
}

void bm_opencv_canny(benchmark::State& state, index_t w, index_t h) {
  cv::setNumThreads(1);
  const image<std::uint8_t> img = natural_image(w, h);
  const cv::Mat src = as_mat(img);
  cv::Mat edges;
  const canny_options o = bench_canny_options();
  for (auto _ : state) {
    cv::Canny(src, edges, o.low_threshold, o.high_threshold, 3, true);
    benchmark::DoNotOptimize(edges.data);
    benchmark::ClobberMemory();
  }
  // Agreement with ours on the same input.
  const image<std::uint8_t> ours = canny(img, o);
  index_t both = 0, either = 0;
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x) {
      const bool a = ours(y, x) != 0, b = edges.at<std::uint8_t>(int(y), int(x)) != 0;
      both += a && b;
      either += a || b;
    }
  state.counters["agree"] = either == 0 ? 1.0 : double(both) / double(either);
  state.counters["differ"] = double(either - both);
  per_pixel(state, w, h);
}

void bm_opencv_sobel(benchmark::State& state, index_t w, index_t h, int depth) {
  cv::setNumThreads(1);
  const image<std::uint8_t> img = natural_image(w, h);
  const cv::Mat src = as_mat(img);
  cv::Mat gx, gy;
  for (auto _ : state) {
    cv::Sobel(src, gx, depth, 1, 0, 3, 1, 0, cv::BORDER_REFLECT_101);
    cv::Sobel(src, gy, depth, 0, 1, 3, 1, 0, cv::BORDER_REFLECT_101);
    benchmark::DoNotOptimize(gx.data);
    benchmark::DoNotOptimize(gy.data);
    benchmark::ClobberMemory();
  }
  per_pixel(state, w, h);
}

void bm_opencv_integral(benchmark::State& state, index_t w, index_t h, int depth) {
  cv::setNumThreads(1);
  const image<std::uint8_t> img = natural_image(w, h);
  const cv::Mat src = as_mat(img);
  cv::Mat sum;
  for (auto _ : state) {
    cv::integral(src, sum, depth);
    benchmark::DoNotOptimize(sum.data);
    benchmark::ClobberMemory();
  }
  per_pixel(state, w, h);
}
void bm_opencv_integral_squared(benchmark::State& state, index_t w, index_t h) {
  cv::setNumThreads(1);
  const image<std::uint8_t> img = natural_image(w, h);
  const cv::Mat src = as_mat(img);
  cv::Mat sum, sqsum;
  for (auto _ : state) {
    cv::integral(src, sum, sqsum, CV_64F, CV_64F);
    benchmark::DoNotOptimize(sum.data);
    benchmark::DoNotOptimize(sqsum.data);
    benchmark::ClobberMemory();
  }
  per_pixel(state, w, h);
}
#endif

std::string size_name(index_t w, index_t h) { return std::to_string(w) + "x" + std::to_string(h); }

void register_all() {
  for (const auto& s : sizes) {
    const index_t w = s[0], h = s[1];
    const std::string n = size_name(w, h);
    benchmark::RegisterBenchmark(("BM_canny/" + n).c_str(), bm_canny, w, h);
#if defined(ARTICULATE_HAVE_OPENCV)
    benchmark::RegisterBenchmark(("BM_opencv_canny/" + n).c_str(), bm_opencv_canny, w, h);
#endif
    benchmark::RegisterBenchmark(("BM_sobel/" + n).c_str(), bm_sobel, w, h);
#if defined(ARTICULATE_HAVE_OPENCV)
    benchmark::RegisterBenchmark(("BM_opencv_sobel/" + n).c_str(), bm_opencv_sobel, w, h, CV_32F);
#endif
    benchmark::RegisterBenchmark(("BM_sobel_s16/" + n).c_str(), bm_sobel_s16, w, h);
#if defined(ARTICULATE_HAVE_OPENCV)
    benchmark::RegisterBenchmark(("BM_opencv_sobel_s16/" + n).c_str(), bm_opencv_sobel, w, h,
                                 CV_16S);
#endif
    benchmark::RegisterBenchmark(("BM_integral/" + n).c_str(), bm_integral<double>, w, h);
#if defined(ARTICULATE_HAVE_OPENCV)
    benchmark::RegisterBenchmark(("BM_opencv_integral/" + n).c_str(), bm_opencv_integral, w, h,
                                 CV_64F);
#endif
    benchmark::RegisterBenchmark(("BM_integral_int32/" + n).c_str(), bm_integral<std::int32_t>, w,
                                 h);
#if defined(ARTICULATE_HAVE_OPENCV)
    benchmark::RegisterBenchmark(("BM_opencv_integral_int32/" + n).c_str(), bm_opencv_integral, w,
                                 h, CV_32S);
#endif
    benchmark::RegisterBenchmark(("BM_integral_squared/" + n).c_str(), bm_integral_squared, w, h);
#if defined(ARTICULATE_HAVE_OPENCV)
    benchmark::RegisterBenchmark(("BM_opencv_integral_squared/" + n).c_str(),
                                 bm_opencv_integral_squared, w, h);
#endif
  }
}

// Console output as usual, plus the table of ratios ours / OpenCV at the end.
class ratio_reporter : public benchmark::ConsoleReporter {
 public:
  // With --benchmark_repetitions the median of the repetitions, otherwise the one run.
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      if (run.error_occurred) continue;
      const std::string name = run.run_name.str();
      const bool median = run.run_type == Run::RT_Aggregate && run.aggregate_name == "median";
      if (median || (run.run_type == Run::RT_Iteration && !medians_.count(name))) {
        times_[name] = run.GetAdjustedCPUTime();
        if (median) medians_.insert(name);
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
  void print_ratios() const {
    bool header = false;
    for (const auto& [name, t] : times_) {
      const auto slash = name.find('/');
      if (name.rfind("BM_opencv_", 0) == 0 || slash == std::string::npos) continue;
      const std::string peer = "BM_opencv_" + name.substr(3);
      const auto it = times_.find(peer);
      if (it == times_.end()) continue;
      if (!header)
        std::printf(
            "\nratio ours / OpenCV (CPU time: single-threaded, robust to a loaded machine)\n");
      header = true;
      std::printf("  %-28s %6.2f\n", name.c_str(), t / it->second);
    }
  }

 private:
  std::map<std::string, double> times_;
  std::set<std::string> medians_;
};

}  // namespace

int main(int argc, char** argv) {
  register_all();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  ratio_reporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.print_ratios();
  benchmark::Shutdown();
  return 0;
}
