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
#include <bit>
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

/// Optional batch form over a whole edge: admit_block(j, p0, offsets, count, out) sets
/// out[k * offsets.size() + l] to the answer for the parent p0 + (k, 0) and its child at that
/// parent + offsets[l] (offsets = R_j), for every l and k < count.
template <class A>
concept block_admission = location_admission<A> && requires(const A& a, index_t j, const point2i& p,
                                                            const std::vector<point2i>& offsets, std::uint8_t* out) {
  a.admit_block(j, p, offsets, index_t{1}, out);
};

/// Admits every location (single-image search, sec. 4.5).
struct admit_all {
  [[nodiscard]] constexpr bool operator()(index_t, const point2i&, const point2i&, std::size_t) const noexcept {
    return true;
  }
};

namespace detail {

/// The first n <= 8 of the 8 bytes at `bytes` (all 8 readable) as bits: bit i = (bytes[i] != 0).
ARTICULATE_ALWAYS_INLINE unsigned pack_bytes(const std::uint8_t* bytes, std::size_t n) {
  const unsigned keep = (1u << n) - 1u;
  if constexpr (std::endian::native == std::endian::little) {
    std::uint64_t w;
    std::memcpy(&w, bytes, sizeof w);
    constexpr std::uint64_t low7 = 0x7f7f7f7f7f7f7f7fULL;
    w = (((w & low7) + low7) | w) >> 7 & 0x0101010101010101ULL;  // each byte: 1 if it was non-zero
    // Byte i (bit 8i) times 2^(56 - 7i) lands on bit 56 + i; no other product reaches the
    // top byte or carries into it.
    return static_cast<unsigned>((w * 0x0102040810204080ULL) >> 56) & keep;
  } else {
    unsigned r = 0;
    for (std::size_t i = 0; i < 8; ++i) r |= static_cast<unsigned>(bytes[i] != 0) << i;
    return r & keep;
  }
}

/// bits[b..b+8) |= the 8 bits of `got` (a bit array of 64-bit words, bit b of word b / 64;
/// the words of got's set bits must exist).
ARTICULATE_ALWAYS_INLINE void or_bits(std::uint64_t* bits, std::size_t b, unsigned got) {
  const std::size_t w = b >> 6, sh = b & 63;
  bits[w] |= std::uint64_t{got} << sh;
  if (sh > 56 && (got >> (64 - sh)) != 0) bits[w + 1] |= std::uint64_t{got} >> (64 - sh);  // only then may w + 1 exist
}

/// The top-down pass: fills every joint's table domain, slot map and (for non-leaves) its
/// pixels, in raster order, for the pixels reachable from `root_set`; when the admission is
/// not admit_all, also `admitted` (per child joint, bit s * |R| + l: offset l from parent
/// slot s was admitted; unspecified where the child location gets no slot, outside the image
/// or its mask), so the bottom-up pass asks the admission nothing. The admission
/// is called once per (joint, parent pixel, offset), for a row of parents and all offsets at
/// once when it has admit_block (block_admission).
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
          t.slotted = unite(t.slotted, rect{q.x(), q.y(), 1, 1});
        }
      }
  }
  std::vector<std::uint8_t> par_map, reach, admit_buf;
  std::vector<std::ptrdiff_t> reach_delta;
  for (index_t j : tree.pre_order()) {
    if (j == tree.root()) continue;
    const auto& par = tables[static_cast<std::size_t>(tree.parent(j))];
    auto& t = tables[static_cast<std::size_t>(j)];
    const auto& offs = model.limbs[static_cast<std::size_t>(j)].offsets;
    rect ob{};
    for (const auto& o : offs) ob = unite(ob, rect{o.x(), o.y(), 1, 1});
    // The box of the parent's slotted pixels dilated by R, not clipped to the image: every
    // p + R[l] of a parent pixel p lies inside, so the bottom-up pass finds the child's slot
    // by adding a per-offset constant. (Windows keep a tracked frame's boxes far smaller
    // than the parents' domains.)
    const rect from = par.slotted;
    const rect dom = par.pixels.empty() ? rect{}
                                        : rect{from.x + ob.x, from.y + ob.y, from.width + ob.width - 1,
                                               from.height + ob.height - 1};
    make_slots(t, dom);
    if (par.pixels.empty()) continue;
    reach.assign(t.slot.size(), 0);
    const index_t pw = from.width, cw = dom.width;
    if constexpr (admits_all) {
      // The reachable set is the parent's dilated by R: OR shifted copies of its map.
      par_map.resize(static_cast<std::size_t>(from.area()));
      for (index_t y = 0; y < from.height; ++y)
        for (index_t x = 0; x < pw; ++x)
          par_map[static_cast<std::size_t>(y * pw + x)] = par.slot_of(point2i(from.x + x, from.y + y)) >= 0 ? 1 : 0;
      for (const auto& o : offs) {
        const index_t dx = o.x() - ob.x, dy = o.y() - ob.y;
        for (index_t y = 0; y < from.height; ++y) {
          std::uint8_t* ARTICULATE_RESTRICT dst = reach.data() + (y + dy) * cw + dx;
          const std::uint8_t* ARTICULATE_RESTRICT src = par_map.data() + y * pw;
          for_each_index_in_blocks<16>(pw, [&](index_t x) { dst[x] |= src[x]; });  // vectorised at -O2 too
        }
      }
    } else {
      auto& bits = admitted[static_cast<std::size_t>(j)];
      bits.assign((par.pixels.size() * offs.size() + 63) / 64, 0);
      reach_delta.clear();  // per offset: a child's reach index minus its parent's (from's) corner
      for (const auto& o : offs) reach_delta.push_back((o.y() - ob.y) * cw + (o.x() - ob.x));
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
        if constexpr (block_admission<Admission>) {
          if (4 * static_cast<index_t>(s1 - s0) >= rw) {  // a dense row: every offset of every parent at once
            const std::size_t L = offs.size();
            admit_buf.resize(static_cast<std::size_t>(rw) * L + 8);  // + 8: whole words at the end
            admit.admit_block(j, point2i(x0, y), offs, rw, admit_buf.data());
            // The answers become the bits as they are, children outside the image or their
            // mask included: those get no slot (below), so the fusions, which look a child's
            // slot up first, never use their bits (the batching count may count them).
            for (std::size_t s = s0; s < s1; ++s) {
              const point2i p = par.pixels[s];
              const std::uint8_t* answers = admit_buf.data() + static_cast<std::size_t>(p.x() - x0) * L;
              std::uint8_t* reach_at = reach.data() + (p.y() - from.y) * cw + (p.x() - from.x);
              for (std::size_t l0 = 0; l0 < L; l0 += 8) {
                const unsigned got = pack_bytes(answers + l0, std::min<std::size_t>(8, L - l0));
                if (got == 0) continue;
                or_bits(bits.data(), s * L + l0, got);
                for (unsigned m = got; m != 0; m &= m - 1)
                  reach_at[reach_delta[l0 + static_cast<std::size_t>(std::countr_zero(m))]] = 1;
              }
            }
            s0 = s1;
            continue;
          }
        }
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
    for (index_t y = ya; y < yb; ++y) {
      index_t first = xb, last = -1;  // the row's slotted pixels, for t.slotted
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
        first = std::min(first, x);
        last = x;
      }
      if (last >= 0) t.slotted = unite(t.slotted, rect{dom.x + first, dom.y + y, last - first + 1, 1});
    }
  }
  for (const auto& t : tables) bytes += t.slot.size() * sizeof(std::int32_t) + t.pixels.size() * sizeof(point2i);
  return bytes;
}

}  // namespace detail

}  // namespace articulate::search
