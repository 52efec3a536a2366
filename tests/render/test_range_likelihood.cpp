#include <articulate/core/random.hpp>
#include <articulate/core/simd_dispatch.hpp>
#include <articulate/imgproc/sobel.hpp>
#include <articulate/render/depth_conversion.hpp>
#include <articulate/render/depth_renderer.hpp>
#include <articulate/render/range_likelihood.hpp>
#include <articulate/render/row_spans.hpp>

#include "test_support.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

using namespace articulate;

namespace {
const float nan_f = std::numeric_limits<float>::quiet_NaN();

// Direct per-pixel evaluation of eq. 7.4-7.9 in double, from the definitions in the
// header: missing and not-drawn are "nothing"; nothing matches nothing.
struct reference_terms {
  double phi_s = 0, phi_d = 0, phi_dt = 0;
};
// With row_step k, over the rows sampled_row_offset(k) + j k only, the weights still
// from the whole frame's Sobel.
reference_terms reference(const image<float>& observed, const image<float>& rendered,
                          const range_likelihood_options& o, index_t row_step = 1) {
  image<float> filled = observed;
  for (index_t i = 0; i < filled.size(); ++i)
    if (!has_depth(filled(i))) filled(i) = static_cast<float>(o.max_depth);
  // Sobel written out directly (reflect-101 borders).
  const index_t w = observed.cols(), h = observed.rows();
  const auto at = [&](index_t x, index_t y) {
    const auto refl = [](index_t i, index_t n) {
      return i < 0 ? -i : (i >= n ? 2 * n - 2 - i : i);
    };
    return static_cast<double>(filled(refl(y, h), refl(x, w)));
  };
  reference_terms t;
  for (index_t y = sampled_row_offset(row_step); y < h; y += row_step)
    for (index_t x = 0; x < w; ++x) {
      const double gx = at(x + 1, y - 1) + 2 * at(x + 1, y) + at(x + 1, y + 1) - at(x - 1, y - 1) -
                        2 * at(x - 1, y) - at(x - 1, y + 1);
      const double gy = at(x - 1, y + 1) + 2 * at(x, y + 1) + at(x + 1, y + 1) - at(x - 1, y - 1) -
                        2 * at(x, y - 1) - at(x + 1, y - 1);
      const double wi =
          1.0 / (1.0 + o.alpha * o.sobel_units_per_metre * std::sqrt(gx * gx + gy * gy));
      const double obs = observed(y, x), ren = rendered(y, x);
      const bool has_obs = has_depth(obs), has_ren = has_depth(ren);
      const bool fg_obs = has_obs && obs < o.max_depth, fg_ren = has_ren && ren < o.max_depth;
      t.phi_s += (fg_obs != fg_ren) ? 1 : 0;
      if (!has_obs && !has_ren) continue;
      const bool hit = has_obs && has_ren && std::fabs(ren - obs) < o.depth_threshold;
      const double th2 = o.depth_threshold * o.depth_threshold;
      t.phi_d += wi * (hit ? (ren - obs) * (ren - obs) : th2);
      t.phi_dt += wi * (hit ? 0.0 : 1.0);
    }
  return t;
}

// A random scene: a noisy observed frame with holes and background, and a rendering of
// blobs and planes partly matching it.
void random_scene(random_engine& g, index_t w, index_t h, image<float>& observed,
                  image<float>& rendered) {
  observed.resize(h, w);
  rendered.resize(h, w);
  const double cx = uniform(g, 0, static_cast<double>(w)),
               cy = uniform(g, 0, static_cast<double>(h));
  const double rad = uniform(g, 5, 20);
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x) {
      const double dist = std::hypot(static_cast<double>(x) - cx, static_cast<double>(y) - cy);
      float o = dist < rad
                    ? static_cast<float>(2.0 + 0.01 * static_cast<double>(x) + normal(g, 0.0, 0.05))
                    : static_cast<float>(4.0 + normal(g, 0.0, 0.02));
      const double u = uniform01(g);
      if (u < 0.05)
        o = 0.0f;
      else if (u < 0.08)
        o = nan_f;
      observed(y, x) = o;
      float r = no_model_depth;
      if (dist < rad * uniform(g, 0.8, 1.3))
        r = static_cast<float>(2.0 + 0.01 * static_cast<double>(x) + normal(g, 0.0, 0.08));
      if (uniform01(g) < 0.02) r = static_cast<float>(uniform(g, 0.5, 5.0));  // far / beyond D_max
      rendered(y, x) = r;
    }
}
}  // namespace

