#pragma once
// Forearm detection in colour images (thesis sec. 3.2.1-3.2.2):
//  - the skin model learned at the face (sec. 3.2.1): a hue-saturation histogram of the
//    face pixels (imgproc/colour_histogram.hpp), back-projected, the least likely 40% of
//    skin zeroed and the rest rescaled to [0, 1] (imgproc/skin.hpp), held as a 64^3 RGB
//    look-up table (6 bits per channel) so a frame region is back-projected with one
//    look-up per pixel;
//  - the visual features of a region of interest: P_skin, -log P_skin (eq. 3.1), the
//    distance D to the nearest Canny edge (eq. 3.1, 3.3), and the smoothed skin cost
//    F_skinScore of eq. 3.4 (the distance transform of alpha (-log P_skin),
//    distance/chamfer_distance_transform.hpp); the face box is masked out ("the face region
//    is masked out to prevent detectors from being attracted to it", sec. 3.2.3);
//  - the eq. 3.1 forearm score over position, angle and length, and the Fig. 3.3 arm model
//    assembled with the head anchored at the head box: head -> shoulder -> elbow ->
//    forearm, one solve per arm (sec. 3.2.2). With the head anchored the root has a single
//    location, so the pictorial-structures assembly (eq. 3.2) reduces to the minimum over
//    forearm placements of y(forearm) + gamma c(elbow | shoulder); it is computed here
//    exhaustively over the placement grid, which is the exact minimum the distance-transform
//    assembly would return for that root location.
//
// Geometry is in units of the head box height h (the box spans the head from its top to
// the chin): the thesis assumes the scale does not change much (sec. 3.2), so the head's
// size fixes the arm's. Pixels: rgb8, x to the right, y down; the subject's left arm is
// on the image's right (the subject faces the camera).

#include <articulate/core/coordinates.hpp>
#include <articulate/core/error.hpp>
#include <articulate/core/image.hpp>
#include <articulate/core/rect.hpp>
#include <articulate/distance/chamfer_distance_transform.hpp>
#include <articulate/distance/euclidean_distance_transform.hpp>
#include <articulate/imgproc/canny.hpp>
#include <articulate/imgproc/colour.hpp>
#include <articulate/imgproc/colour_histogram.hpp>
#include <articulate/imgproc/skin.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>
#include <string_view>
#include <vector>

namespace articulate {

/// The numbers of the colour features and of the forearm detector. The thesis gives the
/// equations but not these values; the defaults are chosen for the body proportions of
/// the simulated subjects and stated in head heights h so they follow the subject's size.
struct colour_forearm_options {
  /// lambda of eq. 3.1 and 3.3: weight of the skin term against the edge term; unitless
  /// (the edge term is in pixels / h, the skin term in nats), default 1, range [0, 1000].
  double lambda = 1.0;
  /// Likelihood floor of -log P_skin (imgproc/neg_log_likelihood.hpp): default 0.02, so
  /// the skin cost is at most -log 0.02 = 3.9 nats; range (0, 1).
  double skin_floor = 0.02;
  /// alpha of eq. 3.4: pixels per nat of -log P_skin in the smoothed skin cost, default
  /// 8 (a basin about 30 px wide around skin), range (0, 1000].
  double alpha = 8.0;
  /// Edge distance D truncated at this many head heights (an edge-free area does not
  /// outweigh the skin term): default 0.3, range (0, 10].
  double edge_cap = 0.3;
  /// A pixel is skin for the fullness, coverage and loss counts (sec. 3.2.4) when its
  /// normalised P_skin exceeds this: default 0 (a pixel the 40% cut of sec. 3.2.1 kept),
  /// range [0, 1).
  double skin_threshold = 0.0;
  /// Canny of the grey image (sec. 3.2.1: "a Canny Edge detector for boundary
  /// information"); imgproc/canny.hpp's defaults.
  canny_options edges{};
  /// The 40% normalisation of sec. 3.2.1.
  skin_normalisation_options normalisation{};

