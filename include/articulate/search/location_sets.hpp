#pragma once
// Relative-location sets R^i_j (thesis sec. 4.2-4.3, Fig. 4.1b, Fig. 4.3): the pixel offsets
// a child joint may take relative to its parent. P_model is not modelled explicitly; all
// poses satisfying these parent-child constraints are equally likely (sec. 4.3). Two
// shapes are provided: a rectangular grid (extent and step) and a polar grid (lengths x
// angles over an angular range). Root location sets: a rectangle, a mask or an anchor.

#include <articulate/core/coordinates.hpp>
#include <articulate/core/error.hpp>
#include <articulate/core/image.hpp>
#include <articulate/core/rect.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string_view>
#include <vector>

namespace articulate::search {

/// Offsets (x0 + k*step, y0 + m*step) for every point of the grid inside
/// [x0, x0 + width) x [y0, y0 + height) — a rectangle relative to the parent joint.
struct rect_grid {
  index_t x0 = 0, y0 = 0;         ///< top-left offset (pixels)
  index_t width = 1, height = 1;  ///< extent (pixels)
  index_t step = 4;               ///< grid spacing; 4 px for torso and head (sec. 4.6)
};

/// Offsets at `lengths` radii evenly spaced in [min_length, max_length] and `angles` angles
/// evenly spaced over [start_angle, start_angle + range] (the end point is left out when the
/// range is a full turn, so no offset repeats). Angles in radians, image axes (y down).
struct polar_grid {
  double min_length = 10.0, max_length = 60.0;
  index_t lengths = 6;  ///< 6 lengths (sec. 4.6)
  double start_angle = 0.0;
  double range = 2.0 * std::numbers::pi;  ///< 360 deg for hands, 90 deg elbows
  index_t angles = 32;                    ///< 32 (hands) or 20 (elbows), sec. 4.6
};

/// Duplicate offsets (rounding may merge polar points) are removed, order kept.
inline std::vector<point2i> unique_offsets(const std::vector<point2i>& in) {
  std::vector<point2i> out;
  out.reserve(in.size());
  for (const auto& p : in)
    if (std::find(out.begin(), out.end(), p) == out.end()) out.push_back(p);
  return out;
}

[[nodiscard]] inline std::vector<point2i> offsets(const rect_grid& g) {
  constexpr std::string_view where = "articulate::search::offsets(rect_grid)";
  require(g.width > 0, where, "width", "must be > 0", g.width);
  require(g.height > 0, where, "height", "must be > 0", g.height);
  require(g.step > 0, where, "step", "must be > 0", g.step);
  std::vector<point2i> out;
  for (index_t y = 0; y < g.height; y += g.step)
    for (index_t x = 0; x < g.width; x += g.step) out.emplace_back(g.x0 + x, g.y0 + y);
  return out;
}

[[nodiscard]] inline std::vector<point2i> offsets(const polar_grid& g) {
  constexpr std::string_view where = "articulate::search::offsets(polar_grid)";
  require_finite(g.min_length, where, "min_length");
  require_finite(g.max_length, where, "max_length");
  require_finite(g.start_angle, where, "start_angle");
  require_finite(g.range, where, "range");
  require(g.min_length >= 0.0, where, "min_length", "must be >= 0", g.min_length);
  require(g.max_length >= g.min_length, where, "max_length", "must be >= min_length", g.max_length);
  require(g.lengths > 0, where, "lengths", "must be > 0", g.lengths);
  require(g.angles > 0, where, "angles", "must be > 0", g.angles);
  require(g.range >= 0.0, where, "range", "must be >= 0", g.range);
  const bool full_turn = g.range >= 2.0 * std::numbers::pi - 1e-9;
  const double da =
      g.angles == 1 ? 0.0 : g.range / static_cast<double>(full_turn ? g.angles : g.angles - 1);
  const double dl =
      g.lengths == 1 ? 0.0 : (g.max_length - g.min_length) / static_cast<double>(g.lengths - 1);
  std::vector<point2i> out;
  for (index_t a = 0; a < g.angles; ++a) {
    const double t = g.start_angle + da * static_cast<double>(a);
    for (index_t l = 0; l < g.lengths; ++l) {
      const double r = g.min_length + dl * static_cast<double>(l);
      out.emplace_back(static_cast<index_t>(std::lround(r * std::cos(t))),
                       static_cast<index_t>(std::lround(r * std::sin(t))));
    }
  }
  return unique_offsets(out);
}

/// Where the root joint may be: every pixel of a rectangle, every non-zero pixel of a mask
/// (of the image's size), or one anchor point (e.g. a detected face, sec. 3.2.2 / 4.8).
struct root_locations {
  enum class kind { rectangle, mask, anchor } type = kind::rectangle;
  rect region{};                     ///< kind::rectangle (clipped to the image)
  image<std::uint8_t> allowed;       ///< kind::mask: non-zero = allowed
  point2i anchor = point2i::Zero();  ///< kind::anchor

  static root_locations in_rectangle(rect r) {
    root_locations s;
    s.type = kind::rectangle;
    s.region = r;
    return s;
  }
  static root_locations in_mask(image<std::uint8_t> m) {
    root_locations s;
    s.type = kind::mask;
    s.allowed = std::move(m);
    return s;
  }
  static root_locations at(point2i p) {
    root_locations s;
    s.type = kind::anchor;
    s.anchor = p;
    return s;
  }
};

/// The pixels of `s` inside a width x height image, row by row. Throws naming 'root' when
/// a mask has the wrong size; the list may be empty (that is a search status, not an error).
[[nodiscard]] inline std::vector<point2i> root_pixels(const root_locations& s, index_t width,
                                                      index_t height) {
  constexpr std::string_view where = "articulate::search::root_pixels";
  std::vector<point2i> out;
  switch (s.type) {
    case root_locations::kind::rectangle: {
      const rect r = intersect(s.region, rect{0, 0, width, height});
      for (index_t y = r.y; y < r.bottom(); ++y)
        for (index_t x = r.x; x < r.right(); ++x) out.emplace_back(x, y);
      break;
    }
    case root_locations::kind::mask: {
      require(
          s.allowed.cols() == width && s.allowed.rows() == height, where, "root",
          "mask must have the image's size " + std::to_string(width) + "x" + std::to_string(height),
          std::to_string(s.allowed.cols()) + "x" + std::to_string(s.allowed.rows()));
      for (index_t y = 0; y < height; ++y)
        for (index_t x = 0; x < width; ++x)
          if (s.allowed(y, x) != 0) out.emplace_back(x, y);
      break;
    }
    case root_locations::kind::anchor:
      if (s.anchor.x() >= 0 && s.anchor.y() >= 0 && s.anchor.x() < width && s.anchor.y() < height)
        out.push_back(s.anchor);
      break;
  }
  return out;
}

}  // namespace articulate::search
