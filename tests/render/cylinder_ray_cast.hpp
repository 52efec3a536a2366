#pragma once
// The render tests' oracle: an analytic ray cast against a closed cylinder.

#include <articulate/core/camera.hpp>
#include <articulate/core/image.hpp>
#include <articulate/core/rect.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace articulate::test {

// Oracle: the nearest intersection of the pixel centre's ray with the closed cylinder of
// axis a -> b and radius r (side surface and both flat end caps), as a depth; nothing when
// the ray misses it.
inline std::optional<double> ray_cast(const pinhole_camera& cam, index_t x, index_t y,
                                      const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                      double r) {
  const Eigen::Vector3d w((static_cast<double>(x) - cam.cx) / cam.fx,
                          (static_cast<double>(y) - cam.cy) / cam.fy, 1.0);  // depth = t
  const double length = (b - a).norm();
  const Eigen::Vector3d u = (b - a) / length;
  double best = std::numeric_limits<double>::infinity();
  // Side: |perp(t w - a)| = r, with the hit between the caps.
  const Eigen::Vector3d wp = w - w.dot(u) * u, ap = a - a.dot(u) * u;
  const double qa = wp.dot(wp), qb = -2 * wp.dot(ap), qc = ap.dot(ap) - r * r;
  const double disc = qb * qb - 4 * qa * qc;
  if (qa > 0 && disc >= 0)
    for (const double t :
         {(-qb - std::sqrt(disc)) / (2 * qa), (-qb + std::sqrt(disc)) / (2 * qa)}) {
      const double s = (t * w - a).dot(u);
      if (t > 0 && s >= 0 && s <= length) best = std::min(best, t);
    }
  // Caps: (t w - c) . u = 0 with |t w - c| <= r.
  for (const Eigen::Vector3d& c : {a, b}) {
    const double den = w.dot(u);
    if (std::fabs(den) < 1e-15) continue;
    const double t = c.dot(u) / den;
    if (t > 0 && (t * w - c).norm() <= r) best = std::min(best, t);
  }
  if (std::isfinite(best)) return best;
  return std::nullopt;
}

// The pixels that can see the cylinder: the projections of both end spheres, padded.
inline rect oracle_region(const pinhole_camera& cam, const Eigen::Vector3d& a,
                          const Eigen::Vector3d& b, double r) {
  rect box{};
  for (const Eigen::Vector3d& c : {a, b}) {
    const point2d p = cam.project(c);
    const double h = cam.fx * r / (c.z() - r) + 3;
    box = unite(box, rect{static_cast<index_t>(std::floor(p.x() - h)),
                          static_cast<index_t>(std::floor(p.y() - h)),
                          static_cast<index_t>(2 * h + 2), static_cast<index_t>(2 * h + 2)});
  }
  return intersect(box, rect{0, 0, cam.width, cam.height});
}

}  // namespace articulate::test
