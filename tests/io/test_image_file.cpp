#include "common/image_file.hpp"
#include "common/png.hpp"
#include "common/pnm.hpp"

#include "test_support.hpp"

#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#endif
#include <stb/stb_image_write.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

using namespace articulate;
namespace fs = std::filesystem;

namespace {

std::string scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "articulate_test_image_file";
  fs::create_directories(dir);
  return (dir / name).string();
}

std::string write_bytes(const std::string& name, const std::vector<unsigned char>& bytes) {
  const std::string path = scratch(name);
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
  return path;
}

// A PNG of the given colour type (0 grey, 2 RGB, 4 grey+alpha, 6 RGBA) and bit depth with
// unfiltered rows, assembled here byte by byte.
std::vector<unsigned char> make_png(std::uint32_t w, std::uint32_t h, int colour_type,
                                    const std::vector<unsigned char>& raw_rows, int depth = 8) {
  std::vector<unsigned char> file = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  const auto chunk = [&](const char* type, const std::vector<unsigned char>& body) {
    const auto n = static_cast<std::uint32_t>(body.size());
    for (int s = 24; s >= 0; s -= 8) file.push_back(static_cast<unsigned char>(n >> s));
    std::vector<unsigned char> typed(type, type + 4);
    typed.insert(typed.end(), body.begin(), body.end());
    file.insert(file.end(), typed.begin(), typed.end());
    const std::uint32_t crc = io::detail::crc32(typed.data(), typed.size());
    for (int s = 24; s >= 0; s -= 8) file.push_back(static_cast<unsigned char>(crc >> s));
  };
  std::vector<unsigned char> header;
  for (const auto v : {w, h})
    for (int s = 24; s >= 0; s -= 8) header.push_back(static_cast<unsigned char>(v >> s));
  header.insert(header.end(), {static_cast<unsigned char>(depth),
                               static_cast<unsigned char>(colour_type), 0, 0, 0});
  chunk("IHDR", header);
  chunk("IDAT", io::detail::zlib_compress(raw_rows));
  chunk("IEND", {});
  return file;
}

void check_rejected(const std::string& path, const std::string& why) {
  bool threw = false;
  try {
    (void)io::read_image_file(path);
  } catch (const std::runtime_error& e) {
    threw = true;
    const std::string message = e.what();
    INFO("message: ", message);
    CHECK(message.find(path) != std::string::npos);
    CHECK(message.find(why) != std::string::npos);
  }
  CHECK_MESSAGE(threw, path);
}

image<rgb8> test_pattern(index_t w, index_t h) {
  image<rgb8> img(h, w);
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x)
      img(y, x) = rgb8{static_cast<std::uint8_t>(x * 37 + y), static_cast<std::uint8_t>(y * 53),
                       static_cast<std::uint8_t>(255 - x * y)};
  return img;
}

}  // namespace

TEST_CASE("image files: PPM and PNG round trips are exact, whatever the file is called") {
  const image<rgb8> img = test_pattern(7, 5);
  const std::string ppm = scratch("pattern.ppm");
  io::write_ppm(ppm, img);
  CHECK((io::read_image_file(ppm) == img).all());
  // The format comes from the bytes: a PNG named .jpg is still read as PNG.
  const std::string png = scratch("pattern_named.jpg");
  io::write_png(png, img);
  const image<rgb8> back = io::read_image_file(png);
  REQUIRE(back.rows() == 5);
  REQUIRE(back.cols() == 7);
  CHECK((back == img).all());
}

TEST_CASE("image files: grey PGM (8 and 16 bit) and grey/alpha PNG become RGB") {
  image<std::uint16_t> wide(1, 3);
  wide << 0, 1000, 65535;
  const std::string p16 = scratch("grey16.pgm");
  io::write_pgm(p16, wide);
  const image<rgb8> g16 = io::read_image_file(p16);
  // 1000 * 255 / 65535 = 3.89 -> 4.
  CHECK(g16(0, 0) == rgb8{0, 0, 0});
  CHECK(g16(0, 1) == rgb8{4, 4, 4});
  CHECK(g16(0, 2) == rgb8{255, 255, 255});

  // Grey + alpha, 2x1: alpha is dropped, not blended.
  const auto ga = write_bytes("grey_alpha.png", make_png(2, 1, 4, {0, 10, 255, 200, 0}));
  const image<rgb8> g = io::read_image_file(ga);
  REQUIRE(g.cols() == 2);
  CHECK(g(0, 0) == rgb8{10, 10, 10});
  CHECK(g(0, 1) == rgb8{200, 200, 200});

  // RGBA, 1x2 (two rows).
  const auto rgba = write_bytes("rgba.png", make_png(1, 2, 6, {0, 1, 2, 3, 0, 0, 9, 8, 7, 255}));
  const image<rgb8> c = io::read_image_file(rgba);
  REQUIRE(c.rows() == 2);
  CHECK(c(0, 0) == rgb8{1, 2, 3});
  CHECK(c(1, 0) == rgb8{9, 8, 7});
}

