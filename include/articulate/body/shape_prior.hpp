#pragma once
// A prior over adult human proportions for chapter 8's shape estimation (sec. 8.2): the
// box of body_shape values an adult can have, so that a per-subject estimate cannot
// absorb a pose error (a forearm stretched to reach clutter, a torso swollen over an arm
// held against it) by becoming a body no person has.
//
// Lengths. Each limb length is a fraction f of the subject's stature H. The fractions are
// Drillis and Contini's (1966) segment lengths as fractions of stature, as tabulated in
// D. A. Winter, Biomechanics and Motor Control of Human Movement (Fig. 4.1 of its
// anthropometry chapter), mapped onto the cylinders of sec. 7.2:
//   head_length      lower neck to the top of the head: stature less shoulder height,
//                    1 - 0.818 = 0.182
//   torso_length     lower neck to the pelvis joint: shoulder height 0.818 less hip
//                    (greater trochanter) height 0.530 = 0.288
//   shoulder_width   between the shoulder joint centres: the biacromial breadth 0.259
//                    less one upper arm's thickness (the joint lies half an arm inside the
//                    acromion on each side), taken as 0.206
//   upper_arm_length shoulder to elbow, 0.186
//   forearm_length   elbow to the model's hand point, the middle of the hand: forearm
//                    0.146 plus half the hand 0.108 / 2, = 0.200
// Each length implies a stature l / f; the subject's stature H is their geometric mean.
// An adult's implied statures scatter around H by body build (broad shoulders, long arms):
// each must lie within [implied_stature_low, implied_stature_high] times H, and H itself
// within [min_stature, max_stature], the adult range (about the 1st percentile of women to
// the 99th of men in national anthropometric surveys). shoulder_drop (the shoulder line's
// drop below the lower neck) must be under max_drop_fraction of the torso length.
//
// Widths (cylinder diameters) are bounded relative to their lengths, by ratios wide enough
// for the slender to the heavy adult (the girth ranges of adult anthropometric surveys:
// mid upper-arm circumference about 20-45 cm, i.e. 6.5-14 cm across; forearm 15-35 cm; chest
// breadth 24-45 cm; head breadth 14-17 cm), and absolutely by those ranges' ends with a
// margin:
//   head_width / head_length, torso_width / shoulder_width, torso_depth / torso_width,
//   upper_arm_width / upper_arm_length, forearm_width / forearm_length.
//
// The density is flat inside the box and zero outside: log_density() is 0 or -infinity.
// clamp() moves a shape into the box. The default adult (body_shape{}) and the five
// subjects of the bundled data (sim::subject('A'..'E') through sim::cylinder_shape) lie
// inside (tests/body/test_shape_prior.cpp).

#include <articulate/body/upper_body.hpp>
#include <articulate/core/error.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <string_view>
#include <utility>

namespace articulate {

/// A bound on a ratio: [low, high], 0 < low <= high.
struct ratio_bounds {
  double low = 0;
  double high = 0;
  [[nodiscard]] bool contains(double r) const noexcept { return r >= low && r <= high; }
  [[nodiscard]] double clamp(double r) const noexcept { return std::clamp(r, low, high); }
};

/// The numbers of the adult-proportions prior (see the header comment for their sources).
struct adult_proportions {
  /// Fractions of stature of head_length, torso_length, shoulder_width, upper_arm_length,
  /// forearm_length (Drillis and Contini via Winter; see the header comment).
  /// Dimensionless, each in (0, 1).
  double head_fraction = 0.182;
  double torso_fraction = 0.288;
  double shoulder_fraction = 0.206;
  double upper_arm_fraction = 0.186;
  double forearm_fraction = 0.200;

  /// Each length's implied stature (length / fraction) relative to the geometric mean of
  /// the five. Dimensionless; default [0.8, 1.25]: a body build a fifth off the average
  /// proportions in any one segment.
  ratio_bounds implied_stature{0.8, 1.25};

