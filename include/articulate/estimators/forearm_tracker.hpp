#pragma once
// The chapter-3 forearm tracker (thesis Fig. 3.1): per frame
//  1. the head (sec. 3.2.1): the head source near the previous box, or the caller's box;
//     without one the last box found is used;
//  2. the skin model learned at the face (sec. 3.2.1, detect/colour_forearm.hpp), at the
//     first head and every skin_update_interval frames with a head;
//  3. per arm, separately (sec. 3.2.2: "we treat the left and right arms separately"):
//     - tracking: the features of a fixed-size region about the previous forearm, the
//       active model fitted by Levenberg-Marquardt (eq. 3.3-3.4), then the Fig. 3.8 model
//       switch on fullness and coverage (Fig. 3.7) and the loss test (sec. 3.2.4);
//     - not tracking: a detection (eq. 3.1-3.2, Fig. 3.3 with the head anchored) unless one
//       ran for this arm less than redetect_interval frames ago (sec. 3.3.1); in those
//       frames the hand is held by the pointing circle near its last place (hold_hand), or
//       a bare forearm running on from it by the lateral model (hold_forearm).
//       Every hand searched for (not tracked) lies on the arm's side of the head
//       (midline_margin).
// The per-arm state (tracking, re-detecting, lost) and the active model are in the result.

#include <articulate/core/error.hpp>
#include <articulate/core/image.hpp>
#include <articulate/detect/colour_forearm.hpp>
#include <articulate/detect/colour_forearm_tracking.hpp>
#include <articulate/detect/colour_head_source.hpp>
#include <articulate/estimators/forearm_tracker_options.hpp>
#include <articulate/estimators/forearm_tracker_policies.hpp>
#include <articulate/estimators/forearm_tracker_result.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <optional>
#include <utility>
#include <vector>

namespace articulate {

template <class Policies = forearm_tracker_policies<>>
class forearm_tracker {
 public:
  explicit forearm_tracker(const forearm_tracker_options& options = {})
      : forearm_tracker(options, Policies((options.validate(), options))) {}
  forearm_tracker(const forearm_tracker_options& options, Policies policies)
      : options_((options.validate(), options)), policies_(std::move(policies)) {}

  [[nodiscard]] const forearm_tracker_options& options() const noexcept { return options_; }
  [[nodiscard]] Policies& policies() noexcept { return policies_; }
  [[nodiscard]] const skin_lookup& skin() const noexcept { return skin_; }
  /// The shoulders' height below the head box's top, in head heights, that the shirt last
  /// gave (shirt_shoulder_height, measure_shoulder); nothing before it gave one, after
  /// reset() and when measure_shoulder is off.
  [[nodiscard]] std::optional<double> shoulder_height() const noexcept { return shoulder_dy_; }

  /// Forgets every arm, the head and the skin model.
  void reset() {
    arms_ = {};
    head_.reset();
    skin_ = skin_lookup{};
    shirt_ = skin_lookup{};
    shirt_due_ = false;
    shoulder_dy_.reset();
    frame_ = 0;
    last_skin_update_ = -1000000;
  }

  /// One frame, the head from the head source. Throws naming 'frame' when it is empty or
  /// its size differs from the previous frame's.
  template <image_like Frame>
  forearm_frame_result track(const Frame& frame) {
    return track_impl(as_const_view(frame), std::nullopt);
  }
  /// One frame with the caller's head box (used instead of the head source's).
  template <image_like Frame>
  forearm_frame_result track(const Frame& frame, const rect& head) {
    return track_impl(as_const_view(frame), head);
  }

 private:
  struct arm_memory {
    bool tracking = false;
    forearm_placement placement;
    forearm_segment forearm;
    double lateral_length = 0;  // elbow to finger tips, px, of the last lateral fit
    long long last_detection = -1000000;
    bool placed = false;  // forearm holds a found forearm or hand
  };

