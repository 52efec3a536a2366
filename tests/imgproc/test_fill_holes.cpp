#include <articulate/core/random.hpp>
#include <articulate/imgproc/fill_holes.hpp>
#include <articulate/imgproc/thinning.hpp>

#include "test_support.hpp"

#include <cstdint>
#include <vector>

using namespace articulate;

namespace {
// The oracle: 4-connected background labels by repeated min-label propagation (no
// queue, no flood), then each label's area and whether it reaches the border.
image<std::uint8_t> fill_by_propagation(const image<std::uint8_t>& in, index_t max_area) {
  const index_t w = in.cols(), h = in.rows();
  image<index_t> label(h, w);
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x) label(y, x) = in(y, x) ? -1 : y * w + x;
  for (bool changed = true; changed;) {
    changed = false;
    for (index_t y = 0; y < h; ++y)
      for (index_t x = 0; x < w; ++x) {
        if (label(y, x) < 0) continue;
        const index_t nx[4] = {x - 1, x + 1, x, x}, ny[4] = {y, y, y - 1, y + 1};
        for (int k = 0; k < 4; ++k)
          if (nx[k] >= 0 && ny[k] >= 0 && nx[k] < w && ny[k] < h && label(ny[k], nx[k]) >= 0 &&
              label(ny[k], nx[k]) < label(y, x)) {
            label(y, x) = label(ny[k], nx[k]);
            changed = true;
          }
      }
  }
  std::vector<index_t> area(static_cast<std::size_t>(w * h), 0);
  std::vector<bool> border(static_cast<std::size_t>(w * h), false);
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x)
      if (label(y, x) >= 0) {
        const auto l = static_cast<std::size_t>(label(y, x));
        ++area[l];
        if (x == 0 || y == 0 || x == w - 1 || y == h - 1) border[l] = true;
      }
  image<std::uint8_t> out = in;
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x)
      if (label(y, x) >= 0) {
        const auto l = static_cast<std::size_t>(label(y, x));
        if (!border[l] && area[l] <= max_area) out(y, x) = 1;
      }
  return out;
}
}  // namespace

TEST_CASE("fill_small_holes matches a label-propagation oracle on random masks") {
  random_engine g(31);
  for (int trial = 0; trial < 300; ++trial) {
    const index_t w = 1 + static_cast<index_t>(uniform_index(g, 14)),
                  h = 1 + static_cast<index_t>(uniform_index(g, 14));
    const double density = 0.3 + 0.6 * uniform01(g);
    image<std::uint8_t> mask(h, w);
    for (index_t i = 0; i < mask.size(); ++i) mask(i) = uniform01(g) < density ? 255 : 0;
    const auto max_area = static_cast<index_t>(uniform_index(g, 8));
    const image<std::uint8_t> expected = fill_by_propagation(mask, max_area);
    index_t changed = 0;
    for (index_t i = 0; i < mask.size(); ++i) changed += (expected(i) != mask(i)) ? 1 : 0;
    CHECK(fill_small_holes(view(mask), max_area) == changed);
    CHECK((mask == expected).all());
  }
}

TEST_CASE("fill_small_holes: a ring's hole, diagonal leaks, the border, bad input") {
  // A 5x5 ring (hole 3x3 = 9 pixels) and a pixel-wide diagonal gap: background is
  // 4-connected, so a hole touching another background pixel only by a corner stays a hole.
  image<std::uint8_t> ring = make_image<std::uint8_t>(7, 7, 0);
  for (index_t y = 1; y <= 5; ++y)
    for (index_t x = 1; x <= 5; ++x) ring(y, x) = (y == 1 || y == 5 || x == 1 || x == 5) ? 1 : 0;
  ring(1, 1) = 0;  // the ring's corner removed: the hole meets the outside only diagonally
  image<std::uint8_t> small = ring;
  CHECK(fill_small_holes(view(small), 8) == 0);  // 9 pixels: too big
  CHECK(fill_small_holes(view(small), 9) == 9);
  CHECK(small(3, 3) == 1);
  CHECK(small(1, 1) == 0);  // the outside is never filled
  // A hole that reaches the border is not a hole.
  image<std::uint8_t> open = make_image<std::uint8_t>(3, 3, 1);
  open(1, 0) = 0;
  CHECK(fill_small_holes(view(open), 100) == 0);
  image<std::uint8_t> empty;
  CHECK(fill_small_holes(view(empty), 5) == 0);
  CHECK_THROWS_NAMING(fill_small_holes(view(open), -1), "max_area");
}

TEST_CASE("a dropout at a hand rings the skeleton; filled, the arm ends in an end point") {
  // An arm 5 pixels wide ending at column 40, with one missing pixel near its end.
  image<std::uint8_t> arm = make_image<std::uint8_t>(50, 15, 0);
  for (index_t y = 5; y < 10; ++y)
    for (index_t x = 2; x < 41; ++x) arm(y, x) = 255;
  arm(7, 37) = 0;
  auto end_near_tip = [](const image<std::uint8_t>& mask) {
    for (const point2i& e : skeleton_end_points(thin(mask)))
      if (e.x() >= 36) return true;
    return false;
  };
  CHECK_FALSE(end_near_tip(arm));
  image<std::uint8_t> filled = arm;
  CHECK(fill_small_holes(view(filled), 4) == 1);
  CHECK(end_near_tip(filled));
}
