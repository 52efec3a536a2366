#pragma once
// Pictorial structures (Felzenszwalb & Huttenlocher, thesis ref. [24]; used by sec. 3.2.2,
// eq. 3.2): parts with states (x, y, theta), a part cost per state on a grid, and between
// a parent and each child a quadratic deformation cost
//   k_x (x_c - x_p - d_x(theta_p))^2 + k_y (y_c - y_p - d_y(theta_p))^2 + k_t dt(theta_c, theta_p +
//   d_t)^2
// where (d_x, d_y)(theta_p) is the child's rest offset rotated by the parent's orientation
// (rounded to pixels) and dt the circular distance in orientation bins. The minimisation
// over the child position is a 2-D generalized distance transform (GDT, articulate/distance),
// which makes each edge linear in the number of positions; the one over orientation is
// exhaustive (bins are few). The result holds, for every root state, the best cost of the
// whole model with the root there and the arg-min pointers to rebuild the children: sec.
// 3.2.2 reads it at the face location rather than taking the global optimum.

#include <articulate/core/coordinates.hpp>
#include <articulate/core/error.hpp>
#include <articulate/core/image.hpp>
#include <articulate/distance/generalized_distance_transform.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>
#include <string_view>
#include <vector>

namespace articulate::search {

/// One part. Part 0 is the root (parent = -1); every other part's parent has a lower index.
struct ps_part {
  index_t parent = -1;
  point2d rest_offset = point2d::Zero();  ///< child - parent at the parent's theta = 0 (pixels)
  index_t rest_dtheta = 0;                ///< theta_c - theta_p at rest (bins)
  float k_x = 0.05f, k_y = 0.05f;         ///< stiffness per pixel^2
  float k_theta = 1.0f;                   ///< stiffness per bin^2
};

struct ps_state {
  index_t x = 0, y = 0, theta = 0;
  friend bool operator==(const ps_state&, const ps_state&) = default;
};

struct ps_result {
  index_t width = 0, height = 0, thetas = 0;
  std::vector<image<float>> root_cost;  ///< [theta](y, x): best energy with the root at that state
  ps_state best{};                      ///< global optimum of the root
  float best_cost = std::numeric_limits<float>::infinity();
  std::size_t gdt_calls = 0;
  // arg[part][theta_p] (y_p, x_p) -> packed child state (theta * h + y) * w + x, -1 if none.
  std::vector<std::vector<image<std::int32_t>>> arg;
  std::vector<index_t> parents;

  /// The best configuration (a state per part) given the root state.
  [[nodiscard]] std::vector<ps_state> configuration(const ps_state& root) const {
    std::vector<ps_state> out(parents.size());
    out[0] = root;
    for (std::size_t i = 1; i < parents.size(); ++i) {
      const ps_state& p = out[static_cast<std::size_t>(parents[i])];
      const std::int32_t a = arg[i][static_cast<std::size_t>(p.theta)](p.y, p.x);
      if (a < 0) return {};
      const index_t wh = width * height;
      out[i] = ps_state{a % width, (a % wh) / width, a / wh};
    }
    return out;
  }
};

/// The energy of a full configuration (sum of part costs and deformations): the oracle the
/// tests compare with, and a way to score a configuration found elsewhere.
[[nodiscard]] inline double ps_energy(const std::vector<ps_part>& parts,
                                      const std::vector<std::vector<image<float>>>& cost,
                                      const std::vector<ps_state>& s) {
  const auto thetas = static_cast<index_t>(cost[0].size());
  double e = 0.0;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    e += static_cast<double>(cost[i][static_cast<std::size_t>(s[i].theta)](s[i].y, s[i].x));
    if (i == 0) continue;
    const ps_part& pt = parts[i];
    const ps_state& p = s[static_cast<std::size_t>(pt.parent)];
    const double t =
        2.0 * std::numbers::pi * static_cast<double>(p.theta) / static_cast<double>(thetas);
    const double dx =
        std::round(std::cos(t) * pt.rest_offset.x() - std::sin(t) * pt.rest_offset.y());
    const double dy =
        std::round(std::sin(t) * pt.rest_offset.x() + std::cos(t) * pt.rest_offset.y());
    const double ex = static_cast<double>(s[i].x - p.x) - dx,
                 ey = static_cast<double>(s[i].y - p.y) - dy;
    index_t dt = ((s[i].theta - p.theta - pt.rest_dtheta) % thetas + thetas) % thetas;
    dt = std::min(dt, thetas - dt);
    e += static_cast<double>(pt.k_x) * ex * ex + static_cast<double>(pt.k_y) * ey * ey +
         static_cast<double>(pt.k_theta) * static_cast<double>(dt * dt);
  }
  return e;
}

