// Fuzz harness: the boosted-detector model reader (examples/common/boost_model_text.hpp),
// through the file as the programs load it (load_boost_model). Any input gives a model or
// std::runtime_error naming the file; an accepted model writes and reads back equal (every
// threshold and output finite) and scores a feature vector of its size, never to NaN.
#include "common/boost_model_text.hpp"

#include "fuzz_support.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <sstream>
#include <stdexcept>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = articulate::fuzz::input_file(data, size, ".txt");
  try {
    const articulate::boosted_classifier model = articulate::io::load_boost_model(path);
    std::stringstream text;
    articulate::io::write_boost_model(text, model);
    const articulate::boosted_classifier back = articulate::io::read_boost_model(text);
    if (back.feature_count != model.feature_count || back.weak.size() != model.weak.size())
      __builtin_trap();
    for (std::size_t k = 0; k < model.weak.size(); ++k)
      if (back.weak[k].feature != model.weak[k].feature ||
          back.weak[k].thresholds != model.weak[k].thresholds ||
          back.weak[k].outputs != model.weak[k].outputs)
        __builtin_trap();
    if (model.feature_count <= 4096) {
      const std::vector<float> features(model.feature_count, 0.5f);
      // Finite outputs may sum beyond DBL_MAX (a score of +-infinity, probability 1 or 0),
      // never to NaN.
      if (std::isnan(model.score(std::span<const float>(features)))) __builtin_trap();
    }
  } catch (const std::runtime_error&) {
  }
  return 0;
}
