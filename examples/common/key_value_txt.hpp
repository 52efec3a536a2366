#pragma once
// The "key value" text files of the examples (model.txt, shape files): one pair a line,
// '#' starting a comment, blank lines ignored, each key at most once. Errors are
// std::runtime_error naming the file and the line.

#include "common/input_file.hpp"

#include <cstddef>
#include <exception>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>

namespace articulate::io {

/// Throws std::runtime_error "'<path>' line <line>: <what>".
using key_value_failure = std::function<void(const std::string& what)>;

/// Calls visit(key, value, line, fail) for every pair of `path`, in file order; `fail`
/// throws for that line. A missing value, a third field or a repeated key fails here.
/// Returns each key's line.
template <class Visit>
std::map<std::string, std::size_t> read_key_values(const std::string& path, Visit&& visit) {
  (void)regular_file_size(path);  // a directory, FIFO or device is named and rejected
  std::ifstream in(path);
  if (!in) throw std::runtime_error("'" + path + "': cannot be opened for reading");
  std::map<std::string, std::size_t> seen;
  std::string line;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    const key_value_failure fail = [&](const std::string& what) {
      throw std::runtime_error("'" + path + "' line " + std::to_string(number) + ": " + what);
    };
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream words(line);
    std::string key, value, extra;
    if (!(words >> key)) continue;
    if (!(words >> value)) fail("key '" + key + "' has no value");
    if (words >> extra) fail("unexpected trailing field '" + extra + "'");
    if (seen.count(key))
      fail("key '" + key + "' repeated (first on line " + std::to_string(seen.at(key)) + ")");
    seen[key] = number;
    visit(key, value, fail);
  }
  return seen;
}

/// `value` as a whole-string number; fails naming `key` otherwise.
inline double parse_key_number(const std::string& key, const std::string& value,
                               const key_value_failure& fail) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != value.size())
    fail("value of '" + key + "' is not a number: '" + value + "'");
  return v;
}

}  // namespace articulate::io
