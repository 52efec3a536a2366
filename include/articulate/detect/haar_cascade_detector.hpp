#pragma once
// Multi-scale detection with a boosted Haar cascade (haar_cascade.hpp), the face detection
// module of Fig. 3.1, with the semantics of OpenCV's cv::CascadeClassifier::detectMultiScale
// so that a cascade trained for OpenCV finds the same objects here:
//
//  1. Scales: s_k = scale_factor^k (k = 0, 1, ...) while the window, round(s_k * window
//     size), fits in the image; those whose window is below min_size are skipped, and the
//     scan stops at the first above max_size (0 = the image size).
//  2. Each scale shrinks the image to round(W / s_k) x round(H / s_k) with bilinear
//     interpolation in 8-bit fixed point (coefficients rounded to 1/256, results rounded:
//     OpenCV's INTER_LINEAR_EXACT, replicated bit for bit), then builds its integral image,
//     the integral of squared pixels and, when the cascade has 45-degree features, the
//     tilted integral image (Lienhart and Maydt 2002).
//  3. The cascade's window slides over the shrunken image in steps of 2 pixels when
//     s_k < 2, else 1 pixel; after a window rejected by the first stage the next column is
//     skipped. Rows are covered as OpenCV's stripes cover them (which may leave out a
//     scale's last row step). A window whose inner (w-2) x (h-2) pixels have a standard deviation
//     of at most 10 grey levels is rejected (flat regions are no faces); otherwise features are
//     divided by (w-2)(h-2) times that standard deviation.
//  4. Accepted windows, mapped back to the image (x s_k, rounded), are grouped as
//     cv::groupRectangles does: two windows are similar when all four sides differ by at
//     most delta = eps (min(w1, w2) + min(h1, h2)) / 2, and groups are the connected
//     components of that relation; a group of at most min_neighbors windows is dropped; a
//     group's box is the mean of its windows; a box lying inside another kept box (with
//     eps of its size as slack) is dropped when that box's group has more than max(3, n)
//     windows or its own group has fewer than 3. Boxes are finally clipped to the image.
//
// The arithmetic (single-precision features, double stage sums, the stage thresholds less
// 1e-5) is OpenCV's, so results agree window for window with cv::CascadeClassifier on the
// same grey image when both run on the same 8-bit pixels. (A build that contracts
// multiply-adds into fused ones, e.g. -mfma with GCC's default -ffp-contract=fast, rounds
// features differently and may flip windows near a threshold.)
//
// Cost: one pass over the scale pyramid (about 1 / (1 - 1/scale_factor^2) image areas of
// resampling and integral images) and, per window, the variance plus the features of the
// stages it reaches; most windows leave after the first stage or two.

#include <articulate/core/error.hpp>
#include <articulate/core/image.hpp>
#include <articulate/core/rect.hpp>
#include <articulate/detect/haar_cascade.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace articulate {

struct haar_detect_options {
  /// Ratio between consecutive scales of the search: default 1.1 (OpenCV's default),
  /// range [1.001, 100]. Smaller finds more sizes at more cost.
  double scale_factor = 1.1;
  /// A group of windows becomes a detection only with more than this many windows:
  /// default 3 (OpenCV's default), range [0, 100000]; 0 returns every window ungrouped.
  int min_neighbors = 3;
  /// Smallest and largest window reported: pixels, default 0 (no lower bound) and 0 (the
  /// image size), range [0, 1 << 20].
  int min_width = 0, min_height = 0;
  int max_width = 0, max_height = 0;
  /// Grouping tolerance (cv::groupRectangles' eps): default 0.2 (what detectMultiScale
  /// uses), range [0, 10].
  double group_eps = 0.2;

  void validate() const {
    constexpr std::string_view where = "haar_detect_options";
    require(std::isfinite(scale_factor) && scale_factor >= 1.001 && scale_factor <= 100, where,
            "scale_factor", "must be in [1.001, 100]", scale_factor);
    require(min_neighbors >= 0 && min_neighbors <= 100000, where, "min_neighbors",
            "must be in [0, 100000]", min_neighbors);
    for (const auto& [v, name] : {std::pair{min_width, "min_width"},
                                  {min_height, "min_height"},
                                  {max_width, "max_width"},
                                  {max_height, "max_height"}})
      require(v >= 0 && v <= (1 << 20), where, name, "must be in [0, 1 << 20]", v);
    require(std::isfinite(group_eps) && group_eps >= 0 && group_eps <= 10, where, "group_eps",
            "must be in [0, 10]", group_eps);
  }
};