static_assert(pixel_likelihood<range_likelihood>);
static_assert(!pixel_likelihood<int>);
static_assert(!pixel_likelihood<range_likelihood_options>);

TEST_CASE("range_likelihood: terms match a direct per-pixel reference on random scenes") {
  random_engine g(17);
  for (int k = 0; k < 30; ++k) {
    const index_t w = 20 + static_cast<index_t>(uniform_index(g, 40)),
                  h = 15 + static_cast<index_t>(uniform_index(g, 30));
    image<float> observed, rendered;
    random_scene(g, w, h, observed, rendered);
    range_likelihood_options o;
    if (k % 3 == 1) {
      o.max_depth = 4.5;  // background inside D_max: everything foreground
      o.alpha = 1e-3;
    }
    range_likelihood l(o);
    const pinhole_camera cam{100, 100, 10, 10, w, h};
    l.set_frame(view(observed), cam);
    const range_terms t = l.empty_terms() + l.score_delta(view(rendered), rect{0, 0, w, h});
    const reference_terms ref = reference(observed, rendered, o);
    const auto n = static_cast<double>(w * h);
    CHECK(l.phi_s(t) == ref.phi_s);  // a count: exact
    // Quantisation (<= 2^-21 per pixel, in units of d_thresh^2 resp. one pixel) plus
    // float arithmetic per pixel (< 1e-6 relative).
    const double th2 = o.depth_threshold * o.depth_threshold;
    CHECK(std::fabs(l.phi_d(t) - ref.phi_d) <= n * th2 * (std::ldexp(1.0, -21) + 1e-6));
    CHECK(std::fabs(l.phi_dt(t) - ref.phi_dt) <= n * (std::ldexp(1.0, -21) + 1e-6));
    CHECK(l.energy(t) == doctest::Approx(o.lambda_silhouette * ref.phi_s +
                                         o.lambda_depth * ref.phi_d + o.lambda_missed * ref.phi_dt)
                             .epsilon(1e-6));
    // Region sums add up exactly.
    const rect left{0, 0, w / 2, h}, right{w / 2, 0, w - w / 2, h};
    CHECK(l.score_delta(view(rendered), left) + l.score_delta(view(rendered), right) ==
          l.score_delta(view(rendered), rect{0, 0, w, h}));
    // A row_spans region sums exactly its runs, each a one-row rectangle; the change
    // between two renderings is the difference of their sums.
    const rect inner{1, 1, w - 2, h - 2};
    row_spans spans, spans_inner;  // spans_inner: the same runs clipped to `inner`
    spans.reset(rect{0, 0, w, h});
    spans_inner.reset(inner);
    range_terms by_runs{};
    for (index_t y = 1; y < h; y += 3) {
      const auto x0 = static_cast<index_t>(uniform_index(g, static_cast<std::uint64_t>(w)));
      const auto x1 =
          x0 + 1 + static_cast<index_t>(uniform_index(g, static_cast<std::uint64_t>(w - x0)));
      spans.add(y, x0, x1);
      spans_inner.add(y, x0, x1);
      by_runs = by_runs + l.score_delta(view(rendered), rect{x0, y, x1 - x0, 1});
    }
    CHECK(l.score_delta(view(rendered), spans) == by_runs);
    // Stored per-pixel terms: each is its pixel's one-pixel sum; pixels outside the
    // stored region stay untouched (0); a change is scored against the stored terms.
    range_likelihood::pixel_terms stored = l.make_pixel_terms();
    CHECK(l.store_terms(view(observed), inner, stored) == l.score_delta(view(observed), inner));
    for (int probe = 0; probe < 20; ++probe) {
      const auto x = static_cast<index_t>(uniform_index(g, static_cast<std::uint64_t>(w)));
      const auto y = static_cast<index_t>(uniform_index(g, static_cast<std::uint64_t>(h)));
      const range_terms one =
          inner.contains(x, y) ? l.score_delta(view(observed), rect{x, y, 1, 1}) : range_terms{};
      CHECK(range_terms{stored.silhouette(y, x), stored.depth(y, x), stored.missed(y, x)} == one);
    }
    // The SSE2 and AVX2 instances of the kernel (simd_dispatch.hpp) agree bit for bit.
    allow_avx2(false);
    range_likelihood::pixel_terms stored_sse2 = l.make_pixel_terms();
    const range_terms full_sse2 = l.score_delta(view(rendered), rect{0, 0, w, h});
    const range_terms inner_sse2 = l.store_terms(view(observed), inner, stored_sse2);
    const range_terms change_sse2 = l.score_change(stored_sse2, view(rendered), spans);
    allow_avx2(true);
    CHECK(full_sse2 == l.score_delta(view(rendered), rect{0, 0, w, h}));
    CHECK(inner_sse2 == l.score_delta(view(observed), inner));
    CHECK((stored_sse2.silhouette == stored.silhouette).all());
    CHECK((stored_sse2.depth == stored.depth).all());
    CHECK((stored_sse2.missed == stored.missed).all());
    CHECK(change_sse2 == l.score_change(stored, view(rendered), spans));
    CHECK(l.score_change(stored, view(rendered), spans) ==
          l.score_delta(view(rendered), spans) - l.score_delta(view(observed), spans_inner));
  }
}

