#include "common/pnm.hpp"

#include "test_support.hpp"

#include <filesystem>
#include <fstream>
#include <string>

using namespace articulate;
namespace fs = std::filesystem;

namespace {

std::string scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "articulate_test_io";
  fs::create_directories(dir);
  return (dir / name).string();
}

std::string write_bytes(const std::string& name, const std::string& bytes) {
  const std::string path = scratch(name);
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

void check_rejected(const std::string& name, const std::string& bytes, const std::string& why) {
  const std::string path = write_bytes(name, bytes);
  bool threw = false;
  try {
    (void)io::read_pgm(path);
  } catch (const std::runtime_error& e) {
    threw = true;
    INFO("message: ", e.what());
    CHECK(std::string(e.what()).find(why) != std::string::npos);
  }
  CHECK_MESSAGE(threw, name);
}

}  // namespace

TEST_CASE("16-bit PGM round trip, big-endian samples") {
  image<std::uint16_t> img(3, 4);  // 4 wide, 3 tall
  for (index_t i = 0; i < img.size(); ++i) img.data()[i] = static_cast<std::uint16_t>(i * 5000 + 7);
  const std::string path = scratch("round16.pgm");
  io::write_pgm(path, img);
  int maxval = 0;
  const auto back = io::read_pgm(path, &maxval);
  CHECK(maxval == 65535);
  CHECK((back == img).all());
  // The first sample, 7, is written high byte first.
  std::ifstream in(path, std::ios::binary);
  const std::string all((std::istreambuf_iterator<char>(in)), {});
  CHECK(all.substr(0, 15) == std::string("P5\n4 3\n65535\n\0\x07", 15));
}

TEST_CASE("8-bit PGM and PPM round trips, header comments") {
  image<std::uint8_t> gray(2, 3);
  gray << 0, 1, 2, 253, 254, 255;
  const std::string p8 = scratch("round8.pgm");
  io::write_pgm8(p8, gray);
  CHECK((io::read_pgm8(p8) == gray).all());

  image<io::rgb8> colour(2, 2);
  colour(0, 0) = {255, 0, 0};
  colour(0, 1) = {0, 255, 0};
  colour(1, 0) = {0, 0, 255};
  colour(1, 1) = {10, 20, 30};
  const std::string p6 = scratch("round.ppm");
  io::write_ppm(p6, colour);
  const auto back = io::read_ppm(p6);
  REQUIRE(back.rows() == 2);
  for (index_t i = 0; i < 4; ++i) CHECK(back.data()[i] == colour.data()[i]);

  const std::string commented =
      write_bytes("comment.pgm", std::string("P5\n# made by hand\n2 1\n# max\n255\n\x05\x06", 34));
  const auto c = io::read_pgm8(commented);
  CHECK(c(0, 0) == 5);
  CHECK(c(0, 1) == 6);
}

TEST_CASE("malformed PNM files are errors, not crashes") {
  check_rejected("magic.pgm", "P2\n2 2\n255\n....", "not a binary PGM");
  check_rejected("empty.pgm", "", "not a binary PGM");
  check_rejected("truncated.pgm", "P5\n4 4\n255\nabc", "truncated");
  check_rejected("truncated16.pgm", "P5\n2 2\n65535\nabcdef", "truncated");
  check_rejected("maxval0.pgm", "P5\n2 2\n0\nabcd", "maxval");
  check_rejected("maxval_big.pgm", "P5\n2 2\n70000\nabcd", "maxval");
  check_rejected("absurd.pgm", "P5\n100000 100000\n255\n", "image size");
  check_rejected("huge_number.pgm", "P5\n99999999999999999999 2\n255\n", "absurdly large");
  check_rejected("zero.pgm", "P5\n0 5\n255\n", "image size");
  check_rejected("nosize.pgm", "P5\n", "missing width");
  check_rejected("garbage.pgm", "P5\n2x 2\n255\nabcd", "malformed width");
  check_rejected("over.pgm", std::string("P5\n1 1\n100\n\xc8", 13), "exceeds maxval");
  CHECK_THROWS_AS(io::read_pgm(scratch("does_not_exist.pgm")), std::runtime_error);
  const std::string ppm = write_bytes("colour.ppm", "P6\n1 1\n255\nabc");
  CHECK_THROWS_AS(io::read_pgm(ppm), std::runtime_error);
  const std::string pgm = write_bytes("gray.pgm", "P5\n1 1\n255\na");
  CHECK_THROWS_AS(io::read_ppm(pgm), std::runtime_error);
  const std::string wide = write_bytes("wide.pgm", "P5\n1 1\n1000\nab");
  CHECK_THROWS_AS(io::read_pgm8(wide), std::runtime_error);
  CHECK_THROWS_AS(io::read_ppm(write_bytes("t.ppm", "P6\n2 2\n255\nabc")), std::runtime_error);
}

TEST_CASE("depth conversion: millimetres to metres and back, no-return stays 0") {
  image<float> metres(1, 4);
  metres << 1.2345f, 0.0f, std::numeric_limits<float>::quiet_NaN(), 70.0f;
  const auto mm = io::depth_to_millimetres(metres);
  CHECK(mm(0, 0) == 1235);
  CHECK(mm(0, 1) == 0);
  CHECK(mm(0, 2) == 0);
  CHECK(mm(0, 3) == 65535);  // saturates instead of wrapping
  const auto back = io::depth_from_millimetres(mm);
  CHECK(back(0, 0) == doctest::Approx(1.235f));
  CHECK(back(0, 1) == 0.0f);
}
