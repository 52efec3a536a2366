// PCK of ranked 2-D pose estimates on annotated photographs (thesis Fig. 4.4a, Fig. 5.5).
//   evaluate_image --truth joints2d.csv --torso torso.csv --estimate CSV [--svg FILE]
//                  [--per-image]
// truth: image,joint,u,v rows (joints as in estimate_image, wrists as wrist_l/_r; a joint
// the annotation lacks is absent). torso: image,torso_px (left shoulder to right hip or the
// mirror). estimate: estimate_image's image,person,rank,joint,u,v,score rows; only person 1
// is scored. A joint counts as found within 0.2 torso lengths (PCK@0.2). Rank N = of person
// 1's first N candidates the one with the smallest mean error over the annotated arm
// joints (shoulders, elbows, wrists), in torso lengths. An image without an estimate counts
// every joint as missed (and is left out of the mean error). Prints, for Rank 1, 5, 10 and
// 20, PCK over the arm joints, per joint and the mean arm error; --svg writes the rank
// curve (PCK of the arm joints against N = 1..20).
#include "common/cli.hpp"
#include "common/svg.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

constexpr const char* help =
    "evaluate_image --truth joints2d.csv --torso torso.csv --estimate CSV [--svg FILE]\n"
    "               [--per-image]\n"
    "PCK@0.2 of estimate_image's ranked candidates against 2-D annotations.\n"
    "  --truth      image,joint,u,v annotations (wrists as wrist_l / wrist_r)\n"
    "  --torso      image,torso_px normalisers\n"
    "  --estimate   image,person,rank,joint,u,v,score rows (person 1 is scored)\n"
    "  --svg        write the rank curve (PCK of the arm joints, Rank 1-20) here\n"
    "  --per-image  also print each image's Rank 1 and Rank 10 arm errors\n";

const std::vector<std::string> scored = {"top_head",   "lower_neck", "pelvis",
                                         "shoulder_l", "shoulder_r", "elbow_l",
                                         "elbow_r",    "wrist_l",    "wrist_r"};
const std::vector<std::string> arms = {"shoulder_l", "shoulder_r", "elbow_l",
                                       "elbow_r",    "wrist_l",    "wrist_r"};

using joint_map = std::map<std::string, std::array<double, 2>>;

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream ss(line);
  std::string s;
  while (std::getline(ss, s, ',')) f.push_back(s);
  return f;
}

double number(const std::string& s, const std::string& file, std::size_t line) {
  try {
    std::size_t used = 0;
    const double v = std::stod(s, &used);
    if (used != s.size() || !std::isfinite(v)) throw std::invalid_argument(s);
    return v;
  } catch (const std::exception&) {
    throw std::runtime_error(file + ":" + std::to_string(line) + ": '" + s + "' is not a number");
  }
}

