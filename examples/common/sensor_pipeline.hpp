#pragma once
// What the live-sensor programs (track_kinect on libfreenect, track_openni on OpenNI2)
// share: everything but the driver calls. The driver side calls, on its acquisition thread,
//
//   pipeline.offer(width, height, timestamp, [&](std::uint16_t* mm) { ...write mm... });
//   pipeline.tick();                      // the once-a-second status line
//   while (pipeline.wants_more()) ...     // --frames, --seconds, SIGINT, a failure
//   return pipeline.finish();             // results, joints CSV, summary
//
// offer() hands the fill function a reused frame buffer of the realtime loop
// (articulate/core/realtime_loop.hpp) to write millimetres into (the one conversion from
// the driver's buffer), records it with --record, and queues it; the loop's worker tracks
// it with the range tracker, which reads that buffer through an image_view, no copy.
//
// Output: a status line per second on stderr (frames received and tracked per second,
// latency median and 95th percentile, frames dropped, the tracker's state; also as CSV rows
// with --stats FILE), the joints of every received frame with --output FILE (the
// joints.csv format of examples/common/sequence_io.hpp; NaN rows for frames with no pose or
// never tracked, i.e. dropped), and --record DIR in the sequence layout (camera.txt,
// depth/NNNNNN.pgm millimetres, numbered as the received frames, so `evaluate` pairs them
// with --output's rows).

#include "common/cli.hpp"
#include "common/pnm.hpp"
#include "common/sequence_io.hpp"
#include "common/shape_txt.hpp"

#include <articulate/core/execution.hpp>
#include <articulate/core/realtime_loop.hpp>
#include <articulate/estimators/range_tracker.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace articulate::sensor {

/// Set by SIGINT (Ctrl-C) and SIGTERM once install_interrupt_handler() ran: the programs
/// stop acquiring, finish the frame being tracked and write their results.
inline std::atomic<bool>& interrupted() {
  static std::atomic<bool> flag{false};
  return flag;
}

extern "C" inline void on_interrupt(int) { interrupted().store(true); }

inline void install_interrupt_handler() {
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
}

/// The nominal Kinect v1 depth camera (640x480; the intrinsics commonly quoted for it, not
/// a calibration of any one device): the camera when --camera is not given.
inline pinhole_camera nominal_kinect_camera() {
  return pinhole_camera{594.21, 591.04, 339.31, 242.74, 640, 480};
}

/// The command line both programs read (one list, so they accept the same options).
inline io::command_line parse_command_line(int argc, char** argv) {
  return io::command_line(argc, argv,
                          {io::flag("help"),
                           {"device"},
                           {"oni"},
                           {"camera"},
                           {"output"},
                           {"stats"},
                           {"record"},
                           {"frames"},
                           {"seconds"},
                           {"mode"},
                           {"queue"},
                           {"seed"},
                           {"threads"},
                           {"chains"},
                           {"iterations-scale"},
                           {"row-step"},
                           {"reinitialise-ratio"},
                           {"jump-frames"},
                           io::flag("fixed-shape"),
                           io::flag("frame-by-frame"),
                           io::flag("quiet")});
}

/// The options' help, after the program's own first lines.
inline void print_common_usage(std::ostream& out) {
  out << "  --camera FILE   camera.txt of the depth camera (default: nominal Kinect v1, 640 "
         "480 594.21\n"
         "                  591.04 339.31 242.74); frames of another size are an error\n"
         "  --output FILE   joints.csv of every received frame (NaN rows: no pose, or dropped)\n"
         "  --stats FILE    the once-a-second status as CSV rows\n"
         "  --record DIR    write the received frames as DIR/camera.txt, "
         "DIR/depth/NNNNNN.pgm (mm)\n"
         "  --frames N      stop after N frames received (default: until the stream ends)\n"
         "  --seconds S     stop after S seconds (default: no limit)\n"
         "  --mode M        realtime (default): a frame arriving while the tracker is busy "
         "replaces the\n"
         "                  waiting one (dropped, counted); deterministic: the driver waits, "
         "no drops\n"
         "  --queue K       frames that may wait for the tracker, 1 (default) or 2\n"
         "  --seed N --threads N --chains N --iterations-scale S --row-step K\n"
         "  --reinitialise-ratio R --jump-frames N --fixed-shape --frame-by-frame\n"
         "                  the tracker's options, as track_depth's\n"
         "  --quiet         no status lines (the summary is still printed)\n"
         "Ctrl-C (SIGINT) stops cleanly: the frame being tracked is finished and the files "
         "written.\n";
}

