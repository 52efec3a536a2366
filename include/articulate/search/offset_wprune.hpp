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
// pair, so marking is an OR per key and the next minimum comes in the
// same pass: a few vector instructions per key, no per-candidate branches. The body is
// written once and instantiated for SSE2 and, picked at run time, AVX2 (simd_dispatch.hpp);
// both are integer-exact, so their picks are identical.

#include <articulate/core/coordinates.hpp>
#include <articulate/core/simd_dispatch.hpp>

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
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

/// Key arrays are padded to a multiple of this: two vectors of AVX2 lanes, processed as a
/// pair (two accumulators, for instruction-level parallelism).
inline constexpr std::size_t wprune_lanes = 16;

#if defined(__GNUC__)
/// A GCC/Clang vector of Bytes bytes of T (a template, so the attribute sees a dependent
/// element type, which GCC requires for a dependent size).
template <class T, int Bytes>
struct vector_of {
  typedef T type __attribute__((vector_size(Bytes)));
};
#endif

template <int VectorBytes>
ARTICULATE_ALWAYS_INLINE std::size_t offset_wprune_body(std::uint32_t* keys, std::size_t padded,
                                                         const std::uint32_t* table, std::size_t m,
                                                         std::uint32_t* picked) {
  std::size_t count = 0;
#if defined(__GNUC__)
  constexpr int lanes = VectorBytes / 4;
  using vu = typename vector_of<std::uint32_t, VectorBytes>::type;
  const std::size_t nv = padded / lanes;
  const std::uint32_t* kill = nullptr;  // the last pick's row of the table
  while (count < m) {
    // Mark the last pick's conflicts dead and take the minimum in one pass.
    vu lo0 = ~vu{}, lo1 = ~vu{};
    for (std::size_t v = 0; v < nv; v += 2) {
      vu k0, k1;
      std::memcpy(&k0, keys + v * lanes, sizeof k0);
      std::memcpy(&k1, keys + (v + 1) * lanes, sizeof k1);
      if (kill != nullptr) {
        vu b0, b1;
        std::memcpy(&b0, kill + v * lanes, sizeof b0);
        std::memcpy(&b1, kill + (v + 1) * lanes, sizeof b1);
        k0 |= b0;  // all ones: dead
        k1 |= b1;
        std::memcpy(keys + v * lanes, &k0, sizeof k0);
        std::memcpy(keys + (v + 1) * lanes, &k1, sizeof k1);
      }
      lo0 = k0 < lo0 ? k0 : lo0;
      lo1 = k1 < lo1 ? k1 : lo1;
    }
    lo0 = lo1 < lo0 ? lo1 : lo0;
    std::uint32_t best = lo0[0];
    for (int i = 1; i < lanes; ++i) best = lo0[i] < best ? lo0[i] : best;
    if (best == dead_ukey) break;
    // Its first occurrence: the first vector holding it, then the lane.
    const vu target = vu{} + best;
    std::size_t v = 0;
    for (;; ++v) {
      vu k;
      std::memcpy(&k, keys + v * lanes, sizeof k);
      const vu eq = reinterpret_cast<vu>(k == target);
      std::uint64_t any[VectorBytes / 8];
      std::memcpy(any, &eq, sizeof any);
      std::uint64_t u = 0;
      for (const std::uint64_t a : any) u |= a;
      if (u != 0) break;
    }
    std::size_t l = v * lanes;
    while (keys[l] != best) ++l;
    picked[count++] = static_cast<std::uint32_t>(l);
    kill = table + l * padded;
  }
#else
  while (count < m) {
    std::size_t l = padded;
    for (std::size_t u = 0; u < padded; ++u)
      if (keys[u] != dead_ukey && (l == padded || keys[u] < keys[l])) l = u;
    if (l == padded) break;
    picked[count++] = static_cast<std::uint32_t>(l);
    const std::uint32_t* kill = table + l * padded;
    for (std::size_t u = 0; u < padded; ++u)
      keys[u] |= kill[u];
  }
#endif
  return count;
}

