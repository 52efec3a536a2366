// The silhouette head finder (detect/silhouette_head_finder.hpp): its box score against a
// direct per-pixel computation, a head the colour classes miss found by its contrast with
// the background, the colour finder's heads when no silhouette head is asked for, steps 2-3
// on two people against the written-out rules, the reduction against the same scene at
// half the size, and bad options.
#include <articulate/core/random.hpp>
#include <articulate/detect/colour_head_finder.hpp>
#include <articulate/detect/silhouette_head_finder.hpp>

#include "test_support.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

using namespace articulate;
using namespace articulate::detect;

namespace {

double d(index_t v) { return static_cast<double>(v); }

// Mean colour and summed channel variance of the pixels (x, y) of `img` in the given
// boxes (clipped), by direct summation.
struct region_stats {
  double n = 0, r = 0, g = 0, b = 0, var = 0;
};
region_stats direct_stats(const image<rgb8>& img, const std::vector<rect>& boxes) {
  region_stats s;
  double sq = 0;
  for (const rect& bx : boxes)
    for (index_t y = bx.y; y < bx.bottom(); ++y)
      for (index_t x = bx.x; x < bx.right(); ++x) {
        if (x < 0 || y < 0 || x >= img.cols() || y >= img.rows()) continue;
        const rgb8 c = img(y, x);
        s.n += 1;
        s.r += c.r;
        s.g += c.g;
        s.b += c.b;
        sq += static_cast<double>(c.r) * c.r + static_cast<double>(c.g) * c.g +
              static_cast<double>(c.b) * c.b;
      }
  if (s.n > 0) {
    s.r /= s.n;
    s.g /= s.n;
    s.b /= s.n;
    s.var = std::max(0.0, sq / s.n - (s.r * s.r + s.g * s.g + s.b * s.b));
  }
  return s;
}
double direct_contrast(const region_stats& p, const region_stats& q) {
  if (p.n < 1 || q.n < 1) return 0.0;
  const double d =
      std::sqrt((p.r - q.r) * (p.r - q.r) + (p.g - q.g) * (p.g - q.g) + (p.b - q.b) * (p.b - q.b));
  return d / (std::sqrt(p.var) + std::sqrt(q.var) + 10.0);
}

// A grey wall with a head of `head` colour (an ellipse) on a wider body of `body` colour.
image<rgb8> person_on_wall(rgb8 head, rgb8 body, const rect& box, std::uint64_t seed,
                           index_t rows = 160, index_t cols = 200) {
  random_engine g = make_stream(seed, 0);
  image<rgb8> img(rows, cols);
  for (index_t y = 0; y < img.rows(); ++y)
    for (index_t x = 0; x < img.cols(); ++x) {
      const double n = uniform(g, -6.0, 6.0);
      const auto v = static_cast<std::uint8_t>(std::lround(170.0 + n));
      img(y, x) = rgb8{v, v, static_cast<std::uint8_t>(v - 10)};
    }
  const double cx = d(box.x) + 0.5 * d(box.width), cy = d(box.y) + 0.5 * d(box.height);
  for (index_t y = box.y; y < box.bottom(); ++y)
    for (index_t x = box.x; x < box.right(); ++x) {
      const double dx = (d(x) + 0.5 - cx) / (0.5 * d(box.width));
      const double dy = (d(y) + 0.5 - cy) / (0.5 * d(box.height));
      if (dx * dx + dy * dy <= 1.0) img(y, x) = head;
    }
  const index_t neck = box.bottom();
  for (index_t y = neck; y < img.rows(); ++y)
    for (index_t x = box.x - box.width; x < box.right() + box.width; ++x)
      if (y >= neck + box.height / 6 || std::abs(d(x) + 0.5 - cx) < 0.25 * d(box.width))
        img(y, x) = body;
  return img;
}

bool near_box(const rect& found, const rect& truth) {
  const double dx = (d(found.x) + 0.5 * d(found.width)) - (d(truth.x) + 0.5 * d(truth.width));
  const double dy = (d(found.y) + 0.5 * d(found.height)) - (d(truth.y) + 0.5 * d(truth.height));
  const double ratio = d(found.width) / d(truth.width);
  return std::hypot(dx, dy) <= 0.5 * d(truth.width) && ratio >= 1 / 1.5 && ratio <= 1.5;
}

}  // namespace