  // Fig. 3.3 arm model, head heights h from the head box's top centre.
  /// Shoulder offset sideways: default 0.69 h, range (0, 5].
  double shoulder_dx = 0.69;
  /// Shoulder offset down: default 1.41 h, range [-5, 5].
  double shoulder_dy = 1.41;
  /// Rest length of the upper arm (shoulder to elbow): default 1.15 h, range (0, 5].
  double upper_arm_length = 1.15;
  /// Softness of the upper arm's length constraint c of eq. 3.2: default 0.3 h, range
  /// (0, 5]; c = ((|elbow - shoulder| - length) / sigma)^2 and elbows farther than 2 sigma
  /// from the rest length are not considered.
  double upper_arm_sigma = 0.3;
  /// gamma of eq. 3.2: weight of c against the eq. 3.1 score, default 0.1, range
  /// [0, 1000].
  double gamma = 0.1;
  /// Forearm lengths searched, elbow to the hand's centre: [min, max] head heights in
  /// `lengths` steps; default 0.9-1.7 h in 5 steps; 0 < min <= max <= 10, steps in [1, 64].
  double forearm_length_min = 0.9;
  double forearm_length_max = 1.7;
  index_t lengths = 5;
  /// The model extends this far beyond the hand's centre (to the finger tips): default
  /// 0.35 h, range [0, 5].
  double hand_extent = 0.35;
  /// Forearm width: default 0.3 h, range (0, 5].
  double forearm_width = 0.3;
  /// Forearm angles searched over 360 degrees: default 36 (10 degrees), range [4, 720].
  index_t angles = 36;
  /// Elbow grid spacing: head heights, default 0.05 h (3 px at h = 61 px), range (0, 1].
  double position_step = 0.05;
  /// Feature sites of the eq. 3.1 template: boundary sites per long side (default 8) and
  /// skin sites along the axis (default 8, each at two offsets across); range [1, 256].
  index_t boundary_sites = 8;
  index_t skin_sites = 8;

  void validate(std::string_view where = "articulate::colour_forearm_options") const {
    const auto in = [&](double v, double lo, double hi, bool open_lo, std::string_view name) {
      require(std::isfinite(v) && (open_lo ? v > lo : v >= lo) && v <= hi, where, name,
              open_lo ? "must be in (lo, hi] (see colour_forearm_options)"
                      : "must be in [lo, hi] (see colour_forearm_options)",
              v);
    };
    in(lambda, 0, 1000, false, "lambda");
    require(std::isfinite(skin_floor) && skin_floor > 0 && skin_floor < 1, where, "skin_floor",
            "must be in (0, 1)", skin_floor);
    in(alpha, 0, 1000, true, "alpha");
    in(edge_cap, 0, 10, true, "edge_cap");
    require(std::isfinite(skin_threshold) && skin_threshold >= 0 && skin_threshold < 1, where,
            "skin_threshold", "must be in [0, 1)", skin_threshold);
    in(shoulder_dx, 0, 5, true, "shoulder_dx");
    in(shoulder_dy, -5, 5, false, "shoulder_dy");
    in(upper_arm_length, 0, 5, true, "upper_arm_length");
    in(upper_arm_sigma, 0, 5, true, "upper_arm_sigma");
    in(gamma, 0, 1000, false, "gamma");
    in(forearm_length_min, 0, 10, true, "forearm_length_min");
    require(std::isfinite(forearm_length_max) && forearm_length_max >= forearm_length_min &&
                forearm_length_max <= 10,
            where, "forearm_length_max", "must be in [forearm_length_min, 10]", forearm_length_max);
    require(lengths >= 1 && lengths <= 64, where, "lengths", "must be in [1, 64]", lengths);
    in(hand_extent, 0, 5, false, "hand_extent");
    in(forearm_width, 0, 5, true, "forearm_width");
    require(angles >= 4 && angles <= 720, where, "angles", "must be in [4, 720]", angles);
    in(position_step, 0, 1, true, "position_step");
    require(boundary_sites >= 1 && boundary_sites <= 256, where, "boundary_sites",
            "must be in [1, 256]", boundary_sites);
    require(skin_sites >= 1 && skin_sites <= 256, where, "skin_sites", "must be in [1, 256]",
            skin_sites);
  }
};

/// Which arm: the subject's left (on the image's right) or right.
enum class arm_side : unsigned char { left, right };

/// The face-learned skin model of sec. 3.2.1 as a look-up table over 6-bit RGB: the
/// normalised likelihood in [0, 1] (0: not skin) of every colour.
class skin_lookup {
 public:
  static constexpr index_t cells = 64 * 64 * 64;

