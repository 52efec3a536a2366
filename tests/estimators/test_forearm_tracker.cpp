// The chapter-3 forearm detector and tracker on drawn frames (a skin-coloured face and
// forearm on a shirt and a plain background): the LM Jacobian against central
// differences, the detector against the drawn forearm, each model switch of Fig. 3.8,
// loss and re-detection with the 5-frame throttle, recovery after a blanked frame, frames
// without a head, and bad input.
#include <articulate/detect/colour_forearm.hpp>
#include <articulate/detect/colour_forearm_tracking.hpp>
#include <articulate/estimators/forearm_tracker.hpp>
#include <articulate/search/limb_template.hpp>

#include "test_support.hpp"

#include <cmath>
#include <vector>

using namespace articulate;

namespace {

constexpr index_t W = 320, H = 240;
constexpr rgb8 hair_c{40, 30, 25}, skin_c{200, 140, 110}, shirt_c{40, 70, 160}, wall_c{90, 100, 95};
const rect head_box{145, 30, 28, 40};  // h = 40 px

void fill_segment(image<rgb8>& img, point2d a, point2d b, double w, rgb8 c) {
  search::for_each_limb_span(a, b, w, img.cols(), img.rows(),
                             [&](index_t y, index_t x0, index_t x1) {
                               for (index_t x = x0; x <= x1; ++x) img(y, x) = c;
                             });
}
void fill_disc(image<rgb8>& img, point2d p, double r, rgb8 c) {
  for (index_t y = 0; y < img.rows(); ++y)
    for (index_t x = 0; x < img.cols(); ++x)
      if (std::hypot(double(x) - p.x(), double(y) - p.y()) <= r) img(y, x) = c;
}

enum class drawn { lateral, hand_only, none };

// The subject's left arm (image right): shoulder from the head box, upper arm in shirt
// colour, forearm from `elbow` to `hand` in skin (or only the hand, or no forearm).
image<rgb8> frame_with(point2d elbow, point2d hand, drawn what = drawn::lateral,
                       bool with_head = true) {
  image<rgb8> img(H, W);
  for (index_t k = 0; k < img.size(); ++k) img.data()[k] = wall_c;
  if (!with_head) return img;
  fill_segment(img, point2d(159, 95), point2d(159, 200), 60, shirt_c);  // torso
  for (index_t y = head_box.y; y < head_box.bottom(); ++y)
    for (index_t x = head_box.x; x < head_box.right(); ++x)
      img(y, x) = y < head_box.y + head_box.height / 4 ? hair_c : skin_c;
  const colour_forearm_options o;
  const point2d sh = shoulder_for(head_box, arm_side::left, o);
  fill_segment(img, sh, elbow, 16, shirt_c);
  const double w = o.forearm_width * 40;
  const point2d d = (hand - elbow).normalized();
  const point2d tip = hand + o.hand_extent * 40 * d;
  switch (what) {
    case drawn::lateral:
      fill_segment(img, elbow, tip, w, skin_c);
      break;
    case drawn::hand_only:
      fill_disc(img, hand, 0.3 * 40, skin_c);
      break;
    case drawn::none:
      break;
  }
  return img;
}

const point2d elbow0(215, 115), hand0(255, 145);

using given_tracker = forearm_tracker<forearm_tracker_policies<given_head>>;

}  // namespace

TEST_CASE("colour forearm: the LM residuals' Jacobian matches central differences") {
  const image<rgb8> img = frame_with(elbow0, hand0);
  skin_lookup skin;
  REQUIRE(skin.learn(view(img), head_box));
  colour_features f;
  const colour_forearm_options o;
  compute_colour_features(view(img), rect{150, 60, 160, 140}, skin, head_box, 40, o, f);
  for (const forearm_model m : {forearm_model::lateral, forearm_model::pointing}) {
    forearm_placement p;
    p.model = m;
    p.centre = point2d(238.37, 131.61);
    p.angle = 0.61;
    p.length = 60;
    p.width = 12;
    const forearm_sites sites = make_sites(p);
    Eigen::VectorXd r, rp, rm;
    Eigen::Matrix<double, Eigen::Dynamic, 3> J;
    forearm_residuals(f, p, sites, 1.0, 12, 31, r, &J);
    const double eps = 1e-6;
    for (int k = 0; k < 3; ++k) {
      forearm_placement a = p, b = p;
      if (k < 2) {
        a.centre[k] += eps;
        b.centre[k] -= eps;
      } else {
        a.angle += eps;
        b.angle -= eps;
      }
      forearm_residuals(f, a, sites, 1.0, 12, 31, rp);
      forearm_residuals(f, b, sites, 1.0, 12, 31, rm);
      const Eigen::VectorXd numeric = (rp - rm) / (2 * eps);
      CHECK((numeric - J.col(k)).cwiseAbs().maxCoeff() <
            1e-4 * (1 + numeric.cwiseAbs().maxCoeff()));
    }
  }
}

