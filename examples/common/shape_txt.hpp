#pragma once
// shape.txt: the trackers' own body shape (articulate::body_shape), as track_depth
// --write-shape writes it and --model reads it. One "key value" pair a line, lengths in
// metres; '#' starts a comment, blank lines are ignored. The keys are the eleven fields
// of body_shape, each exactly once, in any order:
//   # articulate body shape (body_shape, metres)
//   head_width 0.18
//   torso_width 0.32
//   torso_depth 0.2
//   upper_arm_width 0.1
//   forearm_width 0.08
//   head_length 0.26
//   torso_length 0.55
//   shoulder_width 0.36
//   upper_arm_length 0.29
//   forearm_length 0.28
//   shoulder_drop 0.05
// Every value is a finite number > 0, except shoulder_drop, which may be 0 and must be
// below torso_length (body_shape::validate). The writer prints each value in the shortest
// form that reads back as the same double (std::to_chars), so reading a written file gives
// back the same shape, bit for bit. Readers reject unknown,
// repeated and missing keys, values that are not numbers and values out of range, naming
// the file, the line and the key.
//
// read_shape_or_model() reads either this format or a generator model.txt (model_txt.hpp,
// mapped through sim::cylinder_shape()): a file with a key only model.txt has ("subject",
// "torso_half_width", ...) is a model.txt, any other a shape file.

#include "common/atomic_output.hpp"
#include "common/key_value_txt.hpp"
#include "common/model_txt.hpp"

#include <articulate/body/upper_body.hpp>

#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

namespace articulate::io {

namespace detail {
/// The body_shape fields by key, in file order (widths, then lengths).
inline std::vector<std::pair<std::string, double body_shape::*>> shape_fields() {
  using b = body_shape;
  return {{"head_width", &b::head_width},
          {"torso_width", &b::torso_width},
          {"torso_depth", &b::torso_depth},
          {"upper_arm_width", &b::upper_arm_width},
          {"forearm_width", &b::forearm_width},
          {"head_length", &b::head_length},
          {"torso_length", &b::torso_length},
          {"shoulder_width", &b::shoulder_width},
          {"upper_arm_length", &b::upper_arm_length},
          {"forearm_length", &b::forearm_length},
          {"shoulder_drop", &b::shoulder_drop}};
}

/// The keys of a file, with '#' comments and blank lines dropped ("" when unreadable).
inline std::vector<std::string> file_keys(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> keys;
  for (std::string line; std::getline(in, line);) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream words(line);
    if (std::string key; words >> key) keys.push_back(key);
  }
  return keys;
}
}  // namespace detail

/// Writes the shape file text (a '#' comment line first when comment is not empty).
inline void write_shape_txt(std::ostream& out, const body_shape& shape,
                            const std::string& comment = "") {
  out << "# articulate body shape (body_shape, metres): key value\n";
  if (!comment.empty()) out << "# " << comment << '\n';
  for (const auto& [key, field] : detail::shape_fields()) {
    // The shortest text that reads back as the same double.
    std::array<char, 64> text{};
    const auto [end, error] = std::to_chars(text.data(), text.data() + text.size(), shape.*field);
    if (error != std::errc()) throw std::runtime_error("shape field '" + key + "' not printable");
    out << key << ' ' << std::string_view(text.data(), static_cast<std::size_t>(end - text.data()))
        << '\n';
  }
}

inline void write_shape_txt(const std::string& path, const body_shape& shape,
                            const std::string& comment = "") {
  atomic_output file(path);  // whole or not at all
  write_shape_txt(file.stream(), shape, comment);
  file.commit();
}

inline body_shape read_shape_txt(const std::string& path) {
  const auto fields = detail::shape_fields();
  const std::map<std::string, double body_shape::*> by_key(fields.begin(), fields.end());
  body_shape shape;
  const auto seen = read_key_values(
      path, [&](const std::string& key, const std::string& value, const key_value_failure& fail) {
        const auto it = by_key.find(key);
        if (it == by_key.end()) {
          std::string known;
          for (const auto& f : fields) known += (known.empty() ? "" : ", ") + f.first;
          fail("unknown key '" + key + "' (a shape file has " + known + ")");
        }
        const double v = parse_key_number(key, value, fail);
        if (!std::isfinite(v)) fail("value of '" + key + "' is not finite: '" + value + "'");
        if (key == "shoulder_drop" ? v < 0 : v <= 0)
          fail("value of '" + key + "' must be " + (key == "shoulder_drop" ? ">= 0" : "> 0") +
               ", got " + value);
        shape.*(it->second) = v;
      });
  for (const auto& [key, field] : fields)
    if (!seen.count(key)) throw std::runtime_error("'" + path + "': missing key '" + key + "'");
  if (shape.shoulder_drop >= shape.torso_length)
    throw std::runtime_error("'" + path + "' line " + std::to_string(seen.at("shoulder_drop")) +
                             ": shoulder_drop must be below torso_length");
  try {
    shape.validate(path);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error("'" + path + "': " + e.what());
  }
  return shape;
}

/// A starting shape read by read_shape_or_model().
struct shape_source {
  body_shape shape;
  bool model_txt = false;  ///< read from a generator model.txt (else a shape file)
  std::string subject;     ///< model.txt's subject name
};

/// Reads a shape file or a generator model.txt, telling them apart by their keys.
inline shape_source read_shape_or_model(const std::string& path) {
  (void)regular_file_size(path);  // a directory, FIFO or device is named and rejected
  if (!std::ifstream(path))
    throw std::runtime_error("'" + path + "': cannot be opened for reading");
  const auto shape_keys = detail::shape_fields();
  const auto model_keys = detail::model_fields();
  bool model = false;
  for (const std::string& key : detail::file_keys(path)) {
    bool in_model = key == "subject", in_shape = false;
    for (const auto& f : model_keys) in_model = in_model || f.first == key;
    for (const auto& f : shape_keys) in_shape = in_shape || f.first == key;
    model = model || (in_model && !in_shape);
  }
  shape_source s;
  if (model) {
    const subject_model m = read_model_txt(path);
    s.shape = sim::cylinder_shape(m.shape);
    s.model_txt = true;
    s.subject = m.subject;
    try {
      s.shape.validate(path);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error("'" + path + "': " + e.what());
    }
  } else {
    s.shape = read_shape_txt(path);
  }
  return s;
}

}  // namespace articulate::io
