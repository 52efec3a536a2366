#include <articulate/core/random.hpp>
#include <articulate/imgproc/thinning.hpp>

#include "test_support.hpp"

#include <algorithm>
#include <cstdint>
#include <deque>
#include <vector>

using namespace articulate;

namespace {
index_t pixels(const image<std::uint8_t>& img) { return (img.cast<int>() != 0).count(); }

// Number of 8-connected foreground components.
index_t components(const image<std::uint8_t>& img) {
  image<std::uint8_t> seen = image<std::uint8_t>::Zero(img.rows(), img.cols());
  index_t n = 0;
  for (index_t y = 0; y < img.rows(); ++y)
    for (index_t x = 0; x < img.cols(); ++x) {
      if (!img(y, x) || seen(y, x)) continue;
      ++n;
      std::deque<std::pair<index_t, index_t>> q{{x, y}};
      seen(y, x) = 1;
      while (!q.empty()) {
        const auto [px, py] = q.front();
        q.pop_front();
        for (index_t dy = -1; dy <= 1; ++dy)
          for (index_t dx = -1; dx <= 1; ++dx) {
            const index_t nx = px + dx, ny = py + dy;
            if (nx < 0 || ny < 0 || nx >= img.cols() || ny >= img.rows()) continue;
            if (!img(ny, nx) || seen(ny, nx)) continue;
            seen(ny, nx) = 1;
            q.emplace_back(nx, ny);
          }
      }
    }
  return n;
}

// No 2x2 block of skeleton pixels anywhere: the skeleton is thin.
bool thin_everywhere(const image<std::uint8_t>& s) {
  for (index_t y = 0; y + 1 < s.rows(); ++y)
    for (index_t x = 0; x + 1 < s.cols(); ++x)
      if (s(y, x) && s(y + 1, x) && s(y, x + 1) && s(y + 1, x + 1)) return false;
  return true;
}

bool near(const point2i& p, index_t x, index_t y, index_t tolerance) {
  return std::abs(p.x() - x) <= tolerance && std::abs(p.y() - y) <= tolerance;
}

// Draws a thick segment (all pixels within r of it).
void draw_segment(image<std::uint8_t>& img, double x0, double y0, double x1, double y1, double r) {
  for (index_t y = 0; y < img.rows(); ++y)
    for (index_t x = 0; x < img.cols(); ++x) {
      const double vx = x1 - x0, vy = y1 - y0;
      const double t = std::clamp(
          ((double(x) - x0) * vx + (double(y) - y0) * vy) / (vx * vx + vy * vy), 0.0, 1.0);
      const double dx = double(x) - x0 - t * vx, dy = double(y) - y0 - t * vy;
      if (dx * dx + dy * dy <= r * r) img(y, x) = 255;
    }
}
}  // namespace

TEST_CASE("a thick horizontal bar thins to a one-pixel line with two end points") {
  image<std::uint8_t> img = image<std::uint8_t>::Zero(20, 50);
  img.block(7, 5, 7, 40).setConstant(255);  // x 5..44, y 7..13
  const image<std::uint8_t> s = thin(img);
  CHECK(components(s) == 1);
  CHECK(thin_everywhere(s));
  CHECK(((s.cast<int>() == 0) || (img.cast<int>() != 0)).all());  // inside the shape
  // The middle columns carry exactly one skeleton pixel, on the centre row.
  for (index_t x = 12; x < 38; ++x) {
    CHECK(s.col(x).cast<int>().sum() == 255);
    CHECK(s(10, x) == 255);
  }
  const std::vector<point2i> ends = skeleton_end_points(s);
  REQUIRE(ends.size() == 2);
  CHECK(ends[0].x() <= 10);
  CHECK(ends[1].x() >= 39);
}