std::vector<std::vector<std::string>> read_csv(const std::string& path, std::size_t columns,
                                               const std::string& header_start) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read '" + path + "'");
  std::string line;
  if (!std::getline(in, line) || line.rfind(header_start, 0) != 0)
    throw std::runtime_error(path + ": the header must start with '" + header_start + "'");
  std::vector<std::vector<std::string>> rows;
  std::size_t n = 1;
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    auto f = split(line);
    if (f.size() != columns)
      throw std::runtime_error(path + ":" + std::to_string(n) + ": expected " +
                               std::to_string(columns) + " fields, got " +
                               std::to_string(f.size()));
    f.push_back(std::to_string(n));
    rows.push_back(std::move(f));
  }
  return rows;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    namespace io = articulate::io;
    const io::command_line cli(
        argc, argv,
        {{"truth"}, {"torso"}, {"estimate"}, {"svg"}, io::flag("per-image"), io::flag("help")});
    if (cli.has("help")) {
      std::cout << help;
      return 0;
    }
    const std::string truth_path = cli.require("truth"), torso_path = cli.require("torso"),
                      est_path = cli.require("estimate");
    std::map<std::string, joint_map> truth;
    for (const auto& r : read_csv(truth_path, 4, "image,joint,u,v")) {
      const auto ln = static_cast<std::size_t>(std::stoul(r[4]));
      truth[r[0]][r[1]] = {number(r[2], truth_path, ln), number(r[3], truth_path, ln)};
    }
    std::map<std::string, double> torso;
    for (const auto& r : read_csv(torso_path, 2, "image,torso_px")) {
      const double t = number(r[1], torso_path, static_cast<std::size_t>(std::stoul(r[2])));
      if (!(t > 0))
        throw std::runtime_error(torso_path + ": torso_px of '" + r[0] + "' must be > 0");
      torso[r[0]] = t;
    }
    // estimates[image][rank - 1] = joints, person 1 only.
    std::map<std::string, std::vector<joint_map>> est;
    for (const auto& r : read_csv(est_path, 7, "image,person,rank,joint,u,v,score")) {
      const auto ln = static_cast<std::size_t>(std::stoul(r[7]));
      const double person = number(r[1], est_path, ln), rank = number(r[2], est_path, ln);
      if (rank < 1 || rank > 100000 || rank != std::floor(rank))
        throw std::runtime_error(est_path + ":" + r[7] + ": rank must be a whole number >= 1");
      if (person != 1) continue;
      auto& v = est[r[0]];
      const auto k = static_cast<std::size_t>(rank) - 1;
      if (v.size() <= k) v.resize(k + 1);
      v[k][r[3]] = {number(r[4], est_path, ln), number(r[5], est_path, ln)};
    }
    if (truth.empty()) throw std::runtime_error(truth_path + ": no annotation");
    const std::array<int, 4> report_ranks{1, 5, 10, 20};
    std::vector<double> curve(20, 0.0);
    std::map<int, std::map<std::string, std::pair<int, int>>> per_joint;  // rank -> hits/total
    std::map<int, std::pair<double, int>> mean_err;
    std::map<int, std::pair<int, int>> arm_pck;
    int missing = 0;
    std::ostringstream per_image;
    for (const auto& [image, joints] : truth) {
      const auto t = torso.find(image);
      if (t == torso.end())
        throw std::runtime_error(torso_path + ": no torso length for image '" + image + "'");
      const auto e = est.find(image);
      const std::vector<joint_map> none;
      const std::vector<joint_map>& cands = e == est.end() ? none : e->second;
      if (cands.empty()) ++missing;
      auto error = [&](const joint_map& c, const std::string& j) {
        const auto a = joints.find(j);
        const auto b = c.find(j);
        if (b == c.end()) return std::numeric_limits<double>::infinity();
        return std::hypot(a->second[0] - b->second[0], a->second[1] - b->second[1]) / t->second;
      };
      auto arm_mean = [&](const joint_map& c) {
        double s = 0;
        int n = 0;
        for (const auto& j : arms)
          if (joints.count(j)) {
            s += error(c, j);
            ++n;
          }
        return n > 0 ? s / n : std::numeric_limits<double>::infinity();
      };
      for (int n = 1; n <= 20; ++n) {
        std::size_t best = cands.size();
        double best_err = std::numeric_limits<double>::infinity();
        for (std::size_t k = 0; k < cands.size() && k < static_cast<std::size_t>(n); ++k) {
          const double m = arm_mean(cands[k]);
          if (m < best_err) {
            best_err = m;
            best = k;
          }
        }
        int hits = 0, total = 0;
        for (const auto& j : scored) {
          if (!joints.count(j)) continue;
          const bool hit = best < cands.size() && error(cands[best], j) <= 0.2;
          const bool is_arm = std::find(arms.begin(), arms.end(), j) != arms.end();
          if (is_arm) {
            hits += hit ? 1 : 0;
            ++total;
          }
          auto& pj = per_joint[n][j];
          pj.first += hit ? 1 : 0;
          ++pj.second;
        }
        arm_pck[n].first += hits;
        arm_pck[n].second += total;
        if (std::isfinite(best_err)) {
          mean_err[n].first += best_err;
          ++mean_err[n].second;
        }
        if ((n == 1 || n == 10) && cli.has("per-image"))
          per_image << "  " << image << " Rank " << n << ": mean arm error " << std::fixed
                    << std::setprecision(3) << best_err << " torso, " << hits << "/" << total
                    << " arm joints\n";
      }
    }
    for (int n = 1; n <= 20; ++n)
      curve[static_cast<std::size_t>(n - 1)] =
          arm_pck[n].second > 0 ? static_cast<double>(arm_pck[n].first) / arm_pck[n].second : 0.0;
    std::cout << std::fixed << std::setprecision(3);
    std::cout << truth.size() << " images, " << missing << " without an estimate\n";
    std::cout << "PCK@0.2 (arm joints: shoulders, elbows, wrists)\n";
    std::cout << "rank  arms   mean_err";
    for (const auto& j : scored) std::cout << "  " << j;
    std::cout << "\n";
    for (int n : report_ranks) {
      std::cout << std::setw(4) << n << "  " << curve[static_cast<std::size_t>(n - 1)] << "  ";
      const auto& me = mean_err[n];
      std::cout << std::setw(8) << (me.second > 0 ? me.first / me.second : NAN);
      for (const auto& j : scored) {
        const auto& pj = per_joint[n][j];
        std::cout << "  " << std::setw(static_cast<int>(j.size()));
        if (pj.second > 0)
          std::cout << static_cast<double>(pj.first) / pj.second;
        else
          std::cout << "n/a";
      }
      std::cout << "\n";
    }
    std::cout << per_image.str();
    if (cli.has("svg")) {
      io::svg::line_plot p;
      p.title = "PCK@0.2 over the arm joints against rank";
      p.x_label = "Rank N";
      p.y_label = "PCK@0.2";
      p.y_max = 1.0;
      io::svg::series s;
      s.name = "arm joints";
      for (int n = 1; n <= 20; ++n) {
        s.x.push_back(n);
        s.y.push_back(curve[static_cast<std::size_t>(n - 1)]);
      }
      p.lines.push_back(s);
      io::svg::write_text(cli.get("svg"), io::svg::render(p));
    }
  } catch (const std::exception& e) {
    std::cerr << "evaluate_image: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
