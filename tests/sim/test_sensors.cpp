// Sensor models: their noise statistics match their parameters, and their artefacts
// (flying pixels, blur, shadows, texture holes) appear where the physics puts them.
#include "test_support.hpp"

#include <articulate/core/random.hpp>
#include <articulate/sim/colour_camera.hpp>
#include <articulate/sim/stereo.hpp>
#include <articulate/sim/structured_light_sensor.hpp>
#include <articulate/sim/tof_sensor.hpp>

#include <cmath>
#include <set>
#include <vector>

using namespace articulate;
using namespace articulate::sim;

namespace {

scene wall_scene(double wall, int posters = 0) {
  scene s;
  random_engine e(3);
  room_options o;
  o.wall_distance = wall;
  o.furniture = false;
  o.posters = posters;
  o.camera_height = 3;  // floor out of view of the central pixels
  s.space = make_room(o, e);
  s.body.bound = sphere{Eigen::Vector3d(0, 0, -100), 0};
  return s;
}

// A box (a "torso") in front of the wall.
scene box_scene(double wall, double box_z, double box_x = 0) {
  scene s = wall_scene(wall);
  oriented_box b{Eigen::Vector3d(box_x, 0, box_z), Eigen::Matrix3d::Identity(),
                 Eigen::Vector3d(0.2, 0.3, 0.1)};
  s.space.furniture.push_back({b, material::furniture, body_part::none});
  return s;
}

struct stats {
  double mean = 0, sd = 0;
  int n = 0;
};
stats summarise(const std::vector<double>& v) {
  stats s;
  s.n = static_cast<int>(v.size());
  for (double x : v) s.mean += x;
  s.mean /= s.n;
  for (double x : v) s.sd += (x - s.mean) * (x - s.mean);
  s.sd = std::sqrt(s.sd / (s.n - 1));
  return s;
}

}  // namespace

TEST_CASE("tof: depth noise on a wall has the mean and sigma of the model, growing with distance") {
  tof_options o;
  o.width = 16;  // a narrow crop around the optical axis: every ray within 0.35 deg of it
  o.height = 16;
  o.horizontal_fov = 0.012;
  o.subpixels = 1;
  o.subframes = 1;
  o.dropout_rate = 0;
  double previous_sd = 0;
  for (const double z : {1.5, 3.0}) {
    const std::vector<scene> scenes{wall_scene(z)};
    std::vector<double> samples;
    for (int frame = 0; frame < 4; ++frame) {
      random_engine e = make_stream(99, static_cast<std::uint64_t>(frame));
      const tof_frame f = render_tof(o, scenes, e);
      for (index_t k = 0; k < f.depth.size(); ++k) samples.push_back(f.depth.data()[k]);
    }
    const stats s = summarise(samples);
    // By hand: wall reflectivity 0.85, reference 0.8 at 2 m, near-normal incidence at the centre.
    const double amplitude = 0.85 / 0.8 * (2.0 / z) * (2.0 / z);
    const double sigma = 0.008 / std::sqrt(amplitude);
    CHECK(std::abs(s.mean - z) < 5 * sigma / std::sqrt(s.n) + 2e-4);
    CHECK(s.sd == doctest::Approx(sigma).epsilon(0.12));  // 1024 samples: sd of sd ~ 2.2 %
    CHECK(s.sd > previous_sd);
    previous_sd = s.sd;
  }
}

TEST_CASE("tof: noise falls with amplitude (reflectivity) at equal distance") {
  tof_options o;
  o.subpixels = 1;
  o.subframes = 1;
  o.dropout_rate = 0;
  CHECK(o.range_sigma(o.relative_amplitude(0.2, 2, 1)) >
        o.range_sigma(o.relative_amplitude(0.8, 2, 1)));
  CHECK(o.range_sigma(o.relative_amplitude(0.8, 2, 1)) == doctest::Approx(0.008));
  CHECK(o.range_sigma(o.relative_amplitude(0.8, 4, 1)) == doctest::Approx(0.016));
}

