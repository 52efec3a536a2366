#include <articulate/core/random.hpp>
#include <articulate/imgproc/canny.hpp>

#include "test_support.hpp"

#include <cmath>
#include <cstdint>
#include <deque>
#include <limits>

using namespace articulate;

namespace {
index_t count_edges(const image<std::uint8_t>& e) { return (e.cast<int>() == 255).count(); }

// 4-connected flood fill from (0, 0) over non-edge pixels: the pixels reached.
image<std::uint8_t> outside_of(const image<std::uint8_t>& edges) {
  image<std::uint8_t> seen = image<std::uint8_t>::Zero(edges.rows(), edges.cols());
  std::deque<std::pair<index_t, index_t>> q{{0, 0}};
  seen(0, 0) = 1;
  while (!q.empty()) {
    const auto [x, y] = q.front();
    q.pop_front();
    const index_t nx[4] = {x + 1, x - 1, x, x}, ny[4] = {y, y, y + 1, y - 1};
    for (int k = 0; k < 4; ++k) {
      if (nx[k] < 0 || ny[k] < 0 || nx[k] >= edges.cols() || ny[k] >= edges.rows()) continue;
      if (seen(ny[k], nx[k]) || edges(ny[k], nx[k])) continue;
      seen(ny[k], nx[k]) = 1;
      q.emplace_back(nx[k], ny[k]);
    }
  }
  return seen;
}

// Checks that the edges of a filled rectangle [x0, x1) x [y0, y1) form a closed contour
// within one pixel of its boundary, one pixel wide along the straight sides.
void check_rectangle_contour(const image<std::uint8_t>& e, index_t x0, index_t y0, index_t x1,
                             index_t y1) {
  for (index_t y = 0; y < e.rows(); ++y)
    for (index_t x = 0; x < e.cols(); ++x) {
      if (!e(y, x)) continue;
      const bool near_x = (x >= x0 - 1 && x <= x0) || (x >= x1 - 1 && x <= x1);
      const bool near_y = (y >= y0 - 1 && y <= y0) || (y >= y1 - 1 && y <= y1);
      const bool in_x = x >= x0 - 1 && x <= x1, in_y = y >= y0 - 1 && y <= y1;
      CHECK_MESSAGE(((near_x && in_y) || (near_y && in_x)), "stray edge at ", x, ",", y);
    }
  // Closed: the inside is not reachable from outside.
  const image<std::uint8_t> out = outside_of(e);
  CHECK(out((y0 + y1) / 2, (x0 + x1) / 2) == 0);
  CHECK(out(0, 0) == 1);
  // One pixel wide: each interior row crosses exactly one edge pixel per side.
  for (index_t y = y0 + 2; y < y1 - 2; ++y) {
    CHECK(e.row(y).segment(0, (x0 + x1) / 2).cast<int>().sum() == 255);
    CHECK(e.row(y).segment((x0 + x1) / 2, e.cols() - (x0 + x1) / 2).cast<int>().sum() == 255);
  }
  for (index_t x = x0 + 2; x < x1 - 2; ++x) {
    CHECK(e.col(x).segment(0, (y0 + y1) / 2).cast<int>().sum() == 255);
    CHECK(e.col(x).segment((y0 + y1) / 2, e.rows() - (y0 + y1) / 2).cast<int>().sum() == 255);
  }
}
}  // namespace

TEST_CASE("canny of a filled rectangle is a closed one-pixel contour on its boundary") {
  image<std::uint8_t> img = make_image<std::uint8_t>(40, 30, 20);
  img.block(8, 10, 14, 20).setConstant(200);  // x in [10, 30), y in [8, 22)
  for (const double sigma : {0.0, 1.0}) {
    for (const bool l2 : {true, false}) {
      CAPTURE(sigma);
      CAPTURE(l2);
      canny_options o;
      o.sigma = sigma;
      o.l2_gradient = l2;
      const image<std::uint8_t> e = canny(img, o);
      CHECK(((e.cast<int>() == 0) || (e.cast<int>() == 255)).all());
      check_rectangle_contour(e, 10, 8, 30, 22);
    }
  }
}

