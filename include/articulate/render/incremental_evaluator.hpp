#pragma once
// Render-and-score evaluation of poses for the MCMC search of sec. 7.3.5, with
// dirty-region incremental updates: what lets the tracker afford thousands of
// likelihood evaluations per frame.
//
// The evaluator holds a committed state (body parts, rendered depth buffer, summed
// likelihood terms). propose(b) compares b's parts with the committed ones; only the
// pixels a changed part covers, before or after the change, can change depth. That
// dirty region is cleared and redrawn (every part that reaches into it, so changed
// parts are depth-tested against the unchanged ones) into a scratch buffer, and the
// terms change by score_delta(new) - score_delta(old) over it. accept() copies the
// region into the committed buffer; reject() just forgets it.
//
// Two ways to find the region, chosen by the renderer's capabilities:
//  - a span_renderer (depth_renderer.hpp) reports each part's coverage as runs of
//    pixels. The evaluator keeps every committed part's runs, so a proposal rasterizes
//    only its changed parts, once; the dirty region is the per-row hull of the old and
//    new runs (row_spans.hpp), and unchanged parts are shaded from their stored runs.
//    For a slanted forearm that is about half the pixels of its bounding rectangle.
//  - any other depth_renderer: the union of the changed parts' screen bounds, with
//    every part drawn clipped to it.
//
// Exactness: a pixel's depth is a pure function of (part, pixel) and min() is
// order-free, so the committed buffer equals a fresh full render bit for bit; the
// likelihood terms are exact integers (pixel_likelihood.hpp). Hence propose(b) ==
// evaluate(b).energy exactly, after any sequence of accepted and rejected proposals.
//
// With a cached_pixel_likelihood (pixel_likelihood.hpp) the evaluator also keeps the
// committed rendering's per-pixel terms: a proposal then scores only its new pixels
// (sum of new terms minus stored ones) and accept() stores the region's new terms, so
// a rejected proposal, the common case, evaluates each dirty pixel once, not twice.

#include <articulate/core/camera.hpp>
#include <articulate/core/error.hpp>
#include <articulate/core/image.hpp>
#include <articulate/core/rect.hpp>
#include <articulate/core/simd_dispatch.hpp>
#include <articulate/render/cylinder_renderer.hpp>
#include <articulate/render/depth_renderer.hpp>
#include <articulate/render/pixel_likelihood.hpp>
#include <articulate/render/range_likelihood.hpp>
#include <articulate/render/row_spans.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace articulate {

/// One evaluation: the energy (lower is better, p_obs ~ exp(-energy)), its terms, and
/// the rectangle that was re-rendered (the whole body's bounds for a full evaluation).
template <class Terms>
struct evaluation_result {
  double energy = 0;
  Terms terms{};
  rect region{};
  index_t pixels = 0;             ///< pixels re-rendered and scored (the dirty region's area)
  std::size_t changed_parts = 0;  ///< parts that differ from the committed state
};

namespace detail {
template <class L, bool = cached_pixel_likelihood<L>>
struct stored_pixel_terms {
  struct type {};  // the likelihood keeps no per-pixel terms
};
template <class L>
struct stored_pixel_terms<L, true> {
  using type = typename L::pixel_terms;
};
}  // namespace detail

template <depth_renderer Renderer = cylinder_renderer,
          pixel_likelihood Likelihood = range_likelihood>
class incremental_evaluator {
 public:
  using body_type = typename Renderer::body_type;
  using parts_type = typename Renderer::parts_type;
  using terms_type = typename Likelihood::terms_type;
  using result_type = evaluation_result<terms_type>;

