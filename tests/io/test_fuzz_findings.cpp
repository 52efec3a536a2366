// Inputs the fuzz harnesses (tests/fuzz/) found mishandled, one case each, checked through
// the readers' file interface as the programs use them. The same inputs are in the corpus
// (tests/fuzz/corpus/<harness>/), so the replay (ctest -L fuzz) repeats them.
#include "common/boost_model_text.hpp"

#include "test_support.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <span>
#include <sstream>
#include <string>
#include <vector>

namespace {

std::string write_file(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / "articulate_test_fuzz_findings";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string load_error(const std::string& path) {
  try {
    (void)articulate::io::load_boost_model(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return {};
}

}  // namespace

TEST_CASE("boost model reader: a NaN or infinite threshold is rejected naming the file") {
  // fuzz_boost_model: "nan" parsed as a threshold was accepted (one threshold, so no
  // ascending check), and the model did not read back equal to itself.
  for (const char* threshold : {"nan", "-nan", "inf", "-inf"}) {
    const std::string path =
        write_file("threshold.txt", std::string("articulate-boost 1\nfeatures 1\nweak 1\n0 2 ") +
                                        threshold + " 1 -1\n");
    const std::string message = load_error(path);
    INFO("threshold ", threshold, ": ", message);
    CHECK(message.find(path) != std::string::npos);
    CHECK(message.find("non-finite threshold") != std::string::npos);
  }
  // The same model with a finite threshold loads and reads back exactly.
  const std::string path =
      write_file("finite.txt", "articulate-boost 1\nfeatures 1\nweak 1\n0 2 0.25 1 -1\n");
  const articulate::boosted_classifier model = articulate::io::load_boost_model(path);
  REQUIRE(model.weak.size() == 1);
  CHECK(model.weak[0].thresholds == std::vector<float>{0.25f});
  std::stringstream text;
  articulate::io::write_boost_model(text, model);
  CHECK(articulate::io::read_boost_model(text).weak[0].thresholds == model.weak[0].thresholds);
}

TEST_CASE("boost model reader: finite outputs whose sum overflows score to infinity, not NaN") {
  // fuzz_boost_model: two outputs of 1e308 are each valid; their sum is +infinity, which
  // boost_probability maps to 1 (the harness now checks for NaN only).
  const std::string path =
      write_file("overflow.txt", "articulate-boost 1\nfeatures 1\nweak 2\n0 1 1e308\n0 1 1e308\n");
  const articulate::boosted_classifier model = articulate::io::load_boost_model(path);
  const std::vector<float> features{0.5f};
  const double score = model.score(std::span<const float>(features));
  CHECK(std::isinf(score));
  CHECK(score > 0);
  CHECK(articulate::boost_probability(score) == 1.0);
}
