#include <articulate/core/random.hpp>
#include <articulate/detect/face_detector.hpp>
#include <articulate/detect/haar_cascade_detector.hpp>

#include "test_support.hpp"

#include <cstdint>
#include <string>
#include <vector>

using namespace articulate;

namespace {

image<std::uint8_t> random_grey(index_t w, index_t h, std::uint64_t seed) {
  random_engine g(seed);
  image<std::uint8_t> img(h, w);
  for (index_t i = 0; i < img.size(); ++i) {
    const double u = uniform01(g);
    img.data()[i] = static_cast<std::uint8_t>(u * 255.999);
  }
  return img;
}

// A 6x6 cascade: stage 0 is one stump on "right half minus left half" (rect 0 the whole
// window with weight -1, rect 1 the right half with weight 2); leaves -1 / +1 around a
// threshold of 1 on the normalised value; the stage passes at sum >= 0.5.
haar_cascade half_cascade() {
  haar_cascade c;
  c.window_width = 6;
  c.window_height = 6;
  haar_feature f;
  f.count = 2;
  f.rects[0] = {0, 0, 6, 6, -1.0f};
  f.rects[1] = {3, 0, 3, 6, 2.0f};
  c.features.push_back(f);
  haar_stage s;
  s.threshold = 0.5f;
  s.trees.push_back(haar_tree{{haar_node{0, 1.0f, 0, -1}}, {-1.0f, 1.0f}});
  c.stages.push_back(s);
  return c;
}

// Left half `a`, right half `b`, 6x6, placed at (x0, y0) of a w x h image of `a`, scaled by
// an integer `k` (each pattern pixel a k x k block).
image<std::uint8_t> half_pattern(index_t w, index_t h, index_t x0, index_t y0, index_t k,
                                 std::uint8_t a, std::uint8_t b) {
  image<std::uint8_t> img = image<std::uint8_t>::Constant(h, w, a);
  for (index_t y = 0; y < 6 * k; ++y)
    for (index_t x = 0; x < 6 * k; ++x) img(y0 + y, x0 + x) = x < 3 * k ? a : b;
  return img;
}

}  // namespace

TEST_CASE("haar integrals: sum, squares and the tilted table equal their definitions") {
  const int w = 9, h = 7;
  const image<std::uint8_t> img = random_grey(w, h, 11);
  const int stride = w + 3;
  std::vector<std::uint32_t> sum((h + 1) * stride), sq((h + 1) * stride), tilt((h + 1) * stride);
  std::vector<std::uint32_t> diag;
  detail::haar_integrals(img.data(), w, h, stride, sum.data(), sq.data(), tilt.data(), diag);
  for (int Y = 0; Y <= h; ++Y)
    for (int X = 0; X <= w; ++X) {
      std::uint32_t s = 0, q = 0, t = 0;
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          const std::uint32_t v = img(y, x);
          if (x < X && y < Y) {
            s += v;
            q += v * v;
          }
          // cv::integral's tilted sum: y < Y and |x - X + 1| <= Y - y - 1.
          if (y < Y && std::abs(x - X + 1) <= Y - y - 1) t += v;
        }
      INFO("X=", X, " Y=", Y);
      CHECK(sum[static_cast<std::size_t>(Y * stride + X)] == s);
      CHECK(sq[static_cast<std::size_t>(Y * stride + X)] == q);
      CHECK(tilt[static_cast<std::size_t>(Y * stride + X)] == t);
    }
}