TEST_CASE("colour forearm: the LM fit lowers eq. 3.3 and recovers a displaced forearm") {
  const image<rgb8> img = frame_with(elbow0, hand0);
  skin_lookup skin;
  REQUIRE(skin.learn(view(img), head_box));
  colour_features f;
  const colour_forearm_options o;
  compute_colour_features(view(img), rect{150, 60, 160, 140}, skin, head_box, 40, o, f);
  const point2d d = (hand0 - elbow0).normalized();
  const double total = (hand0 - elbow0).norm() + o.hand_extent * 40;
  forearm_placement truth;
  truth.centre = elbow0 + 0.5 * total * d;
  truth.angle = std::atan2(d.y(), d.x());
  truth.length = total;
  truth.width = o.forearm_width * 40;
  forearm_placement start = truth;
  start.centre += point2d(3.0, -2.5);
  start.angle += 0.08;
  const lm_outcome fit = fit_forearm(f, start, 1.0, 12, 31, 20);
  CHECK(fit.cost < fit.initial_cost);
  CHECK((fit.placement.centre - truth.centre).norm() < 1.5);
  CHECK(std::abs(fit.placement.angle - truth.angle) < 0.05);
}

TEST_CASE("colour forearm: the detector finds the drawn forearm with the head anchored") {
  const image<rgb8> img = frame_with(elbow0, hand0);
  skin_lookup skin;
  REQUIRE(skin.learn(view(img), head_box));
  colour_features f;
  const colour_forearm_options o;
  compute_colour_features(view(img), forearm_search_region(head_box, arm_side::left, o), skin,
                          head_box, 40, o, f);
  const colour_forearm_detection d = detect_colour_forearm(f, head_box, arm_side::left, o);
  REQUIRE(d.found);
  CHECK((d.forearm.elbow - elbow0).norm() < 10);
  CHECK((d.forearm.hand - hand0).norm() < 10);
  CHECK_THROWS_NAMING(detect_colour_forearm(f, rect{}, arm_side::left, o), "head");
}

TEST_CASE("forearm tracker: lateral -> 3/4 -> lateral, lateral -> pointing -> re-detect") {
  given_tracker t;
  t.policies().head.box = head_box;
  auto r = t.track(frame_with(elbow0, hand0));
  REQUIRE(r.arms[0].state == arm_state::re_detecting);
  r = t.track(frame_with(elbow0, hand0));
  REQUIRE(r.arms[0].state == arm_state::tracking);
  CHECK(r.arms[0].model == forearm_model::lateral);
  CHECK((r.arms[0].forearm.hand - hand0).norm() < 8);
  // Foreshortened: only the hand end of the tracked forearm shows, as long as the 3/4
  // model (three_quarter_ratio of the lateral model).
  const forearm_placement lat = r.arms[0].placement;
  REQUIRE(lat.model == forearm_model::lateral);
  const point2d tip = lat.centre + 0.5 * lat.length * lat.axis();
  const double shown = t.options().three_quarter_ratio * lat.length;
  image<rgb8> foreshortened = frame_with(elbow0, hand0, drawn::none);
  fill_segment(foreshortened, tip - shown * lat.axis(), tip, lat.width, skin_c);
  bool quarter = false;
  for (int k = 0; k < 3 && !quarter; ++k) {
    r = t.track(foreshortened);
    quarter = r.arms[0].model == forearm_model::three_quarter;
  }
  CHECK(quarter);
  CHECK(r.arms[0].state == arm_state::tracking);
  bool back = false;
  for (int k = 0; k < 3 && !back; ++k) {
    r = t.track(frame_with(elbow0, hand0));
    back = r.arms[0].model == forearm_model::lateral;
  }
  CHECK(back);
  // Pointing at the camera: only the hand, a disc.
  bool pointing = false;
  for (int k = 0; k < 4 && !pointing; ++k) {
    r = t.track(frame_with(elbow0, hand0, drawn::hand_only));
    pointing = r.arms[0].model == forearm_model::pointing && r.arms[0].state == arm_state::tracking;
  }
  REQUIRE(pointing);
  CHECK((r.arms[0].forearm.hand - hand0).norm() < 5);
  // The forearm shows again: the pointing model misses its skin, so a re-detection is issued.
  bool left_pointing = false;
  for (int k = 0; k < 3 && !left_pointing; ++k) {
    r = t.track(frame_with(elbow0, hand0));
    left_pointing =
        r.arms[0].state != arm_state::tracking || r.arms[0].model != forearm_model::pointing;
  }
  CHECK(left_pointing);
}

