#pragma once
// Exact ray intersections with the convex solids the synthetic scenes are made of.
//
// The data generator must not render people with the range tracker's own body (sec. 7.2
// models limbs as fixed-width cylinders rasterised as triangle pairs, hands as squares),
// otherwise every estimator would be tested on exactly its own model. Bodies here are
// built from smoother solids instead -- tapered capsules ("round cones": the convex hull
// of two balls), ellipsoids and oriented boxes -- intersected analytically per ray.
//
// Every solid is convex, so a ray meets it in one interval [t_in, t_out]; intersect()
// returns that interval and the outward normal at the entry. Rays need not be unit
// length: a camera ray (x', y', 1) gives t = depth z directly.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>

namespace articulate::sim {

/// A ray origin + t * direction (direction need not be unit length).
struct ray {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();
  [[nodiscard]] Eigen::Vector3d at(double t) const { return origin + t * direction; }
};

/// The parameter interval where a ray is inside a solid, and the outward normal at t_in.
/// An empty interval (t_in > t_out, t_in = +inf) means the ray misses.
struct ray_interval {
  double t_in = std::numeric_limits<double>::infinity();
  double t_out = -std::numeric_limits<double>::infinity();
  Eigen::Vector3d normal_in = Eigen::Vector3d::Zero();
  [[nodiscard]] bool hit() const noexcept { return t_in <= t_out; }
};

namespace detail {

/// Roots of a t^2 + 2 h t + c = 0 (a > 0); false when there is no real root.
inline bool half_quadratic(double a, double h, double c, double& t0, double& t1) {
  const double disc = h * h - a * c;
  if (!(disc >= 0) || !(a > 0)) return false;
  const double s = std::sqrt(disc);
  // Numerically stable pair (no cancellation between -h and s).
  const double q = h >= 0 ? -(h + s) : -(h - s);
  if (q == 0) {
    t0 = t1 = 0;
    return true;
  }
  t0 = q / a;
  t1 = c / q;
  if (t0 > t1) std::swap(t0, t1);
  return true;
}

}  // namespace detail

/// A ball (centre, radius).
struct sphere {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius = 1;

  [[nodiscard]] ray_interval intersect(const ray& r) const {
    ray_interval out;
    const Eigen::Vector3d m = r.origin - centre;
    double t0 = 0, t1 = 0;
    if (!detail::half_quadratic(r.direction.squaredNorm(), m.dot(r.direction),
                                m.squaredNorm() - radius * radius, t0, t1))
      return out;
    out.t_in = t0;
    out.t_out = t1;
    out.normal_in = (r.at(t0) - centre) / radius;
    return out;
  }
};

/// A tapered capsule: the convex hull of ball (a, radius_a) and ball (b, radius_b), i.e.
/// two spherical ends joined by the cone tangent to both. Limbs taper from the shoulder
/// to the elbow and from the elbow to the wrist; a fixed-width cylinder cannot.
struct round_cone {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::UnitY();
  double radius_a = 0.05;
  double radius_b = 0.04;

  [[nodiscard]] ray_interval intersect(const ray& r) const {
    const Eigen::Vector3d axis = b - a;
    const double length = axis.norm();
    // One ball inside the other: the hull is the bigger ball.
    if (length <= std::abs(radius_a - radius_b)) {
      return radius_a >= radius_b ? sphere{a, radius_a}.intersect(r)
                                  : sphere{b, radius_b}.intersect(r);
    }
    ray_interval out;
    auto take = [&](double t, const Eigen::Vector3d& normal) {
      if (t < out.t_in) {
        out.t_in = t;
        out.normal_in = normal;
      }
      out.t_out = std::max(out.t_out, t);
    };
    // The hull is convex and every candidate point below lies in it (on the boundary of
    // one of its three pieces), so the ray's interval is [min, max] of the candidates.
    for (const sphere& s : {sphere{a, radius_a}, sphere{b, radius_b}}) {
      const ray_interval i = s.intersect(r);
      if (!i.hit()) continue;
      take(i.t_in, i.normal_in);
      take(i.t_out, (r.at(i.t_out) - s.centre) / s.radius);
    }
    // Lateral surface: in the meridian plane (s along the axis from a, rho from it) the
    // tangent line is s sin(alpha) + rho cos(alpha) = radius_a, sin(alpha) = (ra - rb) / L.
    const Eigen::Vector3d w = axis / length;
    const double sin_a = (radius_a - radius_b) / length;
    const double cos2 = 1 - sin_a * sin_a;
    const Eigen::Vector3d m = r.origin - a;
    const double ds = r.direction.dot(w), ms = m.dot(w);
    // (|q|^2 - s^2) cos^2 = (ra - s sin)^2 with q = m + t d, s = ms + t ds.
    const double qa = cos2 * (r.direction.squaredNorm() - ds * ds) - sin_a * sin_a * ds * ds;
    const double qh = cos2 * (m.dot(r.direction) - ms * ds) + sin_a * ds * (radius_a - sin_a * ms);
    const double qc =
        cos2 * (m.squaredNorm() - ms * ms) - (radius_a - sin_a * ms) * (radius_a - sin_a * ms);
    double roots[2];
    int count = 0;
    if (std::abs(qa) > 1e-14) {
      double t0 = 0, t1 = 0;
      const double sgn = qa > 0 ? 1.0 : -1.0;
      if (detail::half_quadratic(sgn * qa, sgn * qh, sgn * qc, t0, t1)) {
        roots[0] = t0;
        roots[1] = t1;
        count = 2;
      }
    } else if (std::abs(qh) > 0) {
      roots[0] = -qc / (2 * qh);
      count = 1;
    }
    const double s_lo = radius_a * sin_a, s_hi = length + radius_b * sin_a;
    for (int k = 0; k < count; ++k) {
      const double t = roots[k];
      const double s = ms + t * ds;
      if (s < s_lo || s > s_hi || radius_a - s * sin_a < 0)
        continue;  // other nappe / off the frustum
      const Eigen::Vector3d q = m + t * r.direction;
      Eigen::Vector3d radial = q - s * w;
      const double rho = radial.norm();
      if (rho <= 0) continue;
      radial /= rho;
      take(t, std::sqrt(cos2) * radial + sin_a * w);
    }
    return out;
  }
};

/// An ellipsoid with semi-axes `radii` along the columns of `axes` (a rotation).
struct ellipsoid {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  Eigen::Vector3d radii = Eigen::Vector3d::Ones();

