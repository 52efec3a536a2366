// The colour-photograph pose estimator (ch. 3-5): top-M on generated scenes of known pose,
// the appearance models and the head finder on generated images, bad input, no person.
#include <articulate/core/random.hpp>
#include <articulate/detect/colour_head_finder.hpp>
#include <articulate/detect/silhouette_head_finder.hpp>
#include <articulate/estimators/image_pose_estimator.hpp>
#include <articulate/imgproc/appearance_models.hpp>

#include "common/part_detector_text.hpp"
#include "test_support.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

using namespace articulate;

namespace {

double d(index_t v) { return static_cast<double>(v); }

constexpr rgb8 skin{220, 170, 140}, hair{40, 30, 25}, shirt{40, 90, 200}, sleeve{40, 90, 200};

struct scene2d {
  image<rgb8> img;
  std::array<point2d, joint_count> truth{};  // hand = the hand's centre
  double head_width = 0;
  rect head_box{};
};

void fill_segment(image<rgb8>& img, const point2d& a, const point2d& b, double width, rgb8 c) {
  const point2d d = b - a;
  const double len2 = std::max(1e-9, d.squaredNorm());
  for (index_t y = 0; y < img.rows(); ++y)
    for (index_t x = 0; x < img.cols(); ++x) {
      const point2d p(static_cast<double>(x), static_cast<double>(y));
      const double t = std::clamp((p - a).dot(d) / len2, 0.0, 1.0);
      if ((a + t * d - p).norm() <= width / 2) img(y, x) = c;
    }
}

// A figure facing the camera (subject's left = image right) in the Fig. 4.3 model's
// proportions, head `hw` pixels wide, on a noisy green-grey background.
scene2d make_scene(std::uint64_t seed, index_t w = 240, index_t h = 200, double hw = 22) {
  random_engine g(seed);
  scene2d s;
  s.img.resize(h, w);
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x) {
      const double n = uniform01(g);
      const auto v = static_cast<std::uint8_t>(110 + 40 * n);
      s.img(y, x) = rgb8{static_cast<std::uint8_t>(v - 30), v, static_cast<std::uint8_t>(v - 50)};
    }
  const double cx = 0.5 * static_cast<double>(w) + (uniform01(g) - 0.5) * 20.0;
  const double top = 0.12 * static_cast<double>(h);
  s.head_width = hw;
  const point2d head(cx, top), neck(cx, top + 1.55 * hw), pelvis(cx, top + 1.55 * hw + 4.2 * hw);
  const point2d sl = neck + point2d(1.1 * hw, 0.3 * hw), sr = neck + point2d(-1.1 * hw, 0.3 * hw);
  constexpr double deg = std::numbers::pi / 180.0;
  const double a_l = (15.0 + 60.0 * uniform01(g)) * deg, a_r = (15.0 + 60.0 * uniform01(g)) * deg;
  const point2d el = sl + 2.2 * hw * point2d(std::cos(a_l), std::sin(a_l));
  const point2d er = sr + 2.2 * hw * point2d(-std::cos(a_r), std::sin(a_r));
  const double f_l = (uniform01(g) * 300.0 - 60.0) * deg, f_r = (uniform01(g) * 300.0 - 60.0) * deg;
  const point2d hl = el + 2.0 * hw * point2d(std::cos(f_l), std::sin(f_l));
  const point2d hr = er + 2.0 * hw * point2d(-std::cos(f_r), std::sin(f_r));
  fill_segment(s.img, neck, pelvis, 2.3 * hw, shirt);
  fill_segment(s.img, neck, sl, 0.7 * hw, shirt);
  fill_segment(s.img, neck, sr, 0.7 * hw, shirt);
  fill_segment(s.img, sl, el, 0.75 * hw, sleeve);
  fill_segment(s.img, sr, er, 0.75 * hw, sleeve);
  fill_segment(s.img, el, hl, 0.55 * hw, skin);
  fill_segment(s.img, er, hr, 0.55 * hw, skin);
  // Head: a skin ellipse hw x 1.25 hw with a hair cap over its top third.
  const double hcx = cx, hcy = top + 0.625 * hw, rx = 0.5 * hw, ry = 0.625 * hw;
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x) {
      const double dx = (static_cast<double>(x) - hcx) / rx,
                   dy = (static_cast<double>(y) - hcy) / ry;
      if (dx * dx + dy * dy <= 1.0) s.img(y, x) = dy < -0.45 ? hair : skin;
    }
  s.head_box =
      rect{static_cast<index_t>(std::lround(cx - 0.5 * hw)), static_cast<index_t>(std::lround(top)),
           static_cast<index_t>(std::lround(hw)), static_cast<index_t>(std::lround(1.25 * hw))};
  s.truth = {head, neck, pelvis, sl, sr, el, er, hl, hr};
  return s;
}

