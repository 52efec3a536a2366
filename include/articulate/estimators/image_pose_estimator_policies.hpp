#pragma once
// The policies of the colour-photograph pose estimator (estimators/image_pose_estimator.hpp):
//   FaceSource  face_source (below)          no_face_source: no face detector; heads come
//                                             from colour alone (the usual case: a frontal
//                                             cascade misses small, turned and backlit heads)
//   HeadSource  head_source (below)          detect::colour_head_finder
//   PartCosts   part_cost_source (below)     colour_region_costs: eq. 4.8 / 4.11 from the
//                                             per-image appearance models and eq. 3.4 edges
//                                             learned_colour_costs: the same plus the
//                                             learned part detectors of ch. 5 (-H_ij)
// A Haar cascade (or any face detector) plugs in as a FaceSource: a callable
// (image_view<const rgb8>) -> std::vector<rect> of face boxes.

#include <articulate/core/coordinates.hpp>
#include <articulate/core/error.hpp>
#include <articulate/core/image.hpp>
#include <articulate/core/joints.hpp>
#include <articulate/core/rect.hpp>
#include <articulate/detect/colour_head_finder.hpp>
#include <articulate/detect/silhouette_head_finder.hpp>
#include <articulate/distance/euclidean_distance_transform.hpp>
#include <articulate/imgproc/appearance_models.hpp>
#include <articulate/imgproc/canny.hpp>
#include <articulate/imgproc/colour.hpp>
#include <articulate/learn/feature_maps.hpp>
#include <articulate/learn/part_detector.hpp>
#include <articulate/learn/pose_feature_pool.hpp>
#include <articulate/search/limb_sum_plan.hpp>
#include <articulate/search/part_cost.hpp>
#include <articulate/search/part_detectors.hpp>
#include <articulate/search/upper_body_model.hpp>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace articulate {

/// A face detector: faces(img) -> face boxes in pixels (any order).
template <class F>
concept face_source = requires(const F& f, image_view<const rgb8> img) {
  { f(img) } -> std::convertible_to<std::vector<rect>>;
};

/// No face detector: every head comes from colour.
struct no_face_source {
  [[nodiscard]] std::vector<rect> operator()(image_view<const rgb8> /*img*/) const { return {}; }
};

/// A head finder: heads(img) -> hypotheses best first, and refine_with_faces(heads, faces).
template <class H>
concept head_source =
    requires(const H& h, image_view<const rgb8> img, std::vector<detect::head_hypothesis> heads,
             const std::vector<rect>& faces) {
      { h(img) } -> std::convertible_to<std::vector<detect::head_hypothesis>>;
      {
        h.refine_with_faces(heads, faces)
      } -> std::convertible_to<std::vector<detect::head_hypothesis>>;
    };

/// Limb templates (search::limb_template_set) for widths other than a model's own, made
/// once per (offsets, width) and shared by every search that binds the same edge at the
/// same scale (thread-safe; keeps the `capacity` most recently made sets, capacity >= 1,
/// default 64).
class limb_template_cache {
 public:
  explicit limb_template_cache(std::size_t capacity = 64) : capacity_(capacity) {
    require(capacity >= 1, "articulate::limb_template_cache", "capacity", "must be >= 1", capacity);
  }
  [[nodiscard]] std::shared_ptr<const search::limb_template_set> get(
      const std::vector<point2i>& offsets, float w) {
    const std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& s : sets_)
      if (s->matches(offsets, static_cast<double>(w))) return s;
    auto s = std::make_shared<const search::limb_template_set>(offsets, static_cast<double>(w));
    if (sets_.size() >= capacity_) sets_.erase(sets_.begin());
    sets_.push_back(s);
    return s;
  }

 private:
  std::size_t capacity_;
  std::mutex mutex_;
  std::vector<std::shared_ptr<const search::limb_template_set>> sets_;
};