TEST_CASE("haar integrals: a tilted rectangle's four corners sum its 45-degree diamond") {
  // The tilted rectangle x=3, y=0, width 2, height 2 covers these 8 pixels (a 2x2 square
  // turned by 45 degrees, area 2 w h).
  const int w = 8, h = 8, stride = w + 1;
  const image<std::uint8_t> img = random_grey(w, h, 5);
  std::vector<std::uint32_t> sum((h + 1) * stride), sq((h + 1) * stride), t((h + 1) * stride);
  std::vector<std::uint32_t> diag;
  detail::haar_integrals(img.data(), w, h, stride, sum.data(), sq.data(), t.data(), diag);
  const auto T = [&](int x, int y) { return t[static_cast<std::size_t>(y * stride + x)]; };
  const int x = 3, y = 0, rw = 2, rh = 2;
  const std::uint32_t corners =
      T(x, y) - T(x - rh, y + rh) - T(x + rw, y + rw) + T(x + rw - rh, y + rw + rh);
  std::uint32_t diamond = 0;
  for (const auto& [px, py] : std::vector<std::pair<int, int>>{
           {2, 0}, {1, 1}, {2, 1}, {3, 1}, {1, 2}, {2, 2}, {3, 2}, {2, 3}})
    diamond += img(py, px);
  CHECK(corners == diamond);
}

TEST_CASE("haar resampling: identity copies, halving averages 2x2 blocks rounding half up") {
  const image<std::uint8_t> img = random_grey(8, 6, 3);
  std::vector<std::uint8_t> out;
  detail::resize_linear_exact(img, 8, 6, out);
  for (index_t i = 0; i < img.size(); ++i) CHECK(out[static_cast<std::size_t>(i)] == img.data()[i]);
  // Halving: source position 2d + 0.5, weights 1/2 and 1/2 in both directions, so each
  // output is (a + b + c + d + 2) / 4, rounded down.
  detail::resize_linear_exact(img, 4, 3, out);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 4; ++x) {
      const int s = img(2 * y, 2 * x) + img(2 * y, 2 * x + 1) + img(2 * y + 1, 2 * x) +
                    img(2 * y + 1, 2 * x + 1);
      CHECK(int(out[static_cast<std::size_t>(y * 4 + x)]) == (s + 2) / 4);
    }
  // Doubling a 2x1 row [0, 200]: positions -0.25, 0.25, 0.75, 1.25 -> 0, 50, 150, 200.
  image<std::uint8_t> row(1, 2);
  row << 0, 200;
  detail::resize_linear_exact(row, 4, 1, out);
  CHECK(std::vector<int>(out.begin(), out.end()) == std::vector<int>{0, 50, 150, 200});
}

TEST_CASE("haar cascade: a hand-computed stump accepts, rejects and skips flat windows") {
  const haar_cascade_detector det(half_cascade());
  // Left 0, right 100: the inner 4x4 pixels are half 0, half 100: sum 800, squares 80000,
  // A = 16, A * squares - sum^2 = 640000, sqrt = 800. Feature = -1800 + 2 * 1800 = 1800,
  // normalised 2.25 >= 1 -> leaf +1 >= 0.5: accepted.
  CHECK(det.classify_window(half_pattern(6, 6, 0, 0, 1, 0, 100), 0, 0) == 1);
  // Mirrored: -2.25 < 1 -> leaf -1: rejected by stage 0.
  CHECK(det.classify_window(half_pattern(6, 6, 0, 0, 1, 100, 0), 0, 0) == 0);
  // A flat window (standard deviation 0) and a faint one (left 0, right 20: standard
  // deviation 10, not above 10) are rejected before any stage.
  CHECK(det.classify_window(half_pattern(6, 6, 0, 0, 1, 50, 50), 0, 0) == -1);
  CHECK(det.classify_window(half_pattern(6, 6, 0, 0, 1, 0, 20), 0, 0) == -1);
  // Left 0, right 22: standard deviation 11 > 10, accepted.
  CHECK(det.classify_window(half_pattern(6, 6, 0, 0, 1, 0, 22), 0, 0) == 1);

  // A stage threshold equal to the stage sum passes (the 1e-5 tolerance); one just above
  // it does not.
  haar_cascade c = half_cascade();
  c.stages[0].threshold = 1.0f;
  CHECK(haar_cascade_detector(c).classify_window(half_pattern(6, 6, 0, 0, 1, 0, 100), 0, 0) == 1);
  c.stages[0].threshold = 1.001f;
  CHECK(haar_cascade_detector(c).classify_window(half_pattern(6, 6, 0, 0, 1, 0, 100), 0, 0) == 0);
}