TEST_CASE("silhouette head finder: the box score equals the direct per-pixel computation") {
  random_engine g = make_stream(7, 0);
  image<rgb8> img(37, 45);
  for (index_t y = 0; y < img.rows(); ++y)
    for (index_t x = 0; x < img.cols(); ++x) {
      const auto r = static_cast<std::uint8_t>(uniform_index(g, 256));
      const auto gg = static_cast<std::uint8_t>(uniform_index(g, 256));
      const auto b = static_cast<std::uint8_t>(uniform_index(g, 256));
      img(y, x) = rgb8{r, gg, b};
    }
  const colour_moments m(img);
  // Boxes inside, across the border and outside the image.
  for (const rect& bx : {rect{10, 8, 12, 15}, rect{-3, 2, 10, 13}, rect{30, 20, 16, 20},
                         rect{0, 0, 20, 25}, rect{60, 60, 10, 13}}) {
    const index_t bw = bx.width, bh = bx.height, side = std::max<index_t>(1, bw / 2);
    const index_t cx = bx.x + bw / 2;
    const region_stats head = direct_stats(
        img, {rect{bx.x + bw / 10, bx.y + bh / 10, bw - 2 * (bw / 10), bh - 2 * (bh / 10)}});
    const region_stats around =
        direct_stats(img, {rect{bx.x - side, bx.y, side, bh}, rect{bx.x + bw, bx.y, side, bh},
                           rect{bx.x - side, bx.y - bh / 3, bw + 2 * side, bh / 3}});
    const index_t s0 = bx.y + bh + (3 * bh) / 20, s1 = bx.y + bh + (13 * bh) / 20;
    const region_stats shoulders =
        direct_stats(img, {rect{cx - (11 * bw) / 10, s0, 2 * ((11 * bw) / 10), s1 - s0}});
    const double hc = std::min(2.0, direct_contrast(head, around));
    const double expected = hc + 0.5 * std::min(2.0, direct_contrast(shoulders, around));
    const silhouette_score s = silhouette_head_finder::score_box(m, bx);
    INFO("box ", bx.x, ",", bx.y, " ", bx.width);
    CHECK(s.head_contrast == doctest::Approx(hc).epsilon(1e-9));
    CHECK(s.score == doctest::Approx(expected).epsilon(1e-9));
  }
}

TEST_CASE("silhouette head finder: a head the colour classes miss is found by its contrast") {
  // A green-grey head (neither skin nor hair) on a blue body, on a grey wall.
  const rect truth{84, 30, 24, 30};
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const image<rgb8> img = person_on_wall(rgb8{110, 140, 100}, rgb8{40, 60, 170}, truth, seed);
    const colour_head_finder colour;
    const auto by_colour = colour(img);
    CHECK(std::none_of(by_colour.begin(), by_colour.end(),
                       [&](const head_hypothesis& h) { return near_box(h.box, truth); }));
    const silhouette_head_finder finder;
    const auto alone = finder.silhouette_heads(img);
    REQUIRE(!alone.empty());
    INFO("seed ", seed, " best ", alone.front().box.x, ",", alone.front().box.y, " ",
         alone.front().box.width);
    CHECK(near_box(alone.front().box, truth));
    const auto joined = finder(img);
    CHECK(std::any_of(joined.begin(), joined.end(),
                      [&](const head_hypothesis& h) { return near_box(h.box, truth); }));
  }
  // At 3x (a 480x600 image, reduced by 2 for the search): the box in full-resolution pixels.
  const rect big{3 * truth.x, 3 * truth.y, 3 * truth.width, 3 * truth.height};
  const image<rgb8> large =
      person_on_wall(rgb8{110, 140, 100}, rgb8{40, 60, 170}, big, 5, 480, 600);
  const auto found = silhouette_head_finder{}.silhouette_heads(large);
  REQUIRE(!found.empty());
  INFO("best ", found.front().box.x, ",", found.front().box.y, " ", found.front().box.width);
  CHECK(near_box(found.front().box, big));
  // A uniform image has no contrast: no silhouette head.
  const image<rgb8> flat = image<rgb8>::Constant(100, 120, rgb8{120, 130, 140});
  CHECK(silhouette_head_finder{}.silhouette_heads(flat).empty());
}

TEST_CASE("silhouette head finder: without silhouette heads it returns the colour finder's") {
  const rect truth{84, 30, 24, 30};
  const image<rgb8> img = person_on_wall(rgb8{220, 170, 140}, rgb8{40, 60, 170}, truth, 4);
  silhouette_head_options o;
  o.silhouette_heads = 0;
  o.colour.max_heads = 5;
  o.max_heads = 5;
  const auto joined = silhouette_head_finder(o)(img);
  const auto colour = colour_head_finder(o.colour)(img);
  REQUIRE(!colour.empty());
  REQUIRE(joined.size() == colour.size());
  for (std::size_t i = 0; i < colour.size(); ++i) {
    CHECK(joined[i].box == colour[i].box);
    CHECK(joined[i].score == colour[i].score);
  }
  // With silhouette heads, at most silhouette_heads of them and max_heads in all, and the
  // colour finder's best first.
  o.silhouette_heads = 2;
  const auto both = silhouette_head_finder(o)(img);
  CHECK(both.size() <= 5);
  CHECK(both.front().box == colour.front().box);
  std::size_t from_colour = 0;
  for (const auto& h : both)
    for (const auto& c : colour)
      if (h.box == c.box && h.score == c.score) ++from_colour;
  CHECK(both.size() - from_colour <= 2);
}