TEST_CASE("tof: dropout rate and the amplitude threshold") {
  tof_options o;
  o.subpixels = 1;
  o.subframes = 1;
  o.dropout_rate = 0.05;
  const std::vector<scene> scenes{wall_scene(2.0)};
  random_engine e(5);
  const tof_frame f = render_tof(o, scenes, e);
  const double n = static_cast<double>(f.depth.size());
  const double zeros = static_cast<double>((f.depth == 0).count());
  const double sd = std::sqrt(n * 0.05 * 0.95);
  CHECK(std::abs(zeros - 0.05 * n) < 5 * sd);
  o.dropout_rate = 0;
  o.min_amplitude = 100;
  random_engine e2(5);
  CHECK((render_tof(o, scenes, e2).depth == 0).all());
}

TEST_CASE("tof: flying pixels at a depth edge lie between foreground and background") {
  tof_options o;
  o.width = 88;
  o.height = 72;
  o.subpixels = 4;
  o.subframes = 1;
  o.dropout_rate = 0;
  o.noise_at_reference = 0;
  const std::vector<scene> scenes{box_scene(3.0, 1.5)};
  random_engine e(1);
  const tof_frame f = render_tof(o, scenes, e);
  int between = 0;
  for (index_t y = 30; y < 42; ++y)
    for (index_t x = 0; x < o.width; ++x) {
      const double d = f.depth(y, x);
      if (d > 1.45 && d < 2.9) ++between;  // neither the box front (1.4) nor the wall (3.0)
    }
  CHECK(between >= 20);  // both vertical edges on 12 rows
  // With one sample per pixel there is no mixing.
  o.subpixels = 1;
  random_engine e2(1);
  const tof_frame g = render_tof(o, scenes, e2);
  int between1 = 0;
  for (index_t y = 30; y < 42; ++y)
    for (index_t x = 0; x < o.width; ++x)
      if (g.depth(y, x) > 1.45 && g.depth(y, x) < 2.9) ++between1;
  CHECK(between1 == 0);
}

TEST_CASE("tof: motion blur mixes the sub-frame scenes") {
  tof_options o;
  o.width = 88;
  o.height = 72;
  o.subpixels = 1;
  o.subframes = 3;
  o.dropout_rate = 0;
  o.noise_at_reference = 0;
  const std::vector<scene> moving{box_scene(3.0, 1.5, -0.1), box_scene(3.0, 1.5, 0.0),
                                  box_scene(3.0, 1.5, 0.1)};
  const std::vector<scene> still{box_scene(3.0, 1.5), box_scene(3.0, 1.5), box_scene(3.0, 1.5)};
  random_engine e(1), e2(1);
  const tof_frame blurred = render_tof(o, moving, e);
  const tof_frame sharp = render_tof(o, still, e2);
  int mixed_blur = 0, mixed_sharp = 0;
  for (index_t k = 0; k < blurred.depth.size(); ++k) {
    if (blurred.depth.data()[k] > 1.45f && blurred.depth.data()[k] < 2.9f) ++mixed_blur;
    if (sharp.depth.data()[k] > 1.45f && sharp.depth.data()[k] < 2.9f) ++mixed_sharp;
  }
  CHECK(mixed_sharp == 0);
  CHECK(mixed_blur > 50);  // a band of ~ 5 px on each side of the box, ~ 20 rows
}

TEST_CASE("kinect: depth is quantised in steps growing with the square of distance") {
  structured_light_options o;  // a 80 x 80 crop of the centre: same f, b, steps
  o.width = 80;
  o.height = 80;
  o.random_hole_rate = 0;
  for (const double z : {1.0, 2.0, 3.0}) {
    random_engine e(11);
    const image<float> d = render_structured_light(o, wall_scene(z), e);
    std::set<float> levels;
    for (index_t k = 0; k < d.size(); ++k)
      if (d.data()[k] > 0) levels.insert(d.data()[k]);
    REQUIRE(levels.size() >= 2);
    // Every value is f b / (k step) for a whole k.
    for (const float v : levels) {
      const double k = o.focal_length * o.baseline / (static_cast<double>(v) * o.disparity_step);
      CHECK(std::abs(k - std::round(k)) < 1e-3);
    }
    // Adjacent levels near z are one step apart: dz ~ z^2 step / (f b).
    const double expected = z * z * 0.125 / (580 * 0.075);
    double smallest = 1e9;
    for (auto it = levels.begin(); std::next(it) != levels.end(); ++it)
      smallest = std::min(smallest, static_cast<double>(*std::next(it) - *it));
    CHECK(smallest == doctest::Approx(expected).epsilon(0.1));
    CHECK(o.depth_step(z) == doctest::Approx(expected));
  }
}

