#pragma once
// Ready part-cost policies (see part_cost.hpp) for the tree search:
//  - rectangle_colour_cost, eq. 4.8: -log P_part = sum over the limb rectangle of
//    -log P_ij(cp), given as a per-pixel cost image (e.g. -log of a colour histogram's
//    likelihood ratio against the background, so a short limb is not favoured merely for
//    covering fewer pixels);
//  - region_cost, eq. 4.11 / Fig. 4.7: non-overlapping foreground, background and skin
//    sub-rectangles in the limb's frame, each summing its own per-pixel cost image;
//  - limb_occupancy, P_limb of sec. 4.7.2: the fraction of the limb rectangle covered by
//    a frame-difference mask (eq. 4.10).
// All use the exact span rasteriser of limb_template.hpp with the prefix sums of
// row_prefix_sums.hpp.

#include <articulate/core/coordinates.hpp>
#include <articulate/core/error.hpp>
#include <articulate/core/image.hpp>
#include <articulate/core/simd_dispatch.hpp>
#include <articulate/imgproc/integral_image.hpp>
#include <articulate/search/row_prefix_sums.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <string_view>
#include <vector>

namespace articulate::search {

/// Eq. 4.8: the sum of a per-pixel cost image over Rect(x^i, x^j, w^ij).
class rectangle_colour_cost {
  static constexpr std::string_view where = "articulate::search::rectangle_colour_cost";

 public:
  /// `pixel_cost` = -log P_ij(cp) per pixel (finite floats; copied into 32-bit fixed-point
  /// prefix sums, shared between copies of the detector). A rectangle's cost is the exact
  /// sum of the pixels rounded to fixed_row_prefix_sums::quantum() (2^-9 for |costs| <= 10
  /// at 640x480), so within n quantum / 2 of the float sum over its n pixels. Throws naming
  /// `pixel_cost` when it is empty or holds a non-finite pixel.
  explicit rectangle_colour_cost(image_view<const float> pixel_cost)
      : sums_(std::make_shared<const fixed_row_prefix_sums>(
            (require_non_empty(pixel_cost, where, "pixel_cost"), pixel_cost), where,
            "pixel_cost")) {}
  [[nodiscard]] float operator()(const point2i& p, const point2i& q, float w) const {
    return static_cast<float>(
        sums_->template_sum(limb_span_template(q - p, static_cast<double>(w)), p).first);
  }

  /// The fast path the search uses (see bindable_part_cost in part_cost.hpp): span
  /// templates for one edge's offsets, rasterised and compiled to prefix-sum indices once;
  /// evaluating is O(rows) look-ups. score_row scores one offset for a row of parents at
  /// once (see row_scorer), with the same numbers as operator().
  class bound {
   public:
    /// `shared`: the edge's templates made once elsewhere (a model's), used when they
    /// match (offsets, w); else the templates are made here.
    bound(std::shared_ptr<const fixed_row_prefix_sums> sums, const std::vector<point2i>& offsets,
          float w, const std::shared_ptr<const limb_template_set>& shared = {})
        : sums_(std::move(sums)),
          templates_(limb_templates_for(shared, offsets, static_cast<double>(w))),
          compiled_(sums_->compiled(*templates_)) {}
    [[nodiscard]] float operator()(const point2i& p, std::size_t l) const {
      return static_cast<float>(sums_->template_sum(templates_->templates[l], p));
    }
    /// out[k * stride] = (*this)(p0 + (k, 0), l) for k < count.
    void score_row(std::size_t l, const point2i& p0, index_t count, float* out,
                   std::ptrdiff_t stride = 1) const {
      sums_->template_row(templates_->templates[l], compiled_->templates[l], p0, count, out,
                          stride);
    }
    /// out[k * stride + l] = (*this)(p0 + (k, 0), l) for every offset l (with `wanted`, every
    /// flagged one; the others get unspecified values) and k < count.
    void score_block(const point2i& p0, index_t count, float* out, std::ptrdiff_t stride,
                     const std::uint8_t* wanted = nullptr) const {
      const std::size_t need = fixed_row_prefix_sums::block_scratch(*templates_, count);
      if (scratch_.size() < need) scratch_.resize(need);
      sums_->template_block(*templates_, *compiled_, p0, count, out, stride, scratch_.data(),
                            wanted);
    }

   private:
    std::shared_ptr<const fixed_row_prefix_sums> sums_;
    std::shared_ptr<const limb_template_set> templates_;
    std::shared_ptr<const fixed_row_prefix_sums::compiled_set>
        compiled_;  // shared by the frames of a size
    // score_block's per-offset sums: a bound scorer serves one search at a time.
    mutable std::vector<std::uint32_t> scratch_;
  };
  [[nodiscard]] bound bind(const std::vector<point2i>& offsets, float w,
                           const std::shared_ptr<const limb_template_set>& templates = {}) const {
    return bound(sums_, offsets, w, templates);
  }