  /// No model: every colour has likelihood 0 (a frame then has no skin).
  skin_lookup() : table_(static_cast<std::size_t>(cells), 0.0f) {}

  [[nodiscard]] static index_t cell(rgb8 c) noexcept {
    return (index_t(c.r >> 2) << 12) | (index_t(c.g >> 2) << 6) | index_t(c.b >> 2);
  }
  [[nodiscard]] float operator()(rgb8 c) const noexcept {
    return table_[static_cast<std::size_t>(cell(c))];
  }
  [[nodiscard]] bool trained() const noexcept { return trained_; }

  /// Learns the model from the face inside `head` (its central part: the middle half of
  /// the width and 30-90% of the height, which avoids hair and background), then sets
  /// the 40% cut of sec. 3.2.1 over the whole frame. Returns false (the model is left
  /// untrained) when the box has no pixel inside the frame or no colour survives the cut.
  /// Throws naming 'frame' when it is empty.
  template <image_like Frame>
  bool learn(const Frame& frame, const rect& head,
             const skin_normalisation_options& normalisation = {}) {
    const image_view<const rgb8> in = as_const_view(frame);
    require_non_empty(in, "articulate::skin_lookup::learn", "frame");
    const rect face = intersect(
        rect{head.x + head.width / 4, head.y + head.height * 3 / 10,
             std::max<index_t>(1, head.width / 2), std::max<index_t>(1, head.height * 6 / 10)},
        in.bounds());
    trained_ = false;
    std::fill(table_.begin(), table_.end(), 0.0f);
    if (face.empty()) return false;
    hs_histogram_model model;
    model.add(in.sub(face));
    // The histogram smoothed by a 3x3 box over hue (wrapping) x saturation bins, so that
    // sensor noise on a face of nearly one colour does not leave its neighbouring bins
    // empty (they would be cut as the least likely skin).
    const hs_binning& bins = model.binning();
    const index_t nh = bins.hue_bins, ns = bins.saturation_bins;
    std::vector<double> smooth(static_cast<std::size_t>(nh * ns), 0.0);
    for (index_t hb = 0; hb < nh; ++hb)
      for (index_t sb = 0; sb < ns; ++sb) {
        double acc = 0;
        for (index_t dh = -1; dh <= 1; ++dh)
          for (index_t ds = -1; ds <= 1; ++ds) {
            const index_t h2 = (hb + dh + nh) % nh, s2 = sb + ds;
            if (s2 >= 0 && s2 < ns) acc += model.count(h2 * ns + s2);
          }
        smooth[static_cast<std::size_t>(hb * ns + sb)] = acc / 9.0;
      }
    const double total = model.total();
    // Raw likelihood per cell (the colour at the cell's centre), then the 40% cut over the
    // frame's pixels, found as skin.hpp does it on a sub-sampled copy of the frame.
    std::vector<float> raw(static_cast<std::size_t>(cells));
    for (index_t k = 0; k < cells; ++k) {
      const rgb8 c{static_cast<std::uint8_t>(((k >> 12) & 63) * 4 + 2),
                   static_cast<std::uint8_t>(((k >> 6) & 63) * 4 + 2),
                   static_cast<std::uint8_t>((k & 63) * 4 + 2)};
      raw[static_cast<std::size_t>(k)] =
          total > 0 ? static_cast<float>(smooth[static_cast<std::size_t>(bins.bin(c))] / total)
                    : 0.0f;
    }
    const index_t step = 2;
    const index_t sw = (in.width() + step - 1) / step, sh = (in.height() + step - 1) / step;
    image<float> sample(sh, sw), normal(sh, sw);
    for (index_t y = 0; y < sh; ++y)
      for (index_t x = 0; x < sw; ++x)
        sample(y, x) = raw[static_cast<std::size_t>(cell(in(x * step, y * step)))];
    const skin_normalisation_result r = normalise_skin(view(sample), view(normal), normalisation);
    if (!r.any_skin || r.kept == 0) return false;
    for (std::size_t k = 0; k < table_.size(); ++k) {
      const float v = raw[k];
      table_[k] = v > r.threshold && v > 0 ? std::min(1.0f, v / r.maximum) : 0.0f;
    }
    trained_ = true;
    return true;
  }

