#pragma once
// The chapter-4 sequence estimator (thesis sec. 4.7): carries the top-M candidates from
// frame to frame. Per frame:
//  1. the head (the head source, or the caller's box);
//  2. the part costs of the frame (eq. 4.8, per-pixel images of the policy);
//  3. without candidates, or when the head source's box lies away from the best candidate's
//     top_head, a full search of the Fig. 4.3 model rooted at the head (sec. 4.8: "in the
//     first frame a full search with the topHead joint positioned on the head");
//  4. otherwise search::search_sequence_frame: windows W about the M previous candidates
//     (4.7.1), the motion mask F_n of eq. 4.10 from frames n, n-1 and n-L with P_limb
//     admission (4.7.2), and the partial update (4.7.3: root, top_head, lower_neck, pelvis
//     first).
// The model's scale follows the head box (head_height_at_unit_scale).

#include <articulate/core/error.hpp>
#include <articulate/core/image.hpp>
#include <articulate/estimators/tree_sequence_estimator_options.hpp>
#include <articulate/estimators/tree_sequence_estimator_policies.hpp>
#include <articulate/estimators/tree_sequence_estimator_result.hpp>
#include <articulate/imgproc/motion_mask.hpp>
#include <articulate/search/part_detectors.hpp>
#include <articulate/search/sequence_search.hpp>
#include <articulate/search/tree_search.hpp>
#include <articulate/search/upper_body_model.hpp>

#include <chrono>
#include <cmath>
#include <deque>
#include <optional>

namespace articulate {

template <class Policies = tree_sequence_policies<>>
class tree_sequence_estimator {
 public:
  explicit tree_sequence_estimator(const tree_sequence_estimator_options& options = {})
      : tree_sequence_estimator(options, Policies((options.validate(), options))) {}
  tree_sequence_estimator(const tree_sequence_estimator_options& options, Policies policies)
      : options_((options.validate(), options)), policies_(std::move(policies)) {}

  [[nodiscard]] const tree_sequence_estimator_options& options() const noexcept { return options_; }
  [[nodiscard]] Policies& policies() noexcept { return policies_; }

  /// One frame, the head from the head source. Throws naming 'frame' when it is empty or
  /// its size differs from the previous frames'.
  template <image_like Frame>
  tree_sequence_result track(const Frame& frame) {
    return track_impl(as_const_view(frame), std::nullopt);
  }
  /// One frame with the caller's head box.
  template <image_like Frame>
  tree_sequence_result track(const Frame& frame, const rect& head) {
    return track_impl(as_const_view(frame), head);
  }

