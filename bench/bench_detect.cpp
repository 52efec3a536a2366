// Face detection: the Haar cascade evaluator (detect/haar_cascade_detector.hpp) and, when
// OpenCV is found, cv::CascadeClassifier::detectMultiScale on the identical 8-bit grey
// image with the same cascade file and parameters (scale factor 1.1, 3 neighbours, no size
// limits), single-threaded (cv::setNumThreads(1)). At exit the binary prints the ratio
// ours / OpenCV per benchmark (CPU time).
//
// Input of BM_face_cascade/640x480 and its peer: a 640x480 grey picture with faces, the
// first of these found: $ARTICULATE_FACE_IMAGE, opencv-doc's messi5.jpg or lena.jpg
// (resampled to 640x480), else a generated picture. The cascade: $ARTICULATE_CASCADE, else
// opencv-data's haarcascade_frontalface_default.xml. Without the cascade the benchmarks
// report an error instead of timing.
//
// Agreement (a separate mode of the same binary, run instead of the benchmarks):
//   bench_detect --agree [--cascade FILE] [--mirror] PATH...
// reads every PGM/PPM/PNG/JPEG file of the given files and folders, converts it to grey
// (BT.601 luma, as cv::cvtColor), runs both detectors and prints, per image and in total,
// how many of OpenCV's boxes ours matches at IoU >= 0.8 (and identically), and the time of
// each. --mirror also runs both on the mirrored image (the profile cascade's other side).
// It exits non-zero when fewer than 95 % of OpenCV's boxes are matched.
//
// Faces in generated scenes (another mode):
//   bench_detect --heads [--cascade FILE] DIR
// for every sequence DIR/NAME with joints.csv and rgb/NNNNNN.ppm (make_data --colour-eval
// --faces --output DIR), counts the frames where one of our detections contains the point
// 0.4 of the way from top_head to lower_neck (the middle of the face), the other boxes, and
// the found faces' widths.
#include <articulate/detect/haar_cascade_detector.hpp>

#include "common/cascade_xml.hpp"
#include "common/image_file.hpp"
#include "common/sequence_io.hpp"

#include <benchmark/benchmark.h>

#if defined(ARTICULATE_HAVE_OPENCV)
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#if __has_include(<opencv2/objdetect.hpp>)
#include <opencv2/objdetect.hpp>
#define ARTICULATE_HAVE_OPENCV_OBJDETECT 1
#endif
#endif

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace {

using namespace articulate;
namespace fs = std::filesystem;

const char* const default_cascade_dir = "/usr/share/opencv4/haarcascades/";

std::string cascade_path() {
  if (const char* env = std::getenv("ARTICULATE_CASCADE")) return env;
  return std::string(default_cascade_dir) + "haarcascade_frontalface_default.xml";
}

// A picture with faces at 640x480: the first readable candidate, resampled.
image<std::uint8_t> face_picture(index_t w, index_t h) {
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("ARTICULATE_FACE_IMAGE")) candidates.emplace_back(env);
  candidates.emplace_back("/usr/share/doc/opencv-doc/examples/data/messi5.jpg");
  candidates.emplace_back("/usr/share/doc/opencv-doc/examples/data/lena.jpg");
  for (const std::string& path : candidates) {
    if (!fs::exists(path)) continue;
    const image<std::uint8_t> grey = io::luma_of(io::read_image_file(path));
    std::vector<std::uint8_t> out;
    // Upsampling with the same bilinear resampler the detector uses.
    detail::resize_linear_exact(grey, static_cast<int>(w), static_cast<int>(h), out);
    image<std::uint8_t> img(h, w);
    std::copy(out.begin(), out.end(), img.data());
    return img;
  }
  // Fallback: smooth gradients with dark blobs (no faces; still times the full scan).
  image<std::uint8_t> img(h, w);
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x)
      img(y, x) = static_cast<std::uint8_t>((x * 7 + y * 3 + ((x / 40 + y / 30) % 2) * 80) % 256);
  return img;
}

std::optional<haar_cascade_detector>& detector() {
  static std::optional<haar_cascade_detector> d = [] {
    std::optional<haar_cascade_detector> out;
    try {
      out.emplace(io::read_cascade_xml(cascade_path()));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bench_detect: %s\n", e.what());
    }
    return out;
  }();
  return d;
}

void bm_face_cascade(benchmark::State& state, index_t w, index_t h) {
  const auto& det = detector();
  if (!det) {
    state.SkipWithError("cascade file not found (install opencv-data)");
    return;
  }
  const image<std::uint8_t> img = face_picture(w, h);
  std::size_t faces = 0;
  for (auto _ : state) {
    const auto found = det->detect(img);
    faces = found.size();
    benchmark::DoNotOptimize(found.data());
  }
  state.counters["faces"] = static_cast<double>(faces);
}

