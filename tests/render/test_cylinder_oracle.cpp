// cylinder_renderer against a per-pixel ray-cast oracle, by the angle between a limb's
// axis and the line of sight: depth (each limb's mean signed error) and coverage (every
// pixel the two disagree on lies within a pixel of the oracle's outline).
#include <articulate/core/random.hpp>
#include <articulate/render/cylinder_renderer.hpp>
#include <articulate/render/depth_renderer.hpp>

#include "render/cylinder_ray_cast.hpp"
#include "test_support.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <vector>

using namespace articulate;

namespace {
using articulate::test::oracle_region;
using articulate::test::ray_cast;
constexpr double pi = 3.14159265358979323846;

struct limb_result {
  double angle = 0;  ///< degrees between the axis and the ray to its middle
  double r = 0;
  index_t oracle = 0, rendered = 0, both = 0;
  index_t disagree = 0;      ///< pixels covered by exactly one of the two
  index_t far_disagree = 0;  ///< of those, pixels more than a pixel from the oracle's outline
  double mean_signed = 0;    ///< mean of rendered - ray-cast depth over `both`, metres
  double max_abs = 0;        ///< largest |rendered - ray-cast| over `both`, metres
};

// Draws part `which` of `body` alone and compares it with the oracle's cylinder a -> b.
limb_result compare_part(const cylinder_renderer& renderer, const upper_body& body, body_part which,
                         const pinhole_camera& cam, const Eigen::Vector3d& a,
                         const Eigen::Vector3d& b, double r, image<float>& depth) {
  const auto parts = renderer.project(body, cam);
  depth.setConstant(no_model_depth);
  cylinder_renderer::draw(parts[static_cast<std::size_t>(which)], view(depth),
                          rect{0, 0, cam.width, cam.height});
  limb_result res;
  res.r = r;
  const Eigen::Vector3d mid = 0.5 * (a + b);
  res.angle =
      std::acos(std::min(1.0, std::fabs((b - a).normalized().dot(mid.normalized())))) * 180.0 / pi;
  const rect region = oracle_region(cam, a, b, r);
  const auto hit = [&](index_t x, index_t y) {
    return region.contains(x, y) && ray_cast(cam, x, y, a, b, r).has_value();
  };
  double sum = 0;
  for (index_t y = 0; y < cam.height; ++y)
    for (index_t x = 0; x < cam.width; ++x) {
      const bool ren = has_depth(depth(y, x));
      const std::optional<double> o =
          region.contains(x, y) ? ray_cast(cam, x, y, a, b, r) : std::nullopt;
      res.oracle += o ? 1 : 0;
      res.rendered += ren ? 1 : 0;
      if (o && ren) {
        ++res.both;
        const double e = static_cast<double>(depth(y, x)) - *o;
        sum += e;
        res.max_abs = std::max(res.max_abs, std::fabs(e));
      }
      if (o.has_value() == ren) continue;
      ++res.disagree;
      bool near_outline = false;  // a neighbour (8-connected) on the other side of it
      for (index_t dy = -1; dy <= 1; ++dy)
        for (index_t dx = -1; dx <= 1; ++dx)
          near_outline = near_outline || hit(x + dx, y + dy) != o.has_value();
      res.far_disagree += near_outline ? 0 : 1;
    }
  res.mean_signed = res.both > 0 ? sum / static_cast<double>(res.both) : 0.0;
  return res;
}

// A body whose left forearm is the cylinder under test (everything else behind the camera).
upper_body single_forearm(const Eigen::Vector3d& elbow, const Eigen::Vector3d& hand, double width) {
  upper_body body;
  body.pose.lower_neck = {0, 0, -10};
  body.pose.elbow_r = {0.3, 0, -10};
  body.pose.hand_r = {0.3, 0.3, -10};
  body.pose.elbow_l = elbow;
  body.pose.hand_l = hand;
  body.shape.forearm_width = width;
  return body;
}

constexpr std::size_t bin_count = 9;  // 10-degree bins of the axis' angle to the view ray

struct bin_stats {
  int limbs = 0;
  double sum_mean_r = 0;     ///< sum over limbs of mean_signed / r
  double worst_mean_r = 0;   ///< largest |mean_signed| / r
  double worst_pixel_r = 0;  ///< largest per-pixel |error| / r
  index_t oracle = 0, disagree = 0, far = 0;
  void add(const limb_result& l) {
    ++limbs;
    sum_mean_r += l.mean_signed / l.r;
    worst_mean_r = std::max(worst_mean_r, std::fabs(l.mean_signed) / l.r);
    worst_pixel_r = std::max(worst_pixel_r, l.max_abs / l.r);
    oracle += l.oracle;
    disagree += l.disagree;
    far += l.far_disagree;
  }
};

std::size_t bin_of(double angle) {
  return std::min(bin_count - 1, static_cast<std::size_t>(angle / 10.0));
}

void report(const std::string& what, const std::array<bin_stats, bin_count>& bins) {
  for (std::size_t i = 0; i < bin_count; ++i) {
    const bin_stats& b = bins[i];
    if (b.limbs == 0) continue;
    MESSAGE(what, " ", 10 * i, "-", 10 * i + 10, " deg: limbs ", b.limbs, "  mean signed error/r ",
            b.sum_mean_r / b.limbs, "  worst |limb mean|/r ", b.worst_mean_r, "  worst |pixel|/r ",
            b.worst_pixel_r, "  coverage disagree ", b.disagree, " of ", b.oracle,
            " oracle px, farther than a pixel from the outline ", b.far);
  }
}

// Bounds every bin must meet (see the test cases).
void check_bins(const std::array<bin_stats, bin_count>& bins, double mean_bound,
                double pixel_bound) {
  for (std::size_t i = 0; i < bin_count; ++i) {
    const bin_stats& b = bins[i];
    INFO("bin ", 10 * i, "-", 10 * i + 10, " deg");
    REQUIRE(b.limbs > 0);
    CHECK(b.worst_mean_r <= mean_bound);
    CHECK(b.worst_pixel_r <= pixel_bound);
    CHECK(b.far == 0);
    // Disagreement only along the outline: a small fraction of the covered pixels.
    CHECK(static_cast<double>(b.disagree) <= 0.001 * static_cast<double>(b.oracle));
  }
}
}  // namespace

