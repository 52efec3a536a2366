#pragma once
// Filling small holes in a binary mask: every region of background pixels (4-connected)
// that does not reach the image border and has at most `max_area` pixels becomes
// foreground.
//
// Why: depth sensors drop pixels inside the body (the bundled sequences lose 2 % of
// them, a Kinect more at edges and on dark cloth). Each dropout is a hole in the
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
/// is negative. O(pixels).
inline index_t fill_small_holes(image_view<std::uint8_t> binary, index_t max_area) {
  require(max_area >= 0, "articulate::fill_small_holes", "max_area", "must be >= 0", max_area);
  const index_t w = binary.width(), h = binary.height();
  if (w == 0 || h == 0 || max_area == 0) return 0;
  image<std::uint8_t> seen = image<std::uint8_t>::Zero(h, w);
  std::vector<index_t> region;  // y * w + x of the region being flooded
  index_t filled = 0;
  for (index_t y0 = 0; y0 < h; ++y0)
    for (index_t x0 = 0; x0 < w; ++x0) {
      if (binary(x0, y0) != 0 || seen(y0, x0) != 0) continue;
      region.assign(1, y0 * w + x0);
      seen(y0, x0) = 1;
      bool border = false;
      for (std::size_t i = 0; i < region.size(); ++i) {
        const index_t x = region[i] % w, y = region[i] / w;
        border = border || x == 0 || y == 0 || x == w - 1 || y == h - 1;
        const index_t nx[4] = {x - 1, x + 1, x, x}, ny[4] = {y, y, y - 1, y + 1};
        for (int k = 0; k < 4; ++k)
          if (nx[k] >= 0 && ny[k] >= 0 && nx[k] < w && ny[k] < h && binary(nx[k], ny[k]) == 0 &&
              seen(ny[k], nx[k]) == 0) {
            seen(ny[k], nx[k]) = 1;
            region.push_back(ny[k] * w + nx[k]);
          }
      }
      if (border || static_cast<index_t>(region.size()) > max_area) continue;
      for (const index_t i : region) binary(i % w, i / w) = 1;
      filled += static_cast<index_t>(region.size());
    }
  return filled;
}

}  // namespace articulate
