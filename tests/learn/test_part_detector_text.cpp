// The examples' text format for learned part detectors (common/part_detector_text.hpp) and
// the estimator's learned part costs (learned_colour_costs) that use them.
#include <articulate/estimators/image_pose_estimator_policies.hpp>
#include <articulate/learn/part_detector.hpp>
#include <common/part_detector_text.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "test_support.hpp"

using namespace articulate;

namespace {

// Two detectors with every feature kind and non-trivial numbers.
io::part_detector_file sample_file() {
  io::part_detector_file f;
  f.head_width = 16.0;
  part_detector a;
  a.pair = upper_body_pair(joint::pelvis);
  for (int k = 0; k < 5; ++k) {
    pose_feature p;
    p.kind = static_cast<pose_feature_kind>(k);
    p.point = point2d(0.1 * k - 0.3, 1.0 / 3.0 + k);
    p.point2 = point2d(-0.25, 2.5 * k);
    p.angle = 0.7853981633974483 * k;
    p.threshold = 4.0 + k;
    p.radius = 0.8 * (k + 1);
    a.features.push_back(p);
  }
  a.model.feature_count = a.features.size();
  for (std::size_t k = 0; k < 3; ++k) {
    weak_hypothesis h;
    h.feature = (2 * k) % a.features.size();
    h.thresholds = {0.1f * static_cast<float>(k), 1.5f, 7.25f};
    h.outputs = {-0.5, 0.125, 1.0 / 3.0, 2.0 + static_cast<double>(k)};
    a.model.weak.push_back(h);
  }
  part_detector b = a;
  b.pair = upper_body_pair(joint::elbow_r);
  b.model.weak.pop_back();
  f.detectors = {a, b};
  return f;
}

std::string text_of(const io::part_detector_file& f) {
  std::ostringstream s;
  io::write_part_detectors(s, f);
  return s.str();
}

void check_rejected(const std::string& text, const std::string& needle) {
  std::istringstream in(text);
  try {
    (void)io::read_part_detectors(in);
    FAIL("accepted: " << text.substr(0, 80));
  } catch (const std::runtime_error& e) {
    CHECK_MESSAGE(std::string(e.what()).find(needle) != std::string::npos, std::string(e.what()));
  }
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  REQUIRE(at != std::string::npos);
  return s.replace(at, from.size(), to);
}

}  // namespace

TEST_CASE("part detectors survive save and load exactly") {
  const io::part_detector_file f = sample_file();
  std::istringstream in("# a comment line\n" + text_of(f) + "# trailing comment\n");
  const io::part_detector_file back = io::read_part_detectors(in);
  CHECK(back.head_width == f.head_width);
  REQUIRE(back.detectors.size() == f.detectors.size());
  for (std::size_t k = 0; k < f.detectors.size(); ++k) CHECK(back.detectors[k] == f.detectors[k]);
  CHECK(text_of(back) == text_of(f));
}

TEST_CASE("malformed part-detector text is rejected with what is wrong") {
  const std::string good = text_of(sample_file());
  check_rejected("", "header");
  check_rejected(replaced(good, "articulate-part-detectors", "articulate-boost"), "header");
  check_rejected(replaced(good, "articulate-part-detectors 1", "articulate-part-detectors 2"),
                 "version");
  check_rejected(replaced(good, "head_width 16", "head_width -3"), "head_width");
  check_rejected(replaced(good, "detectors 2", "detectors 3"), "expected 'detector'");
  check_rejected(replaced(good, "detector lower_neck pelvis", "detector lower_neck knee"),
                 "unknown joint 'knee'");
  check_rejected(replaced(good, "edge_distance", "corner"), "unknown feature kind");
  check_rejected(replaced(good, "features 5", "features 6"), "feature");
  check_rejected(replaced(good, "skin_dot ", "skin_dot nan "), "non-finite");
  check_rejected(good + "extra", "unexpected 'extra'");
  check_rejected(good.substr(0, good.size() / 2), "missing");
}

TEST_CASE("a malformed part-detector file gives an error naming the file") {
  const auto dir = std::filesystem::temp_directory_path() / "articulate_test_part_detectors";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "broken.txt").string();
  {
    std::ofstream out(path);
    out << "articulate-part-detectors 1\nhead_width 16\ndetectors 1\ndetector root\n";
  }
  try {
    (void)io::load_part_detectors(path);
    FAIL("a truncated file was accepted");
  } catch (const std::runtime_error& e) {
    CHECK(std::string(e.what()).find(path) != std::string::npos);
  }
  CHECK_THROWS_AS((void)io::load_part_detectors((dir / "missing.txt").string()),
                  std::runtime_error);
  const std::string good = (dir / "good.txt").string();
  io::save_part_detectors(good, sample_file());
  CHECK(io::load_part_detectors(good).detectors == sample_file().detectors);
  std::filesystem::remove_all(dir);
}

TEST_CASE("learned_colour_costs add -weight * H of a limb's detector to its colour cost") {
  // A 40x30 image: left half red, right half grey; the appearance models are constant
  // images so the colour part is an exact rectangle sum.
  image<rgb8> img(30, 40);
  for (index_t y = 0; y < 30; ++y)
    for (index_t x = 0; x < 40; ++x) img(y, x) = x < 20 ? rgb8{200, 40, 40} : rgb8{90, 90, 90};
  appearance_models m;
  for (image<float>* c : {&m.skin, &m.head, &m.clothing, &m.limb})
    *c = image<float>::Constant(30, 40, -0.5f);
  io::part_detector_file f = sample_file();
  const learned_colour_costs none;
  learned_cost_weights w;
  w.learned = 0.01;
  const learned_colour_costs with(f.detectors, w);
  const auto base = none(img, m, 16.0);
  const auto costs = with(img, m, 16.0);
  const feature_maps maps = photo_feature_maps(img, m);
  const point2i p(10, 8), q(14, 22);
  const double s = 16.0 / 36.0;
  for (joint j : {joint::pelvis, joint::elbow_r, joint::elbow_l}) {
    const index_t c = search::upper_body_index(j);
    const part_detector* d = nullptr;
    for (const auto& det : f.detectors)
      if (det.pair.child == c) d = &det;
    const double h = d ? d->score(maps, p.cast<double>(), q.cast<double>()) : 0.0;
    const double expected = base(c, p, q, 6.0f) - 0.01 * upper_body_limb_area(j) * s * s * h;
    CHECK(costs(c, p, q, 6.0f) == doctest::Approx(expected).epsilon(1e-5));
    // The bound (fast) path gives the same numbers.
    const std::vector<point2i> offsets{q - p, point2i(3, -4)};
    const auto b = costs.bind(c, offsets, 6.0f);
    CHECK(b(p, 0) == doctest::Approx(costs(c, p, q, 6.0f)).epsilon(1e-5));
    float row[3];
    b.score_row(0, p, 3, row);
    for (index_t k = 0; k < 3; ++k)
      CHECK(row[k] ==
            doctest::Approx(costs(c, p + point2i(k, 0), q + point2i(k, 0), 6.0f)).epsilon(1e-5));
  }
  // A detector on a pair that is not a limb of the model is refused, naming it.
  std::vector<part_detector> bad = f.detectors;
  bad[0].pair =
      joint_pair{search::upper_body_index(joint::elbow_l), search::upper_body_index(joint::pelvis)};
  CHECK_THROWS_WITH_AS((void)learned_colour_costs(std::move(bad)), doctest::Contains("detectors"),
                       articulate::invalid_argument);
}