/// score[l] = base + (cost[l] + 0) and keys[l] = ordered_key(score[l]), or dead_ukey where
/// cost[l] is not below +inf, for l < n; returns how many are alive. The same float
/// operations as the scalar expression, lanes side by side.
template <int VectorBytes>
ARTICULATE_ALWAYS_INLINE std::size_t offset_keys_body(const float* cost, float base, std::size_t n, float* score,
                                                       std::uint32_t* keys) {
  std::size_t l = 0, alive = 0;
#if defined(__GNUC__)
  constexpr int lanes = VectorBytes / 4;
  using vf = typename vector_of<float, VectorBytes>::type;
  using vi = typename vector_of<std::int32_t, VectorBytes>::type;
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
    const vi finite = c < inf;     // all ones where alive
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
inline std::size_t offset_wprune_portable(std::uint32_t* keys, std::size_t padded, const std::uint32_t* table,
                                          std::size_t m, std::uint32_t* picked) {
  return offset_wprune_body<16>(keys, padded, table, m, picked);
}
#if ARTICULATE_AVX2_DISPATCH
ARTICULATE_TARGET_AVX2 inline std::size_t offset_keys_avx2(const float* cost, float base, std::size_t n, float* score,
                                                           std::uint32_t* keys) {
  return offset_keys_body<32>(cost, base, n, score, keys);
}
ARTICULATE_TARGET_AVX2 inline std::size_t offset_wprune_avx2(std::uint32_t* keys, std::size_t padded,
                                                             const std::uint32_t* table, std::size_t m,
                                                             std::uint32_t* picked) {
  return offset_wprune_body<32>(keys, padded, table, m, picked);
}
#endif

/// The closer-than-sigma table of one offset set and the fusion that uses it.
class offset_wprune {
 public:
  offset_wprune() = default;
  /// too_close: squared distances below it are closer than sigma (sigma_threshold).
  offset_wprune(const std::vector<point2i>& offsets, std::int64_t too_close)
      : size_(offsets.size()), padded_((offsets.size() + wprune_lanes - 1) / wprune_lanes * wprune_lanes) {
    table_.assign(size_ * padded_, 0);
    for (std::size_t a = 0; a < size_; ++a)
      for (std::size_t b = 0; b < size_; ++b) {
        const point2i e = offsets[a] - offsets[b];
        if (a == b || static_cast<std::int64_t>(e.x() * e.x() + e.y() * e.y()) < too_close)
          table_[a * padded_ + b] = dead_ukey;
      }
  }
  [[nodiscard]] bool empty() const noexcept { return size_ == 0; }
  /// Offsets in the set, and the key array length pick() wants (a multiple of wprune_lanes).
  [[nodiscard]] std::size_t size() const noexcept { return size_; }
  [[nodiscard]] std::size_t padded() const noexcept { return padded_; }
  /// keys[l]: ordered_key of offset l's score, dead_ukey for offsets that are no candidate
  /// (and for the padding, l >= size()). Writes the kept offsets, best first, to picked
  /// (room for m) and returns how many. Clobbers keys.
  /// Fills score (size() entries) and keys (padded() entries) from every offset's part cost:
  /// score[l] = base + (cost[l] + 0), dead where cost[l] is not below +inf. Returns how many
  /// offsets are alive.
  std::size_t keys_from_costs(const float* cost, float base, float* score, std::uint32_t* keys) const {
    std::fill(keys + size_, keys + padded_, dead_ukey);
#if ARTICULATE_AVX2_DISPATCH
    if (use_avx2()) return offset_keys_avx2(cost, base, size_, score, keys);
#endif
    return offset_keys_portable(cost, base, size_, score, keys);
  }
  std::size_t pick(std::uint32_t* keys, std::size_t m, std::uint32_t* picked) const {
#if ARTICULATE_AVX2_DISPATCH
    if (use_avx2()) return offset_wprune_avx2(keys, padded_, table_.data(), m, picked);
#endif
    return offset_wprune_portable(keys, padded_, table_.data(), m, picked);
  }

 private:
  std::size_t size_ = 0, padded_ = 0;
  std::vector<std::uint32_t> table_;  // size_ x padded_: all ones where closer than sigma (and a == b)
};

}  // namespace articulate::search::detail
