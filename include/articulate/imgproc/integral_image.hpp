#pragma once
// Integral images (summed-area tables) with rectangle and disc sums.
//
// The table holds S(x, y) = sum of pixels in columns [0, x) and rows [0, y), so a
// rectangle sum is four look-ups and a disc sum is one row-span difference per row
// of the disc (O(radius) per query, independent of the area). The disc sums are
// the foreground / skin "dot" features of eq. 5.8 (and the pair contrast of eq. 5.9):
// f_fgdot = sum over pixels p with |p - c| < r of Fg(p), "computed efficiently using an
// integral image" (sec. 5.3.3). Rectangle occupancies give P_limb of sec. 4.7.2.
//
// Every query is clipped to the image, and a matching *_count returns the number of
// pixels actually summed so that occupancies can be normalised near the borders.
//
// Accumulator: double (default) is exact for 8-bit input up to 2^53 / 65025 pixels
// even for squared sums (a 4K frame is 8.3 Mpixel), int64 likewise; narrower types are
// the caller's risk. Squared = true accumulates pixel^2 (for variances).
// Building allocates (width + 1) x (height + 1) accumulators; queries allocate nothing.

#include <articulate/core/error.hpp>
#include <articulate/core/image.hpp>
#include <articulate/core/rect.hpp>
#include <articulate/core/simd_dispatch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

namespace articulate {

/// Summed-area table of an image (Squared = false) or of its squared pixels (true).
template <class Accumulator = double, bool Squared = false>
class integral_image {
  static_assert(std::is_arithmetic_v<Accumulator>, "integral_image: accumulator must be a number");

 public:
  using accumulator_type = Accumulator;

  /// An empty table (0 x 0 image): every sum is 0.
  integral_image() : table_(image<Accumulator>::Zero(1, 1)) {}

  /// Builds the table of `input` (any image or view of numbers; may be empty).
  template <image_like Input>
  explicit integral_image(const Input& input) {
    assign(input);
  }

  /// Rebuilds the table for `input`, reusing the storage when the size is unchanged
  /// (no allocation per frame in a tracking loop).
  template <image_like Input>
  void assign(const Input& input) {
    using T = pixel_type_t<Input>;
    static_assert(std::is_arithmetic_v<T>, "integral_image: pixels must be numbers");
    static_assert(std::is_floating_point_v<Accumulator> || std::is_integral_v<T>,
                  "integral_image: an integer accumulator needs integer pixels");
    const image_view<const T> in = as_const_view(input);
    const index_t w = in.width(), h = in.height();
    table_.resize(h + 1, w + 1);
    table_.row(0).setZero();
    if constexpr (std::is_integral_v<T>) {
      // Exact integer row prefix sums, in 32 bits when a row cannot overflow them.
      const double max_pixel = std::max(std::abs(double(std::numeric_limits<T>::max())),
                                        std::abs(double(std::numeric_limits<T>::lowest())));
      const double max_term = Squared ? max_pixel * max_pixel : max_pixel;
      if (max_term * double(w) < 2147483647.0) {
        build_integral<std::int32_t>(in);
      } else {
        build_integral<std::int64_t>(in);
      }
    } else {
      build_real(in);
    }
  }

  [[nodiscard]] index_t width() const noexcept { return table_.cols() - 1; }
  [[nodiscard]] index_t height() const noexcept { return table_.rows() - 1; }
  /// The (height + 1) x (width + 1) table: table()(y, x) = sum over [0, x) x [0, y).
  [[nodiscard]] const image<Accumulator>& table() const noexcept { return table_; }

  /// Sum over the rectangle r clipped to the image (0 when they do not meet).
  [[nodiscard]] Accumulator sum(const rect& r) const noexcept {
    const rect c = intersect(r, rect{0, 0, width(), height()});
    if (c.empty()) return Accumulator(0);
    return static_cast<Accumulator>(table_(c.bottom(), c.right()) - table_(c.y, c.right()) -
                                    table_(c.bottom(), c.x) + table_(c.y, c.x));
  }
  /// Number of pixels of r inside the image.
  [[nodiscard]] index_t count(const rect& r) const noexcept {
    return intersect(r, rect{0, 0, width(), height()}).area();
  }
  /// Mean over the clipped rectangle (0 when it is empty).
  [[nodiscard]] double mean(const rect& r) const noexcept {
    const index_t n = count(r);
    return n == 0 ? 0.0 : static_cast<double>(sum(r)) / static_cast<double>(n);
  }