/// A part cost made of terms sum_k weight_k * (sum of image_k over Rect(p, q, factor_k * w)):
/// with one cost image D = -log(P_part / P_bkg) and the terms (D, 1, 1 + b) and (D, 2, -b)
/// it is the region detector of eq. 4.11 / Fig. 4.7 (the limb's rectangle is the part,
/// the two strips half a width wide on either side, Rect(2w) minus Rect(w), are
/// background, weighted b); with b = 0 it is eq. 4.8. A term on an edge-distance image with
/// factors 1 + e and 1 - e scores the band about the limb's two sides (eq. 3.4). No term:
/// the zero cost. Uses the search's fast paths (rectangle_colour_cost's bound scorers, one
/// per term).
class weighted_rectangle_cost {
 public:
  struct term {
    search::rectangle_colour_cost cost;
    double width_factor = 1.0;  ///< rectangle width / limb width, > 0
    float weight = 1.0f;
  };
  /// `cache` (optional) keeps the templates of the terms' widths between searches.
  explicit weighted_rectangle_cost(std::vector<term> terms,
                                   std::shared_ptr<limb_template_cache> cache = {})
      : terms_(std::move(terms)), cache_(std::move(cache)) {
    constexpr std::string_view where = "articulate::weighted_rectangle_cost";
    for (const auto& t : terms_)
      require(std::isfinite(t.width_factor) && t.width_factor > 0 && std::isfinite(t.weight), where,
              "terms", "need a finite width_factor > 0 and a finite weight", t.width_factor);
  }
  /// The same cost times `factor` (finite).
  [[nodiscard]] weighted_rectangle_cost scaled(float factor) const {
    require(std::isfinite(factor), "articulate::weighted_rectangle_cost::scaled", "factor",
            "must be finite", factor);
    weighted_rectangle_cost out = *this;
    for (auto& t : out.terms_) t.weight *= factor;
    return out;
  }
  [[nodiscard]] float operator()(const point2i& p, const point2i& q, float w) const {
    float s = 0.0f;
    for (const auto& t : terms_)
      s += t.weight * t.cost(p, q, static_cast<float>(t.width_factor * static_cast<double>(w)));
    return s;
  }

  class bound {
   public:
    bound(const std::vector<term>& terms, const std::vector<point2i>& offsets, float w,
          const std::shared_ptr<const search::limb_template_set>& templates,
          limb_template_cache* cache) {
      for (const auto& t : terms) {
        weights_.push_back(t.weight);
        const auto tw = static_cast<float>(t.width_factor * static_cast<double>(w));
        if (t.width_factor == 1.0 && templates)
          parts_.push_back(t.cost.bind(offsets, w, templates));
        else if (cache)
          parts_.push_back(t.cost.bind(offsets, tw, cache->get(offsets, tw)));
        else
          parts_.push_back(t.cost.bind(offsets, tw));
      }
    }
    [[nodiscard]] float operator()(const point2i& p, std::size_t l) const {
      float s = 0.0f;
      for (std::size_t k = 0; k < parts_.size(); ++k) s += weights_[k] * parts_[k](p, l);
      return s;
    }
    void score_row(std::size_t l, const point2i& p0, index_t count, float* out,
                   std::ptrdiff_t stride = 1) const {
      scratch_.resize(static_cast<std::size_t>(std::max<index_t>(count, 0)));
      for (index_t k = 0; k < count; ++k) out[k * stride] = 0.0f;
      for (std::size_t t = 0; t < parts_.size(); ++t) {
        parts_[t].score_row(l, p0, count, scratch_.data(), 1);
        for (index_t k = 0; k < count; ++k)
          out[k * stride] += weights_[t] * scratch_[static_cast<std::size_t>(k)];
      }
    }
    void score_block(const point2i& p0, index_t count, float* out, std::ptrdiff_t stride,
                     const std::uint8_t* wanted = nullptr) const {
      const auto n = static_cast<std::size_t>(count) * static_cast<std::size_t>(stride);
      if (parts_.empty()) std::fill(out, out + n, 0.0f);
      scratch_.resize(n);
      for (std::size_t t = 0; t < parts_.size(); ++t) {
        float* dst = t == 0 ? out : scratch_.data();
        parts_[t].score_block(p0, count, dst, stride, wanted);
        const float wt = weights_[t];
        if (t == 0) {
          if (wt != 1.0f)
            for (std::size_t i = 0; i < n; ++i) out[i] *= wt;
        } else {
          for (std::size_t i = 0; i < n; ++i) out[i] += wt * scratch_[i];
        }
      }
    }