constexpr std::array<joint, 6> arm_joints{joint::shoulder_l, joint::shoulder_r, joint::elbow_l,
                                          joint::elbow_r,    joint::hand_l,     joint::hand_r};

// Arm joints of the best of the first n candidates within 0.2 torso lengths.
int arm_hits_at_rank(const image_person& p, const scene2d& s, std::size_t n) {
  const double torso =
      (s.truth[index_of(joint::pelvis)] - s.truth[index_of(joint::lower_neck)]).norm();
  int best = 0;
  double best_err = 1e300;
  for (std::size_t k = 0; k < std::min(n, p.candidates.size()); ++k) {
    double err = 0;
    int hits = 0;
    for (joint j : arm_joints) {
      const double e = (p.candidates[k].joints[index_of(j)] - s.truth[index_of(j)]).norm() / torso;
      err += e;
      hits += e <= 0.2 ? 1 : 0;
    }
    if (err < best_err) {
      best_err = err;
      best = hits;
    }
  }
  return best;
}

// The estimator with fewer head hypotheses (the tests' scenes hold one person): faster.
image_pose_estimator_options quick_options() {
  image_pose_estimator_options o;
  o.heads.max_heads = 2;
  o.alternative_anchors = 1;
  return o;
}

// A head source with fixed hypotheses: decoys in the background listed first (higher
// scores), the true head last.
struct listed_heads {
  std::vector<detect::head_hypothesis> heads;
  [[nodiscard]] std::vector<detect::head_hypothesis> operator()(image_view<const rgb8>) const {
    return heads;
  }
  [[nodiscard]] std::vector<detect::head_hypothesis> refine_with_faces(
      std::vector<detect::head_hypothesis> h, const std::vector<rect>&) const {
    return h;
  }
};

listed_heads decoys_then(const rect& truth) {
  listed_heads l;
  for (const auto& [x, y] : std::array<std::pair<index_t, index_t>, 5>{
           {{4, 4}, {212, 4}, {4, 70}, {212, 70}, {108, 150}}})
    l.heads.push_back({rect{x, y, truth.width, truth.height}, 1.0, false});
  l.heads.push_back({truth, 0.9, false});
  return l;
}

}  // namespace

TEST_CASE("colour head finder: finds the generated head and nothing in a person-free image") {
  const detect::colour_head_finder finder;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const scene2d s = make_scene(seed);
    const auto heads = finder(s.img);
    REQUIRE(!heads.empty());
    const rect& b = heads.front().box;
    const double dx = (d(b.x) + 0.5 * d(b.width)) - (d(s.head_box.x) + 0.5 * d(s.head_box.width));
    const double dy = d(b.y) - d(s.head_box.y);
    INFO("seed ", seed, " box ", b.x, ",", b.y, " ", b.width, "x", b.height);
    CHECK(std::hypot(dx, dy) <= 0.35 * s.head_width);
    CHECK(std::abs(d(b.width) - s.head_width) <= 0.5 * s.head_width);
  }
  // Noise in greens and blues only: no skin, no hair colour.
  image<rgb8> empty_scene(120, 160);
  random_engine g(5);
  for (index_t i = 0; i < empty_scene.size(); ++i) {
    const auto v = static_cast<std::uint8_t>(120 + 100 * uniform01(g));
    empty_scene.data()[i] = rgb8{60, v, static_cast<std::uint8_t>(255 - v / 2)};
  }
  CHECK(finder(empty_scene).empty());
  const image_pose_estimator<> estimator;
  const auto r = estimator.estimate(empty_scene);
  CHECK(r.people.empty());
  CHECK(r.heads_found == 0);
}