/// A detection: its box in image pixels and how many windows its group had (1 when
/// min_neighbors = 0 and windows are not grouped).
struct haar_detection {
  rect box;
  int neighbors = 0;
};

namespace detail {

/// Round half to even, as OpenCV's cvRound does with the default rounding mode.
inline int round_even(double v) noexcept { return static_cast<int>(std::nearbyint(v)); }
inline int round_even(float v) noexcept { return static_cast<int>(std::nearbyint(v)); }

/// One axis of OpenCV's bit-exact bilinear resampling: for each destination index, the
/// source index and its two 8.8 fixed-point weights; indices below `lo` copy source 0,
/// those from `hi` on copy source n-1.
struct linear_exact_axis {
  std::vector<int> offset;
  std::vector<std::uint16_t> w0, w1;
  int lo = 0, hi = 0;

  linear_exact_axis(int src, int dst)
      : offset(static_cast<std::size_t>(dst), 0),
        w0(static_cast<std::size_t>(dst), 0),
        w1(static_cast<std::size_t>(dst), 0),
        hi(dst) {
    const double inv_scale = static_cast<double>(dst) / static_cast<double>(src);
    const double scale = 1.0 / inv_scale;
    for (int d = 0; d < dst; ++d) {
      const double f = scale * (static_cast<double>(d) + 0.5) - 0.5;
      const int i = static_cast<int>(std::floor(f));
      const auto k = static_cast<std::size_t>(d);
      if (i >= 0 && src > 1) {
        if (i < src - 1) {
          offset[k] = i;
          const double frac = (f - static_cast<double>(i)) * 256.0;
          const int c1 = std::clamp(round_even(frac), 0, 65535);
          w1[k] = static_cast<std::uint16_t>(c1);
          w0[k] = static_cast<std::uint16_t>(256 - c1);
        } else {
          offset[k] = src - 1;
          hi = std::min(hi, d);
        }
      } else {
        lo = std::max(lo, d + 1);
      }
    }
    lo = std::min(lo, hi);
  }
};

/// Source row -> 8.8 fixed-point horizontally resampled row.
inline void linear_exact_row(const std::uint8_t* src, int src_w, const linear_exact_axis& ax,
                             int dst_w, std::uint16_t* out) {
  int d = 0;
  const auto first = static_cast<std::uint16_t>(src[0] << 8);
  for (; d < ax.lo; ++d) out[d] = first;
  for (; d < ax.hi; ++d) {
    const auto k = static_cast<std::size_t>(d);
    const int o = ax.offset[k];
    out[d] = static_cast<std::uint16_t>(ax.w0[k] * src[o] + ax.w1[k] * src[o + 1]);
  }
  const auto last = static_cast<std::uint16_t>(src[src_w - 1] << 8);
  for (; d < dst_w; ++d) out[d] = last;
}

/// cv::resize(src, dst, Size(dst_w, dst_h), 0, 0, INTER_LINEAR_EXACT) for 8-bit grey.
inline void resize_linear_exact(image_view<const std::uint8_t> src, int dst_w, int dst_h,
                                std::vector<std::uint8_t>& dst) {
  const int sw = static_cast<int>(src.width()), sh = static_cast<int>(src.height());
  dst.resize(static_cast<std::size_t>(dst_w) * static_cast<std::size_t>(dst_h));
  if (sw == dst_w && sh == dst_h) {
    for (int y = 0; y < sh; ++y)
      std::memcpy(dst.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(dst_w),
                  src.row(y), static_cast<std::size_t>(sw));
    return;
  }
  const linear_exact_axis ax(sw, dst_w), ay(sh, dst_h);
  std::vector<std::uint16_t> rows(2 * static_cast<std::size_t>(dst_w));
  std::uint16_t* r0 = rows.data();
  std::uint16_t* r1 = rows.data() + dst_w;
  int have0 = -1, have1 = -1;  // source rows held in r0 and r1
  const auto fetch = [&](int sy, std::uint16_t*& into, int& have) {
    if (have == sy) return;
    linear_exact_row(src.row(sy), sw, ax, dst_w, into);
    have = sy;
  };
  for (int dy = 0; dy < dst_h; ++dy) {
    std::uint8_t* out = dst.data() + static_cast<std::size_t>(dy) * static_cast<std::size_t>(dst_w);
    const auto k = static_cast<std::size_t>(dy);
    if (dy < ay.lo || dy >= ay.hi) {
      const int sy = dy < ay.lo ? 0 : sh - 1;
      if (have1 == sy) {
        std::swap(r0, r1);
        std::swap(have0, have1);
      }
      fetch(sy, r0, have0);
      for (int x = 0; x < dst_w; ++x) out[x] = static_cast<std::uint8_t>((r0[x] + 128u) >> 8);
      continue;
    }
    const int sy = ay.offset[k];
    if (have1 == sy) {  // moving down by one row: reuse
      std::swap(r0, r1);
      std::swap(have0, have1);
    }
    fetch(sy, r0, have0);
    fetch(sy + 1, r1, have1);
    const std::uint32_t c0 = ay.w0[k], c1 = ay.w1[k];
    for (int x = 0; x < dst_w; ++x) {
      const std::uint32_t v = r0[x] * c0 + r1[x] * c1 + (1u << 15);
      out[x] = static_cast<std::uint8_t>(std::min<std::uint32_t>(v >> 16, 255u));
    }
  }
}

/// Integral image S (sum of pixels above and left, (h+1) rows of `stride` >= w+1), the
/// integral of squares Q and, when `tilted` is given, the 45-degree integral T with
/// T(X, Y) = sum over y < Y, |x - X + 1| <= Y - 1 - y of I(x, y) (cv::integral's tilted
/// sum). Sums wrap modulo 2^32; differences of four entries are exact for regions whose
/// true sum is below 2^31.
inline void haar_integrals(const std::uint8_t* img, int w, int h, int stride, std::uint32_t* sum,
                           std::uint32_t* sq, std::uint32_t* tilted,
                           std::vector<std::uint32_t>& diag) {
  std::fill(sum, sum + stride, 0u);
  std::fill(sq, sq + stride, 0u);
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* row = img + static_cast<std::size_t>(y) * static_cast<std::size_t>(w);
    const std::uint32_t* above = sum + static_cast<std::ptrdiff_t>(y) * stride;
    const std::uint32_t* above_q = sq + static_cast<std::ptrdiff_t>(y) * stride;
    std::uint32_t* s = sum + static_cast<std::ptrdiff_t>(y + 1) * stride;
    std::uint32_t* q = sq + static_cast<std::ptrdiff_t>(y + 1) * stride;
    std::uint32_t rs = 0, rq = 0;
    s[0] = 0;
    q[0] = 0;
    for (int x = 0; x < w; ++x) {
      const std::uint32_t v = row[x];
      rs += v;
      rq += v * v;
      s[x + 1] = above[x + 1] + rs;
      q[x + 1] = above_q[x + 1] + rq;
    }
  }
  if (tilted == nullptr) return;
  // T(0, Y) = T(1, Y-1); T(X, Y) = T(X-1, Y-1) + U(X+Y-3) + U(X+Y-2) + I(X-1, Y-1) for
  // X >= 1, U(c) the sum of I(c - y, y) over the rows y < Y - 1 (anti-diagonals).
  diag.assign(static_cast<std::size_t>(w + h + 2), 0u);
  std::uint32_t* u = diag.data() + 1;  // u[-1] exists
  std::fill(tilted, tilted + stride, 0u);
  for (int Y = 1; Y <= h; ++Y) {
    std::uint32_t* t = tilted + static_cast<std::ptrdiff_t>(Y) * stride;
    const std::uint32_t* tp = t - stride;
    const std::uint8_t* row = img + static_cast<std::size_t>(Y - 1) * static_cast<std::size_t>(w);
    t[0] = w >= 1 ? tp[1] : 0u;
    for (int X = 1; X <= w; ++X) t[X] = tp[X - 1] + u[X + Y - 3] + u[X + Y - 2] + row[X - 1];
    for (int x = 0; x < w; ++x) u[x + Y - 1] += row[x];
  }
}

