#pragma once
// The range-image observation likelihood of sec. 7.3.1, eq. 7.3-7.9:
//
//   energy = lambda_1 phi_s + lambda_2 phi_d + lambda_3 phi_dt,   p_obs ~ exp(-energy)
//   phi_s  = #{ i : (R_i < D_max) xor (I_i < D_max) }                      (7.4, 7.5)
//   phi_d  = sum_i w_i min((R_i - I_i)^2, d_thresh^2)                       (7.6, 7.7)
//   phi_dt = sum_i w_i [ |R_i - I_i| >= d_thresh ]                          (7.8, 7.9)
//   w_i    = 1 / (1 + alpha |Sobel(I)|_i)
//
// with R the rendered and I the observed depth. Missing values, never used as numbers:
//  - a pixel without a measurement (0 or NaN) and a pixel the model does not cover
//    (no_model_depth) are both "nothing there": background for phi_s, and in the depth
//    terms "nothing" matches "nothing" (no cost) and misses any depth (d_thresh^2 in
//    phi_d, 1 in phi_dt). So a body behind the camera scores every measured pixel as
//    missed ("all missed").
//  - the Sobel of the weights runs on the observed depth with holes filled by D_max
//    (a hole looks like background at the silhouette threshold), so holes give low
//    weights at their rim, like any depth discontinuity, and never NaN.
//  - alpha = 1e-4 (sec. 7.3.1) is applied to the Sobel magnitude of depth in
//    millimetres (sobel_units_per_metre = 1000): the thesis does not state the unit,
//    and in metres every weight would be ~1 (a 2 m jump gives |Sobel| ~ 8); in mm the
//    same jump gives w ~ 0.55, a real down-weighting of discontinuities.
//
// Exactness: per pixel, w_i f(.) for phi_d (in units of d_thresh^2) and phi_dt are
// quantised to integers of 2^-20 (round to nearest; per-pixel error <= 2^-21, i.e.
// < 5e-7 of d_thresh^2 or of one missed pixel) and summed in 64-bit integers, so sums
// over regions add and subtract exactly and the incremental evaluator reproduces the
// full evaluation bit for bit. The per-pixel work uses float arithmetic; it is a pure
// function of (R_i, pixel), the same in every evaluation.

#include <articulate/core/camera.hpp>
#include <articulate/core/coordinates.hpp>
#include <articulate/core/error.hpp>
#include <articulate/core/image.hpp>
#include <articulate/core/rect.hpp>
#include <articulate/core/simd_dispatch.hpp>
#include <articulate/imgproc/sobel.hpp>
#include <articulate/render/depth_conversion.hpp>
#include <articulate/render/pixel_likelihood.hpp>
#include <articulate/render/raster.hpp>
#include <articulate/render/row_spans.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>

namespace articulate {

struct range_likelihood_options {
  /// lambda_1, weight of the silhouette count phi_s. The thesis gives no lambdas; these
  /// make each pixel cost at most 1 per term: one silhouette pixel = one missed pixel.
  double lambda_silhouette = 1.0;
  /// lambda_2, per m^2 of phi_d: 1 / d_thresh^2, so a saturated pixel costs 1.
  double lambda_depth = 100.0;
  /// lambda_3, weight of the missed-depth count phi_dt.
  double lambda_missed = 1.0;
  /// D_max (metres): foreground = closer than this (sec. 7.3.1; no value given; 3 m
  /// suits a person at 1.5-2.5 m, the working range of ch. 7's SR3000).
  double max_depth = 3.0;
  /// d_thresh (metres), sec. 7.3.1: ".1".
  double depth_threshold = 0.1;
  /// alpha, sec. 7.3.1: ".0001".
  double alpha = 1e-4;
  /// Depth unit alpha applies to, per metre (1000 = millimetres; see header comment).
  double sobel_units_per_metre = 1000.0;