TEST_CASE("image files: a JPEG of flat 8x8 blocks decodes to the blocks' colours") {
  // Flat blocks aligned to the 8x8 DCT grid with no chroma subsampling survive JPEG at
  // quality 100 within a few grey levels (only the DC coefficient is non-zero).
  const index_t w = 16, h = 8;
  std::vector<unsigned char> rgb(static_cast<std::size_t>(w * h * 3));
  const rgb8 left{200, 40, 30}, right{20, 90, 220};
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x) {
      const rgb8 c = x < 8 ? left : right;
      const auto i = static_cast<std::size_t>((y * w + x) * 3);
      rgb[i] = c.r;
      rgb[i + 1] = c.g;
      rgb[i + 2] = c.b;
    }
  const std::string path = scratch("blocks.jpg");
  REQUIRE(stbi_write_jpg(path.c_str(), static_cast<int>(w), static_cast<int>(h), 3, rgb.data(),
                         100) != 0);
  const image<rgb8> img = io::read_image_file(path);
  REQUIRE(img.rows() == h);
  REQUIRE(img.cols() == w);
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x) {
      const rgb8 want = x < 8 ? left : right;
      const rgb8 got = img(y, x);
      CHECK(std::abs(got.r - want.r) <= 4);
      CHECK(std::abs(got.g - want.g) <= 4);
      CHECK(std::abs(got.b - want.b) <= 4);
    }
}

TEST_CASE("image files: unreadable, truncated, foreign and oversized files name the file") {
  check_rejected(scratch("does_not_exist.png"), "cannot be opened");
  check_rejected(write_bytes("empty.png", {}), "is empty");
  check_rejected(write_bytes("bitmap.bmp", {'B', 'M', 0, 0, 0, 0, 0, 0}),
                 "is not a PGM/PPM (P5/P6), PNG or JPEG");
  check_rejected(write_bytes("ascii.ppm", {'P', '3', '\n', '1', ' ', '1', '\n'}), "is not a PGM");
  // A PNG cut inside its pixel data.
  std::vector<unsigned char> png = make_png(4, 4, 2, std::vector<unsigned char>(4 * 13, 7));
  png.resize(png.size() - 20);
  check_rejected(write_bytes("truncated.png", png), "corrupt PNG");
  // A JPEG that is only its start marker.
  check_rejected(write_bytes("stub.jpg", {0xFF, 0xD8, 0xFF, 0xE0, 0, 16}), "JPEG");
  // A forged header of 10000 x 7000 pixels (70 M) is refused before decoding.
  check_rejected(write_bytes("huge.png", make_png(10000, 7000, 2, {0})), "10000x7000");
  // A PPM cut short is reported by the PNM reader, naming the file as well.
  const std::string cut = scratch("cut.ppm");
  io::write_ppm(cut, test_pattern(4, 4));
  fs::resize_file(cut, fs::file_size(cut) - 5);
  check_rejected(cut, "truncated");
}

TEST_CASE("image files: luma uses BT.601 weights in OpenCV's fixed point") {
  image<rgb8> img(1, 4);
  img << rgb8{255, 0, 0}, rgb8{0, 255, 0}, rgb8{0, 0, 255}, rgb8{100, 150, 200};
  const image<std::uint8_t> y = io::luma_of(img);
  CHECK(int(y(0, 0)) == 76);   // 0.299 * 255 = 76.2
  CHECK(int(y(0, 1)) == 150);  // 0.587 * 255 = 149.7
  CHECK(int(y(0, 2)) == 29);   // 0.114 * 255 = 29.1
  CHECK(int(y(0, 3)) == 141);  // 29.9 + 88.05 + 22.8 = 140.75
}