/// A feature with its rectangles' corners as offsets into the integral tables (an unused
/// third rectangle has weight 0 and four equal offsets, so it adds exactly +0).
struct haar_compiled_feature {
  std::array<std::int32_t, 12> ofs{};  ///< rectangle k: ofs[4k .. 4k+3]
  std::array<float, 3> weight{};
};

/// A stump with its feature inlined: one cache line per weak classifier, read in order.
struct alignas(64) haar_fast_stump {
  std::array<std::int32_t, 12> ofs{};
  std::array<float, 3> weight{};
  float threshold = 0;
};

struct haar_compiled_stump {
  int feature = 0;
  float threshold = 0;
  std::array<float, 2> leaf{};  ///< below the threshold, at or above it
};

/// A tree node with its children indexed by the comparison (0: below the threshold).
struct haar_compiled_node {
  int feature = 0;
  float threshold = 0;
  std::array<int, 2> child{};
};

struct haar_compiled_tree {
  int first_node = 0, first_leaf = 0;
};

struct haar_compiled_stage {
  int first = 0, count = 0;  ///< stumps (or trees) [first, first + count)
  float threshold = 0;       ///< trained threshold less 1e-5
};

}  // namespace detail

/// Groups windows as cv::groupRectangles(rects, group_threshold, eps) does (see the header
/// comment, step 4), returning each kept group's mean box and size in the order of the
/// groups' first windows. group_threshold <= 0 returns every window as its own detection.
[[nodiscard]] inline std::vector<haar_detection> group_rectangles(const std::vector<rect>& rects,
                                                                  int group_threshold, double eps) {
  require(std::isfinite(eps) && eps >= 0, "group_rectangles", "eps", "must be finite and >= 0",
          eps);
  std::vector<haar_detection> out;
  if (group_threshold <= 0 || rects.empty()) {
    out.reserve(rects.size());
    for (const rect& r : rects) out.push_back({r, 1});
    return out;
  }
  const std::size_t n = rects.size();
  const auto similar = [eps](const rect& a, const rect& b) {
    const double delta =
        eps * static_cast<double>(std::min(a.width, b.width) + std::min(a.height, b.height)) * 0.5;
    return static_cast<double>(std::abs(a.x - b.x)) <= delta &&
           static_cast<double>(std::abs(a.y - b.y)) <= delta &&
           static_cast<double>(std::abs(a.right() - b.right())) <= delta &&
           static_cast<double>(std::abs(a.bottom() - b.bottom())) <= delta;
  };
  // Connected components of the similarity graph (union-find).
  std::vector<std::size_t> parent(n);
  for (std::size_t i = 0; i < n; ++i) parent[i] = i;
  const auto find = [&](std::size_t i) {
    while (parent[i] != i) {
      parent[i] = parent[parent[i]];
      i = parent[i];
    }
    return i;
  };
  // Similar boxes differ in x by at most delta <= eps (w + h) / 2 of either box, so a sweep
  // in x order compares each box only with those that close to its right (the components
  // do not depend on the order pairs are found in).
  std::vector<std::size_t> by_x(n);
  for (std::size_t i = 0; i < n; ++i) by_x[i] = i;
  std::stable_sort(by_x.begin(), by_x.end(),
                   [&](std::size_t a, std::size_t b) { return rects[a].x < rects[b].x; });
  for (std::size_t k = 0; k < n; ++k) {
    const rect& a = rects[by_x[k]];
    const double reach = eps * static_cast<double>(a.width + a.height) * 0.5;
    for (std::size_t l = k + 1; l < n; ++l) {
      const rect& b = rects[by_x[l]];
      if (static_cast<double>(b.x - a.x) > reach) break;
      if (!similar(a, b)) continue;
      const std::size_t ra = find(by_x[k]), rb = find(by_x[l]);
      if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
    }
  }
  // Classes numbered by first appearance.
  std::vector<int> label(n, -1), root_label(n, -1);
  int classes = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t r = find(i);
    if (root_label[r] < 0) root_label[r] = classes++;
    label[i] = root_label[r];
  }
  std::vector<std::array<long long, 4>> acc(static_cast<std::size_t>(classes), {0, 0, 0, 0});
  std::vector<int> count(static_cast<std::size_t>(classes), 0);
  for (std::size_t i = 0; i < n; ++i) {
    auto& a = acc[static_cast<std::size_t>(label[i])];
    a[0] += rects[i].x;
    a[1] += rects[i].y;
    a[2] += rects[i].width;
    a[3] += rects[i].height;
    ++count[static_cast<std::size_t>(label[i])];
  }
  std::vector<rect> mean(static_cast<std::size_t>(classes));
  for (std::size_t c = 0; c < mean.size(); ++c) {
    // OpenCV: saturate_cast<int>(sum * (1.f / n)) in single precision, rounded to even.
    const float s = 1.0f / static_cast<float>(count[c]);
    const auto avg = [s](long long v) {
      return static_cast<index_t>(detail::round_even(static_cast<float>(static_cast<int>(v)) * s));
    };
    mean[c] = rect{avg(acc[c][0]), avg(acc[c][1]), avg(acc[c][2]), avg(acc[c][3])};
  }
  for (std::size_t i = 0; i < mean.size(); ++i) {
    const rect& r1 = mean[i];
    const int n1 = count[i];
    if (n1 <= group_threshold) continue;
    bool inside_bigger = false;
    for (std::size_t j = 0; j < mean.size() && !inside_bigger; ++j) {
      const int n2 = count[j];
      if (j == i || n2 <= group_threshold) continue;
      const rect& r2 = mean[j];
      const auto dx = static_cast<index_t>(detail::round_even(static_cast<double>(r2.width) * eps));
      const auto dy =
          static_cast<index_t>(detail::round_even(static_cast<double>(r2.height) * eps));
      inside_bigger = r1.x >= r2.x - dx && r1.y >= r2.y - dy && r1.right() <= r2.right() + dx &&
                      r1.bottom() <= r2.bottom() + dy && (n2 > std::max(3, n1) || n1 < 3);
    }
    if (!inside_bigger) out.push_back({r1, n1});
  }
  return out;
}

