#pragma once
// The templates of one edge's offsets, and a plan for summing all of them at a parent.
//
// The search needs every offset's rectangle sum at every parent pixel (sec. 4.5: each
// partial fuses its child over the whole relative-location set R). Neighbouring offsets'
// rectangles mostly overlap, so sum(t) = sum(b) + sum(t \ b) - sum(b \ t) for a base
// template b summed before; the two differences are exact in the fixed-point prefix sums
// (row_prefix_sums.hpp) and take fewer runs than t (a difference costs its runs plus one
// for loading its base's sums).
//
// The bases form a tree: a virtual root (summing a template from scratch costs its own
// runs) and an edge between two templates costing their difference's runs, which is
// symmetric. A minimum spanning tree (Prim) therefore gives the cheapest order with each
// template after its base: for symmetric costs the cheapest arborescence from the root is
// the minimum spanning tree directed away from it. Only near templates are tried as bases
// (plan_neighbours).

#include <articulate/core/coordinates.hpp>
#include <articulate/search/limb_template.hpp>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <memory>
#include <mutex>
#include <typeindex>
#include <typeinfo>
#include <utility>
#include <vector>

namespace articulate::search {

/// A template's pixels as a base template's plus `plus` runs minus `minus` runs, all along
/// rows (dy, dx0, dx1) or all along columns (dx, dy0, dy1), like limb_template's runs.
struct limb_difference {
  bool by_columns = false;
  std::vector<limb_span> plus, minus;
  index_t lo_x = 0, hi_x = 0, lo_y = 0, hi_y = 0;  // bounding box of both templates
};

/// How to sum every template of an edge: order lists each template once, after its base;
/// base[l] < 0 sums template l from its own runs, else from base[l]'s sum and diff[l].
struct limb_sum_plan {
  std::vector<std::uint32_t> order;
  std::vector<std::int32_t> base;
  std::vector<limb_difference> diff;
};

namespace detail {
/// A template's pixels as one interval per row (axis 0) or per column (axis 1), lo..hi.
struct axis_intervals {
  index_t lo = 0;
  std::vector<std::pair<index_t, index_t>> iv;  // (first, last); first > last when empty
  [[nodiscard]] std::pair<index_t, index_t> at(index_t c) const {
    const index_t i = c - lo;
    if (i < 0 || i >= static_cast<index_t>(iv.size())) return {1, 0};
    return iv[static_cast<std::size_t>(i)];
  }
  [[nodiscard]] index_t hi() const { return lo + static_cast<index_t>(iv.size()) - 1; }
};

/// Both axes' intervals of a template: its runs, and the other axis by cross_runs.
inline std::pair<axis_intervals, axis_intervals> intervals_of(const limb_template& t) {
  axis_intervals along, across;  // along t's runs, and the other axis
  const index_t lo_a = t.by_columns ? t.lo_x : t.lo_y, hi_a = t.by_columns ? t.hi_x : t.hi_y;
  const index_t lo_c = t.by_columns ? t.lo_y : t.lo_x, hi_c = t.by_columns ? t.hi_y : t.hi_x;
  along.lo = lo_a;
  along.iv.assign(static_cast<std::size_t>(std::max<index_t>(0, hi_a - lo_a + 1)), {1, 0});
  for (const auto& r : t.runs) along.iv[static_cast<std::size_t>(r.dy - lo_a)] = {r.dx0, r.dx1};
  across.lo = lo_c;
  across.iv = cross_runs(t.runs, lo_c, hi_c, lo_a, hi_a);
  if (t.by_columns) return {std::move(across), std::move(along)};
  return {std::move(along), std::move(across)};
}

/// Calls f(sign, first, last) for the runs of interval a minus interval b (sign +1) and of
/// b minus a (sign -1).
template <class F>
void interval_difference(std::pair<index_t, index_t> a, std::pair<index_t, index_t> b, F&& f) {
  const bool ea = a.first > a.second, eb = b.first > b.second;
  if (ea && eb) return;
  if (eb || ea || a.second < b.first || b.second < a.first) {
    if (!ea) f(+1, a.first, a.second);
    if (!eb) f(-1, b.first, b.second);
    return;
  }
  // Overlapping: each end contributes what sticks out on one side.
  if (a.first < b.first) f(+1, a.first, b.first - 1);
  if (b.first < a.first) f(-1, b.first, a.first - 1);
  if (a.second > b.second) f(+1, b.second + 1, a.second);
  if (b.second > a.second) f(-1, a.second + 1, b.second);
}

/// The number of runs of t's pixels minus b's and of b's minus t's along one axis.
inline index_t difference_runs(const axis_intervals& t, const axis_intervals& b) {
  index_t n = 0;
  const index_t lo = std::max(t.lo, b.lo), hi = std::min(t.hi(), b.hi());
  // Lines where only one has pixels: one run each.
  n += std::max<index_t>(0, hi - lo + 1) > 0
           ? (std::max(t.hi(), b.hi()) - std::min(t.lo, b.lo) + 1) - (hi - lo + 1)
           : static_cast<index_t>(t.iv.size() + b.iv.size());
  for (index_t c = lo; c <= hi; ++c) {
    const auto x = t.iv[static_cast<std::size_t>(c - t.lo)],
               y = b.iv[static_cast<std::size_t>(c - b.lo)];
    if (x.first > x.second ||
        y.first > y.second) {  // not in a convex template; counted exactly anyway
      interval_difference(x, y, [&](int, index_t, index_t) { ++n; });
      continue;
    }
    // Two non-empty intervals: one run per end that differs (disjoint ones differ at both).
    n += (x.first != y.first ? 1 : 0) + (x.second != y.second ? 1 : 0);
  }
  return n;
}
}  // namespace detail

/// How many nearest templates (by the distance between bounding-box edges) plan_limb_sums
/// tries as bases of each: far ones differ in more runs than a template has, and trying all
/// makes the plan quadratic in the number of offsets.
inline constexpr std::size_t plan_neighbours = 24;

/// A cheap plan for summing every template of `ts` (see the header comment): the minimum
/// spanning tree over each template's plan_neighbours nearest. A difference counts one run
/// more than its runs, for loading the base's sums, so a template is derived only when that
/// saves work.
[[nodiscard]] inline limb_sum_plan plan_limb_sums(const std::vector<limb_template>& ts) {
  const std::size_t n = ts.size();
  limb_sum_plan plan;
  plan.base.assign(n, -1);
  plan.diff.resize(n);
  std::vector<std::pair<detail::axis_intervals, detail::axis_intervals>> iv;
  iv.reserve(n);
  for (const auto& t : ts) iv.push_back(detail::intervals_of(t));
  // Rows or columns in only one of two boxes are at least one run each: a lower bound on
  // the runs of a difference along each axis, and the distance that picks neighbours.
  const auto bound = [&](std::size_t i, std::size_t b, int axis) {
    return axis == 0 ? std::abs(ts[i].lo_y - ts[b].lo_y) + std::abs(ts[i].hi_y - ts[b].hi_y)
                     : std::abs(ts[i].lo_x - ts[b].lo_x) + std::abs(ts[i].hi_x - ts[b].hi_x);
  };
  std::vector<std::vector<std::uint32_t>> near(n);
  {
    std::vector<std::pair<index_t, std::uint32_t>> by_distance;
    for (std::size_t i = 0; i < n; ++i) {
      if (ts[i].runs.empty()) continue;
      by_distance.clear();
      for (std::size_t b = 0; b < n; ++b)
        if (b != i && !ts[b].runs.empty())
          by_distance.emplace_back(bound(i, b, 0) + bound(i, b, 1), static_cast<std::uint32_t>(b));
      const std::size_t k = std::min(plan_neighbours, by_distance.size());
      std::nth_element(by_distance.begin(), by_distance.begin() + static_cast<std::ptrdiff_t>(k),
                       by_distance.end());
      for (std::size_t u = 0; u < k; ++u) {  // both ways: the tree's edges are undirected
        near[i].push_back(by_distance[u].second);
        near[by_distance[u].second].push_back(static_cast<std::uint32_t>(i));
      }
    }
  }
  std::vector<index_t> key(n);
  std::vector<std::uint8_t> axis(n, 0), done(n, 0);  // axis: 0 rows, 1 columns
  for (std::size_t i = 0; i < n; ++i) key[i] = static_cast<index_t>(ts[i].runs.size());
  for (std::size_t step = 0; step < n; ++step) {
    std::size_t b = n;
    for (std::size_t i = 0; i < n; ++i)
      if (done[i] == 0 && (b == n || key[i] < key[b])) b = i;
    done[b] = 1;
    plan.order.push_back(static_cast<std::uint32_t>(b));
    for (const std::uint32_t i : near[b]) {
      if (done[i] != 0) continue;
      for (int a = 0; a < 2; ++a) {
        if (bound(i, b, a) + 1 >= key[i]) continue;
        const auto& ti = a == 0 ? iv[i].first : iv[i].second;
        const auto& tb = a == 0 ? iv[b].first : iv[b].second;
        const index_t cost = detail::difference_runs(ti, tb) + 1;
        if (cost < key[i]) {
          key[i] = cost;
          plan.base[i] = static_cast<std::int32_t>(b);
          axis[i] = static_cast<std::uint8_t>(a);
        }
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (plan.base[i] < 0) continue;
    const auto bi = static_cast<std::size_t>(plan.base[i]);
    limb_difference& d = plan.diff[i];
    d.by_columns = axis[i] == 1;
    d.lo_x = std::min(ts[i].lo_x, ts[bi].lo_x);
    d.hi_x = std::max(ts[i].hi_x, ts[bi].hi_x);
    d.lo_y = std::min(ts[i].lo_y, ts[bi].lo_y);
    d.hi_y = std::max(ts[i].hi_y, ts[bi].hi_y);
    const auto& ti = d.by_columns ? iv[i].second : iv[i].first;
    const auto& tb = d.by_columns ? iv[bi].second : iv[bi].first;
    const index_t lo = std::min(ti.lo, tb.lo), hi = std::max(ti.hi(), tb.hi());
    for (index_t c = lo; c <= hi; ++c)
      detail::interval_difference(ti.at(c), tb.at(c), [&](int sign, index_t first, index_t last) {
        (sign > 0 ? d.plus : d.minus).push_back({c, first, last});
      });
  }
  return plan;
}

/// A limb template compiled for one prefix-sum layout (basic_row_prefix_sums::compile):
/// per run the flat indices of the two prefix sums it subtracts, relative to the parent
/// pixel (same runs, same order), and its bounding box.
struct compiled_limb {
  bool by_columns = false;
  index_t lo_x = 0, hi_x = 0, lo_y = 0, hi_y = 0;
  std::vector<std::ptrdiff_t> taps;  // hi_0, lo_0, hi_1, lo_1, ...
};
/// An edge's templates and its plan's differences compiled for one layout.
struct compiled_limb_set {
  std::vector<compiled_limb> templates, differences;  // differences[l]: empty taps if none
};

/// The templates of every offset of one edge (make_limb_template(offsets[l], width)),
/// with the geometry they were made from and their sum plan: a model builds them once
/// (make_tree_model) and every search and detector bound to it reuses them, instead of
/// rasterising each limb again per frame and per stage. A set also remembers what is
/// derived from it (derived: its compilation per prefix-sum layout, its wprune table per
/// sigma), so a sequence's frames make those once: do not change the offsets, templates or
/// plan of a set once used (sets are shared as const; a copy starts with nothing derived).
struct limb_template_set {
  std::vector<point2i> offsets;
  double width = 0.0;
  std::vector<limb_template> templates;
  limb_sum_plan plan;

  limb_template_set() = default;
  limb_template_set(std::vector<point2i> offs, double w) : offsets(std::move(offs)), width(w) {
    templates.reserve(offsets.size());
    for (const auto& o : offsets) templates.push_back(make_limb_template(o, width));
    plan = plan_limb_sums(templates);
  }
  limb_template_set(const limb_template_set& o)
      : offsets(o.offsets), width(o.width), templates(o.templates), plan(o.plan) {}
  limb_template_set(limb_template_set&& o)  // not noexcept: the new memo allocates
      : offsets(std::move(o.offsets)),
        width(o.width),
        templates(std::move(o.templates)),
        plan(std::move(o.plan)) {}
  limb_template_set& operator=(limb_template_set o) {
    offsets = std::move(o.offsets);
    width = o.width;
    templates = std::move(o.templates);
    plan = std::move(o.plan);
    memo_ = std::make_shared<memo>();
    return *this;
  }
  ~limb_template_set() = default;
  /// True when these are the templates of (offs, w).
  [[nodiscard]] bool matches(const std::vector<point2i>& offs, double w) const {
    return w == width && offs == offsets;
  }
  /// Data derived from this set and `key` alone (e.g. its compilation for a prefix-sum
  /// layout, keyed by the layout's strides): make() on the first request for (T, key), the
  /// same object for the later ones; thread-safe.
  template <class T, class Make>
  [[nodiscard]] std::shared_ptr<const T> derived(std::array<std::int64_t, 2> key,
                                                 Make&& make) const {
    const std::lock_guard<std::mutex> lock(memo_->mutex);
    for (const auto& e : memo_->entries)
      if (e.type == std::type_index(typeid(T)) && e.key == key)
        return std::static_pointer_cast<const T>(e.value);
    auto value = std::make_shared<const T>(make());
    memo_->entries.push_back({std::type_index(typeid(T)), key, value});
    return value;
  }

 private:
  struct memo {
    struct entry {
      std::type_index type;
      std::array<std::int64_t, 2> key;
      std::shared_ptr<const void> value;
    };
    std::mutex mutex;
    std::vector<entry> entries;
  };
  std::shared_ptr<memo> memo_ = std::make_shared<memo>();
};

/// The templates of (offsets, w): `shared` when it holds exactly those, else made now.
[[nodiscard]] inline std::shared_ptr<const limb_template_set> limb_templates_for(
    const std::shared_ptr<const limb_template_set>& shared, const std::vector<point2i>& offsets,
    double w) {
  if (shared && shared->matches(offsets, w)) return shared;
  return std::make_shared<const limb_template_set>(offsets, w);
}

}  // namespace articulate::search
