// Trains the learned part detectors of thesis ch. 5 for the colour-photograph estimator and
// writes them as text (common/part_detector_text.hpp).
//   train_detectors --output FILE [--scenes N] [--test N] [--seed S] [--iterations I]
//                   [--rounds R] [--positions P] [--quiet]
// Training material is generated: colour scenes (sim/) of random subjects (population
// model) in random rooms with posters, random shirt colours (plain or striped, short or
// long sleeves), skin tones, hair colours, lighting, distance (head 18-34 px wide at
// 320x240) and poses from the simulator's motions at random times. Each scene is resampled
// so that its head is the estimator's search_head_width wide, the scale the detectors are
// applied at. Training is part-based (sec. 5.5.1: one unit per limb: head, torso, the two
// shoulders, the two upper arms) with real AdaBoost on the model-based feature pool of
// sec. 5.6.1 and the bootstrapping of Fig. 5.2: the estimator's own top-20 search on each
// scene (its head given by the truth) supplies the candidates, the second iteration with
// the first iteration's detectors in the search. The forearms keep their colour costs (a
// learned forearm cost is scored at every elbow pixel and hand offset: too slow).
// --test N generated scenes (other seeds) are then estimated with and without the
// detectors and the arm joints' PCK@0.2 at Rank 1 and Rank 10 is printed.
#include <articulate/core/random.hpp>
#include <articulate/detect/silhouette_head_finder.hpp>
#include <articulate/estimators/image_pose_estimator.hpp>
#include <articulate/learn/bootstrap.hpp>
#include <articulate/sim/colour_camera.hpp>
#include <articulate/sim/generator.hpp>
#include <articulate/sim/population.hpp>

#include "common/cli.hpp"
#include "common/part_detector_text.hpp"
#include "common/progress.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <iostream>
#include <numbers>
#include <string>
#include <vector>

using namespace articulate;