TEST_CASE("thick L and T shapes thin to their tips") {
  image<std::uint8_t> l = image<std::uint8_t>::Zero(50, 50);
  draw_segment(l, 10, 10, 10, 40, 3.2);  // vertical stroke
  draw_segment(l, 10, 40, 40, 40, 3.2);  // horizontal foot
  const image<std::uint8_t> sl = thin(l);
  CHECK(components(sl) == 1);
  CHECK(thin_everywhere(sl));
  const std::vector<point2i> el = skeleton_end_points(sl);
  REQUIRE(el.size() == 2);
  CHECK(near(el[0], 10, 10, 4));
  CHECK(near(el[1], 40, 40, 4));

  image<std::uint8_t> t = image<std::uint8_t>::Zero(50, 60);
  draw_segment(t, 8, 10, 52, 10, 3.2);   // bar
  draw_segment(t, 30, 10, 30, 44, 3.2);  // stem
  const image<std::uint8_t> st = thin(t);
  CHECK(components(st) == 1);
  CHECK(thin_everywhere(st));
  const std::vector<point2i> et = skeleton_end_points(st);
  REQUIRE(et.size() == 3);
  CHECK(std::any_of(et.begin(), et.end(), [](const point2i& p) { return near(p, 8, 10, 4); }));
  CHECK(std::any_of(et.begin(), et.end(), [](const point2i& p) { return near(p, 52, 10, 4); }));
  CHECK(std::any_of(et.begin(), et.end(), [](const point2i& p) { return near(p, 30, 44, 4); }));
}

TEST_CASE("a filled disc thins to nearly a point; 2x2 blocks survive as one pixel") {
  for (const double r : {4.0, 7.5, 12.0}) {
    CAPTURE(r);
    image<std::uint8_t> disc = image<std::uint8_t>::Zero(40, 40);
    for (index_t y = 0; y < 40; ++y)
      for (index_t x = 0; x < 40; ++x)
        if ((double(x) - 19.5) * (double(x) - 19.5) + (double(y) - 19.5) * (double(y) - 19.5) <=
            r * r)
          disc(y, x) = 255;
    const image<std::uint8_t> s = thin(disc);
    CHECK(pixels(s) >= 1);
    CHECK(pixels(s) <= 4);
    CHECK(components(s) == 1);
    for (index_t y = 0; y < 40; ++y)
      for (index_t x = 0; x < 40; ++x)
        if (s(y, x)) CHECK(near(point2i(x, y), 20, 20, 2));
    CHECK(!skeleton_end_points(s).empty());
  }
  image<std::uint8_t> square = image<std::uint8_t>::Zero(6, 6);
  square.block(2, 2, 2, 2).setConstant(1);
  const image<std::uint8_t> s = thin(square);
  CHECK(pixels(s) == 1);
  const std::vector<point2i> e = skeleton_end_points(s);
  REQUIRE(e.size() == 1);
  CHECK(e[0] == point2i(2, 2));
}

TEST_CASE("thinning keeps components and lines; end points of hand-made skeletons") {
  // Already-thin lines are unchanged; separate blobs stay separate.
  image<std::uint8_t> lines = image<std::uint8_t>::Zero(12, 12);
  lines.row(2).segment(1, 9).setConstant(255);
  for (index_t i = 0; i < 6; ++i) lines(5 + i, 2 + i) = 255;  // a diagonal
  const image<std::uint8_t> sl = thin(lines);
  CHECK((sl == lines).all());
  CHECK(skeleton_end_points(sl).size() == 4);

  image<std::uint8_t> blobs = image<std::uint8_t>::Zero(30, 30);
  blobs.block(2, 2, 8, 9).setConstant(255);
  blobs.block(15, 14, 10, 12).setConstant(255);
  blobs.block(22, 2, 5, 5).setConstant(255);
  CHECK(components(thin(blobs)) == 3);

  // A "+" skeleton: four tips, the centre is not an end point.
  image<std::uint8_t> plus = image<std::uint8_t>::Zero(9, 9);
  plus.row(4).setConstant(255);
  plus.col(4).setConstant(255);
  const std::vector<point2i> ep = skeleton_end_points(plus);
  REQUIRE(ep.size() == 4);
  CHECK(ep[0] == point2i(4, 0));
  CHECK(ep[1] == point2i(0, 4));
  CHECK(ep[2] == point2i(8, 4));
  CHECK(ep[3] == point2i(4, 8));
  // A tip reached by an orthogonal-plus-diagonal pair is still a tip.
  image<std::uint8_t> hook = image<std::uint8_t>::Zero(5, 5);
  hook(1, 1) = hook(1, 2) = hook(2, 2) = hook(3, 2) = 255;
  const std::vector<point2i> eh = skeleton_end_points(hook);
  REQUIRE(eh.size() == 2);
  CHECK(eh[0] == point2i(1, 1));
  CHECK(eh[1] == point2i(2, 3));
  // Empty foreground: empty skeleton, no end points.
  CHECK(pixels(thin(image<std::uint8_t>(image<std::uint8_t>::Zero(4, 4)))) == 0);
  CHECK(skeleton_end_points(image<std::uint8_t>(image<std::uint8_t>::Zero(4, 4))).empty());
  // Shapes touching the border thin as if the outside were background.
  const image<std::uint8_t> full =
      thin(image<std::uint8_t>(image<std::uint8_t>::Constant(5, 9, 1)));
  CHECK(components(full) == 1);
  CHECK(thin_everywhere(full));
}

