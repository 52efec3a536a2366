// Tracks the upper body live from a Kinect v1 through libfreenect (chapter 7's tracker in a
// host application): opens the first device (or --device N), starts its depth stream and
// tracks every frame it can keep up with (common/sensor_pipeline.hpp: a status line per
// second, --output joints.csv, --record DIR, --frames N, --seconds S, Ctrl-C).
//
//   track_kinect [--device N] [--camera FILE] [--output FILE.csv] [--stats FILE.csv]
//                [--record DIR] [--frames N] [--seconds S] [--mode realtime|deterministic]
//                [--queue 1|2] [tracker options] [--quiet]
//   fakenect RECORDING track_kinect ...    replays a recording through the same API
//
// Depth: FREENECT_DEPTH_MM (millimetres, registered by the driver) where the driver offers
// it; under fakenect (FAKENECT_PATH set), which replays FREENECT_DEPTH_11BIT only and
// aborts on any other format, the 11-bit raw values are converted to millimetres with the
// model of common/sensor_depth_model.hpp into the pipeline's reused frame buffer. Frames
// arrive in libfreenect's depth callback, on the thread that calls
// freenect_process_events (the main thread here). The end of a fakenect recording ends
// the run. Exit status: 0 done, 1 error, 2 no device.

#include "common/sensor_depth_model.hpp"
#include "common/sensor_pipeline.hpp"

#include <libfreenect.h>

#include <cstdlib>
#include <cstring>
#include <iostream>

namespace {

using namespace articulate;

struct kinect_state {
  sensor::depth_pipeline* pipeline = nullptr;
  bool raw11 = true;  // FREENECT_DEPTH_11BIT (else FREENECT_DEPTH_MM)
  sensor::kinect_depth_table table;
};

// libfreenect's depth callback (C: nothing may be thrown out of it). The buffer holds
// 16-bit values in host order but need not be 2-byte aligned (fakenect hands out the
// bytes after a recorded file's header line), so it is read through memcpy.
void on_depth(freenect_device* device, void* data, std::uint32_t /*timestamp*/) {
  const auto arrived = std::chrono::steady_clock::now();
  auto& state = *static_cast<kinect_state*>(freenect_get_user(device));
  const freenect_frame_mode mode = freenect_get_current_depth_mode(device);
  const auto* in = static_cast<const unsigned char*>(data);
  const std::size_t n =
      static_cast<std::size_t>(mode.width) * static_cast<std::size_t>(mode.height);
  state.pipeline->offer(mode.width, mode.height, arrived, [&](std::uint16_t* mm) {
    if (state.raw11) {
      for (std::size_t i = 0; i < n; ++i) {
        std::uint16_t raw = 0;
        std::memcpy(&raw, in + 2 * i, sizeof raw);
        mm[i] = state.table(raw);
      }
    } else {
      std::memcpy(mm, in, n * sizeof(std::uint16_t));
    }
  });
}

struct freenect_handles {
  freenect_context* context = nullptr;
  freenect_device* device = nullptr;
  bool streaming = false;
  ~freenect_handles() {
    if (streaming) freenect_stop_depth(device);
    if (device) freenect_close_device(device);
    if (context) freenect_shutdown(context);
  }
};

}  // namespace

int main(int argc, char** argv) try {
  const io::command_line cli = sensor::parse_command_line(argc, argv);
  if (cli.has("help")) {
    std::cout << "usage: track_kinect [--device N] [options]\n"
                 "       fakenect RECORDING track_kinect [options]   (package libfreenect-bin)\n"
                 "Tracks the upper body on a Kinect v1's depth stream (libfreenect).\n"
                 "  --device N      the N-th Kinect (default 0)\n";
    sensor::print_common_usage(std::cout);
    std::cout << "Exit status: 0 done, 1 error, 2 no device.\n";
    return 0;
  }
  if (cli.has("oni"))
    throw std::runtime_error(
        "--oni is track_openni's (OpenNI2 recordings); replay a libfreenect "
        "recording with: fakenect RECORDING track_kinect ...");
  const bool fakenect = std::getenv("FAKENECT_PATH") != nullptr;
  const long long index = cli.get_int("device", 0, 0, 63);

  kinect_state state;
  sensor::depth_pipeline pipeline(cli, "track_kinect");
  state.pipeline = &pipeline;

  freenect_handles h;
  if (freenect_init(&h.context, nullptr) < 0) {
    std::cerr << "track_kinect: no device: libfreenect could not initialise USB (no Kinect "
                 "access here); replay a recording with: fakenect RECORDING track_kinect ...\n";
    return 2;
  }
  freenect_set_log_level(h.context, FREENECT_LOG_ERROR);
  freenect_select_subdevices(h.context, FREENECT_DEVICE_CAMERA);
  const int devices = freenect_num_devices(h.context);
  if (devices <= 0 || index >= devices) {
    std::cerr << "track_kinect: no device: libfreenect found " << (devices < 0 ? 0 : devices)
              << " Kinect(s)" << (index > 0 ? ", --device " + std::to_string(index) + " asked" : "")
              << "; replay a recording with: fakenect RECORDING track_kinect ...\n";
    return 2;
  }
  if (freenect_open_device(h.context, &h.device, static_cast<int>(index)) < 0)
    throw std::runtime_error("cannot open Kinect " + std::to_string(index) +
                             " (in use, or no permission on its USB device?)");
  freenect_set_user(h.device, &state);
  // Millimetres from the driver where it can; fakenect replays the 11-bit raw format only.
  state.raw11 = true;
  if (!fakenect) {
    const freenect_frame_mode mm =
        freenect_find_depth_mode(FREENECT_RESOLUTION_MEDIUM, FREENECT_DEPTH_MM);
    state.raw11 = !(mm.is_valid && freenect_set_depth_mode(h.device, mm) == 0);
  }
  if (state.raw11 &&
      freenect_set_depth_mode(
          h.device, freenect_find_depth_mode(FREENECT_RESOLUTION_MEDIUM, FREENECT_DEPTH_11BIT)) < 0)
    throw std::runtime_error("the Kinect refused the 640x480 11-bit depth mode");
  freenect_set_depth_callback(h.device, on_depth);
  if (freenect_start_depth(h.device) < 0) throw std::runtime_error("cannot start the depth stream");
  h.streaming = true;
  std::cerr << "track_kinect: "
            << (fakenect ? "fakenect replay" : "Kinect " + std::to_string(index)) << ", depth "
            << (state.raw11 ? "11-bit raw, converted to millimetres" : "in millimetres") << ", "
            << (pipeline.deterministic() ? "deterministic" : "real-time") << " mode\n";
  while (pipeline.wants_more()) {
    if (freenect_process_events(h.context) < 0) {
      // fakenect: the recording's last line was played; a device: it went away.
      if (!fakenect) throw std::runtime_error("libfreenect lost the device (unplugged?)");
      pipeline.end_of_stream();
    }
    pipeline.tick();
  }
  return pipeline.finish();
} catch (const std::exception& e) {
  std::cerr << "track_kinect: " << e.what() << '\n';
  return 1;
}
