// Tracks the upper body through a depth sequence (chapter 7) and writes joints.csv.
//
//   track_depth --input SEQ_DIR --output FILE.csv [--method ddmcmc|icp-lp|icp-gt]
//               [--gt-reset previous|current] [--seed N] [--threads N] [--chains N]
//               [--iterations-scale S] [--row-step K]
//               [--reinitialise-ratio R] [--jump-frames N] [--frame-by-frame] [--quiet]
//
// --frame-by-frame finds the pose of every frame on its own (the tracker forgets the
// previous pose before each frame, as for single images); ddmcmc only.
// --reinitialise-ratio sets range_tracker_options::reinitialise_energy_ratio: 1 suits
// frames seconds apart, where the last pose is a poor start (README, Kinect frames).
// --jump-frames sets range_tracker_options::reinitialise_after_jump: after a fresh start
// that won by a wide margin, this many frames are initialised afresh too (0 = never).
// SEQ_DIR holds camera.txt and depth/NNNNNN.pgm (16-bit millimetres), optionally
// model.txt (the subject's shape; else an average adult) and joints.csv (ground truth,
// needed by icp-gt, which resets to it when a joint is more than 15 px off at 176 px
// width, an oracle for comparison only). --gt-reset says which truth icp-gt compares and
// resets to at the start of a frame: `previous` (default) that of the frame the last
// estimate was made for (its joint error), so ICP still tracks into the frame; `current`
// the frame's own, which hands ICP the answer whenever the subject moves 15 px between
// frames (sec. 7.4.1 does not say which; see the README).
// A frame without a pose is written as NaN rows.
// Per-frame timing and a progress bar go to stderr.

#include "common/cli.hpp"
#include "common/model_txt.hpp"
#include "common/pnm.hpp"
#include "common/sequence_io.hpp"

#include <articulate/core/execution.hpp>
#include <articulate/estimators/icp_tracker.hpp>
#include <articulate/estimators/range_tracker.hpp>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <string>

namespace {

using namespace articulate;

/// The tracker's cylinder model of a subject described by model.txt: the hand joint is
/// the centre of the hand (half a hand beyond the wrist), the head joint its top.
body_shape cylinder_shape(const sim::subject_shape& s) {
  body_shape b;
  b.head_width = 2 * s.head_half_width;
  b.head_length = s.neck_length + s.head_height;
  b.torso_width = 2 * s.torso_half_width;
  b.torso_depth = 2 * s.torso_half_depth;
  b.torso_length = s.torso_length;
  b.shoulder_width = s.shoulder_width;
  b.upper_arm_width = 2 * s.upper_arm_radius;
  b.upper_arm_length = s.upper_arm_length;
  b.forearm_width = s.elbow_radius + s.wrist_radius;
  b.forearm_length = s.forearm_length + 0.5 * s.hand_length;
  b.shoulder_drop = s.shoulder_drop;
  return b;
}

void write_pose(std::vector<io::joint_row>& rows, int frame, const pinhole_camera& camera,
                const joint_positions* joints) {
  for (const joint j : all_joints) {
    io::joint_row r{frame, j, std::nan(""), std::nan(""), std::nan("")};
    if (joints) {
      const point3d& p = (*joints)[index_of(j)];
      if (p.z() > 0 && p.allFinite()) {
        const point2d uv = camera.project(p);
        r.u = uv.x();
        r.v = uv.y();
        r.z = p.z();
      }
    }
    rows.push_back(r);
  }
}

const char* reason_text(reinitialise_reason reason) {
  switch (reason) {
    case reinitialise_reason::fit_worsened:
      return "fit worsened";
    case reinitialise_reason::prior_strained:
      return "prior strained";
    case reinitialise_reason::after_jump:
      return "frames jumping";
    case reinitialise_reason::none:
      break;
  }
  return "none";
}

void progress_bar(int done, int total, double fps) {
  const int width = 30, filled = total > 0 ? done * width / total : width;
  std::cerr << "\r[" << std::string(static_cast<std::size_t>(filled), '#')
            << std::string(static_cast<std::size_t>(width - filled), '.') << "] " << done << "/"
            << total << "  " << static_cast<int>(fps) << " fps   " << std::flush;
}

}  // namespace

