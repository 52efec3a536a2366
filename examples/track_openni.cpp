// Tracks the upper body live from an OpenNI2 depth sensor (PrimeSense Carmine, Asus Xtion,
// Orbbec Astra-class devices, Kinect v1 through an OpenNI2 driver) or an OpenNI2 recording
// (.oni): the same host pipeline as track_kinect (common/sensor_pipeline.hpp: a status line
// per second, --output joints.csv, --record DIR, --frames N, --seconds S, Ctrl-C); only the
// driver calls differ.
//
//   track_openni [--device URI | --oni FILE.oni] [--camera FILE] [--output FILE.csv]
//                [--stats FILE.csv] [--record DIR] [--frames N] [--seconds S]
//                [--mode realtime|deterministic] [--queue 1|2] [tracker options] [--quiet]
//
// Depth: the stream's 640x480 millimetre mode (PIXEL_FORMAT_DEPTH_1_MM) where the sensor
// offers one, else its current mode if that is millimetres or 100 micrometres (converted);
// frames of another size need --camera. Frames are read on the acquisition (main) thread
// with OpenNI::waitForAnyStream and copied once, row by row (the driver's stride), into the
// pipeline's reused buffer. A recording plays once (repeat off) at its recorded speed in
// realtime mode, frame by frame on demand in deterministic mode; its last frame ends the run.
// Exit status: 0 done, 1 error (a recording that cannot be opened included), 2 no device.

#include "common/sensor_pipeline.hpp"

#include <OpenNI.h>

#include <cstring>
#include <iostream>

namespace {

using namespace articulate;

struct openni_handles {
  bool initialised = false;
  openni::Device device;
  openni::VideoStream depth;
  bool streaming = false;
  ~openni_handles() {
    if (streaming) depth.stop();
    if (depth.isValid()) depth.destroy();
    if (device.isValid()) device.close();
    if (initialised) openni::OpenNI::shutdown();
  }
};

// OpenNI2's last error message on one line (it ends with tabs and newlines).
std::string openni_error() {
  std::string text = openni::OpenNI::getExtendedError();
  for (char& c : text)
    if (c == '\n' || c == '\t' || c == '\r') c = ' ';
  const auto first = text.find_first_not_of(' '), last = text.find_last_not_of(' ');
  return first == std::string::npos ? std::string("no details")
                                    : text.substr(first, last - first + 1);
}

// Asks for a 640x480 millimetre mode, the closest to 30 fps, where the sensor lists one.
void choose_millimetre_mode(openni::VideoStream& depth) {
  const openni::SensorInfo& info = depth.getSensorInfo();
  const openni::Array<openni::VideoMode>& modes = info.getSupportedVideoModes();
  int best = -1;
  for (int i = 0; i < modes.getSize(); ++i) {
    const openni::VideoMode& m = modes[i];
    if (m.getPixelFormat() != openni::PIXEL_FORMAT_DEPTH_1_MM || m.getResolutionX() != 640 ||
        m.getResolutionY() != 480)
      continue;
    if (best < 0 || std::abs(m.getFps() - 30) < std::abs(modes[best].getFps() - 30)) best = i;
  }
  if (best >= 0) depth.setVideoMode(modes[best]);
}

}  // namespace

