#pragma once
// The top-down pass of the joint-tree search (thesis sec. 4.5, 4.7): for every joint, the
// pixels it can reach from the root set through the relative-location sets, its masks and
// the admission, numbered into slots (reach_tables). search_tree (tree_search.hpp) then
// fills those slots bottom-up. Internal to search_tree.

#include <articulate/core/coordinates.hpp>
#include <articulate/core/rect.hpp>
#include <articulate/core/simd_dispatch.hpp>
#include <articulate/search/detail/tree_search_tables.hpp>
#include <articulate/search/location_admission.hpp>
#include <articulate/search/tree_model.hpp>

#include <algorithm>
#include <bit>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

namespace articulate::search {

namespace detail {

/// The first n <= 8 of the 8 bytes at `bytes` (all 8 readable) as bits:
/// bit i = (bytes[i] != 0).
ARTICULATE_ALWAYS_INLINE unsigned pack_bytes(const std::uint8_t* bytes, std::size_t n) {
  const unsigned keep = (1u << n) - 1u;
  if constexpr (std::endian::native == std::endian::little) {
    std::uint64_t w;
    std::memcpy(&w, bytes, sizeof w);
    constexpr std::uint64_t low7 = 0x7f7f7f7f7f7f7f7fULL;
    // Each byte: 1 if it was non-zero.
    w = (((w & low7) + low7) | w) >> 7 & 0x0101010101010101ULL;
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
  // Only when bits spill over may word w + 1 exist.
  if (sh > 56 && (got >> (64 - sh)) != 0) bits[w + 1] |= std::uint64_t{got} >> (64 - sh);
}

/// Gives table t the domain dom with no slot yet.
inline void make_slots(joint_table& t, const rect& dom) {
  t.domain = dom;
  t.slot.assign(static_cast<std::size_t>(dom.area()), -1);
}

/// The root's table: its domain is the bounding box of root_set, and each pixel of root_set
/// that the root's mask and the admission allow gets a slot, in root_set's order.
template <location_admission Admission>
void reach_root(const tree_model& model, const std::vector<point2i>& root_set,
                const Admission& admit, joint_table& t) {
  const index_t root = model.tree.root();
  rect dom{};
  for (const auto& q : root_set) dom = unite(dom, rect{q.x(), q.y(), 1, 1});
  make_slots(t, dom);
  for (const auto& q : root_set)
    if (model.allowed(root, q.x(), q.y()) && admit(root, q, q, root_offset)) {
      auto& sl = t.slot[static_cast<std::size_t>((q.y() - dom.y) * dom.width + (q.x() - dom.x))];
      if (sl < 0) {
        sl = static_cast<std::int32_t>(t.pixels.size());
        t.pixels.push_back(q);
        t.slotted = unite(t.slotted, rect{q.x(), q.y(), 1, 1});
      }
    }
}

/// Admitting everything: the child domain's reach map (1 = some parent pixel + R[l] lands
/// there) is the parent's slotted pixels dilated by R, an OR of shifted copies of its map.
/// `from` is the parent's slotted box, `ob` R's bounding box, `cw` the child domain's width.
inline void reach_dilated(const joint_table& par, const std::vector<point2i>& offs,
                          const rect& from, const rect& ob, index_t cw,
                          std::vector<std::uint8_t>& par_map, std::vector<std::uint8_t>& reach) {
  const index_t pw = from.width;
  par_map.resize(static_cast<std::size_t>(from.area()));
  for (index_t y = 0; y < from.height; ++y)
    for (index_t x = 0; x < pw; ++x)
      par_map[static_cast<std::size_t>(y * pw + x)] =
          par.slot_of(point2i(from.x + x, from.y + y)) >= 0 ? 1 : 0;
  for (const auto& o : offs) {
    const index_t dx = o.x() - ob.x, dy = o.y() - ob.y;
    for (index_t y = 0; y < from.height; ++y) {
      std::uint8_t* ARTICULATE_RESTRICT dst = reach.data() + (y + dy) * cw + dx;
      const std::uint8_t* ARTICULATE_RESTRICT src = par_map.data() + y * pw;
      // Blocks of 16: vectorised at -O2 too.
      for_each_index_in_blocks<16>(pw, [&](index_t x) { dst[x] |= src[x]; });
    }
  }
}

/// With an admission: the child j's reach map (as reach_dilated) and its admission bits
/// (bit s * |R| + l: offset l from parent slot s admitted), asking the admission once per
/// (parent pixel, offset): for a dense parent row (>= 1/4 of its span slotted) all offsets
/// of all its parents at once when it has admit_block. Bits from admit_block may be set for
/// children outside the image or j's mask: those get no slot, and the fusions look a
/// child's slot up before its bit. `dom` is the child domain, the others as reach_dilated.
template <location_admission Admission>
void reach_admitted(const tree_model& model, index_t j, const joint_table& par,
                    const Admission& admit, const rect& from, const rect& ob, const rect& dom,
                    const rect& image_rect, std::vector<std::uint64_t>& bits,
                    std::vector<std::uint8_t>& reach, std::vector<std::uint8_t>& admit_buf,
                    std::vector<std::ptrdiff_t>& reach_delta) {
  const auto& offs = model.limbs[static_cast<std::size_t>(j)].offsets;
  const index_t cw = dom.width;
  bits.assign((par.pixels.size() * offs.size() + 63) / 64, 0);
  // Per offset: a child's reach index minus its parent's (from's) corner.
  reach_delta.clear();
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
      if (4 * static_cast<index_t>(s1 - s0) >= rw) {
        const std::size_t L = offs.size();
        // + 8: pack_bytes reads whole words at the end.
        admit_buf.resize(static_cast<std::size_t>(rw) * L + 8);
        admit.admit_block(j, point2i(x0, y), offs, rw, admit_buf.data());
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
        if (image_rect.contains(q.x(), q.y()) && model.allowed(j, q.x(), q.y()) &&
            admit(j, p, q, l))
          take(s, l);
      }
    }
    s0 = s1;
  }
}

/// Numbers joint j's reached pixels (reach map over t's domain) that lie in the image and
/// j's mask into slots, in raster order, records them in t.pixels (not for a leaf, whose
/// table is only its slot map) and their bounding box in t.slotted.
inline void number_slots(const tree_model& model, index_t j, const std::vector<std::uint8_t>& reach,
                         index_t width, index_t height, joint_table& t) {
  const bool leaf = model.tree.children(j).empty();
  const rect& dom = t.domain;
  const index_t cw = dom.width;
  std::size_t numbered = 0;
  // Only the part of the domain inside the image can hold slots.
  const index_t ya = std::max<index_t>(0, -dom.y);
  const index_t yb = std::min<index_t>(dom.height, height - dom.y);
  const index_t xa = std::max<index_t>(0, -dom.x), xb = std::min<index_t>(cw, width - dom.x);
  for (index_t y = ya; y < yb; ++y) {
    index_t first = xb, last = -1;  // the row's slotted pixels, for t.slotted
    for (index_t x = xa; x < xb; ++x) {
      // Jump over unreached pixels (most of a leaf's domain) by a byte scan.
      const std::uint8_t* row = reach.data() + y * cw;
      x = static_cast<index_t>(std::find(row + x, row + xb, std::uint8_t{1}) - row);
      if (x >= xb) break;
      const auto k = static_cast<std::size_t>(y * cw + x);
      const point2i q(dom.x + x, dom.y + y);
      if (!model.allowed(j, q.x(), q.y())) continue;
      t.slot[k] = static_cast<std::int32_t>(numbered++);
      if (!leaf) t.pixels.push_back(q);
      first = std::min(first, x);
      last = x;
    }
    if (last >= 0)
      t.slotted = unite(t.slotted, rect{dom.x + first, dom.y + y, last - first + 1, 1});
  }
}

/// The top-down pass: fills every joint's table domain, slot map and (for non-leaves) its
/// pixels, in raster order, for the pixels reachable from `root_set`; when the admission is
/// not admit_all, also `admitted` (per child joint, see reach_admitted), so the bottom-up
/// pass asks the admission nothing. Slots are numbered in raster order, so a table row's
/// slots are contiguous (at the root the order is root_pixels'). A child's domain is its
/// parent's slotted box dilated by R, not clipped to the image: every p + R[l] of a parent
/// pixel p lies inside, so the bottom-up pass finds the child's slot by adding a per-offset
/// constant. Returns the bytes the slot maps, pixel lists and admission bits take.
template <location_admission Admission>
std::size_t reach_tables(const tree_model& model, const std::vector<point2i>& root_set,
                         index_t width, index_t height, const Admission& admit,
                         std::vector<joint_table>& tables,
                         std::vector<std::vector<std::uint64_t>>& admitted) {
  constexpr bool admits_all = std::same_as<Admission, admit_all>;
  const joint_tree& tree = model.tree;
  const rect image_rect{0, 0, width, height};
  std::size_t bytes = 0;
  reach_root(model, root_set, admit, tables[static_cast<std::size_t>(tree.root())]);
  std::vector<std::uint8_t> par_map, reach, admit_buf;
  std::vector<std::ptrdiff_t> reach_delta;
  for (index_t j : tree.pre_order()) {
    if (j == tree.root()) continue;
    const auto& par = tables[static_cast<std::size_t>(tree.parent(j))];
    auto& t = tables[static_cast<std::size_t>(j)];
    const auto& offs = model.limbs[static_cast<std::size_t>(j)].offsets;
    rect ob{};
    for (const auto& o : offs) ob = unite(ob, rect{o.x(), o.y(), 1, 1});
    const rect from = par.slotted;
    const rect dom = par.pixels.empty()
                         ? rect{}
                         : rect{from.x + ob.x, from.y + ob.y, from.width + ob.width - 1,
                                from.height + ob.height - 1};
    make_slots(t, dom);
    if (par.pixels.empty()) continue;
    reach.assign(t.slot.size(), 0);
    if constexpr (admits_all) {
      reach_dilated(par, offs, from, ob, dom.width, par_map, reach);
    } else {
      auto& bits = admitted[static_cast<std::size_t>(j)];
      reach_admitted(model, j, par, admit, from, ob, dom, image_rect, bits, reach, admit_buf,
                     reach_delta);
      bytes += bits.size() * sizeof(std::uint64_t);
    }
    number_slots(model, j, reach, width, height, t);
  }
  for (const auto& t : tables)
    bytes += t.slot.size() * sizeof(std::int32_t) + t.pixels.size() * sizeof(point2i);
  return bytes;
}

}  // namespace detail

}  // namespace articulate::search
