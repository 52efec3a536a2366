#pragma once
// Binary PGM (P5, 8 or 16 bit) and PPM (P6, 8 bit) reading and writing for the examples.
// The library never reads files; examples convert files to images in memory here.
// Malformed files (wrong magic, missing or absurd sizes, maxval 0 or > 65535,
// truncated pixel data) raise std::runtime_error naming the file and the problem.
// Nothing is allocated before the header's claimed size has been checked against the
// file's size (a short file is "truncated" whatever its header says), then against
// max_image_pixels. Comments ('#' to the end of the line) are allowed wherever the Netpbm
// format allows them, also right after a number ("176 144#c").

#include <articulate/core/image.hpp>
#include <articulate/imgproc/colour.hpp>

#include "common/atomic_output.hpp"
#include "common/input_file.hpp"

#include <array>
#include <cctype>
#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace articulate::io {

/// The library's 8-bit RGB pixel, so a PPM read here feeds the colour models directly.
using rgb8 = articulate::rgb8;

/// The largest image side the readers accept; larger headers are taken as corrupt.
inline constexpr index_t max_pnm_side = 1 << 15;

struct pnm_header {
  char kind = 0;  ///< '5' for PGM, '6' for PPM
  index_t width = 0, height = 0;
  int maxval = 0;
};

namespace detail {

[[noreturn]] inline void pnm_fail(const std::string& path, const std::string& what) {
  throw std::runtime_error("PNM file '" + path + "': " + what);
}

inline long long read_header_number(std::istream& in, const std::string& path, const char* field) {
  // Skip white space and '#' comments, then read decimal digits.
  int c = in.get();
  while (in && (std::isspace(c) || c == '#')) {
    if (c == '#')
      while (in && c != '\n' && c != '\r') c = in.get();
    c = in.get();
  }
  if (!in || !std::isdigit(c)) pnm_fail(path, std::string("missing ") + field + " in header");
  long long value = 0;
  while (in && std::isdigit(c)) {
    value = value * 10 + (c - '0');
    if (value > (1LL << 40)) pnm_fail(path, std::string(field) + " is absurdly large");
    c = in.get();
  }
  // A comment may follow the number directly; it ends at the line end, which is then the
  // white space after the number (after maxval: the single delimiter before the pixels).
  if (in && c == '#')
    while (in && c != '\n' && c != '\r') c = in.get();
  if (!in || !std::isspace(c)) pnm_fail(path, std::string("malformed ") + field + " in header");
  return value;
}

inline pnm_header read_header(std::istream& in, const std::string& path) {
  char magic[2] = {0, 0};
  in.read(magic, 2);
  if (!in || magic[0] != 'P' || (magic[1] != '5' && magic[1] != '6'))
    pnm_fail(path, "not a binary PGM (P5) or PPM (P6) file");
  pnm_header h;
  h.kind = magic[1];
  h.width = static_cast<index_t>(read_header_number(in, path, "width"));
  h.height = static_cast<index_t>(read_header_number(in, path, "height"));
  h.maxval = static_cast<int>(std::min(read_header_number(in, path, "maxval"), 1LL << 20));
  if (h.width <= 0 || h.height <= 0 || h.width > max_pnm_side || h.height > max_pnm_side)
    pnm_fail(path, "image size " + std::to_string(h.width) + "x" + std::to_string(h.height) +
                       " is not between 1 and " + std::to_string(max_pnm_side));
  if (h.maxval <= 0 || h.maxval > 65535)
    pnm_fail(path, "maxval " + std::to_string(h.maxval) + " is not between 1 and 65535");
  return h;
}

inline std::vector<unsigned char> read_samples(std::istream& in, const std::string& path,
                                               std::size_t count) {
  std::vector<unsigned char> bytes(count);
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(count));
  if (static_cast<std::size_t>(in.gcount()) != count)
    pnm_fail(path, "truncated: expected " + std::to_string(count) + " bytes of pixel data, found " +
                       std::to_string(in.gcount()));
  return bytes;
}

/// An open PNM input and the file's size in bytes.
struct pnm_input {
  std::ifstream in;
  std::uintmax_t size = 0;
};

inline pnm_input open_in(const std::string& path) {
  pnm_input f;
  f.size = regular_file_size(path);  // a directory, FIFO or device is named and rejected
  f.in.open(path, std::ios::binary);
  if (!f.in) pnm_fail(path, "cannot be opened for reading");
  return f;
}

/// Checks, before anything is allocated, that the file holds the `bytes` of pixel data the
/// header claims after the header, then that the image is within max_image_pixels.
inline void check_claimed_size(pnm_input& f, const std::string& path, const pnm_header& h,
                               std::size_t bytes) {
  const std::streamoff at = f.in.tellg();
  const std::uintmax_t left = at < 0 || static_cast<std::uintmax_t>(at) > f.size
                                  ? 0
                                  : f.size - static_cast<std::uintmax_t>(at);
  if (left < bytes)
    pnm_fail(path, "truncated: the " + std::to_string(h.width) + "x" + std::to_string(h.height) +
                       " header needs " + std::to_string(bytes) +
                       " bytes of pixel data, the file has " + std::to_string(left));
  if (h.width * h.height > max_image_pixels)
    pnm_fail(path, "image size " + std::to_string(h.width) + "x" + std::to_string(h.height) +
                       " exceeds the limit of " + std::to_string(max_image_pixels) + " pixels");
}

/// Writes `bytes` after `header` to `path`, whole or not at all (atomic_output.hpp).
inline void write_whole(const std::string& path, const std::string& header,
                        const std::vector<unsigned char>& bytes) {
  atomic_output file(path);
  file.stream() << header;
  file.stream().write(reinterpret_cast<const char*>(bytes.data()),
                      static_cast<std::streamsize>(bytes.size()));
  file.commit();
}

}  // namespace detail