TEST_CASE("appearance models: skin, clothing and background separate on a generated image") {
  const scene2d s = make_scene(2);
  const appearance_models m = learn_appearance_models(s.img, s.head_box);
  CHECK(m.skin_from_head);
  CHECK(m.head_skin_pixels > m.head_hair_pixels);
  CHECK(m.clothing_pixels > 100);
  CHECK(m.background_pixels > 100);
  const auto at = [&](const point2d& p) {
    return point2i(static_cast<index_t>(std::lround(p.x())),
                   static_cast<index_t>(std::lround(p.y())));
  };
  const point2i torso =
      at(0.5 * (s.truth[index_of(joint::lower_neck)] + s.truth[index_of(joint::pelvis)]));
  const point2i face = at(point2d(d(s.head_box.x) + 0.5 * d(s.head_box.width),
                                  d(s.head_box.y) + 0.7 * d(s.head_box.height)));
  const point2i bkg(3, s.img.rows() / 2);
  // -log(P_model / P_bkg): negative on the model's own colour, positive on the background.
  CHECK(m.clothing(torso.y(), torso.x()) < -1.0f);
  CHECK(m.clothing(bkg.y(), bkg.x()) > 1.0f);
  CHECK(m.skin(face.y(), face.x()) < -1.0f);
  CHECK(m.skin(bkg.y(), bkg.x()) > 0.0f);
  CHECK(m.head(face.y(), face.x()) < 0.0f);
  CHECK(m.limb(face.y(), face.x()) ==
        std::min(m.clothing(face.y(), face.x()), m.skin(face.y(), face.x())));
  CHECK_THROWS_NAMING(learn_appearance_models(image_view<const rgb8>(), s.head_box), "img");
  CHECK_THROWS_NAMING(learn_appearance_models(s.img, rect{0, 0, 0, 5}), "head");
  CHECK_THROWS_NAMING(learn_appearance_models(s.img, rect{5000, 5000, 10, 10}), "head");
  appearance_model_options bad;
  bad.rgb_bins = 1;
  CHECK_THROWS_NAMING(learn_appearance_models(s.img, s.head_box, bad), "rgb_bins");
}

TEST_CASE("image pose estimator: Rank 10 finds the arm joints of generated scenes of known pose") {
  const image_pose_estimator<> estimator(quick_options());
  int hits1 = 0, hits10 = 0, total = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const scene2d s = make_scene(seed);
    const auto r = estimator.estimate(s.img);
    REQUIRE(!r.people.empty());
    const image_person& p = r.people.front();
    CHECK(p.facing_camera);
    CHECK(p.candidates.size() <= 10);
    REQUIRE(!p.candidates.empty());
    for (std::size_t k = 1; k < p.candidates.size(); ++k)
      CHECK(std::isfinite(p.candidates[k].score));
    hits1 += arm_hits_at_rank(p, s, 1);
    hits10 += arm_hits_at_rank(p, s, 10);
    total += static_cast<int>(arm_joints.size());
  }
  INFO("Rank 1 ", hits1, "/", total, ", Rank 10 ", hits10, "/", total);
  CHECK(hits10 >= (9 * total) / 10);
  CHECK(hits10 >= hits1);
}

TEST_CASE("image pose estimator: a mirrored scene and a scaled scene find the head alike") {
  image_pose_estimator_options o = quick_options();
  o.heads.max_heads = 1;
  o.alternative_anchors = 0;
  const image_pose_estimator<> estimator(o);
  const scene2d s = make_scene(4);
  image<rgb8> mirrored(s.img.rows(), s.img.cols());
  for (index_t y = 0; y < s.img.rows(); ++y)
    for (index_t x = 0; x < s.img.cols(); ++x) mirrored(y, x) = s.img(y, s.img.cols() - 1 - x);
  const auto a = estimator.estimate(s.img), b = estimator.estimate(mirrored);
  REQUIRE(!a.people.empty());
  REQUIRE(!b.people.empty());
  // Same head width either way (the finder's grid is not symmetric, so positions may differ
  // by a grid step, but both find one person).
  CHECK(std::abs(a.people.front().head.box.width - b.people.front().head.box.width) <=
        a.people.front().head.box.width / 3);
  // Twice the size: the head is found about twice as wide.
  const scene2d big = make_scene(4, 480, 400, 44);
  const auto c = estimator.estimate(big.img);
  REQUIRE(!c.people.empty());
  CHECK(c.people.front().head.box.width >= (3 * a.people.front().head.box.width) / 2);
}