  forearm_frame_result track_impl(image_view<const rgb8> frame, std::optional<rect> given) {
    constexpr std::string_view where = "articulate::forearm_tracker::track";
    require_non_empty(frame, where, "frame");
    if (width_ >= 0)
      require(frame.width() == width_ && frame.height() == height_, where, "frame",
              "must have the size of the previous frames (" + std::to_string(width_) + "x" +
                  std::to_string(height_) + ")",
              std::to_string(frame.width()) + "x" + std::to_string(frame.height()));
    width_ = frame.width();
    height_ = frame.height();
    const auto t0 = std::chrono::steady_clock::now();
    forearm_frame_result out;
    std::optional<rect> head = given;
    if (!head) head = policies_.head(frame, head_);
    if (head && intersect(*head, frame.bounds()).empty()) head.reset();
    out.head_found = head.has_value();
    if (head) head_ = head;
    out.head = head_;
    if (head && (!skin_.trained() || frame_ - last_skin_update_ >= options_.skin_update_interval)) {
      skin_lookup fresh;
      if (fresh.learn(frame, *head, options_.features.normalisation)) {
        skin_ = std::move(fresh);
        last_skin_update_ = frame_;
        // relearned when an arm needs it (step_arm)
        shirt_due_ = options_.sleeve_elbow || options_.measure_shoulder;
        // the shoulders' height is read again with the last shirt's colours meanwhile
        if (shirt_.trained()) measure_shoulder_height(frame, *head);
      }
    }
    // The caller's frame is read only during this call: the view is cleared on every way
    // out, so a copied or reset tracker never holds it.
    struct clear_on_exit {
      image_view<const rgb8>& view;
      ~clear_on_exit() { view = {}; }
    };
    view_ = frame;
    const clear_on_exit clear_view{view_};
    if (!head_ || !skin_.trained()) {
      for (auto& a : arms_) a.tracking = false;
      out.elapsed_ms = elapsed(t0);
      ++frame_;
      return out;
    }
    for (int a = 0; a < 2; ++a)
      out.arms[static_cast<std::size_t>(a)] =
          step_arm(frame, *head_, a == 0 ? arm_side::left : arm_side::right,
                   arms_[static_cast<std::size_t>(a)], arms_[static_cast<std::size_t>(1 - a)]);
    out.elapsed_ms = elapsed(t0);
    ++frame_;
    return out;
  }

  static double elapsed(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }

  [[nodiscard]] forearm_placement lateral_from(const forearm_segment& s, double h) const {
    const point2d d = (s.hand - s.elbow).normalized();
    const double total = s.length() + options_.features.hand_extent * h;
    forearm_placement p;
    p.model = forearm_model::lateral;
    p.angle = std::atan2(d.y(), d.x());
    p.length = total;
    p.width = s.width;
    p.centre = s.elbow + 0.5 * total * d;
    return p;
  }
  // Model placements derived from one another at the hand end (Fig. 3.6).
  [[nodiscard]] forearm_placement three_quarter_from(const forearm_placement& lateral) const {
    forearm_placement p = lateral;
    p.model = forearm_model::three_quarter;
    p.length = options_.three_quarter_ratio * lateral.length;
    p.centre = lateral.centre + 0.5 * (lateral.length - p.length) * lateral.axis();
    return p;
  }
  [[nodiscard]] forearm_placement pointing_at(const point2d& hand, double angle, double h) const {
    forearm_placement p;
    p.model = forearm_model::pointing;
    p.centre = hand;
    p.angle = angle;
    p.width = options_.pointing_diameter * h;
    p.length = p.width;
    return p;
  }
  // The shortest lateral model the tip search keeps: tip_min_forearm plus the hand, px.
  [[nodiscard]] double shortest_lateral(double h) const {
    return (options_.tip_min_forearm + options_.features.hand_extent) * h;
  }
  // A placement no longer than the shortest lateral model (up to rounding).
  [[nodiscard]] bool at_shortest(const forearm_placement& p, double h) const {
    return p.length <= shortest_lateral(h) * (1 + 1e-9);
  }
  // A lateral model after the tip search no longer than the shortest it keeps
  // (short_run_loss; never without a tip search).
  [[nodiscard]] bool is_short_run(const forearm_placement& p, double h) const {
    return p.model == forearm_model::lateral && options_.tip_reach > 0 && at_shortest(p, h);
  }
  // An elbow farther from the shoulder (at the height the shirt gives, measure_shoulder)
  // than the loss test's reach (reach_factor times the detector's longest upper arm).
  [[nodiscard]] bool beyond_reach(const point2d& elbow, const rect& head, arm_side side,
                                  double h) const {
    const auto& fo = options_.features;
    return (elbow - measured_shoulder(head, side, h)).norm() >
           options_.reach_factor * (fo.upper_arm_length + 2 * fo.upper_arm_sigma) * h;
  }
  // The lateral model's ends moved to the ends of the skin run through its centre along its
  // axis: the finger tips, and the elbow end where the forearm's skin ends (see
  // forearm_tracker_options::tip_reach), the length kept in the detector's range.
  [[nodiscard]] forearm_placement tip_to_skin(const forearm_placement& p, double h) const {
    if (p.model != forearm_model::lateral || options_.tip_reach <= 0) return p;
    const auto& fo = options_.features;
    const point2d d = p.axis();
    const double lo = shortest_lateral(h);
    const double hi = (fo.forearm_length_max + fo.hand_extent) * h;
    const double reach = 0.5 * p.length + options_.tip_reach * h;
    const std::optional<double> ahead = skin_run_end(
        features_, p.centre, d, 0.25 * p.width, 0, reach, fo.skin_threshold, options_.tip_gap * h);
    const std::optional<double> behind = skin_run_end(
        features_, p.centre, -d, 0.25 * p.width, 0, reach, fo.skin_threshold, options_.tip_gap * h);
    if (!ahead || !behind) return p;
    const point2d tip = p.centre + *ahead * d;
    const double length = std::clamp(*ahead + *behind, lo, hi);
    forearm_placement q = p;
    q.length = length;
    q.centre = tip - 0.5 * length * d;
    return q;
  }