namespace {

constexpr const char* help =
    "train_detectors --output FILE [--scenes N] [--test N] [--seed S] [--iterations I]\n"
    "                [--rounds R] [--positions P] [--quiet]\n"
    "train_detectors --find-heads N [--heads colour|silhouette] [--crop MARGIN] [--seed S]\n"
    "                [--quiet]\n"
    "Trains the ch. 5 part detectors (real AdaBoost, bootstrapped with the search) on\n"
    "generated colour scenes and writes them as text.\n"
    "  --output      model file to write\n"
    "  --scenes      generated training scenes (default 60, range 4-5000)\n"
    "  --test        generated test scenes, estimated with and without the detectors\n"
    "                (default 20, range 0-5000)\n"
    "  --find-heads  instead of training: N held-out generated scenes (every second one\n"
    "                seen from behind) through the whole estimator, heads found (--heads);\n"
    "                prints the true head's recall among the finder's hypotheses, the neck\n"
    "                found at Rank 1, the arm PCK@0.2 at Rank 1 and 10 and the head\n"
    "                width found per unit of model scale (the training options are an\n"
    "                error with it)\n"
    "  --heads       the head source of --find-heads: colour (detect::colour_head_finder,\n"
    "                the estimator's default) or silhouette (detect::silhouette_head_finder)\n"
    "  --crop        --find-heads on each scene cut to its joints' extent widened by this\n"
    "                share of it on each side, as photographs cropped about their person\n"
    "                (default 0: the whole scene; range 0-2)\n"
    "  --seed        seed of the scenes (default 1)\n"
    "  --iterations  bootstrapping iterations of Fig. 5.2 (default 2, range 1-5)\n"
    "  --rounds      boosting rounds per limb, at most this many features (default 40,\n"
    "                range 1-200)\n"
    "  --positions   random feature positions per limb (default 60, range 1-1000)\n"
    "  --quiet       no progress bar\n";

using estimator_t =
    image_pose_estimator<no_face_source, detect::colour_head_finder, learned_colour_costs>;

// One generated scene: the image, its head box and the truth in model joint order.
struct scene_sample {
  image<rgb8> rgb;
  detect::head_hypothesis head;
  std::vector<point2d> truth;  // model joint indices (0 = the root: the head box's top centre)
};

Eigen::Vector3d random_colour(random_engine& g, double lo, double hi) {
  const double r = uniform(g, lo, hi);
  const double gr = uniform(g, lo, hi);
  const double b = uniform(g, lo, hi);
  return {r, gr, b};
}

// A scene of the training or test stream; `back` paints the head hair-coloured (the
// simulator's heads face the camera: a head seen from behind shows hair only) and labels
// the joints as a person seen from behind (the subject's left on the image's left).
scene_sample make_scene(std::uint64_t seed, std::uint64_t index, bool back = false) {
  random_engine g = make_stream(seed, index);
  const sim::subject_shape shape = sim::random_subject(g);
  constexpr std::array<sim::motion_kind, 6> kinds = {
      sim::motion_kind::two_arm,   sim::motion_kind::single_arm_profile,
      sim::motion_kind::body_arm,  sim::motion_kind::single_arm_pointing,
      sim::motion_kind::side_lean, sim::motion_kind::throw_object};
  sim::motion_options mo;
  mo.kind = kinds[uniform_index(g, kinds.size())];
  mo.pace = uniform01(g) < 0.5 ? sim::motion_pace::slow : sim::motion_pace::fast;
  mo.distance = uniform(g, 1.9, 3.4);
  mo.lateral = uniform(g, -0.3, 0.3);
  mo.left_arm = uniform01(g) < 0.5;
  sim::room_options ro;
  ro.posters = static_cast<int>(uniform_index(g, 24));
  const bool long_sleeves = uniform01(g) < 0.4;
  const sim::motion m(mo, shape, g);
  const sim::room r = sim::make_room(ro, g);
  const sim::scene_generator gen(shape, m, r, long_sleeves);
  const double t = uniform(g, 0.2, 5.0);

  sim::appearance a;
  a.long_sleeves = long_sleeves;
  a.striped_shirt = uniform01(g) < 0.3;
  a.shirt = random_colour(g, 0.05, 0.8);
  const double tone = uniform01(g);
  a.skin = Eigen::Vector3d(0.35 + 0.5 * tone, 0.22 + 0.36 * tone, 0.15 + 0.32 * tone);
  const double hair = uniform(g, 0.03, 0.35);
  a.hair = Eigen::Vector3d(hair, 0.7 * hair, 0.5 * hair);
  a.trousers = random_colour(g, 0.05, 0.5);
  a.facial_features = uniform01(g) < 0.5;
  sim::illumination light;
  light.gain = uniform(g, 0.7, 1.2);
  light.direction = Eigen::Vector3d(uniform(g, -0.6, 0.6), 0.6, 0.7);
  sim::colour_options co;  // 320x240, 55 degrees
  const auto truth3 = sim::project_joints(co.camera(), gen.joints_at(t));
  random_engine g_back = g;  // the same noise for the hair-headed rendering
  const auto rgb = sim::render_colour(co, gen.scene_at(t), a, light, g);

  scene_sample s;
  s.rgb = image<rgb8>(rgb.rows(), rgb.cols());
  for (index_t k = 0; k < rgb.size(); ++k)
    s.rgb.data()[k] = rgb8{rgb.data()[k].r, rgb.data()[k].g, rgb.data()[k].b};
  auto at = [&](joint j) {
    const auto& p = truth3[index_of(j)];
    return point2d(p.x(), p.y());
  };
  // The head box the model expects: its top at top_head, as wide as the Fig. 4.3 model's
  // top_head -> lower_neck distance says (about 60 px for a 36 px head).
  const point2d top = at(joint::top_head), neck = at(joint::lower_neck);
  const double hw = std::max(8.0, (neck - top).norm() * 36.0 / 60.0);
  s.head.box =
      rect{static_cast<index_t>(std::lround(top.x() - hw / 2)),
           static_cast<index_t>(std::lround(top.y())), static_cast<index_t>(std::lround(hw)),
           static_cast<index_t>(std::lround(1.25 * hw))};
  s.head.score = 1.0;
  s.truth.assign(joint_count + 1, point2d::Zero());
  s.truth[0] = point2d(static_cast<double>(s.head.box.x + s.head.box.width / 2),
                       static_cast<double>(s.head.box.y));
  for (joint j : all_joints)
    s.truth[static_cast<std::size_t>(search::upper_body_index(j))] =
        at(back ? estimator_t::mirrored(j) : j);
  if (back) {
    // The head's pixels (above 0.85 of the way to the neck, within 0.75 head widths of the
    // head's axis) from a rendering whose skin is the hair colour.
    sim::appearance hair_head = a;
    hair_head.skin = a.hair;
    const auto hair_rgb = sim::render_colour(co, gen.scene_at(t), hair_head, light, g_back);
    for (index_t y = 0; y < rgb.rows(); ++y)
      for (index_t x = 0; x < rgb.cols(); ++x) {
        const double v = (static_cast<double>(y) - top.y()) / std::max(1.0, neck.y() - top.y());
        if (v < -0.3 || v > 0.85 || std::abs(static_cast<double>(x) - top.x()) > 0.75 * hw)
          continue;
        const auto& c = hair_rgb(y, x);
        s.rgb(y, x) = rgb8{c.r, c.g, c.b};
      }
  }
  return s;
}

// The scene cut to its joints' extent (every model joint, the top of the head included)
// widened by `margin` times that extent on each side and clipped to the image, as the
// annotated photographs are cropped about their person; the head box and the truth move
// with it. The crop is at least 16 px on a side.
scene_sample crop_scene(scene_sample s, double margin) {
  double x0 = s.truth[1].x(), x1 = x0, y0 = s.truth[1].y(), y1 = y0;
  for (std::size_t k = 1; k < s.truth.size(); ++k) {
    x0 = std::min(x0, s.truth[k].x());
    x1 = std::max(x1, s.truth[k].x());
    y0 = std::min(y0, s.truth[k].y());
    y1 = std::max(y1, s.truth[k].y());
  }
  const double mx = margin * (x1 - x0), my = margin * (y1 - y0);
  const index_t w = s.rgb.cols(), h = s.rgb.rows();
  index_t cx0 = std::clamp<index_t>(static_cast<index_t>(std::floor(x0 - mx)), 0, w - 1);
  index_t cy0 = std::clamp<index_t>(static_cast<index_t>(std::floor(y0 - my)), 0, h - 1);
  index_t cx1 = std::clamp<index_t>(static_cast<index_t>(std::ceil(x1 + mx)) + 1, 1, w);
  index_t cy1 = std::clamp<index_t>(static_cast<index_t>(std::ceil(y1 + my)) + 1, 1, h);
  if (cx1 - cx0 < 16) {
    cx0 = std::max<index_t>(0, std::min(cx0, w - 16));
    cx1 = std::min<index_t>(w, cx0 + 16);
  }
  if (cy1 - cy0 < 16) {
    cy0 = std::max<index_t>(0, std::min(cy0, h - 16));
    cy1 = std::min<index_t>(h, cy0 + 16);
  }
  image<rgb8> cut = s.rgb.block(cy0, cx0, cy1 - cy0, cx1 - cx0);
  s.rgb = std::move(cut);
  s.head.box.x -= cx0;
  s.head.box.y -= cy0;
  for (auto& p : s.truth) p -= point2d(static_cast<double>(cx0), static_cast<double>(cy0));
  return s;
}

// The factor that takes the scene to the estimator's working resolution (as
// image_pose_estimator::estimate_person does), and the image at it.
struct working {
  double fx = 1, fy = 1;
  image<rgb8> small;
  detect::head_hypothesis head;
};
working to_working(const scene_sample& s, double head_width) {
  working w;
  const auto hw = static_cast<double>(s.head.box.width);
  const double f = std::min(1.0, head_width / hw);
  const auto cols = static_cast<index_t>(std::lround(static_cast<double>(s.rgb.cols()) * f));
  const auto rows = static_cast<index_t>(std::lround(static_cast<double>(s.rgb.rows()) * f));
  w.fx = static_cast<double>(cols) / static_cast<double>(s.rgb.cols());
  w.fy = static_cast<double>(rows) / static_cast<double>(s.rgb.rows());
  w.small = f < 1.0 ? resize_box(s.rgb, cols, rows) : s.rgb;
  w.head = s.head;
  w.head.box.x = static_cast<index_t>(std::lround(static_cast<double>(s.head.box.x) * w.fx));
  w.head.box.y = static_cast<index_t>(std::lround(static_cast<double>(s.head.box.y) * w.fy));
  w.head.box.width = std::max<index_t>(1, static_cast<index_t>(std::lround(hw * w.fx)));
  w.head.box.height = std::max<index_t>(
      1, static_cast<index_t>(std::lround(static_cast<double>(s.head.box.height) * w.fy)));
  return w;
}

point2d to_small(const working& w, const point2d& p) {
  return {(p.x() + 0.5) * w.fx - 0.5, (p.y() + 0.5) * w.fy - 0.5};
}

// A candidate of the estimator as model-ordered joints (undoing the facing swap).
std::vector<point2d> model_joints(const image_person& person, const image_pose_candidate& c,
                                  const point2d& root) {
  std::vector<point2d> out(joint_count + 1, root);
  for (joint j : all_joints) {
    const joint source = person.facing_camera ? j : estimator_t::mirrored(j);
    out[static_cast<std::size_t>(search::upper_body_index(j))] = c.joints[index_of(source)];
  }
  return out;
}

// Arm joints (shoulders, elbows, hand centres) within 0.2 torso of the truth, the torso
// being the neck-pelvis distance.
double arm_hits(const std::vector<point2d>& est, const std::vector<point2d>& truth) {
  const double torso =
      (truth[static_cast<std::size_t>(search::upper_body_index(joint::lower_neck))] -
       truth[static_cast<std::size_t>(search::upper_body_index(joint::pelvis))])
          .norm();
  int hits = 0;
  for (joint j : {joint::shoulder_l, joint::shoulder_r, joint::elbow_l, joint::elbow_r,
                  joint::hand_l, joint::hand_r}) {
    const auto k = static_cast<std::size_t>(search::upper_body_index(j));
    if ((est[k] - truth[k]).norm() <= 0.2 * torso) ++hits;
  }
  return hits;
}

// A head hypothesis matches the true head box when its centre is within half the true
// width of the true centre and its width within a factor 1.5 of the true width.
bool head_matches(const rect& found, const rect& truth) {
  const double tw = static_cast<double>(truth.width);
  const double dx = (static_cast<double>(found.x) + 0.5 * static_cast<double>(found.width)) -
                    (static_cast<double>(truth.x) + 0.5 * tw);
  const double dy = (static_cast<double>(found.y) + 0.5 * static_cast<double>(found.height)) -
                    (static_cast<double>(truth.y) + 0.5 * static_cast<double>(truth.height));
  const double ratio = static_cast<double>(found.width) / std::max(1.0, tw);
  return std::hypot(dx, dy) <= 0.5 * tw && ratio >= 1 / 1.5 && ratio <= 1.5;
}

// --find-heads N: N held-out generated scenes (every second one seen from behind) through
// the whole estimator (the head source HeadSource, colour costs, default options): the share of
// scenes whose true head is among the head source's first 1, 3 and 8 hypotheses, the share of
// scenes whose first person's Rank-1 neck is within 0.2 torso of the truth, and the arm
// joints' PCK@0.2 of the first person at Rank 1 and Rank 10, and the median width of the
// head found per unit of the person's model scale (the calibration of the estimator's
// reference_head_width). With `crop` > 0 each scene is cut about its person (crop_scene).
template <class HeadSource>
int find_heads(std::size_t n, std::uint64_t seed, double crop, bool quiet) {
  const image_pose_estimator<no_face_source, HeadSource> est;  // default options, colour costs
  const auto& finder = est.head_finder();
  constexpr std::array<std::size_t, 3> recall_ranks{1, 3, 8};
  std::array<double, 3> recall{0.0, 0.0, 0.0};
  std::array<double, 2> hits{0.0, 0.0}, back_hits{0.0, 0.0};
  double necks = 0, back_necks = 0, seconds = 0, cols = 0, rows = 0;
  std::vector<double> width_by_arms, width_by_torso;
  const io::progress_bar bar(n, quiet);
  for (std::size_t k = 0; k < n; ++k) {
    const bool back = k % 2 == 1;
    const scene_sample s = crop > 0 ? crop_scene(make_scene(seed + 104729, k, back), crop)
                                    : make_scene(seed + 104729, k, back);
    const auto at = [&](joint j) {
      return s.truth[static_cast<std::size_t>(search::upper_body_index(j))];
    };
    const double torso = (at(joint::lower_neck) - at(joint::pelvis)).norm();
    cols += static_cast<double>(s.rgb.cols());
    rows += static_cast<double>(s.rgb.rows());
    // Head recall over the list the estimator searches (no faces here): the first
    // hypothesis that matches the true head (centre within half a true head width, width
    // within a factor 1.5).
    const std::vector<detect::head_hypothesis> found = finder.refine_with_faces(finder(s.rgb), {});
    for (std::size_t i = 0; i < found.size(); ++i)
      if (head_matches(found[i].box, s.head.box)) {
        for (std::size_t q = 0; q < recall.size(); ++q)
          if (i < recall_ranks[q]) recall[q] += 1;
        break;
      }
    // The scale calibration: the first hypothesis whose top centre (the model's root) is
    // within half a true head width of the true head's (any width), its width per unit of
    // the person's model scale, the scale being the person's upper arms over the Fig. 4.3
    // model's typical 80 px (and its neck-pelvis over the model's typical 160 px).
    for (const auto& f : found) {
      const double tw = static_cast<double>(s.head.box.width);
      const double dx = (static_cast<double>(f.box.x) + 0.5 * static_cast<double>(f.box.width)) -
                        (static_cast<double>(s.head.box.x) + 0.5 * tw);
      const auto dy = static_cast<double>(f.box.y - s.head.box.y);
      if (std::hypot(dx, dy) > 0.5 * tw) continue;
      const double upper_arms = 0.5 * ((at(joint::shoulder_l) - at(joint::elbow_l)).norm() +
                                       (at(joint::shoulder_r) - at(joint::elbow_r)).norm());
      const auto fw = static_cast<double>(f.box.width);
      if (upper_arms > 0) width_by_arms.push_back(fw * 80.0 / upper_arms);
      if (torso > 0) width_by_torso.push_back(fw * 160.0 / torso);
      break;
    }
    const auto start = std::chrono::steady_clock::now();
    const image_pose_result r = est.estimate(s.rgb);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    double first = 0, best = 0, neck = 0;
    if (!r.people.empty()) {
      const auto& cands = r.people.front().candidates;
      for (std::size_t c = 0; c < cands.size() && c < 10; ++c) {
        double h = 0;
        for (joint j : {joint::shoulder_l, joint::shoulder_r, joint::elbow_l, joint::elbow_r,
                        joint::hand_l, joint::hand_r})
          if ((cands[c].joints[index_of(j)] - at(j)).norm() <= 0.2 * torso) h += 1;
        if (c == 0) {
          first = h;
          neck = (cands[c].joints[index_of(joint::lower_neck)] - at(joint::lower_neck)).norm() <=
                         0.2 * torso
                     ? 1
                     : 0;
        }
        best = std::max(best, h);
      }
    }
    hits[0] += first;
    hits[1] += best;
    necks += neck;
    if (back) {
      back_hits[0] += first;
      back_hits[1] += best;
      back_necks += neck;
    }
    bar.update(k + 1);
  }
  bar.finish();
  const auto nb = static_cast<double>(n / 2), nf = static_cast<double>(n) - nb;
  std::cout << std::fixed << std::setprecision(3) << "generated scenes: " << n << " (" << n / 2
            << " seen from behind), the whole estimator (heads found), arm joints within 0.2"
            << " torso (neck-pelvis), person 1:\n"
            << "  all:    neck at Rank 1 " << necks / static_cast<double>(n) << "  Rank 1 "
            << hits[0] / (6 * static_cast<double>(n)) << "  Rank 10 "
            << hits[1] / (6 * static_cast<double>(n)) << '\n';
  std::cout << "  true head among the finder's first 1 / 3 / 8 hypotheses: "
            << recall[0] / static_cast<double>(n) << " / " << recall[1] / static_cast<double>(n)
            << " / " << recall[2] / static_cast<double>(n) << '\n';
  if (nf > 0)
    std::cout << "  facing: neck at Rank 1 " << (necks - back_necks) / nf << "  Rank 1 "
              << (hits[0] - back_hits[0]) / (6 * nf) << "  Rank 10 "
              << (hits[1] - back_hits[1]) / (6 * nf) << '\n';
  if (nb > 0)
    std::cout << "  behind: neck at Rank 1 " << back_necks / nb << "  Rank 1 "
              << back_hits[0] / (6 * nb) << "  Rank 10 " << back_hits[1] / (6 * nb) << '\n';
  const auto median = [](std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  std::cout << "  scenes: " << std::setprecision(1) << cols / static_cast<double>(n) << " x "
            << rows / static_cast<double>(n) << " px on average\n";
  std::cout << "  head box width at model scale 1 (median of " << width_by_arms.size()
            << " heads found, px): " << std::setprecision(1) << median(width_by_arms)
            << " by the upper arms, " << median(width_by_torso)
            << " by the neck-pelvis (the estimator's reference_head_width: "
            << est.options().reference_head_width << ")\n";
  std::cout << "  " << std::setprecision(1) << 1000.0 * seconds / static_cast<double>(n)
            << " ms per scene (wall)\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const io::command_line cli(argc, argv,
                               {{"output"},
                                {"scenes"},
                                {"test"},
                                {"find-heads"},
                                {"heads"},
                                {"crop"},
                                {"seed"},
                                {"iterations"},
                                {"rounds"},
                                {"positions"},
                                io::flag("quiet"),
                                io::flag("help")});
    if (cli.has("help")) {
      std::cout << help;
      return 0;
    }
    if (cli.has("find-heads")) {
      // --find-heads trains nothing: a training option with it would be silently ignored.
      for (const char* unused : {"output", "scenes", "test", "iterations", "rounds", "positions"})
        if (cli.has(unused))
          cli.fail(std::string("option --") + unused + " is not used with --find-heads");
      const auto n = static_cast<std::size_t>(cli.get_int("find-heads", 40, 1, 5000));
      const auto seed = static_cast<std::uint64_t>(cli.get_int("seed", 1, 0, 1 << 30));
      const double crop = cli.get_double("crop", 0.0);
      if (crop < 0.0 || crop > 2.0)
        cli.fail("option --crop must be in [0, 2], got " + std::to_string(crop));
      const std::string heads = cli.get("heads", "colour");
      if (heads == "colour")
        return find_heads<detect::colour_head_finder>(n, seed, crop, cli.has("quiet"));
      if (heads == "silhouette")
        return find_heads<detect::silhouette_head_finder>(n, seed, crop, cli.has("quiet"));
      cli.fail("option --heads must be colour or silhouette, not '" + heads + "'");
    }
    for (const char* only : {"heads", "crop"})
      if (cli.has(only))
        cli.fail(std::string("option --") + only + " is used only with --find-heads");
    const std::string output = cli.require("output");
    const auto scenes = static_cast<std::size_t>(cli.get_int("scenes", 60, 4, 5000));
    const auto tests = static_cast<std::size_t>(cli.get_int("test", 20, 0, 5000));
    const auto seed = static_cast<std::uint64_t>(cli.get_int("seed", 1, 0, 1 << 30));
    const auto iterations = static_cast<std::size_t>(cli.get_int("iterations", 2, 1, 5));
    const auto rounds = static_cast<std::size_t>(cli.get_int("rounds", 40, 1, 200));
    const auto positions = static_cast<std::size_t>(cli.get_int("positions", 60, 1, 1000));
    const bool quiet = cli.has("quiet");
    const auto start = std::chrono::steady_clock::now();

    image_pose_estimator_options eo;
    eo.top_m = 20;  // the thesis' 20 candidates per image (sec. 5.4.1)
    eo.alternative_anchors = 0;
    const double hw = eo.search_head_width;

    // 1. Scenes, their working-resolution images and feature maps.
    std::vector<scene_sample> train;
    std::vector<working> work;
    std::vector<feature_maps> maps;
    std::vector<std::vector<point2d>> truths;
    {
      const io::progress_bar bar(scenes, quiet);
      for (std::size_t k = 0; k < scenes; ++k) {
        train.push_back(make_scene(seed, k));
        work.push_back(to_working(train.back(), hw));
        const working& w = work.back();
        const appearance_models m = learn_appearance_models(w.small, w.head.box, eo.appearance);
        maps.push_back(photo_feature_maps(w.small, m));
        std::vector<point2d> t;
        for (const auto& p : train.back().truth) t.push_back(to_small(w, p));
        truths.push_back(std::move(t));
        bar.update(k + 1);
      }
      bar.finish();
    }

    // 2. Units and the feature pool (sec. 5.6.1, pixel sizes for a head hw px wide).
    std::vector<joint_pair> pairs;
    for (joint j : {joint::lower_neck, joint::pelvis, joint::shoulder_l, joint::shoulder_r,
                    joint::elbow_l, joint::elbow_r})
      pairs.push_back(upper_body_pair(j));
    const std::vector<training_unit> units = part_units(pairs);
    pose_feature_pool_options po;
    po.positions = positions;
    const double px = hw / 40.0;  // the thesis' numbers are for heads about 40 px wide
    po.thresholds = {20 * px, 40 * px, 60 * px, 80 * px};
    po.radii = {2 * px, 4 * px, 6 * px};
    po.across_max = 20 * px;
    random_engine pool_engine = make_stream(seed, 1u << 30);
    const std::vector<pair_feature> pool = generate_pose_features(pairs, po, pool_engine);

    // 3. Bootstrapping (Fig. 5.2) with the estimator's search as the candidate generator;
    // the first iteration's (detector-free) candidates are the same for every unit.
    std::vector<std::vector<std::vector<point2d>>> plain(scenes);
    learned_cost_weights scale_weights;  // the estimator's model scale and the training's
    scale_weights.reference_head_width = eo.reference_head_width;
    scale_weights.training_head_width = hw;
    auto generate = [&](std::size_t image, const training_unit& unit,
                        std::span<const part_detector> detectors) {
      (void)unit;
      if (detectors.empty() && !plain[image].empty()) return plain[image];
      bool any = false;
      for (const auto& d : detectors) any = any || !d.model.weak.empty();
      const estimator_t est(
          eo, {},
          learned_colour_costs(any ? std::vector<part_detector>(detectors.begin(), detectors.end())
                                   : std::vector<part_detector>{},
                               scale_weights));
      const image_person person = est.estimate_person(train[image].rgb, train[image].head);
      std::vector<std::vector<point2d>> out;
      for (const auto& c : person.candidates) {
        std::vector<point2d> j = model_joints(person, c, train[image].truth[0]);
        for (auto& p : j) p = to_small(work[image], p);
        out.push_back(std::move(j));
      }
      if (detectors.empty()) plain[image] = out;
      return out;
    };
    bootstrap_options bo;
    bo.iterations = iterations;
    bo.boost.rounds = rounds;
    bo.samples.positive_tolerance = 10 * px;
    bo.samples.jitter = 10 * px;
    random_engine train_engine = make_stream(seed, (1u << 30) + 1);
    const io::progress_bar bar(iterations * units.size(), quiet);
    const progress_callback progress = [&](const articulate::progress& p) { bar.update(p.done); };
    const bootstrap_result r =
        bootstrap_train(std::span<const std::vector<point2d>>(truths),
                        std::span<const feature_maps>(maps), std::span<const training_unit>(units),
                        std::span<const pair_feature>(pool), generate, bo, train_engine, progress);
    bar.finish();
    for (const auto& d : r.rounds)
      std::cerr << "iteration " << d.iteration + 1 << " limb "
                << io::detail::model_joint_name(units[d.unit].pairs.front().parent) << "-"
                << io::detail::model_joint_name(units[d.unit].pairs.front().child)
                << ": candidates " << d.candidates << ", samples " << d.samples << " ("
                << d.positives << " positive), training error " << std::setprecision(3)
                << d.training_error << '\n';
    io::part_detector_file file;
    file.head_width = hw;
    file.detectors = r.detectors;
    io::save_part_detectors(output, file);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cerr << "wrote " << output << " (" << file.detectors.size() << " detectors) in "
              << std::fixed << std::setprecision(0) << seconds << " s\n";

    // 4. Held-out generated scenes: colour costs alone (weight 0) and with the detectors
    // at several weights of their score (learned_cost_weights::learned).
    if (tests > 0) {
      const std::vector<double> weights = {0.0, 0.01, 0.05, 0.2};
      std::vector<estimator_t> ests;
      for (double wt : weights) {
        learned_cost_weights lw = scale_weights;
        lw.learned = wt;
        ests.emplace_back(eo, no_face_source{}, learned_colour_costs(file.detectors, lw));
      }
      std::vector<std::array<double, 2>> hits(weights.size(), {0.0, 0.0});
      const io::progress_bar tbar(tests, quiet);
      for (std::size_t k = 0; k < tests; ++k) {
        const scene_sample s = make_scene(seed + 7919, k);
        for (std::size_t e = 0; e < ests.size(); ++e) {
          const image_person p = ests[e].estimate_person(s.rgb, s.head);
          double best = 0;
          for (std::size_t c = 0; c < p.candidates.size() && c < 10; ++c) {
            const double h = arm_hits(model_joints(p, p.candidates[c], s.truth[0]), s.truth);
            if (c == 0) hits[e][0] += h;
            best = std::max(best, h);
          }
          hits[e][1] += best;
        }
        tbar.update(k + 1);
      }
      tbar.finish();
      const double n = 6.0 * static_cast<double>(tests);
      std::cout << "generated test scenes: " << tests
                << " (head given), arm joints within 0.2 torso (neck-pelvis):\n";
      for (std::size_t e = 0; e < weights.size(); ++e)
        std::cout << "  learned weight " << std::setw(6) << std::setprecision(3) << weights[e]
                  << (e == 0 ? " (colour costs alone)" : "") << ": Rank 1 " << std::fixed
                  << std::setprecision(3) << hits[e][0] / n << "  Rank 10 " << hits[e][1] / n
                  << std::defaultfloat << '\n';
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "train_detectors: " << e.what() << '\n';
    return 1;
  }
}
