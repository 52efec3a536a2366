// The chapter-3 forearm detector and tracker on drawn frames (a skin-coloured face and
// forearm on a shirt and a plain background): the LM Jacobian against central
// differences, the detector against the drawn forearm, each model switch of Fig. 3.8,
// loss and re-detection with the 5-frame throttle, recovery after a blanked frame, frames
// without a head, the skin-run and arm-model geometry, the tip search, the hand-only
// fallback of a sleeved forearm (also with hands filling a third and a quarter of the
// circle's square) and its elbow at the sleeve's bend, a lost arm kept off the other arm's
// hand, the circle re-finding a hand after a fast swing, the hand and a bare forearm (also
// a bent one) held while the re-detection waits, a lateral model on a skin run shorter
// than a forearm lost, the foreshortened hand, the shoulders' height from the shirt's top
// (the circle's elbow and the loss test's reach hang from it; kept, read again at each
// skin update, cleared by reset), the upper arm's rest length placing a straight sleeve's
// elbow, and bad input.
#include <articulate/detect/colour_forearm.hpp>
#include <articulate/detect/colour_forearm_tracking.hpp>
#include <articulate/estimators/forearm_tracker.hpp>
#include <articulate/search/limb_template.hpp>

#include "test_support.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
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

// The head box: hair over its top quarter, skin below.
void draw_head(image<rgb8>& img) {
  for (index_t y = head_box.y; y < head_box.bottom(); ++y)
    for (index_t x = head_box.x; x < head_box.right(); ++x)
      img(y, x) = y < head_box.y + head_box.height / 4 ? hair_c : skin_c;
}

// The torso's top row: the shoulders lie depth 0.15 h below it (shirt_shoulder_height),
// at 80 + 6 = 86 px, where the Fig. 3.3 model (1.41 h below the head box's top, 86.4 px)
// puts the drawn arm's shoulder, as on a person: the shirt's top and the arm agree.
constexpr index_t torso_top = 80;

// The wall, and unless `with_head` is false the torso and the head, no arms.
image<rgb8> body_frame(bool with_head = true) {
  image<rgb8> img(H, W);
  for (index_t k = 0; k < img.size(); ++k) img.data()[k] = wall_c;
  if (!with_head) return img;
  fill_segment(img, point2d(159, torso_top), point2d(159, 200), 60, shirt_c);  // torso
  draw_head(img);
  return img;
}

