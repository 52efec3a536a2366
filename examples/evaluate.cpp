// Compares estimated joints with ground truth (sec. 7.4.1): per joint and overall image
// error (px), depth error (m), 3-D error (m), success rate and the fraction of joints
// within 10 cm; tables per motion category (Fig. 7.10-7.11) and per subject x model
// (Fig. 8.4); optional CSV and SVG plots; a subset of the joints (--joints) for models that
// lack some; Rank-N errors of a ranked estimate (frame,rank,joint,u,v,z; sec. 6.4, Fig. 6.8).
// Run with --help for the options.

#include "common/atomic_output.hpp"
#include "common/cli.hpp"
#include "common/pnm.hpp"
#include "common/sequence_io.hpp"
#include "common/svg.hpp"

#include <articulate/eval/joint_rows.hpp>
#include <articulate/eval/rank.hpp>
#include <articulate/eval/sequence_evaluation.hpp>
#include <articulate/eval/tables.hpp>
#include <articulate/eval/truth_visibility.hpp>
#include <articulate/render/depth_conversion.hpp>

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace {

using namespace articulate;
using namespace articulate::eval;
namespace fs = std::filesystem;

constexpr const char* usage = R"(usage:
  evaluate --truth SEQ/joints.csv --estimate EST.csv [options]
  evaluate --list LIST.txt [options]

Compares an estimate joints.csv with the ground truth joints.csv (docs/design.md, "File formats").

  --truth FILE       ground truth joints.csv of one sequence
  --estimate FILE    estimated joints.csv of the same sequence (NaN = no pose)
  --camera FILE      camera.txt (default: camera.txt next to the truth file, if any);
                     gives the image width for the success threshold and enables the
                     3-D error and the within-10cm fraction
  --width W          image width when there is no camera.txt (default 176)
  --height H         image height when there is no camera.txt (default 144), for
                     judging frames whose subject has left the view
  --category NAME    motion category of the sequence (e.g. SAPr, SAPt, TAM, BAM)
  --list FILE        several sequences, one per line as key=value fields:
                       truth=PATH estimate=PATH [camera=PATH] [category=NAME]
                       [subject=NAME model=NAME]
                     paths relative to the list file; '#' starts a comment.
                     Prints a table per category and, when subject and model are
                     given, the subject x model matrices of Fig. 8.4.
  --threshold PX     success threshold at 176 wide (default 15, sec. 7.4.1); it is
                     scaled with the image width: 15 * width / 176
  --csv FILE         per-joint statistics per category and ALL, as CSV
  --frames-csv FILE  per-frame errors and status, as CSV
  --visibility       split the success by what the sensor saw of each true pose, from the
                     depth frames next to the truth (SEQ/depth/NNNNNN.pgm, millimetres):
                     visible, hidden (a joint over 12 cm behind the nearest depth within a
                     pixel), outside (a joint outside the image) or absent (no joint inside
                     it); tables per class and per category, and a visibility column in
                     --frames-csv
  --svg PREFIX       plots: PREFIX-frames.svg (largest and mean joint error per frame,
                     failed frames marked), PREFIX-joints.svg (mean error per joint),
                     PREFIX-success.svg (success rate per category or sequence)
  --joints LIST      score only these joints (comma-separated names, e.g.
                     top_head,shoulder_l,elbow_l,hand_l): for a model without some joints
                     (a stereo arm model has no pelvis). A frame is complete when every
                     listed joint is estimated; the other joints are neither scored nor
                     required, and the tables list only the joints scored
  --rank N           with a ranked estimate: the Rank-N table uses the first N candidates
                     (default: the most candidates any frame has)
  --per-frame        print the mean image and depth error of every frame (Fig. 6.8 c, d;
                     Rank 1 and Rank N for a ranked estimate)
  --strict           exit 1 when the estimate lacks truth frames or has extra ones
  --help             this text

Protocol: every truth frame is a trial. A frame missing from the estimate, a frame
whose estimate has no joints (no pose, NaN) and a frame with some joints NaN
(partial) are all failures and counted in the report, never skipped. A frame
succeeds when its largest image joint error is below the threshold, except a truth
frame with no joint inside the image (the subject has left the view): it succeeds
exactly when the estimate has no pose there. Errors are
averaged over the frames where the joint was estimated ("all") and over successful
frames only ("succ.", the thesis's Fig. 7.10). Estimate frames absent from the truth
are ignored and counted. A joint with no estimate is not within 10 cm.

Ranked estimates: an estimate file whose header is 'frame,rank,joint,u,v,z' lists for
every frame candidate poses by rank (1 = highest score; ranks 1..K without gaps). The
report above is the Rank 1 solution (the candidate of rank 1). The Rank-N solution of a
frame is, among its first N candidates, the one closest to the truth: the smallest mean
3-D error of the scored joints with a camera (sec. 6.4), the smallest mean image error
without one or when a candidate places a scored joint without a depth (a colour
estimator's z = nan). Its table follows; Rank N can only be as good as Rank 1 or better.

Errors (exit 1): missing or unreadable files, a malformed joints.csv (wrong header,
unknown joint name, non-numeric field; reported with file and line), the same
(frame, joint) twice, a truth joint without finite u, v, an invalid camera.txt.
)";

struct entry {
  std::string truth, estimate, camera, category, subject, model, label;
};

struct evaluated {
  entry what;
  evaluation_result result;
  index_t width = 0;
  std::vector<truth_visibility> visibility;  ///< per result frame, with --visibility
  bool ranked = false;                       ///< the estimate was in the ranked layout
  std::size_t candidates = 1;                ///< the most candidates of a frame
  evaluation_result rank_n;                  ///< Rank-N solution (= result when not ranked)
  std::size_t ranked_3d = 0;                 ///< frames whose Rank N was picked by 3-D error
  std::size_t ranked_image = 0;              ///< and by image error (no depth, or no camera)
};

/// The joints scored (--joints); all nine by default.
using joint_mask = std::array<bool, joint_count>;

joint_mask parse_joints(const std::string& list) {
  joint_mask mask{};
  std::stringstream split(list);
  bool any = false;
  for (std::string name; std::getline(split, name, ',');) {
    const auto j = joint_from_name(name);
    if (!j) {
      std::string names;
      for (const auto n : joint_names) names += (names.empty() ? "" : ", ") + std::string(n);
      throw std::runtime_error("--joints: unknown joint name '" + name + "' (" + names + ")");
    }
    if (mask[index_of(*j)]) throw std::runtime_error("--joints: '" + name + "' given twice");
    mask[index_of(*j)] = true;
    any = true;
  }
  if (!any) throw std::runtime_error("--joints needs at least one joint name");
  return mask;
}

bool all_joints_scored(const joint_mask& mask) {
  return std::all_of(mask.begin(), mask.end(), [](bool b) { return b; });
}

/// An estimate in either layout: the rank-1 poses and, for the ranked layout, every
/// frame's candidates in rank order.
struct estimate_input {
  pose_sequence rank1;
  candidate_sequence candidates;
  bool ranked = false;
  std::size_t most = 1;
};

inline constexpr std::string_view ranked_header = "frame,rank,joint,u,v,z";

/// Success per truth_visibility class, indexed by the class.
using visibility_counts = std::array<rate_counter, all_truth_visibilities.size()>;

std::string fixed(std::optional<double> v, int decimals) {
  if (!v) return "-";
  std::ostringstream out;
  out << std::fixed << std::setprecision(decimals) << *v;
  return out.str();
}

std::vector<entry> read_list(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("'" + path + "': cannot be opened for reading");
  const fs::path base = fs::path(path).parent_path();
  const auto resolve = [&](const std::string& p) {
    return p.empty() || fs::path(p).is_absolute() ? p : (base / p).string();
  };
  std::vector<entry> entries;
  std::string line;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream fields(line);
    entry e;
    bool any = false;
    for (std::string field; fields >> field;) {
      any = true;
      const auto eq = field.find('=');
      if (eq == std::string::npos || eq == 0)
        throw std::runtime_error("'" + path + "' line " + std::to_string(number) +
                                 ": expected key=value, got '" + field + "'");
      const std::string key = field.substr(0, eq), value = field.substr(eq + 1);
      if (key == "truth")
        e.truth = resolve(value);
      else if (key == "estimate")
        e.estimate = resolve(value);
      else if (key == "camera")
        e.camera = resolve(value);
      else if (key == "category")
        e.category = value;
      else if (key == "subject")
        e.subject = value;
      else if (key == "model")
        e.model = value;
      else
        throw std::runtime_error("'" + path + "' line " + std::to_string(number) +
                                 ": unknown key '" + key +
                                 "' (truth, estimate, camera, category, subject, model)");
    }
    if (!any) continue;
    if (e.truth.empty() || e.estimate.empty())
      throw std::runtime_error("'" + path + "' line " + std::to_string(number) +
                               ": needs truth=PATH and estimate=PATH");
    if (e.subject.empty() != e.model.empty())
      throw std::runtime_error("'" + path + "' line " + std::to_string(number) +
                               ": give both subject= and model=, or neither");
    entries.push_back(e);
  }
  if (entries.empty()) throw std::runtime_error("'" + path + "': lists no sequence");
  return entries;
}

pose_sequence read_poses(const std::string& path) {
  if (!fs::exists(path)) throw std::runtime_error("'" + path + "': no such file");
  const std::vector<io::joint_row> rows = io::read_joints_csv(path);
  try {
    return to_pose_sequence(std::span<const io::joint_row>(rows));
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error("'" + path + "': " + e.what());
  }
}

/// Reads 'frame,rank,joint,u,v,z': the same checks as joints.csv, plus whole ranks >= 1,
/// each (frame, rank, joint) once and ranks 1..K without gaps in every frame.
candidate_sequence read_ranked(const std::string& path) {
  std::ifstream in(path);
  if (!in) io::format_fail(path, 0, "cannot be opened for reading");
  std::string line;
  std::getline(in, line);
  std::map<int, std::map<int, frame_joints>> by_frame;
  std::map<std::tuple<int, int, std::size_t>, bool> seen;
  for (std::size_t number = 2; std::getline(in, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    std::vector<std::string> fields;
    std::stringstream split(line);
    for (std::string f; std::getline(split, f, ',');) fields.push_back(f);
    if (fields.size() != 6)
      io::format_fail(path, number, "expected 6 fields, found " + std::to_string(fields.size()));
    const double frame = io::detail::parse_number(fields[0], path, number, "frame");
    if (!(frame >= 0 && frame <= 1e9 && frame == std::floor(frame)))
      io::format_fail(path, number, "frame must be a whole number >= 0");
    const double rank = io::detail::parse_number(fields[1], path, number, "rank");
    if (!(rank >= 1 && rank <= 1e6 && rank == std::floor(rank)))
      io::format_fail(path, number, "rank must be a whole number >= 1");
    const auto j = joint_from_name(fields[2]);
    if (!j) io::format_fail(path, number, "unknown joint name '" + fields[2] + "'");
    const int f = static_cast<int>(frame), r = static_cast<int>(rank);
    if (seen[{f, r, index_of(*j)}])
      io::format_fail(path, number,
                      "frame " + std::to_string(f) + " rank " + std::to_string(r) + " joint " +
                          fields[2] + " twice");
    seen[{f, r, index_of(*j)}] = true;
    by_frame[f][r][index_of(*j)] =
        joint_observation{io::detail::parse_number(fields[3], path, number, "u"),
                          io::detail::parse_number(fields[4], path, number, "v"),
                          io::detail::parse_number(fields[5], path, number, "z")};
  }
  candidate_sequence out;
  for (const auto& [f, ranks] : by_frame) {
    int expected = 1;
    for (const auto& [r, joints] : ranks) {
      if (r != expected)
        io::format_fail(path, 0,
                        "frame " + std::to_string(f) + " lacks rank " + std::to_string(expected) +
                            " (ranks must run 1..K without gaps)");
      out[f].push_back(joints);
      ++expected;
    }
  }
  return out;
}

estimate_input read_estimate(const std::string& path) {
  if (!fs::exists(path)) throw std::runtime_error("'" + path + "': no such file");
  std::string header;
  {
    std::ifstream in(path);
    if (in) std::getline(in, header);
    if (!header.empty() && header.back() == '\r') header.pop_back();
  }
  estimate_input e;
  if (header != ranked_header) {
    e.rank1 = read_poses(path);
    return e;
  }
  e.ranked = true;
  e.candidates = read_ranked(path);
  e.most = 0;
  for (const auto& [f, list] : e.candidates) {
    e.rank1[f] = list.front();
    e.most = std::max(e.most, list.size());
  }
  e.most = std::max<std::size_t>(e.most, 1);
  return e;
}

/// The estimate as judged on the scored joints only: a frame with some scored joint
/// takes the truth's unscored joints (so they neither fail nor add error), a frame with
/// none is "no pose". Frames absent from the truth stay as they are (counted as extra).
pose_sequence restrict_estimate(const pose_sequence& estimate, const pose_sequence& truth,
                                const joint_mask& mask) {
  pose_sequence out = estimate;
  for (auto& [frame, joints] : out) {
    const auto t = truth.find(frame);
    if (t == truth.end()) continue;
    bool any = false;
    for (std::size_t j = 0; j < joint_count; ++j) any = any || (mask[j] && joints[j].has_image());
    for (std::size_t j = 0; j < joint_count; ++j)
      if (!mask[j]) joints[j] = any ? t->second[j] : joint_observation{};
    if (!any) joints = frame_joints{};
  }
  return out;
}

/// Removes the unscored joints from the per-frame errors and the statistics: their
/// errors become NaN, a frame's mean is over the scored joints, "all" pools them only.
void restrict_result(evaluation_result& r, const joint_mask& mask) {
  for (frame_evaluation& f : r.frames) {
    double sum = 0;
    std::size_t n = 0;
    for (std::size_t j = 0; j < joint_count; ++j) {
      if (!mask[j]) {
        f.image_px[j] = f.depth_m[j] = f.world_m[j] = std::numeric_limits<double>::quiet_NaN();
      } else if (std::isfinite(f.image_px[j])) {
        sum += f.image_px[j];
        ++n;
      }
    }
    f.mean_image_px = n ? sum / static_cast<double>(n) : std::numeric_limits<double>::quiet_NaN();
  }
  auto& s = r.summary;
  s.overall = joint_statistics{};
  for (std::size_t j = 0; j < joint_count; ++j) {
    if (!mask[j])
      s.joints[j] = joint_statistics{};
    else
      s.overall += s.joints[j];
  }
}

/// The Rank-N solution of every frame: among the first n candidates, the one with the
/// smallest mean 3-D error (with a camera, when every candidate of the frame has a depth
/// for each scored joint it places) or else the smallest mean image error of the scored
/// joints. A colour estimate (z = nan) is thus ranked by its image error even when a
/// camera.txt lies beside the truth; ranking it by an infinite 3-D error would make every
/// candidate equal and Rank N the Rank 1 candidate.
pose_sequence rank_n_solution(const candidate_sequence& candidates, const pose_sequence& truth,
                              std::size_t n, const joint_mask& mask,
                              const std::optional<pinhole_camera>& camera, std::size_t& by_3d,
                              std::size_t& by_image) {
  bool in_3d = false;
  const auto metric = [&](const frame_joints& e, const frame_joints& t) {
    double sum = 0;
    std::size_t count = 0;
    for (std::size_t j = 0; j < joint_count; ++j) {
      if (!mask[j]) continue;
      const double d = in_3d ? world_error(e[j], t[j], *camera) : image_error(e[j], t[j]);
      if (!std::isfinite(d)) return std::numeric_limits<double>::infinity();
      sum += d;
      ++count;
    }
    return sum / static_cast<double>(count);
  };
  pose_sequence out;
  for (const auto& [frame, list] : candidates) {
    const auto t = truth.find(frame);
    if (t == truth.end()) {
      out[frame] = list.front();
      continue;
    }
    in_3d = false;
    if (camera) {
      in_3d = true;
      const std::size_t used = std::min(n, list.size());
      for (std::size_t k = 0; k < used && in_3d; ++k)
        for (std::size_t j = 0; j < joint_count; ++j)
          if (mask[j] && list[k][j].has_image() && !list[k][j].has_depth()) {
            in_3d = false;
            break;
          }
    }
    ++(in_3d ? by_3d : by_image);
    const rank_result r = rank_n_error(std::span<const frame_joints>(list), t->second, n, metric);
    out[frame] = r.found() ? list[r.best] : list.front();
  }
  return out;
}

evaluated run(const entry& e, const io::command_line& cli, const evaluation_options& options,
              const joint_mask& mask) {
  evaluated out{e, {}, 0, {}, false, 1, {}};
  const pose_sequence truth = read_poses(e.truth);
  if (truth.empty()) throw std::runtime_error("'" + e.truth + "': the truth has no frames");
  const estimate_input input = read_estimate(e.estimate);
  const bool subset = !all_joints_scored(mask);
  std::string camera_path = e.camera;
  if (camera_path.empty()) {
    const fs::path next_to = fs::path(e.truth).parent_path() / "camera.txt";
    if (fs::exists(next_to)) camera_path = next_to.string();
  }
  std::optional<pinhole_camera> camera;
  if (!camera_path.empty()) camera = io::read_camera(camera_path);
  evaluation_options o = options;
  if (!camera) {
    o.image_width = static_cast<index_t>(cli.get_int("width", o.image_width));
    o.image_height = static_cast<index_t>(cli.get_int("height", o.image_height));
  }
  out.width = camera ? camera->width : o.image_width;
  const auto judge = [&](const pose_sequence& estimate) {
    evaluation_result r;
    try {
      const pose_sequence scored = subset ? restrict_estimate(estimate, truth, mask) : estimate;
      r = camera ? evaluate_sequence(truth, scored, *camera, o)
                 : evaluate_sequence(truth, scored, o);
    } catch (const std::invalid_argument& x) {
      throw std::runtime_error("'" + e.truth + "' vs '" + e.estimate + "': " + x.what());
    }
    if (subset) restrict_result(r, mask);
    return r;
  };
  out.result = judge(input.rank1);
  out.ranked = input.ranked;
  out.candidates = input.most;
  if (input.ranked) {
    const std::size_t n = static_cast<std::size_t>(
        cli.get_int("rank", static_cast<long long>(input.most), 1, 1000000));
    out.rank_n = judge(
        rank_n_solution(input.candidates, truth, n, mask, camera, out.ranked_3d, out.ranked_image));
  } else {
    out.rank_n = out.result;
  }
  if (cli.has("visibility")) {
    const std::string sequence = fs::path(e.truth).parent_path().string();
    for (const frame_evaluation& f : out.result.frames) {
      const std::string path = io::frame_path(sequence, "depth", f.frame, ".pgm");
      if (!fs::exists(path))
        throw std::runtime_error("'" + path +
                                 "': no such file (--visibility reads the depth frames)");
      const image<std::uint16_t> millimetres = io::read_pgm(path);
      const index_t width = camera ? camera->width : o.image_width;
      const index_t height = camera ? camera->height : o.image_height;
      if (millimetres.cols() != width || millimetres.rows() != height)
        throw std::runtime_error("'" + path + "': the frame is " +
                                 std::to_string(millimetres.cols()) + "x" +
                                 std::to_string(millimetres.rows()) + " but the camera says " +
                                 std::to_string(width) + "x" + std::to_string(height));
      const image<float> depth = depth_from_millimetres(view(millimetres));
      out.visibility.push_back(classify_truth_visibility(truth.at(f.frame), view(depth)));
    }
  }
  return out;
}

/// The success per visibility class of every run's frames, one row per category ("(none)"
/// without one), then ALL when there is more than one category.
void print_visibility_table(std::ostream& out, const std::vector<evaluated>& runs) {
  std::map<std::string, visibility_counts> rows;
  visibility_counts total{};
  for (const auto& ev : runs) {
    visibility_counts& counts =
        rows[ev.what.category.empty() ? std::string("(none)") : ev.what.category];
    for (std::size_t i = 0; i < ev.visibility.size(); ++i) {
      const auto k = static_cast<std::size_t>(ev.visibility[i]);
      counts[k].add(ev.result.frames[i].success);
      total[k].add(ev.result.frames[i].success);
    }
  }
  out << "\nper truth visibility (success, frames in brackets; in view = visible + hidden):\n"
      << std::left << std::setw(14) << "category" << std::right;
  for (const truth_visibility v : all_truth_visibilities) out << std::setw(16) << name_of(v);
  out << std::setw(16) << "in view";
  out << '\n';
  const auto cell = [](const rate_counter& r) {
    return fixed(r.rate(), 3) + " (" + std::to_string(r.trials) + ")";
  };
  const auto row = [&](const std::string& name, const visibility_counts& c) {
    rate_counter in_view = c[static_cast<std::size_t>(truth_visibility::visible)];
    in_view += c[static_cast<std::size_t>(truth_visibility::hidden)];
    out << std::left << std::setw(14) << name << std::right;
    for (const rate_counter& r : c) out << std::setw(16) << cell(r);
    out << std::setw(16) << cell(in_view);
    out << '\n';
  };
  for (const auto& [name, c] : rows) row(name, c);
  if (rows.size() > 1) row("ALL", total);
}

void print_counts(std::ostream& out, const evaluated& ev) {
  const auto& s = ev.result.summary;
  out << ev.what.label << ": " << s.frames() << " truth frames (" << s.complete_frames
      << " complete, " << s.partial_frames << " partial, " << s.no_pose_frames << " no pose, "
      << s.missing_frames << " missing from the estimate)";
  if (s.out_of_view_frames)
    out << "; " << s.out_of_view_frames << " with the subject out of view (success = no pose)";
  if (ev.result.unmatched_estimate_frames)
    out << "; " << ev.result.unmatched_estimate_frames
        << " estimate frame(s) not in the truth, ignored";
  out << "\n  success threshold " << fixed(ev.result.threshold_px, 2) << " px at width " << ev.width
      << (ev.result.has_world ? "" : "; no camera: no 3-D error or within-10cm") << '\n';
}

void print_joint_table(std::ostream& out, const evaluation_summary& s, const joint_mask& mask) {
  out << std::left << std::setw(12) << "joint" << std::right << std::setw(8) << "est."
      << std::setw(10) << "image px" << std::setw(8) << "succ." << std::setw(10) << "depth m"
      << std::setw(8) << "succ." << std::setw(9) << "3-D m" << std::setw(8) << "succ."
      << std::setw(11) << "within10cm" << '\n';
  const auto row = [&](const std::string& name, const joint_statistics& j) {
    out << std::left << std::setw(12) << name << std::right << std::setw(8)
        << fixed(j.estimated.rate(), 3) << std::setw(10) << fixed(j.image_px.mean(), 2)
        << std::setw(8) << fixed(j.image_px_successful.mean(), 2) << std::setw(10)
        << fixed(j.depth_m.mean(), 3) << std::setw(8) << fixed(j.depth_m_successful.mean(), 3)
        << std::setw(9) << fixed(j.world_m.mean(), 3) << std::setw(8)
        << fixed(j.world_m_successful.mean(), 3) << std::setw(11) << fixed(j.within.rate(), 3)
        << '\n';
  };
  for (std::size_t j = 0; j < joint_count; ++j)
    if (mask[j]) row(std::string(joint_names[j]), s.joints[j]);
  row("all", s.overall);
  out << "success rate " << fixed(s.success.rate(), 3) << " (" << s.success.hits << " of "
      << s.frames() << " frames)\n";
}

void print_category_table(std::ostream& out, const category_table& t) {
  out << "\nper motion category (errors over successful frames, Fig. 7.10):\n"
      << std::left << std::setw(14) << "category" << std::right << std::setw(8) << "frames"
      << std::setw(9) << "success" << std::setw(10) << "image px" << std::setw(10) << "depth m"
      << std::setw(9) << "3-D m" << std::setw(11) << "within10cm" << '\n';
  const auto row = [&](const std::string& name, const evaluation_summary& s) {
    out << std::left << std::setw(14) << name << std::right << std::setw(8) << s.frames()
        << std::setw(9) << fixed(s.success.rate(), 3) << std::setw(10)
        << fixed(s.overall.image_px_successful.mean(), 2) << std::setw(10)
        << fixed(s.overall.depth_m_successful.mean(), 3) << std::setw(9)
        << fixed(s.overall.world_m_successful.mean(), 3) << std::setw(11)
        << fixed(s.overall.within.rate(), 3) << '\n';
  };
  for (std::size_t i = 0; i < t.rows().size(); ++i) row(t.categories()[i], t.rows()[i]);
  row("ALL", t.all());
}

void print_matrix(std::ostream& out, const subject_model_matrix& m) {
  // A column is as wide as its longest model name plus a space, at least 8.
  int width = 8;
  for (const auto& c : m.models()) width = std::max(width, static_cast<int>(c.size()) + 1);
  const auto table = [&](const char* title, auto value) {
    out << '\n'
        << title << " (row: sequence subject, column: model, Fig. 8.4)\n"
        << std::left << std::setw(10) << "seq\\model" << std::right;
    for (const auto& c : m.models()) out << std::setw(width) << c;
    out << '\n';
    for (std::size_t r = 0; r < m.subjects().size(); ++r) {
      out << std::left << std::setw(10) << m.subjects()[r] << std::right;
      for (std::size_t c = 0; c < m.models().size(); ++c)
        out << std::setw(width) << value(m.cell(r, c));
      out << '\n';
    }
  };
  table("success rate", [](const evaluation_summary& s) { return fixed(s.success.rate(), 2); });
  table("image error px, successful frames",
        [](const evaluation_summary& s) { return fixed(s.overall.image_px_successful.mean(), 2); });
}

std::string csv_value(std::optional<double> v) {
  if (!v) return "nan";
  std::ostringstream out;
  out << std::setprecision(7) << *v;
  return out.str();
}

void write_summary_csv(const std::string& path, const category_table* table,
                       const evaluation_summary& all, const joint_mask& mask) {
  io::atomic_output file(path);  // whole or not at all
  std::ostream& out = file.stream();
  out << "group,joint,frames,success_rate,estimated,image_px,image_px_successful,depth_m,"
         "depth_m_successful,world_m,world_m_successful,within_10cm\n";
  const auto rows = [&](const std::string& group, const evaluation_summary& s) {
    const auto line = [&](const std::string& name, const joint_statistics& j) {
      out << group << ',' << name << ',' << s.frames() << ',' << csv_value(s.success.rate()) << ','
          << csv_value(j.estimated.rate()) << ',' << csv_value(j.image_px.mean()) << ','
          << csv_value(j.image_px_successful.mean()) << ',' << csv_value(j.depth_m.mean()) << ','
          << csv_value(j.depth_m_successful.mean()) << ',' << csv_value(j.world_m.mean()) << ','
          << csv_value(j.world_m_successful.mean()) << ',' << csv_value(j.within.rate()) << '\n';
    };
    for (std::size_t j = 0; j < joint_count; ++j)
      if (mask[j]) line(std::string(joint_names[j]), s.joints[j]);
    line("all", s.overall);
  };
  if (table)
    for (std::size_t i = 0; i < table->rows().size(); ++i)
      rows(table->categories()[i], table->rows()[i]);
  rows("ALL", all);
  file.commit();
}

void write_frames_csv(const std::string& path, const std::vector<evaluated>& runs) {
  io::atomic_output file(path);  // whole or not at all
  std::ostream& out = file.stream();
  out << "sequence,frame,status,success,max_image_px,mean_image_px";
  for (const auto name : joint_names) out << ',' << name << "_px";
  for (const auto name : joint_names) out << ',' << name << "_depth_m";
  for (const auto name : joint_names) out << ',' << name << "_world_m";
  out << ",visibility\n" << std::setprecision(7);
  const auto value = [](double v) {
    return std::isfinite(v) ? csv_value(v) : std::string(std::isinf(v) ? "inf" : "nan");
  };
  for (const auto& ev : runs)
    for (std::size_t i = 0; i < ev.result.frames.size(); ++i) {
      const frame_evaluation& f = ev.result.frames[i];
      out << ev.what.label << ',' << f.frame << ',' << name_of(f.status) << ','
          << (f.success ? 1 : 0) << ',' << value(f.max_image_px) << ',' << value(f.mean_image_px);
      for (const double v : f.image_px) out << ',' << value(v);
      for (const double v : f.depth_m) out << ',' << value(v);
      for (const double v : f.world_m) out << ',' << value(v);
      out << ',' << (i < ev.visibility.size() ? name_of(ev.visibility[i]) : std::string_view("-"))
          << '\n';
    }
  file.commit();
}

void write_plots(const std::string& prefix, const std::vector<evaluated>& runs,
                 const category_table& table, bool by_category, const evaluation_summary& all) {
  static const char* palette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b",
                                  "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
  // Error per frame: the largest joint error decides success, so it is drawn with the
  // threshold; for a single sequence the mean joint error is drawn too.
  io::svg::line_plot frames;
  frames.title = "Image joint error per frame";
  frames.x_label = "frame";
  frames.y_label = "error (px)";
  double threshold = 0;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    io::svg::series largest{
        runs.size() == 1 ? "largest" : runs[i].what.label, {}, {}, palette[i % 9], false};
    io::svg::series mean{"mean", {}, {}, palette[(i + 1) % 9], true};
    for (const auto& f : runs[i].result.frames) {
      largest.x.push_back(f.frame);
      largest.y.push_back(f.max_image_px);
      mean.x.push_back(f.frame);
      mean.y.push_back(f.mean_image_px);
      if (f.status != frame_status::complete) frames.marks.push_back(f.frame);
    }
    frames.lines.push_back(largest);
    if (runs.size() == 1) frames.lines.push_back(mean);
    threshold = std::max(threshold, runs[i].result.threshold_px);
  }
  frames.references.push_back({"success threshold", threshold, "#d62728"});
  frames.marks_name = "no pose / missing";
  frames.y_max = 3 * threshold;
  io::svg::write_text(prefix + "-frames.svg", io::svg::render(frames));

  io::svg::bar_plot joints;
  joints.title = "Mean image error per joint (all estimated frames)";
  joints.y_label = "error (px)";
  for (std::size_t j = 0; j < joint_count; ++j) {
    joints.labels.emplace_back(joint_names[j]);
    joints.values.push_back(all.joints[j].image_px.mean().value_or(std::nan("")));
  }
  joints.colour = "#1f77b4";
  io::svg::write_text(prefix + "-joints.svg", io::svg::render(joints));

  io::svg::bar_plot success;
  success.title = by_category ? "Success rate per motion category" : "Success rate per sequence";
  success.y_label = "success rate";
  success.y_max = 1;
  if (by_category) {
    for (std::size_t i = 0; i < table.rows().size(); ++i) {
      success.labels.push_back(table.categories()[i]);
      success.values.push_back(table.rows()[i].success.rate().value_or(std::nan("")));
    }
  } else {
    for (const auto& ev : runs) {
      success.labels.push_back(runs.size() == 1 ? "sequence" : ev.what.label);
      success.values.push_back(ev.result.summary.success.rate().value_or(std::nan("")));
    }
  }
  if (success.labels.size() > 1) {
    success.labels.emplace_back("ALL");
    success.values.push_back(all.success.rate().value_or(std::nan("")));
  }
  io::svg::write_text(prefix + "-success.svg", io::svg::render(success));
}

/// Mean image and depth error of the scored joints of every frame (Fig. 6.8 c, d).
void print_per_frame(std::ostream& out, const std::vector<evaluated>& runs, bool ranked,
                     std::size_t rank) {
  const auto means = [](const frame_evaluation& f) {
    error_accumulator image, depth;
    for (std::size_t j = 0; j < joint_count; ++j) {
      image.add(f.image_px[j]);
      depth.add(f.depth_m[j]);
    }
    return std::pair{image.mean(), depth.mean()};
  };
  const std::string n = std::to_string(rank);
  out << "\nper frame (mean over the scored joints; Fig. 6.8 c, d):\n"
      << std::left << std::setw(24) << "sequence" << std::right << std::setw(7) << "frame"
      << std::setw(13) << "R1 image px" << std::setw(12) << "R1 depth m";
  if (ranked)
    out << std::setw(13) << ("R" + n + " image px") << std::setw(12) << ("R" + n + " depth m");
  out << '\n';
  for (const auto& ev : runs)
    for (std::size_t i = 0; i < ev.result.frames.size(); ++i) {
      const auto [image1, depth1] = means(ev.result.frames[i]);
      out << std::left << std::setw(24) << ev.what.label << std::right << std::setw(7)
          << ev.result.frames[i].frame << std::setw(13) << fixed(image1, 2) << std::setw(12)
          << fixed(depth1, 3);
      if (ranked) {
        const auto [image_n, depth_n] = means(ev.rank_n.frames[i]);
        out << std::setw(13) << fixed(image_n, 2) << std::setw(12) << fixed(depth_n, 3);
      }
      out << '\n';
    }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const io::command_line cli(argc, argv,
                               {io::flag("help"),
                                {"truth"},
                                {"estimate"},
                                {"list"},
                                {"camera"},
                                {"category"},
                                {"csv"},
                                {"frames-csv"},
                                {"svg"},
                                {"width"},
                                {"height"},
                                {"threshold"},
                                {"joints"},
                                {"rank"},
                                io::flag("per-frame"),
                                io::flag("visibility"),
                                io::flag("strict")});
    if (cli.has("help") || argc == 1) {
      std::cout << usage;
      return argc == 1 ? 2 : 0;
    }
    for (const char* key : {"truth", "estimate", "list", "camera", "category", "csv", "frames-csv",
                            "svg", "width", "height", "threshold", "joints", "rank"})
      if (cli.has(key) && cli.get(key).empty())
        throw std::runtime_error(std::string("--") + key + " needs a value");
    std::vector<entry> entries;
    if (cli.has("list")) {
      if (cli.has("truth") || cli.has("estimate"))
        throw std::runtime_error("give either --list or --truth and --estimate, not both");
      entries = read_list(cli.require("list"));
    } else {
      entries.push_back(entry{cli.require("truth"), cli.require("estimate"), cli.get("camera"),
                              cli.get("category"), "", "", ""});
    }
    evaluation_options options;
    if (cli.has("threshold")) {
      options.success.threshold_px = cli.get_double("threshold", options.success.threshold_px);
      options.success.validate("--threshold");
    }

    joint_mask mask{};
    mask.fill(true);
    if (cli.has("joints")) mask = parse_joints(cli.get("joints"));

    std::vector<evaluated> runs;
    evaluation_summary all_rank_n;
    bool any_ranked = false;
    std::size_t most_candidates = 1;
    category_table table;
    subject_model_matrix matrix;
    evaluation_summary all;
    bool by_category = false, by_subject = false;
    bool incomplete = false;
    for (auto& e : entries) {
      e.label = fs::path(e.estimate).stem().string();
      if (!e.category.empty()) e.label = e.category + ":" + e.label;
      runs.push_back(run(e, cli, options, mask));
      const auto& s = runs.back().result.summary;
      all += s;
      all_rank_n += runs.back().rank_n.summary;
      any_ranked = any_ranked || runs.back().ranked;
      most_candidates = std::max(most_candidates, runs.back().candidates);
      if (!e.category.empty()) {
        by_category = true;
        table.add(e.category, s);
      }
      if (!e.subject.empty()) {
        by_subject = true;
        matrix.add(e.subject, e.model, s);
      }
      incomplete =
          incomplete || s.missing_frames > 0 || runs.back().result.unmatched_estimate_frames > 0;
    }
    if (by_category && table.rows().size() != 0) {
      // Sequences without a category still count in ALL; name their row.
      evaluation_summary rest;
      bool any_rest = false;
      for (const auto& ev : runs)
        if (ev.what.category.empty()) {
          rest += ev.result.summary;
          any_rest = true;
        }
      if (any_rest) table.add("(none)", rest);
    }

    for (const auto& ev : runs) print_counts(std::cout, ev);
    if (!all_joints_scored(mask)) {
      std::cout << "  scored joints:";
      for (std::size_t j = 0; j < joint_count; ++j)
        if (mask[j]) std::cout << ' ' << joint_names[j];
      std::cout << '\n';
    }
    std::cout << '\n';
    const std::size_t rank = any_ranked
                                 ? static_cast<std::size_t>(cli.get_int(
                                       "rank", static_cast<long long>(most_candidates), 1, 1000000))
                                 : 1;
    if (any_ranked) std::cout << "Rank 1 (the highest-scoring candidate):\n";
    print_joint_table(std::cout, all, mask);
    if (any_ranked) {
      std::size_t by_3d = 0, by_image = 0;
      for (const auto& ev : runs) {
        by_3d += ev.ranked_3d;
        by_image += ev.ranked_image;
      }
      std::cout << "\nRank " << rank << " (the best of the first " << rank << " candidates by mean "
                << (by_image == 0 ? "3-D"
                    : by_3d == 0  ? "image"
                                  : "3-D or image (no depth)")
                << " joint error):\n";
      print_joint_table(std::cout, all_rank_n, mask);
    }
    if (by_category) print_category_table(std::cout, table);
    if (by_subject) print_matrix(std::cout, matrix);
    if (cli.has("visibility")) print_visibility_table(std::cout, runs);
    if (cli.has("per-frame")) print_per_frame(std::cout, runs, any_ranked, rank);

    // An output never replaces a file the run read.
    std::vector<std::string> reads{cli.get("list")};
    for (const auto& ev : runs)
      reads.insert(reads.end(), {ev.what.truth, ev.what.estimate, ev.what.camera});
    for (const char* key : {"csv", "frames-csv", "svg"})
      if (cli.has(key)) io::refuse_overlap(cli.get(key), reads);
    if (cli.has("csv"))
      write_summary_csv(cli.get("csv"), by_category ? &table : nullptr, all, mask);
    if (cli.has("frames-csv")) write_frames_csv(cli.get("frames-csv"), runs);
    if (cli.has("svg")) write_plots(cli.get("svg"), runs, table, by_category, all);

    if (incomplete) {
      std::cerr << "evaluate: warning: the estimate lacks truth frames or has extra ones (counted "
                   "above)\n";
      if (cli.has("strict")) return 1;
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "evaluate: error: " << e.what() << '\n';
    return 1;
  }
}
