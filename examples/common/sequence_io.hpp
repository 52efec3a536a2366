#pragma once
// The sequence folder format of docs/design.md ("File formats"), for the examples:
//   camera.txt   one line "width height fx fy cx cy"
//   depth/NNNNNN.pgm, rgb/NNNNNN.ppm, disparity/NNNNNN.pgm
//   joints.csv   "frame,joint,u,v,z", one row per joint per frame
// Malformed files raise std::runtime_error with the file, line and problem.

#include <articulate/core/camera.hpp>
#include <articulate/core/joints.hpp>

#include "common/atomic_output.hpp"
#include "common/input_file.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace articulate::io {

[[noreturn]] inline void format_fail(const std::string& path, std::size_t line,
                                     const std::string& what) {
  throw std::runtime_error("'" + path + "'" + (line ? " line " + std::to_string(line) : "") + ": " +
                           what);
}

/// Reads camera.txt. The camera is validated (positive focal lengths and sizes).
inline pinhole_camera read_camera(const std::string& path) {
  (void)regular_file_size(path);  // a directory, FIFO or device is named and rejected
  std::ifstream in(path);
  if (!in) format_fail(path, 0, "cannot be opened for reading");
  std::string line;
  std::getline(in, line);
  std::istringstream fields(line);
  double w = 0, h = 0;
  pinhole_camera c;
  if (!(fields >> w >> h >> c.fx >> c.fy >> c.cx >> c.cy))
    format_fail(path, 1, "expected 'width height fx fy cx cy'");
  std::string extra;
  if (fields >> extra) format_fail(path, 1, "unexpected trailing field '" + extra + "'");
  if (w != std::floor(w) || h != std::floor(h) || w < 1 || h < 1 || w > 32768 || h > 32768)
    format_fail(path, 1, "width and height must be whole numbers between 1 and 32768");
  c.width = static_cast<index_t>(w);
  c.height = static_cast<index_t>(h);
  try {
    c.validate("camera.txt");
  } catch (const std::invalid_argument& e) {
    format_fail(path, 1, e.what());
  }
  return c;
}

inline void write_camera(const std::string& path, const pinhole_camera& c) {
  atomic_output file(path);  // whole or not at all
  std::ostream& out = file.stream();
  out << std::setprecision(10) << c.width << ' ' << c.height << ' ' << c.fx << ' ' << c.fy << ' '
      << c.cx << ' ' << c.cy << '\n';
  file.commit();
}

/// One row of joints.csv. u, v in pixels, z in metres; NaN marks "no pose".
struct joint_row {
  int frame = 0;
  joint which = joint::top_head;
  double u = 0, v = 0, z = 0;
};

inline constexpr std::string_view joints_csv_header = "frame,joint,u,v,z";

namespace detail {
inline double parse_number(const std::string& text, const std::string& path, std::size_t line,
                           const char* field) {
  if (text == "nan" || text == "NaN" || text == "NAN")
    return std::numeric_limits<double>::quiet_NaN();
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size())
    format_fail(path, line, std::string("field '") + field + "' is not a number: '" + text + "'");
  return value;
}
}  // namespace detail

/// Reads joints.csv: checks the header, the field count, the joint names and the numbers.
inline std::vector<joint_row> read_joints_csv(const std::string& path) {
  (void)regular_file_size(path);  // a directory, FIFO or device is named and rejected
  std::ifstream in(path);
  if (!in) format_fail(path, 0, "cannot be opened for reading");
  std::string line;
  if (!std::getline(in, line)) format_fail(path, 1, "empty file, expected the header");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line != joints_csv_header)
    format_fail(path, 1, "header must be '" + std::string(joints_csv_header) + "'");
  std::vector<joint_row> rows;
  for (std::size_t number = 2; std::getline(in, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    std::vector<std::string> fields;
    std::stringstream split(line);
    for (std::string f; std::getline(split, f, ',');) fields.push_back(f);
    if (fields.size() != 5)
      format_fail(path, number, "expected 5 fields, found " + std::to_string(fields.size()));
    joint_row row;
    const double frame = detail::parse_number(fields[0], path, number, "frame");
    if (!(frame >= 0 && frame <= 1e9 && frame == std::floor(frame)))
      format_fail(path, number, "frame must be a whole number >= 0");
    row.frame = static_cast<int>(frame);
    const auto j = joint_from_name(fields[1]);
    if (!j) format_fail(path, number, "unknown joint name '" + fields[1] + "'");
    row.which = *j;
    row.u = detail::parse_number(fields[2], path, number, "u");
    row.v = detail::parse_number(fields[3], path, number, "v");
    row.z = detail::parse_number(fields[4], path, number, "z");
    rows.push_back(row);
  }
  return rows;
}