// The subject's left arm (image right): shoulder from the head box, upper arm in shirt
// colour, forearm from `elbow` to `hand` in skin (or only the hand, or no forearm).
image<rgb8> frame_with(point2d elbow, point2d hand, drawn what = drawn::lateral,
                       bool with_head = true) {
  image<rgb8> img = body_frame(with_head);
  if (!with_head) return img;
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

// A sleeved arm: the shirt along the forearm, the hand alone skin (a disc of `hand_radius`
// px).
image<rgb8> sleeved_frame(point2d elbow, point2d hand, double hand_radius = 0.3 * 40) {
  image<rgb8> img = frame_with(elbow, hand, drawn::none);
  fill_segment(img, elbow, hand - 12 * (hand - elbow).normalized(), 16, shirt_c);
  fill_disc(img, hand, hand_radius, skin_c);
  return img;
}
// The head and a shirt whose top is row `top` (columns 119-199, down to row 199), no arms:
// the measured-shoulder cases' scene.
image<rgb8> shirt_frame(index_t top) {
  image<rgb8> img(H, W);
  for (index_t k = 0; k < img.size(); ++k) img.data()[k] = wall_c;
  for (index_t y = top; y < 200; ++y)
    for (index_t x = 119; x <= 199; ++x) img(y, x) = shirt_c;
  draw_head(img);
  return img;
}

// Where a sleeved arm's hand swings to: 1.2 head heights from hand0, beyond the circle's
// 0.6 h basin.
const point2d swung_elbow(220, 125), swung_hand = hand0 + point2d(-8, 49);

using given_tracker = forearm_tracker<forearm_tracker_policies<given_head>>;

// A tracker with options `o` whose head source gives head_box.
given_tracker tracker_with(const forearm_tracker_options& o) {
  given_tracker t(o);
  t.policies().head.box = head_box;
  return t;
}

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
  const auto good = frame_with(elbow0, hand0);
  const image<rgb8> blank = frame_with(elbow0, hand0, drawn::none);
  const auto run = [&](bool hold, bool hold_forearm) {
    forearm_tracker_options o;
    o.hold_hand = hold;
    o.hold_forearm = hold_forearm;
    forearm_tracker<forearm_tracker_policies<given_head>> t(o);
    t.policies().head.box = head_box;
    std::vector<arm_result> arms;
    for (int f = 0; f < 12; ++f) {
      const auto r = t.track(f == 2 ? blank : good);
      arms.push_back(r.arms[0]);
      if (r.arms[0].state == arm_state::lost) {
        const auto j = r.joints();
        CHECK(std::isnan(j[index_of(joint::hand_l)].x()));
      }
    }
    return arms;
  };
  const std::vector<arm_result> waits = run(false, false);
  CHECK(waits[0].state == arm_state::re_detecting);
  CHECK(waits[1].state == arm_state::tracking);
  CHECK(waits[2].state == arm_state::lost);  // the blanked frame: the forearm's skin is gone
  // Detected at frame 0: the next detection may run at frame 5, not before.
  CHECK(waits[3].state == arm_state::lost);
  CHECK(waits[4].state == arm_state::lost);
  CHECK(waits[5].state == arm_state::re_detecting);  // recovered within 5 frames of the blank
  CHECK(waits[6].state == arm_state::tracking);
  // Holding the hand alone while the detection waits (hold_hand without hold_forearm)
  // leaves a bare forearm to the re-detection: a circle on its skin has the forearm running
  // on from it, so frames 3 and 4 stay lost, and the throttle is unchanged (the
  // re-detection at frame 5).
  const std::vector<arm_result> holds = run(true, false);
  CHECK(holds[2].state == arm_state::lost);
  for (const std::size_t f : {std::size_t{3}, std::size_t{4}}) {
    CHECK(holds[f].state == arm_state::lost);
    CHECK_FALSE(holds[f].held);
  }
  CHECK(holds[5].state == arm_state::re_detecting);
  CHECK(holds[6].state == arm_state::tracking);
  CHECK((holds[6].forearm.hand - hand0).norm() < 8);
  // With hold_forearm (the default) the bare forearm is held by the lateral model along its
  // skin run from frame 3, the frame after the blank, and tracked on from there: no
  // detection is needed at frame 5.
  const std::vector<arm_result> forearms = run(true, true);
  CHECK(forearms[2].state == arm_state::lost);
  for (const std::size_t f : {std::size_t{3}, std::size_t{4}, std::size_t{5}, std::size_t{6}}) {
    CHECK(forearms[f].state == arm_state::tracking);
    CHECK(forearms[f].model == forearm_model::lateral);
    CHECK((forearms[f].forearm.hand - hand0).norm() < 8);
    CHECK((forearms[f].forearm.elbow - elbow0).norm() < 8);
  }
  CHECK(forearms[3].held);
  CHECK_FALSE(forearms[4].held);  // tracked by the LM once held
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

TEST_CASE("colour forearm: skin_run_end and arm_model_elbow against drawn and analytic answers") {
  // A skin strip over x = 100..179 on rows 114..125, a gap of 10 px, then skin again over
  // x = 190..209: the run from x = 120 rightwards ends at 179 when gaps of 6 px end it and
  // at 209 when gaps of 12 px do not; a row without skin has no run.
  image<rgb8> img(240, 320);
  for (index_t k = 0; k < img.size(); ++k) img.data()[k] = wall_c;
  for (index_t y = 114; y < 126; ++y)
    for (index_t x = 100; x < 210; ++x)
      if (x < 180 || x >= 190) img(y, x) = skin_c;
  skin_lookup skin;
  REQUIRE(skin.learn(img, rect{100, 114, 80, 12}));  // its central part lies on the strip
  colour_features f;
  compute_colour_features(img, rect{0, 0, img.cols(), img.rows()}, skin, std::nullopt, 40.0,
                          colour_forearm_options{}, f);
  const auto short_gap = skin_run_end(f, point2d(120, 120), point2d(1, 0), 3, 0, 150, 0, 6);
  REQUIRE(short_gap.has_value());
  CHECK(std::abs(*short_gap + 120 - 179) <= 2);
  const auto long_gap = skin_run_end(f, point2d(120, 120), point2d(1, 0), 3, 0, 150, 0, 12);
  REQUIRE(long_gap.has_value());
  CHECK(std::abs(*long_gap + 120 - 209) <= 2);
  CHECK_FALSE(skin_run_end(f, point2d(120, 60), point2d(1, 0), 3, 0, 50, 0, 3).has_value());
  // The elbow is `upper` from the shoulder and `fore` from the hand, on the outer side.
  const point2d s(100, 100), hand(140, 180);
  const point2d e = arm_model_elbow(s, hand, 50, 60, 1.0);
  CHECK((e - s).norm() == doctest::Approx(50).epsilon(1e-9));
  CHECK((e - hand).norm() == doctest::Approx(60).epsilon(1e-9));
  const point2d mirrored = arm_model_elbow(s, hand, 50, 60, -1.0);
  CHECK(mirrored.x() < e.x());
  // Out of reach: on the line, upper / (upper + fore) of the way.
  const point2d far = arm_model_elbow(s, point2d(100, 300), 50, 60, 1.0);
  CHECK((far - point2d(100, 100 + 200.0 * 50 / 110)).norm() < 1e-9);
}

TEST_CASE("colour forearm: skin_run_end and arm_model_elbow reject bad input naming it") {
  colour_features f;
  f.roi = rect{0, 0, 20, 20};
  f.skin = image<float>(20, 20);
  for (index_t k = 0; k < f.skin.size(); ++k) f.skin.data()[k] = 0.0f;
  const point2d o(10, 10), x(1, 0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  CHECK_FALSE(skin_run_end(f, o, x, 3, 0, 10, 0.5, 2).has_value());  // valid, no skin
  CHECK_THROWS_NAMING((void)skin_run_end(f, point2d(nan, 0), x, 3, 0, 10, 0.5, 2), "origin");
  CHECK_THROWS_NAMING((void)skin_run_end(f, o, point2d(2, 0), 3, 0, 10, 0.5, 2), "axis");
  CHECK_THROWS_NAMING((void)skin_run_end(f, o, point2d(0, 0), 3, 0, 10, 0.5, 2), "axis");
  CHECK_THROWS_NAMING((void)skin_run_end(f, o, point2d(nan, 0), 3, 0, 10, 0.5, 2), "axis");
  CHECK_THROWS_NAMING((void)skin_run_end(f, o, x, -1, 0, 10, 0.5, 2), "half_width");
  CHECK_THROWS_NAMING((void)skin_run_end(f, o, x, 3, nan, 10, 0.5, 2), "from");
  CHECK_THROWS_NAMING((void)skin_run_end(f, o, x, 3, 0, inf, 0.5, 2), "to");
  CHECK_THROWS_NAMING((void)skin_run_end(f, o, x, 3, 0, 1e12, 0.5, 2), "to");  // no long scan
  CHECK_THROWS_NAMING((void)skin_run_end(f, o, x, 3, 0, 10, nan, 2), "threshold");
  CHECK_THROWS_NAMING((void)skin_run_end(f, o, x, 3, 0, 10, 1.5, 2), "threshold");
  CHECK_THROWS_NAMING((void)skin_run_end(f, o, x, 3, 0, 10, 0.5, -1), "max_gap");
  CHECK_THROWS_NAMING((void)skin_run_end(f, o, x, 3, 0, 10, 0.5, 1e12), "max_gap");
  const point2d s(100, 100), hand(140, 180);
  CHECK_THROWS_NAMING((void)arm_model_elbow(s, hand, 0, 0, 1.0), "upper + fore");
  CHECK_THROWS_NAMING((void)arm_model_elbow(s, hand, nan, 60, 1.0), "upper");
  CHECK_THROWS_NAMING((void)arm_model_elbow(s, hand, 50, inf, 1.0), "fore");
  CHECK_THROWS_NAMING((void)arm_model_elbow(s, hand, 50, -1, 1.0), "fore");
  CHECK_THROWS_NAMING((void)arm_model_elbow(point2d(nan, 0), hand, 50, 60, 1.0), "shoulder");
  CHECK_THROWS_NAMING((void)arm_model_elbow(s, point2d(0, inf), 50, 60, 1.0), "hand");
  CHECK_THROWS_NAMING((void)arm_model_elbow(s, hand, 50, 60, 0.5), "outward");
  // One length zero is valid: the elbow is on the shoulder (upper 0) or the hand (fore 0).
  CHECK((arm_model_elbow(s, hand, 0, 60, 1.0) - s).norm() < 1e-9);
  CHECK((arm_model_elbow(s, hand, 50, 0, 1.0) - hand).norm() < 1e-9);
}

TEST_CASE("skin_blob_head: fields out of their documented ranges throw naming them") {
  CHECK_NOTHROW(skin_blob_head{}.validate());
  const auto bad = [](auto set) {
    skin_blob_head h;
    set(h);
    return h;
  };
  CHECK_THROWS_NAMING(bad([](skin_blob_head& h) { h.min_height = 0; }).validate(), "min_height");
  CHECK_THROWS_NAMING(bad([](skin_blob_head& h) { h.max_height = 0.05; }).validate(), "max_height");
  CHECK_THROWS_NAMING(bad([](skin_blob_head& h) { h.max_height = 2; }).validate(), "max_height");
  CHECK_THROWS_NAMING(bad([](skin_blob_head& h) { h.scales = 0; }).validate(), "scales");
  CHECK_THROWS_NAMING(bad([](skin_blob_head& h) { h.aspect = 0; }).validate(), "aspect");
  CHECK_THROWS_NAMING(bad([](skin_blob_head& h) { h.min_share = 1.5; }).validate(), "min_share");
  CHECK_THROWS_NAMING(bad([](skin_blob_head& h) { h.near = -1; }).validate(), "near");
  CHECK_THROWS_NAMING(bad([](skin_blob_head& h) {
                        h.top_share = std::numeric_limits<double>::quiet_NaN();
                      }).validate(),
                      "top_share");
  // Where it is used: the head source checks its fields on every call, so a tracker with a
  // bad head source throws on its first frame.
  forearm_tracker<forearm_tracker_policies<skin_blob_head>> t;
  t.policies().head.min_share = -0.1;
  CHECK_THROWS_NAMING((void)t.track(frame_with(elbow0, hand0)), "min_share");
  const image<rgb8> frame = frame_with(elbow0, hand0);
  CHECK_THROWS_NAMING((void)bad([](skin_blob_head& h) { h.scales = 0; })(view(frame), std::nullopt),
                      "scales");
}

// A skin-coloured poster (the face's own colour) wider and taller than the head, on the
// wall left of the person: 70 x 60 px from (20, 20).
void draw_poster(image<rgb8>& img) {
  for (index_t y = 20; y < 80; ++y)
    for (index_t x = 20; x < 90; ++x) img(y, x) = skin_c;
}

TEST_CASE("isolated_skin_head: the head, not a larger skin-coloured poster beside it") {
  image<rgb8> img = frame_with(elbow0, hand0);
  // Without the poster both sources find the drawn head, and step 2 gives skin_blob_head's
  // box exactly (the arm model's scale is unchanged on an isolated head).
  const auto plain_blob = skin_blob_head{}(view(img), std::nullopt);
  const auto plain = isolated_skin_head{}(view(img), std::nullopt);
  REQUIRE(plain_blob);
  REQUIRE(plain);
  CHECK(plain->x == plain_blob->x);
  CHECK(plain->y == plain_blob->y);
  CHECK(plain->width == plain_blob->width);
  CHECK(plain->height == plain_blob->height);
  const auto on_head = [](const rect& b) {  // the drawn head box's centre inside the box
    const index_t cx = head_box.x + head_box.width / 2, cy = head_box.y + head_box.height / 2;
    return b.x <= cx && cx <= b.right() && b.y <= cy && cy <= b.bottom();
  };
  CHECK(on_head(*plain));
  draw_poster(img);
  // skin_blob_head's score grows with the skin inside the box, so the poster wins.
  const auto blob = skin_blob_head{}(view(img), std::nullopt);
  REQUIRE(blob);
  CHECK_FALSE(on_head(*blob));
  // The skin beside a box inside the poster costs it the win; the head stands alone.
  const auto head = isolated_skin_head{}(view(img), std::nullopt);
  REQUIRE(head);
  CHECK(on_head(*head));
  CHECK(head->x == plain->x);
  CHECK(head->y == plain->y);
  CHECK(head->height == plain->height);
  // With the side term off it is skin_blob_head again.
  isolated_skin_head off;
  off.side_weight = 0;
  const auto same = off(view(img), std::nullopt);
  REQUIRE(same);
  CHECK(same->x == blob->x);
  CHECK(same->y == blob->y);
  CHECK(same->height == blob->height);
  // The default tracker anchors its arm model at the head and tracks the drawn forearm.
  forearm_tracker<> t;
  const auto r = t.track(img);
  REQUIRE(r.head);
  CHECK(on_head(*r.head));
  REQUIRE(r.arms[0].state != arm_state::lost);
  CHECK((r.arms[0].forearm.hand - hand0).norm() < 8);
}

namespace {

// skin_blob_head::best_box's contract by brute force: every box of the documented grid
// (heights, step bh / 16, from the search area's corner) inside `within`, skin counted
// pixel by pixel, the strips clipped to the frame, the first best score in the order
// heights, rows, columns.
std::optional<rect> brute_best_box(const skin_blob_head& h, const image<rgb8>& frame,
                                   const std::optional<rect>& previous, double side_weight,
                                   const std::optional<rect>& within) {
  const index_t fw = frame.cols(), fh = frame.rows();
  rect area{0, 0, fw, fh};
  std::vector<index_t> heights;
  const bool near_previous = previous && previous->width > 0 && previous->height > 0;
  if (near_previous) {
    const auto m = static_cast<index_t>(h.near * static_cast<double>(previous->height)) + 2;
    area = intersect(
        rect{previous->x - m, previous->y - m, previous->width + 2 * m, previous->height + 2 * m},
        area);
    heights.push_back(std::max<index_t>(4, previous->height));
  } else {
    for (index_t k = 0; k < h.scales; ++k) {
      const double t = h.scales == 1 ? 0.0 : double(k) / double(h.scales - 1);
      heights.push_back(std::max<index_t>(
          4, static_cast<index_t>(std::lround((h.min_height + t * (h.max_height - h.min_height)) *
                                              static_cast<double>(fh)))));
    }
  }
  const auto skin = [&](index_t x0, index_t y0, index_t x1, index_t y1) {
    double n = 0;
    for (index_t y = std::max<index_t>(y0, 0); y < std::min(y1, fh); ++y)
      for (index_t x = std::max<index_t>(x0, 0); x < std::min(x1, fw); ++x)
        n += skin_blob_head::skin_rule(frame(y, x)) ? 1 : 0;
    return n;
  };
  std::optional<rect> best;
  double best_score = 0;
  for (const index_t bh : heights) {
    const index_t bw =
        std::max<index_t>(3, static_cast<index_t>(std::lround(h.aspect * double(bh))));
    const index_t cut = bh * 3 / 10, step = std::max<index_t>(1, bh / 16);
    const index_t rows =
        near_previous
            ? area.height
            : std::min<index_t>(area.height,
                                static_cast<index_t>(h.top_share * double(area.height)) + bh);
    for (index_t y = 0; y + bh <= rows; y += step)
      for (index_t x = 0; x + bw <= area.width; x += step) {
        const rect b{area.x + x, area.y + y, bw, bh};
        if (within && (b.x < within->x || b.y < within->y || b.right() > within->right() ||
                       b.bottom() > within->bottom()))
          continue;
        const double n = skin(b.x, b.y + cut, b.right(), b.bottom());
        const auto a = static_cast<double>(bw * (bh - cut));
        if (n / a < h.min_share) continue;
        const double beside = skin(b.x - bw / 2, b.y + cut, b.x, b.bottom()) +
                              skin(b.right(), b.y + cut, b.right() + bw / 2, b.bottom());
        const double score = 2 * n - a - side_weight * beside;
        if (score > best_score) {
          best_score = score;
          best = b;
        }
      }
  }
  return best;
}

}  // namespace

TEST_CASE("skin_blob_head::best_box: the brute-force search over random frames and regions") {
  std::uint64_t state = 12345;
  const auto next = [&](index_t n) {  // uniform in [0, n), the same on every compiler
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<index_t>((state >> 33) % static_cast<std::uint64_t>(n));
  };
  skin_blob_head h;  // heights of 12-48 px, so the grid's step reaches 3 px
  h.scales = 4;
  h.min_height = 0.25;
  h.max_height = 0.6;
  int found = 0, restricted = 0;
  for (int trial = 0; trial < 500; ++trial) {
    const index_t fw = 60 + next(40);  // one draw a statement: the order is the same on
    const index_t fh = 50 + next(30);  // every compiler (function arguments are unsequenced)
    image<rgb8> frame = make_image(fw, fh, wall_c);
    for (int k = 0, blobs = 1 + static_cast<int>(next(4)); k < blobs; ++k) {
      const index_t x0 = next(frame.cols()), y0 = next(frame.rows());
      const index_t x1 = std::min(frame.cols(), x0 + 3 + next(40));
      const index_t y1 = std::min(frame.rows(), y0 + 3 + next(40));
      for (index_t y = y0; y < y1; ++y)
        for (index_t x = x0; x < x1; ++x) frame(y, x) = next(10) == 0 ? shirt_c : skin_c;
    }
    std::optional<rect> previous;
    if (trial % 3 == 1)
      previous = rect{next(frame.cols()), next(frame.rows() / 2), 8 + next(20), 16 + next(30)};
    else if (trial % 7 == 5)  // an empty previous box counts as none
      previous = rect{next(frame.cols()), next(frame.rows()), 0, 0};
    std::optional<rect> within;
    if (trial % 2 == 0)  // partly outside the frame at times, empty at times
      within = rect{next(frame.cols()) - 15, next(frame.rows()) - 15, next(70), 5 + next(70)};
    else if (trial % 5 == 3)  // inside the frame, its every edge within reach of the boxes
      within = rect{next(frame.cols() - 30), next(frame.rows() - 30), 12 + next(30), 12 + next(30)};
    const double side_weight = trial % 4 < 2 ? 0.0 : 2.0;
    const auto fast = h.best_box(view(frame), previous, side_weight, within);
    const auto brute = brute_best_box(h, frame, previous, side_weight, within);
    CAPTURE(trial);
    REQUIRE(fast.has_value() == brute.has_value());
    if (!fast) continue;
    ++found;
    restricted += within ? 1 : 0;
    CHECK(fast->x == brute->x);
    CHECK(fast->y == brute->y);
    CHECK(fast->width == brute->width);
    CHECK(fast->height == brute->height);
  }
  CHECK(found >= 100);  // the trials reach boxes, enough of them inside a region
  CHECK(restricted >= 20);

  // Each edge of a region about the best box, one pixel in, on and one out: a box on the
  // edge is inside the region, one pixel past it is not.
  image<rgb8> frame = make_image(90, 70, wall_c);
  for (index_t y = 20; y < 44; ++y)
    for (index_t x = 30; x < 48; ++x) frame(y, x) = skin_c;
  const auto box = h.best_box(view(frame), std::nullopt, 0.0, std::nullopt);
  REQUIRE(box);
  int shrunk_away = 0;
  for (int edge = 0; edge < 4; ++edge)
    for (index_t d = -1; d <= 1; ++d) {
      rect r = *box;
      if (edge == 0) r = rect{r.x - d, r.y, r.width + d, r.height};  // left
      if (edge == 1) r = rect{r.x, r.y - d, r.width, r.height + d};  // top
      if (edge == 2) r.width += d;                                   // right
      if (edge == 3) r.height += d;                                  // bottom
      const auto fast = h.best_box(view(frame), std::nullopt, 0.0, r);
      const auto brute = brute_best_box(h, frame, std::nullopt, 0.0, r);
      CAPTURE(edge);
      CAPTURE(d);
      REQUIRE(fast.has_value() == brute.has_value());
      if (d >= 0) {  // the region holds the best box: found again
        REQUIRE(fast);
        CHECK(fast->x == box->x);
        CHECK(fast->y == box->y);
        CHECK(fast->height == box->height);
      } else if (!fast || fast->x != box->x || fast->y != box->y || fast->height != box->height) {
        ++shrunk_away;
      }
      if (fast) {
        CHECK(fast->x == brute->x);
        CHECK(fast->y == brute->y);
        CHECK(fast->height == brute->height);
      }
    }
  CHECK(shrunk_away == 4);  // a region one pixel inside any edge loses the box
}

TEST_CASE("isolated_skin_head: fields out of their documented ranges throw naming them") {
  CHECK_NOTHROW(isolated_skin_head{}.validate());
  const auto bad = [](auto set) {
    isolated_skin_head h;
    set(h);
    return h;
  };
  CHECK_THROWS_NAMING(bad([](isolated_skin_head& h) { h.side_weight = -1; }).validate(),
                      "side_weight");
  CHECK_THROWS_NAMING(bad([](isolated_skin_head& h) { h.side_weight = 11; }).validate(),
                      "side_weight");
  CHECK_THROWS_NAMING(bad([](isolated_skin_head& h) {
                        h.side_weight = std::numeric_limits<double>::quiet_NaN();
                      }).validate(),
                      "side_weight");
  CHECK_THROWS_NAMING(bad([](isolated_skin_head& h) { h.fit_margin = -0.1; }).validate(),
                      "fit_margin");
  CHECK_THROWS_NAMING(bad([](isolated_skin_head& h) { h.fit_margin = 2; }).validate(),
                      "fit_margin");
  CHECK_THROWS_NAMING(bad([](isolated_skin_head& h) { h.blob.scales = 0; }).validate(), "scales");
  CHECK_THROWS_NAMING(bad([](isolated_skin_head& h) { h.blob.near = 11; }).validate(), "near");
  const image<rgb8> frame = frame_with(elbow0, hand0);
  CHECK_THROWS_NAMING(
      (void)bad([](isolated_skin_head& h) { h.fit_margin = 5; })(view(frame), std::nullopt),
      "fit_margin");
  // skin_blob_head's search, shared by both sources, checks the weight and the fields.
  const skin_blob_head blob;
  CHECK_THROWS_NAMING((void)blob.best_box(view(frame), std::nullopt, -1.0, std::nullopt),
                      "side_weight");
  CHECK_THROWS_NAMING((void)blob.best_box(view(frame), std::nullopt,
                                          std::numeric_limits<double>::quiet_NaN(), std::nullopt),
                      "side_weight");
  skin_blob_head no_scales;
  no_scales.scales = 0;
  CHECK_THROWS_NAMING((void)no_scales.best_box(view(frame), std::nullopt, 0.0, std::nullopt),
                      "scales");
  // The default tracker's head source checks its fields on every frame.
  forearm_tracker<> t;
  t.policies().head.side_weight = -2;
  CHECK_THROWS_NAMING((void)t.track(frame), "side_weight");
}

TEST_CASE("forearm tracker: a sleeved forearm is detected as the hand in the pointing circle") {
  // Only the hand is skin (a long sleeve in the shirt's colour down to the wrist, the upper
  // arm the sleeve cue's rest length long, 50 degrees below the horizontal, the forearm 50
  // px at 37 degrees): the detection falls back to the hand alone, and the elbow is where
  // the sleeve bends (sleeve_elbow), not the arm model's guess (rest lengths, 24.6 px off
  // this bend).
  const colour_forearm_options fo;
  const point2d sh = shoulder_for(head_box, arm_side::left, fo);
  const double upper = sleeve_elbow_options{}.upper_length * 40;
  const point2d bend = sh + upper * point2d(std::cos(0.8727), std::sin(0.8727));
  const point2d hand = bend + point2d(40, 30);
  given_tracker t;
  t.policies().head.box = head_box;
  const image<rgb8> sleeved = sleeved_frame(bend, hand);
  const auto r = t.track(sleeved);
  REQUIRE(r.arms[0].state == arm_state::re_detecting);
  CHECK(r.arms[0].model == forearm_model::pointing);
  CHECK((r.arms[0].forearm.hand - hand).norm() < 5);
  CHECK((r.arms[0].forearm.elbow - bend).norm() < 6);
  const auto next = t.track(sleeved);
  CHECK(next.arms[0].state == arm_state::tracking);
  CHECK(next.arms[0].model == forearm_model::pointing);
  CHECK((next.arms[0].forearm.elbow - bend).norm() < 6);
  // An upper arm 0.3 h shorter than the rest length (elbow0, 1.0 h from the shoulder): the
  // length cost pulls the elbow outward along the sleeve, off the bend; with the cost
  // centred on this arm's length the bend is found.
  const image<rgb8> short_arm = sleeved_frame(elbow0, hand0);
  REQUIRE((elbow0 - sh).norm() == doctest::Approx(40.3).epsilon(0.01));
  const forearm_segment pulled = tracker_with({}).track(short_arm).arms[0].forearm;
  CHECK((pulled.elbow - elbow0).norm() > 6);
  CHECK((pulled.elbow - elbow0).norm() < 15);
  forearm_tracker_options matched;
  matched.sleeve.upper_length = 1.0;
  CHECK((tracker_with(matched).track(short_arm).arms[0].forearm.elbow - elbow0).norm() < 6);
  // Without the sleeve cue the elbow is the arm model's: the upper arm's rest length from
  // the shoulder, off the bend.
  forearm_tracker_options no_sleeve;
  no_sleeve.sleeve_elbow = false;
  forearm_tracker<forearm_tracker_policies<given_head>> model_only(no_sleeve);
  model_only.policies().head.box = head_box;
  const auto m = model_only.track(sleeved);
  REQUIRE(m.arms[0].model == forearm_model::pointing);
  CHECK((m.arms[0].forearm.elbow - sh).norm() ==
        doctest::Approx(no_sleeve.rest_upper_arm_length * 40).epsilon(0.02));
  CHECK((m.arms[0].forearm.elbow - bend).norm() > 20);
  // Without the fallback there is no forearm to detect.
  forearm_tracker_options no_fallback;
  no_fallback.hand_fallback_fullness = 0;
  forearm_tracker<forearm_tracker_policies<given_head>> plain(no_fallback);
  plain.policies().head.box = head_box;
  CHECK(plain.track(sleeved).arms[0].model != forearm_model::pointing);
}

TEST_CASE("forearm tracker: a sleeved arm's hand smaller than the circle's square is detected") {
  // Hands of radius 0.2 h and 0.18 h: about a third and a quarter of the circle's square
  // (0.6 h wide) is skin, as a generated subject's hand seen at 640x480 and shaded, whose
  // square the face-learned model reads as a third skin or less.
  const auto skin_share = [&](const image<rgb8>& frame) {
    const double side = forearm_tracker_options{}.pointing_diameter * 40;
    double n = 0;
    for (index_t y = 0; y < H; ++y)
      for (index_t x = 0; x < W; ++x)
        n += std::fabs(double(x) + 0.5 - hand0.x()) < 0.5 * side &&
             std::fabs(double(y) + 0.5 - hand0.y()) < 0.5 * side && frame(y, x) == skin_c;
    return n / (side * side);
  };
  const auto found = [&](const image<rgb8>& frame, const forearm_tracker_options& o) {
    const auto r = tracker_with(o).track(frame);
    return r.arms[0].state == arm_state::re_detecting &&
           r.arms[0].model == forearm_model::pointing &&
           (r.arms[0].forearm.hand - hand0).norm() < 5;
  };
  // A hand of radius r h whose square is (low, high) skin is found at the default share
  // and missed when the fallback asks for `stricter`.
  const auto found_until = [&](double r, double low, double high, double stricter) {
    const image<rgb8> frame = sleeved_frame(elbow0, hand0, r * 40);
    REQUIRE(skin_share(frame) > low);
    REQUIRE(skin_share(frame) < high);
    CHECK(found(frame, {}));
    forearm_tracker_options strict;
    strict.hand_fallback_min_skin = stricter;
    CHECK(tracker_with(strict).track(frame).arms[0].state == arm_state::lost);
  };
  found_until(0.2, 0.3, 0.4, 0.5);    // a third: missed when half the square must be skin
  found_until(0.18, 0.25, 0.3, 0.3);  // a quarter: missed at 0.3
}

TEST_CASE("forearm tracker: a lost arm does not take the other arm's hand across the body") {
  // The subject's right arm (image left) sleeved, its hand alone skin; the left arm hidden.
  // Both arms start lost, and the right hand lies within the left arm's search reach, but
  // 1.4 head heights past the head's centre line on the right arm's side.
  image<rgb8> img = body_frame();
  const colour_forearm_options fo;
  const point2d sh = shoulder_for(head_box, arm_side::right, fo);
  const point2d elbow = sh + point2d(-20, 32), hand = elbow + point2d(-10, 34);
  fill_segment(img, sh, elbow, 16, shirt_c);
  fill_segment(img, elbow, hand - 12 * (hand - elbow).normalized(), 16, shirt_c);
  fill_disc(img, hand, 0.3 * 40, skin_c);
  const double centre = double(head_box.x) + 0.5 * double(head_box.width);
  REQUIRE(centre - hand.x() > 1.2 * 40);
  REQUIRE((hand - shoulder_for(head_box, arm_side::left, fo)).norm() <
          (fo.upper_arm_length + fo.forearm_length_max) * 40);
  const auto run = [&](double margin) {
    forearm_tracker_options o;
    o.midline_margin = margin;
    return tracker_with(o).track(img);
  };
  const auto r = run(forearm_tracker_options{}.midline_margin);
  CHECK(r.arms[0].state == arm_state::lost);
  REQUIRE(r.arms[1].state == arm_state::re_detecting);
  CHECK((r.arms[1].forearm.hand - hand).norm() < 8);  // 0.2 h
  // Any side allowed: the left arm takes the right arm's hand.
  const auto any = run(100);
  REQUIRE(any.arms[0].state != arm_state::lost);
  CHECK((any.arms[0].forearm.hand - hand).norm() < 8);
}

namespace {
// 1 within `r` px of the polyline a-b-c, else 0: an arm's colour, drawn analytically.
struct polyline_arm {
  point2d a, b, c;
  double r;
  static double to_segment(const point2d& p, const point2d& s, const point2d& e) {
    const point2d d = e - s;
    const double t = std::clamp((p - s).dot(d) / d.squaredNorm(), 0.0, 1.0);
    return (p - (s + t * d)).norm();
  }
  double operator()(double x, double y) const {
    const point2d p(x, y);
    return std::min(to_segment(p, a, b), to_segment(p, b, c)) <= r ? 1.0 : 0.0;
  }
};
}  // namespace

TEST_CASE(
    "colour forearm: sleeve_elbow finds the bend of a drawn arm and keeps an agreeing prior") {
  const double h = 40;
  const point2d shoulder(100, 100), elbow(100 + 46 * std::cos(0.9), 100 + 46 * std::sin(0.9));
  const point2d hand = elbow + 60 * point2d(std::cos(-0.6), std::sin(-0.6));
  const polyline_arm arm{shoulder, elbow, hand, 5};
  const point2d prior = arm_model_elbow(shoulder, hand, 1.15 * h, 1.4 * h, 1.0);
  REQUIRE((prior - elbow).norm() > 20);  // the arm model alone is far off this bend
  const sleeve_elbow_result r = sleeve_elbow(arm, shoulder, hand, prior, h);
  CHECK(r.found);
  CHECK((r.elbow - elbow).norm() < 4);  // the grid: 0.05 h radially, 7.5 degrees
  CHECK(r.share > 0.9);
  // A straight arm: the arm model's elbow lies on it and is kept.
  const point2d far_hand = shoulder + 2.8 * h * point2d(1, 0);
  const point2d on_line = arm_model_elbow(shoulder, far_hand, 1.15 * h, 1.4 * h, 1.0);
  const polyline_arm straight{shoulder, on_line, far_hand, 5};
  const sleeve_elbow_result k = sleeve_elbow(straight, shoulder, far_hand, on_line, h);
  CHECK_FALSE(k.found);
  CHECK((k.elbow - on_line).norm() == doctest::Approx(0.0));
  // Nothing arm-coloured: the prior.
  const auto none = [](double, double) { return 0.0; };
  CHECK_FALSE(sleeve_elbow(none, shoulder, hand, prior, h).found);
  CHECK((sleeve_elbow(none, shoulder, hand, prior, h).elbow - prior).norm() == 0.0);
}

TEST_CASE("colour forearm: along a straight sleeve the upper arm's rest length places the elbow") {
  // A straight arm 80 px long hanging from the shoulder, its elbow drawn at the default
  // rest length (upper_length 1.3 h = 52 px): every elbow along it is arm-coloured. The
  // arm model's elbow (rest lengths 52 and 56 px) is bent 36.2 px off it, so its segments
  // leave the arm and it is not kept. Score along the arm at r px from the shoulder:
  // -0.1 ((r - 37.3)^2 + 36.2^2) / h^2 (the prior) - 0.1 ((r / h - 1.3) / 0.3)^2 (eq. 3.2's
  // upper-arm cost): best at r = 50.8.
  const double h = 40;
  REQUIRE(sleeve_elbow_options{}.upper_length == 1.3);
  const point2d shoulder(100, 100), down(0, 1);
  const point2d elbow = shoulder + 52 * down, hand = shoulder + 80 * down;
  const polyline_arm arm{shoulder, elbow, hand, 5};
  const point2d prior = arm_model_elbow(shoulder, hand, 1.3 * h, 1.4 * h, 1.0);
  REQUIRE(std::abs(prior.x() - shoulder.x()) == doctest::Approx(36.2).epsilon(0.01));
  REQUIRE(prior.y() - shoulder.y() == doctest::Approx(37.3).epsilon(0.01));
  REQUIRE(std::abs(prior.x() - shoulder.x()) > 25);
  const sleeve_elbow_result r = sleeve_elbow(arm, shoulder, hand, prior, h);
  REQUIRE(r.found);
  CHECK((r.elbow - elbow).norm() < 3);  // the grid: 2 px radially
  // Without the upper arm's cost the prior alone decides: its foot on the arm, 37.3 px down.
  sleeve_elbow_options o;
  o.length_weight = 0;
  const sleeve_elbow_result p = sleeve_elbow(arm, shoulder, hand, prior, h, o);
  REQUIRE(p.found);
  CHECK((p.elbow - (shoulder + (prior - shoulder).dot(down) * down)).norm() < 3);
  CHECK((p.elbow - elbow).norm() > 9);
}

TEST_CASE("colour forearm: sleeve_elbow rejects bad input naming it") {
  const auto arm = [](double, double) { return 1.0; };
  const point2d p(10, 10), nan_p(std::numeric_limits<double>::quiet_NaN(), 0);
  CHECK_THROWS_WITH_AS((void)sleeve_elbow(arm, nan_p, p, p, 40), doctest::Contains("shoulder"),
                       invalid_argument);
  CHECK_THROWS_WITH_AS((void)sleeve_elbow(arm, p, nan_p, p, 40), doctest::Contains("hand"),
                       invalid_argument);
  CHECK_THROWS_WITH_AS((void)sleeve_elbow(arm, p, p, nan_p, 40), doctest::Contains("prior"),
                       invalid_argument);
  CHECK_THROWS_NAMING(sleeve_elbow(arm, p, p, p, 0), "h");
  const auto bad = [&](auto set, const char* name) {
    sleeve_elbow_options o;
    set(o);
    CHECK_THROWS_WITH_AS((void)sleeve_elbow(arm, p, point2d(60, 60), p, 40, o),
                         doctest::Contains(name), invalid_argument);
  };
  bad([](sleeve_elbow_options& o) { o.upper_min = 0; }, "upper_min");
  bad([](sleeve_elbow_options& o) { o.upper_max = 0.5; }, "upper_max");
  bad([](sleeve_elbow_options& o) { o.step = 0; }, "step");
  bad([](sleeve_elbow_options& o) { o.step = 1e-12; }, "step");  // would be 10^12 radii
  bad([](sleeve_elbow_options& o) { o.angles = 3; }, "angles");
  bad([](sleeve_elbow_options& o) { o.min_forearm = -1; }, "min_forearm");
  bad([](sleeve_elbow_options& o) { o.samples = 1; }, "samples");
  bad([](sleeve_elbow_options& o) { o.half_width = 2; }, "half_width");
  bad([](sleeve_elbow_options& o) { o.hand_gap = std::numeric_limits<double>::infinity(); },
      "hand_gap");
  bad([](sleeve_elbow_options& o) { o.prior_weight = -1; }, "prior_weight");
  bad([](sleeve_elbow_options& o) { o.min_share = 1.5; }, "min_share");
  bad([](sleeve_elbow_options& o) { o.keep_share = -0.1; }, "keep_share");
  bad([](sleeve_elbow_options& o) { o.length_weight = -1; }, "length_weight");
  bad([](sleeve_elbow_options& o) { o.upper_length = 0; }, "upper_length");
  bad([](sleeve_elbow_options& o) { o.upper_sigma = std::nan(""); }, "upper_sigma");
  forearm_tracker_options t;
  t.shirt_bottom = t.shirt_top;
  CHECK_THROWS_WITH_AS(t.validate(), doctest::Contains("shirt_bottom"), invalid_argument);
  t = {};
  t.shirt_half_width = 0;
  CHECK_THROWS_WITH_AS(t.validate(), doctest::Contains("shirt_half_width"), invalid_argument);
  t = {};
  t.shirt_top = -1;
  CHECK_THROWS_WITH_AS(t.validate(), doctest::Contains("shirt_top"), invalid_argument);
  t = {};
  t.sleeve.angles = 0;
  CHECK_THROWS_WITH_AS(t.validate(), doctest::Contains("angles"), invalid_argument);
}

TEST_CASE("colour forearm: shirt_shoulder_height reads the shirt's top below the chin") {
  const rect head{145, 30, 28, 40};  // h = 40, chin at row 70, centre column 159
  const index_t top = 96;            // the shirt's top row
  const auto torso = [&](index_t x, index_t y) { return y >= top && x >= 100 && x <= 220; };
  const shoulder_height_options o;  // depth 0.15 h below the top
  const std::optional<double> dy = shirt_shoulder_height(torso, head, 0.69);
  REQUIRE(dy.has_value());
  CHECK(*dy == doctest::Approx((96.0 - 30.0) / 40.0 + o.depth));
  // A shirt-coloured line one pixel high above the shirt is not its top (run: 3 pixels).
  const auto lined = [&](index_t x, index_t y) { return torso(x, y) || y == 80; };
  CHECK(*shirt_shoulder_height(lined, head, 0.69) == doctest::Approx(*dy));
  // A sleeve raised over the left shoulder's columns (x 178-195, from the chin down): that
  // side's top is the chin, the shoulders' the lower side's, still the shirt's top.
  const auto raised = [&](index_t x, index_t y) { return torso(x, y) || (x >= 178 && x <= 195); };
  CHECK(*shirt_shoulder_height(raised, head, 0.69) == doctest::Approx(*dy));
  // Both sides covered from the chin: the shirt's top is not seen on either side, nothing.
  const auto both = [&](index_t x, index_t y) { return raised(x, y) || (x >= 123 && x <= 140); };
  CHECK_FALSE(shirt_shoulder_height(both, head, 0.69).has_value());
  // A shirt whose top is less than the run (3 pixels) below the chin (row 70) reaches the
  // chin: row 72 gives nothing, row 73 is the top.
  const auto from = [](index_t row) { return [row](index_t, index_t y) { return y >= row; }; };
  CHECK_FALSE(shirt_shoulder_height(from(72), head, 0.69).has_value());
  CHECK(*shirt_shoulder_height(from(73), head, 0.69) ==
        doctest::Approx((73.0 - 30.0) / 40.0 + o.depth));
  // The rows searched end at `reach` (1.85 h, row 104): a top at row 105 gives nothing, and a
  // side whose top lies below it (the subject's right, image left, from row 110) leaves the
  // other side's top, though it is the lower side.
  CHECK(shirt_shoulder_height(from(104), head, 0.69).has_value());
  CHECK_FALSE(shirt_shoulder_height(from(105), head, 0.69).has_value());
  const auto hem = [&](index_t x, index_t y) { return x < 159 ? y >= 110 : torso(x, y); };
  CHECK(*shirt_shoulder_height(hem, head, 0.69) == doctest::Approx(*dy));
  // Only two of a side's five columns (x 183, 185, ..., 191, 0.05 h apart) on the shirt: no
  // height from that side (three are needed).
  const auto narrow = [&](index_t x, index_t y) { return y >= top && x >= 184 && x <= 188; };
  CHECK_FALSE(shirt_shoulder_height(narrow, head, 0.69).has_value());
  // The columns' tops differ: the side's top is their median, not the highest one.
  const auto stepped = [&](index_t x, index_t y) {
    const std::array<std::pair<index_t, index_t>, 5> tops = {
        {{183, 90}, {185, 92}, {187, 96}, {189, 99}, {191, 101}}};
    for (const auto& [column, row] : tops)
      if (x == column) return y >= row;
    return false;
  };
  CHECK(*shirt_shoulder_height(stepped, head, 0.69) ==
        doctest::Approx((96.0 - 30.0) / 40.0 + o.depth));
  // No shirt within reach (2.4 h below the box's top, row 126): nothing.
  const auto low = [&](index_t, index_t y) { return y >= 127; };
  CHECK_FALSE(shirt_shoulder_height(low, head, 0.69).has_value());
  CHECK(shirt_shoulder_height(low, head, 0.69, shoulder_height_options{0.05, 2.6, 0.05, 0.15})
            .has_value());
}

TEST_CASE("colour forearm: shirt_shoulder_height rejects bad input naming it") {
  const auto shirt = [](index_t, index_t) { return true; };
  const rect head{145, 30, 28, 40};
  CHECK_THROWS_NAMING(shirt_shoulder_height(shirt, rect{145, 30, 28, 0}, 0.69), "head");
  CHECK_THROWS_NAMING(shirt_shoulder_height(shirt, head, 0.0), "shoulder_dx");
  CHECK_THROWS_NAMING(shirt_shoulder_height(shirt, head, std::nan("")), "shoulder_dx");
  const auto bad = [&](auto set, const char* name) {
    shoulder_height_options o;
    set(o);
    CHECK_THROWS_NAMING(shirt_shoulder_height(shirt, head, 0.69, o), name);
    forearm_tracker_options t;
    t.shoulder = o;
    CHECK_THROWS_NAMING(forearm_tracker<>(t), name);
  };
  bad([](shoulder_height_options& o) { o.run = 0; }, "run");
  bad([](shoulder_height_options& o) { o.run = 2; }, "run");
  bad([](shoulder_height_options& o) { o.reach = 1; }, "reach");
  bad([](shoulder_height_options& o) { o.spacing = -0.1; }, "spacing");
  bad([](shoulder_height_options& o) { o.depth = std::numeric_limits<double>::infinity(); },
      "depth");
}

TEST_CASE("forearm tracker: the circle's elbow hangs from the shoulder the shirt's top gives") {
  // A sleeved arm whose shoulder lies 15.6 px below the Fig. 3.3 model's (1.41 h): the
  // shirt's top at row 96, the joint 0.15 h below it, the elbow drawn where the arm model
  // (arm_model_elbow, rest lengths) bends it from that shoulder to the hand. With the sleeve
  // cue off the circle's elbow is arm_model_elbow's from the shoulder the shirt gives.
  const double h = 40;
  const index_t top = 96;
  const colour_forearm_options fo;
  const double upper = forearm_tracker_options{}.rest_upper_arm_length * h,
               fore = forearm_tracker_options{}.rest_forearm_length * h;
  const point2d model_shoulder = shoulder_for(head_box, arm_side::left, fo);
  const point2d shoulder(model_shoulder.x(), double(top) + 0.15 * h);
  const point2d hand(226, 184), elbow = arm_model_elbow(shoulder, hand, upper, fore, 1.0);
  image<rgb8> img = shirt_frame(top);
  fill_segment(img, shoulder, elbow, 16, shirt_c);
  fill_segment(img, elbow, hand - 12 * (hand - elbow).normalized(), 16, shirt_c);
  fill_disc(img, hand, 0.3 * h, skin_c);
  const auto circle = [&](bool measure) {
    forearm_tracker_options o;
    o.sleeve_elbow = false;
    o.measure_shoulder = measure;
    given_tracker t(o);
    t.policies().head.box = head_box;
    const auto r = t.track(img);
    REQUIRE(r.arms[0].model == forearm_model::pointing);
    CHECK((r.arms[0].forearm.hand - hand).norm() < 3);
    return r.arms[0].forearm;
  };
  const forearm_segment measured = circle(true);
  CHECK((measured.elbow - arm_model_elbow(shoulder, measured.hand, upper, fore, 1.0)).norm() < 1.5);
  CHECK((measured.elbow - elbow).norm() < 3);
  // The model's shoulder alone: its elbow, bent from 15.6 px higher, 10+ px off.
  const forearm_segment modelled = circle(false);
  CHECK((modelled.elbow - arm_model_elbow(model_shoulder, modelled.hand, upper, fore, 1.0)).norm() <
        1e-6);
  CHECK((modelled.elbow - elbow).norm() > 10);
}

TEST_CASE(
    "forearm tracker: a straight sleeve's elbow lies an upper arm below the measured shoulder") {
  // A straight sleeve from the shoulder the shirt gives (top at row 96, joint 0.15 h below,
  // 15.6 px below the Fig. 3.3 model's), outward and down, its elbow drawn at the sleeve
  // cue's rest length (upper_length, 52 px), the hand 80 px from the shoulder. Only the hand
  // is skin: the circle tracks it, and the sleeve cue's ridge and its upper arm's length
  // start at the measured shoulder.
  const double h = 40;
  const index_t top = 96;
  const colour_forearm_options fo;
  const point2d model_shoulder = shoulder_for(head_box, arm_side::left, fo);
  const point2d shoulder(model_shoulder.x(), double(top) + 0.15 * h);
  const point2d d(std::sin(0.87), std::cos(0.87));
  const point2d elbow = shoulder + sleeve_elbow_options{}.upper_length * h * d,
                hand = shoulder + 80 * d;
  image<rgb8> img = shirt_frame(top);
  fill_segment(img, shoulder, hand - 12 * d, 16, shirt_c);
  fill_disc(img, hand, 0.3 * h, skin_c);
  given_tracker t;
  t.policies().head.box = head_box;
  const auto r = t.track(img);
  REQUIRE(t.shoulder_height().has_value());
  REQUIRE(*t.shoulder_height() == doctest::Approx((double(top) - 30.0) / h + 0.15));
  REQUIRE(r.arms[0].model == forearm_model::pointing);
  CHECK((r.arms[0].forearm.hand - hand).norm() < 3);
  CHECK((r.arms[0].forearm.elbow - elbow).norm() < 4);
  const auto next = t.track(img);
  REQUIRE(next.arms[0].state == arm_state::tracking);
  CHECK((next.arms[0].forearm.elbow - elbow).norm() < 4);
}

TEST_CASE("forearm tracker: the shoulders' height is kept, read at each skin update, reset") {
  // The shirt's top at row 96: 1.8 h below the head box's top (with the 0.15 h depth).
  const auto shirt_at = [](const image<rgb8>& img) {
    return [&img](index_t x, index_t y) {
      return x >= 0 && y >= 0 && x < img.cols() && y < img.rows() && img(y, x) == shirt_c;
    };
  };
  {
    given_tracker t;
    t.policies().head.box = head_box;
    CHECK_FALSE(t.shoulder_height().has_value());
    const image<rgb8> seen = shirt_frame(96);
    (void)t.track(seen);
    REQUIRE(t.shoulder_height().has_value());
    CHECK(*t.shoulder_height() == doctest::Approx((96.0 - 30.0) / 40.0 + 0.15));
    // A shirt reaching the chin at the next skin update (frame 10) gives no top: the last
    // height stays.
    const image<rgb8> chin = shirt_frame(71);
    REQUIRE_FALSE(shirt_shoulder_height(shirt_at(chin), head_box, 0.69).has_value());
    for (int k = 1; k <= 10; ++k) (void)t.track(chin);
    REQUIRE(t.shoulder_height().has_value());
    CHECK(*t.shoulder_height() == doctest::Approx((96.0 - 30.0) / 40.0 + 0.15));
    t.reset();
    CHECK_FALSE(t.shoulder_height().has_value());
    forearm_tracker_options off;
    off.measure_shoulder = false;
    given_tracker u(off);
    u.policies().head.box = head_box;
    (void)u.track(seen);
    CHECK_FALSE(u.shoulder_height().has_value());
  }
  // Both arms tracked by the lateral model (the shirt is not relearned): the height is read
  // again at the skin update (frame 10) with the shirt's colours learned at frame 0, after
  // the shirt's top has moved from row 96 to row 100.
  const double h = 40;
  const colour_forearm_options fo;
  const auto scene = [&](index_t top) {
    image<rgb8> img = shirt_frame(top);
    for (const double sign : {1.0, -1.0}) {
      const point2d shoulder(159 + sign * 63, 100), elbow(159 + sign * 63, 173);
      const point2d tip = elbow + (1.4 + 0.35) * h * point2d(sign * 40, 25).normalized();
      fill_segment(img, shoulder, elbow, 16, shirt_c);
      fill_segment(img, elbow, tip, fo.forearm_width * h, skin_c);
    }
    draw_head(img);
    return img;
  };
  const image<rgb8> before = scene(96), after = scene(100);
  const std::optional<double> dy0 = shirt_shoulder_height(shirt_at(before), head_box, 0.69),
                              dy1 = shirt_shoulder_height(shirt_at(after), head_box, 0.69);
  REQUIRE(dy0.has_value());
  REQUIRE(dy1.has_value());
  REQUIRE(*dy1 > *dy0 + 0.05);
  given_tracker t;
  t.policies().head.box = head_box;
  for (int k = 0; k < 10; ++k) (void)t.track(before);
  REQUIRE(t.shoulder_height().has_value());
  CHECK(*t.shoulder_height() == doctest::Approx(*dy0));
  const forearm_frame_result r = t.track(after);
  for (const auto& arm : r.arms) {
    REQUIRE(arm.state == arm_state::tracking);
    REQUIRE(arm.model == forearm_model::lateral);
  }
  REQUIRE(t.shoulder_height().has_value());
  CHECK(*t.shoulder_height() == doctest::Approx(*dy1));
}

TEST_CASE("forearm tracker: the loss test's reach is measured from the shoulder the shirt gives") {
  // A bare forearm hanging from a shoulder 15.6 px below the Fig. 3.3 model's: the shirt's
  // top at row 96, the joint 0.15 h below it. The drawn elbow is 1.98 h from that shoulder
  // and 2.34 h from the model's, either side of the reach (1.25 x 1.75 h = 2.19 h), so the
  // tracked forearm stays only when the reach starts at the measured shoulder.
  const double h = 40;
  const index_t top = 96;
  const colour_forearm_options fo;
  const point2d model_shoulder = shoulder_for(head_box, arm_side::left, fo);
  const point2d shoulder(model_shoulder.x(), double(top) + 0.15 * h);
  const point2d elbow(222, 173), d = point2d(40, 25).normalized();
  const point2d tip = elbow + (1.4 + 0.35) * h * d;
  const double reach =
      forearm_tracker_options{}.reach_factor * (fo.upper_arm_length + 2 * fo.upper_arm_sigma) * h;
  REQUIRE((elbow - shoulder).norm() < reach - 5);
  REQUIRE((elbow - model_shoulder).norm() > reach + 5);
  image<rgb8> img = shirt_frame(top);
  fill_segment(img, shoulder, elbow, 16, shirt_c);
  fill_segment(img, elbow, tip, fo.forearm_width * h, skin_c);
  const auto second = [&](bool measure) {
    forearm_tracker_options o;
    o.measure_shoulder = measure;
    given_tracker t(o);
    t.policies().head.box = head_box;
    const auto first = t.track(img);
    REQUIRE(first.arms[0].state == arm_state::re_detecting);
    REQUIRE(first.arms[0].model == forearm_model::lateral);
    CHECK((first.arms[0].forearm.elbow - elbow).norm() < 8);
    return t.track(img).arms[0];
  };
  const auto measured = second(true);
  CHECK(measured.state == arm_state::tracking);
  CHECK((measured.forearm.elbow - elbow).norm() < 8);
  // From the model's shoulder the same elbow is out of reach: the arm is lost.
  CHECK(second(false).state == arm_state::lost);
}

TEST_CASE("forearm tracker: a forearm seen at half its length has its hand foreshortened too") {
  // A forearm reaching toward the camera: elbow to finger tips drawn at half the
  // unforeshortened (1.4 + 0.35) h, so the hand's centre is 0.35 h / 2 behind the tips.
  const double h = 40;
  const point2d d = (hand0 - elbow0).normalized();
  const point2d tip = elbow0 + 0.5 * (1.4 + 0.35) * h * d;
  const point2d hand = tip - 0.5 * 0.35 * h * d;
  image<rgb8> img = frame_with(elbow0, hand0, drawn::none);
  fill_segment(img, elbow0, tip, 0.3 * h, skin_c);
  const auto run = [&](double floor) {
    forearm_tracker_options o;
    o.hand_foreshortening = floor;
    forearm_tracker<forearm_tracker_policies<given_head>> t(o);
    t.policies().head.box = head_box;
    const auto r = t.track(img);
    REQUIRE(r.arms[0].state == arm_state::re_detecting);
    REQUIRE(r.arms[0].model == forearm_model::lateral);
    return r.arms[0].forearm.hand;
  };
  CHECK((run(0.5) - hand).norm() < 3);
  CHECK((run(1.0) - hand).norm() > 5);  // the hand a full 0.35 h behind the tips
}

TEST_CASE("forearm tracker: the pointing circle re-finds a hand that swung beyond the LM's reach") {
  // A sleeved arm (the hand alone is skin) tracked by the circle; in the next frame the hand
  // is 1.2 head heights away, beyond the 0.6 h circle's basin.
  const auto run = [&](bool reacquire) {
    forearm_tracker_options o;
    o.pointing_reacquire = reacquire;
    o.hold_hand = false;  // the lost arm waits for the re-detection
    forearm_tracker<forearm_tracker_policies<given_head>> t(o);
    t.policies().head.box = head_box;
    const auto first = t.track(sleeved_frame(elbow0, hand0));
    REQUIRE(first.arms[0].model == forearm_model::pointing);
    return t.track(sleeved_frame(swung_elbow, swung_hand)).arms[0];
  };
  const arm_result with = run(true);
  CHECK(with.state == arm_state::tracking);
  CHECK(with.model == forearm_model::pointing);
  REQUIRE((swung_hand - hand0).norm() > 1.2 * 40);
  CHECK((with.forearm.hand - swung_hand).norm() < 5);
  const arm_result without = run(false);  // the LM alone loses it; the throttle then waits
  CHECK(without.state == arm_state::lost);
  CHECK(without.lost_this_frame);
}

TEST_CASE("forearm tracker: a lost arm's hand is held by the circle while the re-detection waits") {
  // A sleeved arm (the hand alone is skin) found at frame 0, a blanked frame 1 (lost), then
  // the hand 1.2 head heights from where it was last: the detection may not run before
  // frame 5, so only the hold finds it.
  const auto run = [&](bool hold) {
    forearm_tracker_options o;
    o.hold_hand = hold;
    forearm_tracker<forearm_tracker_policies<given_head>> t(o);
    t.policies().head.box = head_box;
    const auto first = t.track(sleeved_frame(elbow0, hand0));
    REQUIRE(first.arms[0].model == forearm_model::pointing);
    const auto blank = t.track(frame_with(elbow0, hand0, drawn::none));
    CHECK(blank.arms[0].state == arm_state::lost);
    return t.track(sleeved_frame(swung_elbow, swung_hand)).arms[0];
  };
  const arm_result held = run(true);
  CHECK(held.state == arm_state::tracking);
  CHECK(held.model == forearm_model::pointing);
  CHECK(held.held);
  CHECK((held.forearm.hand - swung_hand).norm() < 5);
  const arm_result waiting = run(false);
  CHECK(waiting.state == arm_state::lost);  // the throttle: no detection before frame 5
  CHECK_FALSE(waiting.held);
}

TEST_CASE("forearm tracker: the lateral model's finger tips follow the hand's skin") {
  // The drawn forearm is longer than the detector's nearest length: the tip search puts
  // the hand within 4 px of the drawn hand centre (the detector's length steps are 8 px).
  given_tracker t;
  t.policies().head.box = head_box;
  const point2d hand_far = elbow0 + 1.1 * (hand0 - elbow0);
  const auto r = t.track(frame_with(elbow0, hand_far));
  REQUIRE(r.arms[0].state == arm_state::re_detecting);
  CHECK((r.arms[0].forearm.hand - hand_far).norm() < 4);
  forearm_tracker_options fixed;
  fixed.tip_reach = 0;
  forearm_tracker<forearm_tracker_policies<given_head>> plain(fixed);
  plain.policies().head.box = head_box;
  const auto q = plain.track(frame_with(elbow0, hand_far));
  CHECK((q.arms[0].forearm.hand - hand_far).norm() > 4);  // the length grid alone misses it
}

TEST_CASE("forearm tracker: a lateral model on a skin run shorter than a forearm is lost") {
  // Frame 0: the forearm detected along elbow0-hand0. Frame 1: only a patch of it, as long
  // as it is wide (0.3 h), is left at its centre (the rest hidden). The patch holds more
  // than loss_fullness of the lateral model and too little of the 3/4 model and the circle
  // to switch to them; the tip search finds a run along the axis shorter than the shortest
  // forearm it keeps ((0.3 + 0.35) h). short_run_loss loses the arm there; without it the
  // patch is tracked on as a forearm of that length.
  const double h = 40;
  const point2d centre = 0.5 * (elbow0 + hand0);
  const point2d d = (hand0 - elbow0).normalized();
  image<rgb8> patch = frame_with(elbow0, hand0, drawn::none);
  fill_segment(patch, centre - 0.15 * h * d, centre + 0.15 * h * d, 0.3 * h, skin_c);
  const auto run = [&](bool loss) {
    forearm_tracker_options o;
    o.short_run_loss = loss;
    o.hold_hand = false;
    given_tracker t = tracker_with(o);
    const auto first = t.track(frame_with(elbow0, hand0));
    REQUIRE(first.arms[0].state == arm_state::re_detecting);
    REQUIRE(first.arms[0].model == forearm_model::lateral);
    return t.track(patch).arms[0];
  };
  const arm_result lost = run(true);
  CHECK(lost.lost_this_frame);
  CHECK(lost.state == arm_state::lost);  // the throttle: no detection before frame 5
  const arm_result kept = run(false);
  CHECK_FALSE(kept.lost_this_frame);
  CHECK(kept.state == arm_state::tracking);
  CHECK(kept.model == forearm_model::lateral);
  CHECK(kept.placement.length == doctest::Approx((0.3 + 0.35) * h));
  CHECK((kept.placement.centre - centre).norm() < 0.3 * h);
}

TEST_CASE("forearm tracker: a held bent forearm keeps its elbow at the elbow end") {
  // The forearm folded back toward the shoulder: its hand lies nearer the shoulder than its
  // elbow does. Detected at frame 0, lost in a blanked frame 1, held in frame 2 along its
  // skin run: the run's ends are matched to the last forearm, not to the shoulder. With
  // tip_reach 0 (no tip search) the held model stays within the detector's lengths.
  const point2d elbow(226.6, 116.4), hand(216.6, 68.4);
  const point2d shoulder = shoulder_for(head_box, arm_side::left, colour_forearm_options{});
  REQUIRE((hand - shoulder).norm() < (elbow - shoulder).norm());
  const auto run = [&](double tip_reach) {
    forearm_tracker_options o;
    o.tip_reach = tip_reach;
    given_tracker t = tracker_with(o);
    const auto first = t.track(frame_with(elbow, hand));
    REQUIRE(first.arms[0].state == arm_state::re_detecting);
    REQUIRE(first.arms[0].model == forearm_model::lateral);
    CHECK(t.track(frame_with(elbow, hand, drawn::none)).arms[0].state == arm_state::lost);
    return t.track(frame_with(elbow, hand)).arms[0];
  };
  const arm_result held = run(0.8);
  REQUIRE(held.state == arm_state::tracking);
  CHECK(held.held);
  CHECK(held.model == forearm_model::lateral);
  CHECK((held.forearm.elbow - elbow).norm() < 8);
  CHECK((held.forearm.hand - hand).norm() < 8);
  const arm_result fixed = run(0);
  REQUIRE(fixed.held);
  const colour_forearm_options fo;
  CHECK(fixed.placement.length <= (fo.forearm_length_max + fo.hand_extent) * 40 + 1e-9);
  CHECK((fixed.forearm.elbow - elbow).norm() < 12);  // the run's end, not refined by a tip search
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
  o = {};
  o.tip_gap = 0;
  CHECK_THROWS_NAMING(forearm_tracker<>(o), "tip_gap");
  o = {};
  o.hand_fallback_min_skin = 2;
  CHECK_THROWS_NAMING(forearm_tracker<>(o), "hand_fallback_min_skin");
  o = {};
  o.midline_margin = -0.1;
  CHECK_THROWS_NAMING(forearm_tracker<>(o), "midline_margin");
  o.midline_margin = std::numeric_limits<double>::infinity();
  CHECK_THROWS_NAMING(forearm_tracker<>(o), "midline_margin");
  o.midline_margin = 100.5;
  CHECK_THROWS_NAMING(forearm_tracker<>(o), "midline_margin");
  o.midline_margin = 100;
  CHECK_NOTHROW(forearm_tracker<>{o});
  o = {};
  o.neck_mask = -1;
  CHECK_THROWS_NAMING(forearm_tracker<>(o), "neck_mask");
  o = {};
  o.rest_forearm_length = 0;
  CHECK_THROWS_NAMING(forearm_tracker<>(o), "rest_forearm_length");
  o = {};
  o.rest_upper_arm_length = 0;
  CHECK_THROWS_NAMING(forearm_tracker<>(o), "rest_upper_arm_length");
  o.rest_upper_arm_length = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_NAMING(forearm_tracker<>(o), "rest_upper_arm_length");
  o.rest_upper_arm_length = 10.5;
  CHECK_THROWS_NAMING(forearm_tracker<>(o), "rest_upper_arm_length");
  o.rest_upper_arm_length = 10;
  CHECK_NOTHROW(forearm_tracker<>{o});
  o = {};
  o.pointing_exit_run = 0;
  CHECK_THROWS_NAMING(forearm_tracker<>(o), "pointing_exit_run");
  o = {};
  o.tip_reach = -0.1;
  CHECK_THROWS_NAMING(forearm_tracker<>(o), "tip_reach");
  o.tip_reach = 6;
  CHECK_THROWS_NAMING(forearm_tracker<>(o), "tip_reach");
  o = {};
  o.tip_min_forearm = 0;
  CHECK_THROWS_NAMING(forearm_tracker<>(o), "tip_min_forearm");
  o.tip_min_forearm = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_NAMING(forearm_tracker<>(o), "tip_min_forearm");
  o = {};
  o.hand_fallback_fullness = -0.5;
  CHECK_THROWS_NAMING(forearm_tracker<>(o), "hand_fallback_fullness");
  o.hand_fallback_fullness = 1.5;
  CHECK_THROWS_NAMING(forearm_tracker<>(o), "hand_fallback_fullness");
  o = {};
  o.hand_foreshortening = 0;
  CHECK_THROWS_NAMING(forearm_tracker<>(o), "hand_foreshortening");
  o.hand_foreshortening = 1.5;
  CHECK_THROWS_NAMING(forearm_tracker<>(o), "hand_foreshortening");
  o = {};
  o.pointing_track_margin = 0;
  CHECK_THROWS_NAMING(forearm_tracker<>(o), "pointing_track_margin");
  o.pointing_track_margin = std::numeric_limits<double>::infinity();
  CHECK_THROWS_NAMING(forearm_tracker<>(o), "pointing_track_margin");
  o = {};
  o.sleeve.min_share = 2;
  CHECK_THROWS_NAMING(forearm_tracker<>(o), "min_share");
  given_tracker t;
  t.policies().head.box = head_box;
  CHECK_THROWS_NAMING(t.track(image<rgb8>()), "frame");
  (void)t.track(frame_with(elbow0, hand0));
  CHECK_THROWS_NAMING(t.track(image<rgb8>(100, 100)), "frame");  // another size
  static_assert(colour_head_source<given_head> && colour_head_source<skin_blob_head>);
  static_assert(!colour_head_source<colour_forearm_detector>);
}
