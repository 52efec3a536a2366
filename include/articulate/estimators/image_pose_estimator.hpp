#pragma once
// Upper-body poses of the people in one colour photograph (thesis ch. 4, with the
// chapter-3 face-initialised skin model and ch. 5's slot for learned part detectors):
//
//  1. faces (FaceSource, optional) and heads from colour (HeadSource): the anchor of the
//     search; heads a face overlaps are replaced by the face's head (Fig. 3.1);
//  2. per person, the appearance models of the image (imgproc/appearance_models.hpp):
//     skin from the head (sec. 3.2.1), clothing from the torso region below it, the
//     background from the image border;
//  3. part costs (PartCosts): eq. 4.8 / 4.11 on those models and eq. 3.4 edges by default,
//     plus ch. 5's learned detectors with learned_colour_costs;
//  4. the Fig. 4.3 joint-tree model scaled with the head (polar grids of 6 x 20 elbows over
//     90 degrees and 6 x 32 hands over 360 degrees, sec. 4.6; grid spacing, limb widths and
//     sigma scale too), its root at the head's top, and search_tree's top-M (sec. 4.5,
//     M = 10); a head wider than search_head_width is searched on the image resampled to
//     that head width, on the part of it the model can reach;
//  5. candidates in image pixels, ranked by Psi; left and right swapped for a head seen
//     from behind (little skin in the head), wrists placed from the hands.
// People are ordered by their head score; an image with no head gives no person.

#include <articulate/core/error.hpp>
#include <articulate/core/image.hpp>
#include <articulate/core/joints.hpp>
#include <articulate/detect/colour_head_finder.hpp>
#include <articulate/detect/silhouette_head_finder.hpp>
#include <articulate/estimators/image_pose_estimator_options.hpp>
#include <articulate/estimators/image_pose_estimator_policies.hpp>
#include <articulate/estimators/image_pose_estimator_result.hpp>
#include <articulate/imgproc/appearance_models.hpp>
#include <articulate/search/tree_search.hpp>
#include <articulate/search/upper_body_model.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace articulate {