   private:
    std::vector<search::rectangle_colour_cost::bound> parts_;
    std::vector<float> weights_;
    mutable std::vector<float> scratch_;
  };
  [[nodiscard]] bound bind(
      const std::vector<point2i>& offsets, float w,
      const std::shared_ptr<const search::limb_template_set>& templates = {}) const {
    return bound(terms_, offsets, w, templates, cache_.get());
  }

 private:
  std::vector<term> terms_;
  std::shared_ptr<limb_template_cache> cache_;
};

/// Weights of the hand-designed part costs (colour_region_costs).
struct colour_cost_weights {
  /// b of eq. 4.11: weight of the background strips beside a limb, default 0.5, [0, 10].
  double surround = 0.5;
  /// Weight of the edge term (eq. 3.4, mean truncated edge distance over the band of
  /// +-edge_band limb widths about the limb's sides): default 1, range [0, 100]; 0 = off.
  double edges = 1.0;
  /// Half width of the edge band, in limb widths: default 0.25, range (0, 1).
  double edge_band = 0.25;
  /// Edge distances are truncated at this many head widths: default 0.3, range (0, 10].
  double edge_truncation = 0.3;
  /// Weight of the head part (top_head -> lower_neck): default 1, range [0, 100].
  double head = 1.0;
  /// Canny thresholds on the luma, 8-bit Sobel units (defaults of canny_options).
  double canny_low = 40.0, canny_high = 100.0;

  void validate(std::string_view where = "articulate::colour_cost_weights") const {
    require(std::isfinite(surround) && surround >= 0 && surround <= 10, where, "surround",
            "must be in [0, 10]", surround);
    require(std::isfinite(edges) && edges >= 0 && edges <= 100, where, "edges",
            "must be in [0, 100]", edges);
    require(std::isfinite(edge_band) && edge_band > 0 && edge_band < 1, where, "edge_band",
            "must be in (0, 1)", edge_band);
    require(std::isfinite(edge_truncation) && edge_truncation > 0 && edge_truncation <= 10, where,
            "edge_truncation", "must be in (0, 10]", edge_truncation);
    require(std::isfinite(head) && head >= 0 && head <= 100, where, "head", "must be in [0, 100]",
            head);
    require(std::isfinite(canny_low) && canny_low >= 0, where, "canny_low", "must be >= 0",
            canny_low);
    require(std::isfinite(canny_high) && canny_high >= canny_low, where, "canny_high",
            "must be >= canny_low", canny_high);
  }
};

/// Edge distance image of eq. 3.4: Canny edges of the luma (sigma 1), their Euclidean
/// distance transform, truncated at `truncation` pixels and divided by it (0 on an edge,
/// 1 at or beyond the truncation; 1 everywhere when there is no edge).
[[nodiscard]] inline image<float> edge_distance_cost(image_view<const rgb8> img, double truncation,
                                                     double low, double high) {
  image<std::uint8_t> luma(img.height(), img.width());
  for (index_t y = 0; y < img.height(); ++y)
    for (index_t x = 0; x < img.width(); ++x) {
      const rgb8 c = img(x, y);
      luma(y, x) = static_cast<std::uint8_t>((77 * c.r + 150 * c.g + 29 * c.b + 128) >> 8);
    }
  canny_options co;
  co.low_threshold = low;
  co.high_threshold = high;
  const image<std::uint8_t> edges = canny(luma, co);
  image<float> d2(img.height(), img.width());
  squared_distance_transform(edges, view(d2));
  const auto t = static_cast<float>(truncation);
  for (index_t i = 0; i < d2.size(); ++i) {
    const float v = d2.data()[i];
    d2.data()[i] = std::isfinite(v) ? std::min(1.0f, std::sqrt(v) / t) : 1.0f;
  }
  return d2;
}

