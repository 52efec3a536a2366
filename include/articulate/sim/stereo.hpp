#pragma once
// A stereo camera's disparity map for the stereo arm tracker (ch. 6), made from the
// scene's exact depth with the failure modes of correlation stereo:
//  - texture-dependent holes: window matching fails where the left image has too little
//    texture (mean Sobel gradient magnitude over the matching window below
//    min_texture), e.g. a plain shirt, a blank wall or a dark trouser leg;
//  - occlusion holes: points the right camera cannot see (half-occluded regions beside
//    every foreground edge) have no match;
//  - sub-pixel matching noise (Gaussian, px).
// The left camera is the reference; the right camera sits `baseline` metres along +x.
// Disparity d = f b / z in pixels; 0 marks a hole.

#include <articulate/core/camera.hpp>
#include <articulate/core/error.hpp>
#include <articulate/core/image.hpp>
#include <articulate/core/random.hpp>
#include <articulate/imgproc/sobel.hpp>
#include <articulate/sim/colour_camera.hpp>
#include <articulate/sim/scene.hpp>

#include <cmath>
#include <string_view>

namespace articulate::sim {

struct stereo_options {
  /// Distance of the right camera along +x: metres, default 0.12 (a Bumblebee-like rig),
  /// range (0, inf).
  double baseline = 0.12;
  /// r of the (2 r + 1)^2 matching window: pixels, default 3, range [0, 15].
  int window_radius = 3;
  /// Mean Sobel magnitude a window needs to match: grey levels, default 10, range
  /// [0, inf); 0 matches everywhere.
  double min_texture = 10.0;
  /// Sub-pixel matching error sigma: pixels, default 0.1, range [0, inf).
  double disparity_noise = 0.1;
  /// Disparities below this (farther points) are not matched: pixels, default 1, range
  /// [0, inf).
  double min_disparity = 1.0;

  void validate(std::string_view where = "articulate::sim::stereo_options") const {
    require(std::isfinite(baseline) && baseline > 0, where, "baseline", "must be finite and > 0",
            baseline);
    require(window_radius >= 0 && window_radius <= 15, where, "window_radius", "must be in [0, 15]",
            window_radius);
    require(std::isfinite(min_texture) && min_texture >= 0, where, "min_texture",
            "must be finite and >= 0", min_texture);
    require(std::isfinite(disparity_noise) && disparity_noise >= 0, where, "disparity_noise",
            "must be finite and >= 0", disparity_noise);
    require(std::isfinite(min_disparity) && min_disparity >= 0, where, "min_disparity",
            "must be finite and >= 0", min_disparity);
  }
};

/// Mean over the (2 r + 1)^2 window (clipped at the borders) of a float image, via an
/// integral image.
[[nodiscard]] inline image<float> box_mean(const image<float>& in, int radius) {
  const index_t w = in.cols(), h = in.rows();
  image<double> sum = image<double>::Zero(h + 1, w + 1);
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x)
      sum(y + 1, x + 1) = static_cast<double>(in(y, x)) + sum(y, x + 1) + sum(y + 1, x) - sum(y, x);
  image<float> out(h, w);
  const index_t r = radius;
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x) {
      const index_t x0 = std::max<index_t>(0, x - r), x1 = std::min<index_t>(w, x + r + 1);
      const index_t y0 = std::max<index_t>(0, y - r), y1 = std::min<index_t>(h, y + r + 1);
      const double s = sum(y1, x1) - sum(y0, x1) - sum(y1, x0) + sum(y0, x0);
      out(y, x) = static_cast<float>(s / static_cast<double>((x1 - x0) * (y1 - y0)));
    }
  return out;
}

/// Disparity (px, 0 = hole) of the left camera of `left_camera` for scene `s`. The texture
/// that decides where matching works is measured on the noise-free left image (pixel
/// noise does not help a real matcher), rendered here with `a` and `light`.
template <bit_engine Engine>
[[nodiscard]] image<float> render_disparity(const stereo_options& o,
                                            const colour_options& left_camera, const scene& s,
                                            const appearance& a, const illumination& light,
                                            Engine& engine) {
  constexpr std::string_view where = "articulate::sim::render_disparity";
  o.validate(where);
  colour_options clean = left_camera;
  clean.pixel_noise = 0;
  random_engine unused(0);  // no noise is drawn with pixel_noise = 0
  const image<colour8> left = render_colour(clean, s, a, light, unused);
  const pinhole_camera cam = left_camera.camera();
  image<float> grey(cam.height, cam.width);
  for (index_t y = 0; y < cam.height; ++y)
    for (index_t x = 0; x < cam.width; ++x) {
      const colour8 c = left(y, x);
      grey(y, x) = 0.299f * c.r + 0.587f * c.g + 0.114f * c.b;
    }
  const image<float> texture = box_mean(sobel_magnitude(grey), o.window_radius);
  const Eigen::Vector3d right_centre(o.baseline, 0, 0);
  image<float> d(cam.height, cam.width);
  const camera_view view(s, cam);
  for (index_t y = 0; y < cam.height; ++y)
    for (index_t x = 0; x < cam.width; ++x) {
      const double noise = normal(engine);  // drawn for every pixel: scene-independent stream
      d(y, x) = 0;
      const scene_hit h =
          view.cast(camera_ray(cam, static_cast<double>(x), static_cast<double>(y)));
      if (!h.hit() || texture(y, x) < o.min_texture) continue;
      const double disparity = cam.fx * o.baseline / h.t;
      if (disparity < o.min_disparity || static_cast<double>(x) - disparity < 0) continue;
      if (segment_blocked(s, h.point + 1e-6 * h.normal, right_centre)) continue;  // half-occluded
      d(y, x) = static_cast<float>(disparity + o.disparity_noise * noise);
    }
  return d;
}

}  // namespace articulate::sim