TEST_CASE("canny: constant and tiny images have no edges; thresholds matter") {
  for (const auto& [w, h] : {std::pair{1, 1}, {1, 6}, {6, 1}, {2, 2}, {33, 21}}) {
    CHECK(count_edges(canny(make_image<std::uint8_t>(w, h, 77))) == 0);
    CHECK(count_edges(canny(make_image<float>(w, h, 2.5f))) == 0);
  }
  image<std::uint8_t> img = make_image<std::uint8_t>(30, 30, 100);
  img.rightCols(15).setConstant(110);  // a step of 10: |S| = 40 unsmoothed
  canny_options o;
  o.sigma = 0;
  o.low_threshold = 20;
  o.high_threshold = 39;
  CHECK(count_edges(canny(img, o)) == 30);  // one column
  o.high_threshold = 40;                    // strict: 40 is not > 40
  CHECK(count_edges(canny(img, o)) == 0);
}

TEST_CASE("hysteresis keeps weak edges connected to strong ones only") {
  // Two vertical steps: a strong one (at x = 10) and a weak one (x = 30); a weak
  // ramp connects the weak step to nothing, so it disappears.
  image<std::uint8_t> img = make_image<std::uint8_t>(40, 20, 0);
  img.block(0, 10, 20, 30).setConstant(100);  // strong step 0 -> 100 at x = 10
  img.block(0, 30, 20, 10).setConstant(115);  // weak step 100 -> 115 at x = 30
  canny_options o;
  o.sigma = 0;
  o.low_threshold = 50;
  o.high_threshold = 200;
  image<std::uint8_t> e = canny(img, o);
  CHECK(e.col(9).cast<int>().sum() == 255 * 20);
  CHECK(e.col(29).cast<int>().sum() == 0);
  // Joining the two steps with a weak horizontal bridge links the weak one.
  img.block(9, 10, 2, 20).setConstant(115);
  e = canny(img, o);
  CHECK(e.rightCols(12).cast<int>().sum() > 0);
}

TEST_CASE("canny on float depth: a box in front of a wall, holes do not create edges") {
  image<float> depth = make_image<float>(48, 36, 3.0f);
  depth.block(10, 12, 16, 20).setConstant(2.0f);  // 1 m closer
  canny_options o;
  o.low_threshold = 0.5;
  o.high_threshold = 1.5;
  o.sigma = 0;
  const image<std::uint8_t> clean = canny(depth, o);
  check_rectangle_contour(clean, 12, 10, 32, 26);
  // Holes (0 and NaN) in the wall: filled with the farthest depth + 1 = 4 m; the wall
  // is then 3 m next to 4 m, a 1 m step, so holes make edges around themselves but no
  // NaN and nothing elsewhere. With hole_fill = 3 (the wall depth) they vanish.
  image<float> holed = depth;
  holed(3, 3) = 0.0f;
  holed(30, 40) = std::numeric_limits<float>::quiet_NaN();
  holed(5, 44) = -1.0f;
  o.hole_fill = 3.0;
  CHECK((canny(holed, o) == clean).all());
  // A subject on a removed (0) background keeps its silhouette with the default fill.
  image<float> subject = make_image<float>(48, 36, 0.0f);
  subject.block(10, 12, 16, 20).setConstant(2.0f);
  o.hole_fill = -1.0;
  check_rectangle_contour(canny(subject, o), 12, 10, 32, 26);
  // All holes: no edges, no crash.
  CHECK(count_edges(canny(make_image<float>(9, 9, 0.0f), o)) == 0);
  CHECK(count_edges(canny(make_image<float>(9, 9, std::numeric_limits<float>::quiet_NaN()), o)) ==
        0);
  // zero_is_hole = false: 0 is a value (an intensity image in float).
  o.zero_is_hole = false;
  check_rectangle_contour(canny(subject, o), 12, 10, 32, 26);
}

