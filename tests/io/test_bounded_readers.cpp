// The readers are bounded by the file: a header's claimed size is checked against the
// file's size before anything is allocated, images beyond max_image_pixels are refused,
// directories and FIFOs are rejected with a clear message, Netpbm comments are allowed
// wherever the format allows them, and a gap in the frame numbers is reported.
#include "common/boost_model_text.hpp"
#include "common/pnm.hpp"
#include "common/sequence_io.hpp"
#include "common/shape_txt.hpp"

#include "test_support.hpp"

#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <string>

using namespace articulate;
namespace fs = std::filesystem;

namespace {

fs::path scratch_dir() {
  const fs::path dir = fs::temp_directory_path() / "articulate_test_bounded";
  fs::create_directories(dir);
  return dir;
}

std::string write_bytes(const std::string& name, const std::string& bytes) {
  const std::string path = (scratch_dir() / name).string();
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

template <class F>
void check_error(const F& read, const std::string& path, const std::string& text) {
  bool threw = false;
  try {
    (void)read();
  } catch (const std::runtime_error& e) {
    threw = true;
    const std::string message = e.what();
    INFO("message: ", message);
    CHECK(message.find(path) != std::string::npos);  // names the file
    CHECK(message.find(text) != std::string::npos);
  }
  CHECK_MESSAGE(threw, "expected an error containing ", text);
}

}  // namespace

TEST_CASE("read_pgm: a 32768x32768 header on a few bytes is 'truncated' before allocating") {
  // 85 bytes in all: the header claims 2 GB of 16-bit samples.
  const std::string header = "P5\n32768 32768\n65535\n";
  const std::string path =
      write_bytes("huge_header.pgm", header + std::string(85 - header.size(), 'x'));
  CHECK(fs::file_size(path) == 85);
  check_error([&] { return io::read_pgm(path); }, path, "truncated");
  check_error([&] { return io::read_pgm(path); }, path, "the file has 64");
  const std::string ppm = write_bytes("huge_header.ppm", "P6\n30000 30000\n255\nxyz");
  check_error([&] { return io::read_ppm(ppm); }, ppm, "truncated");
}

TEST_CASE("read_pgm: a complete file beyond max_image_pixels is refused by size") {
  // 8193 x 8193 8-bit samples: just over 2^26 pixels. The file is sparse (no disk space).
  const std::string header = "P5\n8193 8193\n255\n";
  const std::string path = write_bytes("over_limit.pgm", header);
  fs::resize_file(path, header.size() + 8193ull * 8193ull);
  check_error([&] { return io::read_pgm(path); }, path, "exceeds the limit of 67108864 pixels");
  fs::remove(path);
}

TEST_CASE("readers: a directory or a FIFO where a file should be is rejected by name") {
  const fs::path dir = scratch_dir() / "a_directory.pgm";
  fs::create_directories(dir);
  const std::string d = dir.string();
  check_error([&] { return io::read_pgm(d); }, d, "is a directory");
  check_error([&] { return io::read_camera(d); }, d, "is a directory");
  check_error([&] { return io::read_joints_csv(d); }, d, "is a directory");
  check_error([&] { return io::read_shape_or_model(d); }, d, "is a directory");
  check_error([&] { return io::load_boost_model(d); }, d, "is a directory");
  const std::string fifo = (scratch_dir() / "a_fifo.pgm").string();
  fs::remove(fifo);
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  // Would block forever if opened; rejected before opening.
  check_error([&] { return io::read_pgm(fifo); }, fifo, "is not a regular file");
  check_error([&] { return io::read_camera(fifo); }, fifo, "is not a regular file");
  check_error([&] { return io::read_joints_csv(fifo); }, fifo, "is not a regular file");
  fs::remove(fifo);
}

TEST_CASE("read_pgm: Netpbm comments wherever the format allows them") {
  // A comment right after a number, after the magic, between lines, and after maxval
  // (its line end is then the single delimiter before the pixels).
  const std::string path =
      write_bytes("comments.pgm", "P5#magic\n# a line\n3 2#c\n#more\n255#last\nABCDEF");
  const auto img = io::read_pgm8(path);
  REQUIRE(img.cols() == 3);
  REQUIRE(img.rows() == 2);
  CHECK(img(0, 0) == 'A');
  CHECK(img(1, 2) == 'F');
  const std::string plain = write_bytes("plain.pgm", "P5 3 2 255\nABCDEF");
  CHECK((io::read_pgm8(plain) == img).all());
}

TEST_CASE("count_frames: a gap in the frame numbers is reported, naming the missing frame") {
  const fs::path seq = scratch_dir() / "gap_sequence";
  fs::remove_all(seq);
  fs::create_directories(seq / "depth");
  std::ofstream(seq / "depth" / "000000.pgm") << "P5 1 1 255\nA";
  std::ofstream(seq / "depth" / "000001.pgm") << "P5 1 1 255\nA";
  CHECK(io::count_frames(seq.string(), "depth", ".pgm") == 2);
  std::ofstream(seq / "depth" / "notes.txt") << "not a frame";
  CHECK(io::count_frames(seq.string(), "depth", ".pgm") == 2);
  std::ofstream(seq / "depth" / "000005.pgm") << "P5 1 1 255\nA";
  check_error([&] { return io::count_frames(seq.string(), "depth", ".pgm"); }, "depth",
              "frame 000002.pgm is missing but 000005.pgm exists");
  CHECK(io::count_frames(seq.string(), "rgb", ".ppm") == 0);  // no folder: no frames
}

TEST_CASE("read_boost_model: a claimed weak count the stream does not hold allocates nothing") {
  std::istringstream in("articulate-boost 1\nfeatures 4\nweak 16000000\n1 1 0.5\n");
  bool threw = false;
  try {
    (void)io::read_boost_model(in);
  } catch (const std::runtime_error& e) {
    threw = true;
    CHECK(std::string(e.what()).find("missing feature index") != std::string::npos);
  }
  CHECK(threw);
}
