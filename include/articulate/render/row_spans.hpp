#pragma once
// Pixel regions given row by row, for dirty regions that follow the shape of what
// changed (sec. 7.3.5's per-iteration re-render and re-score).
//
// When an MCMC move changes a forearm, the pixels whose rendered depth can change are
// those the old or the new forearm covers. Their bounding rectangle is mostly empty
// for a slanted limb; the per-row hull of the two coverages is not. row_spans holds,
// for each row of a frame rectangle, one half-open run [lo, hi) (the hull of every run
// added to that row; possibly empty).
//
// A rect is the special region whose every row is [x, right()). Code that walks a
// region (the renderer's draw, the likelihood's sums) is written once against the two
// free functions region_bounds() and region_row(), and takes either kind.

#include <articulate/core/coordinates.hpp>
#include <articulate/core/error.hpp>
#include <articulate/core/rect.hpp>
#include <articulate/render/raster.hpp>

#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

namespace articulate {

class row_spans {
 public:
  row_spans() = default;

  /// Makes every row of `frame` empty; later runs are clipped to `frame`. Reuses the
  /// storage (allocates only when `frame` has more rows than ever before).
  void reset(const rect& frame) {
    frame_ = frame.empty() ? rect{} : frame;
    const auto rows = static_cast<std::size_t>(frame_.height);
    if (lo_.size() < rows) {
      lo_.resize(rows);
      hi_.resize(rows);
    }
    std::fill_n(lo_.begin(), rows, frame_.right());
    std::fill_n(hi_.begin(), rows, frame_.x);
    first_ = frame_.bottom();
    last_ = frame_.y;
    left_ = frame_.right();
    right_ = frame_.x;
  }

  /// Widens row y's run to hold [x0, x1) (clipped to the frame; nothing outside it).
  void add(index_t y, index_t x0, index_t x1) noexcept {
    const struct {
      index_t y, x0, x1;
    } run{y, x0, x1};
    add_all(&run, &run + 1);
  }

  /// add(r.y, r.x0, r.x1) for every r in [first, last) (a part's coverage), with the bounds
  /// kept in registers across the runs.
  template <class It>
  void add_all(It first, It last) noexcept {
    // Everything in locals: the stores to the runs could alias the members as far as the
    // compiler knows, which would reload them on every run.
    index_t top = first_, bottom = last_, left = left_, right = right_;
    const index_t fy0 = frame_.y, fy1 = frame_.bottom(), fx0 = frame_.x, fx1 = frame_.right();
    index_t* const lo_row = lo_.data();
    index_t* const hi_row = hi_.data();
    for (; first != last; ++first) {
      const index_t y = first->y;
      if (y < fy0 || y >= fy1) continue;
      const index_t x0 = std::max(first->x0, fx0), x1 = std::min(first->x1, fx1);
      if (x0 >= x1) continue;
      const auto i = static_cast<std::size_t>(y - fy0);
      lo_row[i] = std::min(lo_row[i], x0);
      hi_row[i] = std::max(hi_row[i], x1);
      top = std::min(top, y);
      bottom = std::max(bottom, y + 1);
      left = std::min(left, x0);
      right = std::max(right, x1);
    }
    first_ = top;
    last_ = bottom;
    left_ = left;
    right_ = right;
  }

  /// Widens every non-empty run to whole blocks of `multiple` columns (block edges at
  /// the multiples of `multiple`, clipped to the frame): vector loops over the region
  /// then run whole vectors, with no scalar remainder. Only for uses where any superset
  /// of the region is as good (a dirty region may always grow). Throws naming `multiple`
  /// unless it is >= 1.
  void align_columns(index_t multiple) {
    require(multiple >= 1, "articulate::row_spans::align_columns", "multiple", "must be >= 1",
            multiple);
    // A power of two rounds by masks (two's complement: x & -m is floor(x / m) m).
    const bool masks = (multiple & (multiple - 1)) == 0;
    index_t left = left_, right = right_;
    const index_t fx0 = frame_.x, fx1 = frame_.right();  // locals: see add_all
    const index_t fy0 = frame_.y;
    index_t* const lo_row = lo_.data();
    index_t* const hi_row = hi_.data();
    for (index_t i = first_ - fy0, end = last_ - fy0; i < end; ++i) {
      const index_t a = lo_row[i], b = hi_row[i];
      if (a >= b) continue;
      const index_t lo =
          masks ? a & -multiple : static_cast<index_t>(raster::floor_div(a, multiple) * multiple);
      const index_t hi = masks ? (b + multiple - 1) & -multiple
                               : static_cast<index_t>(raster::ceil_div(b, multiple) * multiple);
      const index_t clipped_lo = std::max(fx0, lo), clipped_hi = std::min(fx1, hi);
      lo_row[i] = clipped_lo;
      hi_row[i] = clipped_hi;
      left = std::min(left, clipped_lo);
      right = std::max(right, clipped_hi);
    }
    left_ = left;
    right_ = right;
  }

  /// The frame rectangle given to reset().
  [[nodiscard]] const rect& frame() const noexcept { return frame_; }
  /// Rows [first_row(), last_row()) and columns [first_column(), last_column()) hold
  /// every non-empty run.
  [[nodiscard]] index_t first_row() const noexcept { return first_; }
  [[nodiscard]] index_t last_row() const noexcept { return last_; }
  [[nodiscard]] index_t first_column() const noexcept { return left_; }
  [[nodiscard]] index_t last_column() const noexcept { return right_; }
  [[nodiscard]] bool empty() const noexcept { return first_ >= last_; }

  /// Row y's run [first, second) (empty when first >= second); y must be in the frame.
  [[nodiscard]] std::pair<index_t, index_t> row(index_t y) const noexcept {
    const auto i = static_cast<std::size_t>(y - frame_.y);
    return {lo_[i], hi_[i]};
  }

  /// Pixels in the region.
  [[nodiscard]] index_t area() const noexcept {
    index_t n = 0;
    for (index_t y = first_; y < last_; ++y) {
      const auto [lo, hi] = row(y);
      n += std::max<index_t>(0, hi - lo);
    }
    return n;
  }

 private:
  rect frame_{};
  std::vector<index_t> lo_, hi_;
  index_t first_ = 0, last_ = 0;  // rows holding runs
  index_t left_ = 0, right_ = 0;  // columns holding runs
};

/// The bounding rectangle of the region.
[[nodiscard]] constexpr rect region_bounds(const rect& r) noexcept { return r; }
[[nodiscard]] inline rect region_bounds(const row_spans& s) noexcept {
  if (s.empty()) return rect{};
  return rect{s.first_column(), s.first_row(), s.last_column() - s.first_column(),
              s.last_row() - s.first_row()};
}

/// The run of row y (inside region_bounds) that belongs to the region.
[[nodiscard]] constexpr std::pair<index_t, index_t> region_row(const rect& r, index_t) noexcept {
  return {r.x, r.right()};
}
[[nodiscard]] inline std::pair<index_t, index_t> region_row(const row_spans& s,
                                                            index_t y) noexcept {
  return s.row(y);
}

/// Calls f(y, x0, x1) for every non-empty run of the region, top to bottom.
template <class Region, class F>
void for_each_run(const Region& region, F&& f) {
  const rect b = region_bounds(region);
  for (index_t y = b.y; y < b.bottom(); ++y) {
    const auto [x0, x1] = region_row(region, y);
    if (x0 < x1) f(y, x0, x1);
  }
}

}  // namespace articulate
