#pragma once
// A small PNG writer (8-bit RGB) for pictures meant for people and web pages (the
// README's contact sheets), where PPM cannot be shown. Compression is DEFLATE with the
// fixed Huffman code and greedy LZ77 matching (RFC 1950/1951), enough for the flat
// grey-coded depth frames and drawn skeletons the viewers produce.

#include <articulate/core/image.hpp>

#include "common/atomic_output.hpp"
#include "pnm.hpp"

#include <array>
#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace articulate::io {

namespace detail {

inline std::uint32_t crc32(const unsigned char* data, std::size_t n, std::uint32_t crc = 0) {
  static const auto table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  crc = ~crc;
  for (std::size_t i = 0; i < n; ++i) crc = table[(crc ^ data[i]) & 0xFF] ^ (crc >> 8);
  return ~crc;
}

/// Writes bits least significant first, as DEFLATE wants.
class bit_writer {
 public:
  explicit bit_writer(std::vector<unsigned char>& out) : out_(out) {}
  void bits(std::uint32_t value, int count) {
    for (int i = 0; i < count; ++i) {
      acc_ |= ((value >> i) & 1u) << fill_;
      if (++fill_ == 8) flush_byte();
    }
  }
  /// A Huffman code of `length` bits, sent most significant bit first.
  void code(std::uint32_t value, int length) {
    for (int i = length - 1; i >= 0; --i) bits((value >> i) & 1u, 1);
  }
  void finish() {
    if (fill_ > 0) flush_byte();
  }

 private:
  void flush_byte() {
    out_.push_back(static_cast<unsigned char>(acc_));
    acc_ = 0;
    fill_ = 0;
  }
  std::vector<unsigned char>& out_;
  std::uint32_t acc_ = 0;
  int fill_ = 0;
};

inline void fixed_literal(bit_writer& w, int symbol) {
  if (symbol < 144)
    w.code(static_cast<std::uint32_t>(0x30 + symbol), 8);
  else if (symbol < 256)
    w.code(static_cast<std::uint32_t>(0x190 + symbol - 144), 9);
  else if (symbol < 280)
    w.code(static_cast<std::uint32_t>(symbol - 256), 7);
  else
    w.code(static_cast<std::uint32_t>(0xC0 + symbol - 280), 8);
}

/// zlib stream (RFC 1950) of `data`: one final DEFLATE block with the fixed code.
inline std::vector<unsigned char> zlib_compress(const std::vector<unsigned char>& data) {
  static constexpr std::array<int, 29> length_base = {3,  4,  5,  6,   7,   8,   9,   10,  11, 13,
                                                      15, 17, 19, 23,  27,  31,  35,  43,  51, 59,
                                                      67, 83, 99, 115, 131, 163, 195, 227, 258};
  static constexpr std::array<int, 29> length_extra = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                                       2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
  static constexpr std::array<int, 30> distance_base = {
      1,   2,   3,   4,   5,   7,    9,    13,   17,   25,   33,   49,   65,    97,    129,
      193, 257, 385, 513, 769, 1025, 1537, 2049, 3073, 4097, 6145, 8193, 12289, 16385, 24577};
  static constexpr std::array<int, 30> distance_extra = {0, 0, 0,  0,  1,  1,  2,  2,  3,  3,
                                                         4, 4, 5,  5,  6,  6,  7,  7,  8,  8,
                                                         9, 9, 10, 10, 11, 11, 12, 12, 13, 13};
  std::vector<unsigned char> out = {0x78, 0x01};
  bit_writer w(out);
  w.bits(1, 1);  // final block
  w.bits(1, 2);  // fixed Huffman code
  constexpr int window = 32768, hash_size = 1 << 15;
  std::vector<int> head(hash_size, -1), previous(data.size(), -1);
  const auto hash = [&](std::size_t i) {
    return static_cast<int>(((data[i] << 10) ^ (data[i + 1] << 5) ^ data[i + 2]) & (hash_size - 1));
  };
  const auto insert = [&](std::size_t i) {
    if (i + 2 >= data.size()) return;
    const int h = hash(i);
    previous[i] = head[static_cast<std::size_t>(h)];
    head[static_cast<std::size_t>(h)] = static_cast<int>(i);
  };
  std::size_t i = 0;
  while (i < data.size()) {
    int best_length = 0, best_distance = 0;
    if (i + 2 < data.size()) {
      int candidate = head[static_cast<std::size_t>(hash(i))];
      for (int chain = 0; candidate >= 0 && chain < 32; ++chain) {
        const auto c = static_cast<std::size_t>(candidate);
        if (i - c > static_cast<std::size_t>(window)) break;
        int length = 0;
        while (length < 258 && i + static_cast<std::size_t>(length) < data.size() &&
               data[c + static_cast<std::size_t>(length)] ==
                   data[i + static_cast<std::size_t>(length)])
          ++length;
        if (length > best_length) {
          best_length = length;
          best_distance = static_cast<int>(i - c);
        }
        candidate = previous[c];
      }
    }
    if (best_length >= 3) {
      int l = 28;
      while (length_base[static_cast<std::size_t>(l)] > best_length) --l;
      fixed_literal(w, 257 + l);
      w.bits(static_cast<std::uint32_t>(best_length - length_base[static_cast<std::size_t>(l)]),
             length_extra[static_cast<std::size_t>(l)]);
      int d = 29;
      while (distance_base[static_cast<std::size_t>(d)] > best_distance) --d;
      w.code(static_cast<std::uint32_t>(d), 5);
      w.bits(static_cast<std::uint32_t>(best_distance - distance_base[static_cast<std::size_t>(d)]),
             distance_extra[static_cast<std::size_t>(d)]);
      for (int k = 0; k < best_length; ++k) insert(i + static_cast<std::size_t>(k));
      i += static_cast<std::size_t>(best_length);
    } else {
      fixed_literal(w, data[i]);
      insert(i);
      ++i;
    }
  }
  fixed_literal(w, 256);  // end of block
  w.finish();
  std::uint32_t a = 1, b = 0;  // Adler-32
  for (const unsigned char c : data) {
    a = (a + c) % 65521;
    b = (b + a) % 65521;
  }
  const std::uint32_t adler = (b << 16) | a;
  for (int s = 24; s >= 0; s -= 8) out.push_back(static_cast<unsigned char>(adler >> s));
  return out;
}

}  // namespace detail

