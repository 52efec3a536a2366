#pragma once
// Forearm tracking building blocks (thesis sec. 3.2.3-3.2.4):
//  - the three tracking models of Fig. 3.6 as feature sites (Fig. 3.4): (a) the lateral
//    forearm, a rectangle from the elbow to the finger tips; (b) the 3/4 view, a shorter
//    rectangle at the hand end; (c) the pointing forearm, a circle on the hand;
//  - the eq. 3.3 objective over the model's pose (centre t and angle theta): boundary sites
//    read D_dist, skin sites lambda F_skinScore (eq. 3.4), both bilinearly interpolated so
//    the objective is differentiable; Levenberg-Marquardt (Numerical Recipes' form, thesis
//    ref. [61]) with a fixed number of iterations minimises it. LM minimises a sum of
//    squares, so the residuals are D(x) for boundary sites and sqrt(lambda) F(x) for skin
//    sites: the same zero-cost optimum as eq. 3.3's sum, with the squared form LM needs;
//  - fullness and coverage (Fig. 3.7): the share of the model's interior pixels that are
//    skin, and the share of the skin pixels of the expanded region of interest that the
//    model covers;
//  - the arm geometry of a hand seen alone: the arm model's elbow, the bend of a sleeve's
//    colour ridge (sleeve_elbow), and the shoulders' height read from the shirt's top
//    (shirt_shoulder_height).
// The LM is the library's own: three (two for the circle) parameters, normal equations
// solved in closed form, no allocation, and a fixed iteration count as in the thesis.

#include <articulate/core/error.hpp>
#include <articulate/core/rect.hpp>
#include <articulate/detect/colour_forearm.hpp>

#include <Eigen/Core>
#include <Eigen/LU>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <optional>
#include <string_view>
#include <vector>

namespace articulate {

/// The tracking models of Fig. 3.6.
enum class forearm_model : unsigned char {
  lateral,        ///< (a) laterally viewed forearm (waving)
  three_quarter,  ///< (b) between (a) and (c): a shorter rectangle
  pointing        ///< (c) forearm pointing at the camera: a circle on the hand
};

[[nodiscard]] constexpr std::string_view name_of(forearm_model m) noexcept {
  switch (m) {
    case forearm_model::lateral:
      return "lateral";
    case forearm_model::three_quarter:
      return "three_quarter";
    case forearm_model::pointing:
      return "pointing";
  }
  return "?";
}

/// A model placed in the image: its centre, angle (radians; the direction elbow -> hand)
/// and size (px). For the rectangles `length` runs along the axis and `width` across;
/// for the circle `width` is the diameter.
struct forearm_placement {
  forearm_model model = forearm_model::lateral;
  point2d centre = point2d::Zero();
  double angle = 0;
  double length = 0;
  double width = 0;

