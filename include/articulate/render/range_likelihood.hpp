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
#include <cstring>
#include <limits>
#include <string>
#include <string_view>

namespace articulate {

struct range_likelihood_options {
  /// lambda_1 of eq. 7.3, weight of the silhouette count phi_s: nats per pixel, default 1,
  /// range [0, inf). The thesis gives no lambdas; these make each pixel cost at most 1
  /// per term: one silhouette pixel = one missed pixel.
  double lambda_silhouette = 1.0;
  /// lambda_2 of eq. 7.3, weight of phi_d: nats per m^2, default 100 = 1 / d_thresh^2,
  /// range [0, inf): a saturated pixel costs 1.
  double lambda_depth = 100.0;
  /// lambda_3 of eq. 7.3, weight of the missed-depth count phi_dt: nats per (weighted)
  /// pixel, default 1, range [0, inf).
  double lambda_missed = 1.0;
  /// D_max of eq. 7.5: foreground = closer than this. Metres, default 3, range (0, inf).
  /// The thesis gives no value; 3 m suits a person at 1.5-2.5 m, the working range of
  /// ch. 7's SR3000.
  double max_depth = 3.0;
  /// d_thresh of eq. 7.7 and 7.9: metres, default 0.1 (sec. 7.3.1: ".1"), range (0, inf).
  double depth_threshold = 0.1;
  /// alpha of the weights w_i: per Sobel unit (see sobel_units_per_metre), default 1e-4
  /// (sec. 7.3.1: ".0001"), range [0, inf); 0 weighs every pixel 1.
  double alpha = 1e-4;
  /// Depth units per metre that alpha's Sobel magnitude is taken in: default 1000
  /// (millimetres; see the header comment for why), range (0, inf).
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
  std::int64_t silhouette = 0;                        ///< phi_s, pixels
  std::int64_t depth = 0;                             ///< phi_d / d_thresh^2, in quanta
  std::int64_t missed = 0;                            ///< phi_dt, in quanta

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
  /// With row_step k > 1 the likelihood keeps every k-th row (image_view::sampled_rows)
  /// and scores renderings from camera.sampled_rows(k); the weights are still those of
  /// the whole frame's Sobel, sampled (a Sobel of the sampled rows would see vertical
  /// edges k times farther apart). Allocates the per-pixel tables (reused when the size
  /// does not change). Throws naming `depth` or `row_step` (which must be in [1, height]).
  void set_frame(image_view<const float> depth, const pinhole_camera& camera,
                 index_t row_step = 1) {
    constexpr std::string_view where = "articulate::range_likelihood::set_frame";
    camera.validate(where);
    require(depth.width() == camera.width && depth.height() == camera.height, where, "depth",
            "must have the camera's size " + std::to_string(camera.width) + "x" +
                std::to_string(camera.height),
            std::to_string(depth.width()) + "x" + std::to_string(depth.height()));
    require(row_step >= 1 && row_step <= camera.height, where, "row_step", "must be in [1, height]",
            row_step);
    const index_t w = depth.width(), h = depth.height();
    const auto dmax = static_cast<float>(options_.max_depth);
    image<float> filled(h, w);
    for (index_t y = 0; y < h; ++y)
      for (index_t x = 0; x < w; ++x) {
        const float d = depth(x, y);
        filled(y, x) = has_depth(d) ? d : dmax;
      }
    const image<float> full_edges = sobel_magnitude(filled);
    const image_view<const float> edges = view(full_edges).sampled_rows(row_step);
    const image_view<const float> observed = depth.sampled_rows(row_step);
    const index_t rows = observed.height();
    observed_.resize(rows, w);
    depth_scale_.resize(rows, w);
    weight_q_.resize(rows, w);
    foreground_.resize(rows, w);
    const double t = options_.depth_threshold;
    empty_ = range_terms{};
    for (index_t y = 0; y < rows; ++y)
      for (index_t x = 0; x < w; ++x) {
        const float d = observed(x, y);
        const bool valid = has_depth(d);
        const double wi = 1.0 / (1.0 + options_.alpha * options_.sobel_units_per_metre *
                                           static_cast<double>(edges(x, y)));
        observed_(y, x) = valid ? d : no_depth;
        depth_scale_(y, x) = static_cast<float>(wi / (t * t * range_terms::quantum));
        weight_q_(y, x) = static_cast<std::int32_t>(nearest_index(wi / range_terms::quantum));
        const std::int32_t empty_q =
            valid ? weight_q_(y, x) : 0;  // phi_d and phi_dt quanta, nothing drawn
        foreground_(y, x) = (valid && d < dmax) ? 1 : 0;
        empty_.silhouette += foreground_(y, x);
        empty_.depth += empty_q;
        empty_.missed += empty_q;
      }
  }