TEST_CASE("haar cascade: trees, later stages and tilted features") {
  haar_cascade c = half_cascade();
  // Feature 1: the tilted diamond x=3, y=0, 2x2 (8 pixels), weight 1.
  haar_feature tilted;
  tilted.count = 1;
  tilted.tilted = true;
  tilted.rects[0] = {3, 0, 2, 2, 1.0f};
  c.features.push_back(tilted);
  // Stage 1: a two-node tree: the root on feature 0 (2.25 here) goes right to node 1 when
  // >= 2, else to leaf 0; node 1 on the tilted feature chooses leaf 1 or leaf 2.
  haar_stage s;
  s.threshold = 0.0f;
  s.trees.push_back(
      haar_tree{{haar_node{0, 2.0f, 0, 1}, haar_node{1, 0.4f, -1, -2}}, {-5.0f, -1.0f, 1.0f}});
  c.stages.push_back(s);
  const haar_cascade_detector det(c);
  const image<std::uint8_t> img = half_pattern(6, 6, 0, 0, 1, 0, 100);
  // Diamond pixels (2,0) (1,1) (2,1) (3,1) (1,2) (2,2) (3,2) (2,3): only x = 3 is in the
  // right half: 2 pixels of 100 -> 200; normalised 200 / 800 = 0.25 < 0.4 -> leaf 1 (-1)
  // < 0: rejected by stage 1.
  CHECK(det.classify_window(img, 0, 0) == -1);
  c.stages[1].trees[0].nodes[1].threshold = 0.2f;  // 0.25 >= 0.2 -> leaf 2 (+1): accepted
  CHECK(haar_cascade_detector(c).classify_window(img, 0, 0) == 1);
  c.stages[1].trees[0].nodes[0].threshold = 3.0f;  // 2.25 < 3 -> leaf 0 (-5): rejected
  CHECK(haar_cascade_detector(c).classify_window(img, 0, 0) == -1);
}

TEST_CASE("haar cascade: multi-scale windows land on the pattern at its scale") {
  const haar_cascade_detector det(half_cascade());
  haar_detect_options o;
  o.scale_factor = 2.0;
  o.min_neighbors = 0;
  // The pattern at 2x (12x12 at (8, 4)) on a flat background: at scale 2 the shrunken
  // image holds it exactly at (4, 2), a window position of the 1-pixel step.
  const image<std::uint8_t> img = half_pattern(40, 30, 8, 4, 2, 30, 200);
  const std::vector<rect> windows = det.detect_windows(img, o);
  bool found = false;
  for (const rect& r : windows) {
    found = found || r == rect{8, 4, 12, 12};
    // Every accepted window straddles the pattern's vertical edge (x = 14).
    CHECK(r.x < 14);
    CHECK(r.right() > 14);
  }
  CHECK(found);
  // Scale 1 only (max size 6): windows of 6 pixels; the pattern's 2x edge gives some.
  o.max_width = 6;
  o.max_height = 6;
  const std::vector<rect> small = det.detect_windows(img, o);
  CHECK(!small.empty());
  for (const rect& r : small) CHECK(r.width == 6);
  // A window-size floor above every scale leaves nothing.
  o = {};
  o.min_width = 100;
  o.min_height = 100;
  CHECK(det.detect(img, o).empty());
}