  void validate(std::string_view where = "articulate::range_likelihood_options") const {
    const auto positive = [&](double v, std::string_view name) {
      require(std::isfinite(v) && v > 0, where, name, "must be finite and > 0", v);
    };
    const auto non_negative = [&](double v, std::string_view name) {
      require(std::isfinite(v) && v >= 0, where, name, "must be finite and >= 0", v);
    };
    non_negative(lambda_silhouette, "lambda_silhouette");
    non_negative(lambda_depth, "lambda_depth");
    non_negative(lambda_missed, "lambda_missed");
    positive(max_depth, "max_depth");
    positive(depth_threshold, "depth_threshold");
    non_negative(alpha, "alpha");
    positive(sobel_units_per_metre, "sobel_units_per_metre");
  }
};

/// The summed terms, exactly additive (see header comment).
struct range_terms {
  static constexpr double quantum = 1.0 / 1048576.0;  ///< 2^-20
  std::int64_t silhouette = 0;  ///< phi_s, pixels
  std::int64_t depth = 0;       ///< phi_d / d_thresh^2, in quanta
  std::int64_t missed = 0;      ///< phi_dt, in quanta

  friend range_terms operator+(const range_terms& a, const range_terms& b) noexcept {
    return {a.silhouette + b.silhouette, a.depth + b.depth, a.missed + b.missed};
  }
  friend range_terms operator-(const range_terms& a, const range_terms& b) noexcept {
    return {a.silhouette - b.silhouette, a.depth - b.depth, a.missed - b.missed};
  }
  friend bool operator==(const range_terms&, const range_terms&) = default;
};

class range_likelihood {
 public:
  using terms_type = range_terms;

  range_likelihood() = default;
  explicit range_likelihood(const range_likelihood_options& options) : options_(options) {
    options_.validate("articulate::range_likelihood");
  }

  /// Precomputes the per-frame data (weights w_i, foreground mask, empty-model terms)
  /// from the observed depth (metres, 0/NaN = none), which must have the camera's size.
  /// Allocates the per-pixel tables (reused when the size does not change).
  void set_frame(image_view<const float> depth, const pinhole_camera& camera) {
    constexpr std::string_view where = "articulate::range_likelihood::set_frame";
    camera.validate(where);
    require(depth.width() == camera.width && depth.height() == camera.height, where, "depth",
            "must have the camera's size " + std::to_string(camera.width) + "x" +
                std::to_string(camera.height),
            std::to_string(depth.width()) + "x" + std::to_string(depth.height()));
    const index_t w = depth.width(), h = depth.height();
    const auto dmax = static_cast<float>(options_.max_depth);
    image<float> filled(h, w);
    for (index_t y = 0; y < h; ++y)
      for (index_t x = 0; x < w; ++x) {
        const float d = depth(x, y);
        filled(y, x) = has_depth(d) ? d : dmax;
      }
    const image<float> edges = sobel_magnitude(filled);
    observed_.resize(h, w);
    depth_scale_.resize(h, w);
    weight_q_.resize(h, w);
    empty_q_.resize(h, w);
    foreground_.resize(h, w);
    foreground32_.resize(h, w);
    const double t = options_.depth_threshold;
    empty_ = range_terms{};
    for (index_t y = 0; y < h; ++y)
      for (index_t x = 0; x < w; ++x) {
        const float d = depth(x, y);
        const bool valid = has_depth(d);
        const double wi = 1.0 / (1.0 + options_.alpha * options_.sobel_units_per_metre *
                                           static_cast<double>(edges(y, x)));
        observed_(y, x) = valid ? d : no_depth;
        depth_scale_(y, x) = static_cast<float>(wi / (t * t * range_terms::quantum));
        weight_q_(y, x) = static_cast<std::int32_t>(raster::round_half_away(wi / range_terms::quantum));  // = lround, inline
        empty_q_(y, x) = valid ? weight_q_(y, x) : 0;
        foreground_(y, x) = (valid && d < dmax) ? 1 : 0;
        foreground32_(y, x) = foreground_(y, x);
        empty_.silhouette += foreground_(y, x);
        empty_.depth += empty_q_(y, x);
        empty_.missed += empty_q_(y, x);
      }
  }

