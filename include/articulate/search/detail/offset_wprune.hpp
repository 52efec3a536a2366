#pragma once
// wprune (thesis Fig. 4.2) over candidates that differ in one joint only, the joint sitting
// at one of a fixed set of offsets R from the same parent pixel: the bottom-up search's
// fusion of a leaf child (a hand, the pelvis) into a single partial configuration
// (sec. 4.5), which runs once per parent pixel and is most of the search's own work.
//
// Two such candidates' diff (sec. 4.4) is the distance between their two offsets, so the
// "closer than sigma" relation is a fixed L x L table, built once per edge. A fusion is
// then: repeatedly take the smallest score (the lowest offset on ties, as by_score orders
// candidates), keep it, and mark it and every offset closer than sigma dead, until M are
// kept or none is alive. Scores are carried as unsigned integer keys ordered like the
// floats (ordered_key), dead = 0xffffffff, and the table holds one 32-bit mask per offset
// pair, so marking is an OR per key. Keys sit in blocks of 16 with cached minima; a pick
// ORs its row into only the blocks it marks and takes their new minima in the same pass, a
// few vector instructions per key and no per-candidate branches. The bodies are written
// once and instantiated for SSE2 and, picked at run time, AVX2 (simd_dispatch.hpp); both
// are integer-exact, so their picks are identical. Internal to search_tree.

#include <articulate/core/coordinates.hpp>
#include <articulate/core/error.hpp>
#include <articulate/core/simd_dispatch.hpp>

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