  [[nodiscard]] point2d axis() const { return {std::cos(angle), std::sin(angle)}; }
  [[nodiscard]] point2d to_image(const point2d& local) const {
    const double c = std::cos(angle), s = std::sin(angle);
    return centre + point2d(c * local.x() - s * local.y(), s * local.x() + c * local.y());
  }
};

/// Feature sites in the model frame (x along the axis, y across, origin at the centre).
struct forearm_sites {
  std::vector<point2d> boundary;
  std::vector<point2d> skin;
};

/// Fig. 3.4/3.6: rectangles get boundary sites on both long sides and the far (hand) end
/// and a grid of skin sites inside; the circle gets boundary sites on its rim and skin
/// sites on its centre and half radius.
[[nodiscard]] inline forearm_sites make_sites(const forearm_placement& p) {
  forearm_sites s;
  if (p.model == forearm_model::pointing) {
    const double r = 0.5 * p.width;
    s.skin.emplace_back(0.0, 0.0);
    for (int k = 0; k < 12; ++k) {
      const double a = 2 * std::numbers::pi * k / 12.0;
      s.boundary.emplace_back(r * std::cos(a), r * std::sin(a));
      if (k % 2 == 0) s.skin.emplace_back(0.5 * r * std::cos(a), 0.5 * r * std::sin(a));
    }
    return s;
  }
  const int along = p.model == forearm_model::lateral ? 8 : 5;
  const double half_l = 0.5 * p.length, half_w = 0.5 * p.width;
  for (int k = 0; k < along; ++k) {
    const double u = -half_l + p.length * (k + 0.5) / along;
    s.boundary.emplace_back(u, -half_w);
    s.boundary.emplace_back(u, half_w);
    for (const double v : {-0.5 * half_w, 0.0, 0.5 * half_w}) s.skin.emplace_back(u, v);
  }
  // The hand end (the finger tips' outline), so the model cannot slide along its axis;
  // the elbow end has none: a bare forearm's skin runs on to the sleeve, past the elbow.
  for (const double v : {-0.5 * half_w, 0.0, 0.5 * half_w}) s.boundary.emplace_back(half_l, v);
  return s;
}

/// Bilinear value and gradient of a feature image at frame point p (the region's
/// coordinates are frame - roi origin); off the region: `outside` with zero gradient.
struct sample_t {
  double value;
  double dx;
  double dy;
};
[[nodiscard]] inline sample_t bilinear(const image<float>& img, const rect& roi, const point2d& p,
                                       double outside) {
  const double x = p.x() - static_cast<double>(roi.x), y = p.y() - static_cast<double>(roi.y);
  if (!(x >= 0 && y >= 0 && x <= static_cast<double>(roi.width - 1) &&
        y <= static_cast<double>(roi.height - 1)))
    return {outside, 0, 0};
  const auto x0 = std::min<index_t>(static_cast<index_t>(x), roi.width - 2 < 0 ? 0 : roi.width - 2);
  const auto y0 =
      std::min<index_t>(static_cast<index_t>(y), roi.height - 2 < 0 ? 0 : roi.height - 2);
  const index_t x1 = std::min(x0 + 1, roi.width - 1), y1 = std::min(y0 + 1, roi.height - 1);
  const double a = x - static_cast<double>(x0), b = y - static_cast<double>(y0);
  const double v00 = img(y0, x0), v10 = img(y0, x1), v01 = img(y1, x0), v11 = img(y1, x1);
  const double top = v00 + a * (v10 - v00), bottom = v01 + a * (v11 - v01);
  return {top + b * (bottom - top), (1 - b) * (v10 - v00) + b * (v11 - v01), bottom - top};
}

/// The residuals of eq. 3.3 (see the header comment) and, when `jacobian` is given, their
/// derivatives with respect to (centre x, centre y, angle). Sites off the region read the
/// edge cap and the saturated skin cost with zero gradient.
inline void forearm_residuals(const colour_features& f, const forearm_placement& p,
                              const forearm_sites& sites, double lambda, double edge_cap_px,
                              double skin_cap, Eigen::VectorXd& r,
                              Eigen::Matrix<double, Eigen::Dynamic, 3>* jacobian = nullptr) {
  const auto nb = static_cast<index_t>(sites.boundary.size()),
             ns = static_cast<index_t>(sites.skin.size());
  r.resize(nb + ns);
  if (jacobian) jacobian->resize(nb + ns, 3);
  const double c = std::cos(p.angle), s = std::sin(p.angle);
  const double root_lambda = std::sqrt(lambda);
  const auto one = [&](index_t i, const point2d& q, const image<float>& img, double weight,
                       double outside) {
    const point2d x(p.centre.x() + c * q.x() - s * q.y(), p.centre.y() + s * q.x() + c * q.y());
    const sample_t v = bilinear(img, f.roi, x, outside);
    r[i] = weight * v.value;
    if (jacobian) {
      // dx/dtheta = R'(theta) q = (-s qx - c qy, c qx - s qy).
      const double dxt = -s * q.x() - c * q.y(), dyt = c * q.x() - s * q.y();
      (*jacobian)(i, 0) = weight * v.dx;
      (*jacobian)(i, 1) = weight * v.dy;
      (*jacobian)(i, 2) = weight * (v.dx * dxt + v.dy * dyt);
    }
  };
  for (index_t i = 0; i < nb; ++i)
    one(i, sites.boundary[static_cast<std::size_t>(i)], f.edge_distance, 1.0, edge_cap_px);
  for (index_t i = 0; i < ns; ++i)
    one(nb + i, sites.skin[static_cast<std::size_t>(i)], f.smooth_skin, root_lambda, skin_cap);
}

/// Outcome of a Levenberg-Marquardt run.
struct lm_outcome {
  forearm_placement placement;
  double initial_cost = 0;  ///< sum of squared residuals before
  double cost = 0;          ///< and after
  int accepted = 0;         ///< accepted steps
};

/// Eq. 3.3 by Levenberg-Marquardt with `iterations` iterations from `start` (the circle
/// keeps its angle: two parameters). A step is accepted when it lowers the cost (then the
/// damping mu is divided by 10), else mu is multiplied by 10.
[[nodiscard]] inline lm_outcome fit_forearm(const colour_features& f,
                                            const forearm_placement& start, double lambda,
                                            double edge_cap_px, double skin_cap,
                                            int iterations = 10) {
  lm_outcome out;
  out.placement = start;
  const forearm_sites sites = make_sites(start);
  Eigen::VectorXd r, r_try;
  Eigen::Matrix<double, Eigen::Dynamic, 3> J;
  forearm_residuals(f, start, sites, lambda, edge_cap_px, skin_cap, r, &J);
  double cost = r.squaredNorm();
  out.initial_cost = cost;
  double mu = 1e-3;
  const bool with_angle = start.model != forearm_model::pointing;
  for (int it = 0; it < iterations; ++it) {
    Eigen::Matrix3d A = J.transpose() * J;
    Eigen::Vector3d g = J.transpose() * r;
    if (!with_angle) {
      A.row(2).setZero();
      A.col(2).setZero();
      A(2, 2) = 1;
      g[2] = 0;
    }
    Eigen::Matrix3d D = A.diagonal().asDiagonal();
    for (int k = 0; k < 3; ++k) D(k, k) = std::max(D(k, k), 1e-9);
    const Eigen::Vector3d delta = -(A + mu * D).fullPivLu().solve(g);
    if (!delta.allFinite()) break;
    forearm_placement trial = out.placement;
    trial.centre += point2d(delta[0], delta[1]);
    trial.angle += delta[2];
    forearm_residuals(f, trial, sites, lambda, edge_cap_px, skin_cap, r_try);
    const double c_try = r_try.squaredNorm();
    if (c_try < cost) {
      out.placement = trial;
      cost = c_try;
      mu = std::max(mu / 10, 1e-12);
      ++out.accepted;
      forearm_residuals(f, trial, sites, lambda, edge_cap_px, skin_cap, r, &J);
    } else {
      mu = std::min(mu * 10, 1e12);
    }
  }
  out.cost = cost;
  return out;
}

/// How far the skin runs along a line: from `origin` along the unit `axis`, the largest
/// distance t in [from, to] (px) such that the strip about the cross-section at t (five
/// samples over [-half_width, half_width] across the axis at t - 1, t and t + 1) holds skin
/// (P_skin > threshold) in at least 4 of its 15 samples (the face-learned table leaves
/// speckle on shaded skin), scanning outward from `from` and stopping at the first gap longer than
/// `max_gap` px. Returns nothing when no cross-section is skin. Pixels off the region are
/// not skin. Used to place the finger tips of a rectangle model at the end of the hand's
/// skin (sec. 3.2.4 reads the skin under the model; the model's length is not one of the
/// eq. 3.3 parameters).
/// Valid input (else invalid_argument naming the parameter): `origin` finite within
/// 1e6 px of the frame origin, `axis` of unit length within 1e-6, `half_width` in
/// [0, 1e5] px, `from` and `to` finite with to - from <= 1e5 px (the scan is one step a
/// pixel), `threshold` in [0, 1], `max_gap` in [0, 1e5] px.
[[nodiscard]] inline std::optional<double> skin_run_end(const colour_features& f,
                                                        const point2d& origin, const point2d& axis,
                                                        double half_width, double from, double to,
                                                        double threshold, double max_gap) {
  constexpr std::string_view where = "articulate::skin_run_end";
  constexpr double span_max = 1e5, origin_max = 1e6;
  require(origin.allFinite() && origin.cwiseAbs().maxCoeff() <= origin_max, where, "origin",
          "must be finite, within 1e6 px", [&] { return origin.norm(); });
  require(axis.allFinite() && std::abs(axis.norm() - 1) <= 1e-6, where, "axis",
          "must be a unit vector (length 1 within 1e-6)", [&] { return axis.norm(); });
  require(std::isfinite(half_width) && half_width >= 0 && half_width <= span_max, where,
          "half_width", "must be in [0, 1e5]", half_width);
  require_finite(from, where, "from");
  require(std::isfinite(to) && to - from <= span_max, where, "to",
          "must be finite and at most 1e5 px beyond from", to);
  require(std::isfinite(threshold) && threshold >= 0 && threshold <= 1, where, "threshold",
          "must be in [0, 1]", threshold);
  require(std::isfinite(max_gap) && max_gap >= 0 && max_gap <= span_max, where, "max_gap",
          "must be in [0, 1e5]", max_gap);
  const point2d across(-axis.y(), axis.x());
  const auto t_skin = static_cast<float>(threshold);
  std::optional<double> last;
  for (double t = from; t <= to; t += 1.0) {
    if (t - last.value_or(from) > max_gap) break;
    int n = 0;
    for (const double u : {-1.0, 0.0, 1.0})
      for (const double v : {-1.0, -0.5, 0.0, 0.5, 1.0}) {
        const point2d q = origin + (t + u) * axis + v * half_width * across;
        const auto x = static_cast<index_t>(std::lround(q.x())) - f.roi.x,
                   y = static_cast<index_t>(std::lround(q.y())) - f.roi.y;
        if (x >= 0 && y >= 0 && x < f.roi.width && y < f.roi.height && f.skin(y, x) > t_skin) ++n;
      }
    if (n >= 4) last = t;
  }
  return last;
}

/// The elbow of the Fig. 3.3 arm model when only the hand is seen (the pointing model,
/// Fig. 3.6(c), and a hand whose forearm is sleeved): the point `upper` px from the
/// shoulder and `fore` px from the hand, on the side of the shoulder-hand line away from
/// the body (`outward`: +1 when the arm's side is image right, -1 when image left). When
/// the hand is farther than upper + fore (or nearer than |upper - fore|) the elbow lies on
/// the shoulder-hand line, upper / (upper + fore) of the way. Valid input (else
/// invalid_argument naming the parameter): finite points, `upper` and `fore` finite and
/// >= 0 with upper + fore > 0, `outward` +1 or -1.
[[nodiscard]] inline point2d arm_model_elbow(const point2d& shoulder, const point2d& hand,
                                             double upper, double fore, double outward) {
  constexpr std::string_view where = "articulate::arm_model_elbow";
  require(shoulder.allFinite(), where, "shoulder", "must be finite",
          [&] { return shoulder.norm(); });
  require(hand.allFinite(), where, "hand", "must be finite", [&] { return hand.norm(); });
  require(std::isfinite(upper) && upper >= 0, where, "upper", "must be finite and >= 0", upper);
  require(std::isfinite(fore) && fore >= 0, where, "fore", "must be finite and >= 0", fore);
  require(upper + fore > 0, where, "upper + fore", "must be > 0", upper + fore);
  require(outward == 1.0 || outward == -1.0, where, "outward", "must be +1 or -1", outward);
  const point2d v = hand - shoulder;
  const double d = v.norm();
  if (!(d > 1e-9)) return shoulder + point2d(outward * upper, 0);
  const point2d u = v / d;
  if (d >= upper + fore || d <= std::abs(upper - fore))
    return shoulder + (upper / (upper + fore)) * v;
  const double along = (d * d + upper * upper - fore * fore) / (2 * d);
  const double off = std::sqrt(std::max(0.0, upper * upper - along * along));
  point2d n(-u.y(), u.x());
  if (n.x() * outward < 0) n = -n;
  return shoulder + along * u + off * n;
}

/// The search of sleeve_elbow (all lengths in head heights h).
struct sleeve_elbow_options {
  /// Upper-arm lengths searched from the shoulder: defaults [0.6, 1.6] (the rest lengths,
  /// the detector's 1.15 and the circle's 1.3, and their foreshortening toward the camera),
  /// range 0 < min <= max <= 5.
  double upper_min = 0.6, upper_max = 1.6;
  /// Radial step of the elbow grid: default 0.05 (the detector's position step), range
  /// [0.005, 1] (finer than 1/200 head width only multiplies the work).
  double step = 0.05;
  /// Directions of the elbow grid about the shoulder: default 48 (7.5 degrees), range
  /// [4, 720].
  int angles = 48;
  /// The elbow stays at least this far from the hand's centre: default 0.45 (the hand's
  /// own skin, 0.35, plus a margin), range [0, 5].
  double min_forearm = 0.45;
  /// Samples along each of the two segments (shoulder to elbow, elbow to the hand's end):
  /// default 10, range [2, 100]; each a cross-section of 3 pixels half_width apart.
  int samples = 10;
  /// Half the cross-section: default 0.08 (a quarter of the forearm's 0.3 width), range
  /// [0, 1].
  double half_width = 0.08;
  /// The forearm segment stops this far short of the hand's centre (the hand is skin, not
  /// sleeve): default 0.3, range [0, 5].
  double hand_gap = 0.3;
  /// Weight of the squared distance (in h^2) to the arm model's elbow, which breaks ties
  /// where the arm's colour says nothing (an arm over the torso): default 0.1, range
  /// [0, 100].
  double prior_weight = 0.1;
  /// Eq. 3.2's deformation cost of the upper arm, length_weight x ((|elbow - shoulder| / h -
  /// upper_length) / upper_sigma)^2, also subtracted from an elbow's score: along a straight
  /// sleeve every elbow is arm-coloured, and the upper arm's rest length, not only the
  /// distance to the bent arm model's elbow, says where on it the elbow lies. The defaults
  /// are the detector's gamma and upper_arm_sigma (colour_forearm_options) and the circle's
  /// rest upper arm (forearm_tracker_options::rest_upper_arm_length, 1.3 h, the upper arm
  /// the prior elbow is bent with), set independently of them: here the cost is weighed
  /// against an arm share in [0, 1], where 0.1 lets a one-sigma length error cost a tenth of
  /// a fully arm-coloured segment. Ranges [0, 100], (0, 5], (0, 5] (length_weight 0: no such
  /// cost).
  double length_weight = 0.1;
  double upper_length = 1.3;
  double upper_sigma = 0.3;
  /// Below this mean arm share of the two segments (of 1) the arm model's elbow is kept:
  /// default 0.5, range [0, 1].
  double min_share = 0.5;
  /// The arm model's elbow is kept when its own two segments reach this share (the colour
  /// agrees with the model: a hanging or outstretched sleeve, or an arm over the shirt):
  /// default 0.5, range [0, 1].
  double keep_share = 0.5;