/// Evaluates a validated cascade over images. Construction validates and compiles the
/// cascade; detect() is const and may run concurrently on several threads (each call uses
/// its own scratch memory).
class haar_cascade_detector {
 public:
  explicit haar_cascade_detector(haar_cascade cascade) : cascade_(std::move(cascade)) {
    validate_cascade(cascade_);
    tilted_ = cascade_.has_tilted_features();
    stumps_ = cascade_.stumps_only();
    for (const haar_stage& s : cascade_.stages) {
      detail::haar_compiled_stage cs;
      cs.first = static_cast<int>(stumps_ ? stump_list_.size() : tree_list_.size());
      cs.count = static_cast<int>(s.trees.size());
      cs.threshold = s.threshold - 1e-5f;
      for (std::size_t i = 0; i < s.trees.size(); ++i) {
        const haar_tree& t = s.trees[i];
        if (stumps_) {
          stump_list_.push_back(
              {t.nodes[0].feature, t.nodes[0].threshold, {t.leaves[0], t.leaves[1]}});
        } else {
          tree_list_.push_back({static_cast<int>(nodes_.size()), static_cast<int>(leaves_.size())});
          for (const haar_node& n : t.nodes)
            nodes_.push_back({n.feature, n.threshold, {n.left, n.right}});
          leaves_.insert(leaves_.end(), t.leaves.begin(), t.leaves.end());
        }
      }
      stages_.push_back(cs);
    }
  }