  // The Fig. 3.3 shoulder, at the height the shirt's top gives (shirt_shoulder_height) when
  // measure_shoulder is on and the last shirt learned gave one; its column is the model's.
  [[nodiscard]] point2d measured_shoulder(const rect& head, arm_side side, double h) const {
    point2d q = shoulder_for(head, side, options_.features);
    if (options_.measure_shoulder && shoulder_dy_)
      q.y() = static_cast<double>(head.y) + *shoulder_dy_ * h;
    return q;
  }

  // The forearm a placement stands for. The circle has no orientation (Fig. 3.6(c)): its
  // elbow is the Fig. 3.3 arm model's for that hand (arm_model_elbow with the circle's rest
  // lengths, rest_upper_arm_length and rest_forearm_length), from the shoulder at the
  // height the shirt gives (measure_shoulder) when it gave one; the sleeve cue's ridge and
  // its upper arm's length start at that shoulder too.
  [[nodiscard]] forearm_segment segment_of(const forearm_placement& p, const arm_memory& m,
                                           double h, const rect& head, arm_side side) const {
    forearm_segment s;
    s.width = m.forearm.width > 0 ? m.forearm.width : options_.features.forearm_width * h;
    if (p.model == forearm_model::pointing) {
      const point2d hung = measured_shoulder(head, side, h);
      s.hand = p.centre;
      s.elbow =
          arm_model_elbow(hung, p.centre, options_.rest_upper_arm_length * h,
                          options_.rest_forearm_length * h, side == arm_side::left ? 1.0 : -1.0);
      if (options_.sleeve_elbow && shirt_.trained() && !view_.empty())
        s.elbow = sleeve_elbow(arm_colour(head), hung, s.hand, s.elbow, h, options_.sleeve).elbow;
      return s;
    }
    const point2d d = p.axis();
    const point2d tip = p.centre + 0.5 * p.length * d;
    // The hand foreshortens with the forearm (forearm_tracker_options::hand_foreshortening).
    const double full = (options_.rest_forearm_length + options_.features.hand_extent) * h;
    const double extent = options_.features.hand_extent * h *
                          std::clamp(p.length / full, options_.hand_foreshortening, 1.0);
    s.hand = tip - extent * d;
    s.elbow = p.centre - 0.5 * p.length * d;
    return s;
  }

  lm_outcome fit(const colour_features& f, const forearm_placement& start, double h) const {
    const auto& o = options_.features;
    return fit_forearm(f, start, o.lambda, o.edge_cap * h, o.alpha * -std::log(o.skin_floor),
                       options_.lm_iterations);
  }
  fullness_coverage scores(const colour_features& f, const forearm_placement& p, double h) const {
    return score_placement(f, p, options_.features.skin_threshold, options_.coverage_margin * h);
  }

