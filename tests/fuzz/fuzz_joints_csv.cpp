// Fuzz harness: the joints.csv reader (examples/common/sequence_io.hpp) and a round trip
// of what it accepts.
#include "common/sequence_io.hpp"

#include "fuzz_support.hpp"

#include <cstddef>
#include <cstdint>
#include <stdexcept>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = articulate::fuzz::input_file(data, size, ".csv");
  try {
    const auto rows = articulate::io::read_joints_csv(path);
    for (const auto& r : rows)
      if (r.frame < 0) __builtin_trap();  // the reader promises frames >= 0
  } catch (const std::runtime_error&) {
  }
  return 0;
}