  /// The same from a 16-bit millimetre buffer (converted once, the input is not kept).
  void set_frame(image_view<const std::uint16_t> depth_mm, const pinhole_camera& camera) {
    const image<float> metres = depth_from_millimetres(depth_mm);
    set_frame(view(metres), camera);
  }

  [[nodiscard]] const range_likelihood_options& options() const noexcept { return options_; }
  [[nodiscard]] index_t width() const noexcept { return observed_.cols(); }
  [[nodiscard]] index_t height() const noexcept { return observed_.rows(); }

  /// w_i of the current frame, recovered from its quantised value (for inspection).
  [[nodiscard]] float weight(index_t x, index_t y) const noexcept {
    return static_cast<float>(weight_q_(y, x) * range_terms::quantum);
  }
  /// 1 where the observed pixel is foreground (a measurement closer than D_max).
  [[nodiscard]] image_view<const std::uint8_t> foreground() const { return view(foreground_); }

  [[nodiscard]] range_terms empty_terms() const noexcept { return empty_; }

  /// Sum over `region` (inside the frame) of the pixel terms of `rendered` minus those
  /// of an empty rendering. Pixels holding no_model_depth contribute nothing, so the
  /// region may be any rectangle holding all drawn pixels. Hot path: unchecked.
  /// `region` is a rect or a row_spans (row_spans.hpp).
  template <class Region>
  [[nodiscard]] range_terms score_delta(image_view<const float> rendered, const Region& region) const {
    return accumulate<pass::sum>(rendered, region);
  }

  /// Per-pixel terms of one rendering (the summands of score_delta), in three
  /// frame-sized planes. The incremental evaluator keeps those of its committed
  /// rendering, so scoring a change evaluates only the new rendering's pixels.
  struct pixel_terms {
    image<std::int32_t> silhouette, depth, missed;
  };

  /// Frame-sized per-pixel terms of an empty rendering (all zero).
  [[nodiscard]] pixel_terms make_pixel_terms() const {
    pixel_terms t;
    for (image<std::int32_t>* plane : {&t.silhouette, &t.depth, &t.missed}) plane->setZero(height(), width());
    return t;
  }

  /// score_delta(rendered, region), also writing each pixel's terms into `out` (made by
  /// make_pixel_terms() for this frame size). Hot path: unchecked.
  template <class Region>
  range_terms store_terms(image_view<const float> rendered, const Region& region, pixel_terms& out) const {
    return accumulate<pass::store>(rendered, region, nullptr, &out);
  }

  /// score_delta(after, region) minus the stored terms `before` over the region: the
  /// change of the sum when the pixels of the region take the rendering `after`.
  /// Hot path: unchecked.
  template <class Region>
  [[nodiscard]] range_terms score_change(const pixel_terms& before, image_view<const float> after,
                                         const Region& region) const {
    return accumulate<pass::change>(after, region, &before, nullptr);
  }

  /// The terms as the thesis's quantities.
  [[nodiscard]] double phi_s(const range_terms& t) const noexcept {
    return static_cast<double>(t.silhouette);
  }
  /// phi_d in m^2.
  [[nodiscard]] double phi_d(const range_terms& t) const noexcept {
    return static_cast<double>(t.depth) * range_terms::quantum * options_.depth_threshold *
           options_.depth_threshold;
  }
  [[nodiscard]] double phi_dt(const range_terms& t) const noexcept {
    return static_cast<double>(t.missed) * range_terms::quantum;
  }
  /// lambda_1 phi_s + lambda_2 phi_d + lambda_3 phi_dt (eq. 7.3); p_obs ~ exp(-energy).
  [[nodiscard]] double energy(const range_terms& t) const noexcept {
    return options_.lambda_silhouette * phi_s(t) + options_.lambda_depth * phi_d(t) +
           options_.lambda_missed * phi_dt(t);
  }

