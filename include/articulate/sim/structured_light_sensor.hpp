#pragma once
// A structured-light depth sensor like the Kinect v1 (640x480, IR projector 7.5 cm beside
// the IR camera).
//
// The Kinect triangulates a projected dot pattern: it measures disparity d = f b / z in
// steps of 1/8 pixel, so depth is quantised in steps of about z^2 / (8 f b), growing with
// the square of the distance; with f b = 580 px * 0.075 m that is 4.5 mm at 1.25 m and
// 10 mm at 1.9 m, the steps real Kinect v1 frames show. Disparity noise of sigma 0.07 px
// gives about 1.6 mm depth noise at 1 m and 4 cm at 5 m, as reported for the Kinect v1
// (Khoshelham and Elberink, Sensors 2012).
//
// Holes. A surface point the projector cannot see gets no pattern and no depth: with the
// projector to the camera's right (+x) this carves a shadow band at the left of every
// foreground object, exactly where the background is occluded from the projector; it is
// computed here by casting the point's ray back to the projector. Real frames also have
// isolated holes inside the person, modelled by random_hole_rate, and no depth beyond the
// working range.

#include <articulate/core/camera.hpp>
#include <articulate/core/error.hpp>
#include <articulate/core/image.hpp>
#include <articulate/core/random.hpp>
#include <articulate/sim/scene.hpp>

#include <cmath>
#include <string_view>

namespace articulate::sim {

/// Defaults: the Kinect v1.
struct structured_light_options {
  index_t width = 640;   ///< pixels, default 640, range [1, 4096]
  index_t height = 480;  ///< pixels, default 480, range [1, 4096]
  /// f: pixels, default 580 (Kinect v1 IR camera, about 580-594), range (0, inf).
  double focal_length = 580;
  /// b, projector to camera along +x: metres, default 0.075, range (0, inf).
  double baseline = 0.075;
  /// Disparity quantum: pixels, default 1/8 (the Kinect's sub-pixel disparity
  /// resolution), range (0, inf).
  double disparity_step = 0.125;
  /// Gaussian disparity sigma before quantisation: pixels, default 0.07 (the noise
  /// Khoshelham and Elberink report, see above), range [0, inf).
  double disparity_noise = 0.07;
  /// Nearer surfaces return nothing: metres, default 0.5, range (0, inf).
  double min_range = 0.5;
  /// Farther surfaces return nothing: metres, default 4.5, range (min_range, inf).
  double max_range = 4.5;
  /// Fraction of pixels turned into isolated holes at random: default 0.002 (of the
  /// order real frames show inside a person), range [0, 1].
  double random_hole_rate = 0.002;

  void validate(std::string_view where = "articulate::sim::structured_light_options") const {
    require(width > 0 && width <= 4096, where, "width", "must be in [1, 4096]", width);
    require(height > 0 && height <= 4096, where, "height", "must be in [1, 4096]", height);
    require(std::isfinite(focal_length) && focal_length > 0, where, "focal_length",
            "must be finite and > 0", focal_length);
    require(std::isfinite(baseline) && baseline > 0, where, "baseline", "must be finite and > 0",
            baseline);
    require(std::isfinite(disparity_step) && disparity_step > 0, where, "disparity_step",
            "must be finite and > 0", disparity_step);
    require(std::isfinite(disparity_noise) && disparity_noise >= 0, where, "disparity_noise",
            "must be finite and >= 0", disparity_noise);
    require(std::isfinite(min_range) && min_range > 0, where, "min_range", "must be finite and > 0",
            min_range);
    require(std::isfinite(max_range) && max_range > min_range, where, "max_range",
            "must be > min_range", max_range);
    require(std::isfinite(random_hole_rate) && random_hole_rate >= 0 && random_hole_rate <= 1,
            where, "random_hole_rate", "must be in [0, 1]", random_hole_rate);
  }

  [[nodiscard]] pinhole_camera camera() const {
    return pinhole_camera{focal_length,
                          focal_length,
                          0.5 * static_cast<double>(width - 1),
                          0.5 * static_cast<double>(height - 1),
                          width,
                          height};
  }

  /// The depth quantisation step (m) at depth z: dz = z^2 step / (f b) to first order.
  [[nodiscard]] double depth_step(double z) const {
    return z * z * disparity_step / (focal_length * baseline);
  }

  /// The depth the sensor reports for a (noise-free) disparity d in px.
  [[nodiscard]] double quantised_depth(double disparity) const {
    const double level = std::round(disparity / disparity_step);
    return level > 0 ? focal_length * baseline / (level * disparity_step) : 0.0;
  }
};

/// Renders one structured-light frame: depth z in metres, 0 = no return.
template <bit_engine Engine>
[[nodiscard]] image<float> render_structured_light(const structured_light_options& o,
                                                   const scene& s, Engine& engine) {
  o.validate("articulate::sim::render_structured_light");
  const pinhole_camera cam = o.camera();
  const Eigen::Vector3d projector(o.baseline, 0, 0);
  image<float> depth(o.height, o.width);
  const camera_view view(s, cam);
  for (index_t y = 0; y < o.height; ++y)
    for (index_t x = 0; x < o.width; ++x) {
      const double noise = normal(engine);  // drawn for every pixel: scene-independent stream
      const bool hole = uniform01(engine) < o.random_hole_rate;
      const scene_hit h =
          view.cast(camera_ray(cam, static_cast<double>(x), static_cast<double>(y)));
      depth(y, x) = 0;
      if (!h.hit() || hole || h.t < o.min_range || h.t > o.max_range) continue;
      // The projector must light the point: the surface must face it and nothing may lie between.
      if (h.normal.dot(projector - h.point) <= 0) continue;
      if (segment_blocked(s, h.point + 1e-6 * h.normal, projector)) continue;
      const double disparity = o.focal_length * o.baseline / h.t + o.disparity_noise * noise;
      depth(y, x) = static_cast<float>(o.quantised_depth(disparity));
    }
  return depth;
}

}  // namespace articulate::sim