TEST_CASE("spur pruning removes short side branches and keeps the main tips") {
  // A horizontal line with two short spurs (3 px) and one long branch (10 px).
  image<std::uint8_t> s = image<std::uint8_t>::Zero(20, 40);
  s.row(10).segment(2, 36).setConstant(255);                 // x 2..37
  for (index_t i = 1; i <= 3; ++i) s(10 - i, 10 + i) = 255;  // diagonal spur up-right
  for (index_t i = 1; i <= 3; ++i) s(10 + i, 20) = 255;      // vertical spur down
  for (index_t i = 1; i <= 8; ++i) s(10 - i, 28) = 255;      // long branch up
  REQUIRE(skeleton_end_points(s).size() == 5);
  image<std::uint8_t> p = s;
  const index_t removed = prune_spurs(view(p), 5);
  // Each short spur loses all but its root pixel, which touches three line pixels
  // (a run of three neighbours: a bump, not an end point).
  CHECK(removed == 4);
  CHECK(p(9, 11) == 255);
  CHECK(p(11, 20) == 255);
  const std::vector<point2i> ends = skeleton_end_points(p);
  REQUIRE(ends.size() == 3);
  CHECK(ends[0] == point2i(28, 2));
  CHECK(ends[1] == point2i(2, 10));
  CHECK(ends[2] == point2i(37, 10));
  CHECK(((p.cast<int>() == 0) || (s.cast<int>() != 0)).all());  // only removes
  // max_length = 0 changes nothing; an isolated pixel survives any pruning.
  image<std::uint8_t> q = s;
  CHECK(prune_spurs(view(q), 0) == 0);
  CHECK((q == s).all());
  image<std::uint8_t> dot = image<std::uint8_t>::Zero(5, 5);
  dot(2, 2) = 255;
  CHECK(prune_spurs(view(dot), 10) == 0);
  CHECK(dot(2, 2) == 255);
  CHECK_THROWS_NAMING(prune_spurs(view(q), -1), "max_length");
  CHECK_THROWS_NAMING(prune_spurs(image_view<std::uint8_t>(), 2), "skeleton");
}

TEST_CASE("thinning and end points reject bad input") {
  image<std::uint8_t> in(4, 4), small(3, 4);
  CHECK_THROWS_NAMING(thin(image_view<const std::uint8_t>(), view(small)), "binary");
  CHECK_THROWS_NAMING(thin(in, view(small)), "skeleton");
  CHECK_THROWS_NAMING(skeleton_end_points(image_view<const std::uint8_t>()), "skeleton");
}

TEST_CASE("skeleton_branch_lengths: a line, a T, and bad points") {
  // A line of 9 pixels: no junction, so each end's branch is the whole line (8 steps).
  image<std::uint8_t> line = make_image<std::uint8_t>(12, 5, 0);
  for (index_t x = 1; x <= 9; ++x) line(2, x) = 255;
  CHECK(skeleton_branch_lengths(view(line), {point2i(1, 2), point2i(9, 2)}) ==
        std::vector<index_t>{8, 8});
  // A T: a bar of 11 pixels (x = 0..10 on row 1) with a stem of 6 below x = 5. The ends
  // reach the junction at (5, 1) in 5, 5 and 6 steps; the junction itself has length 0...
  image<std::uint8_t> t = make_image<std::uint8_t>(11, 9, 0);
  for (index_t x = 0; x <= 10; ++x) t(1, x) = 255;
  for (index_t y = 2; y <= 7; ++y) t(y, 5) = 255;
  const std::vector<point2i> ends = skeleton_end_points(view(t));
  REQUIRE(ends.size() == 3);
  CHECK(skeleton_branch_lengths(view(t), ends) == std::vector<index_t>{5, 5, 6});
  // ... counted from any point of a branch, not only an end.
  CHECK(skeleton_branch_lengths(view(t), {point2i(5, 4)}) == std::vector<index_t>{3});
  CHECK(skeleton_branch_lengths(view(t), {}).empty());
  CHECK_THROWS_NAMING(skeleton_branch_lengths(view(t), {point2i(0, 0)}), "points");   // background
  CHECK_THROWS_NAMING(skeleton_branch_lengths(view(t), {point2i(20, 1)}), "points");  // outside
}