  [[nodiscard]] const haar_cascade& cascade() const noexcept { return cascade_; }

  /// Every accepted window over all scales, before grouping, in OpenCV's order (scale by
  /// scale, row by row). An image smaller than the window gives none; an empty image
  /// throws naming `image`.
  [[nodiscard]] std::vector<rect> detect_windows(image_view<const std::uint8_t> image,
                                                 const haar_detect_options& options = {}) const {
    options.validate();
    require(!image.empty(), "haar_cascade_detector::detect", "image", "must not be empty",
            std::to_string(image.width()) + "x" + std::to_string(image.height()));
    require(image.width() <= (1 << 15) && image.height() <= (1 << 15),
            "haar_cascade_detector::detect", "image", "must be at most 32768 pixels a side",
            std::to_string(image.width()) + "x" + std::to_string(image.height()));
    std::vector<rect> found;
    const int W = static_cast<int>(image.width()), H = static_cast<int>(image.height());
    const int ww = cascade_.window_width, wh = cascade_.window_height;
    if (W < ww || H < wh) return found;
    const int max_w = options.max_width > 0 && options.max_height > 0 ? options.max_width : W;
    const int max_h = options.max_width > 0 && options.max_height > 0 ? options.max_height : H;

    std::vector<float> scales;
    for (double f = 1;; f *= options.scale_factor) {
      if (detail::round_even(ww * f) > W || detail::round_even(wh * f) > H) break;
      scales.push_back(static_cast<float>(f));
    }
    std::vector<float> used;
    for (const float s : scales) {
      const int sw = detail::round_even(static_cast<float>(ww) * s);
      const int sh = detail::round_even(static_cast<float>(wh) * s);
      if (sw > max_w || sh > max_h) break;
      if (sw < options.min_width || sh < options.min_height) continue;
      used.push_back(s);
    }
    if (used.empty()) return found;

    // One stride for every scale (the largest shrunken image's), so feature offsets are
    // computed once.
    const int w0 = detail::round_even(static_cast<float>(W) / used[0]);
    const int stride = w0 + 1;
    // OpenCV scans rows in ceil(first scale's window columns / 32) stripes of a whole number
    // of row steps each; integer division can leave the last row step of a scale uncovered,
    // and it is left out here too.
    const int stripes = std::max(1, (std::max(w0 + 1 - ww, 0) + 31) / 32);
    std::ptrdiff_t tilted_offset = 0;
    {
      const int h0 = detail::round_even(static_cast<float>(H) / used[0]);
      tilted_offset = static_cast<std::ptrdiff_t>(h0 + 1) * stride;
    }
    const plan pl = make_plan(stride, tilted_offset);

    std::vector<std::uint8_t> small;
    std::vector<std::uint32_t> tables(static_cast<std::size_t>(tilted_offset) * (tilted_ ? 2 : 1));
    std::vector<std::uint32_t> squares(static_cast<std::size_t>(tilted_offset));
    std::vector<std::uint32_t> diag;
    for (const float s : used) {
      const int sw = detail::round_even(static_cast<float>(W) / s);
      const int sh = detail::round_even(static_cast<float>(H) / s);
      if (sw < ww || sh < wh) continue;
      detail::resize_linear_exact(image, sw, sh, small);
      detail::haar_integrals(small.data(), sw, sh, stride, tables.data(), squares.data(),
                             tilted_ ? tables.data() + tilted_offset : nullptr, diag);
      const int step = s >= 2.0f ? 1 : 2;
      const int xs = sw + 1 - ww;
      const int stripe =
          std::max((std::max(sh + 1 - wh, 0) / step + stripes - 1) / stripes, 1) * step;
      const int ys = std::min(stripes * stripe, sh + 1 - wh);
      const int box_w = detail::round_even(static_cast<float>(ww) * s);
      const int box_h = detail::round_even(static_cast<float>(wh) * s);
      for (int y = 0; y < ys; y += step) {
        const std::uint32_t* srow = tables.data() + static_cast<std::ptrdiff_t>(y) * stride;
        const std::uint32_t* qrow = squares.data() + static_cast<std::ptrdiff_t>(y) * stride;
        for (int x = 0; x < xs; x += step) {
          const int result = evaluate(srow + x, qrow + x, pl);
          if (result > 0)
            found.push_back(rect{detail::round_even(static_cast<float>(x) * s),
                                 detail::round_even(static_cast<float>(y) * s), box_w, box_h});
          if (result == 0) x += step;
        }
      }
    }
    return found;
  }

