#pragma once
// model.txt: a subject's body dimensions (docs/design.md, "File formats"), one "key value" pair a
// line, lengths in metres; '#' starts a comment, blank lines are ignored. The keys are
// the fields of articulate::sim::subject_shape plus "subject" (a name, e.g. A):
//   # articulate subject model (metres)
//   subject A
//   torso_length 0.5
//   shoulder_width 0.36
//   ...
// Readers reject unknown keys, repeated keys, missing keys and values that are not
// numbers, naming the file, the line and the key. cylinder_shape() maps a model.txt
// subject to the trackers' body_shape (the tracker's own shape files: shape_txt.hpp).

#include <articulate/sim/body.hpp>
#include <articulate/sim/cylinder_shape.hpp>

#include "common/atomic_output.hpp"
#include "common/key_value_txt.hpp"

#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace articulate::io {

namespace detail {
/// The subject_shape fields by key, in file order.
inline std::vector<std::pair<std::string, double sim::subject_shape::*>> model_fields() {
  using s = sim::subject_shape;
  return {
      {"torso_length", &s::torso_length},         {"shoulder_width", &s::shoulder_width},
      {"shoulder_drop", &s::shoulder_drop},       {"torso_half_width", &s::torso_half_width},
      {"torso_half_depth", &s::torso_half_depth}, {"neck_length", &s::neck_length},
      {"neck_radius", &s::neck_radius},           {"head_height", &s::head_height},
      {"head_half_width", &s::head_half_width},   {"head_half_depth", &s::head_half_depth},
      {"upper_arm_length", &s::upper_arm_length}, {"upper_arm_radius", &s::upper_arm_radius},
      {"elbow_radius", &s::elbow_radius},         {"forearm_length", &s::forearm_length},
      {"wrist_radius", &s::wrist_radius},         {"hand_length", &s::hand_length},
      {"hand_half_width", &s::hand_half_width},   {"hand_half_thickness", &s::hand_half_thickness},
      {"hip_half_width", &s::hip_half_width},     {"leg_length", &s::leg_length},
      {"thigh_radius", &s::thigh_radius},         {"ankle_radius", &s::ankle_radius}};
}
}  // namespace detail

struct subject_model {
  std::string subject;
  sim::subject_shape shape;
};

inline void write_model_txt(const std::string& path, const subject_model& m) {
  atomic_output file(path);  // whole or not at all
  std::ostream& out = file.stream();
  out << "# articulate subject model: key value, lengths in metres (radii are half widths)\n";
  out << "subject " << m.subject << '\n' << std::setprecision(6);
  for (const auto& [key, field] : detail::model_fields())
    out << key << ' ' << m.shape.*field << '\n';
  file.commit();
}

inline subject_model read_model_txt(const std::string& path) {
  const auto fields = detail::model_fields();
  std::map<std::string, double sim::subject_shape::*> by_key(fields.begin(), fields.end());
  subject_model m;
  const auto seen = read_key_values(
      path, [&](const std::string& key, const std::string& value, const key_value_failure& fail) {
        if (key == "subject") {
          m.subject = value;
          return;
        }
        const auto it = by_key.find(key);
        if (it == by_key.end()) fail("unknown key '" + key + "'");
        m.shape.*(it->second) = parse_key_number(key, value, fail);
      });
  for (const auto& [key, field] : fields)
    if (!seen.count(key)) throw std::runtime_error("'" + path + "': missing key '" + key + "'");
  try {
    m.shape.validate("model.txt");
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error("'" + path + "': " + e.what());
  }
  return m;
}

/// The trackers' cylinder model (body_shape) of a model.txt subject: the library's
/// sim::cylinder_shape (the hand joint the centre of the hand, the head joint its top).
using sim::cylinder_shape;

}  // namespace articulate::io
