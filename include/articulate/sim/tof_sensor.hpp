#pragma once
// A time-of-flight depth sensor like the SwissRanger SR3000 used in ch. 7 (176x144 pixels,
// 47.5 x 39.6 degree field of view, 20 MHz modulation).
//
// What the model reproduces, and why:
//  - Each pixel integrates the returned modulated light over its footprint and over the
//    exposure. The sensor measures the phase of the *sum* of the returned phasors, so a
//    pixel straddling a depth edge reports a range between foreground and background
//    ("flying pixels"), and a limb moving during the exposure smears ("motion blur",
//    the failure mode of sec. 7.4.3). Both come out of the same phasor sum over
//    subpixels x subframes below; nothing is faked per edge.
//  - The returned amplitude falls with the square of the range, with the cosine of the
//    incidence angle and with the surface's reflectivity. Range noise is Gaussian with
//    sigma = noise_at_reference / sqrt(relative amplitude) (photon shot noise: the phase
//    error is inversely proportional to the signal-to-noise ratio, which grows with the
//    square root of the collected signal), so it grows linearly with range on a given
//    surface and falls with amplitude.
//  - Pixels whose amplitude is below min_amplitude return nothing (0), and a fraction
//    dropout_rate of the pixels drop out at random (saturation, multipath, dead pixels).
// The sensor reports range along the pixel's ray; frames store depth z (metres, as every
// depth image of the library).

#include <articulate/core/camera.hpp>
#include <articulate/core/error.hpp>
#include <articulate/core/image.hpp>
#include <articulate/core/random.hpp>
#include <articulate/sim/scene.hpp>

#include <cmath>
#include <complex>
#include <numbers>
#include <span>
#include <string_view>
#include <vector>

namespace articulate::sim {

/// Defaults: the SR3000 of ch. 7.
struct tof_options {
  index_t width = 176;   ///< pixels, default 176 (SR3000), range [1, 4096]
  index_t height = 144;  ///< pixels, default 144 (SR3000), range [1, 4096]
  /// Horizontal field of view: radians, default 47.5 degrees (SR3000), range (0, 3).
  double horizontal_fov = 47.5 * std::numbers::pi / 180;
  /// Hz, default 20e6 (SR3000: 7.5 m unambiguous range c / 2f), range (0, inf).
  double modulation_frequency = 20e6;
  /// Range sigma at relative amplitude 1: metres, default 0.008, range [0, inf); 0 gives
  /// noise-free ranges.
  double noise_at_reference = 0.008;
  /// Relative amplitude 1 = a surface of reference_reflectivity facing the sensor at this
  /// range: metres, default 2 (the middle of ch. 7's working
  /// range), range (0, inf).
  double reference_range = 2.0;
  /// ... of this reflectivity: a fraction, default 0.8, range (0, inf).
  double reference_reflectivity = 0.8;
  /// Relative amplitude below which a pixel returns nothing (0): default 0.03, range
  /// [0, inf); 0 keeps every return.
  double min_amplitude = 0.03;
  /// Fraction of pixels lost at random: default 0.002, range [0, 1].
  double dropout_rate = 0.002;
  /// Samples per pixel side (edge mixing, flying pixels): count, default 2, range [1, 8].
  int subpixels = 2;
  /// Scenes the caller renders per frame (motion blur): count, default 3, range [1, 16].
  int subframes = 3;

  void validate(std::string_view where = "articulate::sim::tof_options") const {
    require(width > 0 && width <= 4096, where, "width", "must be in [1, 4096]", width);
    require(height > 0 && height <= 4096, where, "height", "must be in [1, 4096]", height);
    require(std::isfinite(horizontal_fov) && horizontal_fov > 0 && horizontal_fov < 3, where,
            "horizontal_fov", "must be in (0, 3) radians", horizontal_fov);
    require(std::isfinite(modulation_frequency) && modulation_frequency > 0, where,
            "modulation_frequency", "must be finite and > 0", modulation_frequency);
    require(std::isfinite(noise_at_reference) && noise_at_reference >= 0, where,
            "noise_at_reference", "must be finite and >= 0", noise_at_reference);
    require(std::isfinite(reference_range) && reference_range > 0, where, "reference_range",
            "must be finite and > 0", reference_range);
    require(std::isfinite(reference_reflectivity) && reference_reflectivity > 0, where,
            "reference_reflectivity", "must be finite and > 0", reference_reflectivity);
    require(std::isfinite(min_amplitude) && min_amplitude >= 0, where, "min_amplitude",
            "must be finite and >= 0", min_amplitude);
    require(std::isfinite(dropout_rate) && dropout_rate >= 0 && dropout_rate <= 1, where,
            "dropout_rate", "must be in [0, 1]", dropout_rate);
    require(subpixels >= 1 && subpixels <= 8, where, "subpixels", "must be in [1, 8]", subpixels);
    require(subframes >= 1 && subframes <= 16, where, "subframes", "must be in [1, 16]", subframes);
  }

