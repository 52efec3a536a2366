#pragma once
// Checks an input path before a reader opens it: it must name an existing regular file
// (a directory, a FIFO or a device is rejected with a clear message: a FIFO would block
// the reader forever, a directory would read as an empty file). Returns the file's size in
// bytes, so a reader can check a header's claimed size against it before allocating.

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

namespace articulate::io {

/// The largest image the readers accept: 2^26 pixels (64 megapixels, 8192 x 8192), so a
/// corrupt header cannot make a reader or a program allocate gigabytes.
inline constexpr std::int64_t max_image_pixels = std::int64_t{1} << 26;

/// The size of the regular file at `path`; throws std::runtime_error "'path': ..." for a
/// missing path, a directory, a FIFO, a socket or a device.
inline std::uintmax_t regular_file_size(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec || !fs::exists(status))
    throw std::runtime_error("'" + path + "': cannot be opened for reading (no such file)");
  if (fs::is_directory(status))
    throw std::runtime_error("'" + path + "': is a directory, expected a file");
  if (!fs::is_regular_file(status))
    throw std::runtime_error(
        "'" + path + "': is not a regular file (a FIFO, socket or device), expected a file");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw std::runtime_error("'" + path + "': cannot read its size: " + ec.message());
  return size;
}

}  // namespace articulate::io