TEST_CASE("haar grouping: cv::groupRectangles' means, thresholds and nesting") {
  std::vector<rect> rs = {
      {10, 10, 20, 20}, {11, 10, 20, 20}, {10, 12, 20, 21}, {12, 11, 22, 20}, {100, 100, 20, 20}};
  // Four similar boxes (delta = 0.2 * (20 + 20) / 2 = 4) and one far away.
  auto g = group_rectangles(rs, 3, 0.2);
  REQUIRE(g.size() == 1);
  CHECK(g[0].neighbors == 4);
  // Means: x (10+11+10+12)/4 = 10.75 -> 11, y 43/4 = 10.75 -> 11, w 82/4 = 20.5 -> 20 (half
  // to even), h 81/4 = 20.25 -> 20.
  CHECK(g[0].box == rect{11, 11, 20, 20});
  CHECK(group_rectangles(rs, 4, 0.2).empty());  // a group needs more than 4
  CHECK(group_rectangles(rs, 0, 0.2).size() == 5);
  // Transitivity: a chain of boxes each within delta of the next forms one group.
  std::vector<rect> chain;
  for (int i = 0; i < 6; ++i) chain.push_back(rect{10 + 3 * i, 10, 20, 20});
  g = group_rectangles(chain, 1, 0.2);
  REQUIRE(g.size() == 1);
  CHECK(g[0].neighbors == 6);
  // A small group inside a bigger, better supported one is dropped.
  std::vector<rect> nested;
  for (int i = 0; i < 5; ++i) nested.push_back(rect{0, 0, 100, 100});
  for (int i = 0; i < 2; ++i) nested.push_back(rect{40, 40, 20, 20});
  g = group_rectangles(nested, 1, 0.2);
  REQUIRE(g.size() == 1);
  CHECK(g[0].box == rect{0, 0, 100, 100});
}

TEST_CASE("haar grouping: the x sweep finds the components of all-pairs similarity") {
  // Oracle: components by breadth-first search over every pair, classes numbered by first
  // appearance, then the same means, threshold and nesting rule written out again.
  random_engine g(17);
  std::vector<rect> rs;
  for (int i = 0; i < 300; ++i) {
    const double cx = uniform01(g), cy = uniform01(g), jx = uniform01(g), jy = uniform01(g),
                 js = uniform01(g);
    const auto cluster = static_cast<int>(cx * 12);
    const int size = 20 + (cluster % 4) * 15 + static_cast<int>(js * 6);
    rs.push_back(rect{(cluster % 4) * 90 + static_cast<int>(jx * 8),
                      (cluster / 4) * 90 + static_cast<int>(jy * 8) + static_cast<int>(cy * 3),
                      size, size});
  }
  const double eps = 0.2;
  const auto similar = [eps](const rect& a, const rect& b) {
    const double d = eps * double(std::min(a.width, b.width) + std::min(a.height, b.height)) / 2;
    const auto far = [d](index_t u, index_t v) { return double(std::abs(u - v)) > d; };
    return !far(a.x, b.x) && !far(a.y, b.y) && !far(a.right(), b.right()) &&
           !far(a.bottom(), b.bottom());
  };
  std::vector<int> label(rs.size(), -1);
  int classes = 0;
  for (std::size_t i = 0; i < rs.size(); ++i) {
    if (label[i] >= 0) continue;
    std::vector<std::size_t> todo{i};
    label[i] = classes;
    while (!todo.empty()) {
      const std::size_t k = todo.back();
      todo.pop_back();
      for (std::size_t j = 0; j < rs.size(); ++j)
        if (label[j] < 0 && similar(rs[k], rs[j])) {
          label[j] = classes;
          todo.push_back(j);
        }
    }
    ++classes;
  }
  std::vector<std::array<long long, 5>> acc(static_cast<std::size_t>(classes), {0, 0, 0, 0, 0});
  for (std::size_t i = 0; i < rs.size(); ++i) {
    auto& a = acc[static_cast<std::size_t>(label[i])];
    a[0] += rs[i].x;
    a[1] += rs[i].y;
    a[2] += rs[i].width;
    a[3] += rs[i].height;
    a[4] += 1;
  }
  const int threshold = 2;
  std::vector<haar_detection> want;
  std::vector<rect> means;
  for (const auto& a : acc) {
    const float inv = 1.0f / static_cast<float>(a[4]);
    const auto m = [inv](long long v) {
      return static_cast<index_t>(std::nearbyint(static_cast<float>(v) * inv));
    };
    means.push_back(rect{m(a[0]), m(a[1]), m(a[2]), m(a[3])});
  }
  for (std::size_t i = 0; i < acc.size(); ++i) {
    const auto n1 = static_cast<int>(acc[i][4]);
    if (n1 <= threshold) continue;
    bool dropped = false;
    for (std::size_t j = 0; j < acc.size(); ++j) {
      const auto n2 = static_cast<int>(acc[j][4]);
      if (j == i || n2 <= threshold) continue;
      const rect& a = means[i];
      const rect& b = means[j];
      const auto dx = static_cast<index_t>(std::nearbyint(double(b.width) * eps));
      const auto dy = static_cast<index_t>(std::nearbyint(double(b.height) * eps));
      if (a.x >= b.x - dx && a.y >= b.y - dy && a.right() <= b.right() + dx &&
          a.bottom() <= b.bottom() + dy && (n2 > std::max(3, n1) || n1 < 3))
        dropped = true;
    }
    if (!dropped) want.push_back({means[i], n1});
  }
  const std::vector<haar_detection> got = group_rectangles(rs, threshold, eps);
  REQUIRE(got.size() == want.size());
  CHECK(got.size() >= 6);
  for (std::size_t i = 0; i < got.size(); ++i) {
    CHECK(got[i].box == want[i].box);
    CHECK(got[i].neighbors == want[i].neighbors);
  }
}