TEST_CASE("image pose estimator: bad input gives a clear error") {
  const image_pose_estimator<> estimator;
  CHECK_THROWS_NAMING(estimator.estimate(image_view<const rgb8>()), "img");
  image<rgb8> one(1, 1);
  one(0, 0) = skin;
  CHECK_THROWS_NAMING(estimator.estimate(one), "img");
  image_pose_estimator_options o;
  o.top_m = 0;
  CHECK_THROWS_NAMING(image_pose_estimator<>(o), "top_m");
  o = {};
  o.heads.min_head = 2;
  CHECK_THROWS_NAMING(image_pose_estimator<>(o), "min_head");
  o = {};
  o.sigma_heads = std::nan("");
  CHECK_THROWS_NAMING(image_pose_estimator<>(o), "sigma_heads");
  colour_cost_weights w;
  w.edge_band = 1.5;
  CHECK_THROWS_NAMING(colour_region_costs(w), "edge_band");
  const weighted_rectangle_cost none({});
  CHECK(none(point2i(1, 2), point2i(5, 9), 3.0f) == 0.0f);
}

TEST_CASE("weighted rectangle cost: the bound fast paths equal the direct sum of its terms") {
  image<float> a(40, 50), b(40, 50);
  random_engine g(3);
  for (index_t i = 0; i < a.size(); ++i) {
    const double u = uniform01(g);
    a.data()[i] = static_cast<float>(2.0 * u - 1.0);
    b.data()[i] = static_cast<float>(u * u);
  }
  const search::rectangle_colour_cost ca(a), cb(b);
  const weighted_rectangle_cost c({{ca, 1.0, 1.5f}, {ca, 2.0, -0.5f}, {cb, 1.25, 2.0f}});
  const std::vector<point2i> offsets{{6, 0}, {0, 9}, {-5, 7}, {4, -4}};
  const auto bound = c.bind(offsets, 4.0f);
  std::vector<float> block(8 * offsets.size()), row(8);
  bound.score_block(point2i(10, 12), 8, block.data(), static_cast<std::ptrdiff_t>(offsets.size()));
  for (std::size_t l = 0; l < offsets.size(); ++l) {
    bound.score_row(l, point2i(10, 12), 8, row.data(), 1);
    for (index_t k = 0; k < 8; ++k) {
      const point2i p(10 + k, 12);
      // The oracle: each term's own rectangle sum, weighted.
      const float direct = 1.5f * ca(p, point2i(p + offsets[l]), 4.0f) -
                           0.5f * ca(p, point2i(p + offsets[l]), 8.0f) +
                           2.0f * cb(p, point2i(p + offsets[l]), 5.0f);
      CHECK(c(p, point2i(p + offsets[l]), 4.0f) == doctest::Approx(direct).epsilon(1e-5));
      CHECK(bound(p, l) == doctest::Approx(direct).epsilon(1e-4));
      CHECK(row[static_cast<std::size_t>(k)] == doctest::Approx(direct).epsilon(1e-4));
      CHECK(block[static_cast<std::size_t>(k) * offsets.size() + l] ==
            doctest::Approx(direct).epsilon(1e-4));
    }
  }
}

TEST_CASE("resize_box: averages the source pixels of each target pixel; bad sizes are named") {
  image<rgb8> img(4, 6);
  for (index_t y = 0; y < 4; ++y)
    for (index_t x = 0; x < 6; ++x)
      img(y, x) = rgb8{static_cast<std::uint8_t>(10 * x), static_cast<std::uint8_t>(40 * y),
                       static_cast<std::uint8_t>(x + y)};
  const image<rgb8> half = resize_box(img, 3, 2);
  REQUIRE(half.cols() == 3);
  REQUIRE(half.rows() == 2);
  for (index_t y = 0; y < 2; ++y)
    for (index_t x = 0; x < 3; ++x) {
      // The oracle: the mean of the 2x2 block, rounded to nearest.
      int r = 0, gr = 0, b = 0;
      for (index_t v = 2 * y; v < 2 * y + 2; ++v)
        for (index_t u = 2 * x; u < 2 * x + 2; ++u) {
          r += img(v, u).r;
          gr += img(v, u).g;
          b += img(v, u).b;
        }
      CHECK(half(y, x).r == (r + 2) / 4);
      CHECK(half(y, x).g == (gr + 2) / 4);
      CHECK(half(y, x).b == (b + 2) / 4);
    }
  const image<rgb8> same = resize_box(img, 6, 4);
  for (index_t y = 0; y < 4; ++y)
    for (index_t x = 0; x < 6; ++x) {
      CHECK(same(y, x).r == img(y, x).r);
      CHECK(same(y, x).g == img(y, x).g);
      CHECK(same(y, x).b == img(y, x).b);
    }
  CHECK_THROWS_WITH_AS((void)resize_box(img, 0, 2), doctest::Contains("w"),
                       articulate::invalid_argument);
  CHECK_THROWS_WITH_AS((void)resize_box(img, 3, 5), doctest::Contains("h"),
                       articulate::invalid_argument);
  CHECK_THROWS_WITH_AS((void)resize_box(image<rgb8>(), 1, 1), doctest::Contains("img"),
                       articulate::invalid_argument);
}