TEST_CASE("cylinder_renderer: limbs at every angle to the view ray match the ray-cast oracle") {
  // Random forearms (radius 3-6 cm, length 0.2-0.35 m, middle at 1-3 m anywhere in the
  // view) at angles drawn uniformly within each 10-degree bin of the angle between the
  // axis and the ray to its middle, 0 (pointing at the camera) to 90 (across the view),
  // in a Kinect-like 320x240 camera. Each limb is drawn alone.
  //  - depth: every limb's mean signed error (rendered - ray-cast) is within 1e-4 r, every
  //    pixel's within 0.005 r (float rounding; the contract is one radius);
  //  - coverage: every pixel the renderer and the oracle disagree on has a neighbour on
  //    the other side of the oracle's outline, and they are under 0.1% of the pixels.
  const pinhole_camera cam = pinhole_camera::from_horizontal_fov(320, 240, 57.0 * pi / 180);
  const cylinder_renderer renderer;
  image<float> depth(cam.height, cam.width);
  random_engine g(707);
  std::array<bin_stats, bin_count> bins{};
  for (std::size_t bin = 0; bin < bin_count; ++bin)
    for (int k = 0; k < 40; ++k) {
      const double z = uniform(g, 1.0, 3.0), r = uniform(g, 0.03, 0.06);
      const double len = uniform(g, 0.2, 0.35);
      const double mx = uniform(g, -0.3, 0.3), my = uniform(g, -0.25, 0.25);
      const Eigen::Vector3d mid(mx * z, my * z, z);
      const Eigen::Vector3d m = mid.normalized();
      const Eigen::Vector3d ea = m.cross(Eigen::Vector3d::UnitY()).normalized(), eb = m.cross(ea);
      const double theta = uniform(g, 10.0 * static_cast<double>(bin),
                                   10.0 * static_cast<double>(bin + 1)) *
                           pi / 180,
                   phi = uniform(g, 0, 2 * pi);
      Eigen::Vector3d u =
          std::cos(theta) * m + std::sin(theta) * (std::cos(phi) * ea + std::sin(phi) * eb);
      if (uniform01(g) < 0.5) u = -u;  // hand nearer or farther than the elbow
      const Eigen::Vector3d elbow = mid - 0.5 * len * u, hand = mid + 0.5 * len * u;
      const limb_result l = compare_part(renderer, single_forearm(elbow, hand, 2 * r),
                                         body_part::forearm_l, cam, elbow, hand, r, depth);
      INFO("bin=", bin, " k=", k, " angle=", l.angle, " oracle=", l.oracle,
           " rendered=", l.rendered, " mean=", l.mean_signed, " r=", r);
      REQUIRE(l.oracle > 20);
      CHECK(std::fabs(l.mean_signed) <= r);  // the contract
      bins[bin_of(l.angle)].add(l);
    }
  report("single limbs", bins);
  check_bins(bins, 1e-4, 0.005);
}