  /// `likelihood` must already hold a frame of the camera's size. Call reset() before
  /// the first propose(). Allocates three camera-sized float buffers (rows padded to
  /// whole 8-pixel blocks).
  incremental_evaluator(const pinhole_camera& camera, Likelihood likelihood, Renderer renderer = {})
      : camera_(camera), likelihood_(std::move(likelihood)), renderer_(std::move(renderer)) {
    constexpr std::string_view where = "articulate::incremental_evaluator";
    camera.validate(where);
    require(likelihood_.width() == camera.width && likelihood_.height() == camera.height, where,
            "likelihood",
            "frame must have the camera's size " + std::to_string(camera.width) + "x" +
                std::to_string(camera.height),
            std::to_string(likelihood_.width()) + "x" + std::to_string(likelihood_.height()));
    // Rows padded to whole column blocks, so a renderer's shade_in_blocks may touch the
    // whole last block of a run at the image's right edge.
    current_ = make_image<float>(raster::ceil_div(camera.width, column_block) * column_block,
                                 camera.height, no_model_depth);
    pending_ = current_;
    scratch_ = current_;
    if constexpr (cached_pixel_likelihood<Likelihood>)
      committed_pixels_ = likelihood_.make_pixel_terms();
  }

  [[nodiscard]] const pinhole_camera& camera() const noexcept { return camera_; }
  [[nodiscard]] const Likelihood& likelihood() const noexcept { return likelihood_; }
  [[nodiscard]] const Renderer& renderer() const noexcept { return renderer_; }

  /// Replaces the likelihood (e.g. one holding the next frame) and rescores the
  /// committed body against it; returns the new committed energy.
  double set_likelihood(Likelihood likelihood) {
    require(likelihood.width() == camera_.width && likelihood.height() == camera_.height,
            "articulate::incremental_evaluator::set_likelihood", "likelihood",
            "frame must have the camera's size",
            std::to_string(likelihood.width()) + "x" + std::to_string(likelihood.height()));
    likelihood_ = std::move(likelihood);
    // Per-pixel terms are non-zero only where something is drawn, i.e. inside the parts' bounds.
    terms_ = likelihood_.empty_terms() + score_committed(parts_bounds(parts_));
    pending_valid_ = false;
    return energy();
  }

  /// Full render + score of `body` from scratch; touches no committed state.
  [[nodiscard]] result_type evaluate(const body_type& body) {
    const parts_type parts = renderer_.project(body, camera_);
    size_buffers(parts.size());
    image_view<float> s = camera_view(scratch_);
    clear_region(s, scratch_region_, scratch_spans_);  // only what was drawn last
    scratch_region_ = parts_bounds(parts);
    if constexpr (span_renderer<Renderer>) {
      // Score the per-row hull of the body's coverage, not its bounding box.
      scratch_spans_.reset(full_rows(scratch_region_));
      for (std::size_t i = 0; i < parts.size(); ++i) {
        coverage(parts[i], scratch_runs_[i]);
        add_runs(scratch_spans_, scratch_runs_[i]);
      }
      scratch_spans_.align_columns(column_block);
      scratch_region_ = region_bounds(scratch_spans_);
      shade_parts(parts, scratch_runs_, s);
    } else {
      for (std::size_t i = 0; i < parts.size(); ++i) Renderer::draw(parts[i], s, scratch_region_);
    }
    result_type r;
    r.terms =
        likelihood_.empty_terms() + delta(camera_view(scratch_), scratch_region_, scratch_spans_);
    r.energy = likelihood_.energy(r.terms);
    r.region = scratch_region_;
    r.pixels = region_area(scratch_region_, scratch_spans_);
    r.changed_parts = parts.size();
    return r;
  }

  /// Makes `body` the committed state (full render); returns its energy.
  double reset(const body_type& body) {
    const rect previous = has_state_ ? parts_bounds(parts_) : rect{};
    parts_ = renderer_.project(body, camera_);
    size_buffers(parts_.size());
    current_.setConstant(no_model_depth);
    image_view<float> c = camera_view(current_);
    if constexpr (span_renderer<Renderer>) {
      for (std::size_t i = 0; i < parts_.size(); ++i) coverage(parts_[i], committed_runs_[i]);
      shade_parts(parts_, committed_runs_, c);
    } else {
      for (std::size_t i = 0; i < parts_.size(); ++i) Renderer::draw(parts_[i], c, c.bounds());
    }
    // Over the old body's bounds too, so its stored pixel terms are overwritten (by 0).
    terms_ = likelihood_.empty_terms() + score_committed(unite(previous, parts_bounds(parts_)));
    has_state_ = true;
    pending_valid_ = false;
    return energy();
  }

  /// The energy of `body`, computed incrementally from the committed state. The
  /// proposal stays pending until accept() or reject() (a new propose() replaces it).
  double propose(const body_type& body) { return propose_result(body).energy; }

