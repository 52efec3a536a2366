#pragma once
// Saving and loading a trained boosted classifier (articulate/learn/boosted_classifier.hpp)
// as text, for the examples. The library itself never touches files.
//
// Format (whitespace-separated, one weak hypothesis per line):
//   articulate-boost 1
//   features <pool size>
//   weak <count>
//   <feature> <bins> <bins-1 thresholds> <bins outputs>
// Numbers are written with std::to_chars' shortest round-trip form, so load(save(m)) == m
// exactly. Malformed input raises std::runtime_error saying what is wrong.

#include <articulate/learn/boosted_classifier.hpp>

#include "common/atomic_output.hpp"
#include "common/input_file.hpp"

#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <istream>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>

namespace articulate::io {

namespace detail {

template <class T>
std::string shortest(T value) {
  char buffer[64];
  const auto r = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, r.ptr);
}

template <class T>
T parse_number(std::istream& in, const char* what) {
  std::string token;
  if (!(in >> token)) throw std::runtime_error(std::string("boost model: missing ") + what);
  T value{};
  const auto r = std::from_chars(token.data(), token.data() + token.size(), value);
  if (r.ec != std::errc{} || r.ptr != token.data() + token.size())
    throw std::runtime_error(std::string("boost model: bad ") + what + " '" + token + "'");
  return value;
}

inline void expect(std::istream& in, const std::string& word) {
  std::string token;
  if (!(in >> token) || token != word)
    throw std::runtime_error("boost model: expected '" + word + "', got '" + token + "'");
}

}  // namespace detail

inline void write_boost_model(std::ostream& out, const boosted_classifier& model) {
  out << "articulate-boost 1\nfeatures " << model.feature_count << "\nweak " << model.weak.size()
      << '\n';
  for (const auto& w : model.weak) {
    out << w.feature << ' ' << w.outputs.size();
    for (float t : w.thresholds) out << ' ' << detail::shortest(t);
    for (double h : w.outputs) out << ' ' << detail::shortest(h);
    out << '\n';
  }
}

inline boosted_classifier read_boost_model(std::istream& in) {
  detail::expect(in, "articulate-boost");
  if (detail::parse_number<int>(in, "version") != 1)
    throw std::runtime_error("boost model: unsupported version");
  boosted_classifier model;
  detail::expect(in, "features");
  model.feature_count = detail::parse_number<std::size_t>(in, "feature count");
  detail::expect(in, "weak");
  const auto count = detail::parse_number<std::size_t>(in, "weak count");
  if (count > (std::size_t{1} << 24)) throw std::runtime_error("boost model: absurd weak count");
  // Grown as the hypotheses are read, so a claimed count the stream does not hold
  // allocates nothing beyond what was read.
  for (std::size_t k = 0; k < count; ++k) {
    weak_hypothesis& w = model.weak.emplace_back();
    w.feature = detail::parse_number<std::size_t>(in, "feature index");
    if (w.feature >= model.feature_count)
      throw std::runtime_error("boost model: feature index out of range");
    const auto bins = detail::parse_number<std::size_t>(in, "bin count");
    if (bins < 1 || bins > 256) throw std::runtime_error("boost model: bin count not in [1, 256]");
    w.thresholds.resize(bins - 1);
    w.outputs.resize(bins);
    for (float& t : w.thresholds)
      if (!std::isfinite(t = detail::parse_number<float>(in, "threshold")))
        throw std::runtime_error("boost model: non-finite threshold");
    for (double& h : w.outputs) {
      h = detail::parse_number<double>(in, "output");
      if (!std::isfinite(h)) throw std::runtime_error("boost model: non-finite output");
    }
    for (std::size_t b = 1; b < w.thresholds.size(); ++b)
      if (!(w.thresholds[b - 1] < w.thresholds[b]))
        throw std::runtime_error("boost model: thresholds not ascending");
  }
  return model;
}

/// The largest model or detector file the text readers accept: 64 MiB (the bundled
/// detector model is well under 1 MiB), so a wrong path cannot make a reader hold gigabytes.
inline constexpr std::uintmax_t max_text_model_bytes = std::uintmax_t{64} << 20;

/// Writes `path` whole or not at all with `write(stream)`.
template <class Writer>
void save_text_file(const std::string& path, Writer&& write) {
  atomic_output file(path);
  write(file.stream());
  file.commit();
}

/// `read(stream)` on the regular file `path` of at most `max_bytes` bytes; every error names
/// the file (a directory, FIFO or device is rejected, a larger file refused unread).
template <class Reader>
auto load_text_file(const std::string& path, Reader&& read,
                    std::uintmax_t max_bytes = max_text_model_bytes) {
  const std::uintmax_t size = regular_file_size(path);
  if (size > max_bytes)
    throw std::runtime_error("'" + path + "': " + std::to_string(size) +
                             " bytes, more than the limit of " + std::to_string(max_bytes));
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  try {
    return read(in);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("'" + path + "': " + e.what());
  }
}

inline void save_boost_model(const std::string& path, const boosted_classifier& model) {
  save_text_file(path, [&](std::ostream& out) { write_boost_model(out, model); });
}

/// Reads a model file of at most `max_bytes` bytes; every error names the file.
inline boosted_classifier load_boost_model(const std::string& path,
                                           std::uintmax_t max_bytes = max_text_model_bytes) {
  return load_text_file(
      path, [](std::istream& in) { return read_boost_model(in); }, max_bytes);
}

}  // namespace articulate::io