TEST_CASE("cylinder_renderer: the limbs of random bodies match the ray-cast oracle") {
  // Neutral bodies at 1-3 m with every pose parameter perturbed (sigma 0.25: limbs in
  // all directions), 176x144 (the SR3000 of ch. 7): head, upper arms and forearms each
  // drawn alone against the oracle of its cylinder, binned by angle; the same bounds.
  const pinhole_camera cam = pinhole_camera::from_horizontal_fov(176, 144, 47.5 * pi / 180);
  const cylinder_renderer renderer;
  image<float> depth(cam.height, cam.width);
  random_engine g(909);
  std::array<bin_stats, bin_count> bins{};
  int limbs = 0;
  for (int k = 0; k < 400; ++k) {
    upper_body body;
    body.pose = neutral_pose(body.shape, uniform(g, 1.0, 3.0));
    upper_body_parameters v = to_parameters(body.pose);
    for (Eigen::Index i = 0; i < v.size(); ++i) v[i] += normal(g, 0.0, 0.25);
    body.pose = from_parameters(v);
    body.pose.shoulder_separation = std::fabs(body.pose.shoulder_separation);
    const upper_body_pose& p = body.pose;
    const body_shape& s = body.shape;
    // The upper arms reach one radius (cylinder_renderer_options::shoulder_cap's default)
    // beyond the shoulder, away from the elbow.
    const double ra = 0.5 * s.upper_arm_width;
    const auto arm_start = [ra](const Eigen::Vector3d& shoulder, const Eigen::Vector3d& elbow) {
      return Eigen::Vector3d(shoulder + ra * (shoulder - elbow).normalized());
    };
    const struct {
      body_part part;
      Eigen::Vector3d a, b;
      double r;
    } cylinders[] = {
        {body_part::head, p.top_head(), p.lower_neck, 0.5 * s.head_width},
        {body_part::upper_arm_l, arm_start(p.shoulder_l(), p.elbow_l), p.elbow_l, ra},
        {body_part::upper_arm_r, arm_start(p.shoulder_r(), p.elbow_r), p.elbow_r, ra},
        {body_part::forearm_l, p.elbow_l, p.hand_l, 0.5 * s.forearm_width},
        {body_part::forearm_r, p.elbow_r, p.hand_r, 0.5 * s.forearm_width},
    };
    for (const auto& c : cylinders) {
      // Limbs clear of the near plane, of some length and in view.
      if (std::min(c.a.z(), c.b.z()) < 0.5 || (c.b - c.a).norm() < 0.05) continue;
      const limb_result l = compare_part(renderer, body, c.part, cam, c.a, c.b, c.r, depth);
      if (l.oracle < 10) continue;
      INFO("k=", k, " part=", static_cast<int>(c.part), " angle=", l.angle,
           " mean=", l.mean_signed);
      CHECK(std::fabs(l.mean_signed) <= c.r);
      bins[bin_of(l.angle)].add(l);
      ++limbs;
    }
  }
  CHECK(limbs > 1000);
  report("body limbs", bins);
  check_bins(bins, 1e-4, 0.005);
}