/// The hand-designed part costs, one per child joint of the Fig. 4.3 model:
///   top_head (root -> top_head)    none (the head finder placed the root)
///   lower_neck (head)              head model, eq. 4.11 with background strips
///   pelvis (torso)                 clothing model, eq. 4.11
///   shoulders                      clothing model, eq. 4.8 (inside the torso: no strips)
///   elbows (upper arms)            min(clothing, skin), eq. 4.11, plus edges
///   hands (forearms)               min(clothing, skin), eq. 4.11, plus edges
class colour_region_costs {
 public:
  using cost_set = search::per_edge_part_costs<weighted_rectangle_cost>;

  colour_region_costs() : colour_region_costs(colour_cost_weights{}) {}
  explicit colour_region_costs(colour_cost_weights w) : w_(w) { w_.validate(); }
  [[nodiscard]] const colour_cost_weights& weights() const noexcept { return w_; }

  /// The cost set for one person whose head is `head_width` pixels wide.
  [[nodiscard]] cost_set operator()(image_view<const rgb8> img, const appearance_models& m,
                                    double head_width) const {
    using search::rectangle_colour_cost;
    const rectangle_colour_cost head(m.head), cloth(m.clothing), limb(m.limb);
    const auto b = static_cast<float>(w_.surround);
    auto region = [&](const rectangle_colour_cost& c, float weight) {
      std::vector<weighted_rectangle_cost::term> t{{c, 1.0, weight * (1.0f + b)}};
      if (b > 0) t.push_back({c, 2.0, -weight * b});
      return t;
    };
    std::vector<weighted_rectangle_cost::term> arm = region(limb, 1.0f);
    if (w_.edges > 0) {
      const rectangle_colour_cost edge(edge_distance_cost(
          img, std::max(1.0, w_.edge_truncation * head_width), w_.canny_low, w_.canny_high));
      // Mean-free band: sum over Rect((1+e)w) - Rect((1-e)w), weighted per unit area.
      const auto e = static_cast<float>(w_.edges);
      arm.push_back({edge, 1.0 + w_.edge_band, e});
      arm.push_back({edge, 1.0 - w_.edge_band, -e});
    }
    std::vector<weighted_rectangle_cost> costs(
        static_cast<std::size_t>(search::upper_body_index(joint::hand_r)) + 1,
        weighted_rectangle_cost({}));
    auto at = [&](joint j) -> weighted_rectangle_cost& {
      return costs[static_cast<std::size_t>(search::upper_body_index(j))];
    };
    at(joint::lower_neck) =
        weighted_rectangle_cost(region(head, static_cast<float>(w_.head)), cache_);
    at(joint::pelvis) = weighted_rectangle_cost(region(cloth, 1.0f), cache_);
    at(joint::shoulder_l) = weighted_rectangle_cost({{cloth, 1.0, 1.0f}}, cache_);
    at(joint::shoulder_r) = weighted_rectangle_cost({{cloth, 1.0, 1.0f}}, cache_);
    for (joint j : {joint::elbow_l, joint::elbow_r, joint::hand_l, joint::hand_r})
      at(j) = weighted_rectangle_cost(arm, cache_);
    return cost_set{std::move(costs)};
  }

 private:
  colour_cost_weights w_;
  std::shared_ptr<limb_template_cache> cache_ = std::make_shared<limb_template_cache>();
};

