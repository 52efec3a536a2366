#pragma once
// Generalized distance transform of sampled functions (Felzenszwalb and Huttenlocher,
// "Distance transforms of sampled functions", thesis ref. [26]), in 1-D and 2-D.
//
//   D(p) = min_q  f(q) + a_x d_x^2 + b_x d_x + a_y d_y^2 + b_y d_y,   d = p - q
//
// Sign convention of the linear terms: d is the displacement FROM the source sample q
// TO the output location p (d = p - q). A positive b_x makes it cheaper to take the
// minimum from a source to the RIGHT of p (q_x > p_x, d_x < 0): in a pictorial structure
// (sec. 3.2.2) with a child at q and its parent at p, the deformation cost
// a d^2 + b d with d = p - q is minimal at d = -b / (2a), i.e. the parent prefers to sit
// at p = q - b / (2a).
//
// This is what makes pictorial-structure assembly linear in the number of locations
// (sec. 3.2.2): the best child location for every parent location in O(n), not O(n^2).
// The quadratic is minimised over the lower envelope of the parabolas rooted at each
// sample, built left to right in one pass and read off in a second (two passes per
// axis, no division at all: breakpoints are compared as cross products; no allocation
// per sample).
//
// Cost entries may be +infinity ("impossible location"): such samples never win. NaN
// entries are treated like +infinity; -infinity is rejected, and so are coefficients with
// which the lowest finite cost plus the lowest deformation falls below -FLT_MAX (an
// output of -infinity would break the next pass). Where every source is
// +infinity the output is +infinity and the arg-min is -1.
// The arg-min map holds the LINEAR index q_y * width + q_x of a minimising source (ties:
// any minimiser). The 2-D transform is separable: rows first, into a transposed buffer,
// then the rows of that buffer (the original columns), so both passes read memory
// contiguously. It allocates one (two with arg-min) width*height buffer per call.

#include <articulate/core/error.hpp>
#include <articulate/core/image.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <string_view>
#include <vector>