TEST_CASE("haar cascade: bad cascades, images and options are named") {
  haar_cascade c = half_cascade();
  c.stages.clear();
  CHECK_THROWS_NAMING(haar_cascade_detector{c}, "stages");
  c = half_cascade();
  c.stages[0].trees.clear();
  CHECK_THROWS_NAMING(haar_cascade_detector{c}, "stages[0].trees");
  c = half_cascade();
  c.stages[0].trees[0].nodes[0].feature = 7;
  CHECK_THROWS_NAMING(haar_cascade_detector{c}, "stages[0].trees[0].nodes[0].feature");
  c = half_cascade();
  c.stages[0].trees[0].nodes[0].right = 1;  // a node that does not exist
  CHECK_THROWS_NAMING(haar_cascade_detector{c}, "stages[0].trees[0].nodes[0].right");
  c = half_cascade();
  c.stages[0].trees[0].leaves.pop_back();
  CHECK_THROWS_NAMING(haar_cascade_detector{c}, "stages[0].trees[0].leaves");
  c = half_cascade();
  c.features[0].rects[1].x = 4;  // 4 + 3 > 6
  CHECK_THROWS_NAMING(haar_cascade_detector{c}, "features[0].rects[1]");
  c = half_cascade();
  c.features[0].rects[0].weight = std::numeric_limits<float>::quiet_NaN();
  CHECK_THROWS_NAMING(haar_cascade_detector{c}, "features[0].rects[0].weight");
  c = half_cascade();
  c.window_width = 2;
  CHECK_THROWS_NAMING(haar_cascade_detector{c}, "window_width");

  const haar_cascade_detector det(half_cascade());
  const image<std::uint8_t> empty(0, 0);
  CHECK_THROWS_NAMING(det.detect(empty), "image");
  const image<std::uint8_t> one = image<std::uint8_t>::Constant(1, 1, 7);
  CHECK(det.detect(one).empty());
  const image<std::uint8_t> low = image<std::uint8_t>::Constant(5, 40, 7);  // below the window
  CHECK(det.detect(low).empty());
  haar_detect_options o;
  o.scale_factor = 1.0;
  CHECK_THROWS_NAMING(det.detect(one, o), "scale_factor");
  o = {};
  o.min_neighbors = -1;
  CHECK_THROWS_NAMING(det.detect(one, o), "min_neighbors");
  o = {};
  o.group_eps = std::numeric_limits<double>::infinity();
  CHECK_THROWS_NAMING(det.detect(one, o), "group_eps");
  CHECK_THROWS_NAMING(det.classify_window(one, 0, 0), "x");
}