  /// The grouped detections (detect_windows, then group_rectangles with min_neighbors and
  /// group_eps, then each box clipped to the image): cv::CascadeClassifier::detectMultiScale's
  /// result with its neighbour counts.
  [[nodiscard]] std::vector<haar_detection> detect(image_view<const std::uint8_t> image,
                                                   const haar_detect_options& options = {}) const {
    std::vector<haar_detection> out =
        group_rectangles(detect_windows(image, options), options.min_neighbors, options.group_eps);
    // As cv::CascadeClassifier::detectMultiScale, boxes are clipped to the image (a window
    // rounded back to image pixels may overhang the border by a pixel).
    std::size_t kept = 0;
    for (const haar_detection& d : out) {
      const rect clipped = intersect(d.box, image.bounds());
      if (clipped.empty()) continue;
      out[kept++] = {clipped, d.neighbors};
    }
    out.resize(kept);
    return out;
  }

  /// The cascade's verdict on the window whose top-left pixel is (x, y) of `image` at
  /// scale 1: 1 accepted, -k rejected by stage k (0 = the first), -1 also for a window too
  /// flat to normalise (standard deviation <= 10). Throws naming `x` or `y` unless the
  /// window lies inside the image.
  [[nodiscard]] int classify_window(image_view<const std::uint8_t> image, index_t x,
                                    index_t y) const {
    constexpr std::string_view where = "haar_cascade_detector::classify_window";
    require(x >= 0 && x + cascade_.window_width <= image.width(), where, "x",
            "must keep the window inside the image", x);
    require(y >= 0 && y + cascade_.window_height <= image.height(), where, "y",
            "must keep the window inside the image", y);
    // The window's own integral tables: table entries are differences, so a crop gives the
    // same sums as the whole image would.
    articulate::image<std::uint8_t> crop(cascade_.window_height, cascade_.window_width);
    for (int r = 0; r < cascade_.window_height; ++r)
      for (int c = 0; c < cascade_.window_width; ++c) crop(r, c) = image(x + c, y + r);
    return verdict_on_crop(crop);
  }