/// The per-image maps the learned part detectors read (learn/feature_maps.hpp, sec. 5.3),
/// built the same way when training and when estimating: Canny edges of the luma (the
/// library's defaults), their distance transform and Sobel, and two saliencies from the
/// per-image appearance models, 1 / (1 + e^cost): the limb model (clothing or skin against
/// the background) as the foreground of eq. 5.8-5.9, and the skin model as the skin map.
/// A photograph has no frame difference, so this likelihood stands in for Fg.
[[nodiscard]] inline feature_maps photo_feature_maps(image_view<const rgb8> img,
                                                     const appearance_models& m) {
  constexpr std::string_view where = "articulate::photo_feature_maps";
  require_non_empty(img, where, "img");
  require(m.limb.cols() == img.width() && m.limb.rows() == img.height() &&
              m.skin.cols() == img.width() && m.skin.rows() == img.height(),
          where, "m", "must hold limb and skin cost images of the image's size",
          std::to_string(m.limb.cols()) + "x" + std::to_string(m.limb.rows()));
  image<std::uint8_t> luma(img.height(), img.width());
  image<float> fg(img.height(), img.width()), skin(img.height(), img.width());
  for (index_t y = 0; y < img.height(); ++y)
    for (index_t x = 0; x < img.width(); ++x) {
      const rgb8 c = img(x, y);
      luma(y, x) = static_cast<std::uint8_t>((77 * c.r + 150 * c.g + 29 * c.b + 128) >> 8);
      fg(y, x) = 1.0f / (1.0f + std::exp(m.limb(y, x)));
      skin(y, x) = 1.0f / (1.0f + std::exp(m.skin(y, x)));
    }
  return make_feature_maps(luma, fg, skin);
}

/// The limbs of the Fig. 4.3 model as the learned detectors name them: (parent, child)
/// model joint indices (search::upper_body_index; 0 is the virtual root).
[[nodiscard]] inline joint_pair upper_body_pair(joint child) {
  const index_t c = search::upper_body_index(child);
  switch (child) {
    case joint::top_head:
      return {0, c};
    case joint::lower_neck:
      return {search::upper_body_index(joint::top_head), c};
    case joint::pelvis:
    case joint::shoulder_l:
    case joint::shoulder_r:
      return {search::upper_body_index(joint::lower_neck), c};
    case joint::elbow_l:
      return {search::upper_body_index(joint::shoulder_l), c};
    case joint::elbow_r:
      return {search::upper_body_index(joint::shoulder_r), c};
    case joint::hand_l:
      return {search::upper_body_index(joint::elbow_l), c};
    case joint::hand_r:
      return {search::upper_body_index(joint::elbow_r), c};
  }
  return {0, c};
}

/// Nominal pixel area of a Fig. 4.3 limb at model scale 1 (width times typical length):
/// the learned score of a limb is weighted by it, so that one unit of H counts like a
/// per-pixel log ratio over the whole limb.
[[nodiscard]] constexpr double upper_body_limb_area(joint child) noexcept {
  switch (child) {
    case joint::lower_neck:
      return 40.0 * 60.0;
    case joint::pelvis:
      return 80.0 * 160.0;
    case joint::shoulder_l:
    case joint::shoulder_r:
      return 20.0 * 40.0;
    case joint::elbow_l:
    case joint::elbow_r:
      return 26.0 * 80.0;
    case joint::hand_l:
    case joint::hand_r:
      return 20.0 * 70.0;
    default:
      return 0.0;
  }
}

