#include <articulate/core/image.hpp>
#include <articulate/core/random.hpp>
#include <articulate/render/row_spans.hpp>

#include "test_support.hpp"

#include <vector>

using namespace articulate;

TEST_CASE("row_spans: each row is the hull of its runs, clipped to the frame") {
  random_engine g(12);
  for (int k = 0; k < 200; ++k) {
    // Frames also left of column 0 (alignment rounds negative columns down too).
    const rect frame{static_cast<index_t>(uniform_index(g, 20)) - 10,
                     static_cast<index_t>(uniform_index(g, 10)),
                     static_cast<index_t>(1 + uniform_index(g, 30)),
                     static_cast<index_t>(1 + uniform_index(g, 20))};
    row_spans s;
    s.reset(rect{0, 0, 50, 50});  // reuse: a reset forgets everything
    s.add(3, 0, 40);
    s.reset(frame);
    CHECK(s.empty());
    CHECK(region_bounds(s).empty());
    // Oracle: a membership image of the hulls, built pixel by pixel.
    image<int> lo = image<int>::Constant(60, 1, 1000), hi = image<int>::Constant(60, 1, -1000);
    const int n = static_cast<int>(uniform_index(g, 8));
    // Every other trial adds the runs in two batches through add_all (a part's coverage).
    struct run {
      index_t y, x0, x1;
    };
    std::vector<run> batch;
    for (int i = 0; i < n; ++i) {
      const auto y = static_cast<index_t>(uniform_index(g, 40));
      const auto x0 = static_cast<index_t>(uniform_index(g, 60)) - 15;
      const index_t x1 = x0 + static_cast<index_t>(uniform_index(g, 12));
      if (k % 2 == 0) {
        s.add(y, x0, x1);
      } else {
        batch.push_back({y, x0, x1});
        if (i == n / 2 || i == n - 1) {
          s.add_all(batch.begin(), batch.end());
          batch.clear();
        }
      }
      const index_t c0 = std::max(x0, frame.x), c1 = std::min(x1, frame.right());
      if (y >= frame.y && y < frame.bottom() && c0 < c1) {
        lo(y, 0) = std::min(lo(y, 0), static_cast<int>(c0));
        hi(y, 0) = std::max(hi(y, 0), static_cast<int>(c1));
      }
    }
    index_t area = 0;
    std::vector<index_t> rows;
    for_each_run(s, [&](index_t y, index_t x0, index_t x1) {
      REQUIRE(lo(y, 0) == x0);
      REQUIRE(hi(y, 0) == x1);
      area += x1 - x0;
      rows.push_back(y);
    });
    index_t expected_area = 0;
    std::vector<index_t> expected_rows;
    for (index_t y = 0; y < 60; ++y)
      if (lo(y, 0) < hi(y, 0)) {
        expected_area += hi(y, 0) - lo(y, 0);
        expected_rows.push_back(y);
      }
    CHECK(rows == expected_rows);
    CHECK(area == expected_area);
    CHECK(s.area() == expected_area);
    CHECK(s.empty() == expected_rows.empty());
    if (!expected_rows.empty()) {
      const rect b = region_bounds(s);
      CHECK(b.y == expected_rows.front());
      CHECK(b.bottom() == expected_rows.back() + 1);
      int left = 1000, right = -1000;
      for (index_t y : expected_rows) {
        left = std::min(left, lo(y, 0));
        right = std::max(right, hi(y, 0));
      }
      CHECK(b.x == left);  // tight: the columns the runs reach, not the frame's
      CHECK(b.right() == right);
    }
    // align_columns(m): each run grows to the m-blocks it touches, clipped to the
    // frame, and to nothing more (oracle: the blocks of the runs' pixels, one by one).
    const auto m = static_cast<index_t>(1 + uniform_index(g, 9));
    s.align_columns(m);
    const auto block = [&](index_t x) { return (x >= 0 ? x : x - m + 1) / m; };  // floor(x / m)
    for (index_t y = 0; y < 60; ++y) {
      if (!(lo(y, 0) < hi(y, 0))) {
        if (y >= frame.y && y < frame.bottom()) CHECK(s.row(y).first >= s.row(y).second);
        continue;
      }
      const index_t x0 = std::max(frame.x, block(lo(y, 0)) * m);
      const index_t x1 = std::min(frame.right(), (block(hi(y, 0) - 1) + 1) * m);
      CHECK(s.row(y) == std::pair<index_t, index_t>{x0, x1});
    }
    if (!expected_rows.empty()) {
      index_t left = 1000, right = -1000;
      for (index_t y : expected_rows) {
        left = std::min(left, s.row(y).first);
        right = std::max(right, s.row(y).second);
      }
      CHECK(region_bounds(s) == rect{left, expected_rows.front(), right - left,
                                     expected_rows.back() + 1 - expected_rows.front()});
    }
  }
}

TEST_CASE("row_spans: a rect is the region of full rows") {
  const rect r{2, 3, 4, 2};
  std::vector<std::array<index_t, 3>> runs;
  for_each_run(r, [&](index_t y, index_t x0, index_t x1) { runs.push_back({y, x0, x1}); });
  CHECK(runs == std::vector<std::array<index_t, 3>>{{3, 2, 6}, {4, 2, 6}});
  CHECK(region_bounds(r) == r);
  int calls = 0;
  for_each_run(rect{}, [&](index_t, index_t, index_t) { ++calls; });
  row_spans empty_frame;
  empty_frame.reset(rect{5, 5, 0, 3});
  empty_frame.add(6, 0, 10);  // outside an empty frame: ignored
  for_each_run(empty_frame, [&](index_t, index_t, index_t) { ++calls; });
  CHECK(calls == 0);
  row_spans s;
  s.reset(rect{0, 0, 8, 8});
  CHECK_THROWS_NAMING(s.align_columns(0), "multiple");
  CHECK_THROWS_NAMING(s.align_columns(-8), "multiple");
}
