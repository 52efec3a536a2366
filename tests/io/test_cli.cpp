// The strict command line of examples/common/cli.hpp: one test per rule it enforces.
#include "common/cli.hpp"

#include "test_support.hpp"

#include <string>
#include <vector>

using articulate::io::command_line;
using articulate::io::flag;

namespace {

// argv from words (argv[0] is the program name).
struct args {
  std::vector<std::string> words;
  std::vector<char*> argv;
  explicit args(std::vector<std::string> w) : words(std::move(w)) {
    words.insert(words.begin(), "program");
    for (auto& s : words) argv.push_back(s.data());
  }
  [[nodiscard]] int argc() const { return static_cast<int>(argv.size()); }
};

command_line parse(std::vector<std::string> words) {
  args a(std::move(words));
  return command_line(a.argc(), a.argv.data(), {{"input"}, {"seed"}, {"scale"}, flag("quiet")});
}

// Checks that parsing `words` throws std::runtime_error whose message contains `text`.
void check_rejected(std::vector<std::string> words, const std::string& text) {
  bool threw = false;
  try {
    (void)parse(std::move(words));
  } catch (const std::runtime_error& e) {
    threw = true;
    INFO("message: ", e.what());
    CHECK(std::string(e.what()).find(text) != std::string::npos);
  }
  CHECK_MESSAGE(threw, "expected an error containing ", text);
}

// Checks that get_int / get_double on a parsed line throws naming the option.
template <class F>
void check_value_rejected(std::vector<std::string> words, const F& get, const std::string& text) {
  const command_line cli = parse(std::move(words));
  bool threw = false;
  try {
    (void)get(cli);
  } catch (const std::runtime_error& e) {
    threw = true;
    INFO("message: ", e.what());
    CHECK(std::string(e.what()).find(text) != std::string::npos);
  }
  CHECK_MESSAGE(threw, "expected an error containing ", text);
}

}  // namespace

TEST_CASE("command_line: declared options and flags are read back") {
  const command_line cli = parse({"--input", "seq", "--quiet", "--seed", "-3"});
  CHECK(cli.get("input") == "seq");
  CHECK(cli.has("quiet"));
  CHECK_FALSE(cli.has("scale"));
  CHECK(cli.get_int("seed", 0) == -3);  // a value may look like an option
  CHECK(cli.get_double("scale", 0.5) == 0.5);
  CHECK(cli.require("input") == "seq");
}

TEST_CASE("command_line: an unknown option is an error naming it") {
  check_rejected({"--bogus", "1"}, "unknown option --bogus");
  check_rejected({"--iteration-scale", "0.05"}, "unknown option --iteration-scale");
}

TEST_CASE("command_line: a stray word is an error naming it") {
  check_rejected({"extra"}, "unexpected argument 'extra'");
  check_rejected({"--quiet", "extra"}, "unexpected argument 'extra'");  // a flag takes none
  check_rejected({"--"}, "unexpected argument '--'");
}

TEST_CASE("command_line: a missing value is an error naming the option") {
  check_rejected({"--input"}, "option --input needs a value");
}

TEST_CASE("command_line: an option given twice is an error naming it") {
  check_rejected({"--seed", "1", "--seed", "2"}, "option --seed given twice");
  check_rejected({"--quiet", "--quiet"}, "option --quiet given twice");
}

TEST_CASE("command_line: a required option that is absent is an error naming it") {
  check_value_rejected(
      {}, [](const command_line& c) { return c.require("input"); },
      "missing required option --input");
}

TEST_CASE("command_line: whole numbers: not a number, overflow and out of range") {
  const auto seed = [](const command_line& c) { return c.get_int("seed", 0); };
  check_value_rejected({"--seed", "12x"}, seed, "option --seed needs a whole number");
  check_value_rejected({"--seed", ""}, seed, "option --seed needs a whole number");
  check_value_rejected({"--seed", "99999999999999999999999"}, seed,
                       "option --seed is out of range");
  check_value_rejected({"--seed", "-99999999999999999999999"}, seed,
                       "option --seed is out of range");
  const auto bounded = [](const command_line& c) { return c.get_int("seed", 0, 1, 16); };
  check_value_rejected({"--seed", "4294967298"}, bounded, "option --seed must be in [1, 16]");
  check_value_rejected({"--seed", "0"}, bounded, "option --seed must be in [1, 16]");
  CHECK(parse({"--seed", "16"}).get_int("seed", 0, 1, 16) == 16);
}

TEST_CASE("command_line: real numbers: not a number, non-finite and overflow") {
  const auto scale = [](const command_line& c) { return c.get_double("scale", 1.0); };
  check_value_rejected({"--scale", "fast"}, scale, "option --scale needs a number");
  check_value_rejected({"--scale", "nan"}, scale, "option --scale needs a finite number");
  check_value_rejected({"--scale", "inf"}, scale, "option --scale needs a finite number");
  check_value_rejected({"--scale", "1e999"}, scale, "option --scale needs a finite number");
  CHECK(parse({"--scale", "-2.5e-3"}).get_double("scale", 0.0) == -2.5e-3);
}

TEST_CASE("command_line: asking for an undeclared option is a program bug (logic_error)") {
  const command_line cli = parse({});
  CHECK_THROWS_AS((void)cli.get("output"), std::logic_error);
  CHECK_THROWS_AS((void)cli.has("output"), std::logic_error);
}

TEST_CASE("command_line: every error ends with the usage hint naming the program") {
  const std::string hint = " (see program --help)";
  const auto ends_with_hint = [&](const std::string& message) {
    INFO("message: ", message);
    CHECK(message.size() > hint.size());
    CHECK(message.compare(message.size() - hint.size(), hint.size(), hint) == 0);
  };
  const std::vector<std::vector<std::string>> bad = {
      {"--bogus"}, {"stray"}, {"--"}, {"--input"}, {"--quiet", "--quiet"}};
  for (const auto& words : bad) {
    bool threw = false;
    try {
      (void)parse(words);
    } catch (const std::runtime_error& e) {
      threw = true;
      ends_with_hint(e.what());
    }
    CHECK(threw);
  }
  const command_line cli = parse({"--seed", "x", "--scale", "nan"});
  const auto message_of = [](const auto& call) {
    try {
      call();
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  ends_with_hint(message_of([&] { (void)cli.get_int("seed", 0); }));
  ends_with_hint(message_of([&] { (void)cli.get_int("seed", 0, 1, 2); }));
  ends_with_hint(message_of([&] { (void)cli.get_double("scale", 0); }));
  ends_with_hint(message_of([&] { (void)cli.require("input"); }));
  ends_with_hint(message_of([&] { cli.fail("--input must name a folder"); }));
  CHECK(message_of([&] { cli.fail("x"); }) == "x" + hint);
}

TEST_CASE("command_line: the hint names argv[0]'s file name, or 'the program' without one") {
  std::string path = "/usr/local/bin/track_depth", bad = "--bogus";
  std::vector<char*> argv = {path.data(), bad.data()};
  try {
    (void)command_line(2, argv.data(), {{"input"}});
    FAIL("expected an error");
  } catch (const std::runtime_error& e) {
    CHECK(std::string(e.what()) == "unknown option --bogus (see track_depth --help)");
  }
  const command_line none(0, nullptr, {{"input"}});
  CHECK(none.program() == "the program");
  std::string empty;
  std::vector<char*> argv_empty = {empty.data()};
  CHECK(command_line(1, argv_empty.data(), {{"input"}}).program() == "the program");
}