  /// As propose(), with the terms, the dirty rectangle (the bounds of the dirty
  /// region) and the number of changed parts.
  result_type propose_result(const body_type& body) {
    require(has_state_, "articulate::incremental_evaluator::propose", "state",
            "must be initialised by reset() first", "none");
    pending_valid_ = false;  // a proposal that throws below leaves nothing to accept
    // pending_parts_[i] is the proposal's part i where changed_[i], else parts_[i] holds it
    // (pending_part(i)).
    if constexpr (requires {
                    renderer_.project_changes(body, camera_, parts_, pending_parts_,
                                              changed_.data());
                  }) {
      // Projects and writes only the changed parts.
      (void)renderer_.project_changes(body, camera_, parts_, pending_parts_, changed_.data());
    } else {
      if constexpr (requires { renderer_.project(body, camera_, parts_); })
        pending_parts_ = renderer_.project(body, camera_, parts_);  // reuses unchanged parts
      else
        pending_parts_ = renderer_.project(body, camera_);
      for (std::size_t i = 0; i < parts_.size(); ++i)
        changed_[i] = !(pending_parts_[i] == parts_[i]);
    }
    rect dirty{};
    std::size_t changed = 0;
    for (std::size_t i = 0; i < parts_.size(); ++i) {
      if (changed_[i]) {
        dirty =
            unite(dirty, unite(Renderer::bounds(parts_[i]), Renderer::bounds(pending_parts_[i])));
        ++changed;
      }
    }
    if constexpr (span_renderer<Renderer>) {
      pending_spans_.reset(full_rows(dirty));
      for (std::size_t i = 0; i < parts_.size(); ++i)
        if (changed_[i]) {
          coverage(pending_parts_[i], pending_runs_[i]);
          add_runs(pending_spans_, committed_runs_[i]);
          add_runs(pending_spans_, pending_runs_[i]);
        }
      pending_spans_.align_columns(column_block);
      dirty = region_bounds(pending_spans_);
    }
    pending_region_ = dirty;
    result_type r;
    r.region = dirty;
    r.pixels = region_area(dirty, pending_spans_);
    r.changed_parts = changed;
    if (dirty.empty()) {
      pending_terms_ = terms_;
    } else {
      image_view<float> p = camera_view(pending_);
      if constexpr (span_renderer<Renderer>) {
        redraw_pending();
      } else {
        clear_region(p, dirty, pending_spans_);
        for (std::size_t i = 0; i < parts_.size(); ++i) Renderer::draw(pending_part(i), p, dirty);
      }
      pending_terms_ = terms_ + change(dirty, pending_spans_);
    }
    pending_valid_ = true;
    r.terms = pending_terms_;
    r.energy = likelihood_.energy(pending_terms_);
    return r;
  }

  /// Commits the pending proposal (copies its dirty region).
  void accept() {
    require(pending_valid_, "articulate::incremental_evaluator::accept", "proposal",
            "must be pending (call propose() first)", "none");
    if (!pending_region_.empty()) {
      image_view<float> c = camera_view(current_);
      image_view<const float> p = camera_view(pending_);
      const auto copy = [&](index_t y, index_t x0, index_t x1) {
        std::copy(p.row(y) + x0, p.row(y) + x1, c.row(y) + x0);
      };
      if constexpr (span_renderer<Renderer>)
        for_each_run(pending_spans_, copy);
      else
        for_each_run(pending_region_, copy);
      if constexpr (cached_pixel_likelihood<Likelihood>) {
        if constexpr (span_renderer<Renderer>)
          (void)likelihood_.store_terms(camera_view(current_), pending_spans_, committed_pixels_);
        else
          (void)likelihood_.store_terms(camera_view(current_), pending_region_, committed_pixels_);
      }
    }
    for (std::size_t i = 0; i < parts_.size(); ++i)
      if (changed_[i]) {
        if constexpr (span_renderer<Renderer>) std::swap(committed_runs_[i], pending_runs_[i]);
        parts_[i] = pending_parts_[i];
      }
    terms_ = pending_terms_;
    pending_valid_ = false;
  }