 private:
  std::shared_ptr<const fixed_row_prefix_sums> sums_;
};

/// One sub-rectangle of a region detector, in the limb frame: u along the limb from the
/// parent (0) to the child (1), v across it in units of the limb width (0 = centre line).
struct limb_region {
  enum class kind : std::uint8_t { foreground, background, skin } type = kind::foreground;
  double u0 = 0.0, u1 = 1.0;   ///< along the limb, fractions of its length
  double v0 = -0.5, v1 = 0.5;  ///< across the limb, multiples of its width
};

/// Default layout (Fig. 4.7 in spirit): the limb body is foreground, a strip of half the
/// limb width on each side is background.
[[nodiscard]] inline std::vector<limb_region> standard_limb_layout() {
  using k = limb_region::kind;
  return {{k::foreground, 0.0, 1.0, -0.5, 0.5},
          {k::background, 0.0, 1.0, -1.0, -0.5},
          {k::background, 0.0, 1.0, 0.5, 1.0}};
}
/// A forearm: the last 30% (hand end) is skin instead of foreground.
[[nodiscard]] inline std::vector<limb_region> forearm_limb_layout() {
  using k = limb_region::kind;
  return {{k::foreground, 0.0, 0.7, -0.5, 0.5},
          {k::skin, 0.7, 1.0, -0.5, 0.5},
          {k::background, 0.0, 1.0, -1.0, -0.5},
          {k::background, 0.0, 1.0, 0.5, 1.0}};
}

/// Eq. 4.11: -log P_part = sum_fg -log P_fg + sum_bkg -log P_bkg + sum_skin -log P_skin.
class region_cost {
 public:
  region_cost(image_view<const float> fg_cost, image_view<const float> bkg_cost,
              image_view<const float> skin_cost,
              std::vector<limb_region> layout = standard_limb_layout())
      : layout_(std::move(layout)) {
    constexpr std::string_view where = "articulate::search::region_cost";
    require_non_empty(fg_cost, where, "fg_cost");
    require_same_size(fg_cost, bkg_cost, where, "bkg_cost");
    require_same_size(fg_cost, skin_cost, where, "skin_cost");
    require(!layout_.empty(), where, "layout", "must hold at least one region", 0);
    for (const auto& r : layout_)
      require(r.u1 >= r.u0 && r.v1 >= r.v0, where, "layout",
              "regions must have u1 >= u0 and v1 >= v0", r.u0);
    sums_ = {row_prefix_sums(fg_cost), row_prefix_sums(bkg_cost), row_prefix_sums(skin_cost)};
  }
  [[nodiscard]] float operator()(const point2i& p, const point2i& q, float w) const {
    const point2d a = p.cast<double>(), d = q.cast<double>() - a;
    const double len = d.norm();
    const point2d e = len > 1e-12 ? point2d(d / len) : point2d(1.0, 0.0);
    const point2d nrm(-e.y(), e.x());
    double s = 0.0;
    for (const auto& r : layout_) {
      const double vc = 0.5 * (r.v0 + r.v1) * static_cast<double>(w);
      const point2d ra = a + d * r.u0 + nrm * vc, rb = a + d * r.u1 + nrm * vc;
      s += sums_[static_cast<std::size_t>(r.type)]
               .limb_sum(ra, rb, (r.v1 - r.v0) * static_cast<double>(w))
               .first;
    }
    return static_cast<float>(s);
  }