 private:
  std::vector<float> table_;
  bool trained_ = false;
};

/// The features of one region of interest, in its own coordinates (pixel (x, y) of the
/// region is frame pixel (roi.x + x, roi.y + y)).
struct colour_features {
  rect roi;
  image<float> skin;           ///< normalised P_skin in [0, 1], 0 in the face box
  image<float> skin_cost;      ///< -log max(P_skin, floor): eq. 3.1's skin term, nats
  image<float> edge_distance;  ///< D: distance to the nearest Canny edge, px, capped
  image<float> smooth_skin;    ///< F_skinScore of eq. 3.4, px
  image<std::uint8_t> grey;    ///< scratch: the region in grey
  image<std::uint8_t> edges;   ///< Canny edges (255), none in the face box

  [[nodiscard]] bool contains(const point2d& p) const noexcept {
    return p.x() >= double(roi.x) && p.y() >= double(roi.y) && p.x() <= double(roi.right() - 1) &&
           p.y() <= double(roi.bottom() - 1);
  }
};

/// Computes the features of `roi` (clipped to the frame; empty after clipping leaves
/// out.roi empty). `face` (frame coordinates) is masked out. `head_height` (px) sets the
/// edge cap. Reuses out's buffers when the size is unchanged. Throws naming 'frame'
/// (empty) or 'head_height' (not finite and > 0).
template <image_like Frame>
void compute_colour_features(const Frame& frame, rect roi, const skin_lookup& skin,
                             const std::optional<rect>& face, double head_height,
                             const colour_forearm_options& o, colour_features& out) {
  constexpr std::string_view where = "articulate::compute_colour_features";
  const image_view<const rgb8> in = as_const_view(frame);
  require_non_empty(in, where, "frame");
  require(std::isfinite(head_height) && head_height > 0, where, "head_height",
          "must be finite and > 0", head_height);
  roi = intersect(roi, in.bounds());
  out.roi = roi;
  if (roi.empty()) return;
  const index_t w = roi.width, h = roi.height;
  const auto fit = [&](auto& img) {
    if (img.rows() != h || img.cols() != w) img.resize(h, w);
  };
  fit(out.skin);
  fit(out.skin_cost);
  fit(out.edge_distance);
  fit(out.smooth_skin);
  fit(out.grey);
  fit(out.edges);
  const rect fb = face ? rect{face->x - roi.x, face->y - roi.y, face->width, face->height} : rect{};
  const float floor_cost = static_cast<float>(-std::log(o.skin_floor));
  const float alpha = static_cast<float>(o.alpha);
  for (index_t y = 0; y < h; ++y) {
    const rgb8* src = in.row(roi.y + y) + roi.x;
    for (index_t x = 0; x < w; ++x) {
      const rgb8 c = src[x];
      const float p = fb.contains(x, y) ? 0.0f : skin(c);
      out.skin(y, x) = p;
      const float cost = p > static_cast<float>(o.skin_floor) ? -std::log(p) : floor_cost;
      out.skin_cost(y, x) = cost;
      out.smooth_skin(y, x) = alpha * cost;
      out.grey(y, x) = static_cast<std::uint8_t>((77 * c.r + 150 * c.g + 29 * c.b) >> 8);
    }
  }
  canny(view(out.grey), view(out.edges), o.edges);
  if (!fb.empty())
    for (index_t y = std::max<index_t>(0, fb.y); y < std::min(h, fb.bottom()); ++y)
      for (index_t x = std::max<index_t>(0, fb.x); x < std::min(w, fb.right()); ++x)
        out.edges(y, x) = 0;
  distance_transform(view(out.edges), view(out.edge_distance),
                     truncated_output{static_cast<float>(o.edge_cap * head_height)});
  cost_distance_transform(view(out.smooth_skin), view(out.smooth_skin));
}

/// A forearm in the image: elbow to the hand's centre (px), and its width (px).
struct forearm_segment {
  point2d elbow = point2d::Zero();
  point2d hand = point2d::Zero();
  double width = 0;
  [[nodiscard]] double length() const { return (hand - elbow).norm(); }
};

/// The shoulder of the Fig. 3.3 model for a head box (top centre + offsets in box heights).
[[nodiscard]] inline point2d shoulder_for(const rect& head, arm_side side,
                                          const colour_forearm_options& o) {
  const double h = static_cast<double>(head.height);
  const double cx = static_cast<double>(head.x) + 0.5 * static_cast<double>(head.width);
  const double sign = side == arm_side::left ? 1.0 : -1.0;  // the subject's left: image right
  return {cx + sign * o.shoulder_dx * h, static_cast<double>(head.y) + o.shoulder_dy * h};
}

/// What the detector found for one arm.
struct colour_forearm_detection {
  bool found = false;
  forearm_segment forearm;
  point2d shoulder = point2d::Zero();
  double score = std::numeric_limits<double>::infinity();        ///< eq. 3.2's y + gamma c
  double image_score = std::numeric_limits<double>::infinity();  ///< eq. 3.1's y alone
  std::size_t placements = 0;                                    ///< forearm placements scored
};

/// The region a detection of `side` reads: every site of every placement.
[[nodiscard]] inline rect forearm_search_region(const rect& head, arm_side side,
                                                const colour_forearm_options& o) {
  const double h = static_cast<double>(head.height);
  const point2d s = shoulder_for(head, side, o);
  const double reach = (o.upper_arm_length + 2 * o.upper_arm_sigma + o.forearm_length_max +
                        o.hand_extent + o.forearm_width) *
                       h;
  const auto lo = [](double v) { return static_cast<index_t>(std::floor(v)); };
  return rect{lo(s.x() - reach), lo(s.y() - reach), lo(2 * reach) + 2, lo(2 * reach) + 2};
}

namespace detail {
// Nearest-pixel read of a feature image at frame point p; `outside` off the region.
inline float feature_at(const image<float>& img, const rect& roi, double px, double py,
                        float outside) {
  const auto x = static_cast<index_t>(std::lround(px)) - roi.x,
             y = static_cast<index_t>(std::lround(py)) - roi.y;
  if (x < 0 || y < 0 || x >= roi.width || y >= roi.height) return outside;
  return img(y, x);
}
}  // namespace detail

/// Eq. 3.1 for the forearm from `elbow` along angle `theta` (radians, image axes) of
/// length `length` (elbow to the hand's centre, px) and width `width` (px): the mean edge
/// distance over the boundary sites (both long sides, in head heights) plus lambda times
/// the mean -log P_skin over the skin sites (the axis at +-width/4). Sites off the region
/// read the edge cap and the skin floor.
namespace detail {
// Eq. 3.1's two terms for the direction (c, s) = (cos theta, sin theta).
inline double forearm_skin_term(const colour_features& f, const point2d& elbow, double c, double s,
                                double total, double width, const colour_forearm_options& o) {
  const float floor_cost = static_cast<float>(-std::log(o.skin_floor));
  double sk = 0;
  const double qw = 0.25 * width;
  for (index_t k = 0; k < o.skin_sites; ++k) {
    const double u = total * (static_cast<double>(k) + 0.5) / static_cast<double>(o.skin_sites);
    for (const double v : {-qw, qw})
      sk += feature_at(f.skin_cost, f.roi, elbow.x() + u * c - v * s, elbow.y() + u * s + v * c,
                       floor_cost);
  }
  return o.lambda * sk / (2.0 * static_cast<double>(o.skin_sites));
}
inline double forearm_edge_term(const colour_features& f, const point2d& elbow, double c, double s,
                                double total, double width, double head_height,
                                const colour_forearm_options& o) {
  const float cap = static_cast<float>(o.edge_cap * head_height);
  double d = 0;
  const double hw = 0.5 * width;
  for (index_t k = 0; k < o.boundary_sites; ++k) {
    const double u = total * (static_cast<double>(k) + 0.5) / static_cast<double>(o.boundary_sites);
    for (const double v : {-hw, hw})
      d += feature_at(f.edge_distance, f.roi, elbow.x() + u * c - v * s, elbow.y() + u * s + v * c,
                      cap);
  }
  return d / (2.0 * static_cast<double>(o.boundary_sites) * head_height);
}
}  // namespace detail

[[nodiscard]] inline double forearm_score(const colour_features& f, const point2d& elbow,
                                          double theta, double length, double width,
                                          double head_height, const colour_forearm_options& o) {
  const double c = std::cos(theta), s = std::sin(theta);
  const double total = length + o.hand_extent * head_height;
  return detail::forearm_edge_term(f, elbow, c, s, total, width, head_height, o) +
         detail::forearm_skin_term(f, elbow, c, s, total, width, o);
}

/// Sec. 3.2.2, one arm: the Fig. 3.3 model with the head anchored at `head`, minimising
/// eq. 3.2 over the elbow grid, the angles and the lengths. `f` must hold the features of
/// (at least the frame part of) forearm_search_region(head, side, o). Throws naming
/// 'head' (empty box).
[[nodiscard]] inline colour_forearm_detection detect_colour_forearm(
    const colour_features& f, const rect& head, arm_side side,
    const colour_forearm_options& o = {}) {
  constexpr std::string_view where = "articulate::detect_colour_forearm";
  require(!head.empty(), where, "head", "must be a non-empty box", head.area());
  const double h = static_cast<double>(head.height);
  colour_forearm_detection best;
  best.shoulder = shoulder_for(head, side, o);
  if (f.roi.empty()) return best;
  const double step = std::max(1.0, o.position_step * h);
  const double r0 = std::max(0.0, (o.upper_arm_length - 2 * o.upper_arm_sigma) * h),
               r1 = (o.upper_arm_length + 2 * o.upper_arm_sigma) * h;
  const double width = o.forearm_width * h;
  std::vector<double> cs(static_cast<std::size_t>(o.angles)), sn(cs.size());
  for (index_t a = 0; a < o.angles; ++a) {
    const double t = 2 * std::numbers::pi * static_cast<double>(a) / static_cast<double>(o.angles);
    cs[static_cast<std::size_t>(a)] = std::cos(t);
    sn[static_cast<std::size_t>(a)] = std::sin(t);
  }
  const point2d s = best.shoulder;
  const auto n = static_cast<index_t>(std::ceil(r1 / step));
  for (index_t iy = -n; iy <= n; ++iy)
    for (index_t ix = -n; ix <= n; ++ix) {
      const point2d e(s.x() + static_cast<double>(ix) * step,
                      s.y() + static_cast<double>(iy) * step);
      const double r = (e - s).norm();
      if (r < r0 || r > r1 || !f.contains(e)) continue;
      const double z = (r - o.upper_arm_length * h) / (o.upper_arm_sigma * h);
      const double deform = o.gamma * z * z;
      if (deform >= best.score) continue;
      for (index_t a = 0; a < o.angles; ++a)
        for (index_t l = 0; l < o.lengths; ++l) {
          const double len =
              h * (o.lengths == 1
                       ? o.forearm_length_min
                       : o.forearm_length_min + (o.forearm_length_max - o.forearm_length_min) *
                                                    static_cast<double>(l) /
                                                    static_cast<double>(o.lengths - 1));
          const double c = cs[static_cast<std::size_t>(a)], sv = sn[static_cast<std::size_t>(a)];
          const double total = len + o.hand_extent * h;
          ++best.placements;
          // Both terms are >= 0: the edge term is read only when the skin term leaves room.
          const double skin_part = detail::forearm_skin_term(f, e, c, sv, total, width, o);
          if (skin_part + deform >= best.score) continue;
          const double y = skin_part + detail::forearm_edge_term(f, e, c, sv, total, width, h, o);
          if (y + deform < best.score) {
            best.score = y + deform;
            best.image_score = y;
            best.found = true;
            best.forearm.elbow = e;
            best.forearm.hand = e + len * point2d(c, sv);
            best.forearm.width = width;
          }
        }
    }
  return best;
}

}  // namespace articulate