  /// Drops the pending proposal; the committed state is untouched.
  void reject() noexcept { pending_valid_ = false; }

  [[nodiscard]] double energy() const { return likelihood_.energy(terms_); }
  [[nodiscard]] const terms_type& terms() const noexcept { return terms_; }
  /// The committed rendered depth (no_model_depth where nothing is drawn).
  [[nodiscard]] image_view<const float> rendered() const { return camera_view(current_); }
  [[nodiscard]] const parts_type& parts() const noexcept { return parts_; }

 private:
  // One run of a part's coverage: row y, columns [x0, x1).
  struct run {
    index_t y, x0, x1;
  };
  using runs = std::vector<run>;

  // Dirty regions are widened to whole blocks of 8 columns (any superset of the changed
  // pixels is exact, every part reaching into it being redrawn): the likelihood's
  // vector loops then run without scalar remainders, which on runs of 10-20 pixels
  // (a limb's row) cost more than the extra pixels.
  static constexpr index_t column_block = 8;
  // A rendering buffer as a camera-sized view (its rows are padded to whole column blocks).
  [[nodiscard]] image_view<float> camera_view(image<float>& depth) const {
    return image_view<float>(depth.data(), camera_.width, camera_.height, depth.cols());
  }
  [[nodiscard]] image_view<const float> camera_view(const image<float>& depth) const {
    return image_view<const float>(depth.data(), camera_.width, camera_.height, depth.cols());
  }
  // The image's full rows that `r` spans: the frame for a region that align_columns may widen.
  [[nodiscard]] rect full_rows(const rect& r) const noexcept {
    return r.empty() ? rect{} : rect{0, r.y, camera_.width, r.height};
  }

  // Part i of the pending proposal.
  [[nodiscard]] const auto& pending_part(std::size_t i) const noexcept {
    return changed_[i] ? pending_parts_[i] : parts_[i];
  }

  [[nodiscard]] static rect parts_bounds(const parts_type& parts) {
    rect r{};
    for (std::size_t i = 0; i < parts.size(); ++i) r = unite(r, Renderer::bounds(parts[i]));
    return r;
  }

