#pragma once
// Run-time choice of the widest vector unit for the hot loops that profit from it (the
// range likelihood's per-pixel sums, the limb-rectangle sums of the joint-tree search),
// and portable spellings of the compiler hints those loops need.
//
// The library is header-only and users build it for baseline x86-64 (SSE2), so a hot
// loop is written once as an always-inline body and instantiated twice: as is, and
// inside a function compiled for AVX2 (ARTICULATE_TARGET_AVX2), picked at run time by
// use_avx2(). Only "avx2" is enabled, not "fma": without fused multiply-adds both
// versions perform the same IEEE operations in the same order, so they give bit-identical
// results (what reproducibility across machines and the incremental evaluator's
// exactness need). A build that already targets AVX2 (-mavx2, -march=native), or a
// compiler without these GNU extensions, uses the one plain version.
//
//   ARTICULATE_ALWAYS_INLINE auto body(...) { ...loop... }
//   #if ARTICULATE_AVX2_DISPATCH
//   ARTICULATE_TARGET_AVX2 auto body_avx2(...) { return body(...); }
//   #endif
//   auto kernel(...) {
//   #if ARTICULATE_AVX2_DISPATCH
//     if (use_avx2()) return body_avx2(...);
//   #endif
//     return body(...);
//   }

// No-alias pointers, so loops that read some planes and write others vectorise.
#if defined(__GNUC__) || defined(__clang__) || defined(_MSC_VER)
#define ARTICULATE_RESTRICT __restrict
#else
#define ARTICULATE_RESTRICT
#endif

#if defined(__GNUC__)
#define ARTICULATE_ALWAYS_INLINE [[gnu::always_inline]] inline
#else
#define ARTICULATE_ALWAYS_INLINE inline
#endif

#include <atomic>

// __builtin_shufflevector on GNU vectors: Clang, and GCC from 12 on.
#if defined(__clang__)
#define ARTICULATE_HAS_SHUFFLEVECTOR __has_builtin(__builtin_shufflevector)
#elif defined(__GNUC__) && __GNUC__ >= 12
#define ARTICULATE_HAS_SHUFFLEVECTOR 1
#else
#define ARTICULATE_HAS_SHUFFLEVECTOR 0
#endif

#if defined(__GNUC__) && defined(__x86_64__) && !defined(__AVX2__)
#define ARTICULATE_AVX2_DISPATCH 1
#define ARTICULATE_TARGET_AVX2 __attribute__((target("avx2")))
#else
#define ARTICULATE_AVX2_DISPATCH 0
#define ARTICULATE_TARGET_AVX2
#endif

// The same for AVX-512 (F + BW + VL + DQ), used only by integer kernels whose results do
// not depend on the vector width (the integral image build); picked by use_avx512().
#if defined(__GNUC__) && defined(__x86_64__) && !defined(__AVX512BW__)
#define ARTICULATE_AVX512_DISPATCH 1
#define ARTICULATE_TARGET_AVX512 __attribute__((target("avx2,avx512f,avx512bw,avx512vl,avx512dq")))
#else
#define ARTICULATE_AVX512_DISPATCH 0
#define ARTICULATE_TARGET_AVX512
#endif

namespace articulate {

namespace detail {
inline std::atomic<bool> avx2_allowed{true};
inline std::atomic<bool> avx512_allowed{true};

#if defined(__GNUC__)
/// A GCC/Clang vector of Bytes bytes of T, for the loop bodies. A template, so the
/// attribute sees a dependent element type, which GCC needs to honour a dependent size.
template <class T, int Bytes>
struct vector_of {
  typedef T type __attribute__((vector_size(Bytes)));
};
#endif
}  // namespace detail

/// Calls f(i) for every i < n in increasing order: runs of Block with a constant trip count,
/// then the rest. GCC 12 at -O2 vectorises only loops that need no remainder, so a simple
/// loop written through this (an element-wise add, a min/max scan) vectorises at -O2 as it
/// does at -O3.
template <int Block, class Index, class F>
ARTICULATE_ALWAYS_INLINE void for_each_index_in_blocks(Index n, F&& f) {
  Index i = 0;
  for (; i + Block <= n; i += Block)
    for (int k = 0; k < Block; ++k) f(i + k);
  for (; i < n; ++i) f(i);
}

/// Turns the AVX2 and AVX-512 kernels off (false) or back on: every kind gives
/// bit-identical results, so this only changes speed; tests use it to check that identity.
inline void allow_avx2(bool allowed) noexcept {
  detail::avx2_allowed.store(allowed, std::memory_order_relaxed);
}

/// True when the dispatched kernels use AVX2: the running CPU has it, the build did
/// not already target it, and allow_avx2(false) is not in effect.
[[nodiscard]] inline bool use_avx2() noexcept {
#if ARTICULATE_AVX2_DISPATCH
  static const bool cpu = __builtin_cpu_supports("avx2") != 0;
  return cpu && detail::avx2_allowed.load(std::memory_order_relaxed);
#else
  return false;
#endif
}

/// Turns the AVX-512 kernels off (false) or back on, leaving the AVX2 ones as they are
/// (so tests can run each kind on a CPU that has both). Results are the same.
inline void allow_avx512(bool allowed) noexcept {
  detail::avx512_allowed.store(allowed, std::memory_order_relaxed);
}

/// True when the AVX-512 kernels run: the running CPU has AVX-512 F, BW, VL and DQ, the
/// build did not already target AVX-512 BW, and neither allow_avx2(false) nor
/// allow_avx512(false) is in effect.
[[nodiscard]] inline bool use_avx512() noexcept {
#if ARTICULATE_AVX512_DISPATCH
  static const bool cpu =
      __builtin_cpu_supports("avx512f") != 0 && __builtin_cpu_supports("avx512bw") != 0 &&
      __builtin_cpu_supports("avx512vl") != 0 && __builtin_cpu_supports("avx512dq") != 0;
  return cpu && detail::avx2_allowed.load(std::memory_order_relaxed) &&
         detail::avx512_allowed.load(std::memory_order_relaxed);
#else
  return false;
#endif
}

}  // namespace articulate