TEST_CASE(
    "range_likelihood: a row-sampled frame scores the sampled rows with the whole frame's "
    "weights") {
  random_engine g(23);
  for (int k = 0; k < 24; ++k) {
    const index_t w = 20 + static_cast<index_t>(uniform_index(g, 40)),
                  h = 15 + static_cast<index_t>(uniform_index(g, 30));
    const index_t step = 1 + static_cast<index_t>(uniform_index(g, 5));
    image<float> observed, rendered;
    random_scene(g, w, h, observed, rendered);
    range_likelihood_options o;
    o.alpha = k % 2 ? 1e-3 : 1e-4;  // weights that differ where the rows' Sobel would
    range_likelihood l(o);
    const pinhole_camera cam{100, 100, 10, 10, w, h};
    l.set_frame(view(observed), cam, step);
    CHECK(l.width() == w);
    CHECK(l.height() == cam.sampled_rows(step).height);
    // The rendering as the sampled camera sees it: the same rows of the full one.
    const image_view<const float> sampled = view(rendered).sampled_rows(step);
    const range_terms t = l.empty_terms() + l.score_delta(sampled, rect{0, 0, w, l.height()});
    const reference_terms ref = reference(observed, rendered, o, step);
    const auto n = static_cast<double>(w * l.height());
    const double th2 = o.depth_threshold * o.depth_threshold;
    CHECK(l.phi_s(t) == ref.phi_s);
    CHECK(std::fabs(l.phi_d(t) - ref.phi_d) <= n * th2 * (std::ldexp(1.0, -21) + 1e-6));
    CHECK(std::fabs(l.phi_dt(t) - ref.phi_dt) <= n * (std::ldexp(1.0, -21) + 1e-6));
    // Nothing drawn: the empty terms are the sampled rows' alone.
    CHECK(l.phi_s(l.empty_terms()) ==
          reference(observed, make_image<float>(w, h, no_model_depth), o, step).phi_s);
  }
  // The weights are sampled, not recomputed from the sampled rows: a horizontal depth
  // edge between rows 3 and 4 down-weights rows 3 and 4 (their Sobel sees it), and with
  // step 3 rows 1, 4, 7 are kept, so the kept row 4 is down-weighted and row 1 is not.
  image<float> edge = make_image<float>(12, 9, 1.0f);
  for (index_t y = 4; y < 9; ++y)
    for (index_t x = 0; x < 12; ++x) edge(y, x) = 2.0f;
  range_likelihood full, rows;
  const pinhole_camera cam{100, 100, 5.5, 4, 12, 9};
  full.set_frame(view(edge), cam);
  rows.set_frame(view(edge), cam, 3);
  CHECK(rows.height() == 3);
  for (index_t j = 0; j < 3; ++j)
    for (index_t x = 0; x < 12; ++x) CHECK(rows.weight(x, j) == full.weight(x, 1 + 3 * j));
  CHECK(rows.weight(5, 1) < 0.99f);
  CHECK(rows.weight(5, 0) == 1.0f);
  CHECK_THROWS_NAMING(rows.set_frame(view(edge), cam, 0), "row_step");
  CHECK_THROWS_NAMING(rows.set_frame(view(edge), cam, 10), "row_step");
}

