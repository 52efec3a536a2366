#pragma once
// Upper-body poses of the people in one colour photograph (thesis ch. 4, with the
// chapter-3 face-initialised skin model and ch. 5's slot for learned part detectors):
//
//  1. faces (FaceSource, optional) and heads from colour (HeadSource): the anchor of the
//     search; heads a face overlaps are replaced by the face's head (Fig. 3.1);
//  2. per person, the appearance models of the image (imgproc/appearance_models.hpp):
//     skin from the head (sec. 3.2.1), clothing from the torso region below it, the
//     background from the image border;
//  3. part costs (PartCosts): eq. 4.8 / 4.11 on those models and eq. 3.4 edges by default;
//  4. the Fig. 4.3 joint-tree model scaled with the head (polar grids of 6 x 20 elbows over
//     90 degrees and 6 x 32 hands over 360 degrees, sec. 4.6; grid spacing, limb widths and
//     sigma scale too), its root at the head's top, and search_tree's top-M (sec. 4.5,
//     M = 10);
//  5. candidates in image pixels, ranked by Psi; left and right swapped for a head seen
//     from behind (little skin in the head), wrists placed from the hands.
// People are ordered by their head score; an image with no head gives no person.

#include <articulate/core/error.hpp>
#include <articulate/core/image.hpp>
#include <articulate/core/joints.hpp>
#include <articulate/detect/colour_head_finder.hpp>
#include <articulate/estimators/image_pose_estimator_options.hpp>
#include <articulate/estimators/image_pose_estimator_policies.hpp>
#include <articulate/estimators/image_pose_estimator_result.hpp>
#include <articulate/imgproc/appearance_models.hpp>
#include <articulate/search/tree_search.hpp>
#include <articulate/search/upper_body_model.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace articulate {

template <face_source FaceSource = no_face_source,
          head_source HeadSource = detect::colour_head_finder,
          part_cost_source PartCosts = colour_region_costs>
class image_pose_estimator {
 public:
  explicit image_pose_estimator(image_pose_estimator_options o = {}, FaceSource faces = {},
                                PartCosts costs = {})
      : o_((o.validate(), o)),
        faces_(std::move(faces)),
        heads_(make_heads(o_)),
        costs_(std::move(costs)) {}
  image_pose_estimator(image_pose_estimator_options o, FaceSource faces, HeadSource heads,
                       PartCosts costs)
      : o_((o.validate(), o)),
        faces_(std::move(faces)),
        heads_(std::move(heads)),
        costs_(std::move(costs)) {}

  [[nodiscard]] const image_pose_estimator_options& options() const noexcept { return o_; }

  /// The people in `img`, most confident first. Throws naming `img` when it is empty or
  /// smaller than min_image_side on a side.
  [[nodiscard]] image_pose_result estimate(image_view<const rgb8> img) const {
    constexpr std::string_view where = "articulate::image_pose_estimator::estimate";
    require_non_empty(img, where, "img");
    require(std::min(img.width(), img.height()) >= o_.min_image_side, where, "img",
            "must be at least " + std::to_string(o_.min_image_side) + " pixels on each side",
            std::to_string(img.width()) + "x" + std::to_string(img.height()));
    image_pose_result result;
    const std::vector<rect> faces = faces_(img);  // step 1
    result.faces_found = faces.size();
    std::vector<detect::head_hypothesis> heads = heads_.refine_with_faces(heads_(img), faces);
    result.heads_found = heads.size();
    if (heads.empty()) return result;
    // Every head hypothesis is searched; a person's confidence is its head score minus
    // psi_weight times its best Psi per unit of limb area (the best head-shaped part cost).
    std::vector<image_person> people;
    for (const auto& head : heads) {
      image_person person = estimate_person(img, head);
      if (!person.candidates.empty()) people.push_back(std::move(person));
    }
    std::stable_sort(
        people.begin(), people.end(),
        [](const image_person& a, const image_person& b) { return a.confidence > b.confidence; });
    for (auto& person : people) {
      if (static_cast<index_t>(result.people.size()) >= o_.max_people) break;
      if (!result.people.empty() &&
          person.confidence < result.people.front().confidence - o_.person_margin)
        break;
      bool overlaps = false;
      for (const auto& kept : result.people)
        if (detect::overlap_of_smaller(kept.head.box, person.head.box) > 0.0) overlaps = true;
      if (!overlaps) result.people.push_back(std::move(person));
    }
    // The most confident person's list also covers the next anchors no other person
    // claimed (round robin: its own best, then each alternative's best, ...), so Rank N
    // survives a wrong first head.
    if (o_.alternative_anchors > 0 && !result.people.empty()) {
      std::vector<const image_person*> lists{&result.people.front()};
      for (const auto& person : people) {
        if (static_cast<index_t>(lists.size()) > o_.alternative_anchors) break;
        bool claimed = false;
        for (const auto& kept : result.people)
          if (kept.head.box.x == person.head.box.x && kept.head.box.y == person.head.box.y &&
              kept.head.box.width == person.head.box.width)
            claimed = true;
        if (!claimed) lists.push_back(&person);
      }
      std::vector<image_pose_candidate> merged;
      for (std::size_t k = 0; merged.size() < static_cast<std::size_t>(o_.top_m); ++k) {
        bool any = false;
        for (const image_person* l : lists)
          if (k < l->candidates.size() && merged.size() < static_cast<std::size_t>(o_.top_m)) {
            merged.push_back(l->candidates[k]);
            any = true;
          }
        if (!any) break;
      }
      result.people.front().candidates = std::move(merged);
    }
    return result;
  }