int main(int argc, char** argv) try {
  const io::command_line cli = sensor::parse_command_line(argc, argv);
  if (cli.has("help")) {
    std::cout << "usage: track_openni [--device URI | --oni FILE.oni] [options]\n"
                 "Tracks the upper body on an OpenNI2 depth sensor's stream or recording.\n"
                 "  --device URI    the sensor's OpenNI2 URI (default: the first one found)\n"
                 "  --oni FILE      play an OpenNI2 recording instead, once\n";
    sensor::print_common_usage(std::cout);
    std::cout << "Exit status: 0 done, 1 error, 2 no device.\n";
    return 0;
  }
  if (cli.has("device") && cli.has("oni"))
    throw std::runtime_error("give --device URI or --oni FILE, not both");
  for (const char* key : {"device", "oni"})
    if (cli.has(key) && cli.get(key).empty())
      throw std::runtime_error(std::string("--") + key + " needs a value");
  const std::string oni = cli.get("oni"), uri = cli.get("device");
  if (!oni.empty() && !std::filesystem::is_regular_file(oni))
    throw std::runtime_error("cannot open recording '" + oni + "': no such file");

  sensor::depth_pipeline pipeline(cli, "track_openni");
  openni_handles h;
  if (openni::OpenNI::initialize() != openni::STATUS_OK) {
    std::cerr << "track_openni: no device: OpenNI2 could not initialise (" << openni_error()
              << ")\n";
    return 2;
  }
  h.initialised = true;
  const char* target = !oni.empty() ? oni.c_str() : !uri.empty() ? uri.c_str() : openni::ANY_DEVICE;
  if (h.device.open(target) != openni::STATUS_OK) {
    const std::string why = openni_error();
    if (!oni.empty()) throw std::runtime_error("cannot open recording '" + oni + "': " + why);
    std::cerr << "track_openni: no device: OpenNI2 found no depth sensor"
              << (uri.empty() ? "" : " at '" + uri + "'") << " (" << why
              << "); play a recording with --oni FILE.oni\n";
    return 2;
  }
  if (!h.device.hasSensor(openni::SENSOR_DEPTH))
    throw std::runtime_error("the device has no depth sensor");
  if (h.depth.create(h.device, openni::SENSOR_DEPTH) != openni::STATUS_OK)
    throw std::runtime_error("cannot create the depth stream: " + openni_error());
  openni::PlaybackControl* playback = h.device.isFile() ? h.device.getPlaybackControl() : nullptr;
  if (playback) {
    playback->setRepeatEnabled(false);
    playback->setSpeed(pipeline.deterministic() ? -1.0f : 1.0f);  // -1: frames on demand
  } else {
    choose_millimetre_mode(h.depth);
  }
  const openni::PixelFormat format = h.depth.getVideoMode().getPixelFormat();
  if (format != openni::PIXEL_FORMAT_DEPTH_1_MM && format != openni::PIXEL_FORMAT_DEPTH_100_UM)
    throw std::runtime_error("the depth stream's pixel format (" +
                             std::to_string(static_cast<int>(format)) +
                             ") is neither millimetres nor 100 micrometres");
  if (h.depth.start() != openni::STATUS_OK)
    throw std::runtime_error(std::string("cannot start the depth stream: ") + openni_error());
  h.streaming = true;
  const int recorded = playback ? playback->getNumberOfFrames(h.depth) : 0;
  std::cerr << "track_openni: " << (playback ? "recording " + oni : "device") << ", depth "
            << (format == openni::PIXEL_FORMAT_DEPTH_1_MM ? "in millimetres"
                                                          : "in 100 um, converted")
            << ", " << (pipeline.deterministic() ? "deterministic" : "real-time") << " mode\n";

  openni::VideoStream* streams[] = {&h.depth};
  openni::VideoFrameRef frame;
  int read = 0, silent_ms = 0;
  while (pipeline.wants_more()) {
    int ready = -1;
    const openni::Status waited = openni::OpenNI::waitForAnyStream(streams, 1, &ready, 100);
    pipeline.tick();
    if (waited == openni::STATUS_TIME_OUT) {
      silent_ms += 100;
      // A recording played to its end sends nothing more; a device 5 s silent is lost.
      if (playback && (read >= recorded || silent_ms >= 2000)) pipeline.end_of_stream();
      if (!playback && silent_ms >= 5000)
        throw std::runtime_error("the sensor sent no frame for 5 s");
      continue;
    }
    if (waited != openni::STATUS_OK || h.depth.readFrame(&frame) != openni::STATUS_OK)
      throw std::runtime_error(std::string("reading a depth frame failed: ") + openni_error());
    silent_ms = 0;
    ++read;
    const auto arrived = std::chrono::steady_clock::now();
    const int width = frame.getWidth(), height = frame.getHeight();
    const auto* bytes = static_cast<const unsigned char*>(frame.getData());
    const std::size_t stride = static_cast<std::size_t>(frame.getStrideInBytes());
    const bool tenths = format == openni::PIXEL_FORMAT_DEPTH_100_UM;
    pipeline.offer(width, height, arrived, [&](std::uint16_t* mm) {
      for (int y = 0; y < height; ++y) {
        const unsigned char* row = bytes + static_cast<std::size_t>(y) * stride;
        std::uint16_t* out = mm + static_cast<std::size_t>(y) * static_cast<std::size_t>(width);
        std::memcpy(out, row, static_cast<std::size_t>(width) * sizeof(std::uint16_t));
        if (tenths)  // 100 um -> mm, rounded
          for (int x = 0; x < width; ++x) out[x] = static_cast<std::uint16_t>((out[x] + 5) / 10);
      }
    });
    if (playback && recorded > 0 && read >= recorded) pipeline.end_of_stream();
  }
  return pipeline.finish();
} catch (const std::exception& e) {
  std::cerr << "track_openni: " << e.what() << '\n';
  return 1;
}