 private:
  tree_sequence_result track_impl(image_view<const rgb8> frame, std::optional<rect> given) {
    constexpr std::string_view where = "articulate::tree_sequence_estimator::track";
    require_non_empty(frame, where, "frame");
    if (!history_.empty())
      require(frame.width() == history_.front().cols() && frame.height() == history_.front().rows(),
              where, "frame", "must have the size of the previous frames",
              std::to_string(frame.width()) + "x" + std::to_string(frame.height()));
    const auto t0 = std::chrono::steady_clock::now();
    tree_sequence_result out;
    std::optional<rect> head = given;
    if (!head) head = policies_.head(frame, head_);
    if (head && intersect(*head, frame.bounds()).empty()) head.reset();
    if (head) head_ = head;
    out.head = head_;
    // The frame history for eq. 4.10 (n-1 ... n-L).
    image<rgb8> copy(frame.height(), frame.width());
    for (index_t y = 0; y < frame.height(); ++y)
      std::copy_n(frame.row(y), frame.width(), copy.data() + y * frame.width());
    if (!head_) {
      push(std::move(copy));
      out.elapsed_ms = elapsed(t0);
      return out;
    }
    const double scale = static_cast<double>(head_->height) / options_.head_height_at_unit_scale;
    if (!model_ || std::abs(scale - scale_) > 0.15 * scale_) {  // a new model when the size changes
      search::upper_body_options uo;
      uo.scale = scale;
      model_ = search::make_upper_body_model(search::root_locations::at(anchor()), uo);
      scale_ = scale;
      previous_.clear();
    }
    policies_.costs(frame, *head_, skin_cost_, shirt_cost_);
    const search::rectangle_colour_cost skin_d(view(skin_cost_)), shirt_d(view(shirt_cost_)),
        zero_d(view(zero(frame)));
    search::per_edge_part_costs<search::rectangle_colour_cost> costs{
        std::vector<search::rectangle_colour_cost>(static_cast<std::size_t>(model_->tree.size()),
                                                   zero_d)};
    const auto set = [&](joint j, const search::rectangle_colour_cost& c) {
      costs.costs[static_cast<std::size_t>(search::upper_body_index(j))] = c;
    };
    set(joint::lower_neck, skin_d);
    for (joint j :
         {joint::pelvis, joint::shoulder_l, joint::shoulder_r, joint::elbow_l, joint::elbow_r})
      set(j, shirt_d);
    for (joint j : {joint::hand_l, joint::hand_r}) set(j, skin_d);

    bool reanchor = previous_.empty();
    if (!reanchor && head && !given.has_value()) {
      const auto& top =
          previous_.front()
              .joints[static_cast<std::size_t>(search::upper_body_index(joint::top_head))];
      const point2i a = anchor();
      reanchor = std::hypot(double(top.x() - a.x()), double(top.y() - a.y())) >
                 options_.reanchor_distance * static_cast<double>(head_->height);
    }
    search::tree_search_result r;
    if (reanchor) {
      model_->root = search::root_locations::at(anchor());
      r = search::search_tree(*model_, costs, frame.width(), frame.height(),
                              options_.sequence.search);
      out.status = tree_sequence_status::anchored;
    } else {
      search::sequence_options so = options_.sequence;
      if (options_.partial_update)
        so.first_stage = {0, search::upper_body_index(joint::top_head),
                          search::upper_body_index(joint::lower_neck),
                          search::upper_body_index(joint::pelvis)};
      image_view<const std::uint8_t> mask_view;
      if (options_.motion_mask && history_.size() >= static_cast<std::size_t>(options_.lag)) {
        mask_.resize(frame.height(), frame.width());
        motion_mask(frame, view(history_.back()),
                    view(history_[history_.size() - static_cast<std::size_t>(options_.lag)]),
                    options_.motion_threshold, view(mask_));
        mask_view = view(mask_);
      }
      r = search::search_sequence_frame(*model_, costs, frame.width(), frame.height(), previous_,
                                        mask_view, so);
      out.status = tree_sequence_status::tracked;
    }
    if (r.status != search::tree_search_status::ok) {
      out.status = tree_sequence_status::no_candidate;
      previous_.clear();
    } else {
      previous_ = r.candidates;
    }
    out.candidates = r.candidates;
    out.psi_evals = r.psi_evals;
    push(std::move(copy));
    out.elapsed_ms = elapsed(t0);
    return out;
  }

  [[nodiscard]] point2i anchor() const { return point2i(head_->x + head_->width / 2, head_->y); }
  const image<float>& zero(image_view<const rgb8> frame) {
    if (zero_.rows() != frame.height() || zero_.cols() != frame.width())
      zero_ = image<float>::Zero(frame.height(), frame.width());
    return zero_;
  }
  void push(image<rgb8> f) {
    history_.push_back(std::move(f));
    while (history_.size() > static_cast<std::size_t>(options_.lag)) history_.pop_front();
  }
  static double elapsed(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }

  tree_sequence_estimator_options options_;
  Policies policies_;
  std::optional<search::tree_model> model_;
  double scale_ = 0;
  std::optional<rect> head_;
  std::vector<search::tree_candidate> previous_;
  std::deque<image<rgb8>> history_;
  image<float> skin_cost_, shirt_cost_, zero_;
  image<std::uint8_t> mask_;
};

}  // namespace articulate
