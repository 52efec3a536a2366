// Tracks the arms through a stereo sequence (chapter 6) and writes the joints.
//
//   track_stereo --input SEQ_DIR --output FILE.csv [--particles N] [--layers L] [--seed N]
//                [--threads N] [--top N] [--heads auto|depth|colour] [--quiet]
//
// SEQ_DIR holds camera.txt (the left camera), stereo.txt ("baseline B" in metres, and
// optionally "disparity_scale S", default 16) and disparity/NNNNNN.pgm (16-bit, the
// disparity in pixels times S; 0 = no match), optionally rgb/NNNNNN.ppm (the left
// image). Without rgb/ the head comes from the depth head detector; with it from the
// colour head finder, and from the depth head detector on frames where the finder sees
// no head (--heads overrides: depth, colour, or auto = colour when rgb/ exists). Other
// files (depth/, joints.csv, model.txt) are not read.
// Writes frame,joint,u,v,z for top_head, lower_neck, shoulder_l, shoulder_r, elbow_l,
// elbow_r, hand_l and hand_r (the model has no pelvis; score with evaluate --joints),
// NaN rows for a frame without a pose; with --top N, frame,rank,joint,u,v,z for the N
// highest-scoring distinct particles of each frame (rank 1 = the pose; evaluate reads
// the layout and prints Rank 1 and Rank N).
// Per-frame timing and a progress bar go to stderr.

#include "common/cli.hpp"
#include "common/key_value_txt.hpp"
#include "common/pnm.hpp"
#include "common/progress.hpp"
#include "common/sequence_io.hpp"

#include <articulate/core/execution.hpp>
#include <articulate/detect/non_torso_points.hpp>
#include <articulate/estimators/stereo_arm_tracker.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace {

using namespace articulate;
namespace fs = std::filesystem;

constexpr const char* usage = R"(usage:
  track_stereo --input SEQ_DIR --output FILE.csv [options]

Tracks the arms through a stereo sequence (thesis chapter 6: head anchoring, head/torso
box removal, an 11-DOF arm model, an annealed particle filter).

  --input DIR        the sequence: camera.txt, stereo.txt (baseline, disparity_scale),
                     disparity/NNNNNN.pgm, optionally rgb/NNNNNN.ppm
  --output FILE      the joints: frame,joint,u,v,z (eight joints, no pelvis)
  --particles N      APF particles (default 600)
  --layers L         APF layers per frame (default 8)
  --seed N           random seed (default 1)
  --threads N        threads for the particles (default 1; the result does not depend on it)
  --top N            write the N best distinct particles per frame as frame,rank,joint,u,v,z
  --heads WHICH      head source: auto (colour when rgb/ exists, default), depth, colour
                     (colour: the depth head detector on frames without a colour head)
  --quiet            no progress bar or per-frame lines
  --help             this text
)";

/// The model's eight joints, in the order written.
constexpr joint written_joints[] = {joint::top_head,   joint::lower_neck, joint::shoulder_l,
                                    joint::shoulder_r, joint::elbow_l,    joint::elbow_r,
                                    joint::hand_l,     joint::hand_r};

struct stereo_txt {
  double baseline = 0;
  double disparity_scale = 16;
};

stereo_txt read_stereo_txt(const std::string& path) {
  if (!fs::exists(path)) throw std::runtime_error("'" + path + "': no such file (stereo.txt)");
  stereo_txt s;
  bool has_baseline = false;
  io::read_key_values(path, [&](const std::string& key, const std::string& value,
                                const io::key_value_failure& fail) {
    const double v = io::parse_key_number(key, value, fail);
    if (key == "baseline") {
      if (!(std::isfinite(v) && v > 0)) fail("baseline must be > 0 metres");
      s.baseline = v;
      has_baseline = true;
    } else if (key == "disparity_scale") {
      if (!(std::isfinite(v) && v > 0)) fail("disparity_scale must be > 0");
      s.disparity_scale = v;
    } else {
      fail("unknown key '" + key + "' (baseline, disparity_scale)");
    }
  });
  if (!has_baseline)
    throw std::runtime_error("'" + path + "': no baseline (a line 'baseline B', metres)");
  return s;
}

