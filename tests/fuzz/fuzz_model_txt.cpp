// Fuzz harness: the model.txt and shape file readers (examples/common/model_txt.hpp,
// shape_txt.hpp); an accepted shape is valid.
#include "common/model_txt.hpp"
#include "common/shape_txt.hpp"

#include "fuzz_support.hpp"

#include <cstddef>
#include <cstdint>
#include <stdexcept>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = articulate::fuzz::input_file(data, size, ".txt");
  try {
    (void)articulate::io::read_model_txt(path);
  } catch (const std::runtime_error&) {
  }
  try {
    const auto source = articulate::io::read_shape_or_model(path);
    source.shape.validate();  // accepted: must be valid
  } catch (const std::runtime_error&) {
  }
  return 0;
}