int main(int argc, char** argv) try {
  const io::command_line cli(argc, argv);
  if (cli.has("help")) {
    std::cout
        << "usage: track_depth --input SEQ_DIR --output FILE.csv [--method ddmcmc|icp-lp|icp-gt] "
           "[--gt-reset previous|current] [--seed N] [--threads N] [--chains N] "
           "[--iterations-scale S] [--row-step K] "
           "[--reinitialise-ratio R] [--jump-frames N] [--frame-by-frame] [--quiet]\n"
           "  --row-step K  the likelihood sums every K-th row of a tracked frame (default 3; 1 = "
           "every row)\n"
           "  --reinitialise-ratio R  also initialise a tracked frame afresh when its fit per "
           "pixel is over R\n"
           "                times the last frame's (default 1.3; 1 = whenever it worsened, for "
           "frames seconds\n"
           "                apart; 0 = never)\n"
           "  --jump-frames N  after a fresh start that beat the tracked pose by a wide margin "
           "(frames\n"
           "                that jump), initialise the next N frames afresh too (default 10; 0 = "
           "never)\n"
           "  --gt-reset    icp-gt checks and resets to the previous frame's truth (default) or "
           "the current one's\n";
    return 0;
  }
  const std::string input = cli.require("input"), output = cli.require("output");
  const std::string method = cli.get("method", "ddmcmc");
  if (method != "ddmcmc" && method != "icp-lp" && method != "icp-gt")
    throw std::runtime_error("--method must be ddmcmc, icp-lp or icp-gt, got '" + method + "'");
  const std::string gt_reset = cli.get("gt-reset", "previous");
  if (gt_reset != "current" && gt_reset != "previous")
    throw std::runtime_error("--gt-reset must be current or previous, got '" + gt_reset + "'");
  if (cli.has("gt-reset") && method != "icp-gt")
    throw std::runtime_error("--gt-reset needs --method icp-gt");
  const long long threads = cli.get_int("threads", 1), chains = cli.get_int("chains", 1);
  if (threads < 1 || threads > 64) throw std::runtime_error("--threads must be between 1 and 64");
  if (chains < 1 || chains > 64) throw std::runtime_error("--chains must be between 1 and 64");
  const bool quiet = cli.has("quiet"), frame_by_frame = cli.has("frame-by-frame");
  if (frame_by_frame && method != "ddmcmc")
    throw std::runtime_error(
        "--frame-by-frame needs --method ddmcmc (ICP cannot start from nothing)");

  const pinhole_camera camera = io::read_camera(input + "/camera.txt");
  const int frames = io::count_frames(input, "depth", ".pgm");
  if (frames == 0)
    throw std::runtime_error("no frames in '" + input + "/depth' (expected 000000.pgm, ...)");
  body_shape shape;
  if (std::filesystem::exists(input + "/model.txt"))
    shape = cylinder_shape(io::read_model_txt(input + "/model.txt").shape);

  // Ground truth, for icp-gt (and its first frame, for both ICP variants).
  std::map<int, joint_positions> truth;
  if (std::filesystem::exists(input + "/joints.csv")) {
    for (const auto& r : io::read_joints_csv(input + "/joints.csv"))
      truth[r.frame][index_of(r.which)] = camera.back_project(r.u, r.v, r.z);
  } else if (method == "icp-gt") {
    throw std::runtime_error("--method icp-gt needs the sequence's joints.csv");
  }

  range_tracker_options options;
  options.shape = shape;
  options.seed = static_cast<std::uint64_t>(cli.get_int("seed", 1));
  options.chains = static_cast<std::size_t>(chains);
  const long long row_step =
      cli.get_int("row-step", static_cast<long long>(options.likelihood_row_step));
  if (row_step < 1 || row_step > 8) throw std::runtime_error("--row-step must be between 1 and 8");
  options.likelihood_row_step = static_cast<index_t>(row_step);
  options.iteration_scale = cli.get_double("iterations-scale", options.iteration_scale);
  options.reinitialise_energy_ratio =
      cli.get_double("reinitialise-ratio", options.reinitialise_energy_ratio);
  const long long jump_frames =
      cli.get_int("jump-frames", static_cast<long long>(options.reinitialise_after_jump));
  if (jump_frames < 0 || jump_frames > 1000000)
    throw std::runtime_error("--jump-frames must be between 0 and 1000000");
  options.reinitialise_after_jump = static_cast<std::size_t>(jump_frames);
  range_tracker<> ddmcmc(camera, options);
  const thread_execution chains_exec{static_cast<unsigned>(threads)};
  icp_tracker_options icp_options;
  icp_options.shape = shape;
  icp_tracker icp(camera, icp_options);
  const double success_px = 15.0 * static_cast<double>(camera.width) / 176.0;

  std::vector<io::joint_row> rows;
  double total_ms = 0;
  int no_pose = 0, resets = 0;
  for (int f = 0; f < frames; ++f) {
    const auto start = std::chrono::steady_clock::now();
    const image<std::uint16_t> mm = io::read_pgm(io::frame_path(input, "depth", f, ".pgm"));
    if (mm.cols() != camera.width || mm.rows() != camera.height)
      throw std::runtime_error("frame " + std::to_string(f) + " is " + std::to_string(mm.cols()) +
                               "x" + std::to_string(mm.rows()) + " but camera.txt says " +
                               std::to_string(camera.width) + "x" + std::to_string(camera.height));
    const image<float> depth = io::depth_from_millimetres(mm);
    std::optional<joint_positions> joints;
    std::string detail;
    if (method == "ddmcmc") {
      if (frame_by_frame) ddmcmc.reset();  // no previous pose: every frame is an initialisation
      const range_frame_result r = ddmcmc.track(image_view<const float>(depth), chains_exec);
      if (r.status == range_status::tracking) joints = r.joints();
      detail = "detect " + std::to_string(r.timing.detect_ms) + " ms, mcmc " +
               std::to_string(r.timing.mcmc_ms) + " ms" +
               (r.reinitialised()
                    ? std::string(", initialised afresh too (") + reason_text(r.reason) +
                          (r.fresh_pose_kept ? "; fresh pose kept)" : "; tracked pose kept)")
                    : std::string());
    } else {
      const auto t = truth.find(f);
      if (!icp.pose() && t != truth.end()) icp.set_pose(upper_body_pose::from_joints(t->second));
      const auto reference = gt_reset == "current" ? t : truth.find(f - 1);
      if (method == "icp-gt" && reference != truth.end() && icp.pose()) {
        // Re-initialise at the start of the frame when the last estimate is too far off.
        const joint_positions last = icp.pose()->joints();
        double worst = 0;
        for (std::size_t j = 0; j < joint_count; ++j)
          worst = std::max(worst,
                           (camera.project(last[j]) - camera.project(reference->second[j])).norm());
        if (worst > success_px) {
          icp.set_pose(upper_body_pose::from_joints(reference->second));
          ++resets;
        }
      }
      const icp_frame_result r = method == "icp-lp"
                                     ? icp.track_keep_last_pose(image_view<const float>(depth))
                                     : icp.track(image_view<const float>(depth));
      if (r.status != icp_status::no_pose) joints = r.joints();
      detail = "icp error " + std::to_string(r.error) + " m";
    }
    if (!joints) ++no_pose;
    write_pose(rows, f, camera, joints ? &*joints : nullptr);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    total_ms += ms;
    if (!quiet) {
      progress_bar(f + 1, frames, 1000.0 * (f + 1) / total_ms);
      std::cerr << " frame " << f << ": " << ms << " ms (" << detail << ")"
                << (joints ? "" : ", no pose") << "   ";
    }
  }
  if (!quiet) std::cerr << '\n';
  io::write_joints_csv(output, rows);
  std::cerr << "track_depth: " << frames << " frames, " << method << ", "
            << 1000.0 * frames / total_ms << " fps including file reading, " << no_pose
            << " frame(s) without a pose"
            << (method == "icp-gt" ? ", " + std::to_string(resets) + " reset(s) to ground truth"
                                   : "")
            << "\n";
  return 0;
} catch (const std::exception& e) {
  std::cerr << "track_depth: " << e.what() << '\n';
  return 1;
}