TEST_CASE("kinect: noise level, random holes and working range") {
  structured_light_options o;
  o.width = 80;
  o.height = 80;
  o.random_hole_rate = 0.02;
  random_engine e(12);
  const image<float> d = render_structured_light(o, wall_scene(2.0), e);
  std::vector<double> v;
  for (index_t k = 0; k < d.size(); ++k)
    if (d.data()[k] > 0) v.push_back(d.data()[k]);
  const stats s = summarise(v);
  // Disparity sigma 0.07 px at d = 21.75 px: depth sigma z^2/(fb) 0.07 = 6.4 mm; the
  // quantisation (step 11.5 mm) adds step^2/12 of variance.
  const double sigma =
      std::sqrt(std::pow(4.0 / 43.5 * 0.07, 2) + std::pow(4.0 * 0.125 / 43.5, 2) / 12);
  CHECK(s.sd == doctest::Approx(sigma).epsilon(0.2));
  CHECK(std::abs(s.mean - 2.0) < 0.003);
  const double holes = 1.0 - static_cast<double>(v.size()) / 6400.0;  // binomial sd 0.0017
  CHECK(holes == doctest::Approx(0.02).epsilon(0.4));
  random_engine e2(12);
  o.width = o.height = 16;
  CHECK((render_structured_light(o, wall_scene(5.0), e2) == 0).all());  // beyond max_range
}

TEST_CASE("kinect: shadow holes at the left edge of a foreground object, none at its right") {
  structured_light_options o;  // a 400 x 9 strip through the centre
  o.width = 400;
  o.height = 9;
  o.random_hole_rate = 0;
  random_engine e(13);
  const image<float> d = render_structured_light(o, box_scene(3.0, 1.0), e);
  // The box's front face spans x in [-0.2, 0.2] at z = 0.9: columns 199.5 +- 129. The
  // projector at +x shadows the wall left of the box over f b (1/0.9 - 1/3) = 34 px.
  const index_t row = 4;
  int left_holes = 0, right_holes = 0;
  for (index_t x = 30; x < 70; ++x) left_holes += d(row, x) == 0 ? 1 : 0;
  for (index_t x = 332; x < 400; ++x) right_holes += d(row, x) == 0 ? 1 : 0;
  CHECK(left_holes >= 25);
  CHECK(left_holes <= 36);
  CHECK(right_holes == 0);
}

TEST_CASE("colour: skin, sleeves and illumination gain") {
  scene s = wall_scene(3.0);
  // A forearm capsule across the view and a hand ellipsoid.
  s.body.cones.push_back({{Eigen::Vector3d(-0.3, 0, 2), Eigen::Vector3d(0.3, 0, 2), 0.05, 0.05},
                          material::skin,
                          body_part::forearm_l});
  s.body.bound = sphere{Eigen::Vector3d(0, 0, 2), 0.5};
  colour_options o;
  o.width = 80;
  o.height = 60;
  o.pixel_noise = 0;
  appearance a;
  illumination light;
  light.direction = Eigen::Vector3d(0, 0, 1);  // from the camera: the front faces are lit fully
  random_engine e(1);
  const image<colour8> img = render_colour(o, s, a, light, e);
  const colour8 c = img(30, 40);
  // Lambertian, lit from the camera: the full albedo where the normal faces the camera;
  // the pixel centre sees the capsule up to 15 deg off its front (cosine >= 0.96).
  const double full = 255.0 * a.skin.x() * light.tint.x();
  CHECK(c.r <= full + 1);
  CHECK(c.r >= 0.95 * full);
  CHECK(c.r > c.g);
  CHECK(c.g > c.b);  // skin: red > green > blue
  light.gain = 0.5;
  const image<colour8> dim = render_colour(o, s, a, light, e);
  CHECK(std::abs(dim(30, 40).r - 0.5 * c.r) <= 1.0);
  // The same forearm as a long sleeve is shirt-coloured.
  s.body.cones.back().what = material::shirt;
  a.long_sleeves = true;
  light.gain = 1;
  const colour8 sleeve = render_colour(o, s, a, light, e)(30, 40);
  CHECK(sleeve.b > sleeve.r);  // the default shirt is blue
}