  arm_result step_arm(image_view<const rgb8> frame, const rect& head, arm_side side, arm_memory& m,
                      const arm_memory& other) {
    const double h = static_cast<double>(head.height);
    arm_result r;
    // The shirt's model is relearned with the skin's, but only once an arm may need the
    // sleeve cue (the pointing circle, or a detection that may fall back to the hand).
    if (shirt_due_ && (!m.tracking || m.placement.model == forearm_model::pointing)) {
      learn_shirt(frame, head);
      shirt_due_ = false;
    }
    if (m.tracking) {
      // The fixed-size region about the previous forearm (sec. 3.2.3).
      const bool circle = m.placement.model == forearm_model::pointing;
      const double reach =
          circle ? 0.5 * m.placement.width + options_.pointing_track_margin * h
                 : 0.5 * std::hypot(m.lateral_length, m.forearm.width) + options_.track_margin * h;
      const point2d c = m.placement.centre;
      const auto lo = [](double v) { return static_cast<index_t>(std::floor(v)); };
      compute_colour_features(
          frame, rect{lo(c.x() - reach), lo(c.y() - reach), lo(2 * reach) + 2, lo(2 * reach) + 2},
          skin_, face_mask(head), h, options_.features, features_);
      lm_outcome cur = fit(features_, m.placement, h);
      fullness_coverage sc = scores(features_, cur.placement, h);
      {  // the LM minimises eq. 3.3, not the skin share: keep the start if it held more skin
        const fullness_coverage still = scores(features_, m.placement, h);
        if (still.skin_inside > sc.skin_inside) {
          cur.placement = m.placement;
          sc = still;
        }
      }
      forearm_placement next = cur.placement;
      bool exit_pointing = false;
      switch (m.placement.model) {
        case forearm_model::lateral:
          if (sc.fullness < options_.lateral_fullness_floor)
            try_switch(next, sc, cur, m.placement, h, /*allow_lateral=*/false,
                       /*allow_quarter=*/true);
          break;
        case forearm_model::three_quarter:
          try_switch(next, sc, cur, m.placement, h, /*allow_lateral=*/true,
                     /*allow_quarter=*/false);
          break;
        case forearm_model::pointing:
          if (forearm_shows(cur.placement.centre, h)) {
            exit_pointing = true;
            break;
          }
          if (sc.coverage < options_.pointing_exit_coverage || sc.fullness < options_.loss_fullness)
            if (const auto again = reacquire_hand(head, side, h, other)) {
              // The hand moved beyond the LM's reach (a fast swing): the most skin-covered
              // square of the tracked region, if it holds the circle's skin.
              next = *again;
              sc = scores(features_, next, h);
            }
          exit_pointing = sc.coverage < options_.pointing_exit_coverage;
          break;
      }
      bool short_run = false;  // forearm_tracker_options::short_run_loss
      if (next.model == forearm_model::lateral) {
        next = tip_to_skin(next, h);
        sc = scores(features_, next, h);
        short_run = options_.short_run_loss && is_short_run(next, h);
      }
      r.switched = next.model != m.placement.model;
      // The arm model still binds the tracked forearm: an elbow out of the upper arm's reach
      // from the shoulder (at the height the shirt gives, measure_shoulder) has drifted onto
      // other skin (a loss, like too little skin).
      const bool out_of_reach =
          beyond_reach(segment_of(next, m, h, head, side).elbow, head, side, h);
      if (sc.fullness < options_.loss_fullness || exit_pointing || out_of_reach || short_run) {
        m.tracking = false;  // lost (sec. 3.2.4; also out of reach or a short run), or
                             // pointing -> profile needs a re-detect
        r.lost_this_frame = true;
      } else {
        m.placement = next;
        if (next.model == forearm_model::lateral) m.lateral_length = next.length;
        m.forearm = segment_of(next, m, h, head, side);
        m.placed = true;
        r.state = arm_state::tracking;
        r.model = next.model;
        r.forearm = m.forearm;
        r.placement = next;
        r.fullness = sc.fullness;
        r.coverage = sc.coverage;
        r.lm_cost = cur.cost;
        return r;
      }
    }
    // (Re-)detection, throttled (sec. 3.3.1).
    if (frame_ - m.last_detection < options_.redetect_interval) {
      if (const auto held = hold_arm(frame, head, side, h, m, other)) {
        const fullness_coverage s = scores(features_, *held, h);
        r.switched = m.placement.model != held->model;
        r.held = true;
        m.tracking = true;
        m.placement = *held;
        if (held->model == forearm_model::lateral) m.lateral_length = held->length;
        m.forearm = segment_of(*held, m, h, head, side);
        r.state = arm_state::tracking;
        r.model = held->model;
        r.forearm = m.forearm;
        r.placement = *held;
        r.fullness = s.fullness;
        r.coverage = s.coverage;
        return r;
      }
      r.state = arm_state::lost;
      return r;
    }
    m.last_detection = frame_;
    compute_colour_features(frame, forearm_search_region(head, side, options_.features), skin_,
                            face_mask(head), h, options_.features, features_);
    // The other arm's tracked forearm is not this arm's (the underlying model tells the
    // arms apart, sec. 3.2.2): its skin is masked out like the face's.
    if (other.tracking) mask_out(other.placement, options_.coverage_margin * h);
    const colour_forearm_detection d = policies_.detector(features_, head, side);
    const bool forearm_found = d.found && d.image_score <= options_.accept_score &&
                               on_own_side(d.forearm.hand, head, side, h);
    forearm_placement start;
    fullness_coverage sc;
    if (forearm_found) {
      start = tip_to_skin(lateral_from(d.forearm, h), h);  // Fig. 3.8 starts lateral
      sc = scores(features_, start, h);
    }
    if (!forearm_found || sc.fullness < options_.hand_fallback_fullness) {
      // No bare forearm: the hand alone, tracked by the pointing circle (sleeves, or a
      // forearm pointing at the camera).
      if (const auto hand = options_.hand_fallback_fullness > 0
                                ? detect_hand(head, side, h, options_.hand_fallback_min_skin)
                                : std::nullopt) {
        start = *hand;
        sc = scores(features_, start, h);
      } else if (!forearm_found) {
        r.state = arm_state::lost;
        return r;
      }
    }
    m.tracking = true;
    m.forearm = forearm_found ? d.forearm : forearm_segment{};
    m.placement = start;
    if (start.model == forearm_model::lateral) m.lateral_length = start.length;
    m.forearm = segment_of(m.placement, m, h, head, side);
    m.placed = true;
    r.state = arm_state::re_detecting;
    r.model = start.model;
    r.forearm = m.forearm;
    r.placement = m.placement;
    r.fullness = sc.fullness;
    r.coverage = sc.coverage;
    return r;
  }