#if defined(ARTICULATE_HAVE_OPENCV_OBJDETECT)
void bm_opencv_face_cascade(benchmark::State& state, index_t w, index_t h) {
  cv::setNumThreads(1);
  cv::CascadeClassifier cc;
  if (!cc.load(cascade_path())) {
    state.SkipWithError("cascade file not found (install opencv-data)");
    return;
  }
  image<std::uint8_t> img = face_picture(w, h);
  const cv::Mat m(static_cast<int>(h), static_cast<int>(w), CV_8U, img.data());
  std::vector<cv::Rect> found;
  for (auto _ : state) {
    cc.detectMultiScale(m, found, 1.1, 3, 0);
    benchmark::DoNotOptimize(found.data());
  }
  state.counters["faces"] = static_cast<double>(found.size());
}
#endif

// Console output as usual, plus the table of ratios ours / OpenCV at the end.
class ratio_reporter : public benchmark::ConsoleReporter {
 public:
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
      if (name.rfind("BM_opencv_", 0) == 0) continue;
      const auto it = times_.find("BM_opencv_" + name.substr(3));
      if (it == times_.end()) continue;
      if (!header) std::printf("\nratio ours / OpenCV (CPU time, single-threaded)\n");
      header = true;
      std::printf("  %-28s %6.2f\n", name.c_str(), t / it->second);
    }
  }

 private:
  std::map<std::string, double> times_;
  std::set<std::string> medians_;
};

#if defined(ARTICULATE_HAVE_OPENCV_OBJDETECT)
double iou(const rect& a, const rect& b) {
  const rect i = intersect(a, b);
  const double inter = static_cast<double>(i.area());
  const double uni = static_cast<double>(a.area() + b.area()) - inter;
  return uni > 0 ? inter / uni : 0.0;
}

bool is_image_file(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".jpg" || ext == ".jpeg" || ext == ".png" || ext == ".ppm" || ext == ".pgm";
}

#endif

int agree(int argc, char** argv) {
#if !defined(ARTICULATE_HAVE_OPENCV_OBJDETECT)
  (void)argc;
  (void)argv;
  std::fprintf(stderr, "bench_detect --agree: built without OpenCV's objdetect\n");
  return 2;
#else
  std::string cascade = cascade_path();
  bool mirror = false;
  std::vector<fs::path> files;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--cascade" && i + 1 < argc) {
      cascade = argv[++i];
    } else if (a == "--mirror") {
      mirror = true;
    } else if (fs::is_directory(a)) {
      std::vector<fs::path> in;
      for (const auto& e : fs::recursive_directory_iterator(a))
        if (e.is_regular_file() && is_image_file(e.path())) in.push_back(e.path());
      std::sort(in.begin(), in.end());
      files.insert(files.end(), in.begin(), in.end());
    } else if (fs::is_regular_file(a)) {
      files.emplace_back(a);
    } else {
      std::fprintf(stderr, "bench_detect --agree: '%s' is no file, folder or option\n", a.c_str());
      return 2;
    }
  }
  if (files.empty()) {
    std::fprintf(stderr, "usage: bench_detect --agree [--cascade FILE] [--mirror] PATH...\n");
    return 2;
  }
  cv::setNumThreads(1);
  const haar_cascade_detector ours(io::read_cascade_xml(cascade));
  cv::CascadeClassifier theirs;
  if (!theirs.load(cascade)) {
    std::fprintf(stderr, "bench_detect --agree: OpenCV cannot load '%s'\n", cascade.c_str());
    return 2;
  }
  long long total = 0, matched = 0, identical = 0, extra = 0;
  double t_ours = 0, t_theirs = 0;
  using clock = std::chrono::steady_clock;
  for (const fs::path& file : files) {
    image<std::uint8_t> grey;
    try {
      grey = io::luma_of(io::read_image_file(file.string()));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "skipped: %s\n", e.what());
      continue;
    }
    for (int side = 0; side < (mirror ? 2 : 1); ++side) {
      image<std::uint8_t> img = side == 0 ? grey : image<std::uint8_t>(grey.rowwise().reverse());
      const cv::Mat m(static_cast<int>(img.rows()), static_cast<int>(img.cols()), CV_8U,
                      img.data());
      const auto t0 = clock::now();
      const std::vector<haar_detection> mine = ours.detect(img);
      const auto t1 = clock::now();
      std::vector<cv::Rect> cv_boxes;
      theirs.detectMultiScale(m, cv_boxes, 1.1, 3, 0);
      const auto t2 = clock::now();
      t_ours += std::chrono::duration<double>(t1 - t0).count();
      t_theirs += std::chrono::duration<double>(t2 - t1).count();
      long long m_here = 0, same_here = 0;
      for (const cv::Rect& c : cv_boxes) {
        const rect cr{c.x, c.y, c.width, c.height};
        double best = 0;
        bool same = false;
        for (const haar_detection& d : mine) {
          best = std::max(best, iou(cr, d.box));
          same = same || d.box == cr;
        }
        m_here += best >= 0.8;
        same_here += same;
      }
      long long extra_here = 0;
      for (const haar_detection& d : mine) {
        double best = 0;
        for (const cv::Rect& c : cv_boxes)
          best = std::max(best, iou(rect{c.x, c.y, c.width, c.height}, d.box));
        extra_here += best < 0.8;
      }
      total += static_cast<long long>(cv_boxes.size());
      matched += m_here;
      identical += same_here;
      extra += extra_here;
      std::printf("%s%s: %dx%d opencv %zu ours %zu matched %lld identical %lld extra %lld\n",
                  file.filename().string().c_str(), side ? " (mirrored)" : "",
                  static_cast<int>(img.cols()), static_cast<int>(img.rows()), cv_boxes.size(),
                  mine.size(), m_here, same_here, extra_here);
    }
  }
  const double rate = total > 0 ? static_cast<double>(matched) / static_cast<double>(total) : 1.0;
  std::printf(
      "total: opencv boxes %lld, matched at IoU >= 0.8 %lld (%.1f %%), identical %lld, ours "
      "unmatched %lld; time ours %.3f s, opencv %.3f s, ratio %.2f\n",
      total, matched, 100.0 * rate, identical, extra, t_ours, t_theirs,
      t_theirs > 0 ? t_ours / t_theirs : 0.0);
  return rate >= 0.95 ? 0 : 1;
