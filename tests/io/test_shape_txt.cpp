// shape.txt (examples/common/shape_txt.hpp): round trip, rejected files, and telling a
// shape file from a generator model.txt.
#include "common/shape_txt.hpp"

#include "test_support.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

using namespace articulate;
namespace fs = std::filesystem;

namespace {
std::string write_text(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / "articulate_test_shape";
  fs::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

/// The default adult as a shape file, with `replace` put in place of the line starting
/// with its first word (or appended when no line does).
std::string adult_text(const std::string& replace = "") {
  std::ostringstream out;
  io::write_shape_txt(out, body_shape{});
  std::istringstream in(out.str());
  std::string text, line;
  const std::string key = replace.substr(0, replace.find(' '));
  bool replaced = false;
  while (std::getline(in, line)) {
    if (!replace.empty() && line.rfind(key + ' ', 0) == 0) {
      text += replace + '\n';
      replaced = true;
    } else {
      text += line + '\n';
    }
  }
  if (!replace.empty() && !replaced) text += replace + '\n';
  return text;
}

void check_error(const std::string& path, const std::string& why) {
  bool threw = false;
  try {
    (void)io::read_shape_or_model(path);
  } catch (const std::runtime_error& e) {
    threw = true;
    INFO("message: ", e.what());
    CHECK(std::string(e.what()).find(why) != std::string::npos);
    CHECK(std::string(e.what()).find(path) != std::string::npos);
  }
  CHECK_MESSAGE(threw, path);
}
}  // namespace

TEST_CASE("shape.txt round trip is exact") {
  body_shape s;
  s.head_width = 0.1 / 3;
  s.torso_width = 0.31234567890123456;
  s.torso_depth = 1.0 / 7;
  s.upper_arm_width = 0.0987654321;
  s.forearm_width = 2.0 / 30;
  s.head_length = 0.27;
  s.torso_length = 0.5 + 1e-15;
  s.shoulder_width = 0.35;
  s.upper_arm_length = 0.3;
  s.forearm_length = 0.29;
  s.shoulder_drop = 0;  // allowed: body_shape::validate takes [0, torso_length)
  const std::string path = write_text("shape.txt", "");
  io::write_shape_txt(path, s, "a comment");
  CHECK(io::read_shape_txt(path) == s);
  const io::shape_source back = io::read_shape_or_model(path);
  CHECK(back.shape == s);
  CHECK_FALSE(back.model_txt);
  // Written again, the file is the same text.
  const std::string again = write_text("shape2.txt", "");
  io::write_shape_txt(again, back.shape, "a comment");
  std::ifstream a(path), b(again);
  std::stringstream ta, tb;
  ta << a.rdbuf();
  tb << b.rdbuf();
  CHECK(ta.str() == tb.str());
}

TEST_CASE("shape.txt: comments, blank lines and any key order") {
  const std::string path =
      write_text("ordered.txt",
                 "# a comment\n\nshoulder_drop 0.04  # trailing comment\nforearm_length 0.27\n"
                 "upper_arm_length 0.28\nshoulder_width 0.34\ntorso_length 0.5\n"
                 "head_length 0.25\nforearm_width 0.07\nupper_arm_width 0.09\n"
                 "torso_depth 0.19\ntorso_width 0.3\n   head_width 0.17\n");
  const body_shape s = io::read_shape_txt(path);
  CHECK(s.shoulder_drop == 0.04);
  CHECK(s.head_width == 0.17);
  CHECK(s.torso_length == 0.5);
}

TEST_CASE("shape.txt errors name the file, the line and the key") {
  check_error(write_text("none.txt", ""), "missing key 'head_width'");
  check_error(write_text("unknown.txt", adult_text("neck_width 0.1")), "unknown key 'neck_width'");
  check_error(write_text("negative.txt", adult_text("torso_width -0.3")),
              "line 3: value of 'torso_width' must be > 0");
  check_error(write_text("zero.txt", adult_text("head_length 0")), "'head_length' must be > 0");
  check_error(write_text("drop.txt", adult_text("shoulder_drop -0.01")),
              "'shoulder_drop' must be >= 0");
  check_error(write_text("drop2.txt", adult_text("shoulder_drop 0.9")),
              "shoulder_drop must be below torso_length");
  check_error(write_text("nan.txt", adult_text("forearm_width nan")), "not finite");
  check_error(write_text("inf.txt", adult_text("forearm_width inf")), "not finite");
  check_error(write_text("word.txt", adult_text("forearm_width wide")), "not a number: 'wide'");
  check_error(write_text("unit.txt", adult_text("forearm_width 0.08m")), "not a number");
  check_error(write_text("empty_value.txt", adult_text("forearm_width")), "has no value");
  check_error(write_text("trailing.txt", adult_text("forearm_width 0.08 0.09")), "trailing");
  check_error(write_text("repeat.txt", adult_text() + "head_width 0.2\n"),
              "line 13: key 'head_width' repeated (first on line 2)");
  std::string missing = adult_text();
  missing.erase(missing.find("torso_depth"),
                missing.find('\n', missing.find("torso_depth")) - missing.find("torso_depth") + 1);
  check_error(write_text("missing.txt", missing), "missing key 'torso_depth'");
  const std::string gone = (fs::temp_directory_path() / "articulate_no_such_shape.txt").string();
  check_error(gone, "cannot be opened");
}

TEST_CASE("read_shape_or_model reads a generator model.txt through cylinder_shape") {
  const std::string path =
      std::string(ARTICULATE_SOURCE_DIR) + "/examples/data/depth/SAPr_slow_D/model.txt";
  const io::shape_source s = io::read_shape_or_model(path);
  CHECK(s.model_txt);
  CHECK(s.subject == "D");
  CHECK(s.shape == io::cylinder_shape(io::read_model_txt(path).shape));
  // A model.txt with a shape key mixed in is a bad model.txt, not a shape file.
  check_error(write_text("mixed.txt", "subject X\nhead_width 0.2\n"), "unknown key 'head_width'");
  // A model.txt key in a shape file makes it a model.txt: its own keys are then missing.
  check_error(write_text("half.txt", adult_text("torso_half_width 0.15")),
              "unknown key 'head_width'");
}