namespace articulate::search::detail {

/// An unsigned integer ordered like the float under < (-0 and +0 equal), below dead_ukey
/// for every non-NaN float; a NaN maps to the top (or, with its sign bit set, the bottom)
/// and never onto dead_ukey, so it is a candidate like any other, as in the plain sort.
[[nodiscard]] inline std::uint32_t ordered_key(float score) noexcept {
  const auto i = std::bit_cast<std::int32_t>(score + 0.0f);
  const auto k = static_cast<std::uint32_t>(i ^ ((i >> 31) & 0x7fffffff)) ^ 0x80000000u;
  return k == 0xffffffffu ? 0xfffffffeu : k;
}
inline constexpr std::uint32_t dead_ukey = 0xffffffffu;

/// Keys are kept in blocks of this many (one cache line), each with its minimum, so a pick
/// touches only the blocks its conflicts fall in (R sets list neighbours together, e.g. a
/// polar grid by angle, so a conflict disc covers few blocks). Key arrays are padded to it.
inline constexpr std::size_t wprune_block = 16;
/// Offsets an offset_wprune table serves at most (L^2 4-byte masks: 4 MB).
inline constexpr std::size_t wprune_max_offsets = 1024;

template <int VectorBytes>
ARTICULATE_ALWAYS_INLINE std::size_t offset_wprune_body(std::uint32_t* keys, std::size_t padded,
                                                        const std::uint32_t* table,
                                                        const std::uint32_t* touched, std::size_t m,
                                                        std::uint32_t* picked) {
  std::size_t count = 0;
  const std::size_t nb = padded / wprune_block;
  std::uint32_t block_min[wprune_max_offsets / wprune_block];
#if defined(__GNUC__)
  constexpr int lanes = VectorBytes / 4;
  constexpr int per_block = static_cast<int>(wprune_block) / lanes;
  using vu = typename articulate::detail::vector_of<std::uint32_t, VectorBytes>::type;
  // The minimum of block b after OR-ing `kill` (a table row, or null) into it.
  const auto refresh = [&](std::size_t b, const std::uint32_t* kill) {
    std::uint32_t* kb = keys + b * wprune_block;
    vu lo = ~vu{};
#pragma GCC unroll 4
    for (int v = 0; v < per_block; ++v) {
      vu k;
      std::memcpy(&k, kb + v * lanes, sizeof k);
      if (kill != nullptr) {
        vu d;
        std::memcpy(&d, kill + b * wprune_block + static_cast<std::size_t>(v * lanes), sizeof d);
        k |= d;  // all ones: dead
        std::memcpy(kb + v * lanes, &k, sizeof k);
      }
      lo = k < lo ? k : lo;
    }
    std::uint32_t best = lo[0];
#pragma GCC unroll 16
    for (int i = 1; i < lanes; ++i)
      best = lo[i] < best ? lo[i] : best;  // at -O2 a loop over memory otherwise
    block_min[b] = best;
  };
#else
  const auto refresh = [&](std::size_t b, const std::uint32_t* kill) {
    std::uint32_t best = dead_ukey;
    for (std::size_t u = b * wprune_block; u < (b + 1) * wprune_block; ++u) {
      if (kill != nullptr) keys[u] |= kill[u];
      best = keys[u] < best ? keys[u] : best;
    }
    block_min[b] = best;
  };
#endif
  for (std::size_t b = 0; b < nb; ++b) refresh(b, nullptr);
  while (count < m) {
    // The smallest key: the first block holding it, then its first offset there (ties go
    // to the lower offset).
    std::size_t bb = 0;
    for (std::size_t b = 1; b < nb; ++b)
      if (block_min[b] < block_min[bb]) bb = b;
    const std::uint32_t best = block_min[bb];
    if (best == dead_ukey) break;
    std::size_t l = bb * wprune_block;
    while (keys[l] != best) ++l;
    picked[count++] = static_cast<std::uint32_t>(l);
    // Mark it and its conflicts dead, block by block (touched: count, then the blocks).
    const std::uint32_t* kill = table + l * padded;
    const std::uint32_t* tb = touched + l * (nb + 1);
    for (std::uint32_t u = 1; u <= tb[0]; ++u) refresh(tb[u], kill);
  }
  return count;
}

/// score[l] = base + (cost[l] + 0) and keys[l] = ordered_key(score[l]), or dead_ukey where
/// cost[l] is not below +inf, for l < n; returns how many are alive. The same float
/// operations as the scalar expression, lanes side by side.
template <int VectorBytes>
ARTICULATE_ALWAYS_INLINE std::size_t offset_keys_body(const float* cost, float base, std::size_t n,
                                                      float* score, std::uint32_t* keys) {
  std::size_t l = 0, alive = 0;
#if defined(__GNUC__)
  constexpr int lanes = VectorBytes / 4;
  using vf = typename articulate::detail::vector_of<float, VectorBytes>::type;
  using vi = typename articulate::detail::vector_of<std::int32_t, VectorBytes>::type;
  const vf inf = vf{} + std::numeric_limits<float>::infinity();
  vi count{};
  for (; l + lanes <= n; l += lanes) {
    vf c;
    std::memcpy(&c, cost + l, sizeof c);
    const vf sc = (vf{} + base) + (c + 0.0f);
    std::memcpy(score + l, &sc, sizeof sc);
    const vi i = reinterpret_cast<vi>(sc + 0.0f);
    vi k = (i ^ ((i >> 31) & 0x7fffffff)) ^ static_cast<std::int32_t>(0x80000000u);
    k = k == -1 ? vi{} - 2 : k;  // 0xffffffff is dead_ukey: 0xfffffffe, as ordered_key
    const vi finite = c < inf;   // all ones where alive
    k = finite != 0 ? k : vi{} - 1;
    std::memcpy(keys + l, &k, sizeof k);
    count -= finite;
  }
  for (int i = 0; i < lanes; ++i) alive += static_cast<std::size_t>(count[i]);
#endif
  for (; l < n; ++l) {
    const bool finite = cost[l] < std::numeric_limits<float>::infinity();
    score[l] = base + (cost[l] + 0.0f);
    keys[l] = finite ? ordered_key(score[l]) : dead_ukey;
    alive += finite ? 1 : 0;
  }
  return alive;
}

inline std::size_t offset_keys_portable(const float* cost, float base, std::size_t n, float* score,
                                        std::uint32_t* keys) {
  return offset_keys_body<16>(cost, base, n, score, keys);
}
inline std::size_t offset_wprune_portable(std::uint32_t* keys, std::size_t padded,
                                          const std::uint32_t* table, const std::uint32_t* touched,
                                          std::size_t m, std::uint32_t* picked) {
  return offset_wprune_body<16>(keys, padded, table, touched, m, picked);
}
#if ARTICULATE_AVX2_DISPATCH
ARTICULATE_TARGET_AVX2 inline std::size_t offset_keys_avx2(const float* cost, float base,
                                                           std::size_t n, float* score,
                                                           std::uint32_t* keys) {
  return offset_keys_body<32>(cost, base, n, score, keys);
}
ARTICULATE_TARGET_AVX2 inline std::size_t offset_wprune_avx2(std::uint32_t* keys,
                                                             std::size_t padded,
                                                             const std::uint32_t* table,
                                                             const std::uint32_t* touched,
                                                             std::size_t m, std::uint32_t* picked) {
  return offset_wprune_body<32>(keys, padded, table, touched, m, picked);
}
#endif

/// The closer-than-sigma table of one offset set and the fusion that uses it.
class offset_wprune {
 public:
  offset_wprune() = default;
  /// too_close: squared distances below it are closer than sigma (sigma_threshold).
  offset_wprune(const std::vector<point2i>& offsets, std::int64_t too_close)
      : size_(offsets.size()),
        padded_((offsets.size() + wprune_block - 1) / wprune_block * wprune_block) {
    require(size_ <= wprune_max_offsets, "articulate::search::detail::offset_wprune", "offsets",
            "must hold at most " + std::to_string(wprune_max_offsets) + " offsets", size_);
    const std::size_t nb = padded_ / wprune_block;
    table_.assign(size_ * padded_, 0);
    touched_.assign(size_ * (nb + 1), 0);
    for (std::size_t a = 0; a < size_; ++a) {
      std::uint32_t* tb = touched_.data() + a * (nb + 1);
      for (std::size_t b = 0; b < size_; ++b) {
        const point2i e = offsets[a] - offsets[b];
        if (a != b && static_cast<std::int64_t>(e.x() * e.x() + e.y() * e.y()) >= too_close)
          continue;
        table_[a * padded_ + b] = dead_ukey;
        const auto blk = static_cast<std::uint32_t>(b / wprune_block);
        if (tb[0] == 0 || tb[tb[0]] != blk) tb[++tb[0]] = blk;
      }
    }
  }
  [[nodiscard]] bool empty() const noexcept { return size_ == 0; }
  /// Offsets in the set, and the key array length pick() wants (a multiple of wprune_block).
  [[nodiscard]] std::size_t size() const noexcept { return size_; }
  [[nodiscard]] std::size_t padded() const noexcept { return padded_; }
  /// Fills score (size() entries) and keys (padded() entries) from every offset's part cost:
  /// score[l] = base + (cost[l] + 0), dead where cost[l] is not below +inf. Returns how many
  /// offsets are alive.
  std::size_t keys_from_costs(const float* cost, float base, float* score,
                              std::uint32_t* keys) const {
    std::fill(keys + size_, keys + padded_, dead_ukey);
#if ARTICULATE_AVX2_DISPATCH
    if (use_avx2()) return offset_keys_avx2(cost, base, size_, score, keys);
#endif
    return offset_keys_portable(cost, base, size_, score, keys);
  }
  /// keys[l]: ordered_key of offset l's score, dead_ukey for offsets that are no candidate
  /// (and for the padding, l >= size()). Writes the kept offsets, best first, to picked
  /// (room for m) and returns how many. Clobbers keys.
  std::size_t pick(std::uint32_t* keys, std::size_t m, std::uint32_t* picked) const {
#if ARTICULATE_AVX2_DISPATCH
    if (use_avx2())
      return offset_wprune_avx2(keys, padded_, table_.data(), touched_.data(), m, picked);
#endif
    return offset_wprune_portable(keys, padded_, table_.data(), touched_.data(), m, picked);
  }

 private:
  std::size_t size_ = 0, padded_ = 0;
  std::vector<std::uint32_t>
      table_;  // size_ x padded_: all ones where closer than sigma (and a == b)
  std::vector<std::uint32_t>
      touched_;  // per offset: the number of blocks its row marks, then those blocks
};

}  // namespace articulate::search::detail