/// Minimises the pictorial-structure energy. cost[i][theta] is part i's cost image (all the
/// same size, +inf allowed for forbidden states). Throws naming 'parts' or 'cost'.
[[nodiscard]] inline ps_result pictorial_structures(
    const std::vector<ps_part>& parts, const std::vector<std::vector<image<float>>>& cost) {
  constexpr std::string_view where = "articulate::search::pictorial_structures";
  require(!parts.empty(), where, "parts", "must hold at least one part", 0);
  require(cost.size() == parts.size(), where, "cost", "must hold one entry per part", cost.size());
  require(parts[0].parent == -1, where, "parts", "part 0 must be the root (parent -1)",
          parts[0].parent);
  const auto thetas = static_cast<index_t>(cost[0].size());
  require(thetas > 0, where, "cost", "must hold at least one orientation per part", thetas);
  const index_t w = cost[0][0].cols(), h = cost[0][0].rows();
  require(w > 0 && h > 0, where, "cost", "images must not be empty", w);
  for (std::size_t i = 0; i < parts.size(); ++i) {
    require(static_cast<index_t>(cost[i].size()) == thetas, where, "cost",
            "must have the same orientations for every part", cost[i].size());
    for (const auto& c : cost[i])
      require(c.cols() == w && c.rows() == h, where, "cost", "images must all be the same size",
              std::to_string(c.cols()) + "x" + std::to_string(c.rows()));
    if (i == 0) continue;
    const ps_part& p = parts[i];
    require(p.parent >= 0 && p.parent < static_cast<index_t>(i), where, "parts",
            "parent must be an earlier part (part " + std::to_string(i) + ")", p.parent);
    require(std::isfinite(p.k_x) && std::isfinite(p.k_y) && std::isfinite(p.k_theta) &&
                p.k_x >= 0.0f && p.k_y >= 0.0f && p.k_theta >= 0.0f,
            where, "parts", "stiffness must be finite and >= 0", p.k_x);
    require(std::isfinite(p.rest_offset.x()) && std::isfinite(p.rest_offset.y()), where, "parts",
            "rest_offset must be finite", p.rest_offset.x());
  }
  const std::size_t n = parts.size();
  ps_result r;
  r.width = w;
  r.height = h;
  r.thetas = thetas;
  r.parents.resize(n);
  for (std::size_t i = 0; i < n; ++i) r.parents[i] = parts[i].parent;
  r.arg.assign(n, {});
  // S[i][theta]: part i's cost plus its children's messages (filled leaves first).
  std::vector<std::vector<image<float>>> s(n);
  for (std::size_t i = 0; i < n; ++i) s[i] = cost[i];
  constexpr float inf = std::numeric_limits<float>::infinity();
  for (std::size_t i = n - 1; i >= 1; --i) {
    const ps_part& pt = parts[i];
    // Anchor offsets per parent orientation, and the padding that keeps anchors in range.
    std::vector<point2i> d(static_cast<std::size_t>(thetas));
    index_t pad = 0;
    for (index_t t = 0; t < thetas; ++t) {
      const double a =
          2.0 * std::numbers::pi * static_cast<double>(t) / static_cast<double>(thetas);
      d[static_cast<std::size_t>(t)] = point2i(
          static_cast<index_t>(
              std::lround(std::cos(a) * pt.rest_offset.x() - std::sin(a) * pt.rest_offset.y())),
          static_cast<index_t>(
              std::lround(std::sin(a) * pt.rest_offset.x() + std::cos(a) * pt.rest_offset.y())));
      pad = std::max({pad, std::abs(d[static_cast<std::size_t>(t)].x()),
                      std::abs(d[static_cast<std::size_t>(t)].y())});
    }
    // Min-convolution step: B[theta_c](q) = min_x' S_c(x', theta_c) + k_x (x' - q)^2 + ...
    // over the padded plane (anchors may fall outside the image), via the GDT.
    const index_t pw = w + 2 * pad, ph = h + 2 * pad;
    std::vector<image<float>> b(static_cast<std::size_t>(thetas));
    std::vector<image<std::int32_t>> barg(static_cast<std::size_t>(thetas));
    for (index_t t = 0; t < thetas; ++t) {
      image<float> padded = image<float>::Constant(ph, pw, inf);
      padded.block(pad, pad, h, w) = s[i][static_cast<std::size_t>(t)];
      b[static_cast<std::size_t>(t)].resize(ph, pw);
      barg[static_cast<std::size_t>(t)].resize(ph, pw);
      generalized_distance_transform(padded, view(b[static_cast<std::size_t>(t)]),
                                     view(barg[static_cast<std::size_t>(t)]),
                                     gdt_options{pt.k_x, 0.0f, pt.k_y, 0.0f});
      ++r.gdt_calls;
    }
    // Message to the parent: min over theta_c of the angular cost + B at the anchor.
    auto& parent_s = s[static_cast<std::size_t>(pt.parent)];
    r.arg[i].assign(static_cast<std::size_t>(thetas), image<std::int32_t>::Constant(h, w, -1));
    for (index_t tp = 0; tp < thetas; ++tp) {
      const point2i dd = d[static_cast<std::size_t>(tp)];
      auto& arg = r.arg[i][static_cast<std::size_t>(tp)];
      for (index_t y = 0; y < h; ++y)
        for (index_t x = 0; x < w; ++x) {
          float best = inf;
          std::int32_t best_arg = -1;
          const index_t ax = x + dd.x() + pad, ay = y + dd.y() + pad;
          for (index_t tc = 0; tc < thetas; ++tc) {
            index_t dt = ((tc - tp - pt.rest_dtheta) % thetas + thetas) % thetas;
            dt = std::min(dt, thetas - dt);
            const float v =
                b[static_cast<std::size_t>(tc)](ay, ax) + pt.k_theta * static_cast<float>(dt * dt);
            if (v < best) {
              const std::int32_t q = barg[static_cast<std::size_t>(tc)](ay, ax);
              if (q < 0) continue;
              best = v;
              const index_t qx = q % pw - pad, qy = q / pw - pad;
              best_arg = static_cast<std::int32_t>((tc * h + qy) * w + qx);
            }
          }
          parent_s[static_cast<std::size_t>(tp)](y, x) += best;
          arg(y, x) = best_arg;
        }
    }
  }
  r.root_cost = s[0];
  for (index_t t = 0; t < thetas; ++t)
    for (index_t y = 0; y < h; ++y)
      for (index_t x = 0; x < w; ++x)
        if (r.root_cost[static_cast<std::size_t>(t)](y, x) < r.best_cost) {
          r.best_cost = r.root_cost[static_cast<std::size_t>(t)](y, x);
          r.best = ps_state{x, y, t};
        }
  return r;
}

}  // namespace articulate::search