  /// The same from a 16-bit millimetre buffer (converted once, the input is not kept).
  void set_frame(image_view<const std::uint16_t> depth_mm, const pinhole_camera& camera,
                 index_t row_step = 1) {
    const image<float> metres = depth_from_millimetres(depth_mm);
    set_frame(view(metres), camera, row_step);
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
  [[nodiscard]] range_terms score_delta(image_view<const float> rendered,
                                        const Region& region) const {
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
    for (image<std::int32_t>* plane : {&t.silhouette, &t.depth, &t.missed})
      plane->setZero(height(), width());
    return t;
  }

  /// score_delta(rendered, region), also writing each pixel's terms into `out` (made by
  /// make_pixel_terms() for this frame size). Hot path: unchecked.
  template <class Region>
  range_terms store_terms(image_view<const float> rendered, const Region& region,
                          pixel_terms& out) const {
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
  static constexpr std::int32_t inf_bits =
      std::bit_cast<std::int32_t>(std::numeric_limits<float>::infinity());
  static void pixel(float ri, float oi, float ki, std::int32_t wqi, const pixel_constants& c,
                    std::int32_t& s, std::int32_t& d, std::int32_t& m) noexcept {
    // Conditions as all-ones / all-zero masks: selects are ANDs (integer multiplies by
    // 0/1 would vectorise to slow vpmulld).
    const std::int32_t rb = std::bit_cast<std::int32_t>(ri), ob = std::bit_cast<std::int32_t>(oi);
    const std::int32_t drawn = -static_cast<std::int32_t>(rb < inf_bits);
    const std::int32_t rendered_fg = rb < c.dmax_bits ? 1 : 0;
    const std::int32_t observed_fg = ob < c.dmax_bits ? 1 : 0;
    const std::int32_t empty_q = ob < inf_bits ? wqi : 0;  // w_i where measured
    const float diff = std::fabs(ri - oi);                 // inf, or NaN when neither has depth
    const std::int32_t diff_bits = std::bit_cast<std::int32_t>(diff);
    const std::int32_t hit = -static_cast<std::int32_t>(diff_bits < c.t_bits);
    // diff where it hits, else 0 (an integer select: inf/NaN never reach the
    // arithmetic, so the conversion below is always in range).
    const float dh = std::bit_cast<float>(diff_bits & hit);
    const auto qd = static_cast<std::int32_t>(dh * dh * ki + 0.5f);
    const std::int32_t mq = wqi & ~hit;
    const std::int32_t dq = (qd & hit) + mq;
    s = drawn & ((rendered_fg ^ observed_fg) - observed_fg);
    d = drawn & (dq - empty_q);
    m = drawn & (mq - empty_q);
  }

  // What accumulate() does with each pixel's terms besides summing them.
  enum class pass : unsigned char { sum, store, change };

  // The planes one pass reads and writes, at a region row's pixel 0 (pass::sum uses no
  // terms planes; pass::store writes `out`, pass::change reads `before`).
  struct row_planes {
    const float* r;
    const float* o;
    const float* k;
    const std::int32_t* wq;
    const std::int32_t *bs, *bd, *bm;
    std::int32_t *os, *od, *om;
  };

  // Sum over the region of pixel(r) - for pass::change - the stored terms, writing
  // pixel(r) into `out` for pass::store. The body is instantiated for SSE2 and AVX2
  // (simd_dispatch.hpp: the two give the same sums, AVX2 with twice the lanes).
  template <pass P, class Region>
  [[nodiscard]] range_terms accumulate(image_view<const float> r, const Region& region,
                                       const pixel_terms* before = nullptr,
                                       pixel_terms* out = nullptr) const {
#if ARTICULATE_AVX2_DISPATCH
    if (use_avx2()) return accumulate_avx2<P>(r, region, before, out);
#endif
    return accumulate_body<P, 16>(r, region, before, out);
  }
#if ARTICULATE_AVX2_DISPATCH
  template <pass P, class Region>
  ARTICULATE_TARGET_AVX2 range_terms accumulate_avx2(image_view<const float> r,
                                                     const Region& region,
                                                     const pixel_terms* before,
                                                     pixel_terms* out) const {
    return accumulate_body<P, 32>(r, region, before, out);
  }
#endif
  template <pass P, int VectorBytes, class Region>
  ARTICULATE_ALWAYS_INLINE range_terms accumulate_body(image_view<const float> r,
                                                       const Region& region,
                                                       const pixel_terms* before,
                                                       pixel_terms* out) const {
    const pixel_constants c{
        std::bit_cast<std::int32_t>(static_cast<float>(options_.max_depth)),
        std::bit_cast<std::int32_t>(static_cast<float>(options_.depth_threshold))};
    const rect bounds = region_bounds(region);
    // Every per-pixel plane is frame-sized and contiguous: one linear offset per row.
    const index_t w = width();
    const auto planes = [&](index_t y) {
      const index_t row = y * w;
      row_planes p{r.row(y),
                   observed_.data() + row,
                   depth_scale_.data() + row,
                   weight_q_.data() + row,
                   nullptr,
                   nullptr,
                   nullptr,
                   nullptr,
                   nullptr,
                   nullptr};
      if constexpr (P == pass::change) {
        p.bs = before->silhouette.data() + row;
        p.bd = before->depth.data() + row;
        p.bm = before->missed.data() + row;
      } else if constexpr (P == pass::store) {
        p.os = out->silhouette.data() + row;
        p.od = out->depth.data() + row;
        p.om = out->missed.data() + row;
      }
      return p;
    };
    range_terms sum;
#if defined(__GNUC__)
    // Every pixel goes through the same vector code (a row's last partial vector through
    // a padded copy), so a pixel's terms never depend on the region's shape. Each pixel's
    // term, and each change of one, is below 2^21 + 2 in size, so an int32 lane takes 512
    // of them before it is added into the 64-bit totals.
    constexpr index_t lanes = VectorBytes / 4;
    constexpr int flush_every = 512;
    lane_sums<VectorBytes> acc{};
    int pending = 0;
    const auto flush = [&] {
      for (index_t i = 0; i < lanes; ++i) {
        sum.silhouette += acc.s[i];
        sum.depth += acc.d[i];
        sum.missed += acc.m[i];
      }
      acc = lane_sums<VectorBytes>{};
      pending = 0;
    };
    // A plain row loop, not for_each_run: its callback would be compiled outside the
    // AVX2 instance's target.
    for (index_t y = bounds.y; y < bounds.bottom(); ++y) {
      const auto [x_begin, x_end] = region_row(region, y);
      const row_planes p = planes(y);
      index_t x = x_begin;
      for (; x + lanes <= x_end; x += lanes) {
        pixels<P, VectorBytes>(p, x, c, acc);
        if (++pending == flush_every) flush();
      }
      if (x < x_end) {
        tail<P, VectorBytes>(p, x, x_end - x, c, acc);
        if (++pending == flush_every) flush();
      }
    }
    flush();
#else
    for (index_t y = bounds.y; y < bounds.bottom(); ++y) {
      const auto [x_begin, x_end] = region_row(region, y);
      const row_planes p = planes(y);
      for (index_t x = x_begin; x < x_end; ++x) {
        std::int32_t s = 0, d = 0, m = 0;
        pixel(p.r[x], p.o[x], p.k[x], p.wq[x], c, s, d, m);
        if constexpr (P == pass::store) {
          p.os[x] = s;
          p.od[x] = d;
          p.om[x] = m;
        } else if constexpr (P == pass::change) {
          s -= p.bs[x];
          d -= p.bd[x];
          m -= p.bm[x];
        }
        sum.silhouette += s;
        sum.depth += d;
        sum.missed += m;
      }
    }
#endif
    return sum;
  }

#if defined(__GNUC__)
  template <int VectorBytes>
  struct lane_sums {
    using vi = typename detail::vector_of<std::int32_t, VectorBytes>::type;
    vi s, d, m;
  };
  // pixel() for the `lanes` pixels from column x of a row, added into `acc` (and stored
  // for pass::store). The same IEEE float operations in the same order as pixel(), lane
  // by lane; vectors never cross a function boundary by value (always inlined).
  template <pass P, int VectorBytes>
  ARTICULATE_ALWAYS_INLINE static void pixels(const row_planes& p, index_t x,
                                              const pixel_constants& c,
                                              lane_sums<VectorBytes>& acc) noexcept {
    using vf = typename detail::vector_of<float, VectorBytes>::type;
    using vi = typename detail::vector_of<std::int32_t, VectorBytes>::type;
    vf r, o, k;
    vi wq;
    std::memcpy(&r, p.r + x, sizeof r);
    std::memcpy(&o, p.o + x, sizeof o);
    std::memcpy(&k, p.k + x, sizeof k);
    std::memcpy(&wq, p.wq + x, sizeof wq);
    const vi rb = reinterpret_cast<vi>(r), ob = reinterpret_cast<vi>(o);
    const vi drawn = rb < inf_bits;  // all ones / all zeros, as every condition here
    const vi rendered_fg = rb < c.dmax_bits;
    const vi observed_fg = ob < c.dmax_bits;
    const vi empty_q = wq & (ob < inf_bits);                        // w_i where measured
    const vi diff_bits = reinterpret_cast<vi>(r - o) & 0x7fffffff;  // |R - I|: inf, or NaN
    const vi hit = diff_bits < c.t_bits;
    const vf dh = reinterpret_cast<vf>(diff_bits & hit);
    const vi qd = __builtin_convertvector(dh * dh * k + 0.5f, vi);  // 0 where it misses (dh = 0)
    const vi mq = wq & ~hit;
    // pixel()'s drawn & ((r ^ o) - o) on 0/1 flags is o - (r ^ o) on 0/-1 masks (a pixel
    // not drawn is not rendered foreground, so its change is 0 without the mask).
    vi s = observed_fg - (rendered_fg ^ observed_fg);
    vi m = drawn & (mq - empty_q);
    // pixel()'s drawn & (qd + mq - empty_q): qd is 0 where the pixel misses, and a pixel
    // that hits is drawn.
    vi d = m + qd;
    if constexpr (P == pass::store) {
      std::memcpy(p.os + x, &s, sizeof s);
      std::memcpy(p.od + x, &d, sizeof d);
      std::memcpy(p.om + x, &m, sizeof m);
    } else if constexpr (P == pass::change) {
      vi bs, bd, bm;
      std::memcpy(&bs, p.bs + x, sizeof bs);
      std::memcpy(&bd, p.bd + x, sizeof bd);
      std::memcpy(&bm, p.bm + x, sizeof bm);
      s -= bs;
      d -= bd;
      m -= bm;
    }
    acc.s += s;
    acc.d += d;
    acc.m += m;
  }
  // The last n < lanes pixels of a run, from column x: through pixels() on a copy
  // padded with undrawn pixels (no_model_depth, zero stored terms), which add nothing.
  template <pass P, int VectorBytes>
  ARTICULATE_ALWAYS_INLINE static void tail(const row_planes& p, index_t x, index_t n,
                                            const pixel_constants& c,
                                            lane_sums<VectorBytes>& acc) noexcept {
    constexpr index_t lanes = VectorBytes / 4;
    float r[lanes], o[lanes], k[lanes];
    std::int32_t wq[lanes], bs[lanes] = {}, bd[lanes] = {}, bm[lanes] = {}, os[lanes], od[lanes],
                            om[lanes];
    for (index_t i = 0; i < lanes; ++i) {
      const bool in = i < n;
      r[i] = in ? p.r[x + i] : no_depth;
      o[i] = in ? p.o[x + i] : no_depth;
      k[i] = in ? p.k[x + i] : 0.0f;
      wq[i] = in ? p.wq[x + i] : 0;
      if constexpr (P == pass::change) {
        bs[i] = in ? p.bs[x + i] : 0;
        bd[i] = in ? p.bd[x + i] : 0;
        bm[i] = in ? p.bm[x + i] : 0;
      }
    }
    const row_planes q{r, o, k, wq, bs, bd, bm, os, od, om};
    pixels<P, VectorBytes>(q, 0, c, acc);
    if constexpr (P == pass::store)
      for (index_t i = 0; i < n; ++i) {
        p.os[x + i] = os[i];
        p.od[x + i] = od[i];
        p.om[x + i] = om[i];
      }
  }
#endif

  static constexpr float no_depth = std::numeric_limits<float>::infinity();
  range_likelihood_options options_{};
  // The per-pixel planes the sums read: whether a pixel is measured and foreground
  // follows from observed_ (+inf where not measured, so integer order is float order).
  image<float> observed_;           // metres, +inf = no measurement
  image<float> depth_scale_;        // w_i / (d_thresh^2 quantum)
  image<std::int32_t> weight_q_;    // w_i in quanta
  image<std::uint8_t> foreground_;  // observed foreground
  range_terms empty_{};
};

static_assert(cached_pixel_likelihood<range_likelihood>);

}  // namespace articulate
