// Fuzz harness: stereo.txt as track_stereo reads it (examples/common/key_value_txt.hpp
// with the same keys and checks: "baseline B" in metres > 0, "disparity_scale S" > 0). An
// accepted file gives finite positive values; anything else is std::runtime_error.
#include "common/key_value_txt.hpp"

#include "fuzz_support.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = articulate::fuzz::input_file(data, size, ".txt");
  double baseline = 0, disparity_scale = 16;
  bool has_baseline = false;
  try {
    const auto lines =
        articulate::io::read_key_values(path, [&](const std::string& key, const std::string& value,
                                                  const articulate::io::key_value_failure& fail) {
          const double v = articulate::io::parse_key_number(key, value, fail);
          if (key == "baseline") {
            if (!(std::isfinite(v) && v > 0)) fail("baseline must be > 0 metres");
            baseline = v;
            has_baseline = true;
          } else if (key == "disparity_scale") {
            if (!(std::isfinite(v) && v > 0)) fail("disparity_scale must be > 0");
            disparity_scale = v;
          } else {
            fail("unknown key '" + key + "' (baseline, disparity_scale)");
          }
        });
    if (lines.size() > 2) __builtin_trap();  // only two keys exist, each at most once
    if (has_baseline && !(std::isfinite(baseline) && baseline > 0)) __builtin_trap();
    if (!(std::isfinite(disparity_scale) && disparity_scale > 0)) __builtin_trap();
  } catch (const std::runtime_error&) {
  }
  return 0;
}