  [[nodiscard]] pinhole_camera camera() const {
    return pinhole_camera::from_horizontal_fov(width, height, horizontal_fov);
  }

  /// Relative amplitude of a surface of reflectivity `rho` at range `r`, incidence cosine `c`.
  [[nodiscard]] double relative_amplitude(double rho, double r, double c) const {
    return rho / reference_reflectivity * std::abs(c) * (reference_range / r) *
           (reference_range / r);
  }

  /// The range noise sigma (m) at relative amplitude `a`.
  [[nodiscard]] double range_sigma(double a) const { return noise_at_reference / std::sqrt(a); }
};

/// One time-of-flight frame: depth z (m, 0 = no return) and relative amplitude.
struct tof_frame {
  image<float> depth;
  image<float> amplitude;
};

/// Renders a frame integrated over `subframe_scenes` (the scene at evenly spaced instants
/// of the exposure; options.subframes of them). Noise and dropouts come from `engine`.
template <bit_engine Engine>
[[nodiscard]] tof_frame render_tof(const tof_options& o, std::span<const scene> subframe_scenes,
                                   Engine& engine) {
  constexpr std::string_view where = "articulate::sim::render_tof";
  o.validate(where);
  require(subframe_scenes.size() == static_cast<std::size_t>(o.subframes), where, "subframe_scenes",
          "must hold options.subframes scenes", subframe_scenes.size());
  const pinhole_camera cam = o.camera();
  const double k = 4 * std::numbers::pi * o.modulation_frequency / 299792458.0;  // phase per metre
  tof_frame f{image<float>(o.height, o.width), image<float>(o.height, o.width)};
  const int n = o.subpixels;
  const double samples = static_cast<double>(n * n) * static_cast<double>(subframe_scenes.size());
  std::vector<camera_view> views;
  views.reserve(subframe_scenes.size());
  for (const scene& s : subframe_scenes) views.emplace_back(s, cam);
  for (index_t y = 0; y < o.height; ++y)
    for (index_t x = 0; x < o.width; ++x) {
      std::complex<double> sum = 0;
      double r_ref = -1;
      for (const camera_view& view : views)
        for (int sy = 0; sy < n; ++sy)
          for (int sx = 0; sx < n; ++sx) {
            const double px = static_cast<double>(x) + (sx + 0.5) / n - 0.5;
            const double py = static_cast<double>(y) + (sy + 0.5) / n - 0.5;
            const ray r = camera_ray(cam, px, py);
            const scene_hit h = view.cast(r);
            if (!h.hit()) continue;
            const double len = r.direction.norm();
            const double range = h.t * len;
            const double cosine = h.normal.dot(r.direction) / len;
            const double a = o.relative_amplitude(ir_reflectivity(h.what), range, cosine);
            if (r_ref < 0) r_ref = range;
            sum += std::polar(a, k * (range - r_ref));
          }
      const double amplitude = std::abs(sum) / samples;
      f.amplitude(y, x) = static_cast<float>(amplitude);
      // Draw the noise and the dropout for every pixel, returned or not, so that the
      // random stream (and thus every other pixel) does not depend on the scene.
      const double noise = normal(engine);
      const bool dropped = uniform01(engine) < o.dropout_rate;
      if (r_ref < 0 || amplitude < o.min_amplitude || amplitude <= 0 || dropped) {
        f.depth(y, x) = 0;
        continue;
      }
      const double range = r_ref + std::arg(sum) / k + o.range_sigma(amplitude) * noise;
      const double len =
          camera_ray(cam, static_cast<double>(x), static_cast<double>(y)).direction.norm();
      f.depth(y, x) = static_cast<float>(std::max(0.0, range / len));
    }
  return f;
}

}  // namespace articulate::sim