 private:
  // The pixel's (silhouette, depth quanta, missed quanta) relative to an empty
  // rendering. Comparisons run on the bit patterns: for non-negative floats (and +inf,
  // and the NaN of inf - inf, which compares above everything) integer order is float
  // order, and integer compares let the compiler vectorise under the default
  // -ftrapping-math. Not drawn (no_model_depth) contributes 0.
  struct pixel_constants {
    std::int32_t dmax_bits, t_bits;
  };
  static constexpr std::int32_t inf_bits = std::bit_cast<std::int32_t>(std::numeric_limits<float>::infinity());
  static void pixel(float ri, float oi, float ki, std::int32_t wqi, std::int32_t eqi, std::int32_t fgi,
                    const pixel_constants& c, std::int32_t& s, std::int32_t& d, std::int32_t& m) noexcept {
    // Conditions as all-ones / all-zero masks: selects are ANDs (integer multiplies by
    // 0/1 would vectorise to slow vpmulld).
    const std::int32_t rb = std::bit_cast<std::int32_t>(ri);
    const std::int32_t drawn = -static_cast<std::int32_t>(rb < inf_bits);
    const std::int32_t rendered_fg = rb < c.dmax_bits ? 1 : 0;
    const float diff = std::fabs(ri - oi);  // inf, or NaN when neither has depth
    const std::int32_t diff_bits = std::bit_cast<std::int32_t>(diff);
    const std::int32_t hit = -static_cast<std::int32_t>(diff_bits < c.t_bits);
    // diff where it hits, else 0 (an integer select: inf/NaN never reach the
    // arithmetic, so the conversion below is always in range).
    const float dh = std::bit_cast<float>(diff_bits & hit);
    const auto qd = static_cast<std::int32_t>(dh * dh * ki + 0.5f);
    const std::int32_t mq = wqi & ~hit;
    const std::int32_t dq = (qd & hit) + mq;
    s = drawn & ((rendered_fg ^ fgi) - fgi);
    d = drawn & (dq - eqi);
    m = drawn & (mq - eqi);
  }

  // What accumulate() does with each pixel's terms besides summing them.
  enum class pass : unsigned char { sum, store, change };

