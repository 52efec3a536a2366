#pragma once
// Filling small holes in a binary mask: every region of background pixels (4-connected)
// that does not reach the image border and has at most `max_area` pixels becomes
// foreground.
//
// Why: depth sensors drop pixels inside the body (a Kinect more at edges and on dark
// cloth). Each dropout is a hole in the
// foreground, and thinning (thinning.hpp) draws a ring around every hole, so a hand
// with one missing pixel ends its arm's skeleton in a loop, not an end point, and is no
// hand candidate (sec. 7.3.3.2). Filling the holes a dropout makes, and only those,
// restores the end points without closing real gaps (the space between an arm and the
// torso is larger, and it reaches the border more often than not).
//
// Background is 4-connected so that foreground is 8-connected, as the skeleton is.

#include <articulate/core/coordinates.hpp>
#include <articulate/core/error.hpp>
#include <articulate/core/image.hpp>

#include <cstdint>
#include <vector>

namespace articulate {

/// Sets to 1 the pixels of every hole of `binary` (non-zero = foreground) with at most
/// `max_area` pixels; returns the number of pixels filled. Throws naming `max_area` if it
/// is negative. The background is labelled by its runs (one per row and gap, joined where
/// runs of adjacent rows overlap, by union-find), so the cost is one pass over the pixels
/// plus the runs, not a flood of the whole background.
inline index_t fill_small_holes(image_view<std::uint8_t> binary, index_t max_area) {
  require(max_area >= 0, "articulate::fill_small_holes", "max_area", "must be >= 0", max_area);
  const index_t w = binary.width(), h = binary.height();
  if (w == 0 || h == 0 || max_area == 0) return 0;
  struct run {
    index_t y, x0, x1;
  };
  std::vector<run> runs;
  std::vector<std::size_t> row_start(static_cast<std::size_t>(h) + 1);
  for (index_t y = 0; y < h; ++y) {
    row_start[static_cast<std::size_t>(y)] = runs.size();
    const std::uint8_t* row = binary.row(y);
    for (index_t x = 0; x < w;) {
      if (row[x] != 0) {
        ++x;
        continue;
      }
      const index_t x0 = x;
      while (x < w && row[x] == 0) ++x;
      runs.push_back({y, x0, x});
    }
  }
  row_start[static_cast<std::size_t>(h)] = runs.size();
  std::vector<std::size_t> parent(runs.size());
  for (std::size_t i = 0; i < parent.size(); ++i) parent[i] = i;
  const auto root = [&](std::size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];  // path halving
    return i;
  };
  // 4-connected: runs of adjacent rows join where their columns overlap.
  for (index_t y = 1; y < h; ++y) {
    std::size_t a = row_start[static_cast<std::size_t>(y - 1)],
                b = row_start[static_cast<std::size_t>(y)];
    const std::size_t a_end = b, b_end = row_start[static_cast<std::size_t>(y) + 1];
    while (a < a_end && b < b_end) {
      if (runs[a].x0 < runs[b].x1 && runs[b].x0 < runs[a].x1) {
        const std::size_t ra = root(a), rb = root(b);
        if (ra != rb) parent[ra] = rb;
      }
      if (runs[a].x1 < runs[b].x1)
        ++a;
      else
        ++b;
    }
  }
  std::vector<index_t> area(runs.size(), 0);
  std::vector<unsigned char> border(runs.size(), 0);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const run& r = runs[i];
    const std::size_t k = root(i);
    area[k] += r.x1 - r.x0;
    border[k] |= (r.y == 0 || r.y == h - 1 || r.x0 == 0 || r.x1 == w) ? 1 : 0;
  }
  index_t filled = 0;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::size_t k = root(i);
    if (border[k] || area[k] > max_area) continue;
    std::uint8_t* row = binary.row(runs[i].y);
    for (index_t x = runs[i].x0; x < runs[i].x1; ++x) row[x] = 1;
    filled += runs[i].x1 - runs[i].x0;
  }
  return filled;
}

}  // namespace articulate
