#pragma once
// Part costs and the fitness Psi (thesis eq. 4.1-4.2). Psi(X) = sum over edges (i, j) of
// -log P_part_ij(x^i, x^j, w^ij), with the masks M^i as hard constraints (a masked joint
// makes the configuration inadmissible, cost +inf). P_model is implicit in the
// relative-location sets (sec. 4.3), so alpha = 1.
//
// A part cost is any callable cost(parent_xy, child_xy, width) -> float taking integer
// pixels (point2i) or continuous points (point2f): the ready detectors of
// part_detectors.hpp and learned detectors (thesis ch. 5) plug in unchanged. A cost set
// gives the search one cost per edge: same_part_cost uses one detector for every limb,
// per_edge_part_costs one per child joint.

#include <articulate/core/coordinates.hpp>
#include <articulate/core/error.hpp>
#include <articulate/search/tree_model.hpp>

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <type_traits>
#include <utility>
#include <vector>

namespace articulate::search {

namespace detail {
// Eigen's converting constructors are unconstrained, so "invocable with point2i" is true for
// a callable taking point2f and then fails to compile. These proxies convert to exactly one
// point type (a second user conversion is not allowed), which makes the test exact.
struct as_point2i {
  operator const point2i&() const;  // NOLINT: declaration only, for concepts
};
struct as_point2f {
  operator const point2f&() const;  // NOLINT
};
template <class C>
concept takes_pixels =
    std::invocable<const C&, as_point2i, as_point2i, float> &&
    std::convertible_to<std::invoke_result_t<const C&, const point2i&, const point2i&, float>,
                        float>;
template <class C>
concept takes_points =
    std::invocable<const C&, as_point2f, as_point2f, float> &&
    std::convertible_to<std::invoke_result_t<const C&, const point2f&, const point2f&, float>,
                        float>;
}  // namespace detail

/// A part detector's negative log-likelihood on the limb rectangle from parent to child:
/// cost(parent_xy, child_xy, width) -> float with point2i or point2f positions.
template <class C>
concept part_cost = detail::takes_pixels<C> || detail::takes_points<C>;

/// Calls a part cost with integer pixels, converting to point2f when that is what it takes.
template <part_cost C>
[[nodiscard]] float call_part_cost(const C& c, const point2i& p, const point2i& q, float w) {
  if constexpr (detail::takes_pixels<C>)
    return static_cast<float>(c(p, q, w));
  else
    return static_cast<float>(c(point2f(p.cast<float>()), point2f(q.cast<float>()), w));
}

/// The per-edge costs the search evaluates: costs(child_joint, parent_xy, child_xy, width).
template <class S>
concept part_cost_set = requires(const S& s, index_t j, const point2i& p, float w) {
  { s(j, p, p, w) } -> std::convertible_to<float>;
};

/// Optional fast path: a detector that precomputes what it needs for one edge's offsets
/// (e.g. the rasterised rectangle per offset) and then scores (parent pixel, offset index).
template <class C>
concept bindable_part_cost =
    part_cost<C> && requires(const C& c, const std::vector<point2i>& offs, float w) {
      { c.bind(offs, w)(point2i(), std::size_t{0}) } -> std::convertible_to<float>;
    };

/// Optional batch path of a bound scorer: score_row(l, p0, count, out, stride) writes the
/// cost of offset l for the parents p0 + (k, 0), k < count, into out[k * stride] — the same
/// floats as calling the scorer one parent at a time (the search relies on that; tests
/// check it).
template <class B>
concept row_scorer =
    requires(const B& b, std::size_t l, const point2i& p, index_t count, float* out,
             std::ptrdiff_t stride) { b.score_row(l, p, count, out, stride); };

/// Optional batch path over every offset: score_block(p0, count, out, stride, wanted) writes
/// the cost of each offset l flagged in `wanted` (one byte per offset; null: every offset)
/// for the parents p0 + (k, 0), k < count, into out[k * stride + l] (the same floats as
/// score_row); the other offsets' entries get unspecified values.
template <class B>
concept block_scorer =
    requires(const B& b, const point2i& p, index_t count, float* out, std::ptrdiff_t stride,
             const std::uint8_t* wanted) { b.score_block(p, count, out, stride, wanted); };

/// Generic binding: calls the cost with (p, p + offsets[l], w).
template <part_cost C>
struct bound_part_cost {
  const C* cost;
  const std::vector<point2i>* offsets;
  float width;
  [[nodiscard]] float operator()(const point2i& p, std::size_t l) const {
    return call_part_cost(*cost, p, point2i(p + (*offsets)[l]), width);
  }
};

/// Binds one part cost to an edge: its fast path when it has one, else the generic call.
/// `templates`, when not null, are the edge's rasterised limb rectangles (the model's,
/// see limb::cached_templates), for a fast path that takes them: bind(offsets, w, templates)
/// (rectangle_colour_cost; it uses them only if they match offsets and w).
template <part_cost C>
[[nodiscard]] auto bind_part_cost(const C& c, const std::vector<point2i>& offsets, float w,
                                  const std::shared_ptr<const limb_template_set>& templates = {}) {
  if constexpr (requires { c.bind(offsets, w, templates)(point2i(), std::size_t{0}); })
    return c.bind(offsets, w, templates);
  else if constexpr (bindable_part_cost<C>)
    return c.bind(offsets, w);
  else
    return bound_part_cost<C>{&c, &offsets, w};
}

/// One detector for every limb.
template <part_cost C>
struct same_part_cost {
  C cost;
  [[nodiscard]] float operator()(index_t /*child*/, const point2i& p, const point2i& q,
                                 float w) const {
    return call_part_cost(cost, p, q, w);
  }
  [[nodiscard]] auto bind(index_t /*child*/, const std::vector<point2i>& offsets, float w,
                          const std::shared_ptr<const limb_template_set>& templates = {}) const {
    return bind_part_cost(cost, offsets, w, templates);
  }
};
template <class C>
same_part_cost(C) -> same_part_cost<C>;

/// One detector per edge, indexed by child joint (the root's entry is never called).
template <part_cost C>
/// Throws articulate::invalid_argument for a child with no entry (fewer costs than joints).
struct per_edge_part_costs {
  std::vector<C> costs;
  [[nodiscard]] float operator()(index_t child, const point2i& p, const point2i& q, float w) const {
    return call_part_cost(costs[checked(child)], p, q, w);
  }
  [[nodiscard]] auto bind(index_t child, const std::vector<point2i>& offsets, float w,
                          const std::shared_ptr<const limb_template_set>& templates = {}) const {
    return bind_part_cost(costs[checked(child)], offsets, w, templates);
  }