/// Reads a P5 file of any maxval (8 or 16 bit samples, big-endian as the format says).
inline image<std::uint16_t> read_pgm(const std::string& path, int* maxval = nullptr) {
  auto file = detail::open_in(path);
  const pnm_header h = detail::read_header(file.in, path);
  if (h.kind != '5') detail::pnm_fail(path, "is a PPM (P6), expected a PGM (P5)");
  const std::size_t bytes_per_sample = h.maxval > 255 ? 2 : 1;
  const auto count = static_cast<std::size_t>(h.width * h.height);
  detail::check_claimed_size(file, path, h, count * bytes_per_sample);
  const auto bytes = detail::read_samples(file.in, path, count * bytes_per_sample);
  image<std::uint16_t> img(h.height, h.width);
  std::uint16_t* out = img.data();
  for (std::size_t i = 0; i < count; ++i) {
    out[i] = bytes_per_sample == 2
                 ? static_cast<std::uint16_t>((bytes[2 * i] << 8) | bytes[2 * i + 1])
                 : static_cast<std::uint16_t>(bytes[i]);
    if (out[i] > h.maxval) detail::pnm_fail(path, "a sample exceeds maxval");
  }
  if (maxval) *maxval = h.maxval;
  return img;
}

/// Reads an 8-bit P5 file; a 16-bit file is an error.
inline image<std::uint8_t> read_pgm8(const std::string& path) {
  int maxval = 0;
  const image<std::uint16_t> wide = read_pgm(path, &maxval);
  if (maxval > 255) detail::pnm_fail(path, "is 16-bit, expected an 8-bit PGM");
  return wide.cast<std::uint8_t>();
}

/// Reads a P6 file with maxval <= 255.
inline image<rgb8> read_ppm(const std::string& path) {
  auto file = detail::open_in(path);
  const pnm_header h = detail::read_header(file.in, path);
  if (h.kind != '6') detail::pnm_fail(path, "is a PGM (P5), expected a PPM (P6)");
  if (h.maxval > 255) detail::pnm_fail(path, "16-bit PPM is not supported");
  const auto count = static_cast<std::size_t>(h.width * h.height);
  detail::check_claimed_size(file, path, h, 3 * count);
  const auto bytes = detail::read_samples(file.in, path, 3 * count);
  image<rgb8> img(h.height, h.width);
  for (std::size_t i = 0; i < count; ++i)
    img.data()[i] = rgb8{bytes[3 * i], bytes[3 * i + 1], bytes[3 * i + 2]};
  return img;
}

/// Writes a P5 file with the given maxval (255 -> 8-bit samples, else 16-bit).
inline void write_pgm(const std::string& path, image_view<const std::uint16_t> img,
                      int maxval = 65535) {
  if (maxval <= 0 || maxval > 65535) detail::pnm_fail(path, "maxval must be between 1 and 65535");
  std::vector<unsigned char> bytes;
  bytes.reserve(static_cast<std::size_t>(img.size()) * 2);
  for (index_t y = 0; y < img.height(); ++y)
    for (index_t x = 0; x < img.width(); ++x) {
      const std::uint16_t v = img(x, y);
      if (maxval > 255) bytes.push_back(static_cast<unsigned char>(v >> 8));
      bytes.push_back(static_cast<unsigned char>(v & 0xff));
    }
  detail::write_whole(path,
                      "P5\n" + std::to_string(img.width()) + ' ' + std::to_string(img.height()) +
                          '\n' + std::to_string(maxval) + '\n',
                      bytes);
}

inline void write_pgm8(const std::string& path, image_view<const std::uint8_t> img) {
  const image<std::uint16_t> wide = img.map().template cast<std::uint16_t>();
  write_pgm(path, wide, 255);
}

inline void write_ppm(const std::string& path, image_view<const rgb8> img) {
  std::vector<unsigned char> bytes;
  bytes.reserve(static_cast<std::size_t>(img.size()) * 3);
  for (index_t y = 0; y < img.height(); ++y)
    for (index_t x = 0; x < img.width(); ++x) {
      const rgb8 p = img(x, y);
      bytes.insert(bytes.end(), {p.r, p.g, p.b});
    }
  detail::write_whole(
      path, "P6\n" + std::to_string(img.width()) + ' ' + std::to_string(img.height()) + "\n255\n",
      bytes);
}

/// Depth in metres (float, NaN-free: 0 = no return) from a 16-bit millimetre PGM image.
inline image<float> depth_from_millimetres(image_view<const std::uint16_t> mm) {
  image<float> metres(mm.height(), mm.width());
  for (index_t y = 0; y < mm.height(); ++y)
    for (index_t x = 0; x < mm.width(); ++x) metres(y, x) = 0.001f * static_cast<float>(mm(x, y));
  return metres;
}

/// 16-bit millimetres from depth in metres; no measurement (0, NaN, negative) -> 0.
inline image<std::uint16_t> depth_to_millimetres(image_view<const float> metres) {
  image<std::uint16_t> mm(metres.height(), metres.width());
  for (index_t y = 0; y < metres.height(); ++y)
    for (index_t x = 0; x < metres.width(); ++x) {
      const float d = metres(x, y);
      const float scaled = has_depth(d) ? std::min(d * 1000.0f + 0.5f, 65535.0f) : 0.0f;
      mm(y, x) = static_cast<std::uint16_t>(scaled);
    }
  return mm;
}

}  // namespace articulate::io