  void validate(std::string_view where = "articulate::sleeve_elbow") const {
    require(std::isfinite(upper_min) && upper_min > 0 && upper_min <= 5, where, "upper_min",
            "must be in (0, 5]", upper_min);
    require(std::isfinite(upper_max) && upper_max >= upper_min && upper_max <= 5, where,
            "upper_max", "must be in [upper_min, 5]", upper_max);
    require(std::isfinite(step) && step >= 0.005 && step <= 1, where, "step",
            "must be in [0.005, 1]", step);
    require(angles >= 4 && angles <= 720, where, "angles", "must be in [4, 720]", angles);
    require(std::isfinite(min_forearm) && min_forearm >= 0 && min_forearm <= 5, where,
            "min_forearm", "must be in [0, 5]", min_forearm);
    require(samples >= 2 && samples <= 100, where, "samples", "must be in [2, 100]", samples);
    require(std::isfinite(half_width) && half_width >= 0 && half_width <= 1, where, "half_width",
            "must be in [0, 1]", half_width);
    require(std::isfinite(hand_gap) && hand_gap >= 0 && hand_gap <= 5, where, "hand_gap",
            "must be in [0, 5]", hand_gap);
    require(std::isfinite(prior_weight) && prior_weight >= 0 && prior_weight <= 100, where,
            "prior_weight", "must be in [0, 100]", prior_weight);
    require(std::isfinite(length_weight) && length_weight >= 0 && length_weight <= 100, where,
            "length_weight", "must be in [0, 100]", length_weight);
    require(std::isfinite(upper_length) && upper_length > 0 && upper_length <= 5, where,
            "upper_length", "must be in (0, 5]", upper_length);
    require(std::isfinite(upper_sigma) && upper_sigma > 0 && upper_sigma <= 5, where, "upper_sigma",
            "must be in (0, 5]", upper_sigma);
    require(std::isfinite(min_share) && min_share >= 0 && min_share <= 1, where, "min_share",
            "must be in [0, 1]", min_share);
    require(std::isfinite(keep_share) && keep_share >= 0 && keep_share <= 1, where, "keep_share",
            "must be in [0, 1]", keep_share);
  }
};

/// What sleeve_elbow chose.
struct sleeve_elbow_result {
  point2d elbow = point2d::Zero();
  double share = 0;    ///< mean arm share of the two segments at the chosen elbow, [0, 1]
  bool found = false;  ///< false: `prior` returned (no elbow with min_share)
};

/// The elbow of an arm whose hand alone is skin (a sleeved forearm; sec. 3.2's short-sleeve
/// assumption does not hold): over a polar grid of elbows about `shoulder` (upper_min to
/// upper_max head heights, `angles` directions), the one whose two segments, shoulder to
/// elbow and elbow to hand_gap short of `hand`, are most arm-coloured (`arm(x, y)`: 1 for
/// a pixel of the arm's colours, the shirt learned at the torso or the face-learned skin,
/// else 0; mean over `samples` cross-sections of 3 pixels), less prior_weight times the
/// squared distance to `prior` (the arm model's elbow, arm_model_elbow) in head heights and
/// less eq. 3.2's deformation cost of the upper arm (length_weight, upper_length,
/// upper_sigma). This is the bend of the arm's colour ridge: a bent sleeve against the
/// background fits only at its elbow; where every elbow fits (a straight sleeve, an arm over
/// the shirt), the two costs decide.
/// Returns `prior` (found false) when its own segments reach keep_share (the colour agrees
/// with the arm model) or no elbow reaches min_share.
/// Valid input (else invalid_argument naming it): finite points, `h` in (0, 1e5] px, valid
/// options.
template <class ArmColour>
[[nodiscard]] sleeve_elbow_result sleeve_elbow(const ArmColour& arm, const point2d& shoulder,
                                               const point2d& hand, const point2d& prior, double h,
                                               const sleeve_elbow_options& o = {}) {
  constexpr std::string_view where = "articulate::sleeve_elbow";
  o.validate(where);
  require(shoulder.allFinite(), where, "shoulder", "must be finite",
          [&] { return shoulder.norm(); });
  require(hand.allFinite(), where, "hand", "must be finite", [&] { return hand.norm(); });
  require(prior.allFinite(), where, "prior", "must be finite", [&] { return prior.norm(); });
  require(std::isfinite(h) && h > 0 && h <= 1e5, where, "h", "must be in (0, 1e5] px", h);
  const double hw = o.half_width * h;
  const auto segment_share = [&](const point2d& a, const point2d& b) {
    const point2d d = b - a;
    const double len = d.norm();
    const point2d across = len > 1e-9 ? point2d(-d.y() / len, d.x() / len) : point2d(0, 0);
    double sum = 0;
    for (int k = 0; k < o.samples; ++k) {
      const point2d c = a + ((k + 0.5) / o.samples) * d;
      for (const double v : {-1.0, 0.0, 1.0})
        sum += arm(c.x() + v * hw * across.x(), c.y() + v * hw * across.y());
    }
    return sum / (3.0 * o.samples);
  };
  const auto shares = [&](const point2d& e) {
    const point2d to_hand = hand - e;
    const double fore = to_hand.norm();
    const point2d end =
        fore > 1e-9 ? point2d(e + std::max(0.0, (fore - o.hand_gap * h) / fore) * to_hand) : e;
    return 0.5 * (segment_share(shoulder, e) + segment_share(e, end));
  };
  sleeve_elbow_result best;
  best.elbow = prior;
  best.share = shares(prior);
  if (best.share >= o.keep_share) return best;
  double best_score = -std::numeric_limits<double>::infinity();
  const int radii = 1 + static_cast<int>(std::floor((o.upper_max - o.upper_min) / o.step + 1e-9));
  for (int a = 0; a < o.angles; ++a) {
    const double t = 2 * std::numbers::pi * a / o.angles;
    const point2d u(std::cos(t), std::sin(t));
    for (int k = 0; k < radii; ++k) {
      const point2d e = shoulder + (o.upper_min + k * o.step) * h * u;
      const point2d to_hand = hand - e;
      const double fore = to_hand.norm();
      if (fore < o.min_forearm * h) continue;
      const double share = shares(e);
      if (share < o.min_share) continue;
      const double z = (o.upper_min + k * o.step - o.upper_length) / o.upper_sigma;
      const double score =
          share - o.prior_weight * (e - prior).squaredNorm() / (h * h) - o.length_weight * z * z;
      if (score > best_score) {
        best_score = score;
        best.elbow = e;
        best.share = share;
        best.found = true;
      }
    }
  }
  return best;
}

/// The search of shirt_shoulder_height (lengths in head heights h).
struct shoulder_height_options {
  /// A column's shirt top is the first row below the chin that starts a run of more than
  /// run x h shirt pixels (floor(run h) + 1): default 0.05 (4 pixels at h = 61, 3 at
  /// h = 40: a lone shirt-coloured pixel is not the shoulder), range (0, 1].
  double run = 0.05;
  /// Rows searched: from the chin down to this far below the head box's top: default 1.85
  /// (with `depth`, a joint at most 1.0 h below the chin: a top found lower is the shirt's
  /// hem, a sleeve hanging over the column or background of the shirt's colours, not the
  /// shoulder), range (1, 10].
  double reach = 1.85;
  /// Five columns per side about the arm model's shoulder column, this far apart: default
  /// 0.05 (the detector's position step), range [0, 1].
  double spacing = 0.05;
  /// The shoulder joint lies this far below the shirt's top: default 0.15 (half the
  /// forearm's 0.3 width: the centre of the upper arm's rounded top), range [0, 2].
  double depth = 0.15;