  [[nodiscard]] ray_interval intersect(const ray& r) const {
    ray_interval out;
    // In the frame where the ellipsoid is the unit ball.
    const Eigen::Vector3d o = (axes.transpose() * (r.origin - centre)).cwiseQuotient(radii);
    const Eigen::Vector3d d = (axes.transpose() * r.direction).cwiseQuotient(radii);
    double t0 = 0, t1 = 0;
    if (!detail::half_quadratic(d.squaredNorm(), o.dot(d), o.squaredNorm() - 1, t0, t1)) return out;
    out.t_in = t0;
    out.t_out = t1;
    const Eigen::Vector3d local = o + t0 * d;  // on the unit sphere
    out.normal_in = (axes * local.cwiseQuotient(radii)).normalized();
    return out;
  }
};

/// A box with half-extents `half` along the columns of `axes` (a rotation).
struct oriented_box {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  Eigen::Vector3d half = Eigen::Vector3d::Ones();

  [[nodiscard]] ray_interval intersect(const ray& r) const {
    ray_interval out;
    const Eigen::Vector3d o = axes.transpose() * (r.origin - centre);
    const Eigen::Vector3d d = axes.transpose() * r.direction;
    double lo = -std::numeric_limits<double>::infinity(),
           hi = std::numeric_limits<double>::infinity();
    int entry_axis = 0;
    double entry_sign = 0;
    for (int k = 0; k < 3; ++k) {
      if (d[k] == 0) {
        if (std::abs(o[k]) > half[k]) return out;
        continue;
      }
      double t0 = (-half[k] - o[k]) / d[k], t1 = (half[k] - o[k]) / d[k];
      double sign = -1;  // entering through the -half face
      if (t0 > t1) {
        std::swap(t0, t1);
        sign = 1;
      }
      if (t0 > lo) {
        lo = t0;
        entry_axis = k;
        entry_sign = sign;
      }
      hi = std::min(hi, t1);
    }
    if (lo > hi) return out;
    out.t_in = lo;
    out.t_out = hi;
    out.normal_in = entry_sign * axes.col(entry_axis);
    return out;
  }
};

/// The half-space n.p <= offset (n unit length): walls and floors of a room seen from inside.
struct half_space {
  Eigen::Vector3d normal = -Eigen::Vector3d::UnitZ();  ///< outward (toward the viewer)
  double offset = -3;

  [[nodiscard]] ray_interval intersect(const ray& r) const {
    ray_interval out;
    const double nd = normal.dot(r.direction);
    const double no = normal.dot(r.origin) - offset;  // > 0: origin outside the solid
    if (nd == 0) {
      if (no <= 0) {
        out.t_in = -std::numeric_limits<double>::infinity();
        out.t_out = std::numeric_limits<double>::infinity();
      }
      return out;
    }
    const double t = -no / nd;
    if (nd < 0) {
      out.t_in = t;
      out.t_out = std::numeric_limits<double>::infinity();
      out.normal_in = normal;
    } else {
      out.t_in = -std::numeric_limits<double>::infinity();
      out.t_out = t;
      out.normal_in = -normal;
    }
    return out;
  }
};

}  // namespace articulate::sim