  /// Steps 2-5 for one head.
  [[nodiscard]] image_person estimate_person(image_view<const rgb8> img,
                                             const detect::head_hypothesis& head) const {
    image_person person;
    person.head = head;
    person.confidence = head.score;
    const double hw = static_cast<double>(head.box.width);
    const appearance_models m = learn_appearance_models(img, head.box, o_.appearance);  // step 2
    const double skin_share = m.head_skin_pixels + m.head_hair_pixels > 0
                                  ? static_cast<double>(m.head_skin_pixels) /
                                        static_cast<double>(m.head_skin_pixels + m.head_hair_pixels)
                                  : 0.0;
    person.facing_camera = head.from_face || skin_share >= o_.facing_skin_share;
    const double scale = hw / o_.reference_head_width;
    // The search runs on the image padded by `pad` pixels (replicated colours, neutral
    // zero costs): a person may reach past the border, and limb rectangles inside the
    // canvas take the prefix sums' fast path.
    const auto pad = static_cast<index_t>(std::ceil(o_.padding * scale));
    const image<rgb8> canvas = pad_replicate(img, pad);
    appearance_models pm = m;
    for (image<float>* c : {&pm.skin, &pm.head, &pm.clothing, &pm.limb}) *c = pad_zero(*c, pad);
    const auto costs = costs_(image_view<const rgb8>(canvas), pm, hw);  // step 3
    // step 4
    search::upper_body_options bo;
    bo.scale = scale;
    bo.grid_step = std::max<index_t>(1, static_cast<index_t>(std::lround(o_.grid_step * scale)));
    const point2i top(head.box.x + head.box.width / 2 + pad, head.box.y + pad);
    const auto model = search::make_upper_body_model(search::root_locations::at(top), bo);
    search::tree_search_options so;
    so.m = o_.top_m;
    so.sigma = o_.sigma_heads * hw;
    const auto r = search::search_tree(model, costs, canvas.cols(), canvas.rows(), so);
    for (const auto& c : r.candidates) {  // step 5
      image_pose_candidate out;
      for (joint j : all_joints) {
        joint target = j;
        if (!person.facing_camera) target = mirrored(j);
        const point2i& p = c.joints[static_cast<std::size_t>(search::upper_body_index(j))];
        out.joints[index_of(target)] = (p - point2i(pad, pad)).cast<double>();
      }
      out.wrist_l =
          wrist(out.joints[index_of(joint::elbow_l)], out.joints[index_of(joint::hand_l)], hw);
      out.wrist_r =
          wrist(out.joints[index_of(joint::elbow_r)], out.joints[index_of(joint::hand_r)], hw);
      out.score = c.score / (scale * scale * reference_limb_area());
      person.candidates.push_back(out);
    }
    if (!person.candidates.empty())
      person.confidence = head.score - o_.psi_weight * person.candidates.front().score;
    return person;
  }

  /// The joint on the other side of the body (itself for the midline joints).
  [[nodiscard]] static constexpr joint mirrored(joint j) noexcept {
    switch (j) {
      case joint::shoulder_l:
        return joint::shoulder_r;
      case joint::shoulder_r:
        return joint::shoulder_l;
      case joint::elbow_l:
        return joint::elbow_r;
      case joint::elbow_r:
        return joint::elbow_l;
      case joint::hand_l:
        return joint::hand_r;
      case joint::hand_r:
        return joint::hand_l;
      default:
        return j;
    }
  }

 private:
  // Sum of the Fig. 4.3 limb rectangles' areas at scale 1 (typical lengths), pixels^2.
  [[nodiscard]] static constexpr double reference_limb_area() noexcept {
    return 60.0 * 40.0 + 160.0 * 80.0 + 2 * 40.0 * 20.0 + 2 * 80.0 * 26.0 + 2 * 70.0 * 20.0;
  }
  [[nodiscard]] static image<rgb8> pad_replicate(image_view<const rgb8> img, index_t pad) {
    image<rgb8> out(img.height() + 2 * pad, img.width() + 2 * pad);
    for (index_t y = 0; y < out.rows(); ++y)
      for (index_t x = 0; x < out.cols(); ++x)
        out(y, x) = img(std::clamp<index_t>(x - pad, 0, img.width() - 1),
                        std::clamp<index_t>(y - pad, 0, img.height() - 1));
    return out;
  }
  [[nodiscard]] static image<float> pad_zero(const image<float>& in, index_t pad) {
    image<float> out = image<float>::Zero(in.rows() + 2 * pad, in.cols() + 2 * pad);
    out.block(pad, pad, in.rows(), in.cols()) = in;
    return out;
  }
  [[nodiscard]] static HeadSource make_heads(const image_pose_estimator_options& o) {
    if constexpr (std::is_constructible_v<HeadSource, detect::colour_head_options>)
      return HeadSource(o.heads);
    else
      return HeadSource{};
  }
  [[nodiscard]] point2d wrist(const point2d& elbow, const point2d& hand, double hw) const {
    const point2d d = elbow - hand;
    const double len = d.norm();
    if (len < 1e-9) return hand;
    const double step = std::min(0.5 * len, o_.wrist_offset_heads * hw);
    return hand + d * (step / len);
  }

  image_pose_estimator_options o_;
  FaceSource faces_;
  HeadSource heads_;
  PartCosts costs_;
};

}  // namespace articulate