  void size_buffers(std::size_t parts) {
    committed_runs_.resize(parts);
    pending_runs_.resize(parts);
    scratch_runs_.resize(parts);
    changed_.resize(parts);
  }
  // The part's runs, sorted by row (a part may give several runs per row, in any order).
  template <class Part>
  static void coverage(const Part& part, runs& out) {
    out.clear();
    Renderer::for_each_span(part, Renderer::bounds(part), [&](index_t y, index_t x0, index_t x1) {
      out.push_back(run{y, x0, x1});
    });
    const auto by_row = [](const run& a, const run& b) { return a.y < b.y; };
    if (!std::is_sorted(out.begin(), out.end(), by_row))
      std::stable_sort(out.begin(), out.end(), by_row);
  }
  static void add_runs(row_spans& spans, const runs& rs) { spans.add_all(rs.begin(), rs.end()); }
  // shade() of runs of one part into a buffer with padded rows: with whole masked vectors
  // when the renderer offers them (its block_shader, else its shade_in_blocks), the part's
  // numbers set up once for all its runs. Wide: the caller is compiled for AVX2.
  template <bool Wide, class Part>
  struct span_shader {
    const Part& part;
    ARTICULATE_ALWAYS_INLINE explicit span_shader(const Part& p) : part(p) {}
    ARTICULATE_ALWAYS_INLINE void operator()(float* row, index_t y, index_t x0, index_t x1) const {
      if constexpr (requires { Renderer::shade_in_blocks(part, row, y, x0, x1); }) {
        static_assert(column_block % Renderer::shade_block == 0);
        Renderer::shade_in_blocks(part, row, y, x0, x1);
      } else {
        Renderer::shade(part, row, y, x0, x1);
      }
    }
  };
  template <bool Wide, class Part>
    requires requires { typename Renderer::template block_shader<Wide>; }
  struct span_shader<Wide, Part> {
    static_assert(column_block % Renderer::shade_block == 0);
    typename Renderer::template block_shader<Wide> shade;
    ARTICULATE_ALWAYS_INLINE explicit span_shader(const Part& part) : shade(part) {}
    ARTICULATE_ALWAYS_INLINE void operator()(float* row, index_t y, index_t x0, index_t x1) const {
      shade(row, y, x0, x1);
    }
  };
  // Shades every run of every part into `depth`; instantiated for SSE2 and AVX2 like
  // redraw_pending().
  static void shade_parts(const parts_type& parts, const std::vector<runs>& part_runs,
                          image_view<float> depth) {
#if ARTICULATE_AVX2_DISPATCH
    if (use_avx2()) return shade_parts_avx2(parts, part_runs, depth);
#endif
    shade_parts_body<false>(parts, part_runs, depth);
  }
#if ARTICULATE_AVX2_DISPATCH
  ARTICULATE_TARGET_AVX2 static void shade_parts_avx2(const parts_type& parts,
                                                      const std::vector<runs>& part_runs,
                                                      image_view<float> depth) {
    shade_parts_body<true>(parts, part_runs, depth);
  }
#endif
  template <bool Wide>
  ARTICULATE_ALWAYS_INLINE static void shade_parts_body(const parts_type& parts,
                                                        const std::vector<runs>& part_runs,
                                                        image_view<float> depth) {
    for (std::size_t i = 0; i < parts.size(); ++i) {
      const span_shader<Wide, std::remove_cvref_t<decltype(parts[i])>> shade(parts[i]);
      for (const run& r : part_runs[i]) shade(depth.row(r.y), r.y, r.x0, r.x1);
    }
  }
  // span_renderer: clears the pending dirty region and shades into it every part's runs
  // (the changed parts' new ones, the others' committed ones) clipped to it. The body is
  // instantiated for SSE2 and AVX2 (simd_dispatch.hpp): the renderer's shading inlines
  // into it and runs 8 wide.
  void redraw_pending() {
#if ARTICULATE_AVX2_DISPATCH
    if (use_avx2()) return redraw_pending_avx2();
#endif
    redraw_pending_body<false>();
  }
#if ARTICULATE_AVX2_DISPATCH
  ARTICULATE_TARGET_AVX2 void redraw_pending_avx2() { redraw_pending_body<true>(); }
#endif
  template <bool Wide>
  ARTICULATE_ALWAYS_INLINE void redraw_pending_body() {
    const row_spans& region = pending_spans_;
    image_view<float> depth = camera_view(pending_);
    clear_blocks(depth, region);
    const rect box = region_bounds(region);
    for (std::size_t i = 0; i < parts_.size(); ++i) {
      const bool moved = changed_[i] != 0;
      const auto& part = moved ? pending_parts_[i] : parts_[i];
      if (!overlaps(Renderer::bounds(part), box)) continue;
      const runs& rs = moved ? pending_runs_[i] : committed_runs_[i];  // sorted by row
      const span_shader<Wide, std::remove_cvref_t<decltype(part)>> shade(part);
      for (auto it = first_run_from(rs, region.first_row());
           it != rs.end() && it->y < region.last_row(); ++it) {
        const auto [c0, c1] = region.row(it->y);
        const index_t x0 = std::max(it->x0, c0), x1 = std::min(it->x1, c1);
        if (x0 < x1) shade(depth.row(it->y), it->y, x0, x1);
      }
    }
  }
  // Whether two rectangles inside the image share a pixel.
  [[nodiscard]] static bool overlaps(const rect& a, const rect& b) noexcept {
    return a.x < b.x + b.width && b.x < a.x + a.width && a.y < b.y + b.height &&
           b.y < a.y + a.height && !a.empty() && !b.empty();
  }
  // The first run of `rs` (sorted by row) at row y or below: std::lower_bound, starting
  // from where a part with one run on each row has it.
  [[nodiscard]] static typename runs::const_iterator first_run_from(const runs& rs, index_t y) {
    if (rs.empty()) return rs.end();
    const index_t guess = std::clamp<index_t>(y - rs.front().y, 0, static_cast<index_t>(rs.size()));
    auto it = rs.begin() + guess;
    while (it != rs.begin() && std::prev(it)->y >= y) --it;
    while (it != rs.end() && it->y < y) ++it;
    return it;
  }
  // The dirty region is `spans` with a span_renderer, else the rectangle `box`.
  [[nodiscard]] static index_t region_area(const rect& box, const row_spans& spans) noexcept {
    if constexpr (span_renderer<Renderer>)
      return box.empty() ? 0 : spans.area();
    else
      return box.area();
  }
  // Sets the dirty region (`spans` with a span_renderer, else `box`) to no_model_depth.
  static void clear_region(image_view<float> depth, const rect& box, const row_spans& spans) {
    if constexpr (span_renderer<Renderer>)
      clear_blocks(depth, spans);
    else
      for_each_run(box, [&](index_t y, index_t x0, index_t x1) {
        std::fill(depth.row(y) + x0, depth.row(y) + x1, no_model_depth);
      });
  }
  // Sets an aligned region (whole column blocks; the last one of a row at the image's
  // right edge reaches into the padding, which holds no_model_depth too) to
  // no_model_depth, block by block: a fill of a constant 8 floats becomes vector stores
  // at -O2 too, a run of unknown length does not (and costs a noticeable part of an
  // evaluation).
  ARTICULATE_ALWAYS_INLINE static void clear_blocks(image_view<float> depth,
                                                    const row_spans& region) {
    for (index_t y = region.first_row(); y < region.last_row();
         ++y) {  // no for_each_run: see accumulate
      const auto [x0, x1] = region.row(y);
      float* row = depth.row(y);
      for (index_t x = x0; x < x1; x += column_block)
        std::fill_n(row + x, column_block, no_model_depth);
    }
  }
  // The likelihood's sums over the dirty region: over the row_spans directly when the
  // likelihood takes them, else run by run (each run a one-row rectangle).
  [[nodiscard]] terms_type delta(image_view<const float> rendered, const rect& box,
                                 const row_spans& spans) const {
    if constexpr (!span_renderer<Renderer>) {
      return likelihood_.score_delta(rendered, box);
    } else if constexpr (requires { likelihood_.score_delta(rendered, spans); }) {
      return likelihood_.score_delta(rendered, spans);
    } else {
      terms_type t{};
      for_each_run(spans, [&](index_t y, index_t x0, index_t x1) {
        t = t + likelihood_.score_delta(rendered, rect{x0, y, x1 - x0, 1});
      });
      return t;
    }
  }
  // Committed -> pending change over the dirty region: from the stored committed pixel
  // terms when the likelihood keeps them, else by scoring both renderings.
  [[nodiscard]] terms_type change(const rect& box, const row_spans& spans) const {
    if constexpr (cached_pixel_likelihood<Likelihood> && span_renderer<Renderer>)
      return likelihood_.score_change(committed_pixels_, camera_view(pending_), spans);
    else if constexpr (cached_pixel_likelihood<Likelihood>)
      return likelihood_.score_change(committed_pixels_, camera_view(pending_), box);
    else
      return delta(camera_view(pending_), box, spans) - delta(camera_view(current_), box, spans);
  }
  // The committed rendering's terms over `box` (holding all its drawn pixels), stored
  // per pixel when the likelihood keeps them.
  [[nodiscard]] terms_type score_committed(const rect& box) {
    if constexpr (cached_pixel_likelihood<Likelihood>)
      return likelihood_.store_terms(camera_view(current_), box, committed_pixels_);
    else
      return likelihood_.score_delta(camera_view(current_), box);
  }

  pinhole_camera camera_;
  Likelihood likelihood_;
  Renderer renderer_;
  image<float> current_, pending_, scratch_;
  rect scratch_region_{};
  parts_type parts_{}, pending_parts_{};
  terms_type terms_{}, pending_terms_{};
  rect pending_region_{};
  // span_renderer only: each part's coverage (committed, proposed, last evaluate()),
  // and the dirty regions of the pending proposal and of the last evaluate().
  std::vector<runs> committed_runs_, pending_runs_, scratch_runs_;
  row_spans scratch_spans_, pending_spans_;
  std::vector<unsigned char> changed_;  // parts that differ from the committed ones
  // cached_pixel_likelihood only: the committed rendering's per-pixel terms.
  typename detail::stored_pixel_terms<Likelihood>::type committed_pixels_{};
  bool has_state_ = false;
  bool pending_valid_ = false;
};

}  // namespace articulate