  // Fig. 3.8: from the current fit, the 3/4 model (from the lateral) or back to the lateral
  // (from the 3/4), then the pointing model, each taken when it is full and covers the skin
  // about it.
  // `before` is the previous frame's placement: the 3/4 model starts at its hand end (the
  // lateral fit of this frame has slid toward the skin that is left).
  void try_switch(forearm_placement& next, fullness_coverage& sc, lm_outcome& cur,
                  const forearm_placement& before, double h, bool allow_lateral,
                  bool allow_quarter) const {
    const forearm_placement& p = cur.placement;
    if (allow_lateral) {
      forearm_placement lat = p;
      lat.model = forearm_model::lateral;
      lat.length = std::max(p.length, 0.0) / options_.three_quarter_ratio;
      lat.centre = p.centre - 0.5 * (lat.length - p.length) * p.axis();
      const lm_outcome fl = fit(features_, lat, h);
      const fullness_coverage s = scores(features_, fl.placement, h);
      if (s.fullness > options_.switch_fullness) {
        next = fl.placement;
        sc = s;
        cur = fl;
        return;
      }
      if (sc.fullness >= options_.lateral_fullness_floor) return;
    }
    if (allow_quarter) {
      const lm_outcome fq = fit(features_, three_quarter_from(before), h);
      const fullness_coverage s = scores(features_, fq.placement, h);
      if (s.fullness > options_.switch_fullness && s.coverage > options_.switch_coverage) {
        next = fq.placement;
        sc = s;
        cur = fq;
        return;
      }
    }
    // The circle starts at the centre of the skin about the model (sec. 3.3: the pointing
    // circle sits at the centre of the forearm's skin blob).
    const point2d tip_hand =
        p.centre + (0.5 * p.length - options_.features.hand_extent * h) * p.axis();
    const point2d start = skin_centre(p, options_.coverage_margin * h).value_or(tip_hand);
    const lm_outcome fp = fit(features_, pointing_at(start, p.angle, h), h);
    const fullness_coverage s = scores(features_, fp.placement, h);
    if (s.fullness > options_.switch_fullness && s.coverage > options_.switch_coverage) {
      next = fp.placement;
      sc = s;
      cur = fp;
    }
  }

  // The hand as the pointing circle on the most skin-covered square of pointing_diameter
  // within the arm's reach of the shoulder (features_ of the detection region), fitted by
  // the LM; nothing when no square is `min_skin` skin (a share).
  [[nodiscard]] std::optional<forearm_placement> detect_hand(const rect& head, arm_side side,
                                                             double h, double min_skin) const {
    const colour_features& f = features_;
    if (f.roi.empty()) return std::nullopt;
    const auto& fo = options_.features;
    const index_t w = f.roi.width, hgt = f.roi.height;
    const auto side_px =
        std::max<index_t>(2, static_cast<index_t>(std::lround(options_.pointing_diameter * h)));
    if (side_px > w || side_px > hgt) return std::nullopt;
    const auto t = static_cast<float>(fo.skin_threshold);
    const detail::predicate_integral skin(w, hgt,
                                          [&](index_t x, index_t y) { return f.skin(y, x) > t; });
    const point2d shoulder = shoulder_for(head, side, fo);
    const double reach = (fo.upper_arm_length + 2 * fo.upper_arm_sigma + fo.forearm_length_max) * h;
    std::int32_t best = -1;
    point2d centre = point2d::Zero();
    const index_t step = std::max<index_t>(1, side_px / 6);
    for (index_t y = 0; y + side_px <= hgt; y += step)
      for (index_t x = 0; x + side_px <= w; x += step) {
        const point2d c(static_cast<double>(f.roi.x + x) + 0.5 * static_cast<double>(side_px),
                        static_cast<double>(f.roi.y + y) + 0.5 * static_cast<double>(side_px));
        if ((c - shoulder).norm() > reach || !on_own_side(c, head, side, h)) continue;
        const std::int32_t n = skin.box(x, y, x + side_px, y + side_px);
        if (n > best) {
          best = n;
          centre = c;
        }
      }
    if (best < 0 || static_cast<double>(best) < min_skin * static_cast<double>(side_px * side_px))
      return std::nullopt;
    forearm_placement p = pointing_at(centre, 0.0, h);
    p.centre = skin_centre(p, 0.0).value_or(centre);
    const lm_outcome fp = fit(features_, p, h);
    if (scores(features_, fp.placement, h).skin_inside >= scores(features_, p, h).skin_inside)
      p = fp.placement;
    return p;
  }

