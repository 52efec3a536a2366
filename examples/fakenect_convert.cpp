// Converts a Kinect sequence folder (camera.txt, depth/NNNNNN.pgm in millimetres) into
// libfreenect's fakenect recording layout, so a libfreenect program replays it under
// `fakenect DIR program ...` (package libfreenect-bin) exactly as fakenect-record's output:
//
//   fakenect_convert --input SEQ_DIR --output DIR [--fps F] [--frames N] [--quiet]
//
// DIR/INDEX.txt lists one file per line, "d-<time>-<timestamp>.pgm": <time> the capture
// time in seconds (fakenect sleeps the differences, so F frames per second, default 30),
// <timestamp> the sensor's 32-bit frame timestamp; each file is one header line
// "P5 640 480 65535\n" followed by 640 x 480 little-endian 16-bit raw 11-bit values (the
// FREENECT_DEPTH_11BIT buffer, the one depth format Debian 12's fakenect replays), from the
// millimetres by the inverse of the model in common/sensor_depth_model.hpp (0 mm -> 2047,
// no return). camera.txt is copied beside them (fakenect ignores it; track_kinect --camera
// reads it). Only 640x480 frames: fakenect replays the medium resolution only.

#include "common/cli.hpp"
#include "common/pnm.hpp"
#include "common/sensor_depth_model.hpp"
#include "common/sequence_io.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

namespace {

using namespace articulate;

// fakenect-record's file name of a depth frame ("%c-%f-%u.%s").
std::string frame_name(double seconds, std::uint32_t timestamp) {
  char name[80];
  std::snprintf(name, sizeof name, "d-%f-%u.pgm", seconds, static_cast<unsigned>(timestamp));
  return name;
}

}  // namespace

int main(int argc, char** argv) try {
  const io::command_line cli(
      argc, argv,
      {io::flag("help"), {"input"}, {"output"}, {"fps"}, {"frames"}, io::flag("quiet")});
  if (cli.has("help")) {
    std::cout << "usage: fakenect_convert --input SEQ_DIR --output DIR [--fps F] [--frames N] "
                 "[--quiet]\n"
                 "  SEQ_DIR     camera.txt (640 480 ...) and depth/NNNNNN.pgm, millimetres\n"
                 "  DIR         the fakenect recording: INDEX.txt, d-*.pgm (raw 11-bit), "
                 "camera.txt\n"
                 "  --fps F     frames per second of the replay (default 30, 1..120)\n"
                 "  --frames N  only the first N frames (default all)\n";
    return 0;
  }
  namespace fs = std::filesystem;
  const std::string input = cli.require("input"), output = cli.require("output");
  const double fps = cli.get_double("fps", 30);
  if (fps < 1 || fps > 120) throw std::runtime_error("--fps must be between 1 and 120");
  const pinhole_camera camera = io::read_camera(input + "/camera.txt");
  if (camera.width != 640 || camera.height != 480)
    throw std::runtime_error("'" + input + "/camera.txt' is " + std::to_string(camera.width) + "x" +
                             std::to_string(camera.height) +
                             ": fakenect replays 640x480 depth only");
  const int available = io::count_frames(input, "depth", ".pgm");
  if (available == 0)
    throw std::runtime_error("no frames in '" + input + "/depth' (expected 000000.pgm, ...)");
  const int frames = static_cast<int>(cli.get_int("frames", available, 1, available));

  fs::create_directories(output);
  std::ofstream index(fs::path(output) / "INDEX.txt");
  if (!index) throw std::runtime_error("cannot write '" + output + "/INDEX.txt'");
  fs::copy_file(fs::path(input) / "camera.txt", fs::path(output) / "camera.txt",
                fs::copy_options::overwrite_existing);
  std::vector<unsigned char> bytes(640 * 480 * 2);
  for (int f = 0; f < frames; ++f) {
    const std::string path = io::frame_path(input, "depth", f, ".pgm");
    const image<std::uint16_t> mm = io::read_pgm(path);
    if (mm.cols() != 640 || mm.rows() != 480)
      throw std::runtime_error("'" + path + "' is " + std::to_string(mm.cols()) + "x" +
                               std::to_string(mm.rows()) + ", camera.txt says 640x480");
    for (index_t k = 0; k < mm.size(); ++k) {
      const std::uint16_t raw = sensor::kinect_mm_to_raw(mm.data()[k]);
      bytes[2 * static_cast<std::size_t>(k)] = static_cast<unsigned char>(raw & 0xff);
      bytes[2 * static_cast<std::size_t>(k) + 1] = static_cast<unsigned char>(raw >> 8);
    }
    // The Kinect's frame clock: about 2 million ticks per 30 fps frame (60 MHz).
    const double seconds = 1000.0 + f / fps;
    const auto timestamp = static_cast<std::uint32_t>(static_cast<double>(f) * 60e6 / fps);
    const std::string name = frame_name(seconds, timestamp);
    std::ofstream out(fs::path(output) / name, std::ios::binary);
    out << "P5 640 480 65535\n";
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
    if (!out) throw std::runtime_error("cannot write '" + output + "/" + name + "'");
    index << name << '\n';
    if (!cli.has("quiet"))
      std::cerr << "\rfakenect_convert: frame " << (f + 1) << "/" << frames << std::flush;
  }
  if (!index) throw std::runtime_error("cannot write '" + output + "/INDEX.txt'");
  if (!cli.has("quiet")) std::cerr << '\n';
  std::cerr << "fakenect_convert: " << frames << " frames at " << fps << " fps in '" << output
            << "'\n";
  return 0;
} catch (const std::exception& e) {
  std::cerr << "fakenect_convert: " << e.what() << '\n';
  return 1;
}
