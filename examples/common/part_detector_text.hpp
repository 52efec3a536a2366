#pragma once
// Saving and loading learned part detectors (articulate/learn/part_detector.hpp) of the
// upper-body model as text, for the examples (the library never touches files).
//
// Format (whitespace-separated tokens; '#' starts a comment running to the end of a line):
//   articulate-part-detectors 1
//   head_width <W>        head width, pixels, of the images the detectors were trained on
//   detectors <N>
//   then N times:
//     detector <parent joint> <child joint>     model joint names: root, top_head, ...
//     features <K>
//     K lines: <kind> <u> <v> <u2> <v2> <angle> <threshold> <radius>
//              kind = edge_distance | steered_edge | foreground_dot | skin_dot |
//              foreground_pair; u, u2 in limb lengths, v, v2, threshold, radius in pixels,
//              angle in radians (pose_feature)
//     a boosted classifier as io::write_boost_model writes it (articulate-boost 1 ...),
//     its feature indices into this detector's K features
// Numbers use std::to_chars' shortest round-trip form, so load(save(d)) == d exactly.
// Malformed input raises std::runtime_error naming the file and what is wrong.

#include <articulate/core/joints.hpp>
#include <articulate/learn/part_detector.hpp>
#include <articulate/learn/pose_features.hpp>

#include "common/atomic_output.hpp"
#include "common/boost_model_text.hpp"
#include "common/input_file.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <istream>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace articulate::io {

/// Detectors and the head width they were trained at.
struct part_detector_file {
  double head_width = 16.0;
  std::vector<part_detector> detectors;
};

namespace detail {

inline constexpr std::array<std::string_view, 5> pose_feature_kind_names = {
    "edge_distance", "steered_edge", "foreground_dot", "skin_dot", "foreground_pair"};

// Model joint index <-> name: 0 = root, k = the joint with upper_body_index k.
inline std::string model_joint_name(index_t j) {
  if (j == 0) return "root";
  if (j < 1 || j > static_cast<index_t>(joint_count))
    throw std::runtime_error("part detectors: joint index out of range");
  return std::string(name_of(all_joints[static_cast<std::size_t>(j - 1)]));
}
inline index_t model_joint_index(const std::string& name) {
  if (name == "root") return 0;
  const auto j = joint_from_name(name);
  if (!j) throw std::runtime_error("part detectors: unknown joint '" + name + "'");
  return static_cast<index_t>(index_of(*j)) + 1;
}

// A stream with the comments of `in` removed.
inline std::istringstream strip_comments(std::istream& in) {
  std::string line, text;
  while (std::getline(in, line)) {
    const auto hash = line.find('#');
    text += line.substr(0, hash);
    text += '\n';
  }
  return std::istringstream(text);
}

}  // namespace detail

inline void write_part_detectors(std::ostream& out, const part_detector_file& f) {
  out << "articulate-part-detectors 1\nhead_width " << detail::shortest(f.head_width)
      << "\ndetectors " << f.detectors.size() << '\n';
  for (const auto& d : f.detectors) {
    out << "detector " << detail::model_joint_name(d.pair.parent) << ' '
        << detail::model_joint_name(d.pair.child) << "\nfeatures " << d.features.size() << '\n';
    for (const auto& p : d.features)
      out << detail::pose_feature_kind_names[static_cast<std::size_t>(p.kind)] << ' '
          << detail::shortest(p.point.x()) << ' ' << detail::shortest(p.point.y()) << ' '
          << detail::shortest(p.point2.x()) << ' ' << detail::shortest(p.point2.y()) << ' '
          << detail::shortest(p.angle) << ' ' << detail::shortest(p.threshold) << ' '
          << detail::shortest(p.radius) << '\n';
    write_boost_model(out, d.model);
  }
}

/// Parses the format above; throws std::runtime_error saying what is wrong.
inline part_detector_file read_part_detectors(std::istream& raw) {
  std::istringstream in = detail::strip_comments(raw);
  auto fail = [](const std::string& what) { throw std::runtime_error("part detectors: " + what); };
  auto word = [&](const char* what) {
    std::string t;
    if (!(in >> t)) fail(std::string("missing ") + what);
    return t;
  };
  if (word("header") != "articulate-part-detectors") fail("not a part-detector file (header)");
  if (detail::parse_number<int>(in, "version") != 1) fail("unsupported version");
  part_detector_file f;
  detail::expect(in, "head_width");
  f.head_width = detail::parse_number<double>(in, "head width");
  if (!(std::isfinite(f.head_width) && f.head_width > 0 && f.head_width <= 1000))
    fail("head_width not in (0, 1000]");
  detail::expect(in, "detectors");
  const auto n = detail::parse_number<std::size_t>(in, "detector count");
  if (n > 64) fail("detector count above 64");
  for (std::size_t k = 0; k < n; ++k) {
    detail::expect(in, "detector");
    part_detector d;
    d.pair.parent = detail::model_joint_index(word("parent joint"));
    d.pair.child = detail::model_joint_index(word("child joint"));
    detail::expect(in, "features");
    const auto count = detail::parse_number<std::size_t>(in, "feature count");
    if (count > 100000) fail("feature count above 100000");
    for (std::size_t i = 0; i < count; ++i) {
      const std::string kind = word("feature kind");
      pose_feature p;
      bool known = false;
      for (std::size_t c = 0; c < detail::pose_feature_kind_names.size(); ++c)
        if (kind == detail::pose_feature_kind_names[c]) {
          p.kind = static_cast<pose_feature_kind>(c);
          known = true;
        }
      if (!known) fail("unknown feature kind '" + kind + "'");
      const double u = detail::parse_number<double>(in, "feature u");
      const double v = detail::parse_number<double>(in, "feature v");
      const double u2 = detail::parse_number<double>(in, "feature u2");
      const double v2 = detail::parse_number<double>(in, "feature v2");
      p.point = point2d(u, v);
      p.point2 = point2d(u2, v2);
      p.angle = detail::parse_number<double>(in, "feature angle");
      p.threshold = detail::parse_number<double>(in, "feature threshold");
      p.radius = detail::parse_number<double>(in, "feature radius");
      if (!(std::isfinite(u) && std::isfinite(v) && std::isfinite(u2) && std::isfinite(v2) &&
            std::isfinite(p.angle) && std::isfinite(p.threshold) && p.threshold > 0 &&
            std::isfinite(p.radius) && p.radius >= 0))
        fail("feature " + std::to_string(i) +
             " has a non-finite number, threshold <= 0 or radius < 0");
      d.features.push_back(p);
    }
    d.model = read_boost_model(in);
    if (d.model.feature_count != d.features.size())
      fail("detector " + std::to_string(k) + ": boost model's feature count differs from its " +
           std::to_string(d.features.size()) + " features");
    f.detectors.push_back(std::move(d));
  }
  std::string extra;
  if (in >> extra) fail("unexpected '" + extra + "' after the last detector");
  return f;
}

inline void save_part_detectors(const std::string& path, const part_detector_file& f) {
  save_text_file(path, [&](std::ostream& out) { write_part_detectors(out, f); });
}

/// Reads a detector file of at most `max_bytes` bytes (default max_text_model_bytes, checked
/// before the file is read); every error names the file.
inline part_detector_file load_part_detectors(const std::string& path,
                                              std::uintmax_t max_bytes = max_text_model_bytes) {
  return load_text_file(
      path, [](std::istream& in) { return read_part_detectors(in); }, max_bytes);
}

}  // namespace articulate::io