  void validate(std::string_view where = "articulate::shirt_shoulder_height") const {
    require(std::isfinite(run) && run > 0 && run <= 1, where, "run", "must be in (0, 1]", run);
    require(std::isfinite(reach) && reach > 1 && reach <= 10, where, "reach", "must be in (1, 10]",
            reach);
    require(std::isfinite(spacing) && spacing >= 0 && spacing <= 1, where, "spacing",
            "must be in [0, 1]", spacing);
    require(std::isfinite(depth) && depth >= 0 && depth <= 2, where, "depth", "must be in [0, 2]",
            depth);
  }
};

/// The height of the shoulders below the head box's top, in head heights, read from the
/// shirt: in each of five columns about the arm model's shoulder column on each side
/// (head centre +- (shoulder_dx + spacing k) h, k = -2..2), the first row from the chin
/// down to `reach` that starts a run of `run` shirt pixels (`shirt(x, y)`: true for a
/// frame pixel of the shirt's colours, false outside the frame) is the shirt's top there,
/// unless that run starts less than its own length below the chin: the shirt's colours then
/// reach up to the chin (the chin resting on the shirt, a sleeve raised over the column, or
/// a wall of the shirt's colours), so the column's top is not seen and it gives none;
/// a side's top is the median of its columns (at least 3 found), the shoulders' the lower
/// of the two sides (an arm raised above its shoulder covers that side's columns with its
/// sleeve; a hanging one leaves them), and the joint lies `depth` below it. Nothing when
/// neither side has 3 columns with a top. The Fig. 3.3 model places the shoulder at a
/// fixed offset from the head box; the shirt says where this subject's shoulders are.
/// Valid input (else invalid_argument naming it): a non-empty head box, shoulder_dx in
/// (0, 5], valid options.
template <class IsShirt>
[[nodiscard]] std::optional<double> shirt_shoulder_height(const IsShirt& shirt, const rect& head,
                                                          double shoulder_dx,
                                                          const shoulder_height_options& o = {}) {
  constexpr std::string_view where = "articulate::shirt_shoulder_height";
  o.validate(where);
  require(!head.empty(), where, "head", "must be a non-empty box", head.width * head.height);
  require(std::isfinite(shoulder_dx) && shoulder_dx > 0 && shoulder_dx <= 5, where, "shoulder_dx",
          "must be in (0, 5]", shoulder_dx);
  const double h = static_cast<double>(head.height);
  const double cx = static_cast<double>(head.x) + 0.5 * static_cast<double>(head.width);
  const auto top_y = static_cast<double>(head.y);
  const auto last = static_cast<index_t>(std::floor(top_y + o.reach * h));
  const auto run = static_cast<index_t>(std::floor(o.run * h)) + 1;  // pixels, the first included
  std::optional<double> lower;
  for (const double sign : {1.0, -1.0}) {
    std::array<double, 5> tops{};
    std::size_t found = 0;
    for (int k = -2; k <= 2; ++k) {
      const auto x =
          static_cast<index_t>(std::lround(cx + sign * (shoulder_dx + o.spacing * k) * h));
      for (index_t y = head.bottom(); y <= last; ++y) {
        index_t n = 0;
        while (n < run && shirt(x, y + n)) ++n;
        if (n == run) {
          if (y < head.bottom() + run) break;  // the shirt's colours reach the chin: no top
          // kept in ascending order (insertion)
          std::size_t i = found++;
          const double v = (static_cast<double>(y) - top_y) / h;
          for (; i > 0 && tops[i - 1] > v; --i) tops[i] = tops[i - 1];
          tops[i] = v;
          break;
        }
      }
    }
    if (found < 3) continue;
    const double median = tops[found / 2];
    if (!lower || median > *lower) lower = median;
  }
  if (!lower) return std::nullopt;
  return *lower + o.depth;
}

/// Fig. 3.7's scores of a placement.
struct fullness_coverage {
  double fullness = 0;      ///< skin pixels inside / pixels inside
  double coverage = 0;      ///< skin pixels inside / skin pixels of the expanded region
  index_t skin_inside = 0;  ///< skin pixels under the model (the loss count, sec. 3.2.4)
  index_t inside = 0;       ///< pixels under the model
  index_t skin_around = 0;  ///< skin pixels of the expanded region (inside included)
};

/// Whether frame pixel centre (x, y) lies inside the placement grown by `margin` px.
[[nodiscard]] inline bool placement_contains(const forearm_placement& p, double x, double y,
                                             double margin) {
  const double dx = x - p.centre.x(), dy = y - p.centre.y();
  if (p.model == forearm_model::pointing) {
    const double r = 0.5 * p.width + margin;
    return dx * dx + dy * dy <= r * r;
  }
  const double c = std::cos(p.angle), s = std::sin(p.angle);
  const double u = c * dx + s * dy, v = -s * dx + c * dy;
  return std::abs(u) <= 0.5 * p.length + margin && std::abs(v) <= 0.5 * p.width + margin;
}

/// Fullness and coverage of `p` over the region's skin (P_skin > threshold); the
/// expanded region is the model grown by `margin` px on every side.
[[nodiscard]] inline fullness_coverage score_placement(const colour_features& f,
                                                       const forearm_placement& p, double threshold,
                                                       double margin) {
  fullness_coverage out;
  const double reach = 0.5 * std::hypot(p.length, p.width) + margin + 1;
  const auto x0 = std::max(f.roi.x, static_cast<index_t>(std::floor(p.centre.x() - reach))),
             x1 =
                 std::min(f.roi.right() - 1, static_cast<index_t>(std::ceil(p.centre.x() + reach))),
             y0 = std::max(f.roi.y, static_cast<index_t>(std::floor(p.centre.y() - reach))),
             y1 = std::min(f.roi.bottom() - 1,
                           static_cast<index_t>(std::ceil(p.centre.y() + reach)));
  const auto t = static_cast<float>(threshold);
  for (index_t y = y0; y <= y1; ++y)
    for (index_t x = x0; x <= x1; ++x) {
      const auto xd = static_cast<double>(x), yd = static_cast<double>(y);
      if (!placement_contains(p, xd, yd, margin)) continue;
      const bool skin = f.skin(y - f.roi.y, x - f.roi.x) > t;
      const bool in = placement_contains(p, xd, yd, 0);
      if (skin) ++out.skin_around;
      if (in) {
        ++out.inside;
        if (skin) ++out.skin_inside;
      }
    }
  out.fullness = out.inside > 0 ? double(out.skin_inside) / double(out.inside) : 0;
  out.coverage = out.skin_around > 0 ? double(out.skin_inside) / double(out.skin_around) : 0;
  return out;
}

}  // namespace articulate
