#pragma once
// A strict "--flag value" command-line reader for the examples.
//
// Every program declares its options: each is either a flag (no value) or takes exactly one
// value (the next word, whatever it looks like, so `--offset -3` works). An option not
// declared, a value missing, a word that belongs to no option, an option given twice or a
// number that does not fit its type is an error (std::runtime_error) whose message names the
// option and ends with a usage hint, "(see PROGRAM --help)", PROGRAM being argv[0]'s file
// name; the program prints it and exits non-zero.

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <initializer_list>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace articulate::io {

/// One declared option: its name without the leading "--", and whether a value follows it.
struct option_spec {
  std::string name;
  bool takes_value = true;
};

/// Shorthand for a flag (an option without a value) in an option list.
inline option_spec flag(std::string name) { return {std::move(name), false}; }

class command_line {
 public:
  /// Parses argv against the declared options (see the file comment for what is rejected).
  command_line(int argc, char** argv, std::initializer_list<option_spec> options)
      : options_(options), program_(program_name(argc, argv)) {
    for (int i = 1; i < argc; ++i) {
      const std::string word = argv[i];
      if (word.rfind("--", 0) != 0 || word.size() == 2) fail("unexpected argument '" + word + "'");
      const std::string key = word.substr(2);
      const option_spec* spec = find(key);
      if (spec == nullptr) fail("unknown option --" + key);
      if (values_.count(key) != 0) fail("option --" + key + " given twice");
      if (!spec->takes_value) {
        values_[key] = "";
        continue;
      }
      if (i + 1 >= argc) fail("option --" + key + " needs a value");
      values_[key] = argv[++i];
    }
  }

  /// The program's name as the usage hint gives it: argv[0]'s file name.
  [[nodiscard]] const std::string& program() const noexcept { return program_; }

  /// Throws std::runtime_error(what + " (see PROGRAM --help)"): for a program's own checks
  /// of its options, so they end with the same hint.
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(what + " (see " + program_ + " --help)");
  }

  [[nodiscard]] bool has(const std::string& key) const {
    declared(key);
    return values_.count(key) != 0;
  }
  [[nodiscard]] std::string get(const std::string& key, const std::string& fallback = "") const {
    declared(key);
    const auto it = values_.find(key);
    return it == values_.end() ? fallback : it->second;
  }
  [[nodiscard]] std::string require(const std::string& key) const {
    declared(key);
    const auto it = values_.find(key);
    if (it == values_.end() || it->second.empty()) fail("missing required option --" + key);
    return it->second;
  }
  /// A whole number; out of the range of long long is an error, never a clamped value.
  [[nodiscard]] long long get_int(const std::string& key, long long fallback) const {
    declared(key);
    const auto it = values_.find(key);
    if (it == values_.end()) return fallback;
    char* end = nullptr;
    errno = 0;
    const long long v = std::strtoll(it->second.c_str(), &end, 10);
    if (it->second.empty() || *end != '\0')
      fail("option --" + key + " needs a whole number, got '" + it->second + "'");
    if (errno == ERANGE) fail("option --" + key + " is out of range: '" + it->second + "'");
    return v;
  }
  /// A whole number in [lo, hi], else an error naming the option and the range.
  [[nodiscard]] long long get_int(const std::string& key, long long fallback, long long lo,
                                  long long hi) const {
    const long long v = get_int(key, fallback);
    if (v < lo || v > hi)
      fail("option --" + key + " must be in [" + std::to_string(lo) + ", " + std::to_string(hi) +
           "], got " + std::to_string(v));
    return v;
  }
  /// A finite real number; "nan", "inf" and overflow are errors.
  [[nodiscard]] double get_double(const std::string& key, double fallback) const {
    declared(key);
    const auto it = values_.find(key);
    if (it == values_.end()) return fallback;
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(it->second.c_str(), &end);
    if (it->second.empty() || *end != '\0')
      fail("option --" + key + " needs a number, got '" + it->second + "'");
    if (errno == ERANGE || !std::isfinite(v))
      fail("option --" + key + " needs a finite number, got '" + it->second + "'");
    return v;
  }

 private:
  static std::string program_name(int argc, char** argv) {
    if (argc < 1 || argv == nullptr || argv[0] == nullptr || argv[0][0] == '\0')
      return "the program";
    std::string name = argv[0];
    if (const auto slash = name.find_last_of('/'); slash != std::string::npos)
      name.erase(0, slash + 1);
    return name.empty() ? "the program" : name;
  }
  [[nodiscard]] const option_spec* find(const std::string& key) const {
    for (const auto& o : options_)
      if (o.name == key) return &o;
    return nullptr;
  }
  // A program asking for an option it never declared is a bug in the program.
  void declared(const std::string& key) const {
    if (find(key) == nullptr)
      throw std::logic_error("command_line: option --" + key + " was not declared");
  }

  std::vector<option_spec> options_;
  std::string program_;
  std::map<std::string, std::string> values_;
};

}  // namespace articulate::io