/// Writes an 8-bit RGB PNG. Throws std::runtime_error naming the file on failure.
inline void write_png(const std::string& path, image_view<const rgb8> img) {
  std::vector<unsigned char> raw;
  raw.reserve(static_cast<std::size_t>(img.height() * (img.width() * 3 + 1)));
  for (index_t y = 0; y < img.height(); ++y) {
    raw.push_back(0);  // filter: none
    for (index_t x = 0; x < img.width(); ++x)
      raw.insert(raw.end(), {img(x, y).r, img(x, y).g, img(x, y).b});
  }
  std::vector<unsigned char> file = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  const auto chunk = [&](const char* type, const std::vector<unsigned char>& body) {
    const auto n = static_cast<std::uint32_t>(body.size());
    for (int s = 24; s >= 0; s -= 8) file.push_back(static_cast<unsigned char>(n >> s));
    std::vector<unsigned char> typed(type, type + 4);
    typed.insert(typed.end(), body.begin(), body.end());
    file.insert(file.end(), typed.begin(), typed.end());
    const std::uint32_t crc = detail::crc32(typed.data(), typed.size());
    for (int s = 24; s >= 0; s -= 8) file.push_back(static_cast<unsigned char>(crc >> s));
  };
  std::vector<unsigned char> header;
  for (const auto v :
       {static_cast<std::uint32_t>(img.width()), static_cast<std::uint32_t>(img.height())})
    for (int s = 24; s >= 0; s -= 8) header.push_back(static_cast<unsigned char>(v >> s));
  header.insert(header.end(),
                {8, 2, 0, 0, 0});  // 8 bits, RGB, deflate, no filter set, no interlace
  chunk("IHDR", header);
  chunk("IDAT", detail::zlib_compress(raw));
  chunk("IEND", {});
  atomic_output out(path);  // whole or not at all
  out.stream().write(reinterpret_cast<const char*>(file.data()),
                     static_cast<std::streamsize>(file.size()));
  out.commit();
}

}  // namespace articulate::io