TEST_CASE("image pose estimator: bad search_head_width and crop_margin are named") {
  image_pose_estimator_options o;
  o.search_head_width = 4;
  CHECK_THROWS_WITH_AS(o.validate(), doctest::Contains("search_head_width"),
                       articulate::invalid_argument);
  o = {};
  o.crop_margin = 0.5;
  CHECK_THROWS_WITH_AS(o.validate(), doctest::Contains("crop_margin"),
                       articulate::invalid_argument);
}

TEST_CASE("image pose policies: bad cache, cost and detector arguments are named") {
  CHECK_THROWS_NAMING(limb_template_cache(0), "capacity");
  limb_template_cache one(1);
  const std::vector<point2i> offsets{{6, 0}, {0, 9}};
  const auto a = one.get(offsets, 4.0f);
  const auto b = one.get(offsets, 5.0f);  // evicts the first set
  CHECK(b != a);
  CHECK(one.get(offsets, 5.0f) == b);

  image<float> img(20, 20);
  img.fill(1.0f);
  const search::rectangle_colour_cost ca(img);
  const weighted_rectangle_cost c({{ca, 1.0, 1.5f}});
  const point2i p(5, 5), q(5, 12);
  CHECK(c.scaled(2.0f)(p, q, 3.0f) == doctest::Approx(2.0 * c(p, q, 3.0f)));
  CHECK_THROWS_NAMING(c.scaled(std::numeric_limits<float>::quiet_NaN()), "factor");
  CHECK_THROWS_NAMING(c.scaled(std::numeric_limits<float>::infinity()), "factor");

  part_detector det;
  det.pair = upper_body_pair(joint::elbow_l);
  CHECK_THROWS_NAMING(learned_rectangle_cost(c, {}, &det, {}, 1.0f), "maps");
  CHECK_THROWS_NAMING(
      learned_rectangle_cost(c, {}, nullptr, {}, std::numeric_limits<float>::quiet_NaN()),
      "weight");
  CHECK(learned_rectangle_cost(c)(p, q, 3.0f) == doctest::Approx(c(p, q, 3.0f)));

  CHECK_NOTHROW((void)learned_colour_costs(std::vector<part_detector>{det}));
  CHECK_THROWS_NAMING(learned_colour_costs(std::vector<part_detector>{det, det}), "detectors");

  learned_cost_weights w;
  for (const double bad : {-0.1, 100.5, std::numeric_limits<double>::quiet_NaN()}) {
    w = {};
    w.learned = bad;
    CHECK_THROWS_NAMING(w.validate(), "learned");
    CHECK_THROWS_NAMING(learned_colour_costs({}, w), "learned");
  }
  for (const double bad : {-0.1, 10.5, std::numeric_limits<double>::infinity()}) {
    w = {};
    w.colour = bad;
    CHECK_THROWS_NAMING(w.validate(), "colour");
  }
}

TEST_CASE("image pose estimator's detector file: a file over the size limit is refused unread") {
  const auto dir = std::filesystem::temp_directory_path() / "articulate_test_image_pose_size";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "detectors.txt").string();
  io::part_detector_file f;
  f.detectors.push_back(part_detector{});
  f.detectors[0].pair = upper_body_pair(joint::elbow_l);
  io::save_part_detectors(path, f);
  const auto size = std::filesystem::file_size(path);
  // The oracle: the file round-trips at a limit of its own size, and one byte less refuses it.
  CHECK(io::load_part_detectors(path, size).detectors == f.detectors);
  const std::string refused = path + "': " + std::to_string(size) + " bytes";
  CHECK_THROWS_WITH_AS((void)io::load_part_detectors(path, size - 1),
                       doctest::Contains(refused.c_str()), std::runtime_error);
  CHECK(io::load_part_detectors(path).head_width == f.head_width);  // default limit: 64 MiB
  CHECK(io::max_text_model_bytes == std::uintmax_t{64} << 20);
  std::filesystem::remove_all(dir);
}

