// Fuzz harness: the camera.txt reader (examples/common/sequence_io.hpp): an accepted
// camera is valid and its scaled copies are too, or the scaling is refused.
#include "common/sequence_io.hpp"

#include "fuzz_support.hpp"

#include <cstddef>
#include <cstdint>
#include <stdexcept>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = articulate::fuzz::input_file(data, size, ".txt");
  try {
    const articulate::pinhole_camera c = articulate::io::read_camera(path);
    c.validate();  // the reader validated it: must not throw
    for (const double factor : {0.5, 2.0}) {
      try {
        (void)c.scaled(factor);
      } catch (const std::invalid_argument&) {
      }
    }
  } catch (const std::runtime_error&) {
  }
  return 0;
}
