#pragma once
// Binary thinning (skeletons) and skeleton end points, for the hand candidates of
// sec. 7.3.3.2: "we find the endpoints of the foreground image skeleton".
//
// Thinning is Zhang & Suen's two-subiteration parallel algorithm (CACM 27(3), 1984):
// a boundary pixel with 2..6 foreground 8-neighbours and exactly one 0 -> 1
// transition around it is removed when it is a south-east boundary pixel (first
// subiteration) or a north-west one (second), until nothing changes. It keeps
// 8-connectivity and end points of elongated parts, with one known flaw we correct:
// a component two pixels thick (a 2x2 square, the core of an even-sized disc) is
// deleted entirely in one subiteration. Here, when every pixel of a connected
// component is marked at once, its first pixel in raster order survives, so no
// component ever vanishes (a blob thins to a point, which is a hand candidate too).
//
// Input: 8-bit, non-zero = foreground. Output: 255 on the skeleton, 0 elsewhere.
// Image borders count as background. Allocates a padded copy and pixel lists; the
// cost is O(foreground pixels x iterations), iterations ~ half the thickest part.

#include <articulate/core/coordinates.hpp>
#include <articulate/core/error.hpp>
#include <articulate/core/image.hpp>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace articulate {

/// Diagnostics of a thinning run.
struct thinning_result {
  index_t iterations = 0;       ///< passes (pairs of subiterations) until stable
  index_t skeleton_pixels = 0;  ///< foreground pixels left
};

namespace detail {
// Offsets of the 8 neighbours in the padded buffer, clockwise from north:
// P2 = N, P3 = NE, P4 = E, P5 = SE, P6 = S, P7 = SW, P8 = W, P9 = NW.
inline void neighbour_offsets(index_t stride, index_t (&o)[8]) {
  o[0] = -stride;
  o[1] = -stride + 1;
  o[2] = 1;
  o[3] = stride + 1;
  o[4] = stride;
  o[5] = stride - 1;
  o[6] = -1;
  o[7] = -stride - 1;
}
}  // namespace detail

/// Thins the foreground of `binary` into `skeleton` (same size; may not alias).
inline thinning_result thin(image_view<const std::uint8_t> binary,
                            image_view<std::uint8_t> skeleton) {
  constexpr std::string_view where = "articulate::thin";
  require_non_empty(binary, where, "binary");
  require_same_size(binary, image_view<const std::uint8_t>(skeleton), where, "skeleton");
  const index_t w = binary.width(), h = binary.height(), stride = w + 2;
  std::vector<std::uint8_t> on(static_cast<std::size_t>(stride * (h + 2)), 0);
  std::vector<std::uint8_t> marked(on.size(), 0);
  std::vector<std::uint32_t> visited(on.size(), 0);
  std::vector<index_t> alive, mark_list, stack;
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x)
      if (binary(x, y) != 0) {
        const index_t p = (y + 1) * stride + x + 1;
        on[static_cast<std::size_t>(p)] = 1;
        alive.push_back(p);
      }
  index_t o[8];
  detail::neighbour_offsets(stride, o);
  const auto at = [&](index_t p) { return on[static_cast<std::size_t>(p)] != 0; };
  std::uint32_t stamp = 0;
  // True when the 8-connected foreground component of p is entirely marked.
  const auto component_all_marked = [&](index_t start) {
    ++stamp;
    stack.clear();
    stack.push_back(start);
    visited[static_cast<std::size_t>(start)] = stamp;
    while (!stack.empty()) {
      const index_t p = stack.back();
      stack.pop_back();
      for (const index_t d : o) {
        const index_t q = p + d;
        const auto qi = static_cast<std::size_t>(q);
        if (!on[qi] || visited[qi] == stamp) continue;
        if (!marked[qi]) return false;
        visited[qi] = stamp;
        stack.push_back(q);
      }
    }
    return true;
  };

  thinning_result result;
  bool changed = true;
  while (changed) {
    changed = false;
    ++result.iterations;
    for (int sub = 0; sub < 2; ++sub) {
      mark_list.clear();
      for (const index_t p : alive) {
        bool n[8];
        int count = 0;
        for (int k = 0; k < 8; ++k) {
          n[k] = at(p + o[k]);
          count += n[k];
        }
        if (count < 2 || count > 6) continue;
        int transitions = 0;
        for (int k = 0; k < 8; ++k) transitions += !n[k] && n[(k + 1) % 8];
        if (transitions != 1) continue;
        // n[0] = P2 (N), n[2] = P4 (E), n[4] = P6 (S), n[6] = P8 (W).
        if (sub == 0 ? (n[0] && n[2] && n[4]) || (n[2] && n[4] && n[6])
                     : (n[0] && n[2] && n[6]) || (n[0] && n[4] && n[6]))
          continue;
        mark_list.push_back(p);
        marked[static_cast<std::size_t>(p)] = 1;
      }
      if (mark_list.empty()) continue;
      // Keep the raster-first pixel of any component that would vanish entirely.
      std::vector<index_t> keep;
      for (const index_t p : mark_list) {
        bool earlier = false, unmarked_neighbour = false;
        for (int k = 0; k < 8; ++k) {
          const auto q = static_cast<std::size_t>(p + o[k]);
          if (!on[q]) continue;
          if (!marked[q]) unmarked_neighbour = true;
          if (k == 0 || k == 1 || k == 6 || k == 7) earlier = true;  // N, NE, W, NW
        }
        if (!unmarked_neighbour && !earlier && component_all_marked(p)) keep.push_back(p);
      }
      for (const index_t p : keep) marked[static_cast<std::size_t>(p)] = 0;
      for (const index_t p : mark_list)
        if (marked[static_cast<std::size_t>(p)]) {
          on[static_cast<std::size_t>(p)] = 0;
          marked[static_cast<std::size_t>(p)] = 0;
          changed = true;
        }
      std::erase_if(alive, [&](index_t p) { return !at(p); });
    }
  }
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x)
      skeleton(x, y) = static_cast<std::uint8_t>(at((y + 1) * stride + x + 1) ? 255 : 0);
  result.skeleton_pixels = static_cast<index_t>(alive.size());
  return result;
}