  /// Sum over the pixels p with |p - c| < radius (eq. 5.8; pixel centres at integers),
  /// clipped to the image. Throws unless the centre is finite and radius >= 0.
  [[nodiscard]] Accumulator disc_sum(double centre_x, double centre_y, double radius) const {
    Accumulator total(0);
    for_each_disc_span(centre_x, centre_y, radius, "articulate::integral_image::disc_sum",
                       [&](index_t y, index_t x0, index_t x1) {
                         total =
                             static_cast<Accumulator>(total + table_(y + 1, x1) - table_(y, x1) -
                                                      table_(y + 1, x0) + table_(y, x0));
                       });
    return total;
  }
  /// Number of pixels the matching disc_sum adds up.
  [[nodiscard]] index_t disc_count(double centre_x, double centre_y, double radius) const {
    index_t n = 0;
    for_each_disc_span(centre_x, centre_y, radius, "articulate::integral_image::disc_count",
                       [&](index_t, index_t x0, index_t x1) { n += x1 - x0; });
    return n;
  }
  /// Mean over the clipped disc (0 when no pixel of it lies in the image): the
  /// occupancy of eq. 5.8 for a 0/1 mask.
  [[nodiscard]] double disc_mean(double centre_x, double centre_y, double radius) const {
    double total = 0;
    index_t n = 0;
    for_each_disc_span(centre_x, centre_y, radius, "articulate::integral_image::disc_mean",
                       [&](index_t y, index_t x0, index_t x1) {
                         total += static_cast<double>(table_(y + 1, x1) - table_(y, x1) -
                                                      table_(y + 1, x0) + table_(y, x0));
                         n += x1 - x0;
                       });
    return n == 0 ? 0.0 : total / static_cast<double>(n);
  }

 private:
  template <class Prefix, class T>
  void build_integral(image_view<const T> in) {
    // Two passes per row: a serial integer prefix sum along the row (exact, a 1-cycle
    // dependency), then table row = row above + prefix, which GCC vectorises (at -O2 too).
    const index_t w = in.width(), h = in.height();
    std::vector<Prefix> prefix(static_cast<std::size_t>(w));
    Prefix* const ARTICULATE_RESTRICT p = prefix.data();
    for (index_t y = 0; y < h; ++y) {
      const T* src = in.row(y);
      Prefix run(0);
      for (index_t x = 0; x < w; ++x) {
        if constexpr (Squared) {
          run = static_cast<Prefix>(run + Prefix(src[x]) * Prefix(src[x]));
        } else {
          run = static_cast<Prefix>(run + Prefix(src[x]));
        }
        p[x] = run;
      }
      // Rows y and y + 1 of the table never overlap.
      const Accumulator* ARTICULATE_RESTRICT above = table_.data() + y * (w + 1) + 1;
      Accumulator* ARTICULATE_RESTRICT out = table_.data() + (y + 1) * (w + 1) + 1;
      out[-1] = Accumulator(0);
      for_each_index_in_blocks<16>(w, [&](index_t x) {
        out[x] = static_cast<Accumulator>(above[x] + static_cast<Accumulator>(p[x]));
      });
    }
  }

  template <class T>
  void build_real(image_view<const T> in) {
    const index_t w = in.width(), h = in.height();
    for (index_t y = 0; y < h; ++y) {
      const T* src = in.row(y);
      const Accumulator* above = table_.data() + y * (w + 1);
      Accumulator* out = table_.data() + (y + 1) * (w + 1);
      out[0] = Accumulator(0);
      Accumulator run(0);
      for (index_t x = 0; x < w; ++x) {
        const auto v = static_cast<Accumulator>(src[x]);
        if constexpr (Squared) {
          run += v * v;
        } else {
          run += v;
        }
        out[x + 1] = static_cast<Accumulator>(above[x + 1] + run);
      }
    }
  }

  // Calls f(y, x0, x1) for each image row y the disc meets, with the half-open column
  // span [x0, x1) of pixels strictly inside the disc, clipped to the image.
  template <class F>
  void for_each_disc_span(double cx, double cy, double radius, std::string_view where,
                          F&& f) const {
    require_finite(cx, where, "centre_x");
    require_finite(cy, where, "centre_y");
    require_finite(radius, where, "radius");
    require(radius >= 0, where, "radius", "must be >= 0", radius);
    const index_t w = width(), h = height();
    if (w == 0 || h == 0 || radius == 0) return;
    const double r2 = radius * radius;
    // Clip in double first so a huge centre or radius cannot overflow index_t.
    const double y_lo = std::max(std::floor(cy - radius), 0.0);
    const double y_hi = std::min(std::ceil(cy + radius), double(h - 1));
    if (y_lo > y_hi) return;
    const auto inside = [&](index_t x, double dy2) {
      const double dx = double(x) - cx;
      return dx * dx + dy2 < r2;
    };
    for (auto y = static_cast<index_t>(y_lo); y <= static_cast<index_t>(y_hi); ++y) {
      const double dy = double(y) - cy;
      const double dy2 = dy * dy;
      if (dy2 >= r2) continue;
      const double half = std::sqrt(r2 - dy2);
      // Candidate span from the square root, then exact correction against the
      // predicate so rounding can never add or drop a pixel.
      double lo = std::max(std::ceil(cx - half), 0.0);
      double hi = std::min(std::floor(cx + half), double(w - 1));
      if (lo > hi + 1) continue;
      auto x0 = static_cast<index_t>(lo), x1 = static_cast<index_t>(hi);
      while (x0 <= x1 && !inside(x0, dy2)) ++x0;
      while (x1 >= x0 && !inside(x1, dy2)) --x1;
      while (x0 > 0 && inside(x0 - 1, dy2)) --x0;
      while (x1 < w - 1 && inside(x1 + 1, dy2)) ++x1;
      if (x0 > x1) continue;
      f(y, x0, x1 + 1);
    }
  }

  image<Accumulator> table_;
};

/// Summed-area table of squared pixels, for local variances: var = E[x^2] - E[x]^2.
template <class Accumulator = double>
using squared_integral_image = integral_image<Accumulator, true>;

}  // namespace articulate
