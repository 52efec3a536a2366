// model.txt (examples/common/model_txt.hpp): round trip and rejected files.
#include "test_support.hpp"

#include "common/model_txt.hpp"

#include <articulate/sim/body.hpp>

#include <filesystem>
#include <fstream>
#include <string>

using namespace articulate;

namespace {
std::string scratch(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("articulate_sim_" + name)).string();
}
void write_text(const std::string& path, const std::string& text) { std::ofstream(path) << text; }
}  // namespace

TEST_CASE("model.txt: every subject survives a write/read round trip") {
  for (const char c : {'A', 'B', 'C', 'D', 'E'}) {
    const std::string path = scratch(std::string("model_") + c + ".txt");
    io::write_model_txt(path, io::subject_model{std::string(1, c), sim::subject(c)});
    const io::subject_model m = io::read_model_txt(path);
    CHECK(m.subject == std::string(1, c));
    for (const auto& [key, field] : io::detail::model_fields())
      CHECK(m.shape.*field == doctest::Approx(sim::subject(c).*field).epsilon(1e-6));
    std::filesystem::remove(path);
  }
}

TEST_CASE("model.txt: bad files are rejected naming the problem") {
  const std::string good = scratch("model_good.txt");
  io::write_model_txt(good, io::subject_model{"A", sim::subject('A')});
  std::ifstream in(good);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto rejects = [&](const std::string& content, const std::string& fragment) {
    const std::string path = scratch("model_bad.txt");
    write_text(path, content);
    bool threw = false;
    try {
      (void)io::read_model_txt(path);
    } catch (const std::runtime_error& e) {
      threw = true;
      INFO(e.what());
      CHECK(std::string(e.what()).find(fragment) != std::string::npos);
    }
    CHECK(threw);
  };
  rejects(text + "wingspan 2\n", "unknown key 'wingspan'");
  rejects(text + "torso_length 0.4\n", "repeated");
  rejects("subject A\ntorso_length 0.5\n", "missing key");
  const std::string nan_text =
      std::string(text).replace(text.find("torso_length 0.5"), 16, "torso_length abc");
  rejects(nan_text, "not a number");
  const std::string negative =
      std::string(text).replace(text.find("torso_length 0.5"), 16, "torso_length -1");
  rejects(negative, "torso_length");
  std::filesystem::remove(good);
  CHECK_THROWS_AS((void)io::read_model_txt(scratch("does_not_exist.txt")), std::runtime_error);
}