TEST_CASE(
    "learned colour costs: the learned term follows the reference head width and is "
    "dropped at another pixel scale than the training's") {
  image<rgb8> img(30, 40);
  for (index_t y = 0; y < 30; ++y)
    for (index_t x = 0; x < 40; ++x) img(y, x) = x < 20 ? rgb8{200, 40, 40} : rgb8{90, 90, 90};
  appearance_models m;
  for (image<float>* c : {&m.skin, &m.head, &m.clothing, &m.limb})
    *c = image<float>::Constant(30, 40, -0.5f);
  // A detector whose H is 2 everywhere: one weak hypothesis with equal outputs.
  part_detector det;
  det.pair = upper_body_pair(joint::elbow_l);
  pose_feature pf;
  pf.kind = static_cast<pose_feature_kind>(0);
  pf.point = point2d(0.0, 0.5);
  pf.point2 = point2d(0.0, 1.0);
  pf.threshold = 4.0;
  pf.radius = 1.0;
  det.features.push_back(pf);
  det.model.feature_count = 1;
  weak_hypothesis h;
  h.feature = 0;
  h.thresholds = {0.5f};
  h.outputs = {2.0, 2.0};
  det.model.weak.push_back(h);
  const point2i p(10, 8), q(14, 22);
  const index_t c = search::upper_body_index(joint::elbow_l);
  const double area = upper_body_limb_area(joint::elbow_l);
  const learned_colour_costs none;
  for (const double ref : {36.0, 20.0}) {
    learned_cost_weights w;
    w.learned = 0.01;
    w.reference_head_width = ref;
    const learned_colour_costs with({det}, w);
    const double s = 16.0 / ref;
    CHECK(with(img, m, 16.0)(c, p, q, 6.0f) ==
          doctest::Approx(none(img, m, 16.0)(c, p, q, 6.0f) - 0.01 * area * s * s * 2.0)
              .epsilon(1e-5));
    // 10 px heads are searched at their own resolution: colour costs alone.
    CHECK(with(img, m, 10.0)(c, p, q, 6.0f) == none(img, m, 10.0)(c, p, q, 6.0f));
  }
  learned_cost_weights w;
  w.learned = 0.01;
  w.training_head_width = 10.0;
  const double s = 10.0 / w.reference_head_width;
  CHECK(
      learned_colour_costs({det}, w)(img, m, 10.0)(c, p, q, 6.0f) ==
      doctest::Approx(none(img, m, 10.0)(c, p, q, 6.0f) - 0.01 * area * s * s * 2.0).epsilon(1e-5));
  for (const double bad : {0.5, 2000.0, std::numeric_limits<double>::quiet_NaN()}) {
    w = {};
    w.reference_head_width = bad;
    CHECK_THROWS_NAMING(w.validate(), "reference_head_width");
    w = {};
    w.training_head_width = bad;
    CHECK_THROWS_NAMING(w.validate(), "training_head_width");
  }
}