  /// The stature H (the geometric mean of the implied statures). Metres; default
  /// [1.40, 2.10], the adult range.
  ratio_bounds stature{1.40, 2.10};

  /// shoulder_drop / torso_length. Dimensionless; default [0, 0.25].
  ratio_bounds drop{0.0, 0.25};

  /// forearm_length / upper_arm_length. Dimensionless; default [0.85, 1.35]: Drillis and
  /// Contini's 0.200 / 0.186 = 1.075 with the spread of the brachial index (forearm to
  /// upper arm) between adults, about a fifth either way. Tighter than the two implied
  /// statures' bounds allow: a forearm stretched to a hand the pose missed is the error
  /// the estimate must not absorb.
  ratio_bounds arm{0.85, 1.35};

  /// Width-to-length ratios (see the header comment). Dimensionless.
  ratio_bounds head_width{0.35, 0.90};       ///< head_width / head_length
  ratio_bounds torso_width{0.60, 1.30};      ///< torso_width / shoulder_width
  ratio_bounds torso_depth{0.45, 0.90};      ///< torso_depth / torso_width
  ratio_bounds upper_arm_width{0.15, 0.60};  ///< upper_arm_width / upper_arm_length
  ratio_bounds forearm_width{0.10, 0.40};    ///< forearm_width / forearm_length

  /// Absolute widths, metres: the survey ranges' ends with a margin.
  ratio_bounds head_width_m{0.12, 0.22};
  ratio_bounds torso_width_m{0.20, 0.55};
  ratio_bounds torso_depth_m{0.12, 0.40};
  ratio_bounds upper_arm_width_m{0.05, 0.18};
  ratio_bounds forearm_width_m{0.04, 0.14};

  /// Throws articulate::invalid_argument naming the first fraction outside (0, 1) or
  /// bound with low > high or low <= 0 (the drop's low may be 0), or an implied_stature
  /// band that does not hold 1.
  void validate(std::string_view where = "articulate::adult_proportions") const {
    const std::pair<std::string_view, double> fractions[] = {
        {"head_fraction", head_fraction},
        {"torso_fraction", torso_fraction},
        {"shoulder_fraction", shoulder_fraction},
        {"upper_arm_fraction", upper_arm_fraction},
        {"forearm_fraction", forearm_fraction}};
    for (const auto& [name, f] : fractions)
      require(std::isfinite(f) && f > 0 && f < 1, where, name, "must be in (0, 1)", f);
    const std::pair<std::string_view, const ratio_bounds*> bounds[] = {
        {"implied_stature", &implied_stature},
        {"stature", &stature},
        {"arm", &arm},
        {"head_width", &head_width},
        {"torso_width", &torso_width},
        {"torso_depth", &torso_depth},
        {"upper_arm_width", &upper_arm_width},
        {"forearm_width", &forearm_width},
        {"head_width_m", &head_width_m},
        {"torso_width_m", &torso_width_m},
        {"torso_depth_m", &torso_depth_m},
        {"upper_arm_width_m", &upper_arm_width_m},
        {"forearm_width_m", &forearm_width_m}};
    for (const auto& [name, b] : bounds)
      require(std::isfinite(b->low) && std::isfinite(b->high) && b->low > 0 && b->low <= b->high,
              where, name, "must have 0 < low <= high (finite)", b->low);
    // A shape's lengths imply statures whose mean is the stature: each length's ratio to it
    // can only lie in a band that holds 1.
    require(implied_stature.low <= 1 && implied_stature.high >= 1, where, "implied_stature",
            "must have low <= 1 <= high", implied_stature.low);
    require(std::isfinite(drop.low) && std::isfinite(drop.high) && drop.low >= 0 &&
                drop.low <= drop.high && drop.high < 1,
            where, "drop", "must have 0 <= low <= high < 1", drop.low);
  }
};

/// The adult-proportions prior p(M) over body shapes (see the header comment).
class shape_prior {
 public:
  explicit shape_prior(const adult_proportions& proportions = {}) : p_(proportions) {
    p_.validate("articulate::shape_prior");
  }