/// A colour part cost (weighted_rectangle_cost) plus, where a learned detector exists for
/// the limb, weight * (-H_ij) of that detector on the image's feature maps (eq. 5.1-5.2):
/// the ch. 5 saliency as a part cost, summed with (or, colour weight 0, instead of) the
/// hand-designed one. The colour part keeps the search's fast paths; the learned part is
/// evaluated per parent and offset (a few look-ups per weak hypothesis). A `detector` needs
/// `maps` (the feature maps of the searched image) and a finite `weight`; `detectors`
/// keeps `detector` alive when it points into that vector.
class learned_rectangle_cost {
 public:
  learned_rectangle_cost(weighted_rectangle_cost colour,
                         std::shared_ptr<const std::vector<part_detector>> detectors = {},
                         const part_detector* detector = nullptr,
                         std::shared_ptr<const feature_maps> maps = {}, float weight = 0.0f)
      : colour_(std::move(colour)),
        detectors_(std::move(detectors)),
        detector_(detector),
        maps_(std::move(maps)),
        weight_(weight) {
    constexpr std::string_view where = "articulate::learned_rectangle_cost";
    require(std::isfinite(weight_), where, "weight", "must be finite", weight_);
    require(detector_ == nullptr || maps_ != nullptr, where, "maps",
            "must be given with a detector", 0);
    if (detector_ != nullptr)
      for (const auto& f : detector_->features)
        trig_.push_back({std::cos(f.angle), std::sin(f.angle)});
  }
  [[nodiscard]] float operator()(const point2i& p, const point2i& q, float w) const {
    return colour_(p, q, w) + learned(p, q);
  }
  /// -weight * H_ij(p, q): part_detector::score, with each steered edge's direction taken
  /// by the angle-addition formula from its cached cos / sin (no trigonometry per call).
  [[nodiscard]] float learned(const point2i& p, const point2i& q) const {
    if (detector_ == nullptr) return 0.0f;
    const joint_pair_frame frame(p.cast<double>(), q.cast<double>());
    const double len = frame.along.norm();
    const double ca = len > 0 ? frame.along.x() / len : 1.0,
                 sa = len > 0 ? frame.along.y() / len : 0.0;
    const feature_maps& maps = *maps_;
    const double h = detector_->model.score([&](std::size_t j) {
      const pose_feature& f = detector_->features[j];
      if (f.kind != pose_feature_kind::steered_edge) return evaluate(f, maps, frame);
      const point2d at = frame.to_image(f.point);
      const double fx = std::floor(at.x() + 0.5), fy = std::floor(at.y() + 0.5);
      if (!(fx >= 0.0 && fy >= 0.0 && fx < static_cast<double>(maps.width()) &&
            fy < static_cast<double>(maps.height())))
        return 0.0;
      const auto x = static_cast<index_t>(fx), y = static_cast<index_t>(fy);
      if (!(static_cast<double>(maps.edge_distance(y, x)) < f.threshold)) return 0.0;
      const std::int32_t e = maps.nearest_edge(y, x);
      if (e < 0) return 0.0;
      const index_t ex = static_cast<index_t>(e) % maps.width();
      const index_t ey = static_cast<index_t>(e) / maps.width();
      const auto& [cm, sm] = trig_[j];
      return static_cast<double>(maps.sobel_x(ey, ex)) * (cm * ca - sm * sa) +
             static_cast<double>(maps.sobel_y(ey, ex)) * (sm * ca + cm * sa);
    });
    return -weight_ * static_cast<float>(h);
  }

  class bound {
   public:
    bound(const learned_rectangle_cost& c, weighted_rectangle_cost::bound colour,
          const std::vector<point2i>& offsets)
        : c_(&c), colour_(std::move(colour)), offsets_(&offsets) {}
    [[nodiscard]] float operator()(const point2i& p, std::size_t l) const {
      return colour_(p, l) + c_->learned(p, p + (*offsets_)[l]);
    }
    void score_row(std::size_t l, const point2i& p0, index_t count, float* out,
                   std::ptrdiff_t stride = 1) const {
      colour_.score_row(l, p0, count, out, stride);
      if (c_->detector_ == nullptr) return;
      for (index_t k = 0; k < count; ++k) {
        const point2i p = p0 + point2i(k, 0);
        out[k * stride] += c_->learned(p, p + (*offsets_)[l]);
      }
    }
    void score_block(const point2i& p0, index_t count, float* out, std::ptrdiff_t stride,
                     const std::uint8_t* wanted = nullptr) const {
      colour_.score_block(p0, count, out, stride, wanted);
      if (c_->detector_ == nullptr) return;
      for (index_t k = 0; k < count; ++k) {
        const point2i p = p0 + point2i(k, 0);
        for (std::size_t l = 0; l < offsets_->size(); ++l)
          if (wanted == nullptr || wanted[l] != 0)
            out[static_cast<std::ptrdiff_t>(k) * stride + static_cast<std::ptrdiff_t>(l)] +=
                c_->learned(p, p + (*offsets_)[l]);
      }
    }