 private:
  int verdict_on_crop(const articulate::image<std::uint8_t>& crop) const {
    const int ww = cascade_.window_width, wh = cascade_.window_height;
    const int stride = ww + 1;
    const std::ptrdiff_t tilted_offset = static_cast<std::ptrdiff_t>(wh + 1) * stride;
    std::vector<std::uint32_t> tables(static_cast<std::size_t>(tilted_offset) * 2);
    std::vector<std::uint32_t> squares(static_cast<std::size_t>(tilted_offset));
    std::vector<std::uint32_t> diag;
    detail::haar_integrals(crop.data(), ww, wh, stride, tables.data(), squares.data(),
                           tables.data() + tilted_offset, diag);
    const plan pl = make_plan(stride, tilted_offset);
    return evaluate(tables.data(), squares.data(), pl);
  }

  /// Everything evaluate() reads, for integral tables of one stride.
  struct plan {
    std::vector<detail::haar_compiled_feature> features;
    std::vector<detail::haar_fast_stump> stumps;  ///< when the cascade is stumps only
    std::vector<detail::haar_fast_stump> nodes;   ///< tree nodes' features, otherwise
    std::array<std::ptrdiff_t, 4> norm{};         ///< the normalising inner rectangle
    double area = 0;
  };

  plan make_plan(int stride, std::ptrdiff_t tilted_offset) const {
    plan pl;
    const int ww = cascade_.window_width, wh = cascade_.window_height;
    pl.features.resize(cascade_.features.size());
    const auto at = [stride](int px, int py) { return py * stride + px; };
    const auto tofs = static_cast<std::int32_t>(tilted_offset);
    for (std::size_t i = 0; i < pl.features.size(); ++i) {
      const haar_feature& f = cascade_.features[i];
      auto& cf = pl.features[i];
      for (int k = 0; k < f.count; ++k) {
        const auto kk = static_cast<std::size_t>(k);
        const haar_rect& r = f.rects[kk];
        cf.weight[kk] = r.weight;
        const std::array<std::int32_t, 4> o =
            f.tilted ? std::array<std::int32_t, 4>{tofs + at(r.x, r.y),
                                                   tofs + at(r.x - r.height, r.y + r.height),
                                                   tofs + at(r.x + r.width, r.y + r.width),
                                                   tofs + at(r.x + r.width - r.height,
                                                             r.y + r.width + r.height)}
                     : std::array<std::int32_t, 4>{at(r.x, r.y), at(r.x + r.width, r.y),
                                                   at(r.x, r.y + r.height),
                                                   at(r.x + r.width, r.y + r.height)};
        for (int c = 0; c < 4; ++c)
          cf.ofs[static_cast<std::size_t>(4 * k + c)] = o[static_cast<std::size_t>(c)];
      }
    }
    if (stumps_) {
      pl.stumps.resize(stump_list_.size());
      for (std::size_t i = 0; i < stump_list_.size(); ++i) {
        const auto& cf = pl.features[static_cast<std::size_t>(stump_list_[i].feature)];
        pl.stumps[i].ofs = cf.ofs;
        pl.stumps[i].weight = cf.weight;
        pl.stumps[i].threshold = stump_list_[i].threshold;
      }
    } else {
      pl.nodes.resize(nodes_.size());
      for (std::size_t i = 0; i < nodes_.size(); ++i) {
        const auto& cf = pl.features[static_cast<std::size_t>(nodes_[i].feature)];
        pl.nodes[i].ofs = cf.ofs;
        pl.nodes[i].weight = cf.weight;
        pl.nodes[i].threshold = nodes_[i].threshold;
      }
    }
    pl.norm = {static_cast<std::ptrdiff_t>(stride) + 1,
               static_cast<std::ptrdiff_t>(stride) + ww - 1,
               static_cast<std::ptrdiff_t>(wh - 1) * stride + 1,
               static_cast<std::ptrdiff_t>(wh - 1) * stride + ww - 1};
    pl.area = static_cast<double>(ww - 2) * static_cast<double>(wh - 2);
    return pl;
  }