  [[nodiscard]] const adult_proportions& proportions() const noexcept { return p_; }

  /// The stature the shape's lengths imply: the geometric mean of length / fraction over
  /// the five lengths. Metres; NaN for a shape with a length that is not > 0.
  [[nodiscard]] double stature(const body_shape& s) const noexcept {
    const auto l = lengths(s);
    const auto f = fractions();
    double sum = 0;
    for (std::size_t k = 0; k < l.size(); ++k) {
      if (!(l[k] > 0) || !std::isfinite(l[k])) return std::numeric_limits<double>::quiet_NaN();
      sum += std::log(l[k] / f[k]);
    }
    return std::exp(sum / static_cast<double>(l.size()));
  }

  /// The torso length the other four lengths' stature implies: torso_fraction times the
  /// geometric mean of head_length / head_fraction, shoulder_width / shoulder_fraction,
  /// upper_arm_length / upper_arm_fraction and forearm_length / forearm_fraction, the
  /// stature clamped to its range. Metres; NaN for a shape with one of them not > 0.
  [[nodiscard]] double torso_length_for(const body_shape& s) const noexcept {
    const auto l = lengths(s);
    const auto f = fractions();
    double sum = 0;
    for (const std::size_t k : {0u, 2u, 3u, 4u}) {
      if (!(l[k] > 0) || !std::isfinite(l[k])) return std::numeric_limits<double>::quiet_NaN();
      sum += std::log(l[k] / f[k]);
    }
    return p_.torso_fraction * p_.stature.clamp(std::exp(sum / 4.0));
  }

  /// The first bound `s` violates, by name ("stature", "upper_arm_length" for its implied
  /// stature, "forearm_width" for its ratio, "forearm_width_m" for its absolute bound,
  /// ...); empty when `s` lies inside the box.
  [[nodiscard]] std::string violation(const body_shape& s) const {
    const double h = stature(s);
    if (!std::isfinite(h)) return "lengths";
    if (!p_.stature.contains(h)) return "stature";
    const auto l = lengths(s);
    const auto f = fractions();
    constexpr std::array<const char*, 5> names = {"head_length", "torso_length", "shoulder_width",
                                                  "upper_arm_length", "forearm_length"};
    for (std::size_t k = 0; k < l.size(); ++k)
      if (!p_.implied_stature.contains(l[k] / f[k] / h)) return names[k];
    if (!p_.arm.contains(s.forearm_length / s.upper_arm_length)) return "arm";
    if (!(std::isfinite(s.shoulder_drop) && p_.drop.contains(s.shoulder_drop / s.torso_length)))
      return "shoulder_drop";
    body_shape copy = s;
    for (const auto& w : width_checks(copy)) {
      if (!(std::isfinite(w.value) && w.ratio->contains(w.value / w.length))) return w.name;
      if (!w.absolute->contains(w.value)) return std::string(w.name) + "_m";
    }
    return {};
  }

  [[nodiscard]] bool contains(const body_shape& s) const { return violation(s).empty(); }

  /// log p(M): 0 inside the box, -infinity outside (a flat prior, unnormalised).
  [[nodiscard]] double log_density(const body_shape& s) const {
    return contains(s) ? 0.0 : -std::numeric_limits<double>::infinity();
  }