/// Convenience: the skeleton as a new image.
[[nodiscard]] inline image<std::uint8_t> thin(image_view<const std::uint8_t> binary) {
  image<std::uint8_t> skeleton(binary.height(), binary.width());
  thin(binary, view(skeleton));
  return skeleton;
}

namespace detail {
// The 8 neighbours of a pixel, clockwise from north.
inline constexpr index_t ring_dx[8] = {0, 1, 1, 1, 0, -1, -1, -1},
                         ring_dy[8] = {-1, -1, 0, 1, 1, 1, 0, -1};
// Around skeleton pixel (x, y): how many neighbours are on the skeleton, and in how many
// contiguous runs (the crossing number; pixels outside the image are background).
struct ring_count {
  int neighbours = 0, runs = 0;
};
inline ring_count skeleton_ring(image_view<const std::uint8_t> skeleton, index_t x, index_t y) {
  bool n[8];
  ring_count c;
  for (int k = 0; k < 8; ++k) {
    const index_t nx = x + ring_dx[k], ny = y + ring_dy[k];
    n[k] = nx >= 0 && ny >= 0 && nx < skeleton.width() && ny < skeleton.height() &&
           skeleton(nx, ny) != 0;
    c.neighbours += n[k];
  }
  for (int k = 0; k < 8; ++k) c.runs += !n[k] && n[(k + 1) % 8];
  return c;
}
}  // namespace detail

/// End points of a skeleton (non-zero = skeleton), in raster order: pixels whose
/// skeleton neighbours form one contiguous run of at most two pixels around them (the
/// tip of a line, also where the last step is a diagonal-plus-orthogonal pair), and
/// isolated pixels (a part thinned to a point). Pixels outside the image are background.
[[nodiscard]] inline std::vector<point2i> skeleton_end_points(
    image_view<const std::uint8_t> skeleton) {
  constexpr std::string_view where = "articulate::skeleton_end_points";
  require_non_empty(skeleton, where, "skeleton");
  std::vector<point2i> ends;
  for (index_t y = 0; y < skeleton.height(); ++y)
    for (index_t x = 0; x < skeleton.width(); ++x) {
      if (skeleton(x, y) == 0) continue;
      const detail::ring_count c = detail::skeleton_ring(skeleton, x, y);
      if (c.neighbours == 0 || (c.runs == 1 && c.neighbours <= 2)) ends.emplace_back(x, y);
    }
  return ends;
}