TEST_CASE("cylinder_renderer: a forearm pointing at the camera is drawn where it is") {
  // The reproducer of a forearm whose axis lies along the view ray (chapter 7's SAPt
  // class): Kinect camera, neutral body at 1.5 m, right elbow at 1.561 m and hand 28 cm
  // nearer, straight in front of it. No pixel of the forearm may be nearer than its
  // nearest surface point (the hand's cap, tilted by the ray's 4 degrees), and its
  // pixels are the oracle's, at the oracle's depths.
  const pinhole_camera cam{594.21, 591.04, 339.31, 242.74, 640, 480};
  const cylinder_renderer renderer;
  upper_body body;
  body.pose = neutral_pose(body.shape, 1.5);
  body.pose.elbow_r = Eigen::Vector3d(-0.078, 0.064, 1.561);
  body.pose.hand_r = Eigen::Vector3d(-0.078, 0.064, 1.281);
  const double r = 0.5 * body.shape.forearm_width;
  image<float> depth(cam.height, cam.width);
  const limb_result l = compare_part(renderer, body, body_part::forearm_r, cam, body.pose.elbow_r,
                                     body.pose.hand_r, r, depth);
  float nearest = no_model_depth;
  for (index_t i = 0; i < depth.size(); ++i) nearest = std::min(nearest, depth(i));
  INFO("rendered=", l.rendered, " oracle=", l.oracle, " nearest=", nearest,
       " mean signed=", l.mean_signed, " disagree=", l.disagree);
  REQUIRE(l.oracle > 100);
  CHECK(nearest >= 1.281 - r * std::sin(5.0 * pi / 180));
  CHECK(std::fabs(l.mean_signed) <= 1e-4 * r);
  CHECK(l.max_abs <= 0.005 * r);
  CHECK(l.far_disagree == 0);
  CHECK(static_cast<double>(l.disagree) <= 0.01 * static_cast<double>(l.oracle));
}

TEST_CASE("cylinder_renderer: the torso is drawn at its section's front") {
  // A torso facing the camera at 2 m, its middle on the optical axis: the pixels at the
  // middle see the front of its elliptic section, half_depth before the axis (0.10 m for
  // the default chest, 0.16 m for a round torso), within the half-pixel offset of the
  // pixel centres from the axis.
  const pinhole_camera cam = pinhole_camera::from_horizontal_fov(176, 144, 47.5 * pi / 180);
  const cylinder_renderer renderer;
  image<float> depth(cam.height, cam.width);
  for (const bool round : {false, true}) {
    upper_body body;
    body.pose = neutral_pose(body.shape, 2.0);
    body.pose.lower_neck = Eigen::Vector3d(0, -0.275, 2.0);  // the torso's middle on the axis
    if (round) body.shape.torso_depth = body.shape.torso_width;
    const double half_depth = torso_section_seen(body.pose, body.shape).half_depth;
    const auto parts = renderer.project(body, cam);
    depth.setConstant(no_model_depth);
    cylinder_renderer::draw(parts[static_cast<std::size_t>(body_part::torso)], view(depth),
                            rect{0, 0, cam.width, cam.height});
    const auto x = static_cast<index_t>(std::floor(cam.cx)),
               y = static_cast<index_t>(std::floor(cam.cy));
    INFO("round=", round, " depth=", depth(y, x), " half_depth=", half_depth);
    CHECK(std::fabs(depth(y, x) - (2.0 - half_depth)) <= 5e-4);
  }
}
