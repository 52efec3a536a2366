// examples/common/png.hpp: CRC-32 against its check value, and the DEFLATE stream
// decoded by an independent fixed-Huffman inflater written here from RFC 1951.
#include "common/png.hpp"

#include "test_support.hpp"

#include <articulate/core/random.hpp>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace {

// Inflates a zlib stream made of fixed-Huffman and stored blocks (what write_png emits).
std::vector<unsigned char> inflate_fixed(const std::vector<unsigned char>& z) {
  std::size_t bit = 16;  // after the 2-byte zlib header
  const auto get = [&](int n) {
    std::uint32_t v = 0;
    for (int i = 0; i < n; ++i, ++bit) {
      if (bit / 8 >= z.size()) throw std::runtime_error("truncated DEFLATE stream");
      v |= static_cast<std::uint32_t>((z[bit / 8] >> (bit % 8)) & 1) << i;
    }
    return v;
  };
  const auto huff = [&](int n) {  // n bits, most significant first
    std::uint32_t v = 0;
    for (int i = 0; i < n; ++i) v = (v << 1) | get(1);
    return v;
  };
  const auto symbol = [&]() -> int {
    std::uint32_t c = huff(7);
    if (c <= 0x17) return static_cast<int>(256 + c);
    c = (c << 1) | get(1);
    if (c >= 0x30 && c <= 0xBF) return static_cast<int>(c - 0x30);
    if (c >= 0xC0 && c <= 0xC7) return static_cast<int>(280 + c - 0xC0);
    c = (c << 1) | get(1);
    return static_cast<int>(144 + c - 0x190);
  };
  const int lbase[] = {3,  4,  5,  6,  7,  8,  9,  10, 11,  13,  15,  17,  19,  23, 27,
                       31, 35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227, 258};
  const int lextra[] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                        2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
  std::vector<unsigned char> out;
  for (bool last = false; !last;) {
    last = get(1) == 1;
    const auto type = get(2);
    if (type != 1) throw std::runtime_error("not a fixed-Huffman block");
    for (;;) {
      const int s = symbol();
      if (s < 256) {
        out.push_back(static_cast<unsigned char>(s));
        continue;
      }
      if (s == 256) break;
      const int length = lbase[s - 257] + static_cast<int>(get(lextra[s - 257]));
      const int d = static_cast<int>(huff(5));
      // distance base: 1,2,3,4 then pairs doubling
      int base = 1, extra = 0;
      if (d < 4)
        base = d + 1;
      else {
        extra = (d - 2) / 2;
        base = (1 << (extra + 1)) + 1 + (d % 2) * (1 << extra);
      }
      const int distance = base + static_cast<int>(get(extra));
      if (distance > static_cast<int>(out.size()))
        throw std::runtime_error("distance too far back");
      for (int k = 0; k < length; ++k)
        out.push_back(out[out.size() - static_cast<std::size_t>(distance)]);
    }
  }
  return out;
}

}  // namespace

TEST_CASE("png: CRC-32 check value") {
  const std::string check = "123456789";
  CHECK(articulate::io::detail::crc32(reinterpret_cast<const unsigned char*>(check.data()),
                                      check.size()) == 0xCBF43926u);
}

TEST_CASE("png: the DEFLATE stream inflates back to the input") {
  articulate::random_engine g(7);
  std::vector<std::vector<unsigned char>> inputs = {
      {}, {42}, {1, 2}, std::vector<unsigned char>(1000, 9)};
  std::vector<unsigned char> mixed;
  for (int i = 0; i < 70000; ++i)  // longer than the 32 KiB window; runs and noise
    mixed.push_back(i % 5000 < 2500
                        ? static_cast<unsigned char>(i % 7)
                        : static_cast<unsigned char>(articulate::uniform_index(g, 256)));
  inputs.push_back(mixed);
  for (const auto& in : inputs) {
    const auto z = articulate::io::detail::zlib_compress(in);
    CHECK(z[0] == 0x78);
    CHECK(inflate_fixed(z) == in);
    std::uint32_t a = 1, b = 0;
    for (const unsigned char c : in) {
      a = (a + c) % 65521;
      b = (b + a) % 65521;
    }
    const std::size_t n = z.size();
    CHECK(((std::uint32_t{z[n - 4]} << 24) | (std::uint32_t{z[n - 3]} << 16) |
           (std::uint32_t{z[n - 2]} << 8) | z[n - 1]) == ((b << 16) | a));
  }
  // Runs compress: 1000 equal bytes take far fewer than 1000.
  CHECK(articulate::io::detail::zlib_compress(inputs[3]).size() < 40);
}

TEST_CASE("png: file layout and pixel rows") {
  using articulate::io::rgb8;
  articulate::image<rgb8> img(2, 3);
  img << rgb8{1, 2, 3}, rgb8{4, 5, 6}, rgb8{7, 8, 9}, rgb8{10, 11, 12}, rgb8{13, 14, 15},
      rgb8{16, 17, 18};
  const auto path = (std::filesystem::temp_directory_path() / "articulate_test_eval.png").string();
  articulate::io::write_png(path, img);
  std::ifstream in(path, std::ios::binary);
  const std::vector<unsigned char> f((std::istreambuf_iterator<char>(in)),
                                     std::istreambuf_iterator<char>());
  REQUIRE(f.size() > 8 + 25 + 12 + 12);
  CHECK(f[0] == 0x89);
  CHECK(std::string(f.begin() + 12, f.begin() + 16) == "IHDR");
  CHECK(f[19] == 3);  // width
  CHECK(f[23] == 2);  // height
  CHECK(f[24] == 8);  // bit depth
  CHECK(f[25] == 2);  // RGB
  const std::size_t idat = 8 + 25;
  const std::uint32_t n = (std::uint32_t{f[idat]} << 24) | (std::uint32_t{f[idat + 1]} << 16) |
                          (std::uint32_t{f[idat + 2]} << 8) | f[idat + 3];
  CHECK(std::string(f.begin() + idat + 4, f.begin() + idat + 8) == "IDAT");
  const std::vector<unsigned char> z(f.begin() + idat + 8, f.begin() + idat + 8 + n);
  const std::vector<unsigned char> expected = {0, 1,  2,  3,  4,  5,  6,  7,  8,  9,
                                               0, 10, 11, 12, 13, 14, 15, 16, 17, 18};
  CHECK(inflate_fixed(z) == expected);
  CHECK(std::string(f.end() - 8, f.end() - 4) == "IEND");
  std::filesystem::remove(path);
  CHECK_THROWS_AS(articulate::io::write_png("/nonexistent-dir/x.png", img), std::runtime_error);
}