TEST_CASE("face detector: the profile cascade's mirror run maps boxes back; merging") {
  haar_cascade never = half_cascade();
  never.stages[0].threshold = 2.0f;  // leaves are +-1: no window can pass
  const face_detector frontal_only(never);
  CHECK_FALSE(frontal_only.has_profile());
  const face_detector det(never, half_cascade());
  face_detector_options o;
  o.profile.scale_factor = 2.0;
  o.profile.min_neighbors = 0;
  // Bright left (columns 0..13), dark right: the only edge, at x = 14, goes from bright to
  // dark, so the half cascade fires only on the mirror image.
  image<std::uint8_t> img(30, 40);
  for (index_t y = 0; y < 30; ++y)
    for (index_t x = 0; x < 40; ++x) img(y, x) = x < 14 ? 200 : 30;
  const std::vector<face> faces = det.detect(img, o);
  REQUIRE(!faces.empty());
  for (const face& f : faces) {
    CHECK(f.view == face_view::profile_mirrored);
    CHECK(f.box.x < 14);
    CHECK(f.box.right() > 14);
  }
  // Merged: no two faces overlap by IoU >= 0.3.
  for (std::size_t i = 0; i < faces.size(); ++i)
    for (std::size_t j = i + 1; j < faces.size(); ++j)
      CHECK(box_iou(faces[i].box, faces[j].box) < 0.3);
  o.mirror_profile = false;
  CHECK(det.detect(img, o).empty());
  // The colour path converts by BT.601 luma: a grey RGB image gives the same faces.
  image<rgb8> rgb(img.rows(), img.cols());
  for (index_t i = 0; i < img.size(); ++i)
    rgb.data()[i] = rgb8{img.data()[i], img.data()[i], img.data()[i]};
  o.mirror_profile = true;
  CHECK(det.detect(image_view<const rgb8>(rgb), o).size() == faces.size());
  const image<rgb8> none(0, 0);
  CHECK_THROWS_NAMING(det.detect(image_view<const rgb8>(none)), "image");
  o.overlap = 0;
  CHECK_THROWS_NAMING(det.detect(img, o), "overlap");
}

TEST_CASE("haar cascade: rows are covered as OpenCV's stripes cover them") {
  // Scale 1 of a 40-wide image: 35 window columns -> 2 stripes; a height of 10 leaves 5
  // window rows, 5 / 2 = 2 row steps -> stripes of 1 step (2 rows) each: rows 0 and 2 are
  // scanned, row 4 is not. A height of 11 (6 window rows) gives stripes of 4 rows: row 4 is.
  const haar_cascade_detector det(half_cascade());
  haar_detect_options o;
  o.max_width = 6;
  o.max_height = 6;
  o.min_neighbors = 0;
  for (const index_t h : {10, 11}) {
    // Rows 0-3: bright left, dark right (the cascade's opposite); rows 4-9: its pattern.
    image<std::uint8_t> img = image<std::uint8_t>::Constant(h, 40, 50);
    for (index_t y = 0; y < 10; ++y)
      for (index_t x = 0; x < 6; ++x)
        img(y, x) = static_cast<std::uint8_t>((x < 3) == (y < 4) ? 200 : 0);
    REQUIRE(det.classify_window(img, 0, 4) == 1);
    REQUIRE(det.classify_window(img, 0, 2) != 1);
    REQUIRE(det.classify_window(img, 0, 0) != 1);
    const std::vector<rect> windows = det.detect_windows(img, o);
    bool at_row_4 = false;
    for (const rect& r : windows) at_row_4 = at_row_4 || r == rect{0, 4, 6, 6};
    CHECK(at_row_4 == (h == 11));
  }
}