TEST_CASE("8-bit integer path and float path agree on the same image") {
  random_engine g(21);
  image<std::uint8_t> img(48, 64);
  for (index_t y = 0; y < img.rows(); ++y)
    for (index_t x = 0; x < img.cols(); ++x)
      img(y, x) = static_cast<std::uint8_t>(
          std::clamp(128.0 + 90.0 * std::sin(0.21 * double(x)) * std::cos(0.17 * double(y)) +
                         double(uniform_index(g, 30)),
                     0.0, 255.0));
  canny_options o;
  o.sigma = 0;
  o.low_threshold = 60.5;  // half-integers: no ties between the int and float paths
  o.high_threshold = 150.5;
  for (const bool l2 : {true, false}) {
    o.l2_gradient = l2;
    const image<std::uint8_t> e8 = canny(img, o);
    const image<float> f = img.cast<float>();
    o.zero_is_hole = false;
    const image<std::uint8_t> ef = canny(f, o);
    const index_t differ = (e8 != ef).count();
    CHECK(count_edges(e8) > 50);
    CHECK(differ <= count_edges(e8) / 50);  // directions within rounding of tan(22.5)
  }
}

TEST_CASE("canny rejects bad input naming the parameter") {
  const image<std::uint8_t> img = make_image<std::uint8_t>(8, 8, 0);
  image<std::uint8_t> out(8, 8), small(7, 8);
  CHECK_THROWS_NAMING(canny(image_view<const std::uint8_t>(), view(out)), "input");
  CHECK_THROWS_NAMING(canny(img, view(small)), "edges");
  canny_options o;
  o.low_threshold = 120;
  o.high_threshold = 100;
  CHECK_THROWS_NAMING(canny(img, view(out), o), "low_threshold");
  o = {};
  o.low_threshold = -1;
  CHECK_THROWS_NAMING(canny(img, view(out), o), "low_threshold");
  o = {};
  o.high_threshold = std::nan("");
  CHECK_THROWS_NAMING(canny(img, view(out), o), "high_threshold");
  o = {};
  o.sigma = -0.5;
  CHECK_THROWS_NAMING(canny(img, view(out), o), "sigma");
  o = {};
  o.hole_fill = HUGE_VAL;
  CHECK_THROWS_NAMING(canny(make_image<float>(8, 8, 1.0f), view(out), o), "hole_fill");
}

namespace {
// An independent Canny on 8-bit images with cv::Canny's conventions, written for
// clarity: Sobel with replicated borders, magnitude 0 outside the image, the same
// direction sectors (in floating point: |dy| < tan(22.5) |dx| horizontal, |dy| >
// tan(67.5) |dx| vertical), hysteresis by repeated sweeps until nothing changes.
image<std::uint8_t> reference_canny(const image<std::uint8_t>& img, double low, double high,
                                    bool l2) {
  const index_t w = img.cols(), h = img.rows();
  const auto at = [&](index_t y, index_t x) {
    return int(img(std::clamp<index_t>(y, 0, h - 1), std::clamp<index_t>(x, 0, w - 1)));
  };
  image<double> gx(h, w), gy(h, w), mag = image<double>::Zero(h + 2, w + 2);
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x) {
      gx(y, x) = at(y - 1, x + 1) + 2 * at(y, x + 1) + at(y + 1, x + 1) - at(y - 1, x - 1) -
                 2 * at(y, x - 1) - at(y + 1, x - 1);
      gy(y, x) = at(y + 1, x - 1) + 2 * at(y + 1, x) + at(y + 1, x + 1) - at(y - 1, x - 1) -
                 2 * at(y - 1, x) - at(y - 1, x + 1);
      mag(y + 1, x + 1) = l2 ? std::sqrt(gx(y, x) * gx(y, x) + gy(y, x) * gy(y, x))
                             : std::abs(gx(y, x)) + std::abs(gy(y, x));
    }
  image<int> label = image<int>::Zero(h, w);  // 0 none, 1 weak, 2 strong
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x) {
      const double v = mag(y + 1, x + 1), ax = std::abs(gx(y, x)), ay = std::abs(gy(y, x));
      if (!(v > low)) continue;
      bool is_max;
      if (ay < std::tan(22.5 * 3.14159265358979 / 180) * ax) {
        is_max = v > mag(y + 1, x) && v >= mag(y + 1, x + 2);
      } else if (ay > std::tan(67.5 * 3.14159265358979 / 180) * ax) {
        is_max = v > mag(y, x + 1) && v >= mag(y + 2, x + 1);
      } else {
        const index_t s = (gx(y, x) < 0) != (gy(y, x) < 0) ? -1 : 1;
        is_max = v > mag(y, x + 1 - s) && v > mag(y + 2, x + 1 + s);
      }
      if (is_max) label(y, x) = v > high ? 2 : 1;
    }
  for (bool changed = true; changed;) {
    changed = false;
    for (index_t y = 0; y < h; ++y)
      for (index_t x = 0; x < w; ++x) {
        if (label(y, x) != 1) continue;
        for (index_t j = std::max<index_t>(y - 1, 0); j <= std::min(y + 1, h - 1); ++j)
          for (index_t i = std::max<index_t>(x - 1, 0); i <= std::min(x + 1, w - 1); ++i)
            if (label(j, i) == 2 && label(y, x) == 1) {
              label(y, x) = 2;
              changed = true;
            }
      }
  }
  return (label.array() == 2).cast<std::uint8_t>() * std::uint8_t{255};
}
}  // namespace