  /// `s` moved into the box: the stature clamped to its range, each length's implied
  /// stature to its bound (repeated until the geometric mean settles), the drop to its
  /// fraction of the torso, then each width to its ratio and absolute bounds. A shape
  /// inside is returned unchanged. Throws articulate::invalid_argument naming the field
  /// for a shape that body_shape::validate() rejects.
  [[nodiscard]] body_shape clamp(body_shape s) const {
    s.validate("articulate::shape_prior::clamp");
    if (contains(s)) return s;
    const auto f = fractions();
    // The arm's ratio first, keeping the two lengths' geometric mean.
    const double arm_ratio = s.forearm_length / s.upper_arm_length,
                 arm_clamped = p_.arm.clamp(arm_ratio);
    if (arm_clamped != arm_ratio) {
      const double g = std::sqrt(s.forearm_length * s.upper_arm_length);
      s.upper_arm_length = g / std::sqrt(arm_clamped);
      s.forearm_length = g * std::sqrt(arm_clamped);
    }
    for (int pass = 0; pass < 50; ++pass) {
      const double h = stature(s), hc = p_.stature.clamp(h);
      auto l = lengths(s);
      for (std::size_t k = 0; k < l.size(); ++k) {
        // Keep the implied stature inside a slightly narrower band so the mean's drift
        // after clamping cannot push it back out.
        const double lo = p_.implied_stature.low, hi = p_.implied_stature.high;
        const ratio_bounds inner{lo + 0.02 * (hi - lo), hi - 0.02 * (hi - lo)};
        const double r = (l[k] / f[k]) / h;
        const double r_new = pass == 0 && hc != h ? r : inner.clamp(r);
        l[k] = r_new * hc * f[k];
      }
      set_lengths(s, l);
      if (stature_ok(s)) break;
    }
    s.shoulder_drop = p_.drop.clamp(s.shoulder_drop / s.torso_length) * s.torso_length;
    for (const auto& w : width_checks(s)) {
      double v = w.ratio->clamp(w.value / w.length) * w.length;
      v = w.absolute->clamp(v);
      *w.target = v;
    }
    // torso_depth's ratio is to torso_width, which the loop may have changed: once more.
    s.torso_depth =
        p_.torso_depth_m.clamp(p_.torso_depth.clamp(s.torso_depth / s.torso_width) * s.torso_width);
    return s;
  }

 private:
  struct width_check {
    const char* name;
    double value;
    double length;
    const ratio_bounds* ratio;
    const ratio_bounds* absolute;
    double* target;
  };

  // The width bounds of `s`, each with a pointer to its field in `m` (= s) for clamp().
  [[nodiscard]] std::array<width_check, 5> width_checks(body_shape& s) const {
    body_shape& m = s;
    return {{{"head_width", s.head_width, s.head_length, &p_.head_width, &p_.head_width_m,
              &m.head_width},
             {"torso_width", s.torso_width, s.shoulder_width, &p_.torso_width, &p_.torso_width_m,
              &m.torso_width},
             {"torso_depth", s.torso_depth, s.torso_width, &p_.torso_depth, &p_.torso_depth_m,
              &m.torso_depth},
             {"upper_arm_width", s.upper_arm_width, s.upper_arm_length, &p_.upper_arm_width,
              &p_.upper_arm_width_m, &m.upper_arm_width},
             {"forearm_width", s.forearm_width, s.forearm_length, &p_.forearm_width,
              &p_.forearm_width_m, &m.forearm_width}}};
  }

  [[nodiscard]] bool stature_ok(const body_shape& s) const {
    const double h = stature(s);
    if (!p_.stature.contains(h)) return false;
    const auto l = lengths(s);
    const auto f = fractions();
    for (std::size_t k = 0; k < l.size(); ++k)
      if (!p_.implied_stature.contains(l[k] / f[k] / h)) return false;
    return p_.arm.contains(s.forearm_length / s.upper_arm_length);
  }

  [[nodiscard]] std::array<double, 5> fractions() const noexcept {
    return {p_.head_fraction, p_.torso_fraction, p_.shoulder_fraction, p_.upper_arm_fraction,
            p_.forearm_fraction};
  }
  [[nodiscard]] static std::array<double, 5> lengths(const body_shape& s) noexcept {
    return {s.head_length, s.torso_length, s.shoulder_width, s.upper_arm_length, s.forearm_length};
  }
  static void set_lengths(body_shape& s, const std::array<double, 5>& l) noexcept {
    s.head_length = l[0];
    s.torso_length = l[1];
    s.shoulder_width = l[2];
    s.upper_arm_length = l[3];
    s.forearm_length = l[4];
  }

  adult_proportions p_;
};

}  // namespace articulate
