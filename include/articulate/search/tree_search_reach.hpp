#pragma once
// Where joints may go (thesis sec. 4.5, 4.7): the admission policies of the joint-tree
// search and its top-down pass, which finds, for every joint, the pixels it can reach from
// the root set through the relative-location sets, its masks and the admission, and numbers
// them into slots (detail::reach_tables). search_tree (tree_search.hpp) then fills those
// slots bottom-up.

#include <articulate/core/coordinates.hpp>
#include <articulate/core/rect.hpp>
#include <articulate/core/simd_dispatch.hpp>
#include <articulate/search/tree_model.hpp>
#include <articulate/search/tree_search_tables.hpp>

#include <algorithm>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

namespace articulate::search {

/// Index passed as the offset of the root (which has no relative-location set).
inline constexpr std::size_t root_offset = static_cast<std::size_t>(-1);

/// Decides whether joint j may sit at q when its parent sits at p and q = p + R_j[l]
/// (for the root p == q and l == root_offset).
template <class A>
concept location_admission = requires(const A& a, index_t j, const point2i& p, std::size_t l) {
  { a(j, p, p, l) } -> std::convertible_to<bool>;
};

/// Optional batch form: admit_row(j, p0, offset, l, count, out) sets out[k] to the answer
/// for the parent p0 + (k, 0) and its child at that parent + offset = R_j[l], k < count.
template <class A>
concept row_admission = location_admission<A> && requires(const A& a, index_t j, const point2i& p, std::size_t l,
                                                          std::uint8_t* out) {
  a.admit_row(j, p, p, l, index_t{1}, out);
};

/// Admits every location (single-image search, sec. 4.5).
struct admit_all {
  [[nodiscard]] constexpr bool operator()(index_t, const point2i&, const point2i&, std::size_t) const noexcept {
    return true;
  }
};

namespace detail {

/// dst[i] |= src[i] for i < n, 16 bytes at a time (explicitly: GCC 12 at -O2 does not
/// vectorise a loop of unknown length).
inline void or_bytes(std::uint8_t* ARTICULATE_RESTRICT dst, const std::uint8_t* ARTICULATE_RESTRICT src, index_t n) {
  index_t i = 0;
#if defined(__GNUC__)
  typedef std::uint8_t v16 __attribute__((vector_size(16)));
  for (; i + 16 <= n; i += 16) {
    v16 a, b;
    std::memcpy(&a, dst + i, sizeof a);
    std::memcpy(&b, src + i, sizeof b);
    a |= b;
    std::memcpy(dst + i, &a, sizeof a);
  }
#endif
  for (; i < n; ++i) dst[i] |= src[i];
}

/// The top-down pass: fills every joint's table domain, slot map and (for non-leaves) its
/// pixels, in raster order, for the pixels reachable from `root_set`; when the admission is
/// not admit_all, also `admitted` (per child joint, bit s * |R| + l: offset l from parent
/// slot s was admitted), so the bottom-up pass asks the admission nothing. The admission
/// is called once per (joint, parent pixel, offset), row-batched when it has admit_row.
/// Returns the bytes the slot maps, pixel lists and admission bits take.
template <location_admission Admission>
std::size_t reach_tables(const tree_model& model, const std::vector<point2i>& root_set, index_t width, index_t height,
                         const Admission& admit, std::vector<joint_table>& tables,
                         std::vector<std::vector<std::uint64_t>>& admitted) {
  constexpr bool admits_all = std::same_as<Admission, admit_all>;
  const joint_tree& tree = model.tree;
  const rect image_rect{0, 0, width, height};
  std::size_t bytes = 0;
  auto inside = [&](const point2i& q) { return image_rect.contains(q.x(), q.y()); };
  auto make_slots = [&](detail::joint_table& t, const rect& dom) {
    t.domain = dom;
    t.slot.assign(static_cast<std::size_t>(dom.area()), -1);
  };

  // Top-down: the pixels each joint can reach from the root set (so tables cover only them).
  // Slots are numbered in raster order, so a table row's slots are contiguous (a pixel's
  // list does not depend on its slot number; at the root the order is root_pixels').
  {
    auto& t = tables[static_cast<std::size_t>(tree.root())];
    rect dom{};
    for (const auto& q : root_set) dom = unite(dom, rect{q.x(), q.y(), 1, 1});
    make_slots(t, dom);
    for (const auto& q : root_set)
      if (model.allowed(tree.root(), q.x(), q.y()) && admit(tree.root(), q, q, root_offset)) {
        auto& sl = t.slot[static_cast<std::size_t>((q.y() - dom.y) * dom.width + (q.x() - dom.x))];
        if (sl < 0) {
          sl = static_cast<std::int32_t>(t.pixels.size());
          t.pixels.push_back(q);
        }
      }
  }
  std::vector<std::uint8_t> par_map, reach, admit_buf;
  for (index_t j : tree.pre_order()) {
    if (j == tree.root()) continue;
    const auto& par = tables[static_cast<std::size_t>(tree.parent(j))];
    auto& t = tables[static_cast<std::size_t>(j)];
    const auto& offs = model.limbs[static_cast<std::size_t>(j)].offsets;
    rect ob{};
    for (const auto& o : offs) ob = unite(ob, rect{o.x(), o.y(), 1, 1});
    // Not clipped to the image: every p + R[l] of a parent pixel p lies inside, so the
    // bottom-up pass finds the child's slot by adding a per-offset constant.
    const rect dom = par.pixels.empty() ? rect{}
                                        : rect{par.domain.x + ob.x, par.domain.y + ob.y, par.domain.width + ob.width - 1,
                                               par.domain.height + ob.height - 1};
    make_slots(t, dom);
    if (par.pixels.empty()) continue;
    reach.assign(t.slot.size(), 0);
    const index_t pw = par.domain.width, cw = dom.width;
    if constexpr (admits_all) {
      // The reachable set is the parent's dilated by R: OR shifted copies of its map.
      par_map.resize(par.slot.size());
      for (std::size_t k = 0; k < par.slot.size(); ++k) par_map[k] = par.slot[k] >= 0 ? 1 : 0;
      for (const auto& o : offs) {
        const index_t dx = o.x() - ob.x, dy = o.y() - ob.y;
        for (index_t y = 0; y < par.domain.height; ++y)
          or_bytes(reach.data() + (y + dy) * cw + dx, par_map.data() + y * pw, pw);
      }
    } else {
      auto& bits = admitted[static_cast<std::size_t>(j)];
      bits.assign((par.pixels.size() * offs.size() + 63) / 64, 0);
      auto take = [&](std::size_t s, std::size_t l) {
        const point2i q = par.pixels[s] + offs[l];
        reach[static_cast<std::size_t>((q.y() - dom.y) * cw + (q.x() - dom.x))] = 1;
        const std::size_t b = s * offs.size() + l;
        bits[b >> 6] |= std::uint64_t{1} << (b & 63);
      };
      for (std::size_t s0 = 0; s0 < par.pixels.size();) {
        // One parent row at a time (slots are in raster order).
        const index_t y = par.pixels[s0].y();
        std::size_t s1 = s0;
        while (s1 < par.pixels.size() && par.pixels[s1].y() == y) ++s1;
        const index_t x0 = par.pixels[s0].x(), rw = par.pixels[s1 - 1].x() - x0 + 1;
        bool row_done = false;
        if constexpr (row_admission<Admission>) {
          if (4 * static_cast<index_t>(s1 - s0) >= rw) {
            admit_buf.resize(static_cast<std::size_t>(rw));
            for (std::size_t l = 0; l < offs.size(); ++l) {
              const index_t qy = y + offs[l].y();
              if (qy < 0 || qy >= height) continue;  // every child of the row is outside
              admit.admit_row(j, point2i(x0, y), offs[l], l, rw, admit_buf.data());
              // Most offsets admit no parent of the row (windows, P_limb): skip them at
              // the speed of a byte scan.
              if (std::find_if(admit_buf.begin(), admit_buf.end(), [](std::uint8_t a) { return a != 0; }) ==
                  admit_buf.end())
                continue;
              for (std::size_t s = s0; s < s1; ++s) {
                const point2i q = par.pixels[s] + offs[l];
                if (admit_buf[static_cast<std::size_t>(par.pixels[s].x() - x0)] != 0 && inside(q) &&
                    model.allowed(j, q.x(), q.y()))
                  take(s, l);
              }
            }
            row_done = true;
          }
        }
        if (!row_done)
          for (std::size_t s = s0; s < s1; ++s) {
            const point2i p = par.pixels[s];
            for (std::size_t l = 0; l < offs.size(); ++l) {
              const point2i q = p + offs[l];
              if (inside(q) && model.allowed(j, q.x(), q.y()) && admit(j, p, q, l)) take(s, l);
            }
          }
        s0 = s1;
      }
      bytes += bits.size() * sizeof(std::uint64_t);
    }
    const bool leaf = tree.children(j).empty();
    std::size_t numbered = 0;
    // Only the part of the domain inside the image can hold slots.
    const index_t ya = std::max<index_t>(0, -dom.y), yb = std::min<index_t>(dom.height, height - dom.y);
    const index_t xa = std::max<index_t>(0, -dom.x), xb = std::min<index_t>(cw, width - dom.x);
    for (index_t y = ya; y < yb; ++y)
      for (index_t x = xa; x < xb; ++x) {
        // Jump over unreached pixels (most of a leaf's domain) by a byte scan.
        const std::uint8_t* row = reach.data() + y * cw;
        x = std::find(row + x, row + xb, std::uint8_t{1}) - row;
        if (x >= xb) break;
        const auto k = static_cast<std::size_t>(y * cw + x);
        const point2i q(dom.x + x, dom.y + y);
        if (!model.allowed(j, q.x(), q.y())) continue;
        t.slot[k] = static_cast<std::int32_t>(numbered++);
        if (!leaf) t.pixels.push_back(q);  // a leaf's table is only its slot map
      }
  }
  for (const auto& t : tables) bytes += t.slot.size() * sizeof(std::int32_t) + t.pixels.size() * sizeof(point2i);
  return bytes;
}

}  // namespace detail

}  // namespace articulate::search
