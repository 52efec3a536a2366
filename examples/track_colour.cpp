// Tracks a person's arms in a colour sequence: the chapter-3 forearm tracker (default) or
// the chapter-4 tree sequence estimator.
//   track_colour --input SEQ_DIR --output CSV [--method forearm|tree] [--top N] [--seed N]
//                [--overlay DIR] [--states CSV] [--head blob|finder] [--redetect-interval N]
//                [--quiet]
// SEQ_DIR holds rgb/000000.ppm, rgb/000001.ppm, ... (binary PPM, one size). The output is
// the joints CSV `frame,joint,u,v,z` (z = nan: colour has no depth) with every joint of
// every frame, nan where the estimator has no position (a frame without a pose is all
// nan). With --top N (tree only; the forearm tracker has one answer, written as rank 1) the
// layout is `frame,rank,joint,u,v,z` with the N best candidates, rank 1 first. --states CSV
// writes the forearm tracker's per-arm state and model per frame (Fig. 3.12(c)). --overlay
// DIR draws the estimate on each frame (DIR/NNNNNN.ppm). --redetect-interval N sets the
// forearm tracker's forearm_tracker_options::redetect_interval. Progress and per-frame timing go
// to stderr. Exit 0 on a sequence it could read.
#include "common/cli.hpp"
#include "common/pnm.hpp"
#include "common/progress.hpp"
#include "common/sequence_io.hpp"

#include <articulate/estimators/forearm_tracker.hpp>
#include <articulate/estimators/tree_sequence_estimator.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <optional>
#include <string>
#include <vector>

using namespace articulate;

namespace {

void put(std::ostream& out, double v) {
  if (std::isnan(v))
    out << "nan";
  else
    out << v;
}

void draw_segment(image<io::rgb8>& img, point2d a, point2d b, io::rgb8 colour) {
  if (!a.allFinite() || !b.allFinite()) return;
  const double n = std::max({std::abs(b.x() - a.x()), std::abs(b.y() - a.y()), 1.0});
  for (double k = 0; k <= n; k += 1) {
    const point2d p = a + (k / n) * (b - a);
    const auto x = static_cast<index_t>(std::lround(p.x())),
               y = static_cast<index_t>(std::lround(p.y()));
    for (index_t dy = -1; dy <= 1; ++dy)
      for (index_t dx = -1; dx <= 1; ++dx)
        if (x + dx >= 0 && y + dy >= 0 && x + dx < img.cols() && y + dy < img.rows())
          img(y + dy, x + dx) = colour;
  }
}

}  // namespace