  /// OpenCV's feature value: single precision, rectangle by rectangle (a missing third
  /// rectangle adds 0 * 0 = +0, which changes no comparison).
  static float feature_value(const std::uint32_t* p, const std::int32_t* o,
                             const float* w) noexcept {
    const auto rs = [p](const std::int32_t* c) {
      return static_cast<float>(static_cast<std::int32_t>(p[c[0]] - p[c[1]] - p[c[2]] + p[c[3]]));
    };
    float v = w[0] * rs(o) + w[1] * rs(o + 4);
    v += w[2] * rs(o + 8);
    return v;
  }

  /// The same value, skipping a missing third rectangle (faster where trees branch anyway).
  static float feature_value_2or3(const std::uint32_t* p, const std::int32_t* o,
                                  const float* w) noexcept {
    const auto rs = [p](const std::int32_t* c) {
      return static_cast<float>(static_cast<std::int32_t>(p[c[0]] - p[c[1]] - p[c[2]] + p[c[3]]));
    };
    float v = w[0] * rs(o) + w[1] * rs(o + 4);
    if (w[2] != 0.0f) v += w[2] * rs(o + 8);
    return v;
  }

  int evaluate(const std::uint32_t* p, const std::uint32_t* q, const plan& pl) const noexcept {
    const auto& norm = pl.norm;
    const double area = pl.area;
    const auto sum = static_cast<std::int32_t>(p[norm[0]] - p[norm[1]] - p[norm[2]] + p[norm[3]]);
    const std::uint32_t sq = q[norm[0]] - q[norm[1]] - q[norm[2]] + q[norm[3]];
    double nf = area * static_cast<double>(sq) - static_cast<double>(sum) * sum;
    if (!(nf > 0.0)) return -1;
    nf = std::sqrt(nf);
    const auto vnf = static_cast<float>(1.0 / nf);
    if (!(area * static_cast<double>(vnf) < 0.1)) return -1;
    for (std::size_t si = 0; si < stages_.size(); ++si) {
      const detail::haar_compiled_stage& st = stages_[si];
      double total = 0;
      const double thr = st.threshold;
      if (stumps_) {
        const detail::haar_compiled_stump* s = stump_list_.data() + st.first;
        const detail::haar_fast_stump* fs = pl.stumps.data() + st.first;
        for (int i = 0; i < st.count; ++i) {
          const float value = feature_value(p, fs[i].ofs.data(), fs[i].weight.data()) * vnf;
          // Branch-free: the comparison is unpredictable.
          const float leaf = s[i].leaf[value >= fs[i].threshold ? 1 : 0];
          total += leaf;
        }
      } else {
        for (int i = 0; i < st.count; ++i) {
          const detail::haar_compiled_tree& ct = tree_list_[static_cast<std::size_t>(st.first + i)];
          const detail::haar_compiled_node* tree = nodes_.data() + ct.first_node;
          const detail::haar_fast_stump* fn = pl.nodes.data() + ct.first_node;
          int idx = 0;
          do {
            const detail::haar_fast_stump& f = fn[idx];
            const float value = feature_value_2or3(p, f.ofs.data(), f.weight.data()) * vnf;
            idx = value < f.threshold ? tree[idx].child[0] : tree[idx].child[1];
          } while (idx > 0);
          total += leaves_[static_cast<std::size_t>(ct.first_leaf - idx)];
        }
      }
      if (total < thr) return -static_cast<int>(si);
    }
    return 1;
  }

  haar_cascade cascade_;
  bool tilted_ = false, stumps_ = false;
  std::vector<detail::haar_compiled_stage> stages_;
  std::vector<detail::haar_compiled_stump> stump_list_;
  std::vector<detail::haar_compiled_tree> tree_list_;
  std::vector<detail::haar_compiled_node> nodes_;
  std::vector<float> leaves_;
};

}  // namespace articulate