TEST_CASE("range_likelihood: missing depth, empty rendering, weights") {
  const index_t w = 12, h = 10;
  image<float> observed = make_image<float>(w, h, 2.0f);
  observed(3, 3) = 0.0f;
  observed(4, 4) = nan_f;
  range_likelihood l;
  const pinhole_camera cam{50, 50, 6, 5, w, h};
  l.set_frame(view(observed), cam);
  // Nothing rendered: every measured pixel is a silhouette miss and a depth miss.
  const range_terms e = l.empty_terms();
  CHECK(l.phi_s(e) == static_cast<double>(w * h - 2));
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x) {
      const float wi = l.weight(x, y);
      CHECK(std::isfinite(wi));
      CHECK(wi > 0.0f);
      CHECK(wi <= 1.0f);
    }
  CHECK(l.weight(0, 0) == doctest::Approx(1.0));  // flat: no edge
  CHECK(l.weight(3, 2) < 0.9f);                   // next to the hole: a discontinuity
  // A perfect rendering costs only at the holes (rendered there, nothing observed).
  image<float> rendered = observed;
  rendered(3, 3) = 2.0f;
  rendered(4, 4) = 2.0f;
  const range_terms t = l.empty_terms() + l.score_delta(view(rendered), rect{0, 0, w, h});
  CHECK(l.phi_s(t) == 2.0);
  CHECK(l.phi_dt(t) ==
        doctest::Approx(static_cast<double>(l.weight(3, 3) + l.weight(4, 4))).epsilon(1e-5));
  // Rendering nothing where nothing is observed costs nothing.
  rendered(3, 3) = no_model_depth;
  rendered(4, 4) = no_model_depth;
  const range_terms z = l.empty_terms() + l.score_delta(view(rendered), rect{0, 0, w, h});
  CHECK(z == range_terms{});
  CHECK(l.energy(z) == 0.0);
}

TEST_CASE("depth_from_millimetres: wraps a 16-bit buffer without copying") {
  std::vector<std::uint16_t> buffer = {0, 1000, 2500, 65535, 7, 0, 1, 2, 3, 4, 5, 6};
  // A 3x2 view with stride 6 over the caller's buffer.
  const image_view<const std::uint16_t> mm(buffer.data(), 3, 2, 6);
  const image<float> m = depth_from_millimetres(mm);
  CHECK(m.rows() == 2);
  CHECK(m.cols() == 3);
  CHECK(m(0, 0) == 0.0f);
  CHECK_FALSE(has_depth(m(0, 0)));
  CHECK(m(0, 1) == doctest::Approx(1.0));
  CHECK(m(0, 2) == doctest::Approx(2.5));
  CHECK(m(1, 0) == doctest::Approx(0.001));
  CHECK(m(1, 2) == doctest::Approx(0.003));
  // The likelihood accepts the millimetre buffer directly and agrees with metres.
  range_likelihood a, b;
  const pinhole_camera cam{50, 50, 1, 1, 3, 2};
  a.set_frame(mm, cam);
  b.set_frame(view(m), cam);
  CHECK(a.empty_terms() == b.empty_terms());
  // ... also row-sampled: the 16-bit overload passes the row step on.
  a.set_frame(mm, cam, 2);
  b.set_frame(view(m), cam, 2);
  CHECK(a.height() == 1);
  CHECK(a.empty_terms() == b.empty_terms());
  CHECK_THROWS_NAMING(a.set_frame(mm, cam, 3), "row_step");
  image<float> wrong(3, 3);
  CHECK_THROWS_NAMING(depth_from_millimetres(mm, view(wrong)), "out");
}

TEST_CASE("range_likelihood: bad input throws naming the parameter") {
  range_likelihood l;
  const image<float> depth = make_image<float>(176, 144, 2.0f);
  const pinhole_camera cam = pinhole_camera::from_horizontal_fov(176, 144, 0.8);
  CHECK_NOTHROW(l.set_frame(view(depth), cam));
  const image<float> small = make_image<float>(88, 72, 2.0f);
  CHECK_THROWS_NAMING(l.set_frame(view(small), cam), "depth");
  pinhole_camera bad = cam;
  bad.height = 0;
  CHECK_THROWS_NAMING(l.set_frame(view(depth), bad), "height");
  range_likelihood_options o;
  o.depth_threshold = 0;
  CHECK_THROWS_NAMING(range_likelihood(o), "depth_threshold");
  o = {};
  o.max_depth = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_NAMING(range_likelihood(o), "max_depth");
  o = {};
  o.lambda_depth = -1;
  CHECK_THROWS_NAMING(range_likelihood(o), "lambda_depth");
  o = {};
  o.alpha = -1e-4;
  CHECK_THROWS_NAMING(range_likelihood(o), "alpha");
}