TEST_CASE("8-bit canny with sigma 0 equals an independent reference with replicated borders") {
  random_engine g(33);
  canny_options o;
  o.sigma = 0;
  o.low_threshold = 50.5;  // half-integers: the reference's square root cannot tie
  o.high_threshold = 140.5;
  for (const auto& [w, h] : {std::pair<index_t, index_t>{1, 1},
                             {1, 9},
                             {9, 1},
                             {2, 2},
                             {17, 5},
                             {16, 16},
                             {33, 21},
                             {70, 41}}) {
    image<std::uint8_t> img(h, w);
    for (index_t y = 0; y < h; ++y)
      for (index_t x = 0; x < w; ++x)
        img(y, x) = static_cast<std::uint8_t>(
            std::clamp(128.0 + 100.0 * std::sin(0.4 * double(x) + 0.1 * double(y)) +
                           double(uniform_index(g, 60)) - 30.0,
                       0.0, 255.0));
    for (const bool l2 : {true, false}) {
      CAPTURE(w);
      CAPTURE(h);
      CAPTURE(l2);
      o.l2_gradient = l2;
      const image<std::uint8_t> expected =
          reference_canny(img, o.low_threshold, o.high_threshold, l2);
      for (const bool avx2 : {true, false}) {
        allow_avx2(avx2);
        CHECK((canny(img, o).array() == expected.array()).all());
      }
      allow_avx2(true);
      // A strided sub-view is an image of its own.
      image<std::uint8_t> padded = make_image<std::uint8_t>(w + 3, h + 2, 7);
      padded.block(1, 2, h, w) = img;
      CHECK((canny(view(padded).sub(rect{2, 1, w, h}), o).array() == expected.array()).all());
    }
  }
}

TEST_CASE("canny borders: a dark first column is an edge in column 0, as cv::Canny marks it") {
  // 6 x 4 and 4 x 6 images of 100 with column 0 set to 0, thresholds 50 / 150, L2.
  canny_options o;
  o.sigma = 0;
  o.low_threshold = 50;
  o.high_threshold = 150;
  o.l2_gradient = true;
  for (const auto& [w, h] : {std::pair<index_t, index_t>{6, 4}, {4, 6}}) {
    image<std::uint8_t> img = make_image<std::uint8_t>(w, h, 100);
    img.col(0).setZero();
    const image<std::uint8_t> e = canny(img, o);
    CAPTURE(w);
    CHECK((e.col(0).array() == 255).all());
    CHECK((e.rightCols(w - 1).array() == 0).all());
    // The float path uses the same borders.
    canny_options of = o;
    of.zero_is_hole = false;
    const image<std::uint8_t> ef = canny(img.cast<float>().eval(), of);
    CHECK((ef.array() == e.array()).all());
  }
}