  // Whether a hand at `p` lies on this arm's side of the head's vertical centre line, or
  // at most midline_margin head heights past it.
  [[nodiscard]] bool on_own_side(const point2d& p, const rect& head, arm_side side,
                                 double h) const noexcept {
    const double cx = static_cast<double>(head.x) + 0.5 * static_cast<double>(head.width);
    const double sign = side == arm_side::left ? 1.0 : -1.0;  // the subject's left: image right
    return sign * (p.x() - cx) >= -options_.midline_margin * h;
  }

  // The pointing circle re-found inside the tracked region (features_): the hand square of
  // detect_hand with the other arm's tracked forearm masked out, kept when it passes the
  // loss and exit tests; nothing otherwise (or when the option is off).
  [[nodiscard]] std::optional<forearm_placement> reacquire_hand(const rect& head, arm_side side,
                                                                double h, const arm_memory& other) {
    if (!options_.pointing_reacquire) return std::nullopt;
    if (other.tracking) mask_out(other.placement, options_.coverage_margin * h);
    const auto hand = detect_hand(head, side, h, options_.hand_fallback_min_skin);
    if (!hand || !passes_circle_tests(*hand, h)) return std::nullopt;
    return hand;
  }

  // A lost arm while its re-detection waits for the throttle (sec. 3.3.1): the most
  // skin-covered hand square of the pointing circle's tracked region about the arm's last
  // hand (the other arm masked), as the circle, when the square and the fitted circle hold
  // at least loss_fullness skin and the circle passes the tracked circle's tests: the loss
  // test of sec. 3.2.4, pointing_exit_coverage, and no bare forearm running on from it
  // (forearm_shows). When the circle fails those tests, the lateral model along the skin
  // run from it (forearm_along_run, hold_forearm). Not a detection: the throttle is
  // unchanged. A held arm is tracked from the next frame on, and is detected again only
  // once it is lost again.
  [[nodiscard]] std::optional<forearm_placement> hold_arm(image_view<const rgb8> frame,
                                                          const rect& head, arm_side side, double h,
                                                          const arm_memory& m,
                                                          const arm_memory& other) {
    if (!options_.hold_hand || !m.placed) return std::nullopt;
    const double reach = (0.5 * options_.pointing_diameter + options_.pointing_track_margin) * h;
    const point2d c = m.forearm.hand;
    const auto lo = [](double v) { return static_cast<index_t>(std::floor(v)); };
    compute_colour_features(
        frame, rect{lo(c.x() - reach), lo(c.y() - reach), lo(2 * reach) + 2, lo(2 * reach) + 2},
        skin_, face_mask(head), h, options_.features, features_);
    if (other.tracking) mask_out(other.placement, options_.coverage_margin * h);
    const auto hand = detect_hand(head, side, h, options_.loss_fullness);
    if (!hand) return std::nullopt;
    if (passes_circle_tests(*hand, h)) return hand;
    if (!options_.hold_forearm) return std::nullopt;
    return forearm_along_run(hand->centre, head, side, h, m);
  }

  // The lateral model along the longest skin run (longest_skin_run, up to the longest
  // forearm the detector considers) from `centre` (the held hand's circle) and on through it
  // the other way. The run's ends are matched to the arm's last forearm when that was the
  // lateral model (the end nearer its elbow is the elbow: a bent arm's hand may lie nearer
  // the shoulder than its elbow); after the circle, whose elbow is the arm model's guess,
  // the end nearer the shoulder is the elbow. The length is kept within the detector's
  // (tip end fixed). Fitted by the LM and the tip search; kept when the run reaches
  // pointing_exit_run (a bare forearm) and the model holds at least hand_fallback_fullness
  // skin, is longer than the shortest forearm (the short-run test, whatever
  // short_run_loss), has its elbow within the loss test's reach (reach_factor) and its hand
  // on the arm's side (midline_margin).
  [[nodiscard]] std::optional<forearm_placement> forearm_along_run(const point2d& centre,
                                                                   const rect& head, arm_side side,
                                                                   double h,
                                                                   const arm_memory& m) const {
    const auto& fo = options_.features;
    const double longest = (fo.forearm_length_max + fo.hand_extent) * h;
    const skin_run ahead = longest_skin_run(centre, h, longest);
    if (ahead.length < options_.pointing_exit_run * h) return std::nullopt;
    const point2d dir = ahead.direction;
    point2d elbow = centre + ahead.length * dir;
    point2d tip = centre - run_from(centre, -dir, h, longest).value_or(0.0) * dir;
    const point2d shoulder = measured_shoulder(head, side, h);
    const bool flip = m.placement.model == forearm_model::lateral
                          ? (tip - m.forearm.elbow).norm() + (elbow - m.forearm.hand).norm() <
                                (elbow - m.forearm.elbow).norm() + (tip - m.forearm.hand).norm()
                          : (tip - shoulder).norm() < (elbow - shoulder).norm();
    if (flip) std::swap(elbow, tip);
    const point2d d = (tip - elbow).normalized();
    if ((tip - elbow).norm() > longest) elbow = tip - longest * d;
    forearm_segment seg;
    seg.width = fo.forearm_width * h;
    seg.elbow = elbow;
    seg.hand = tip - fo.hand_extent * h * d;
    if ((seg.hand - seg.elbow).dot(d) < options_.tip_min_forearm * h) return std::nullopt;
    const forearm_placement q = tip_to_skin(fit(features_, lateral_from(seg, h), h).placement, h);
    if (scores(features_, q, h).fullness < options_.hand_fallback_fullness || at_shortest(q, h))
      return std::nullopt;
    const forearm_segment found = segment_of(q, m, h, head, side);
    if (beyond_reach(found.elbow, head, side, h) || !on_own_side(found.hand, head, side, h))
      return std::nullopt;
    return q;
  }