/// What the worker keeps of a tracked frame.
struct frame_outcome {
  bool tracked = false;
  bool calibrating = false;
  joint_positions joints{};
};

class depth_pipeline {
 public:
  using clock = std::chrono::steady_clock;
  using frame = image<std::uint16_t>;

  depth_pipeline(const io::command_line& cli, std::string program)
      : program_(std::move(program)),
        camera_(cli.has("camera") ? io::read_camera(cli.get("camera")) : nominal_kinect_camera()),
        tracker_(camera_, tracker_options(cli)),
        exec_(static_cast<unsigned>(cli.get_int("threads", 1, 1, 64))),
        frame_by_frame_(cli.has("frame-by-frame")),
        quiet_(cli.has("quiet")),
        output_(cli.get("output")),
        record_(cli.get("record")),
        frame_limit_(cli.has("frames") ? cli.get_int("frames", 1, 1, 100000000) : 0),
        seconds_(cli.get_double("seconds", 0)),
        loop_(
            loop_options(cli), [this](const frame& mm, const frame_stamp&) { return track(mm); },
            [this](realtime_result<frame_outcome>&& r) { keep(std::move(r)); }) {
    for (const char* key : {"output", "stats", "record", "camera"})
      if (cli.has(key) && cli.get(key).empty())
        throw std::runtime_error(std::string("--") + key + " needs a value");
    if (cli.has("seconds") && !(seconds_ > 0)) throw std::runtime_error("--seconds must be > 0");
    if (!record_.empty()) {
      std::filesystem::create_directories(std::filesystem::path(record_) / "depth");
      io::write_camera(record_ + "/camera.txt", camera_);
    }
    if (cli.has("stats")) {
      stats_.open(cli.get("stats"));
      if (!stats_) throw std::runtime_error("cannot write '" + cli.get("stats") + "'");
      stats_ << "second,received,tracked,received_fps,tracked_fps,latency_median_ms,"
                "latency_p95_ms,dropped,dropped_total,state\n";
    }
    install_interrupt_handler();
    start_ = last_tick_ = clock::now();
  }

  depth_pipeline(const depth_pipeline&) = delete;
  depth_pipeline& operator=(const depth_pipeline&) = delete;

  [[nodiscard]] const pinhole_camera& camera() const noexcept { return camera_; }
  [[nodiscard]] bool deterministic() const noexcept {
    return loop_.options().mode == realtime_mode::deterministic;
  }

  /// Whether the driver should keep acquiring: no SIGINT, --frames and --seconds not
  /// reached, the stream not ended, nothing failed.
  [[nodiscard]] bool wants_more() const {
    if (interrupted() || ended_ || failure_ || loop_.stopping()) return false;
    if (frame_limit_ > 0 && received_ >= static_cast<std::uint64_t>(frame_limit_)) return false;
    return !(seconds_ > 0 &&
             std::chrono::duration<double>(clock::now() - start_).count() >= seconds_);
  }

  /// The driver saw the end of its stream (a recording's last frame).
  void end_of_stream() { ended_ = true; }

  /// Records a driver failure (e.g. in a C callback, where exceptions must not escape):
  /// wants_more() turns false and finish() rethrows it.
  void fail(std::exception_ptr e) {
    if (!failure_) failure_ = e;
  }

