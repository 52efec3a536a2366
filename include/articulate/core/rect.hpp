#pragma once
// Integer pixel rectangles: regions of interest, dirty regions, bounding boxes.

#include <articulate/core/coordinates.hpp>

#include <algorithm>
#include <limits>

namespace articulate {

namespace detail {
/// a + b, saturated at the limits of index_t (never signed overflow).
[[nodiscard]] constexpr index_t saturating_add(index_t a, index_t b) noexcept {
  index_t r = 0;
  if (__builtin_add_overflow(a, b, &r))
    return b > 0 ? std::numeric_limits<index_t>::max() : std::numeric_limits<index_t>::min();
  return r;
}
/// a - b, saturated at the limits of index_t.
[[nodiscard]] constexpr index_t saturating_sub(index_t a, index_t b) noexcept {
  index_t r = 0;
  if (__builtin_sub_overflow(a, b, &r))
    return b < 0 ? std::numeric_limits<index_t>::max() : std::numeric_limits<index_t>::min();
  return r;
}
/// a * b for a, b >= 0, saturated at the largest index_t.
[[nodiscard]] constexpr index_t saturating_mul(index_t a, index_t b) noexcept {
  index_t r = 0;
  if (__builtin_mul_overflow(a, b, &r)) return std::numeric_limits<index_t>::max();
  return r;
}
}  // namespace detail

/// Half-open pixel rectangle: columns [x, x + width), rows [y, y + height).
/// Any field values are allowed: the ends and the area saturate at the limits of index_t
/// instead of overflowing, so a huge rectangle still compares, clips and is rejected by
/// image_view::sub like any other that does not fit.
struct rect {
  index_t x = 0;
  index_t y = 0;
  index_t width = 0;
  index_t height = 0;

  [[nodiscard]] constexpr bool empty() const noexcept { return width <= 0 || height <= 0; }
  [[nodiscard]] constexpr index_t area() const noexcept {
    return empty() ? 0 : detail::saturating_mul(width, height);
  }
  /// One past the last column, saturated.
  [[nodiscard]] constexpr index_t right() const noexcept {
    return detail::saturating_add(x, width);
  }
  /// One past the last row, saturated.
  [[nodiscard]] constexpr index_t bottom() const noexcept {
    return detail::saturating_add(y, height);
  }
  [[nodiscard]] constexpr bool contains(index_t px, index_t py) const noexcept {
    return px >= x && px < right() && py >= y && py < bottom();
  }
  friend constexpr bool operator==(const rect&, const rect&) = default;
};

/// The common part of two rectangles (empty, with zero size, when they do not meet).
[[nodiscard]] constexpr rect intersect(const rect& a, const rect& b) noexcept {
  const index_t x0 = std::max(a.x, b.x), y0 = std::max(a.y, b.y);
  const index_t x1 = std::min(a.right(), b.right()), y1 = std::min(a.bottom(), b.bottom());
  if (x1 <= x0 || y1 <= y0) return rect{x0, y0, 0, 0};
  return rect{x0, y0, detail::saturating_sub(x1, x0), detail::saturating_sub(y1, y0)};
}

/// The smallest rectangle holding both; an empty operand is ignored.
[[nodiscard]] constexpr rect unite(const rect& a, const rect& b) noexcept {
  if (a.empty()) return b;
  if (b.empty()) return a;
  const index_t x0 = std::min(a.x, b.x), y0 = std::min(a.y, b.y);
  const index_t x1 = std::max(a.right(), b.right()), y1 = std::max(a.bottom(), b.bottom());
  return rect{x0, y0, detail::saturating_sub(x1, x0), detail::saturating_sub(y1, y0)};
}

}  // namespace articulate