void write_ranked(std::ostream& out, int frame, int rank, const pinhole_camera& camera,
                  const joint_positions* joints) {
  for (const joint j : written_joints) {
    out << frame << ',';
    if (rank > 0) out << rank << ',';
    out << name_of(j) << ',';
    const point3d p = joints ? (*joints)[index_of(j)] : point3d::Constant(std::nan(""));
    if (p.allFinite() && p.z() > 0) {
      const point2d uv = camera.project(p);
      out << uv.x() << ',' << uv.y() << ',' << p.z() << '\n';
    } else {
      out << "nan,nan,nan\n";
    }
  }
}

using depth_tracker = stereo_arm_tracker<>;
using colour_tracker =
    stereo_arm_tracker<stereo_arm_tracker_policies<>::with_heads<stereo_colour_head_source>>;

}  // namespace

int main(int argc, char** argv) try {
  const io::command_line cli(argc, argv,
                             {io::flag("help"),
                              {"input"},
                              {"output"},
                              {"particles"},
                              {"layers"},
                              {"seed"},
                              {"threads"},
                              {"top"},
                              {"heads"},
                              io::flag("quiet")});
  if (cli.has("help") || argc == 1) {
    std::cout << usage;
    return argc == 1 ? 2 : 0;
  }
  const std::string input = cli.require("input"), output = cli.require("output");
  const bool quiet = cli.has("quiet");
  if (!fs::is_directory(input)) throw std::runtime_error("'" + input + "': not a directory");
  const pinhole_camera camera = io::read_camera((fs::path(input) / "camera.txt").string());
  const stereo_txt stereo = read_stereo_txt((fs::path(input) / "stereo.txt").string());
  if (!fs::is_directory(fs::path(input) / "disparity"))
    throw std::runtime_error("'" + input + "': no disparity/ folder (disparity/NNNNNN.pgm)");
  const int frames = io::count_frames(input, "disparity", ".pgm");
  if (frames == 0) throw std::runtime_error("'" + input + "/disparity': no 000000.pgm");
  const bool has_rgb = fs::exists(io::frame_path(input, "rgb", 0, ".ppm"));
  const std::string heads = cli.get("heads", "auto");
  if (heads != "auto" && heads != "depth" && heads != "colour")
    throw std::runtime_error("--heads must be auto, depth or colour");
  if (heads == "colour" && !has_rgb)
    throw std::runtime_error("--heads colour needs '" + input + "/rgb/000000.ppm'");
  const bool use_colour = heads == "colour" || (heads == "auto" && has_rgb);

  stereo_arm_tracker_options options;
  options.particles = static_cast<std::size_t>(
      cli.get_int("particles", static_cast<long long>(options.particles), 1, 100000));
  options.layers = static_cast<std::size_t>(
      cli.get_int("layers", static_cast<long long>(options.layers), 1, 100));
  options.seed =
      static_cast<std::uint64_t>(cli.get_int("seed", 1, 0, std::numeric_limits<long long>::max()));
  const auto threads = static_cast<unsigned>(cli.get_int("threads", 1, 1, 256));
  const int top = static_cast<int>(cli.get_int("top", 1, 1, 100000));
  if (cli.has("top")) {
    if (static_cast<std::size_t>(top) > options.particles)
      throw std::runtime_error("--top must not exceed --particles (" +
                               std::to_string(options.particles) + ")");
    options.top_candidates = static_cast<std::size_t>(top);
  }
  std::variant<std::monostate, depth_tracker, colour_tracker> tracker;
  if (use_colour)
    tracker.emplace<colour_tracker>(camera, options);
  else
    tracker.emplace<depth_tracker>(camera, options);
  const thread_execution exec{threads};

  io::atomic_output out_file(output, {input});  // whole or not at all; not inside --input
  std::ostream& out = out_file.stream();
  out << (cli.has("top") ? "frame,rank,joint,u,v,z\n" : "frame,joint,u,v,z\n")
      << std::setprecision(7);
  double total_ms = 0, track_ms = 0;
  int no_pose = 0, restarts = 0;
  const io::progress_bar progress(static_cast<std::size_t>(frames), quiet);
  for (int f = 0; f < frames; ++f) {
    const auto start = std::chrono::steady_clock::now();
    const std::string path = io::frame_path(input, "disparity", f, ".pgm");
    const image<std::uint16_t> raw = io::read_pgm(path);
    if (raw.cols() != camera.width || raw.rows() != camera.height)
      throw std::runtime_error("'" + path + "' is " + std::to_string(raw.cols()) + "x" +
                               std::to_string(raw.rows()) + " but camera.txt says " +
                               std::to_string(camera.width) + "x" + std::to_string(camera.height));
    image<float> disparity(raw.rows(), raw.cols());
    for (index_t k = 0; k < raw.size(); ++k)
      disparity.data()[k] = static_cast<float>(raw.data()[k] / stereo.disparity_scale);
    const image<float> depth = depth_from_disparity(disparity, camera, stereo.baseline);
    image<rgb8> left;
    if (use_colour) {
      const std::string rgb_path = io::frame_path(input, "rgb", f, ".ppm");
      if (!fs::exists(rgb_path)) throw std::runtime_error("'" + rgb_path + "': no such file");
      left = io::read_ppm(rgb_path);
      if (left.cols() != camera.width || left.rows() != camera.height)
        throw std::runtime_error("'" + rgb_path + "' is " + std::to_string(left.cols()) + "x" +
                                 std::to_string(left.rows()) + " but camera.txt says " +
                                 std::to_string(camera.width) + "x" +
                                 std::to_string(camera.height));
    }
    const stereo_frame frame{image_view<const float>(depth),
                             use_colour ? image_view<const rgb8>(left) : image_view<const rgb8>()};
    const auto tracked = std::chrono::steady_clock::now();
    const stereo_arm_frame_result r = std::visit(
        [&](auto& t) -> stereo_arm_frame_result {
          if constexpr (std::is_same_v<std::decay_t<decltype(t)>, std::monostate>)
            return {};
          else
            return t.track(frame, exec);
        },
        tracker);
    const double frame_track_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - tracked)
            .count();
    track_ms += frame_track_ms;
    if (!r.has_pose()) ++no_pose;
    if (r.restarted) ++restarts;
    if (cli.has("top")) {
      if (!r.has_pose()) write_ranked(out, f, 1, camera, nullptr);
      for (std::size_t k = 0; k < r.top.size(); ++k)
        write_ranked(out, f, static_cast<int>(k + 1), camera, &r.top[k].joints);
    } else {
      const joint_positions j = r.joints();
      write_ranked(out, f, 0, camera, r.has_pose() ? &j : nullptr);
    }
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    total_ms += ms;
    if (!quiet) {
      progress.update(static_cast<std::size_t>(f + 1), 1000.0 * (f + 1) / total_ms, "fps");
      std::cerr << " frame " << f << ": " << std::fixed << std::setprecision(1) << frame_track_ms
                << " ms (head " << r.head_ms << ", box " << r.points_ms << ", apf " << r.apf_ms
                << "; " << r.non_torso_points << " points, score " << r.best.score
                << (r.restarted ? ", restart" : "") << ")"
                << (r.has_pose() ? "" : std::string(", no pose: ") + std::string(name_of(r.status)))
                << "   " << std::defaultfloat;
    }
  }
  progress.finish();
  out_file.commit();  // every write and the close checked, then renamed over --output
  std::cerr << "track_stereo: " << frames << " frames, head from "
            << (use_colour ? "colour" : "depth") << ", " << std::fixed << std::setprecision(1)
            << track_ms / frames << " ms/frame tracking (" << 1000.0 * frames / total_ms
            << " fps with file reading), " << restarts << " restart(s), " << no_pose
            << " frame(s) without a pose\n";
  return 0;
} catch (const std::exception& e) {
  std::cerr << "track_stereo: error: " << e.what() << '\n';
  return 1;
}