namespace articulate {

/// Coefficients of the deformation cost a_x d_x^2 + b_x d_x + a_y d_y^2 + b_y d_y with
/// d = p - q (output location minus source location). Defaults: the plain squared
/// Euclidean distance (a = 1, b = 0), i.e. the distance transform of eq. 3.3/5.6 of a
/// cost image. a_x, a_y must be >= 0 and finite (a = 0 means free movement along that
/// axis up to the linear term); b_x, b_y finite.
struct gdt_options {
  float a_x = 1.0f;  ///< cost per pixel^2 along x: default 1, range [0, inf)
  float b_x = 0.0f;  ///< cost per pixel along x: default 0, any finite value
  float a_y = 1.0f;  ///< cost per pixel^2 along y: default 1, range [0, inf)
  float b_y = 0.0f;  ///< cost per pixel along y: default 0, any finite value
};

namespace detail {

/// Reusable per-call buffers of the 1-D kernel (one allocation per transform).
struct gdt_workspace {
  std::vector<std::int32_t> v;  // sources of the envelope's parabolas
  std::vector<double> hv;       // their h(q) = f(q) + a q^2 - b q
  std::vector<double> zn, zd;   // breakpoint with the previous parabola, as zn / zd (zd >= 0)
  void reserve(index_t n) {
    v.resize(static_cast<std::size_t>(n));
    hv.resize(static_cast<std::size_t>(n));
    zn.resize(static_cast<std::size_t>(n) + 1);
    zd.resize(static_cast<std::size_t>(n) + 1);
  }
};

inline void validate_coefficient(float a, float b, std::string_view where, std::string_view a_name,
                                 std::string_view b_name) {
  require(std::isfinite(a) && a >= 0.0f, where, a_name, "must be finite and >= 0", a);
  require_finite(b, where, b_name);
}

/// 1-D transform of f[0..n) (element i at f[i * in_stride]) into d[i * out_stride], and
/// the arg-min source index into arg[i * arg_stride] when arg != nullptr.
/// Precondition: a >= 0, a and b finite, f has no -infinity, workspace reserved for n.
inline void gdt_1d(const float* f, index_t in_stride, index_t n, float a, float b, float* d,
                   index_t out_stride, std::int32_t* arg, index_t arg_stride, gdt_workspace& ws) {
  constexpr float inf = std::numeric_limits<float>::infinity();
  if (a == 0.0f) {
    // D(p) = b p + min_q (f(q) - b q): one pass for the minimum, one to write.
    double best = std::numeric_limits<double>::infinity();
    std::int32_t best_q = -1;
    for (index_t q = 0; q < n; ++q) {
      const float fq = f[q * in_stride];
      if (!(fq < inf)) continue;
      const double h = static_cast<double>(fq) - static_cast<double>(b) * static_cast<double>(q);
      if (h < best) {
        best = h;
        best_q = static_cast<std::int32_t>(q);
      }
    }
    for (index_t p = 0; p < n; ++p) {
      d[p * out_stride] =
          best_q < 0 ? inf
                     : static_cast<float>(best + static_cast<double>(b) * static_cast<double>(p));
      if (arg != nullptr) arg[p * arg_stride] = best_q;
    }
    return;
  }
  const double ad = a, bd = b;
  std::int32_t* v = ws.v.data();
  double* hv = ws.hv.data();
  double* zn = ws.zn.data();
  double* zd = ws.zd.data();
  // h(q) = f(q) + a q^2 - b q; parabolas q < r intersect at (h(r) - h(q)) / (2a (r - q)),
  // to the right of which r is the better source. Breakpoints stay fractions zn / zd and
  // are compared by cross-multiplication: no division at all. Element 0 carries the
  // breakpoint -infinity (zn = -1, zd = 0), for which "pop" is always false.
  // The top of the stack is kept in registers: the common case (no pop) loads nothing.
  index_t k = -1;  // index of the top of the envelope
  std::int32_t top_v = 0;
  double top_h = 0.0, top_zn = -1.0, top_zd = 0.0;
  for (index_t q = 0; q < n; ++q) {
    const float fq = f[q * in_stride];
    if (!(fq < inf)) continue;  // +inf (and NaN) never win
    const double qd = static_cast<double>(q);
    const double hq = static_cast<double>(fq) + ad * qd * qd - bd * qd;
    if (k < 0) {
      k = 0;
      top_v = static_cast<std::int32_t>(q);
      top_h = hq;
      continue;
    }
    double num, den;
    for (;;) {
      num = hq - top_h;
      den = 2.0 * ad * (qd - static_cast<double>(top_v));
      if (num * top_zd > top_zn * den) break;  // new breakpoint right of the top's: keep it
      --k;                                     // the top is nowhere strictly lowest: drop it
      top_v = v[k];
      top_h = hv[k];
      top_zn = zn[k];
      top_zd = zd[k];
    }
    v[k] = top_v;
    hv[k] = top_h;
    zn[k] = top_zn;
    zd[k] = top_zd;
    ++k;
    top_v = static_cast<std::int32_t>(q);
    top_h = hq;
    top_zn = num;
    top_zd = den;
  }
  if (k >= 0) {
    v[k] = top_v;
    hv[k] = top_h;
    zn[k] = top_zn;
    zd[k] = top_zd;
  }
  if (k < 0) {
    for (index_t p = 0; p < n; ++p) {
      d[p * out_stride] = inf;
      if (arg != nullptr) arg[p * arg_stride] = -1;
    }
    return;
  }
  zn[k + 1] = 1.0;  // +infinity
  zd[k + 1] = 0.0;
  index_t j = 0;
  for (index_t p = 0; p < n; ++p) {
    const double pd = static_cast<double>(p);
    while (zn[j + 1] < pd * zd[j + 1]) ++j;  // next breakpoint strictly left of p
    const index_t q = v[j];
    const double dq = pd - static_cast<double>(q);
    d[p * out_stride] =
        static_cast<float>(static_cast<double>(f[q * in_stride]) + ad * dq * dq + bd * dq);
    if (arg != nullptr) arg[p * arg_stride] = static_cast<std::int32_t>(q);
  }
}

/// The lowest value of a d^2 + b d over the displacements d in [-(n - 1), n - 1]
/// (a >= 0; the continuous minimum, so a lower bound of the integer one).
inline double lowest_deformation(double a, double b, index_t n) {
  const double reach = static_cast<double>(n - 1);
  double d = a > 0.0 ? -b / (2.0 * a) : (b > 0.0 ? -reach : reach);
  d = std::clamp(d, -reach, reach);
  return a * d * d + b * d;
}

/// Rejects -infinity in `cost`, and coefficients with which an output would fall below the lowest
/// float: a pass writing -infinity breaks the next pass's lower envelope. The bound is the lowest
/// finite cost plus the lowest deformation along each axis.
inline void require_finite_outputs(image_view<const float> cost, const gdt_options& o,
                                   bool two_axes, std::string_view where) {
  float lowest = std::numeric_limits<float>::infinity();
  for (index_t y = 0; y < cost.height(); ++y)
    for (index_t x = 0; x < cost.width(); ++x)
      if (cost(x, y) < lowest) lowest = cost(x, y);  // NaN and +inf never lower it
  require(lowest != -std::numeric_limits<float>::infinity(), where, "cost",
          "must not contain -infinity", lowest);
  if (!(lowest < std::numeric_limits<float>::infinity())) return;  // every source impossible
  double bound = static_cast<double>(lowest) + lowest_deformation(o.a_x, o.b_x, cost.width());
  if (two_axes) bound += lowest_deformation(o.a_y, o.b_y, cost.height());
  require(bound > -static_cast<double>(std::numeric_limits<float>::max()), where, "options",
          "must keep the lowest cost plus the lowest deformation above -FLT_MAX (b too large "
          "for a)",
          bound);
}

template <bool WithArg>
void gdt_2d(image_view<const float> cost, image_view<float> out, image_view<std::int32_t> arg_min,
            const gdt_options& options) {
  const index_t w = cost.width(), h = cost.height();
  gdt_workspace ws;
  ws.reserve(w > h ? w : h);
  // Pass 1 along x into `t`, transposed (row x of t = column x), pass 2 along the rows
  // of t, transposed back. Both transposes go through blocks of `block` lines so that
  // every write touches `block` consecutive elements: a plain strided scatter with a
  // power-of-two-ish stride thrashes a few cache sets.
  constexpr index_t block = 16;
  const index_t n_max = w > h ? w : h;
  // Uninitialised (every element is written before it is read): no memset.
  const std::unique_ptr<float[]> t(new float[static_cast<std::size_t>(w * h)]);
  const std::unique_ptr<std::int32_t[]> t_arg(
      new std::int32_t[WithArg ? static_cast<std::size_t>(w * h) : 1]);
  const std::unique_ptr<float[]> buf(new float[static_cast<std::size_t>(block * n_max)]);
  const std::unique_ptr<std::int32_t[]> buf_arg(
      new std::int32_t[static_cast<std::size_t>(block * n_max)]);
  for (index_t y0 = 0; y0 < h; y0 += block) {
    const index_t rows = std::min(block, h - y0);
    // The x arg-min stays in image layout (t_arg(x, y) at y * w + x): only values
    // need transposing.
    for (index_t r = 0; r < rows; ++r)
      gdt_1d(cost.row(y0 + r), 1, w, options.a_x, options.b_x, buf.get() + r * w, 1,
             WithArg ? t_arg.get() + (y0 + r) * w : nullptr, 1, ws);
    for (index_t x = 0; x < w; ++x) {
      float* dst = t.get() + x * h + y0;
      for (index_t r = 0; r < rows; ++r) dst[r] = buf[static_cast<std::size_t>(r * w + x)];
    }
  }
  for (index_t x0 = 0; x0 < w; x0 += block) {
    const index_t cols = std::min(block, w - x0);
    for (index_t c = 0; c < cols; ++c)
      gdt_1d(t.get() + (x0 + c) * h, 1, h, options.a_y, options.b_y, buf.get() + c * h, 1,
             WithArg ? buf_arg.get() + c * h : nullptr, 1, ws);
    for (index_t y = 0; y < h; ++y) {
      float* o = out.row(y) + x0;
      for (index_t c = 0; c < cols; ++c) o[c] = buf[static_cast<std::size_t>(c * h + y)];
      if constexpr (WithArg) {
        std::int32_t* a = arg_min.row(y) + x0;
        for (index_t c = 0; c < cols; ++c) {
          const std::int32_t qy = buf_arg[static_cast<std::size_t>(c * h + y)];
          // Source row qy of column x0 + c; its x arg-min was recorded in pass 1.
          a[c] = qy < 0
                     ? -1
                     : static_cast<std::int32_t>(static_cast<index_t>(qy) * w +
                                                 t_arg[static_cast<std::size_t>(qy * w + x0 + c)]);
        }
      }
    }
  }
}

}  // namespace detail

/// 1-D generalized distance transform: out[p] = min_q f[q] + a (p - q)^2 + b (p - q).
/// `arg_min[p]` (optional, same length) receives a minimising q, -1 if every f is +inf.
/// Allocates two buffers of the input's length.
inline void generalized_distance_transform_1d(image_view<const float> f, image_view<float> out,
                                              image_view<std::int32_t> arg_min, float a = 1.0f,
                                              float b = 0.0f) {
  constexpr std::string_view where = "articulate::generalized_distance_transform_1d";
  require_non_empty(f, where, "f");
  require(f.height() == 1, where, "f", "must be a single row", f.height());
  require_same_size(f, image_view<const float>(out), where, "out");
  if (!arg_min.empty())
    require_same_size(f, image_view<const std::int32_t>(arg_min), where, "arg_min");
  detail::validate_coefficient(a, b, where, "a", "b");
  detail::require_finite_outputs(f, gdt_options{a, b, 0.0f, 0.0f}, false, where);
  detail::gdt_workspace ws;
  ws.reserve(f.width());
  detail::gdt_1d(f.data(), 1, f.width(), a, b, out.data(), 1,
                 arg_min.empty() ? nullptr : arg_min.data(), 1, ws);
}

/// 1-D transform without the arg-min.
inline void generalized_distance_transform_1d(image_view<const float> f, image_view<float> out,
                                              float a = 1.0f, float b = 0.0f) {
  generalized_distance_transform_1d(f, out, image_view<std::int32_t>(), a, b);
}

/// 2-D generalized distance transform of the cost image `cost` into `out` (same size):
///   out(p) = min_q cost(q) + a_x d_x^2 + b_x d_x + a_y d_y^2 + b_y d_y,  d = p - q.
/// `arg_min(p)` = q_y * width + q_x of a minimising source (-1 if all cost is +inf).
inline void generalized_distance_transform(image_view<const float> cost, image_view<float> out,
                                           image_view<std::int32_t> arg_min,
                                           const gdt_options& options = {}) {
  constexpr std::string_view where = "articulate::generalized_distance_transform";
  require_non_empty(cost, where, "cost");
  require_same_size(cost, image_view<const float>(out), where, "out");
  require_same_size(cost, image_view<const std::int32_t>(arg_min), where, "arg_min");
  require(cost.size() <= std::numeric_limits<std::int32_t>::max(), where, "cost",
          "must have fewer than 2^31 pixels for a linear arg-min index", cost.size());
  detail::validate_coefficient(options.a_x, options.b_x, where, "a_x", "b_x");
  detail::validate_coefficient(options.a_y, options.b_y, where, "a_y", "b_y");
  detail::require_finite_outputs(cost, options, true, where);
  detail::gdt_2d<true>(cost, out, arg_min, options);
}

/// 2-D transform without the arg-min map.
inline void generalized_distance_transform(image_view<const float> cost, image_view<float> out,
                                           const gdt_options& options = {}) {
  constexpr std::string_view where = "articulate::generalized_distance_transform";
  require_non_empty(cost, where, "cost");
  require_same_size(cost, image_view<const float>(out), where, "out");
  detail::validate_coefficient(options.a_x, options.b_x, where, "a_x", "b_x");
  detail::validate_coefficient(options.a_y, options.b_y, where, "a_y", "b_y");
  detail::require_finite_outputs(cost, options, true, where);
  detail::gdt_2d<false>(cost, out, image_view<std::int32_t>(), options);
}

/// The transform and its arg-min map as new images.
struct gdt_result {
  image<float> value;
  image<std::int32_t> arg_min;
};

/// Convenience: allocates and returns the transform and arg-min map of `cost`.
[[nodiscard]] inline gdt_result generalized_distance_transform(image_view<const float> cost,
                                                               const gdt_options& options = {}) {
  gdt_result result{image<float>(cost.height(), cost.width()),
                    image<std::int32_t>(cost.height(), cost.width())};
  generalized_distance_transform(cost, view(result.value), view(result.arg_min), options);
  return result;
}

}  // namespace articulate
