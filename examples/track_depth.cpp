// Tracks the upper body through a depth sequence (chapter 7), estimating the subject's
// shape on the way (chapter 8), and writes joints.csv.
//
//   track_depth --input SEQ_DIR --output FILE.csv [--method ddmcmc|icp-lp|icp-gt]
//               [--model FILE] [--fixed-shape] [--calibrate N] [--write-shape FILE]
//               [--gt-reset previous|current] [--seed N] [--threads N] [--chains N]
//               [--iterations-scale S] [--row-step K] [--shoulder-cap R]
//               [--hand-overreach F] [--step-patience N] [--reinitialise-ratio R] [--jump-frames N]
//               [--frame-by-frame]
//               [--quiet]
//
// SEQ_DIR holds camera.txt and depth/NNNNNN.pgm (16-bit millimetres), optionally
// joints.csv (ground truth, needed by icp-gt; see below). A model.txt in SEQ_DIR (the
// simulator's true shape) is NOT read: the shape comes from --model or is estimated.
// The shape (chapter 8): ddmcmc starts from --model FILE's shape, else the average adult
// (body_shape{}), and estimates the subject's shape over the first N tracked frames
// (--calibrate N, default range_tracker_options::shape_estimation.calibration_frames;
// 0 = no estimation, as --fixed-shape); --fixed-shape keeps the starting shape
// throughout (the chapter-7 tracker); a --model shape keeps its own split of a straight arm
// (shape_estimation.min_elbow_bend = 0), the average adult's start takes the prior's.
// --model FILE is either a shape file as --write-shape writes it (the tracker's body_shape fields,
// examples/common/shape_txt.hpp) or a generator model.txt (the simulator's subject_shape keys,
// mapped through sim::cylinder_shape(), as examples/common/model_txt.hpp); its keys tell which.
// icp-lp and icp-gt never estimate the shape: they use --model's or the average adult's. The final
// shape is printed on stdout in the shape file format (one "key value" line per field,
// '#' comment lines first) and, with --write-shape FILE, written to FILE, which --model
// reads back exactly.
// --frame-by-frame finds the pose of every frame on its own (the tracker forgets the
// previous pose before each frame, as for single images, but keeps the shape estimate);
// ddmcmc only.
// --reinitialise-ratio sets range_tracker_options::reinitialise_energy_ratio: 1 suits
// frames seconds apart, where the last pose is a poor start (README, Kinect frames).
// --jump-frames sets range_tracker_options::reinitialise_after_jump: after a fresh start
// that won by a wide margin, this many frames are initialised afresh too (0 = never).
// icp-gt resets to the truth (joints.csv) when a joint is more than 15 px off at 176 px
// width, an oracle for comparison only; both ICP variants start from the first frame's
// truth. --gt-reset says which truth icp-gt compares and
// resets to at the start of a frame: `previous` (default) that of the frame the last
// estimate was made for (its joint error), so ICP still tracks into the frame; `current`
// the frame's own, which hands ICP the answer whenever the subject moves 15 px between
// frames (sec. 7.4.1 does not say which; see the README).
// A frame without a pose is written as NaN rows.
// Per-frame timing and a progress bar go to stderr.

#include "common/atomic_output.hpp"
#include "common/cli.hpp"
#include "common/pnm.hpp"
#include "common/progress.hpp"
#include "common/sequence_io.hpp"
#include "common/shape_txt.hpp"

#include <articulate/core/execution.hpp>
#include <articulate/estimators/icp_tracker.hpp>
#include <articulate/estimators/range_tracker.hpp>
#include <articulate/render/cylinder_renderer.hpp>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <string>

namespace {

using namespace articulate;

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

}  // namespace

