#pragma once
// Pools of model-based features over image-pose samples (thesis sec. 5.4, 5.6.1).
//
// A training sample is an image and a 2-D joint configuration (X, I) (sec. 5.2); a pool
// feature is a model-based feature (pose_features.hpp) attached to one parent-child
// joint pair. pose_feature_pool presents them to the booster as a feature_pool, so the
// booster stays ignorant of images. generate_pose_features draws the pool of sec. 5.6.1:
// random positions per joint pair, and at each position edge-distance features for each
// threshold, steered edges at 0/45/90/135 degrees, foreground and skin dots of radius
// 2/4/6 and foreground pairs.

#include <articulate/core/coordinates.hpp>
#include <articulate/core/error.hpp>
#include <articulate/core/random.hpp>
#include <articulate/learn/feature_maps.hpp>
#include <articulate/learn/feature_pool.hpp>
#include <articulate/learn/pose_features.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <span>
#include <string>
#include <vector>

namespace articulate {

/// A parent-child joint pair of the joint tree (joint ids index pose_sample::joints).
struct joint_pair {
  index_t parent = 0;
  index_t child = 0;
  friend bool operator==(const joint_pair&, const joint_pair&) = default;
};

/// A model-based feature placed on one joint pair (h^k of eq. 5.3 depends on it only).
struct pair_feature {
  joint_pair pair;
  pose_feature feature;
  friend bool operator==(const pair_feature&, const pair_feature&) = default;
};

/// An image-pose pair (X, I): the index of the image's feature maps and the 2-D joints.
struct pose_sample {
  std::size_t image = 0;
  std::vector<point2d> joints;
  friend bool operator==(const pose_sample&, const pose_sample&) = default;
};

/// Numbers of the feature pool of sec. 5.6.1. Where the thesis is silent (the region the
/// positions are drawn from, the threshold grid) the defaults are ours.
struct pose_feature_pool_options {
  /// Random positions per joint pair: count, default 200 (sec. 5.6.1), range [0, inf).
  std::size_t positions = 200;
  /// Steered-edge orientations theta_m: radians, default 0/45/90/135 degrees
  /// (sec. 5.6.1), non-empty, each finite.
  std::vector<double> orientations = {0.0, std::numbers::pi / 4, std::numbers::pi / 2,
                                      3 * std::numbers::pi / 4};
  /// Dot radii: pixels, default 2, 4, 6 (sec. 5.6.1), non-empty, each in [0, inf).
  std::vector<double> radii = {2.0, 4.0, 6.0};
  /// Edge-distance truncations d_thresh: pixels, default 20, 40, 60, 80 (sec. 5.6.1:
  /// "20 to 80"), non-empty, each in (0, inf).
  std::vector<double> thresholds = {20.0, 40.0, 60.0, 80.0};
  /// Range of u along the limb: limb lengths (joints at -/+0.5), default [-0.6, 0.6],
  /// finite with along_min <= along_max. A little past the joints, where the limb ends.
  double along_min = -0.6, along_max = 0.6;
  /// Range of |v| across the limb: pixels, default 20, range [0, inf).
  double across_max = 20.0;
  bool edges = true;       ///< edge_distance and steered_edge features; default true
  bool foreground = true;  ///< foreground dots and pairs (needs a foreground mask); default true
  bool skin = true;        ///< skin dots (needs a skin map); default true
};

/// Draws the pool of sec. 5.6.1 for `pairs` with the caller's engine. Per position:
/// edge_distance for every threshold, steered_edge for every orientation (threshold drawn
/// from the list), foreground and skin dots for every radius, and a foreground pair with
/// a second random position for every radius. Throws naming "options" for empty lists,
/// non-finite or inverted ranges, or a threshold <= 0 / radius < 0.
template <class Engine>
[[nodiscard]] std::vector<pair_feature> generate_pose_features(std::span<const joint_pair> pairs,
                                                               const pose_feature_pool_options& o,
                                                               Engine& engine) {
  constexpr std::string_view where = "articulate::generate_pose_features";
  require(!o.orientations.empty() && !o.radii.empty() && !o.thresholds.empty(), where, "options",
          "must have non-empty orientation, radius and threshold lists", o.positions);
  require(std::isfinite(o.along_min) && std::isfinite(o.along_max) && o.along_min <= o.along_max,
          where, "options", "must have a finite along range with min <= max", o.along_min);
  require(std::isfinite(o.across_max) && o.across_max >= 0, where, "options",
          "must have a finite across_max >= 0", o.across_max);
  for (double t : o.thresholds)
    require(std::isfinite(t) && t > 0, where, "options", "thresholds must be finite and > 0", t);
  for (double r : o.radii)
    require(std::isfinite(r) && r >= 0, where, "options", "radii must be finite and >= 0", r);
  for (double a : o.orientations)
    require(std::isfinite(a), where, "options", "orientations must be finite", a);

  const auto draw_point = [&] {
    const double u = uniform(engine, o.along_min, o.along_max);
    const double v = uniform(engine, -o.across_max, o.across_max);
    return point2d(u, v);
  };
  std::vector<pair_feature> out;
  for (const joint_pair& pair : pairs) {
    for (std::size_t k = 0; k < o.positions; ++k) {
      const point2d p = draw_point();
      const point2d q = draw_point();  // drawn always, so toggling kinds keeps positions
      pose_feature f;
      f.point = p;
      if (o.edges) {
        f.kind = pose_feature_kind::edge_distance;
        for (double t : o.thresholds) {
          f.threshold = t;
          out.push_back({pair, f});
        }
        f.kind = pose_feature_kind::steered_edge;
        for (double a : o.orientations) {
          f.angle = a;
          f.threshold = o.thresholds[uniform_index(engine, o.thresholds.size())];
          out.push_back({pair, f});
        }
        f.angle = 0.0;
        f.threshold = pose_feature{}.threshold;
      }
      for (double r : o.radii) {
        f.radius = r;
        if (o.foreground) {
          f.kind = pose_feature_kind::foreground_dot;
          out.push_back({pair, f});
          f.kind = pose_feature_kind::foreground_pair;
          f.point2 = q;
          out.push_back({pair, f});
          f.point2 = point2d(0.0, 0.0);
        }
        if (o.skin) {
          f.kind = pose_feature_kind::skin_dot;
          out.push_back({pair, f});
        }
      }
    }
  }
  return out;
}

/// The booster's view of pose features over samples: value(j, i) = feature j evaluated on
/// sample i's joint pair in its image's maps. Holds spans: the caller keeps the features,
/// samples and maps alive. The constructor validates everything once (throws naming
/// "features", "samples" or "images"), so evaluation checks nothing.
class pose_feature_pool {
 public:
  pose_feature_pool(std::span<const pair_feature> features, std::span<const pose_sample> samples,
                    std::span<const feature_maps> images)
      : features_(features), samples_(samples), images_(images) {
    constexpr std::string_view where = "articulate::pose_feature_pool";
    for (const auto& m : images) validate_feature_maps(m, where, "images");
    index_t max_joint = -1;
    for (const auto& f : features) {
      validate_pose_feature(f.feature, where, "features");
      require(f.pair.parent >= 0 && f.pair.child >= 0, where, "features",
              "must have non-negative joint ids", std::min(f.pair.parent, f.pair.child));
      max_joint = std::max({max_joint, f.pair.parent, f.pair.child});
    }
    for (const auto& s : samples) {
      require(s.image < images.size(), where, "samples",
              "must refer to one of the " + std::to_string(images.size()) + " images", s.image);
      require(static_cast<index_t>(s.joints.size()) > max_joint, where, "samples",
              "must have every joint the features use", s.joints.size());
      for (const auto& p : s.joints)
        require(std::isfinite(p.x()) && std::isfinite(p.y()), where, "samples",
                "must have finite joint positions", p.x());
    }
  }
  [[nodiscard]] std::size_t feature_count() const noexcept { return features_.size(); }
  [[nodiscard]] std::size_t sample_count() const noexcept { return samples_.size(); }
  [[nodiscard]] float operator()(std::size_t j, std::size_t i) const {
    const pair_feature& f = features_[j];
    const pose_sample& s = samples_[i];
    const auto pi = static_cast<std::size_t>(f.pair.parent);
    const auto ci = static_cast<std::size_t>(f.pair.child);
    return static_cast<float>(evaluate(f.feature, images_[s.image], s.joints[pi], s.joints[ci]));
  }

 private:
  std::span<const pair_feature> features_;
  std::span<const pose_sample> samples_;
  std::span<const feature_maps> images_;
};

static_assert(feature_pool<pose_feature_pool>);

}  // namespace articulate