TEST_CASE(
    "forearm tracker: loss, the 5-frame re-detection throttle and recovery from a blanked frame") {
  given_tracker t;
  t.policies().head.box = head_box;
  std::vector<arm_state> states;
  const auto good = frame_with(elbow0, hand0);
  image<rgb8> blank = frame_with(elbow0, hand0, drawn::none);
  for (int f = 0; f < 12; ++f) {
    const auto r = t.track(f == 2 ? blank : good);
    states.push_back(r.arms[0].state);
    if (r.arms[0].state == arm_state::lost) {
      const auto j = r.joints();
      CHECK(std::isnan(j[index_of(joint::hand_l)].x()));
    }
  }
  CHECK(states[0] == arm_state::re_detecting);
  CHECK(states[1] == arm_state::tracking);
  CHECK(states[2] == arm_state::lost);  // the blanked frame: the forearm's skin is gone
  // Detected at frame 0: the next detection may run at frame 5, not before.
  CHECK(states[3] == arm_state::lost);
  CHECK(states[4] == arm_state::lost);
  CHECK(states[5] == arm_state::re_detecting);  // recovered within 5 frames of the blank
  CHECK(states[6] == arm_state::tracking);
}

TEST_CASE("forearm tracker: a frame without a head or without skin is reported lost") {
  forearm_tracker<> t;  // the default head source
  const image<rgb8> empty_room = frame_with(elbow0, hand0, drawn::lateral, false);
  const auto r = t.track(empty_room);
  CHECK_FALSE(r.head_found);
  for (const auto& a : r.arms) CHECK(a.state == arm_state::lost);
  for (const auto& p : r.joints()) CHECK(std::isnan(p.x()));
  // The drawn subject: the default source finds the head; the forearm is detected.
  const auto s = t.track(frame_with(elbow0, hand0));
  REQUIRE(s.head_found);
  CHECK(std::abs(s.head->y - head_box.y) < 8);
  CHECK(s.arms[0].state == arm_state::re_detecting);
}

TEST_CASE("forearm tracker: bad input throws naming the parameter") {
  forearm_tracker_options o;
  o.redetect_interval = 0;
  CHECK_THROWS_NAMING(forearm_tracker<>(o), "redetect_interval");
  o = {};
  o.features.lambda = -1;
  CHECK_THROWS_NAMING(forearm_tracker<>(o), "lambda");
  o = {};
  o.switch_fullness = 1.5;
  CHECK_THROWS_NAMING(forearm_tracker<>(o), "switch_fullness");
  o = {};
  o.reach_factor = 0.5;
  CHECK_THROWS_NAMING(forearm_tracker<>(o), "reach_factor");
  given_tracker t;
  t.policies().head.box = head_box;
  CHECK_THROWS_NAMING(t.track(image<rgb8>()), "frame");
  (void)t.track(frame_with(elbow0, hand0));
  CHECK_THROWS_NAMING(t.track(image<rgb8>(100, 100)), "frame");  // another size
  static_assert(colour_head_source<given_head> && colour_head_source<skin_blob_head>);
  static_assert(!colour_head_source<colour_forearm_detector>);
}