 private:
  std::vector<limb_region> layout_;
  std::array<row_prefix_sums, 3> sums_;
};

/// P_limb (sec. 4.7.2): the fraction of the limb rectangle's in-image pixels that are set
/// in a frame-difference mask F_n (eq. 4.10); 0 when the rectangle misses the image.
class limb_occupancy {
 public:
  explicit limb_occupancy(image_view<const std::uint8_t> motion_mask) {
    require_non_empty(motion_mask, "articulate::search::limb_occupancy", "motion_mask");
    image<std::uint8_t> ones(motion_mask.height(), motion_mask.width());
    for (index_t y = 0; y < motion_mask.height(); ++y)
      for (index_t x = 0; x < motion_mask.width(); ++x) ones(y, x) = motion_mask(x, y) != 0 ? 1 : 0;
    sums_ =
        fixed_row_prefix_sums(image_view<const std::uint8_t>(ones));  // exact: 0/1 in 2^-k units
    // A 2-D integral image of the same 0/1 mask, for the O(1) bounds of may_exceed and
    // exceeding_block.
    area_.assign(ones);
  }
  /// False only when occupancy(t, p) <= threshold is certain: the rectangle lies inside the
  /// image and its bounding box holds at most threshold * n moving pixels (n = the
  /// rectangle's pixel count). Exact: the sums are integers, so s <= box count gives
  /// s / n <= box / n (division is monotone). Lets P_limb skip most rectangles far from motion.
  [[nodiscard]] bool may_exceed(const limb_template& t, index_t n, const point2i& p,
                                double threshold) const {
    if (t.runs.empty()) return true;
    const index_t x0 = p.x() + t.lo_x, y0 = p.y() + t.lo_y, x1 = p.x() + t.hi_x + 1,
                  y1 = p.y() + t.hi_y + 1;
    if (x0 < 0 || y0 < 0 || x1 > width() || y1 > height()) return true;
    const auto& a = area_.table();  // inside the image: no clipping (area_.sum's) needed
    const std::int32_t box = a(y1, x1) - a(y0, x1) - a(y1, x0) + a(y0, x0);
    return static_cast<double>(box) / static_cast<double>(n) > threshold;
  }
  /// The least integer c >= 0 with double(c) / double(n) > threshold: a count exceeds the
  /// threshold exactly when it is >= c, since division by n is monotone. The maximum
  /// int64 when no count does (a NaN or huge threshold). Throws naming `n` unless n >= 1.
  [[nodiscard]] static std::int64_t least_exceeding(index_t n, double threshold) {
    require(n >= 1, "articulate::search::limb_occupancy::least_exceeding", "n", "must be >= 1", n);
    const double nd = static_cast<double>(n);
    const double guess = std::floor(threshold * nd);
    if (!(guess < 9.0e15)) return std::numeric_limits<std::int64_t>::max();  // nothing exceeds
    auto c = static_cast<std::int64_t>(std::max(0.0, guess));
    while (c > 0 && static_cast<double>(c - 1) / nd > threshold) --c;
    while (!(static_cast<double>(c) / nd > threshold)) ++c;
    return c;
  }
  [[nodiscard]] double operator()(const point2i& p, const point2i& q, float w) const {
    const auto [s, n] = sums_.template_sum(limb_span_template(q - p, static_cast<double>(w)), p);
    return n > 0 ? s / static_cast<double>(n) : 0.0;
  }
  /// P_limb for a pre-rasterised limb placed at parent pixel p.
  [[nodiscard]] double occupancy(const limb_template& t, const point2i& p) const {
    if (t.runs.empty()) return 0.0;
    const index_t w = width(), h = height();
    const bool inside =
        p.x() + t.lo_x >= 0 && p.y() + t.lo_y >= 0 && p.x() + t.hi_x < w && p.y() + t.hi_y < h;
    if (inside) return sums_.template_sum(t, p) / static_cast<double>(t.pixel_count());
    // Near the border: count the in-image pixels and sum the mask over them.
    index_t n = 0;
    double s = 0.0;
    for (const auto& r : t.runs)
      for (index_t k = r.dx0; k <= r.dx1; ++k) {
        const index_t x = t.by_columns ? p.x() + r.dy : p.x() + k,
                      y = t.by_columns ? p.y() + k : p.y() + r.dy;
        if (x < 0 || y < 0 || x >= w || y >= h) continue;
        ++n;
        s += sums_.span(y, x, x);
      }
    return n > 0 ? s / static_cast<double>(n) : 0.0;
  }
  /// An edge's templates and sum plan compiled for this mask's prefix sums (for exceeding_block).
  [[nodiscard]] fixed_row_prefix_sums::compiled_set compile(const limb_template_set& set) const {
    return sums_.compile(set);
  }
  /// compile(set), made once per set and mask size (see basic_row_prefix_sums::compiled).
  [[nodiscard]] std::shared_ptr<const fixed_row_prefix_sums::compiled_set> compiled(
      const limb_template_set& set) const {
    return sums_.compiled(set);
  }
  /// Scratch of exceeding_block: reuse one across calls (one call at a time per object).
  struct block_scratch {
    std::vector<std::uint32_t> sums;
    std::vector<std::uint8_t> wanted;
  };
  /// Every limb of an edge for a row of parents at once: out[k * stride + l] becomes 1
  /// where occupancy(set.templates[l], p0 + (k, 0)) > threshold, for k < count and every l
  /// (entries are only ever set, never cleared); `c` is compile(set) and enough[l] =
  /// least_exceeding(pixels of template l, threshold). The same answers as occupancy():
  ///  - the union of the row's rectangles' bounding boxes, one integral-image look-up per
  ///    template, rules out the templates too few moving pixels can reach (most, away from
  ///    the motion), and then each parent's own bounding box;
  ///  - the others are counted all together in integers (template_block_sums, by the set's
  ///    plan), and a count exceeds the threshold exactly when it is >= enough[l];
  ///  - parents whose rectangle leaves the image, where P_limb divides by the in-image
  ///    pixels, take occupancy().
  void exceeding_block(const limb_template_set& set, const fixed_row_prefix_sums::compiled_set& c,
                       const std::int64_t* enough, double threshold, const point2i& p0,
                       index_t count, std::uint8_t* out, std::ptrdiff_t stride,
                       block_scratch& scratch) const {
    constexpr std::string_view where = "articulate::search::limb_occupancy::exceeding_block";
    const std::size_t L = set.templates.size();
    require(c.templates.size() == L, where, "c", "must be compile(set)", c.templates.size());
    require(count >= 0, where, "count", "must be >= 0", count);
    require(stride >= static_cast<std::ptrdiff_t>(L), where, "stride", "must be >= the set's size",
            stride);
    require(enough != nullptr || L == 0, where, "enough", "must hold one count per template",
            "null");
    scratch.wanted.assign(L, 0);
    bool any = false;
    for (std::size_t l = 0; l < L; ++l) {
      const limb_template& t = set.templates[l];
      const auto [k0, k1] = inside_parents(t, p0, count);
      const auto at_border = [&](index_t k) {
        if (occupancy(t, point2i(p0.x() + k, p0.y())) > threshold)
          out[k * stride + static_cast<std::ptrdiff_t>(l)] = 1;
      };
      for (index_t k = 0; k < k0; ++k) at_border(k);
      for (index_t k = k1; k < count; ++k) at_border(k);
      if (k1 <= k0) continue;
      const auto& a = area_.table();
      const index_t y0 = p0.y() + t.lo_y, y1 = p0.y() + t.hi_y + 1;
      const index_t lo = p0.x() + t.lo_x + k0,
                    hi = p0.x() + t.hi_x + k1;  // the union's columns [lo, hi)
      // (Four look-ups, not area_.sum(): that one clips, and this runs per row and limb.)
      if (a(y1, hi) - a(y0, hi) - a(y1, lo) + a(y0, lo) < enough[l]) continue;
      // Then each parent's own box (a row of look-ups that vectorises): a limb is summed
      // only where one of them may exceed.
      const std::int32_t* top = &a(y0, 0);
      const std::int32_t* bottom = &a(y1, 0);
      const index_t x0 = p0.x() + t.lo_x, x1 = p0.x() + t.hi_x + 1;
      std::int32_t most = 0;
      for_each_index_in_blocks<8>(k1 - k0, [&](index_t i) {
        const index_t k = k0 + i;
        const std::int32_t box = bottom[x1 + k] - top[x1 + k] - bottom[x0 + k] + top[x0 + k];
        most = box > most ? box : most;
      });
      if (most >= enough[l]) scratch.wanted[l] = any = 1;
    }
    if (!any) return;
    const index_t padded = fixed_row_prefix_sums::block_padding(count);
    scratch.sums.resize(L * static_cast<std::size_t>(padded));
    sums_.template_block_sums(set, c, p0, count, scratch.sums.data(), scratch.wanted.data());
    for (std::size_t l = 0; l < L; ++l) {
      if (scratch.wanted[l] == 0) continue;
      const auto [k0, k1] = inside_parents(set.templates[l], p0, count);
      const std::uint32_t* sum = scratch.sums.data() + l * static_cast<std::size_t>(padded);
      const auto need = static_cast<double>(enough[l]);
      for (index_t k = k0; k < k1; ++k)
        if (sums_.value(sum[k]) >= need) out[k * stride + static_cast<std::ptrdiff_t>(l)] = 1;
    }
  }
  [[nodiscard]] index_t width() const noexcept { return sums_.width(); }
  [[nodiscard]] index_t height() const noexcept { return sums_.height(); }

 private:
  // [k0, k1): the parents p0 + (k, 0), k < count, at which t's rectangle (a non-empty one)
  // lies inside the image; empty for an empty template (occupancy() answers those).
  [[nodiscard]] std::pair<index_t, index_t> inside_parents(const limb_template& t,
                                                           const point2i& p0,
                                                           index_t count) const noexcept {
    if (t.runs.empty() || p0.y() + t.lo_y < 0 || p0.y() + t.hi_y >= height()) return {count, count};
    const index_t k0 = std::clamp<index_t>(-t.lo_x - p0.x(), 0, count);
    return {k0, std::clamp<index_t>(width() - t.hi_x - p0.x(), k0, count)};
  }

  fixed_row_prefix_sums sums_;
  integral_image<std::int32_t> area_;
};

}  // namespace articulate::search