#endif
}

int heads(int argc, char** argv) {
  std::string cascade = cascade_path();
  std::string root;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--cascade" && i + 1 < argc)
      cascade = argv[++i];
    else if (root.empty() && fs::is_directory(a))
      root = a;
    else {
      std::fprintf(stderr, "usage: bench_detect --heads [--cascade FILE] DIR\n");
      return 2;
    }
  }
  if (root.empty()) {
    std::fprintf(stderr, "usage: bench_detect --heads [--cascade FILE] DIR\n");
    return 2;
  }
  const haar_cascade_detector det(io::read_cascade_xml(cascade));
  std::vector<fs::path> sequences;
  for (const auto& e : fs::directory_iterator(root))
    if (fs::exists(e.path() / "joints.csv")) sequences.push_back(e.path());
  std::sort(sequences.begin(), sequences.end());
  int frames = 0, found = 0, other = 0, min_w = 1 << 30, max_w = 0;
  for (const fs::path& seq : sequences) {
    std::map<int, std::pair<Eigen::Vector2d, Eigen::Vector2d>> head;  // top, neck
    for (const io::joint_row& r : io::read_joints_csv((seq / "joints.csv").string())) {
      if (r.which == joint::top_head) head[r.frame].first = Eigen::Vector2d(r.u, r.v);
      if (r.which == joint::lower_neck) head[r.frame].second = Eigen::Vector2d(r.u, r.v);
    }
    int seq_found = 0, seq_frames = 0;
    for (const auto& [frame, tn] : head) {
      const std::string file = io::frame_path(seq.string(), "rgb", frame, ".ppm");
      if (!fs::exists(file)) continue;
      const Eigen::Vector2d c = tn.first + 0.4 * (tn.second - tn.first);
      bool hit = false;
      for (const haar_detection& d : det.detect(io::luma_of(io::read_image_file(file)))) {
        if (d.box.contains(static_cast<index_t>(c.x()), static_cast<index_t>(c.y()))) {
          hit = true;
          min_w = std::min(min_w, static_cast<int>(d.box.width));
          max_w = std::max(max_w, static_cast<int>(d.box.width));
        } else {
          ++other;
        }
      }
      seq_found += hit;
      ++seq_frames;
    }
    std::printf("%s: face on the head in %d of %d frames\n", seq.filename().string().c_str(),
                seq_found, seq_frames);
    found += seq_found;
    frames += seq_frames;
  }
  std::printf(
      "total: face on the head in %d of %d frames (%.1f %%), other boxes %d, widths %d..%d\n",
      found, frames, frames > 0 ? 100.0 * found / frames : 0.0, other, found > 0 ? min_w : 0,
      max_w);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && std::string(argv[1]) == "--agree") return agree(argc, argv);
  if (argc >= 2 && std::string(argv[1]) == "--heads") return heads(argc, argv);
  benchmark::RegisterBenchmark("BM_face_cascade/640x480", bm_face_cascade, 640, 480);
#if defined(ARTICULATE_HAVE_OPENCV_OBJDETECT)
  benchmark::RegisterBenchmark("BM_opencv_face_cascade/640x480", bm_opencv_face_cascade, 640, 480);
#endif
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  ratio_reporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.print_ratios();
  benchmark::Shutdown();
  return 0;
}