  /// Offers a frame of `width` x `height` acquired at `timestamp`: `fill(std::uint16_t*)`
  /// writes its millimetres (0 = no return), row after row, into the reused buffer. A size
  /// other than the camera's is an error (recorded as by fail()); never throws, so it may be
  /// called from a driver's C callback.
  template <class Fill>
  void offer(int width, int height, clock::time_point timestamp, Fill&& fill) noexcept {
    if (!wants_more()) return;
    try {
      if (width != camera_.width || height != camera_.height)
        throw std::runtime_error("the sensor delivers " + std::to_string(width) + "x" +
                                 std::to_string(height) + " frames but the camera is " +
                                 std::to_string(camera_.width) + "x" +
                                 std::to_string(camera_.height) + " (give --camera FILE)");
      const std::uint64_t number = received_;
      const bool queued = loop_.push(
          [&](frame& slot) {
            if (slot.rows() != height || slot.cols() != width) slot.resize(height, width);
            fill(slot.data());
            if (!record_.empty())
              io::write_pgm(io::frame_path(record_, "depth", static_cast<int>(number), ".pgm"),
                            slot);
          },
          timestamp);
      if (queued) ++received_;
      ++window_received_;
    } catch (...) {
      fail(std::current_exception());
    }
  }

  /// Prints (and writes to --stats) the status line once a second; call it from the
  /// acquisition loop.
  void tick() {
    const auto now = clock::now();
    const double elapsed = std::chrono::duration<double>(now - last_tick_).count();
    if (elapsed < 1.0) return;
    last_tick_ = now;
    ++second_;
    std::vector<double> latencies;
    std::size_t tracked = 0;
    std::string state;
    {
      const std::lock_guard lock(mutex_);
      latencies.swap(window_latencies_);
      tracked = latencies.size();
      state = state_;
    }
    const latency_summary l = summarise_latencies(latencies);
    const realtime_stats s = loop_.stats();
    const std::uint64_t dropped = s.dropped - window_dropped_from_;
    window_dropped_from_ = s.dropped;
    const double rx_fps = static_cast<double>(window_received_) / elapsed;
    const double tr_fps = static_cast<double>(tracked) / elapsed;
    if (!quiet_)
      std::cerr << program_ << ": " << second_ << " s  " << std::fixed << std::setprecision(1)
                << rx_fps << " fps received, " << tr_fps << " fps tracked, latency median "
                << l.median_ms << " ms, p95 " << l.p95_ms << " ms, dropped " << dropped << " ("
                << s.dropped << " in all), " << state << '\n'
                << std::defaultfloat;
    if (stats_.is_open())
      stats_ << second_ << ',' << window_received_ << ',' << tracked << ',' << rx_fps << ','
             << tr_fps << ',' << l.median_ms << ',' << l.p95_ms << ',' << dropped << ','
             << s.dropped << ',' << state << '\n';
    window_received_ = 0;
  }

  /// Ends the pipeline: on SIGINT or a failure stops at once (the frame being tracked is
  /// finished, queued ones discarded), otherwise tracks what is queued; writes --output,
  /// prints the summary. Returns the exit code (0); rethrows a failure.
  int finish() {
    // Track what is queued, unless SIGINT comes (now or meanwhile) or something failed.
    while (!interrupted() && !failure_ && !loop_.stopping() &&
           !loop_.wait_idle(std::chrono::milliseconds(20))) {
    }
    loop_.stop();
    if (failure_) std::rethrow_exception(failure_);
    const realtime_stats s = loop_.stats();
    const double seconds = std::chrono::duration<double>(clock::now() - start_).count();
    std::vector<io::joint_row> rows;
    std::uint64_t no_pose = 0;
    {
      const std::lock_guard lock(mutex_);
      for (std::uint64_t f = 0; f < received_; ++f) {
        const auto it = outcomes_.find(f);
        const bool tracked = it != outcomes_.end() && it->second.tracked;
        if (it != outcomes_.end() && !tracked) ++no_pose;
        io::append_pose_rows(rows, static_cast<int>(f), camera_,
                             tracked ? &it->second.joints : nullptr);
      }
    }
    if (!output_.empty()) io::write_joints_csv(output_, rows);
    std::cerr << program_ << ": " << (interrupted() ? "interrupted; " : "") << received_
              << " frames received in " << std::fixed << std::setprecision(2) << seconds << " s ("
              << static_cast<double>(received_) / std::max(seconds, 1e-9) << " fps), "
              << s.processed << " tracked (" << s.processed_fps << " fps), " << no_pose
              << " without a pose, " << s.dropped << " dropped, " << s.discarded
              << " discarded at the end; latency median " << s.latency.median_ms << " ms, p95 "
              << s.latency.p95_ms << " ms, max " << s.latency.max_ms << " ms; tracking median "
              << s.processing.median_ms << " ms, p95 " << s.processing.p95_ms << " ms ("
              << (deterministic() ? "deterministic" : "real-time") << " mode, queue "
              << loop_.options().queue_capacity << ")\n"
              << std::defaultfloat;
    std::cerr << program_ << ": shape:\n";
    io::write_shape_txt(std::cerr, tracker_.shape());
    return 0;
  }