int main(int argc, char** argv) try {
  const io::command_line cli(argc, argv,
                             {io::flag("help"),
                              {"input"},
                              {"output"},
                              {"method"},
                              {"top"},
                              {"seed"},
                              {"overlay"},
                              {"states"},
                              {"head"},
                              {"redetect-interval"},
                              io::flag("quiet")});
  if (cli.has("help")) {
    std::cout << "usage: track_colour --input SEQ_DIR --output CSV [--method forearm|tree] "
                 "[--top N] [--seed N] [--overlay DIR] [--states CSV] [--head blob|finder] "
                 "[--redetect-interval N] [--quiet]\n"
                 "  SEQ_DIR        rgb/NNNNNN.ppm frames of one size\n"
                 "  --method       forearm (chapter 3, default) or tree (chapter 4, sec. 4.7)\n"
                 "  --top N        ranked output frame,rank,joint,u,v,z with N in [1, 255]\n"
                 "  --seed N       seed (the estimators are deterministic; kept for the common "
                 "command line)\n"
                 "  --overlay DIR  write each frame with the estimate drawn on it\n"
                 "  --states CSV   forearm: frame,arm,state,model per frame and arm\n"
                 "  --head         the head source: blob (default: the skin-blob head source\n"
                 "                 isolated_skin_head)\n"
                 "                 or finder (detect/colour_head_finder.hpp)\n"
                 "  --redetect-interval N  forearm: frames between an arm's detections, in\n"
                 "                 [1, 1000] (default 5, the thesis's throttle; fewer finds a\n"
                 "                 lost arm sooner at a detection's cost)\n";
    return 0;
  }
  const std::string input = cli.require("input"), output = cli.require("output");
  const std::string method = cli.get("method", "forearm");
  if (method != "forearm" && method != "tree")
    throw std::runtime_error("--method must be forearm or tree, got '" + method + "'");
  const bool ranked = cli.has("top");
  const auto top = static_cast<std::size_t>(cli.get_int("top", 1, 1, 255));
  (void)cli.get_int("seed", 1, 0, std::numeric_limits<long long>::max());
  const std::string overlay = cli.get("overlay");
  const bool quiet = cli.has("quiet");
  const std::string head_source = cli.get("head", "blob");
  if (head_source != "blob" && head_source != "finder")
    throw std::runtime_error("--head must be blob or finder, got '" + head_source + "'");
  forearm_tracker_options forearm_options;
  forearm_options.redetect_interval = static_cast<int>(
      cli.get_int("redetect-interval", forearm_options.redetect_interval, 1, 1000));
  if (!std::filesystem::is_directory(input))
    throw std::runtime_error("'" + input + "': not a folder");
  const int frames = io::count_frames(input, "rgb", ".ppm");
  if (frames == 0)
    throw std::runtime_error("'" + input + "': no frames (expected rgb/000000.ppm, ...)");
  if (!overlay.empty()) std::filesystem::create_directories(overlay);

  io::atomic_output out_file(output, {input});  // whole or not at all; not inside --input
  std::ostream& out = out_file.stream();
  out << (ranked ? "frame,rank,joint,u,v,z\n" : "frame,joint,u,v,z\n") << std::setprecision(7);
  std::optional<io::atomic_output> states_file;  // --states: also whole or not at all
  if (cli.has("states")) {
    if (cli.get("states") == output) cli.fail("--states and --output must be different files");
    states_file.emplace(cli.get("states"), std::vector<std::string>{input});
    states_file->stream() << "frame,arm,state,model\n";
  }
  const auto write_pose = [&](int f, std::size_t rank, const std::array<point2d, joint_count>& j) {
    for (std::size_t k = 0; k < joint_count; ++k) {
      out << f << ',';
      if (ranked) out << rank << ',';
      out << joint_names[k] << ',';
      put(out, j[k].x());
      out << ',';
      put(out, j[k].y());
      out << ",nan\n";
    }
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::array<point2d, joint_count> none;
  none.fill(point2d(nan, nan));

  forearm_tracker<> forearm(forearm_options);  // isolated_skin_head (docs/colour-video.md)
  forearm_tracker<forearm_tracker_policies<colour_head_finder_source>> forearm_finder(
      forearm_options);
  tree_sequence_estimator<> tree;
  tree_sequence_estimator<tree_sequence_policies<colour_head_finder_source>> tree_finder;
  const bool finder = head_source == "finder";
  index_t width = -1, height = -1;
  double total_ms = 0;
  const io::progress_bar progress(static_cast<std::size_t>(frames), quiet);
  for (int f = 0; f < frames; ++f) {
    const std::string path = io::frame_path(input, "rgb", f, ".ppm");
    image<io::rgb8> img = io::read_ppm(path);
    if (width >= 0 && (img.cols() != width || img.rows() != height))
      throw std::runtime_error("'" + path + "': " + std::to_string(img.cols()) + "x" +
                               std::to_string(img.rows()) + ", but the frames before are " +
                               std::to_string(width) + "x" + std::to_string(height));
    width = img.cols();
    height = img.rows();
    std::vector<std::array<point2d, joint_count>> poses;
    double ms = 0;
    if (method == "forearm") {
      const forearm_frame_result r = finder ? forearm_finder.track(img) : forearm.track(img);
      ms = r.elapsed_ms;
      poses.push_back(r.joints(forearm.options().features));
      if (states_file)
        for (int a = 0; a < 2; ++a) {
          const auto& arm = r.arms[static_cast<std::size_t>(a)];
          states_file->stream() << f << ',' << (a == 0 ? "left" : "right") << ','
                                << name_of(arm.state) << ','
                                << (arm.state == arm_state::lost ? "none" : name_of(arm.model))
                                << '\n';
        }
    } else {
      const tree_sequence_result r = finder ? tree_finder.track(img) : tree.track(img);
      ms = r.elapsed_ms;
      for (std::size_t k = 0; k < std::min(top, r.candidates.size()); ++k)
        poses.push_back(r.joints(k));
    }
    total_ms += ms;
    if (poses.empty()) poses.push_back(none);
    for (std::size_t k = 0; k < (ranked ? std::max<std::size_t>(1, poses.size()) : 1); ++k)
      write_pose(f, k + 1, k < poses.size() ? poses[k] : none);
    if (!overlay.empty()) {
      const auto& j = poses.front();
      const io::rgb8 red{255, 0, 0}, green{0, 220, 0};
      const auto at = [&](joint q) { return j[index_of(q)]; };
      draw_segment(img, at(joint::shoulder_l), at(joint::elbow_l), green);
      draw_segment(img, at(joint::elbow_l), at(joint::hand_l), red);
      draw_segment(img, at(joint::shoulder_r), at(joint::elbow_r), green);
      draw_segment(img, at(joint::elbow_r), at(joint::hand_r), red);
      draw_segment(img, at(joint::top_head), at(joint::lower_neck), green);
      draw_segment(img, at(joint::lower_neck), at(joint::pelvis), green);
      io::write_ppm(io::frame_path(overlay, ".", f, ".ppm"), img);
    }
    progress.update(static_cast<std::size_t>(f + 1), total_ms / (f + 1), "ms/frame");
  }
  progress.finish();
  out_file.commit();  // every write and the close checked, then renamed over --output
  if (states_file) states_file->commit();
  return 0;
} catch (const std::exception& e) {
  std::cerr << "track_colour: " << e.what() << '\n';
  return 1;
}
