#pragma once
// Shared by the fuzz harnesses: the input bytes as a file (the examples' readers take
// paths), one per process so parallel fuzzers do not collide. The file goes to /dev/shm
// (memory) when it exists, else to the temporary folder: a disk write per input would
// dominate the harness's speed.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace articulate::fuzz {

inline std::string input_file(const std::uint8_t* data, std::size_t size, const char* extension) {
  static const std::filesystem::path folder = std::filesystem::is_directory("/dev/shm")
                                                  ? std::filesystem::path("/dev/shm")
                                                  : std::filesystem::temp_directory_path();
  const std::string path =
      (folder /
       ("articulate_fuzz_" + std::to_string(static_cast<long long>(::getpid())) + extension))
          .string();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

}  // namespace articulate::fuzz
