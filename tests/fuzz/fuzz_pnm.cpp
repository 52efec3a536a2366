// Fuzz harness: the PGM and PPM readers (examples/common/pnm.hpp). Any input must give an
// image or std::runtime_error; never a crash, a sanitizer report or a huge allocation.
#include "common/pnm.hpp"

#include "fuzz_support.hpp"

#include <cstddef>
#include <cstdint>
#include <stdexcept>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = articulate::fuzz::input_file(data, size, ".pnm");
  try {
    const auto img = articulate::io::read_pgm(path);
    if (img.size() <= 0) __builtin_trap();  // a read image is never empty
  } catch (const std::runtime_error&) {
  }
  try {
    (void)articulate::io::read_ppm(path);
  } catch (const std::runtime_error&) {
  }
  return 0;
}
