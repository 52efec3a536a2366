#pragma once
// A tiny "--flag value" command-line reader for the examples.

#include <cstdlib>
#include <map>
#include <stdexcept>
#include <string>

namespace articulate::io {

class command_line {
 public:
  command_line(int argc, char** argv) {
    for (int i = 1; i < argc; ++i) {
      std::string key = argv[i];
      if (key.rfind("--", 0) != 0) throw std::runtime_error("unexpected argument '" + key + "'");
      key = key.substr(2);
      if (i + 1 < argc && std::string(argv[i + 1]).rfind("--", 0) != 0)
        values_[key] = argv[++i];
      else
        values_[key] = "";
    }
  }
  [[nodiscard]] bool has(const std::string& key) const { return values_.count(key) != 0; }
  [[nodiscard]] std::string get(const std::string& key, const std::string& fallback = "") const {
    const auto it = values_.find(key);
    return it == values_.end() ? fallback : it->second;
  }
  [[nodiscard]] std::string require(const std::string& key) const {
    const auto it = values_.find(key);
    if (it == values_.end() || it->second.empty())
      throw std::runtime_error("missing required option --" + key);
    return it->second;
  }
  [[nodiscard]] long long get_int(const std::string& key, long long fallback) const {
    const auto it = values_.find(key);
    if (it == values_.end()) return fallback;
    char* end = nullptr;
    const long long v = std::strtoll(it->second.c_str(), &end, 10);
    if (it->second.empty() || *end != '\0')
      throw std::runtime_error("option --" + key + " needs a whole number, got '" + it->second +
                               "'");
    return v;
  }
  /// A real number (finite or not: the caller's options say which values are valid).
  [[nodiscard]] double get_double(const std::string& key, double fallback) const {
    const auto it = values_.find(key);
    if (it == values_.end()) return fallback;
    char* end = nullptr;
    const double v = std::strtod(it->second.c_str(), &end);
    if (it->second.empty() || *end != '\0')
      throw std::runtime_error("option --" + key + " needs a number, got '" + it->second + "'");
    return v;
  }

 private:
  std::map<std::string, std::string> values_;
};

}  // namespace articulate::io