TEST_CASE("stereo: disparity f b / z where textured, holes where plain or half-occluded") {
  colour_options cam;
  cam.width = 80;
  cam.height = 60;
  stereo_options o;
  o.disparity_noise = 0;
  o.min_texture = 0;
  random_engine e(1);
  const pinhole_camera c = cam.camera();
  const image<float> d = render_disparity(o, cam, wall_scene(3.0), appearance{}, illumination{}, e);
  CHECK(d(30, 40) == doctest::Approx(c.fx * 0.12 / 3.0).epsilon(1e-5));
  o.min_texture = 1e9;
  CHECK((render_disparity(o, cam, wall_scene(3.0), appearance{}, illumination{}, e) == 0).all());
  // Textured posters match, a plain wall (value noise only, low gradients) does not.
  o.min_texture = stereo_options{}.min_texture;
  const image<float> p =
      render_disparity(o, cam, wall_scene(3.0, 40), appearance{}, illumination{}, e);
  const image<float> q =
      render_disparity(o, cam, wall_scene(3.0, 0), appearance{}, illumination{}, e);
  CHECK((p > 0).count() > 4 * (q > 0).count() + 100);
  CHECK((q > 0).count() < (q >= 0).count() / 10);  // a plain wall is mostly holes
  // Half-occlusion: with texture everywhere (threshold 0), holes left of a near box. Its
  // front face spans columns 39.5 +- 17 (f = 76.9 px); the right camera cannot see the
  // wall over f b (1/0.9 - 1/3) = 7.2 px left of it, and sees everything right of it.
  o.min_texture = 0;
  const image<float> h =
      render_disparity(o, cam, box_scene(3.0, 1.0), appearance{}, illumination{}, e);
  int left = 0, right = 0;
  for (index_t x = 12; x < 23; ++x) left += h(30, x) == 0 ? 1 : 0;
  for (index_t x = 58; x < 80; ++x) right += h(30, x) == 0 ? 1 : 0;
  CHECK(left >= 5);
  CHECK(left <= 9);
  CHECK(right == 0);
}

TEST_CASE("sensors reject bad options naming the parameter") {
  random_engine e(1);
  const std::vector<scene> one{wall_scene(2.0)};
  tof_options t;
  t.width = 0;
  CHECK_THROWS_NAMING(render_tof(t, one, e), "width");
  t = {};
  t.dropout_rate = 2;
  CHECK_THROWS_NAMING(render_tof(t, one, e), "dropout_rate");
  t = {};
  t.noise_at_reference = std::nan("");
  CHECK_THROWS_NAMING(render_tof(t, one, e), "noise_at_reference");
  t = {};
  CHECK_THROWS_NAMING(render_tof(t, one, e), "subframe_scenes");  // 3 sub-frames expected
  structured_light_options k;
  k.baseline = -1;
  CHECK_THROWS_NAMING(render_structured_light(k, one[0], e), "baseline");
  k = {};
  k.max_range = 0.1;
  CHECK_THROWS_NAMING(render_structured_light(k, one[0], e), "max_range");
  colour_options c;
  c.horizontal_fov = 0;
  CHECK_THROWS_NAMING(render_colour(c, one[0], appearance{}, illumination{}, e), "horizontal_fov");
  illumination l;
  l.gain = -1;
  CHECK_THROWS_NAMING(render_colour(colour_options{}, one[0], appearance{}, l, e), "light.gain");
  l = {};
  l.direction = Eigen::Vector3d::Zero();
  CHECK_THROWS_NAMING(render_colour(colour_options{}, one[0], appearance{}, l, e),
                      "light.direction");
  stereo_options s;
  s.window_radius = -1;
  CHECK_THROWS_NAMING(
      render_disparity(s, colour_options{}, one[0], appearance{}, illumination{}, e),
      "window_radius");
}