TEST_CASE("image pose estimator: the coarse pre-ranking keeps the true head behind decoys") {
  // Six hypotheses, the true head last: with searched_heads = 2 only two are searched
  // fully, so keeping the finder's first two would lose the person. Oracle: the selection
  // by brute force from the public per-head searches: every head's coarse confidence
  // (estimate_person at prerank_head_width, one candidate, prerank_grid_step), the two
  // best fully searched, the more confident of those the first person.
  image_pose_estimator_options o;
  o.searched_heads = 2;
  o.alternative_anchors = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const scene2d s = make_scene(seed);
    const listed_heads heads = decoys_then(s.head_box);
    const image_pose_estimator<no_face_source, listed_heads> coarse(o, {}, heads, {});
    const auto a = coarse.estimate(s.img);
    const std::vector<detect::head_hypothesis> listed = heads(s.img);
    std::vector<std::pair<double, std::size_t>> by_coarse;
    for (std::size_t i = 0; i < listed.size(); ++i) {
      const image_person p =
          coarse.estimate_person(s.img, listed[i], o.prerank_head_width, 1, o.prerank_grid_step);
      by_coarse.emplace_back(
          p.candidates.empty() ? -std::numeric_limits<double>::infinity() : p.confidence, i);
    }
    std::stable_sort(by_coarse.begin(), by_coarse.end(),
                     [](const auto& x, const auto& y) { return x.first > y.first; });
    image_person best;
    best.confidence = -std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < 2; ++k) {
      image_person p = coarse.estimate_person(s.img, listed[by_coarse[k].second]);
      if (!p.candidates.empty() && p.confidence > best.confidence) best = std::move(p);
    }
    REQUIRE(!a.people.empty());
    REQUIRE(!best.candidates.empty());
    INFO("seed ", seed);
    CHECK(a.heads_found == 6);
    CHECK(a.people.front().head.box == best.head.box);
    CHECK(a.people.front().head.box == s.head_box);
    CHECK(a.people.front().candidates.front().score ==
          doctest::Approx(best.candidates.front().score));
    CHECK(arm_hits_at_rank(a.people.front(), s, 10) >= 4);
  }
}

TEST_CASE("image pose estimator: bad pre-ranking options and search arguments are named") {
  image_pose_estimator_options o;
  o.searched_heads = 0;
  CHECK_THROWS_WITH_AS(o.validate(), doctest::Contains("searched_heads"),
                       articulate::invalid_argument);
  o = {};
  o.prerank_head_width = 2;
  CHECK_THROWS_WITH_AS(o.validate(), doctest::Contains("prerank_head_width"),
                       articulate::invalid_argument);
  o = {};
  o.prerank_grid_step = 0;
  CHECK_THROWS_WITH_AS(o.validate(), doctest::Contains("prerank_grid_step"),
                       articulate::invalid_argument);
  const image_pose_estimator<> estimator;
  const scene2d s = make_scene(1);
  const detect::head_hypothesis head{s.head_box, 1.0, false};
  CHECK_THROWS_NAMING(estimator.estimate_person(s.img, head, std::nan(""), 1), "search_width");
  CHECK_THROWS_NAMING(estimator.estimate_person(s.img, head, 16.0, 0), "m");
  CHECK_THROWS_NAMING(estimator.estimate_person(s.img, head, 16.0, 1, 0), "min_step");
  CHECK_THROWS_NAMING(estimator.estimate_person_at(s.img, head, 0), "count");
  CHECK_THROWS_NAMING(estimator.estimate_person_at(s.img, head, 1, 65), "min_step");
}

TEST_CASE("image pose estimator: the silhouette head source takes the estimator's options") {
  // Oracle: the finder built by hand from the same options gives the same heads, and the
  // estimator's result is that of the listed heads.
  image_pose_estimator_options o;
  o.heads.max_heads = 5;
  o.silhouette.silhouette_heads = 2;
  o.silhouette.max_heads = 6;
  const image_pose_estimator<no_face_source, detect::silhouette_head_finder> est(o);
  CHECK(est.head_finder().options().colour.max_heads == 5);
  CHECK(est.head_finder().options().silhouette_heads == 2);
  detect::silhouette_head_options so = o.silhouette;
  so.colour = o.heads;
  const detect::silhouette_head_finder by_hand(so);
  const scene2d s = make_scene(2);
  const auto a = est.head_finder()(s.img), b = by_hand(s.img);
  REQUIRE(a.size() == b.size());
  for (std::size_t i = 0; i < a.size(); ++i) CHECK(a[i].box == b[i].box);
  listed_heads l;
  l.heads = by_hand.refine_with_faces(b, {});
  const auto r = est.estimate(s.img);
  const auto q = image_pose_estimator<no_face_source, listed_heads>(o, {}, l, {}).estimate(s.img);
  REQUIRE(!r.people.empty());  // the scene has a person
  REQUIRE(r.people.size() == q.people.size());
  CHECK(r.heads_found == q.heads_found);
  // The scene gives 5 colour heads and more silhouette heads: the silhouette finder's
  // max_heads (6) bounds the list, not the colour finder's (5).
  CHECK(r.heads_found <= 6);
  CHECK(r.heads_found > 5);
  CHECK(r.people.front().head.box == q.people.front().head.box);
  o.silhouette.cross_overlap = 2;
  CHECK_THROWS_NAMING(o.validate(), "cross_overlap");
}