 private:
  static range_tracker_options tracker_options(const io::command_line& cli) {
    range_tracker_options o;
    o.shape_estimation.enabled = !cli.has("fixed-shape");
    o.seed = static_cast<std::uint64_t>(cli.get_int("seed", 1));
    o.chains = static_cast<std::size_t>(cli.get_int("chains", 1, 1, 64));
    o.likelihood_row_step = static_cast<index_t>(
        cli.get_int("row-step", static_cast<long long>(o.likelihood_row_step), 1, 8));
    o.iteration_scale = cli.get_double("iterations-scale", o.iteration_scale);
    o.reinitialise_energy_ratio = cli.get_double("reinitialise-ratio", o.reinitialise_energy_ratio);
    o.reinitialise_after_jump = static_cast<std::size_t>(
        cli.get_int("jump-frames", static_cast<long long>(o.reinitialise_after_jump), 0, 1000000));
    return o;
  }

  static realtime_options loop_options(const io::command_line& cli) {
    realtime_options o;
    const std::string mode = cli.get("mode", "realtime");
    if (mode == "deterministic")
      o.mode = realtime_mode::deterministic;
    else if (mode != "realtime")
      throw std::runtime_error("--mode must be realtime or deterministic, got '" + mode + "'");
    o.queue_capacity = static_cast<std::size_t>(cli.get_int("queue", 1, 1, 2));
    return o;
  }

  // Worker thread.
  frame_outcome track(const frame& mm) {
    if (frame_by_frame_) tracker_.reset();
    const range_frame_result r = tracker_.track(image_view<const std::uint16_t>(mm), exec_);
    frame_outcome out;
    out.tracked = r.status == range_status::tracking;
    out.calibrating = r.calibrating;
    if (out.tracked) out.joints = r.joints();
    return out;
  }

  // Worker thread.
  void keep(realtime_result<frame_outcome>&& r) {
    const std::lock_guard lock(mutex_);
    window_latencies_.push_back(r.latency_ms);
    state_ = !r.value.tracked      ? "no pose"
             : r.value.calibrating ? "tracking, calibrating the shape"
                                   : "tracking";
    outcomes_[r.stamp.sequence] = r.value;
  }

  std::string program_;
  pinhole_camera camera_;
  range_tracker<> tracker_;
  thread_execution exec_;
  bool frame_by_frame_, quiet_;
  std::string output_, record_;
  long long frame_limit_;
  double seconds_;
  std::ofstream stats_;

  // Acquisition thread.
  std::uint64_t received_ = 0, window_received_ = 0, window_dropped_from_ = 0;
  bool ended_ = false;
  std::exception_ptr failure_;
  clock::time_point start_, last_tick_;
  int second_ = 0;

  // Shared with the worker.
  mutable std::mutex mutex_;
  std::map<std::uint64_t, frame_outcome> outcomes_;
  std::vector<double> window_latencies_;
  std::string state_ = "waiting for the first result";

  realtime_loop<frame, frame_outcome> loop_;  // last: its worker uses the members above
};

}  // namespace articulate::sensor