  // Sum over the region of pixel(r) - for pass::change - the stored terms, writing
  // pixel(r) into `out` for pass::store; in int32 chunks of 1024 pixels (each term
  // and each difference of terms is <= 2^20 + 1 in size, so no overflow) added into
  // 64-bit totals. The body is instantiated for SSE2 and AVX2 (simd_dispatch.hpp;
  // AVX2 is 1.3-1.6x faster on the 10-50 pixel runs of a limb).
  template <pass P, class Region>
  [[nodiscard]] range_terms accumulate(image_view<const float> r, const Region& region,
                                       const pixel_terms* before = nullptr, pixel_terms* out = nullptr) const {
#if ARTICULATE_AVX2_DISPATCH
    if (use_avx2()) return accumulate_avx2<P>(r, region, before, out);
#endif
    return accumulate_body<P>(r, region, before, out);
  }
#if ARTICULATE_AVX2_DISPATCH
  template <pass P, class Region>
  ARTICULATE_TARGET_AVX2 range_terms accumulate_avx2(image_view<const float> r, const Region& region,
                                                     const pixel_terms* before, pixel_terms* out) const {
    return accumulate_body<P>(r, region, before, out);
  }
#endif
  template <pass P, class Region>
  ARTICULATE_ALWAYS_INLINE range_terms accumulate_body(image_view<const float> r, const Region& region,
                                                       const pixel_terms* before, pixel_terms* out) const {
    const pixel_constants c{std::bit_cast<std::int32_t>(static_cast<float>(options_.max_depth)),
                            std::bit_cast<std::int32_t>(static_cast<float>(options_.depth_threshold))};
    constexpr index_t chunk = 1024;
    range_terms sum;
    const rect bounds = region_bounds(region);
    // Every per-pixel plane is frame-sized and contiguous: one linear offset per row.
    const index_t w = width();
    const float* o = observed_.data();
    const float* k = depth_scale_.data();
    const std::int32_t* wq = weight_q_.data();
    const std::int32_t* eq = empty_q_.data();
    const std::int32_t* fg = foreground32_.data();
    // A plain row loop, not for_each_run: its callback would be compiled outside the
    // AVX2 instance's target.
    for (index_t y = bounds.y; y < bounds.bottom(); ++y) {
      const auto [x_begin, x_end] = region_row(region, y);
      const index_t row = y * w;
      const float* ry = r.row(y);
      for (index_t c0 = x_begin; c0 < x_end; c0 += chunk) {
        const index_t c1 = std::min(c0 + chunk, x_end);
        std::int32_t s = 0, d = 0, m = 0;
        if constexpr (P == pass::store)
          run<P>(c0, c1, ry, o + row, k + row, wq + row, eq + row, fg + row, out->silhouette.data() + row,
                 out->depth.data() + row, out->missed.data() + row, c, s, d, m);
        else if constexpr (P == pass::change)
          run<P>(c0, c1, ry, o + row, k + row, wq + row, eq + row, fg + row, before->silhouette.data() + row,
                 before->depth.data() + row, before->missed.data() + row, c, s, d, m);
        else
          run<P>(c0, c1, ry, o + row, k + row, wq + row, eq + row, fg + row, wq, wq, wq, c, s, d, m);
        sum.silhouette += s;
        sum.depth += d;
        sum.missed += m;
      }
    }
    return sum;
  }
  // Columns [begin, end) of one row (pointers to the row's pixel 0; pass::sum ignores
  // the terms planes). The restrict-qualified parameters tell the vectoriser that the
  // planes do not overlap.
  template <pass P, class Terms>
  ARTICULATE_ALWAYS_INLINE static void run(index_t begin, index_t end, const float* ARTICULATE_RESTRICT r,
                                           const float* ARTICULATE_RESTRICT o, const float* ARTICULATE_RESTRICT k,
                                           const std::int32_t* ARTICULATE_RESTRICT wq,
                                           const std::int32_t* ARTICULATE_RESTRICT eq,
                                           const std::int32_t* ARTICULATE_RESTRICT fg, Terms* ARTICULATE_RESTRICT ts,
                                           Terms* ARTICULATE_RESTRICT td, Terms* ARTICULATE_RESTRICT tm,
                                           const pixel_constants& c, std::int32_t& s, std::int32_t& d,
                                           std::int32_t& m) noexcept {
    for (index_t x = begin; x < end; ++x) {
      std::int32_t s1 = 0, d1 = 0, m1 = 0;
      pixel(r[x], o[x], k[x], wq[x], eq[x], fg[x], c, s1, d1, m1);
      if constexpr (P == pass::store) {
        ts[x] = s1;
        td[x] = d1;
        tm[x] = m1;
      } else if constexpr (P == pass::change) {
        s1 -= ts[x];
        d1 -= td[x];
        m1 -= tm[x];
      }
      s += s1;
      d += d1;
      m += m1;
    }
  }

  static constexpr float no_depth = std::numeric_limits<float>::infinity();
  range_likelihood_options options_{};
  image<float> observed_;             // metres, +inf = no measurement
  image<float> depth_scale_;          // w_i / (d_thresh^2 quantum)
  image<std::int32_t> weight_q_;      // w_i in quanta
  image<std::int32_t> empty_q_;       // phi_d and phi_dt quanta of an empty rendering
  image<std::uint8_t> foreground_;    // observed foreground
  image<std::int32_t> foreground32_;  // the same as int32, for the vectorised loop
  range_terms empty_{};
};

static_assert(cached_pixel_likelihood<range_likelihood>);

}  // namespace articulate