   private:
    const learned_rectangle_cost* c_;
    weighted_rectangle_cost::bound colour_;
    const std::vector<point2i>* offsets_;
  };
  [[nodiscard]] bound bind(
      const std::vector<point2i>& offsets, float w,
      const std::shared_ptr<const search::limb_template_set>& templates = {}) const {
    return bound(*this, colour_.bind(offsets, w, templates), offsets);
  }

 private:
  weighted_rectangle_cost colour_;
  std::shared_ptr<const std::vector<part_detector>> detectors_;  // keeps detector_ alive
  const part_detector* detector_;
  std::shared_ptr<const feature_maps> maps_;
  float weight_;
  std::vector<std::pair<double, double>> trig_;  // cos, sin of each feature's angle
};

/// Weights of learned_colour_costs.
struct learned_cost_weights {
  /// Weight of a limb's learned score: the limb's cost gains -learned * H_ij * A_ij * s^2,
  /// A_ij = upper_body_limb_area (pixels at model scale 1), s = the model's scale, so one
  /// unit of H weighs like a per-pixel log ratio of `learned` over the limb. Default 0.05
  /// (chosen on generated held-out scenes, never on photographs: train_detectors --test
  /// compares weights), range [0, 100] (0: the colour costs alone).
  double learned = 0.05;
  /// Factor on the hand-designed colour costs of limbs that have a detector: default 1
  /// (learned plus colour), range [0, 10] (0: the learned detector alone on those limbs).
  double colour = 1.0;
  /// Head width, pixels, of the estimator's reference model (its options'
  /// reference_head_width; give the same value): the model scale s = head width / this.
  /// Default 36, range [1, 1000].
  double reference_head_width = 36.0;
  /// Head width, pixels, at which the detectors were trained (their feature maps' pixel
  /// scale; the estimator resamples heads wider than its search_head_width to that width,
  /// so train at search_head_width). A head searched at another width (by more than
  /// 1 px, the resampled head box's rounding) gets the colour costs alone on every limb
  /// (factor 1), because the detectors' features would be read at another pixel scale.
  /// Default 16, range [1, 1000].
  double training_head_width = 16.0;
  void validate(std::string_view where = "articulate::learned_cost_weights") const {
    require(std::isfinite(reference_head_width) && reference_head_width >= 1 &&
                reference_head_width <= 1000,
            where, "reference_head_width", "must be in [1, 1000]", reference_head_width);
    require(std::isfinite(training_head_width) && training_head_width >= 1 &&
                training_head_width <= 1000,
            where, "training_head_width", "must be in [1, 1000]", training_head_width);
    require(std::isfinite(learned) && learned >= 0 && learned <= 100, where, "learned",
            "must be in [0, 100]", learned);
    require(std::isfinite(colour) && colour >= 0 && colour <= 10, where, "colour",
            "must be in [0, 10]", colour);
  }
};

