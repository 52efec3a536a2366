#pragma once
// Where joints may go (thesis sec. 4.5, 4.7): the admission policy of the joint-tree search
// (search_tree, tree_search.hpp). It restricts the pixels a joint may take given its parent's
// (sequence mode, sec. 4.7: windows about previous candidates, P_limb above a threshold);
// admit_all is the single-image search.

#include <articulate/core/coordinates.hpp>

#include <concepts>
#include <cstddef>
#include <cstdint>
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
concept block_admission =
    location_admission<A> &&
    requires(const A& a, index_t j, const point2i& p, const std::vector<point2i>& offsets,
             std::uint8_t* out) { a.admit_block(j, p, offsets, index_t{1}, out); };

/// Admits every location (single-image search, sec. 4.5).
struct admit_all {
  [[nodiscard]] constexpr bool operator()(index_t, const point2i&, const point2i&,
                                          std::size_t) const noexcept {
    return true;
  }
};

}  // namespace articulate::search
