#pragma once
// The tables and keys of the bottom-up top-M search (tree_search.hpp, thesis sec. 4.5): a
// joint's table of partial configurations per reachable pixel, the candidates of one
// fusion, the integer keys that make wprune's comparisons and the candidate order exact and
// cheap, and the per-edge state and merge job of the pass that fills a table. Internal to
// search_tree.

#include <articulate/core/coordinates.hpp>
#include <articulate/core/rect.hpp>
#include <articulate/search/detail/offset_wprune.hpp>

#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace articulate::search {

namespace detail {

/// Bits of a back-pointer that hold the rank (M <= 255); the offset index sits above them.
inline constexpr std::uint32_t rank_bits = 8;

/// One joint's partial configurations, per reachable pixel (slot).
struct joint_table {
  /// The slot map's extent (a child's: its parent's slotted box grown by R, not clipped).
  rect domain{};
  std::vector<std::int32_t> slot;   // per domain pixel: index of its list, -1 if unreachable
  std::vector<point2i> pixels;      // reachable pixels, by slot (empty for a leaf)
  rect slotted{};                   // bounding box of the pixels with a slot
  std::vector<std::uint8_t> count;  // per slot: partials kept (<= M)
  std::vector<float> score;         // per slot * M
  std::vector<std::uint32_t> back;  // per slot * M * nc: (offset index << rank_bits) | rank
  /// The slot of pixel q, -1 when q has none.
  [[nodiscard]] std::int32_t slot_of(const point2i& q) const noexcept {
    if (!domain.contains(q.x(), q.y())) return -1;
    return slot[static_cast<std::size_t>((q.y() - domain.y) * domain.width + (q.x() - domain.x))];
  }
};

/// One candidate of a fusion: a partial extended by one child entry.
struct fusion_candidate {
  float score;
  std::uint32_t partial;  // index into the current partial list
  std::uint32_t offset;   // index into R of the child
  std::uint32_t rank;     // rank in the child's list at that location
};

/// The smallest integer d2 with sqrt(double(d2)) >= sigma. diff(X, X') < sigma (sec. 4.4)
/// holds exactly when the largest squared joint distance is below it: sqrt is correctly
/// rounded, hence monotone, so wprune compares integers and takes the same decisions.
[[nodiscard]] inline std::int64_t sigma_threshold(double sigma) {
  if (!(sigma > 0.0)) return 0;
  if (sigma > 3.0e9) return std::numeric_limits<std::int64_t>::max();
  auto t = static_cast<std::int64_t>(std::ceil(sigma * sigma));
  while (t > 0 && std::sqrt(static_cast<double>(t - 1)) >= sigma) --t;
  while (std::sqrt(static_cast<double>(t)) < sigma) ++t;
  return t;
}

/// Calls f(b) for every set bit b in [begin, end) of a bit array (bit b = word b / 64,
/// bit b % 64), in increasing order, a word at a time.
template <class F>
void for_each_set_bit(const std::uint64_t* words, std::size_t begin, std::size_t end, F&& f) {
  if (begin >= end) return;
  std::size_t w = begin >> 6;
  const std::size_t last = (end - 1) >> 6;
  for (; w <= last; ++w) {
    std::uint64_t bitsw = words[w];
    if (w == begin >> 6) bitsw &= ~std::uint64_t{0} << (begin & 63);
    if (w == last && (end & 63) != 0) bitsw &= ~(~std::uint64_t{0} << (end & 63));
    while (bitsw != 0) {
      f((w << 6) + static_cast<std::size_t>(std::countr_zero(bitsw)));
      bitsw &= bitsw - 1;
    }
  }
}

/// (score, index) as one unsigned integer, ordered like score under float <, then index.
[[nodiscard]] inline std::uint64_t candidate_key(float score, std::size_t index) noexcept {
  return (static_cast<std::uint64_t>(ordered_key(score)) << 32) | static_cast<std::uint64_t>(index);
}

/// One admissible offset of a merge fusion: its cost, the child's slot and list length,
/// and the next rank to visit.
struct offer_entry {
  std::size_t l, next;
  float cost;
  std::int32_t slot;
  std::size_t cnt;
};

/// Child tables whose entries' (slots * M) sub-tree positions take at most this many bytes
/// get them cached; those with at most max_cached_entries entries also get the pairwise
/// sigma answers (a square table of bytes).
inline constexpr std::size_t max_cached_position_bytes = std::size_t{4} << 20;
inline constexpr std::size_t max_cached_entries = 512;

/// One child edge of the parent being filled, for the bottom-up pass over its pixels.
struct edge_state {
  index_t c;
  const joint_table* ct;
  bool leaf;
  std::vector<std::ptrdiff_t> delta;  // child slot index = parent's base + delta[l]
  std::size_t cost_base;              // into row_costs
  std::vector<std::uint8_t> batched;  // per offset: this row's costs were scored in a batch
  bool any_batched;
  bool all_batched;  // every offset of this row batched
  rect reach;        // bounding box of R (relative to the parent)
  bool masked;       // the child has a mask M^i
  // Small non-leaf children (e.g. joints locked by the sequence mode): with a single
  // partial two candidates differ only in the child's sub-tree, whose absolute positions
  // depend only on the child entry (slot * M + rank). So those positions are cached
  // across all parent pixels (up to max_cached_position_bytes), and for very small
  // tables also the pairwise "closer than sigma" answers.
  std::size_t entries = 0;         // child slots * M, or 0 when not cached
  std::vector<point2i> entry_pos;  // entries * n
  std::vector<std::uint8_t> entry_ready;
  std::vector<std::uint8_t> close;  // entries^2: 0 unknown, 1 closer than sigma, 2 not
};

/// One single-partial merge: the offers of one parent pixel p and child edge, a min-heap
/// of (score, offer) keys over them, and where the kept entries go.
struct merge_job {
  edge_state* edge = nullptr;
  std::size_t k = 0;  // the child's index among the parent's children
  point2i p{0, 0};
  float base = 0.0f;     // the partial's score (0 for a shared sequence)
  bool several = false;  // a shared sequence: keep child scores, record the visited ones
  offer_entry* offers = nullptr;
  std::uint64_t* heap = nullptr;
  std::size_t heap_n = 0;
  const point2i* partial_pos = nullptr;         // nu positions
  const std::uint32_t* partial_back = nullptr;  // k back-pointers
  float* score = nullptr;                       // kept entries (room for M)
  point2i* pos = nullptr;
  std::uint32_t* back = nullptr;
  std::size_t* entry = nullptr;  // their cached-entry indices (when the edge caches)
  std::size_t kept = 0;
};

}  // namespace detail

}  // namespace articulate::search
