#pragma once
// Reading a photograph of any common format into the library's 8-bit RGB image, for the
// examples (the library itself takes pixels in memory and never reads files).
//
// Formats, recognised by their first bytes (never by the file name's extension):
//   binary PGM (P5, 8 or 16 bit; grey -> r = g = b, 16-bit samples scaled by 255 / maxval)
//   and PPM (P6, 8 bit), read by pnm.hpp; PNG and baseline/progressive JPEG, decoded by
//   stb_image (Debian's libstb-dev, header <stb/stb_image.h>). Grey, grey+alpha and RGBA
//   files become RGB (alpha is dropped, not blended); 16-bit PNG samples are reduced to
//   8 bits. Other formats (BMP, GIF, TIFF, ...) are rejected.
//
// Limits: at most max_image_file_bytes bytes in the file and at most max_image_file_pixels
// pixels (the size is read from the header before any pixel is decoded, so a forged header
// cannot make the reader allocate gigabytes). Every failure raises std::runtime_error whose
// message starts with "image file '<path>': " and says what is wrong.

#include <articulate/core/image.hpp>
#include <articulate/imgproc/colour.hpp>

#include "pnm.hpp"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

// stb_image is compiled into each translation unit that includes this header, with static
// linkage (no symbol clash between examples or test files). Only the decoders this header
// accepts are built.
#if !defined(ARTICULATE_STB_IMAGE_INCLUDED)
#define ARTICULATE_STB_IMAGE_INCLUDED
#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#define STBI_ONLY_JPEG
#define STBI_NO_STDIO
#define STBI_FAILURE_USERMSG
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#endif
#include <stb/stb_image.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif
#endif

namespace articulate::io {

/// The largest file read_image_file opens (256 MiB): larger files are refused unread.
inline constexpr std::uintmax_t max_image_file_bytes = std::uintmax_t{256} << 20;

/// The most pixels read_image_file decodes (64 M, e.g. 8192 x 8192).
inline constexpr long long max_image_file_pixels = 1LL << 26;

/// What read_image_file recognised a file as.
enum class image_file_format { pnm, png, jpeg, unknown };

/// The format of a file from its first bytes (P5/P6, the PNG signature, the JPEG SOI marker).
[[nodiscard]] inline image_file_format sniff_image_format(const unsigned char* bytes,
                                                          std::size_t n) noexcept {
  static constexpr unsigned char png_sig[8] = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};
  if (n >= 2 && bytes[0] == 'P' && (bytes[1] == '5' || bytes[1] == '6'))
    return image_file_format::pnm;
  if (n >= 8 && std::memcmp(bytes, png_sig, 8) == 0) return image_file_format::png;
  if (n >= 3 && bytes[0] == 0xFF && bytes[1] == 0xD8 && bytes[2] == 0xFF)
    return image_file_format::jpeg;
  return image_file_format::unknown;
}

namespace detail {

[[noreturn]] inline void image_file_fail(const std::string& path, const std::string& what) {
  throw std::runtime_error("image file '" + path + "': " + what);
}

inline std::vector<unsigned char> read_whole_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) image_file_fail(path, "cannot be opened for reading");
  const std::streamoff end = in.tellg();
  if (end < 0) image_file_fail(path, "cannot be read (not a regular file?)");
  if (static_cast<std::uintmax_t>(end) > max_image_file_bytes)
    image_file_fail(path, "is " + std::to_string(end) + " bytes, more than the limit of " +
                              std::to_string(max_image_file_bytes));
  in.seekg(0);
  std::vector<unsigned char> bytes(static_cast<std::size_t>(end));
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(end));
  if (in.gcount() != static_cast<std::streamsize>(end)) image_file_fail(path, "read failed");
  return bytes;
}

inline image<rgb8> decode_with_stb(const std::string& path, const std::vector<unsigned char>& b,
                                   const char* format) {
  if (b.size() > static_cast<std::size_t>(1u << 30)) image_file_fail(path, "too large");
  const int n = static_cast<int>(b.size());
  int w = 0, h = 0, channels = 0;
  if (stbi_info_from_memory(b.data(), n, &w, &h, &channels) == 0)
    image_file_fail(
        path, std::string("is not a readable ") + format + " (" + stbi_failure_reason() + ")");
  if (w <= 0 || h <= 0 || static_cast<long long>(w) * h > max_image_file_pixels)
    image_file_fail(path, "image size " + std::to_string(w) + "x" + std::to_string(h) +
                              " is empty or more than " + std::to_string(max_image_file_pixels) +
                              " pixels");
  int dw = 0, dh = 0, dc = 0;
  unsigned char* pixels = stbi_load_from_memory(b.data(), n, &dw, &dh, &dc, 3);
  if (pixels == nullptr)
    image_file_fail(path,
                    std::string("is a corrupt ") + format + " (" + stbi_failure_reason() + ")");
  if (dw != w || dh != h) {
    stbi_image_free(pixels);
    image_file_fail(path, "decoded size differs from its header");
  }
  image<rgb8> img(h, w);
  std::memcpy(static_cast<void*>(img.data()), pixels, static_cast<std::size_t>(w) * h * 3);
  stbi_image_free(pixels);
  return img;
}

}  // namespace detail

/// Reads a PGM, PPM, PNG or JPEG file into RGB (see the header comment for conversions and
/// limits). Throws std::runtime_error naming the file on any failure.
[[nodiscard]] inline image<rgb8> read_image_file(const std::string& path) {
  const std::vector<unsigned char> bytes = detail::read_whole_file(path);
  if (bytes.empty()) detail::image_file_fail(path, "is empty");
  switch (sniff_image_format(bytes.data(), bytes.size())) {
    case image_file_format::pnm: {
      // pnm.hpp's errors name the file too.
      if (bytes[1] == '6') return read_ppm(path);
      int maxval = 0;
      const image<std::uint16_t> grey = read_pgm(path, &maxval);
      image<rgb8> img(grey.rows(), grey.cols());
      for (index_t i = 0; i < grey.size(); ++i) {
        const auto v = static_cast<std::uint8_t>((grey.data()[i] * 255 + maxval / 2) / maxval);
        img.data()[i] = rgb8{v, v, v};
      }
      return img;
    }
    case image_file_format::png:
      return detail::decode_with_stb(path, bytes, "PNG");
    case image_file_format::jpeg:
      return detail::decode_with_stb(path, bytes, "JPEG");
    case image_file_format::unknown:
      break;
  }
  detail::image_file_fail(path, "is not a PGM/PPM (P5/P6), PNG or JPEG file");
}

/// Luma (ITU-R BT.601: 0.299 R + 0.587 G + 0.114 B, rounded) of an RGB image, the grey
/// image the face detector reads; the weights are those OpenCV's RGB-to-grey conversion uses,
/// in its 14-bit fixed-point form, so both detectors see identical pixels.
[[nodiscard]] inline image<std::uint8_t> luma_of(image_view<const rgb8> rgb) {
  image<std::uint8_t> grey(rgb.height(), rgb.width());
  for (index_t y = 0; y < rgb.height(); ++y)
    for (index_t x = 0; x < rgb.width(); ++x) {
      const rgb8 p = rgb(x, y);
      // cv::cvtColor RGB2GRAY: (R*4899 + G*9617 + B*1868 + 8192) >> 14.
      grey(y, x) = static_cast<std::uint8_t>((p.r * 4899 + p.g * 9617 + p.b * 1868 + 8192) >> 14);
    }
  return grey;
}

}  // namespace articulate::io