/// The part costs with ch. 5's learned detectors: colour_region_costs on every limb, plus
/// each detector's -H_ij (weighted, see learned_cost_weights) on the limb of its joint
/// pair. Detectors are named by model joint indices (upper_body_pair); a limb without one
/// keeps its colour cost only. Detectors read photo_feature_maps of the searched image,
/// whose pixel sizes must match the training's: the learned terms apply only to heads
/// searched at learned_cost_weights::training_head_width (the estimator resamples heads
/// wider than search_head_width to that width; train at it), others get colour costs alone.
class learned_colour_costs {
 public:
  using cost_set = search::per_edge_part_costs<learned_rectangle_cost>;

  learned_colour_costs() : learned_colour_costs(std::vector<part_detector>{}) {}
  explicit learned_colour_costs(std::vector<part_detector> detectors, learned_cost_weights w = {},
                                colour_region_costs colour = {})
      : detectors_(std::make_shared<const std::vector<part_detector>>(std::move(detectors))),
        w_(w),
        colour_(std::move(colour)) {
    constexpr std::string_view where = "articulate::learned_colour_costs";
    w_.validate();
    for (const auto& d : *detectors_) {
      require(std::count_if(detectors_->begin(), detectors_->end(),
                            [&](const part_detector& o) { return o.pair == d.pair; }) == 1,
              where, "detectors", "must hold at most one detector per limb", d.pair.child);
      require(d.pair.child >= 1 && d.pair.child <= search::upper_body_index(joint::hand_r), where,
              "detectors", "must name a child joint of the upper-body model", d.pair.child);
      const joint child = all_joints[static_cast<std::size_t>(d.pair.child - 1)];
      require(upper_body_pair(child) == d.pair, where, "detectors",
              "must name a limb (parent, child) of the upper-body model", d.pair.parent);
      for (const auto& h : d.model.weak)
        require(h.feature < d.features.size(), where, "detectors", "must index their features",
                h.feature);
      for (const auto& f : d.features) validate_pose_feature(f, where, "detectors");
    }
  }
  [[nodiscard]] const std::vector<part_detector>& detectors() const noexcept { return *detectors_; }

  [[nodiscard]] cost_set operator()(image_view<const rgb8> img, const appearance_models& m,
                                    double head_width) const {
    auto colour = colour_(img, m, head_width);
    std::vector<learned_rectangle_cost> costs;
    std::shared_ptr<const feature_maps> maps;
    if (!detectors_->empty() && w_.learned > 0 &&
        std::abs(head_width - w_.training_head_width) <= 1.0)
      maps = std::make_shared<const feature_maps>(photo_feature_maps(img, m));
    const double s = head_width / w_.reference_head_width;
    for (index_t c = 0; c < static_cast<index_t>(colour.costs.size()); ++c) {
      const part_detector* d = nullptr;
      if (maps)
        for (const auto& det : *detectors_)
          if (det.pair.child == c) d = &det;
      weighted_rectangle_cost col = colour.costs[static_cast<std::size_t>(c)];
      if (d != nullptr && w_.colour != 1.0) col = col.scaled(static_cast<float>(w_.colour));
      const double area =
          c >= 1 ? upper_body_limb_area(all_joints[static_cast<std::size_t>(c - 1)]) : 0.0;
      costs.emplace_back(std::move(col), detectors_, d, maps,
                         static_cast<float>(w_.learned * area * s * s));
    }
    return cost_set{std::move(costs)};
  }

 private:
  std::shared_ptr<const std::vector<part_detector>> detectors_;
  learned_cost_weights w_;
  colour_region_costs colour_;
};

/// A part-cost source: costs(img, models, head_width) -> a search::part_cost_set.
template <class P>
concept part_cost_source = requires(const P& p, image_view<const rgb8> img,
                                    const appearance_models& m, double head_width) {
  { p(img, m, head_width) } -> search::part_cost_set;
};

static_assert(face_source<no_face_source>);
static_assert(head_source<detect::colour_head_finder>);
static_assert(head_source<detect::silhouette_head_finder>);
static_assert(part_cost_source<colour_region_costs>);
static_assert(part_cost_source<learned_colour_costs>);

}  // namespace articulate