/// For each of `points` (pixels of `skeleton`, e.g. its end points), the length in
/// 8-connected steps of the branch it lies on: the geodesic distance along the skeleton
/// to the nearest junction (a pixel where three or more branches meet), or to the
/// farthest pixel of its component when that has none. An arm ends a long branch; the
/// spurs a noisy silhouette grows end short ones (sec. 7.3.3.2's hand candidates). Throws
/// naming `points` for a point off the skeleton or outside it. O(component size) a point.
[[nodiscard]] inline std::vector<index_t> skeleton_branch_lengths(
    image_view<const std::uint8_t> skeleton, const std::vector<point2i>& points) {
  constexpr std::string_view where = "articulate::skeleton_branch_lengths";
  const index_t w = skeleton.width(), h = skeleton.height();
  const auto on = [&](index_t x, index_t y) {
    return x >= 0 && y >= 0 && x < w && y < h && skeleton(x, y) != 0;
  };
  for (const point2i& p : points)
    if (!on(p.x(), p.y())) {
      std::string at = "x=";  // appended, not concatenated: GCC 12 warns -Wrestrict falsely
      at.append(std::to_string(p.x())).append(" y=").append(std::to_string(p.y()));
      throw_invalid_argument(where, "points", "must be pixels of the skeleton", at);
    }
  std::vector<index_t> lengths;
  lengths.reserve(points.size());
  if (points.empty()) return lengths;
  image<std::int32_t> seen =
      image<std::int32_t>::Constant(h, w, -1);  // the point that last visited a pixel
  std::vector<std::pair<point2i, index_t>> queue;
  for (std::size_t e = 0; e < points.size(); ++e) {
    const auto id = static_cast<std::int32_t>(e);
    queue.assign(1, {points[e], 0});
    seen(points[e].y(), points[e].x()) = id;
    index_t length = 0;
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const auto [p, d] = queue[head];
      length = d;
      if (d > 0 && detail::skeleton_ring(skeleton, p.x(), p.y()).runs >= 3)
        break;  // breadth first: the nearest
      for (int k = 0; k < 8; ++k) {
        const index_t x = p.x() + detail::ring_dx[k], y = p.y() + detail::ring_dy[k];
        if (on(x, y) && seen(y, x) != id) {
          seen(y, x) = id;
          queue.push_back({point2i(x, y), d + 1});
        }
      }
    }
    lengths.push_back(length);
  }
  return lengths;
}

/// Removes spurs (side branches of at most `max_length` pixels ending in an end point)
/// from a skeleton in place, by morphological pruning (Gonzalez & Woods, sec. 9.5.8):
/// end points are peeled off max_length times, then the main branches that remain are
/// regrown max_length times inside the original skeleton, so their tips come back.
/// Noisy silhouettes give many short spurs, each a false hand candidate of sec. 7.3.3.2.
/// Limitations of the method: a branch within max_length of a regrown tip comes back
/// with it, and a whole component shorter than about 2 max_length disappears (an
/// isolated pixel stays). Returns the number of pixels removed. max_length >= 0.
inline index_t prune_spurs(image_view<std::uint8_t> skeleton, index_t max_length) {
  constexpr std::string_view where = "articulate::prune_spurs";
  require_non_empty(skeleton, where, "skeleton");
  require(max_length >= 0, where, "max_length", "must be >= 0", max_length);
  const index_t w = skeleton.width(), h = skeleton.height();
  const image<std::uint8_t> original = to_image(image_view<const std::uint8_t>(skeleton));
  image<std::uint8_t> pruned = (original.cast<int>() != 0).cast<std::uint8_t>();
  for (index_t step = 0; step < max_length; ++step) {
    std::vector<point2i> ends = skeleton_end_points(pruned);
    bool removed = false;
    for (const point2i& e : ends) {
      bool isolated = true;
      for (index_t dy = -1; dy <= 1 && isolated; ++dy)
        for (index_t dx = -1; dx <= 1; ++dx) {
          const index_t x = e.x() + dx, y = e.y() + dy;
          if ((dx || dy) && x >= 0 && y >= 0 && x < w && y < h && pruned(y, x)) isolated = false;
        }
      if (!isolated) {
        pruned(e.y(), e.x()) = 0;
        removed = true;
      }
    }
    if (!removed) break;
  }
  // Regrow from the tips of what is left, inside the original skeleton.
  image<std::uint8_t> grown = image<std::uint8_t>::Zero(h, w);
  std::vector<point2i> front = skeleton_end_points(pruned);
  for (const point2i& p : front) grown(p.y(), p.x()) = 1;
  for (index_t step = 0; step < max_length && !front.empty(); ++step) {
    std::vector<point2i> next;
    for (const point2i& p : front)
      for (index_t dy = -1; dy <= 1; ++dy)
        for (index_t dx = -1; dx <= 1; ++dx) {
          const index_t x = p.x() + dx, y = p.y() + dy;
          if (x < 0 || y < 0 || x >= w || y >= h) continue;
          if (original(y, x) == 0 || pruned(y, x) || grown(y, x)) continue;
          grown(y, x) = 1;
          next.emplace_back(x, y);
        }
    front.swap(next);
  }
  index_t removed = 0;
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x) {
      const bool keep = pruned(y, x) || grown(y, x);
      if (original(y, x) && !keep) ++removed;
      skeleton(x, y) = static_cast<std::uint8_t>(keep ? 255 : 0);
    }
  return removed;
}

}  // namespace articulate