int main(int argc, char** argv) try {
  const io::command_line cli(argc, argv,
                             {io::flag("help"),
                              {"input"},
                              {"output"},
                              {"method"},
                              {"model"},
                              io::flag("fixed-shape"),
                              {"calibrate"},
                              {"write-shape"},
                              {"gt-reset"},
                              {"seed"},
                              {"threads"},
                              {"chains"},
                              {"iterations-scale"},
                              {"row-step"},
                              {"shoulder-cap"},
                              {"hand-overreach"},
                              {"step-patience"},
                              {"reinitialise-ratio"},
                              {"jump-frames"},
                              io::flag("frame-by-frame"),
                              io::flag("quiet")});
  if (cli.has("help")) {
    std::cout
        << "usage: track_depth --input SEQ_DIR --output FILE.csv [--method ddmcmc|icp-lp|icp-gt] "
           "[--model FILE] [--fixed-shape] [--calibrate N] [--write-shape FILE] "
           "[--gt-reset previous|current] [--seed N] [--threads N] [--chains N] "
           "[--iterations-scale S] [--row-step K] [--shoulder-cap R] "
           "[--hand-overreach F] [--step-patience N] [--reinitialise-ratio R] [--jump-frames N] "
           "[--frame-by-frame] "
           "[--quiet]\n"
           "  SEQ_DIR       camera.txt, depth/NNNNNN.pgm (millimetres) and, for icp-gt, "
           "joints.csv; a model.txt\n"
           "                there is not read (give it with --model)\n"
           "  --model FILE  the starting shape: a shape file (--write-shape) or a generator "
           "model.txt,\n"
           "                told apart by their keys (default: the average adult); ddmcmc "
           "still refines it\n"
           "                unless --fixed-shape, keeping its split of a straight arm "
           "(min_elbow_bend 0)\n"
           "  --fixed-shape keep the starting shape throughout (no shape estimation, chapter 7)\n"
           "  --calibrate N estimate the shape over N tracked frames (default "
        << range_tracker_options{}.shape_estimation.calibration_frames << ", after the first "
        << range_tracker_options{}.shape_estimation.start_after
        << "; 0 = no estimation,\n"
           "                as --fixed-shape); ddmcmc only\n"
           "  --write-shape FILE  write the final shape (also printed on stdout) as a shape "
           "file:\n"
           "                \"key value\" lines of head_width torso_width torso_depth "
           "upper_arm_width\n"
           "                forearm_width head_length torso_length shoulder_width "
           "upper_arm_length\n"
           "                forearm_length shoulder_drop (metres), '#' comments\n"
           "  --row-step K  the likelihood sums every K-th row of a tracked frame (default 3; 1 = "
           "every row)\n"
           "  --shoulder-cap R  the model's upper arms reach R of their radii beyond the shoulder "
           "joint\n"
           "                (default "
        << cylinder_renderer_options{}.shoulder_cap
        << "; 0 = joint to joint, the thesis's cylinders; range [0, 4]; ddmcmc:\n"
           "                ICP's arms run joint to joint)\n"
           "  --hand-overreach F  a calibration frame's measured forearm is divided by 1 + F x "
           "0.27, for the hand\n"
           "                the fit follows past the model's mid-hand point (default "
        << range_tracker_options{}.shape_estimation.hand_overreach
        << "; range [0, 1]; 0 = as measured,\n"
           "                1 = the end at the finger tips; ddmcmc)\n"
           "  --step-patience N  end a step of the schedule after N consecutive iterations without "
           "a new best pose\n"
           "                (default 0 = every step in full; range [0, 100000]; faster, "
           "different results)\n"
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
  // An output never replaces what the run reads (the sequence, the starting shape).
  io::refuse_overlap(output, {cli.get("model")}, {input});
  if (cli.has("write-shape"))
    io::refuse_overlap(cli.get("write-shape"), {cli.get("model"), output}, {input});
  // The starting shape: --model's or the average adult's. The sequence's own model.txt
  // (the simulator's truth) is never read: a sensor has none.
  for (const char* key : {"model", "write-shape", "calibrate"})
    if (cli.has(key) && cli.get(key).empty())
      throw std::runtime_error(std::string("--") + key + " needs a value");
  body_shape shape;
  std::string shape_origin = "the average adult";
  if (cli.has("model")) {
    const io::shape_source source = io::read_shape_or_model(cli.get("model"));
    shape = source.shape;
    shape_origin = (source.model_txt ? "model.txt " : "shape file ") + cli.get("model");
  }
  const bool fixed_shape = cli.has("fixed-shape");
  if (cli.has("calibrate") && method != "ddmcmc")
    throw std::runtime_error("--calibrate needs --method ddmcmc (ICP keeps its shape)");
  if (cli.has("calibrate") && fixed_shape)
    throw std::runtime_error("give --calibrate N or --fixed-shape, not both");

  // Ground truth, for icp-gt (and its first frame, for both ICP variants).
  std::map<int, joint_positions> truth;
  if (method != "ddmcmc" && std::filesystem::exists(input + "/joints.csv")) {
    // Every frame of the truth needs each joint once: a missing joint would start ICP at
    // the camera centre, a repeated one would silently replace the first.
    std::map<int, std::array<bool, joint_count>> given;
    for (const auto& r : io::read_joints_csv(input + "/joints.csv")) {
      bool& seen = given[r.frame][index_of(r.which)];
      if (seen)
        throw std::runtime_error("'" + input + "/joints.csv': frame " + std::to_string(r.frame) +
                                 " gives joint " + std::string(name_of(r.which)) + " twice");
      seen = true;
      truth[r.frame][index_of(r.which)] = camera.back_project(r.u, r.v, r.z);
    }
    for (const auto& [frame, joints_given] : given)
      for (std::size_t j = 0; j < joint_count; ++j)
        if (!joints_given[j])
          throw std::runtime_error("'" + input + "/joints.csv': frame " + std::to_string(frame) +
                                   " lacks joint " + std::string(joint_names[j]));
  } else if (method == "icp-gt") {
    throw std::runtime_error("--method icp-gt needs the sequence's joints.csv");
  }

  range_tracker_options options;
  options.shape = shape;
  options.shape_estimation.enabled = !fixed_shape;
  // A straight arm's image does not show its split into upper arm and forearm; the adult
  // prior's split (min_elbow_bend) stands in only for a subject nobody measured: a given
  // shape keeps its own.
  if (cli.has("model")) options.shape_estimation.min_elbow_bend = 0;
  if (cli.has("calibrate")) {
    const std::string text = cli.get("calibrate");
    const auto fail = [&] {
      return std::runtime_error(
          "--calibrate must be a whole number of frames from 0 to 100000, got '" + text + "'");
    };
    long long n = -1;
    try {
      n = cli.get_int("calibrate", 0);
    } catch (const std::runtime_error&) {
      // A whole number too large for any type is out of range like 100001; anything
      // else keeps the reader's "needs a whole number" message.
      if (text.find_first_not_of("+-0123456789") == std::string::npos) throw fail();
      throw;
    }
    if (n < 0 || n > 100000) throw fail();
    options.shape_estimation.calibration_frames = static_cast<index_t>(n);
  }
  options.seed = static_cast<std::uint64_t>(cli.get_int("seed", 1));
  options.chains = static_cast<std::size_t>(chains);
  const long long row_step =
      cli.get_int("row-step", static_cast<long long>(options.likelihood_row_step));
  if (row_step < 1 || row_step > 8) throw std::runtime_error("--row-step must be between 1 and 8");
  options.likelihood_row_step = static_cast<index_t>(row_step);
  options.iteration_scale = cli.get_double("iterations-scale", options.iteration_scale);
  options.shape_estimation.hand_overreach =
      cli.get_double("hand-overreach", options.shape_estimation.hand_overreach);
  const long long patience =
      cli.get_int("step-patience", static_cast<long long>(options.step_patience));
  if (patience < 0 || patience > 100000)
    throw std::runtime_error("--step-patience must be between 0 and 100000");
  options.step_patience = static_cast<index_t>(patience);
  options.reinitialise_energy_ratio =
      cli.get_double("reinitialise-ratio", options.reinitialise_energy_ratio);
  const long long jump_frames =
      cli.get_int("jump-frames", static_cast<long long>(options.reinitialise_after_jump));
  if (jump_frames < 0 || jump_frames > 1000000)
    throw std::runtime_error("--jump-frames must be between 0 and 1000000");
  options.reinitialise_after_jump = static_cast<std::size_t>(jump_frames);
  cylinder_renderer_options render_options;
  render_options.shoulder_cap = cli.get_double("shoulder-cap", render_options.shoulder_cap);
  if (!(render_options.shoulder_cap >= 0 && render_options.shoulder_cap <= 4))
    throw std::runtime_error("--shoulder-cap must be between 0 and 4");
  range_tracker<> ddmcmc(
      camera, options, range_tracker_policies<>::from(options, cylinder_renderer(render_options)));
  const thread_execution chains_exec{static_cast<unsigned>(threads)};
  icp_tracker_options icp_options;
  icp_options.shape = shape;
  icp_tracker icp(camera, icp_options);
  const double success_px = 15.0 * static_cast<double>(camera.width) / 176.0;

  // Finished frames stream to OUTPUT.partial, renamed to OUTPUT at the end.
  io::atomic_output csv(output, true);
  csv.stream() << io::joints_csv_header << '\n';
  std::vector<io::joint_row> rows;
  double total_ms = 0;
  int no_pose = 0, resets = 0, calibration = 0;
  const io::progress_bar progress(static_cast<std::size_t>(frames), quiet);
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
      if (r.calibrating) ++calibration;
      detail = "detect " + std::to_string(r.timing.detect_ms) + " ms, mcmc " +
               std::to_string(r.timing.mcmc_ms) + " ms" +
               (r.reinitialised()
                    ? std::string(", initialised afresh too (") + reason_text(r.reason) +
                          (r.fresh_pose_kept ? "; fresh pose kept)" : "; tracked pose kept)")
                    : std::string()) +
               (r.calibrating ? ", calibrating the shape" : "");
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
    io::append_pose_rows(rows, f, camera, joints ? &*joints : nullptr);
    io::write_joint_rows(csv.stream(), rows);
    rows.clear();
    csv.flush();
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    total_ms += ms;
    if (!quiet) {
      progress.update(static_cast<std::size_t>(f + 1), 1000.0 * (f + 1) / total_ms, "fps");
      std::cerr << " frame " << f << ": " << ms << " ms (" << detail << ")"
                << (joints ? "" : ", no pose") << "   ";
    }
  }
  progress.finish();
  csv.commit();
  std::cerr << "track_depth: " << frames << " frames, " << method << ", "
            << 1000.0 * frames / total_ms << " fps including file reading, " << no_pose
            << " frame(s) without a pose"
            << (method == "icp-gt" ? ", " + std::to_string(resets) + " reset(s) to ground truth"
                                   : "")
            << "\n";
  // The shape the last frame was tracked with: the estimate (ddmcmc), else the fixed one.
  const body_shape& final_shape = method == "ddmcmc" ? ddmcmc.shape() : shape;
  const bool estimated = method == "ddmcmc" && options.shape_estimation.enabled &&
                         options.shape_estimation.calibration_frames > 0;
  std::cerr << "track_depth: shape "
            << (estimated ? "estimated over " + std::to_string(calibration) +
                                " calibration frame(s), starting from " + shape_origin
                          : "fixed: " + shape_origin)
            << (cli.has("write-shape") ? ", written to " + cli.get("write-shape") : "") << ":\n";
  io::write_shape_txt(std::cout, final_shape);
  if (cli.has("write-shape")) io::write_shape_txt(cli.get("write-shape"), final_shape);
  return 0;
} catch (const std::exception& e) {
  std::cerr << "track_depth: " << e.what() << '\n';
  return 1;
}