/// `img` resampled to w x h (w, h >= 1, at most the image's sides) by averaging the source
/// pixels each target pixel covers (rounded to whole source pixels). Throws naming `img`
/// (empty) or `w` / `h` (out of range).
[[nodiscard]] inline image<rgb8> resize_box(image_view<const rgb8> img, index_t w, index_t h) {
  constexpr std::string_view where = "articulate::resize_box";
  require_non_empty(img, where, "img");
  require(w >= 1 && w <= img.width(), where, "w", "must be in [1, image width]", w);
  require(h >= 1 && h <= img.height(), where, "h", "must be in [1, image height]", h);
  image<rgb8> out(h, w);
  auto edges = [](index_t from, index_t to) {
    std::vector<index_t> e(static_cast<std::size_t>(to) + 1);
    for (index_t i = 0; i <= to; ++i) e[static_cast<std::size_t>(i)] = (i * from + to / 2) / to;
    return e;
  };
  const std::vector<index_t> ex = edges(img.width(), w), ey = edges(img.height(), h);
  for (index_t y = 0; y < h; ++y) {
    const index_t y0 = ey[static_cast<std::size_t>(y)],
                  y1 = std::max(y0 + 1, ey[static_cast<std::size_t>(y) + 1]);
    for (index_t x = 0; x < w; ++x) {
      const index_t x0 = ex[static_cast<std::size_t>(x)],
                    x1 = std::max(x0 + 1, ex[static_cast<std::size_t>(x) + 1]);
      std::uint64_t r = 0, g = 0, b = 0;
      for (index_t v = y0; v < y1; ++v)
        for (index_t u = x0; u < x1; ++u) {
          const rgb8 c = img(std::min(u, img.width() - 1), std::min(v, img.height() - 1));
          r += c.r;
          g += c.g;
          b += c.b;
        }
      const auto n = static_cast<std::uint64_t>(y1 - y0) * static_cast<std::uint64_t>(x1 - x0);
      out(y, x) = rgb8{static_cast<std::uint8_t>((r + n / 2) / n),
                       static_cast<std::uint8_t>((g + n / 2) / n),
                       static_cast<std::uint8_t>((b + n / 2) / n)};
    }
  }
  return out;
}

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
  /// The head source (step 1).
  [[nodiscard]] const HeadSource& head_finder() const noexcept { return heads_; }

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
    // More heads than searched_heads: each is first searched coarsely (the image resampled
    // to a prerank_head_width head, one candidate) and the searched_heads most confident
    // are kept, in the order the finder gave them.
    if (static_cast<index_t>(heads.size()) > o_.searched_heads) {
      std::vector<std::pair<double, std::size_t>> order;
      for (std::size_t i = 0; i < heads.size(); ++i) {
        const image_person p =
            estimate_person(img, heads[i], o_.prerank_head_width, 1, o_.prerank_grid_step);
        order.emplace_back(
            p.candidates.empty() ? -std::numeric_limits<double>::infinity() : p.confidence, i);
      }
      std::stable_sort(order.begin(), order.end(),
                       [](const auto& a, const auto& b) { return a.first > b.first; });
      order.resize(static_cast<std::size_t>(o_.searched_heads));
      std::sort(order.begin(), order.end(),
                [](const auto& a, const auto& b) { return a.second < b.second; });
      std::vector<detect::head_hypothesis> kept;
      for (const auto& e : order) kept.push_back(heads[e.second]);
      heads = std::move(kept);
    }
    // Every kept head is searched; a person's confidence is its head score minus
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

  /// Steps 2-5 for one head. A head wider than search_head_width is searched on the image
  /// resampled (box filter) so that it is search_head_width wide, and the joints are
  /// mapped back to `img`'s pixels.
  [[nodiscard]] image_person estimate_person(image_view<const rgb8> img,
                                             const detect::head_hypothesis& head) const {
    return estimate_person(img, head, o_.search_head_width, o_.top_m);
  }

  /// The same with the working head width `search_width` (pixels, >= 1), `m` candidates
  /// (>= 1) and a grid spacing of at least `min_step` working pixels (>= 1) in place of the
  /// options' search_head_width, top_m and 1. Throws naming `search_width`, `m` or
  /// `min_step` when out of range.
  [[nodiscard]] image_person estimate_person(image_view<const rgb8> img,
                                             const detect::head_hypothesis& head,
                                             double search_width, index_t m,
                                             index_t min_step = 1) const {
    constexpr std::string_view where = "articulate::image_pose_estimator::estimate_person";
    require(std::isfinite(search_width) && search_width >= 1, where, "search_width",
            "must be finite and >= 1", search_width);
    require(m >= 1 && m <= 255, where, "m", "must be in [1, 255]", m);
    require(min_step >= 1 && min_step <= 64, where, "min_step", "must be in [1, 64]", min_step);
    const auto hw = static_cast<double>(head.box.width);
    if (hw <= search_width) return estimate_person_at(img, head, m, min_step);
    const double f = search_width / hw;
    const index_t w = std::max<index_t>(
        o_.min_image_side, static_cast<index_t>(std::lround(static_cast<double>(img.width()) * f)));
    const index_t h =
        std::max<index_t>(o_.min_image_side,
                          static_cast<index_t>(std::lround(static_cast<double>(img.height()) * f)));
    const double fx = static_cast<double>(w) / static_cast<double>(img.width());
    const double fy = static_cast<double>(h) / static_cast<double>(img.height());
    const image<rgb8> small = resize_box(img, w, h);
    detect::head_hypothesis sh = head;
    sh.box.x = static_cast<index_t>(std::lround(static_cast<double>(head.box.x) * fx));
    sh.box.y = static_cast<index_t>(std::lround(static_cast<double>(head.box.y) * fy));
    sh.box.width = std::max<index_t>(1, static_cast<index_t>(std::lround(hw * fx)));
    sh.box.height = std::max<index_t>(
        1, static_cast<index_t>(std::lround(static_cast<double>(head.box.height) * fy)));
    image_person person = estimate_person_at(image_view<const rgb8>(small), sh, m, min_step);
    person.head = head;
    auto back = [&](point2d& p) {
      p = point2d((p.x() + 0.5) / fx - 0.5, (p.y() + 0.5) / fy - 0.5);
    };
    for (auto& c : person.candidates) {
      for (auto& p : c.joints) back(p);
      back(c.wrist_l);
      back(c.wrist_r);
    }
    return person;
  }

  /// Steps 2-5 for one head, at the image's own resolution, top_m candidates.
  [[nodiscard]] image_person estimate_person_at(image_view<const rgb8> img,
                                                const detect::head_hypothesis& head) const {
    return estimate_person_at(img, head, o_.top_m);
  }

  /// Steps 2-5 for one head, at the image's own resolution, `count` candidates (>= 1) on a
  /// grid of at least `min_step` pixels (>= 1).
  [[nodiscard]] image_person estimate_person_at(image_view<const rgb8> img,
                                                const detect::head_hypothesis& head, index_t count,
                                                index_t min_step = 1) const {
    constexpr std::string_view where = "articulate::image_pose_estimator::estimate_person_at";
    require(count >= 1 && count <= 255, where, "count", "must be in [1, 255]", count);
    require(min_step >= 1 && min_step <= 64, where, "min_step", "must be in [1, 64]", min_step);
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
    // step 4: the model (cached per scale; only the root differs between heads)
    const auto step =
        std::max<index_t>(min_step, static_cast<index_t>(std::lround(o_.grid_step * scale)));
    search::tree_model model = model_for(scale, step);
    // The search runs on the image padded by `pad` pixels (replicated colours, neutral
    // zero costs): a person may reach past the border, and limb rectangles inside the
    // canvas take the prefix sums' fast path. Only the part of the padded image the model
    // can reach from this head (every joint's reachable box, widened by crop_margin limb
    // widths for the rectangles about the limbs) is built: the rest cannot change a score.
    const auto pad = static_cast<index_t>(std::ceil(o_.padding * scale));
    const point2i top(head.box.x + head.box.width / 2, head.box.y);
    const rect region = search_region(model, top, pad, img.width(), img.height());
    const image<rgb8> canvas = crop_replicate(img, region);
    appearance_models pm = m;
    for (image<float>* c : {&pm.skin, &pm.head, &pm.clothing, &pm.limb}) *c = crop_zero(*c, region);
    const auto costs = costs_(image_view<const rgb8>(canvas), pm, hw);  // step 3
    model.root = search::root_locations::at(top - point2i(region.x, region.y));
    search::tree_search_options so;
    so.m = count;
    so.sigma = o_.sigma_heads * hw;
    const auto r = search::search_tree(model, costs, canvas.cols(), canvas.rows(), so);
    for (const auto& c : r.candidates) {  // step 5
      image_pose_candidate out;
      for (joint j : all_joints) {
        joint target = j;
        if (!person.facing_camera) target = mirrored(j);
        const point2i& p = c.joints[static_cast<std::size_t>(search::upper_body_index(j))];
        out.joints[index_of(target)] = (p + point2i(region.x, region.y)).cast<double>();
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
  // Sum of the Fig. 4.3 limb rectangles' areas at scale 1 (typical lengths), pixels^2:
  // upper_body_limb_area over the limbs.
  [[nodiscard]] static constexpr double reference_limb_area() noexcept {
    double a = 0.0;
    for (const joint j : all_joints) a += upper_body_limb_area(j);
    return a;
  }
  // The image's pixels over `r` (which may reach past the image), border colours replicated.
  [[nodiscard]] static image<rgb8> crop_replicate(image_view<const rgb8> img, const rect& r) {
    image<rgb8> out(r.height, r.width);
    for (index_t y = 0; y < out.rows(); ++y)
      for (index_t x = 0; x < out.cols(); ++x)
        out(y, x) = img(std::clamp<index_t>(r.x + x, 0, img.width() - 1),
                        std::clamp<index_t>(r.y + y, 0, img.height() - 1));
    return out;
  }
  // A cost image over `r`, zero (neutral) outside the image.
  [[nodiscard]] static image<float> crop_zero(const image<float>& in, const rect& r) {
    image<float> out = image<float>::Zero(r.height, r.width);
    const index_t x0 = std::max<index_t>(r.x, 0), y0 = std::max<index_t>(r.y, 0);
    const index_t x1 = std::min<index_t>(r.x + r.width, in.cols()),
                  y1 = std::min<index_t>(r.y + r.height, in.rows());
    if (x1 > x0 && y1 > y0)
      out.block(y0 - r.y, x0 - r.x, y1 - y0, x1 - x0) = in.block(y0, x0, y1 - y0, x1 - x0);
    return out;
  }
  // The padded image's part a search rooted at `top` can touch: the box of every joint's
  // reachable positions (parents' boxes plus their offsets' extent) widened by
  // crop_margin times the widest limb, clipped to the image padded by `pad`.
  [[nodiscard]] rect search_region(const search::tree_model& model, const point2i& top, index_t pad,
                                   index_t width, index_t height) const {
    const index_t n = model.tree.size();
    std::vector<std::array<index_t, 4>> box(static_cast<std::size_t>(n), {0, 0, 0, 0});
    std::array<index_t, 4> all{0, 0, 0, 0};
    float widest = 1.0f;
    for (index_t j : model.tree.pre_order()) {
      if (j == model.tree.root()) continue;
      const auto& parent = box[static_cast<std::size_t>(model.tree.parent(j))];
      const auto& l = model.limbs[static_cast<std::size_t>(j)];
      std::array<index_t, 4> b{
          std::numeric_limits<index_t>::max(), std::numeric_limits<index_t>::max(),
          std::numeric_limits<index_t>::min(), std::numeric_limits<index_t>::min()};
      for (const auto& o : l.offsets) {
        b[0] = std::min(b[0], parent[0] + o.x());
        b[1] = std::min(b[1], parent[1] + o.y());
        b[2] = std::max(b[2], parent[2] + o.x());
        b[3] = std::max(b[3], parent[3] + o.y());
      }
      box[static_cast<std::size_t>(j)] = b;
      all = {std::min(all[0], b[0]), std::min(all[1], b[1]), std::max(all[2], b[2]),
             std::max(all[3], b[3])};
      widest = std::max(widest, l.width);
    }
    const auto margin =
        static_cast<index_t>(std::ceil(o_.crop_margin * static_cast<double>(widest))) + 2;
    const index_t x0 = std::max(-pad, top.x() + all[0] - margin),
                  y0 = std::max(-pad, top.y() + all[1] - margin);
    const index_t x1 = std::min(width + pad, top.x() + all[2] + margin + 1),
                  y1 = std::min(height + pad, top.y() + all[3] + margin + 1);
    return rect{x0, y0, std::max<index_t>(1, x1 - x0), std::max<index_t>(1, y1 - y0)};
  }
  // The Fig. 4.3 model at `scale` with grid spacing `step` (root at the origin), made once
  // per (scale, step) and shared by the heads and images of that size (its limb templates
  // with it).
  [[nodiscard]] search::tree_model model_for(double scale, index_t step) const {
    const std::lock_guard<std::mutex> lock(models_->mutex);
    for (const auto& e : models_->entries)
      if (e.scale == scale && e.step == step) return e.model;
    search::upper_body_options bo;
    bo.scale = scale;
    bo.grid_step = step;
    auto model = search::make_upper_body_model(search::root_locations::at(point2i(0, 0)), bo);
    if (models_->entries.size() >= 16) models_->entries.erase(models_->entries.begin());
    models_->entries.push_back({scale, step, model});
    return model;
  }
  struct model_cache {
    struct entry {
      double scale;
      index_t step;
      search::tree_model model;
    };
    std::mutex mutex;
    std::vector<entry> entries;
  };
  [[nodiscard]] static HeadSource make_heads(const image_pose_estimator_options& o) {
    if constexpr (std::is_constructible_v<HeadSource, detect::silhouette_head_options>) {
      detect::silhouette_head_options s = o.silhouette;
      s.colour = o.heads;
      return HeadSource(s);
    } else if constexpr (std::is_constructible_v<HeadSource, detect::colour_head_options>)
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
  std::shared_ptr<model_cache> models_ = std::make_shared<model_cache>();
};

}  // namespace articulate