TEST_CASE("silhouette head finder: bad options and an empty image are named") {
  const auto bad = [](auto set, const char* name) {
    silhouette_head_options o;
    set(o);
    CHECK_THROWS_NAMING(o.validate(), name);
    CHECK_THROWS_NAMING(silhouette_head_finder{o}, name);
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  bad([](silhouette_head_options& o) { o.max_heads = 0; }, "max_heads");
  bad([](silhouette_head_options& o) { o.silhouette_heads = -1; }, "silhouette_heads");
  bad([](silhouette_head_options& o) { o.min_head = 3; }, "min_head");
  bad([](silhouette_head_options& o) { o.work_side = 15; }, "work_side");
  bad([&](silhouette_head_options& o) { o.max_head_fraction = nan; }, "max_head_fraction");
  bad([](silhouette_head_options& o) { o.scale_step = 1.0; }, "scale_step");
  bad([](silhouette_head_options& o) { o.min_contrast = 2.5; }, "min_contrast");
  bad([](silhouette_head_options& o) { o.min_score = -1; }, "min_score");
  bad([](silhouette_head_options& o) { o.max_overlap = 1.5; }, "max_overlap");
  bad([](silhouette_head_options& o) { o.cross_overlap = -0.1; }, "cross_overlap");
  bad([](silhouette_head_options& o) { o.silhouette_weight = 11; }, "silhouette_weight");
  bad([](silhouette_head_options& o) { o.colour.max_heads = 0; }, "max_heads");
  const image<rgb8> empty;
  CHECK_THROWS_NAMING(silhouette_head_finder{}(empty), "img");
  CHECK_THROWS_NAMING(silhouette_head_finder{}.silhouette_heads(empty), "img");
  CHECK_THROWS_NAMING(colour_moments{empty}, "img");
}

namespace {

// Two people on a grey wall, skin-coloured heads (one with dark hair) on differently
// coloured bodies: heads for both finders.
image<rgb8> two_people(std::uint64_t seed) {
  const rect left{60, 40, 24, 30}, right{220, 36, 26, 32};
  image<rgb8> img = person_on_wall(rgb8{220, 170, 140}, rgb8{40, 60, 170}, left, seed, 170, 320);
  const image<rgb8> other =
      person_on_wall(rgb8{190, 140, 110}, rgb8{150, 50, 40}, right, seed + 1, 170, 320);
  for (index_t y = 0; y < img.rows(); ++y)
    for (index_t x = 160; x < img.cols(); ++x) img(y, x) = other(y, x);
  for (index_t y = left.y; y < left.y + left.height / 4; ++y)  // hair over the forehead
    for (index_t x = left.x + 3; x < left.right() - 3; ++x) img(y, x) = rgb8{30, 25, 20};
  return img;
}

// Step 3 written out: the colour heads and the weighted silhouette heads taken in turn,
// each skipped when it overlaps one taken by more than cross_overlap.
std::vector<head_hypothesis> interleaved(const std::vector<head_hypothesis>& colour,
                                         std::vector<head_hypothesis> shape,
                                         const silhouette_head_options& o) {
  for (auto& s : shape) s.score *= o.silhouette_weight;
  std::vector<head_hypothesis> out;
  const auto fits = [&](const head_hypothesis& c) {
    return std::all_of(out.begin(), out.end(), [&](const head_hypothesis& k) {
      return overlap_of_smaller(c.box, k.box) <= o.cross_overlap;
    });
  };
  std::size_t ci = 0, si = 0;
  index_t shapes = 0;
  const auto full = [&] { return static_cast<index_t>(out.size()) >= o.max_heads; };
  while (!full() && (ci < colour.size() || (si < shape.size() && shapes < o.silhouette_heads))) {
    for (; !full() && ci < colour.size(); ++ci)
      if (fits(colour[ci])) {
        out.push_back(colour[ci++]);
        break;
      }
    for (; !full() && shapes < o.silhouette_heads && si < shape.size(); ++si)
      if (fits(shape[si])) {
        out.push_back(shape[si++]);
        ++shapes;
        break;
      }
  }
  return out;
}

bool same_head(const head_hypothesis& a, const head_hypothesis& b) {
  return a.box == b.box && a.score == doctest::Approx(b.score).epsilon(1e-12);
}

}  // namespace

TEST_CASE("silhouette head finder: steps 2-3 on two people (order, cap, overlap, weight)") {
  const image<rgb8> img = two_people(11);
  silhouette_head_options o;
  o.silhouette_heads = 1;
  o.silhouette_weight = 0.7;
  const silhouette_head_finder base(o);
  const auto C = colour_head_finder(o.colour)(img);
  const auto S = base.silhouette_heads(img);
  REQUIRE(C.size() >= 2);
  REQUIRE(S.size() >= 2);
  // Step 2: no two silhouette heads overlap by more than max_overlap, best first.
  for (std::size_t i = 0; i < S.size(); ++i) {
    if (i > 0) CHECK(S[i - 1].score >= S[i].score);
    for (std::size_t j = i + 1; j < S.size(); ++j)
      CHECK(overlap_of_smaller(S[i].box, S[j].box) <= o.max_overlap);
  }
  // Step 2's thresholds: every kept box has its step-1 score and head contrast >= min_contrast
  // (with min_score 0 only the contrast test keeps the background boxes out).
  silhouette_head_options low = o;
  low.min_score = 0;
  low.max_heads = 40;
  const colour_moments m(img);
  const auto kept = silhouette_head_finder(low).silhouette_heads(img);
  REQUIRE(kept.size() >= S.size());
  for (const auto& h : kept) {
    const silhouette_score s = silhouette_head_finder::score_box(m, h.box);
    CHECK(s.head_contrast >= low.min_contrast);
    CHECK(h.score == doctest::Approx(s.score).epsilon(1e-12));
  }
  // Step 3 against the written-out rule, for caps and overlap limits that change the result.
  bool cross_mattered = false;
  for (const index_t cap : {1, 2, 3})
    for (const double cross : {0.3, 0.6, 1.0}) {
      o.silhouette_heads = cap;
      o.cross_overlap = cross;
      const auto out = silhouette_head_finder(o)(img);
      const auto expected = interleaved(C, S, o);
      INFO("silhouette_heads ", cap, " cross_overlap ", cross);
      REQUIRE(!out.empty());
      CHECK(same_head(out[0], C[0]));
      REQUIRE(out.size() == expected.size());
      for (std::size_t i = 0; i < out.size(); ++i) CHECK(same_head(out[i], expected[i]));
      // At most `cap` silhouette entries, each silhouette_weight times its step-1 score.
      index_t shapes = 0;
      for (const auto& h : out)
        for (const auto& s : S)
          if (h.box == s.box && h.score == doctest::Approx(o.silhouette_weight * s.score)) ++shapes;
      CHECK(shapes <= cap);
      for (std::size_t i = 0; i < out.size(); ++i)
        for (std::size_t j = i + 1; j < out.size(); ++j)
          CHECK(overlap_of_smaller(out[i].box, out[j].box) <= cross);
      if (cap == 1) {
        // out[1] is the first silhouette head the colour finder's best leaves free.
        const auto first = std::find_if(S.begin(), S.end(), [&](const head_hypothesis& s) {
          return overlap_of_smaller(s.box, out[0].box) <= cross;
        });
        REQUIRE(first != S.end());
        REQUIRE(out.size() >= 2);
        CHECK(out[1].box == first->box);
        CHECK(out[1].score == doctest::Approx(o.silhouette_weight * first->score));
        if (cross == 1.0)
          cross_mattered = first != S.begin() || overlap_of_smaller(S[0].box, C[0].box) > 0.3;
      }
    }
  CHECK(cross_mattered);  // the scene tells cross_overlap from the colour max_overlap
}

TEST_CASE("silhouette head finder: the reduction by k = 2 scales the boxes exactly") {
  // A scene replicated 4x per pixel (640x800, k = 2) averages back to the same scene
  // replicated 2x (320x400, k = 1): the boxes are exactly twice as large, the scores equal.
  const image<rgb8> base =
      person_on_wall(rgb8{110, 140, 100}, rgb8{40, 60, 170}, rect{84, 30, 24, 30}, 6);
  const auto replicate = [&](index_t f) {
    image<rgb8> out(base.rows() * f, base.cols() * f);
    for (index_t y = 0; y < out.rows(); ++y)
      for (index_t x = 0; x < out.cols(); ++x) out(y, x) = base(y / f, x / f);
    return out;
  };
  silhouette_head_options o;
  o.min_head = 20;
  const silhouette_head_finder finder(o);
  const auto small = finder.silhouette_heads(replicate(2));
  const auto large = finder.silhouette_heads(replicate(4));
  REQUIRE(!small.empty());
  REQUIRE(large.size() == small.size());
  for (std::size_t i = 0; i < small.size(); ++i) {
    const rect& a = small[i].box;
    CHECK(large[i].box == rect{2 * a.x, 2 * a.y, 2 * a.width, 2 * a.height});
    CHECK(large[i].score == small[i].score);
  }
}