 private:
  [[nodiscard]] std::size_t checked(index_t child) const {
    require(child >= 0 && static_cast<std::size_t>(child) < costs.size(),
            "articulate::search::per_edge_part_costs", "costs",
            "must hold one cost per joint of the model (child index out of range)", child);
    return static_cast<std::size_t>(child);
  }
};
template <class C>
per_edge_part_costs(std::vector<C>) -> per_edge_part_costs<C>;

/// A zero cost: every admissible configuration is equally good (tests, masks only).
struct zero_part_cost {
  [[nodiscard]] float operator()(const point2i&, const point2i&, float) const noexcept {
    return 0.0f;
  }
};

/// A cost set's per-edge scorer (parent pixel, offset index) -> cost: the set's own bind()
/// when it has one (same_part_cost, per_edge_part_costs), else calls through the set.
template <part_cost_set S>
[[nodiscard]] auto bind_edge(const S& s, index_t child, const std::vector<point2i>& offsets,
                             float w,
                             const std::shared_ptr<const limb_template_set>& templates = {}) {
  if constexpr (requires { s.bind(child, offsets, w, templates)(point2i(), std::size_t{0}); }) {
    return s.bind(child, offsets, w, templates);
  } else if constexpr (requires { s.bind(child, offsets, w)(point2i(), std::size_t{0}); }) {
    return s.bind(child, offsets, w);
  } else {
    return [&s, child, &offsets, w](const point2i& p, std::size_t l) -> float {
      return static_cast<float>(s(child, p, point2i(p + offsets[l]), w));
    };
  }
}

/// Psi(X) of eq. 4.1-4.2 for a full configuration (positions indexed by joint): the sum of
/// the edge costs, +inf when a joint is masked out or outside the width x height image.
template <part_cost_set S>
[[nodiscard]] double fitness(const tree_model& model, const S& costs,
                             const std::vector<point2i>& positions, index_t width, index_t height) {
  const index_t n = model.tree.size();
  double psi = 0.0;
  for (index_t j = 0; j < n; ++j) {
    const auto& q = positions[static_cast<std::size_t>(j)];
    if (q.x() < 0 || q.y() < 0 || q.x() >= width || q.y() >= height ||
        !model.allowed(j, q.x(), q.y()))
      return std::numeric_limits<double>::infinity();
    if (j == model.tree.root()) continue;
    const auto& p = positions[static_cast<std::size_t>(model.tree.parent(j))];
    psi += static_cast<double>(costs(j, p, q, model.limbs[static_cast<std::size_t>(j)].width));
  }
  return psi;
}

}  // namespace articulate::search