  // A found pointing circle passes the tests of a tracked one (features_): the loss test
  // (loss_fullness, sec. 3.2.4), the exit coverage, and no bare forearm running on from it.
  [[nodiscard]] bool passes_circle_tests(const forearm_placement& hand, double h) const {
    const fullness_coverage s = scores(features_, hand, h);
    return s.fullness >= options_.loss_fullness && s.coverage >= options_.pointing_exit_coverage &&
           !forearm_shows(hand.centre, h);
  }

  // Whether a bare forearm leaves the hand at `hand` again: the skin runs on from the
  // hand's centre, in one of 16 directions, farther than pointing_exit_run head heights.
  [[nodiscard]] bool forearm_shows(const point2d& hand, double h) const {
    const double need = options_.pointing_exit_run * h;
    return longest_skin_run(hand, h, need + 1).length >= need;
  }

  // The skin run from `from` along the unit direction `u` (skin_run_end over a quarter of
  // the forearm's width, gaps up to tip_gap), at most `reach` px; nothing when `from` is not
  // on skin.
  [[nodiscard]] std::optional<double> run_from(const point2d& from, const point2d& u, double h,
                                               double reach) const {
    const auto& fo = options_.features;
    return skin_run_end(features_, from, u, 0.25 * fo.forearm_width * h, 0, reach,
                        fo.skin_threshold, options_.tip_gap * h);
  }
  // The longest of the skin runs from `from` in 16 directions (run_from), and its direction
  // (length -1 when there is none).
  struct skin_run {
    double length = -1;
    point2d direction = point2d(1, 0);
  };
  [[nodiscard]] skin_run longest_skin_run(const point2d& from, double h, double reach) const {
    skin_run best;
    for (int k = 0; k < 16; ++k) {
      const double a = 2 * std::numbers::pi * k / 16.0;
      const point2d u(std::cos(a), std::sin(a));
      if (const std::optional<double> end = run_from(from, u, h, reach);
          end && *end > best.length) {
        best.length = *end;
        best.direction = u;
      }
    }
    return best;
  }

  // The shirt's colour model: the skin model's learning (sec. 3.2.1) on the torso region
  // below the chin (skin_lookup::learn reads the central half of the width and 30-90 % of
  // the height of the box it is given, so the box is that region grown accordingly); then
  // the shoulders' height from the shirt's top (measure_shoulder).
  void learn_shirt(image_view<const rgb8> frame, const rect& head) {
    const double h = static_cast<double>(head.height);
    const double cx = static_cast<double>(head.x) + 0.5 * static_cast<double>(head.width);
    const double top = static_cast<double>(head.bottom()) + options_.shirt_top * h;
    const double tw = 2 * options_.shirt_half_width * h;
    const double th = (options_.shirt_bottom - options_.shirt_top) * h;
    const double bw = 2 * tw, bh = th / 0.6;
    const auto px = [](double v) { return static_cast<index_t>(std::lround(v)); };
    skin_lookup fresh;
    if (fresh.learn(frame,
                    rect{px(cx - 0.5 * bw), px(top - 0.3 * bh), std::max<index_t>(4, px(bw)),
                         std::max<index_t>(4, px(bh))},
                    options_.features.normalisation)) {
      shirt_ = std::move(fresh);
      measure_shoulder_height(frame, head);
    }
  }
  // The shoulders' height from the shirt's top (measure_shoulder), read at every skin update
  // and every shirt learned; a frame that gives none (the top not seen) keeps the last one.
  void measure_shoulder_height(image_view<const rgb8> frame, const rect& head) {
    if (!options_.measure_shoulder) return;
    const auto t = static_cast<float>(options_.features.skin_threshold);
    const std::optional<double> dy = shirt_shoulder_height(
        [&](index_t x, index_t y) {
          return x >= 0 && y >= 0 && x < frame.width() && y < frame.height() &&
                 shirt_(frame(x, y)) > t;
        },
        head, options_.features.shoulder_dx, options_.shoulder);
    if (dy) shoulder_dy_ = dy;
  }
  // 1 where the frame's pixel has the shirt's or the skin's colour (outside the face mask
  // and the frame: 0), for sleeve_elbow.
  [[nodiscard]] auto arm_colour(const rect& head) const {
    const rect mask = face_mask(head);
    const auto t = static_cast<float>(options_.features.skin_threshold);
    return [this, mask, t](double x, double y) -> double {
      const auto xi = static_cast<index_t>(std::lround(x)),
                 yi = static_cast<index_t>(std::lround(y));
      if (xi < 0 || yi < 0 || xi >= view_.width() || yi >= view_.height()) return 0.0;
      if (xi >= mask.x && xi < mask.right() && yi >= mask.y && yi < mask.bottom()) return 0.0;
      const rgb8 c = view_(xi, yi);
      return shirt_(c) > t || skin_(c) > t ? 1.0 : 0.0;
    };
  }