/// Appends one frame's rows (every joint, in `all_joints` order) to `rows`: each joint projected
/// through `camera` with its depth, or `nan` for a missing pose (`joints == nullptr`) and for a
/// joint that is not finite or not in front of the camera.
inline void append_pose_rows(std::vector<joint_row>& rows, int frame, const pinhole_camera& camera,
                             const joint_positions* joints) {
  for (const joint j : all_joints) {
    joint_row row{frame, j, std::nan(""), std::nan(""), std::nan("")};
    if (joints) {
      const point3d& p = (*joints)[index_of(j)];
      if (p.z() > 0 && p.allFinite()) {
        const point2d uv = camera.project(p);
        row.u = uv.x();
        row.v = uv.y();
        row.z = p.z();
      }
    }
    rows.push_back(row);
  }
}

/// Writes rows of joints.csv (no header) to a stream.
inline void write_joint_rows(std::ostream& out, const std::vector<joint_row>& rows,
                             std::size_t first = 0) {
  out << std::setprecision(7);
  for (std::size_t i = first; i < rows.size(); ++i) {
    const joint_row& r = rows[i];
    out << r.frame << ',' << name_of(r.which) << ',';
    const double values[3] = {r.u, r.v, r.z};
    for (int k = 0; k < 3; ++k) {
      if (std::isnan(values[k]))
        out << "nan";
      else
        out << values[k];
      out << (k < 2 ? ',' : '\n');
    }
  }
}

/// Writes joints.csv whole or not at all (atomic_output.hpp).
inline void write_joints_csv(const std::string& path, const std::vector<joint_row>& rows) {
  atomic_output file(path);
  file.stream() << joints_csv_header << '\n';
  write_joint_rows(file.stream(), rows);
  file.commit();
}

/// The path of frame `index` in a sequence sub-directory, e.g. SEQ/depth/000012.pgm.
inline std::string frame_path(const std::string& sequence, const std::string& kind, int index,
                              const std::string& extension) {
  char name[32];
  std::snprintf(name, sizeof name, "%06d", index);
  return (std::filesystem::path(sequence) / kind / (std::string(name) + extension)).string();
}

/// Number of consecutive frames 000000, 000001, ... present in SEQ/kind. A frame file
/// after a gap (000000, then 000005) is an error naming the folder and the missing frame,
/// not a silently shorter sequence.
inline int count_frames(const std::string& sequence, const std::string& kind,
                        const std::string& extension) {
  namespace fs = std::filesystem;
  int n = 0;
  while (fs::exists(frame_path(sequence, kind, n, extension))) ++n;
  const fs::path folder = fs::path(sequence) / kind;
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) return n;
  long long first_after_gap = -1;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.size() != 6 + extension.size() || name.compare(6, extension.size(), extension) != 0)
      continue;
    if (name.find_first_not_of("0123456789") < 6) continue;
    const long long number = std::stoll(name.substr(0, 6));
    if (number > n && (first_after_gap < 0 || number < first_after_gap)) first_after_gap = number;
  }
  if (first_after_gap >= 0)
    format_fail(
        folder.string(), 0,
        "a gap in the frame numbers: frame " +
            fs::path(frame_path(sequence, kind, n, extension)).filename().string() +
            " is missing but " +
            fs::path(frame_path(sequence, kind, static_cast<int>(first_after_gap), extension))
                .filename()
                .string() +
            " exists");
  return n;
}

}  // namespace articulate::io