  // The face region masked out of the features (sec. 3.2.3): the head box and the neck
  // below it (forearm_tracker_options::neck_mask).
  [[nodiscard]] rect face_mask(const rect& head) const {
    const auto below =
        static_cast<index_t>(std::lround(options_.neck_mask * static_cast<double>(head.height)));
    return rect{head.x, head.y, head.width, head.height + below};
  }

  // The frame pixels, inclusive, of the square about p's centre that holds p grown by
  // `margin` px, clipped to `roi` (empty, x1 < x0 or y1 < y0, when they do not meet).
  struct pixel_box {
    index_t x0, y0, x1, y1;
  };
  [[nodiscard]] static pixel_box placement_box(const forearm_placement& p, double margin,
                                               const rect& roi) {
    const double reach = 0.5 * std::hypot(p.length, p.width) + margin + 1;
    return pixel_box{
        std::max(roi.x, static_cast<index_t>(std::floor(p.centre.x() - reach))),
        std::max(roi.y, static_cast<index_t>(std::floor(p.centre.y() - reach))),
        std::min(roi.right() - 1, static_cast<index_t>(std::ceil(p.centre.x() + reach))),
        std::min(roi.bottom() - 1, static_cast<index_t>(std::ceil(p.centre.y() + reach)))};
  }

  // Removes the skin of the pixels inside p grown by `margin` px from features_ (P_skin 0,
  // the skin cost at its floor).
  void mask_out(const forearm_placement& p, double margin) {
    colour_features& f = features_;
    if (f.roi.empty()) return;
    const auto [x0, y0, x1, y1] = placement_box(p, margin, f.roi);
    const auto floor_cost = static_cast<float>(-std::log(options_.features.skin_floor));
    for (index_t y = y0; y <= y1; ++y)
      for (index_t x = x0; x <= x1; ++x)
        if (placement_contains(p, static_cast<double>(x), static_cast<double>(y), margin)) {
          f.skin(y - f.roi.y, x - f.roi.x) = 0.0f;
          f.skin_cost(y - f.roi.y, x - f.roi.x) = floor_cost;
        }
  }

  // The centroid of the skin pixels inside p grown by `margin` px, if any.
  [[nodiscard]] std::optional<point2d> skin_centre(const forearm_placement& p,
                                                   double margin) const {
    const colour_features& f = features_;
    const auto [x0, y0, x1, y1] = placement_box(p, margin, f.roi);
    const auto t = static_cast<float>(options_.features.skin_threshold);
    double sx = 0, sy = 0, n = 0;
    for (index_t y = y0; y <= y1; ++y)
      for (index_t x = x0; x <= x1; ++x)
        if (f.skin(y - f.roi.y, x - f.roi.x) > t &&
            placement_contains(p, static_cast<double>(x), static_cast<double>(y), margin)) {
          sx += static_cast<double>(x);
          sy += static_cast<double>(y);
          n += 1;
        }
    if (n == 0) return std::nullopt;
    return point2d(sx / n, sy / n);
  }

  forearm_tracker_options options_;
  Policies policies_;
  std::array<arm_memory, 2> arms_{};
  std::optional<rect> head_;
  skin_lookup skin_;
  skin_lookup shirt_;                  // the shirt's colours (learn_shirt), for sleeve_elbow
  bool shirt_due_ = false;             // the skin was relearned after the shirt
  std::optional<double> shoulder_dy_;  // shirt_shoulder_height at the last shirt learned
  image_view<const rgb8> view_{};      // the frame being tracked, during track() only
  colour_features features_;
  long long frame_ = 0;
  long long last_skin_update_ = -1000000;
  index_t width_ = -1, height_ = -1;
};

}  // namespace articulate
