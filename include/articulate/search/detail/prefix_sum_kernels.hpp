#pragma once
// The kernels of the row prefix sums (row_prefix_sums.hpp): a limb template's runs summed
// for row_lanes consecutive parent pixels side by side, and fixed-point sums converted and
// stored transposed, written once and instantiated for SSE2 and, picked at run time, AVX2
// (simd_dispatch.hpp). Internal to basic_row_prefix_sums.

#include <articulate/core/coordinates.hpp>
#include <articulate/core/simd_dispatch.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace articulate::search {
namespace detail {
inline constexpr index_t row_lanes = 32;
/// The prefix-sum kernels: out[i] = init[i] (0 without init) + the sum over runs r, in
/// order, of base[i + taps[2r]] - base[i + taps[2r + 1]] for row_lanes consecutive parents i. Each
/// lane adds the same differences in the same order as the one-parent loop (so doubles are
/// identical; the 32-bit fixed-point sums are exact anyway), lanes side by side. T is double or
/// std::uint32_t (fixed point, wrapping: see fixed_row_prefix_sums).
template <class T, int VectorBytes>
ARTICULATE_ALWAYS_INLINE void row_chunk_body(const T* base, const std::ptrdiff_t* taps,
                                             std::size_t ntaps, const T* init, T* out) {
#if defined(__GNUC__)
  // GCC/Clang vector extensions: plain IEEE double or wrapping unsigned lanes.
  typedef T vec __attribute__((vector_size(VectorBytes)));
  constexpr int lanes = VectorBytes / static_cast<int>(sizeof(T));
  // At most 8 accumulators per pass over the taps: with the loads they fill the 16
  // vector registers of SSE2 / AVX2 without spilling.
  constexpr int nv = std::min(8, static_cast<int>(row_lanes) / lanes);
  for (int pass = 0; pass < static_cast<int>(row_lanes); pass += nv * lanes) {
    vec acc[nv] = {};
    if (init != nullptr)
      for (int v = 0; v < nv; ++v) std::memcpy(&acc[v], init + pass + lanes * v, sizeof acc[v]);
    for (std::size_t r = 0; r < ntaps; r += 2) {
      const T* hi = base + taps[r] + pass;
      const T* lo = base + taps[r + 1] + pass;
#pragma GCC unroll 8
      for (int v = 0; v < nv; ++v) {
        vec h, l;
        std::memcpy(&h, hi + lanes * v, sizeof h);
        std::memcpy(&l, lo + lanes * v, sizeof l);
        acc[v] += h - l;
      }
    }
    for (int v = 0; v < nv; ++v)
      for (int i = 0; i < lanes; ++i) out[pass + lanes * v + i] = acc[v][i];
  }
#else
  T acc[row_lanes] = {};
  if (init != nullptr) std::copy_n(init, row_lanes, acc);
  for (std::size_t r = 0; r < ntaps; r += 2)
    for (index_t i = 0; i < row_lanes; ++i) acc[i] += base[taps[r] + i] - base[taps[r + 1] + i];
  for (index_t i = 0; i < row_lanes; ++i) out[i] = acc[i];
#endif
}
/// The SSE2 instance: 16-byte lanes.
template <class T>
inline void row_chunk_portable(const T* base, const std::ptrdiff_t* taps, std::size_t ntaps,
                               const T* init, T* out) {
  row_chunk_body<T, 16>(base, taps, ntaps, init, out);
}
#if ARTICULATE_AVX2_DISPATCH
/// The AVX2 instance: 32-byte lanes, for x86-64 CPUs that have AVX2 (the library is built
/// for baseline x86-64, so this is picked at run time, simd_dispatch.hpp). Same adds in the
/// same order.
template <class T>
ARTICULATE_TARGET_AVX2 inline void row_chunk_avx2(const T* base, const std::ptrdiff_t* taps,
                                                  std::size_t ntaps, const T* init, T* out) {
  row_chunk_body<T, 32>(base, taps, ntaps, init, out);
}
#endif

/// The same sums for count < row_lanes parents (a short row, or a row's last parents):
/// whole vectors as far as they go, the rest one lane at a time; the same additions.
template <class T, int VectorBytes>
ARTICULATE_ALWAYS_INLINE void row_tail_body(const T* base, const std::ptrdiff_t* taps,
                                            std::size_t ntaps, index_t count, const T* init,
                                            T* out) {
  T acc[row_lanes] = {};
  if (init != nullptr) std::copy_n(init, count, acc);
  index_t whole = 0;
#if defined(__GNUC__)
  typedef T vec __attribute__((vector_size(VectorBytes)));
  constexpr index_t lanes = VectorBytes / static_cast<index_t>(sizeof(T));
  whole = count / lanes * lanes;
  for (index_t v = 0; v < whole; v += lanes) {
    vec a;
    std::memcpy(&a, acc + v, sizeof a);
    for (std::size_t r = 0; r < ntaps; r += 2) {
      vec h, l;
      std::memcpy(&h, base + taps[r] + v, sizeof h);
      std::memcpy(&l, base + taps[r + 1] + v, sizeof l);
      a += h - l;
    }
    std::memcpy(acc + v, &a, sizeof a);
  }
#endif
  for (std::size_t r = 0; r < ntaps; r += 2) {
    const T* hi = base + taps[r];
    const T* lo = base + taps[r + 1];
    for (index_t i = whole; i < count; ++i) acc[i] += hi[i] - lo[i];
  }
  for (index_t i = 0; i < count; ++i) out[i] = acc[i];
}
#if ARTICULATE_AVX2_DISPATCH
template <class T>
ARTICULATE_TARGET_AVX2 inline void row_tail_avx2(const T* base, const std::ptrdiff_t* taps,
                                                 std::size_t ntaps, index_t count, const T* init,
                                                 T* out) {
  row_tail_body<T, 32>(base, taps, ntaps, count, init, out);
}
#endif
template <class T>
inline void row_tail(const T* base, const std::ptrdiff_t* taps, std::size_t ntaps, index_t count,
                     const T* init, T* out) {
#if ARTICULATE_AVX2_DISPATCH
  if (use_avx2()) return row_tail_avx2(base, taps, ntaps, count, init, out);
#endif
  row_tail_body<T, 16>(base, taps, ntaps, count, init, out);
}

/// out[k * stride + j] = float(int32(in[j * in_stride + k])) * quantum for j < 8, k < row_lanes:
/// eight offsets' fixed-point sums of row_lanes parents, converted and stored parent by parent (the
/// layout the search reads), by 8 x 8 transposes in registers. Converting through float is the same
/// number as through double (value()): both round i * 2^-k to 24 bits once, as long as 2^-k and the
/// products are normal floats (the caller checks).
template <int VectorBytes>
ARTICULATE_ALWAYS_INLINE void store_transposed_body(const std::uint32_t* in,
                                                    std::ptrdiff_t in_stride, float quantum,
                                                    float* out, std::ptrdiff_t stride) {
#if ARTICULATE_HAS_SHUFFLEVECTOR
  (void)VectorBytes;
  typedef float vf __attribute__((vector_size(32)));
  typedef std::int32_t vi __attribute__((vector_size(32)));
  // Unrolled by pragmas: at -O2 GCC 12 would keep the vector arrays in memory.
  for (index_t k = 0; k < row_lanes; k += 8) {
    vf r[8];
#pragma GCC unroll 8
    for (int j = 0; j < 8; ++j) {
      vi v;
      std::memcpy(&v, in + j * in_stride + k, sizeof v);
      r[j] = __builtin_convertvector(v, vf) * quantum;
    }
    // Pairs interleaved, then pairs of pairs, then halves: column i of r is row i of out.
    vf t[8], u[8];
#pragma GCC unroll 4
    for (int j = 0; j < 8; j += 2) {
      t[j] = __builtin_shufflevector(r[j], r[j + 1], 0, 8, 1, 9, 4, 12, 5, 13);
      t[j + 1] = __builtin_shufflevector(r[j], r[j + 1], 2, 10, 3, 11, 6, 14, 7, 15);
    }
#pragma GCC unroll 2
    for (int j = 0; j < 8; j += 4)
#pragma GCC unroll 2
      for (int h = 0; h < 2; ++h) {
        u[j + 2 * h] = __builtin_shufflevector(t[j + h], t[j + h + 2], 0, 1, 8, 9, 4, 5, 12, 13);
        u[j + 2 * h + 1] =
            __builtin_shufflevector(t[j + h], t[j + h + 2], 2, 3, 10, 11, 6, 7, 14, 15);
      }
#pragma GCC unroll 4
    for (int i = 0; i < 4; ++i) {
      const vf lo = __builtin_shufflevector(u[i], u[i + 4], 0, 1, 2, 3, 8, 9, 10, 11);
      const vf hi = __builtin_shufflevector(u[i], u[i + 4], 4, 5, 6, 7, 12, 13, 14, 15);
      std::memcpy(out + (k + i) * stride, &lo, sizeof lo);
      std::memcpy(out + (k + i + 4) * stride, &hi, sizeof hi);
    }
  }
#else
  (void)VectorBytes;
  for (index_t k = 0; k < row_lanes; ++k)
    for (int j = 0; j < 8; ++j)
      out[k * stride + j] =
          static_cast<float>(static_cast<std::int32_t>(in[j * in_stride + k])) * quantum;
#endif
}
#if ARTICULATE_AVX2_DISPATCH
ARTICULATE_TARGET_AVX2 inline void store_transposed_avx2(const std::uint32_t* in,
                                                         std::ptrdiff_t in_stride, float quantum,
                                                         float* out, std::ptrdiff_t stride) {
  store_transposed_body<32>(in, in_stride, quantum, out, stride);
}
#endif
inline void store_transposed(const std::uint32_t* in, std::ptrdiff_t in_stride, float quantum,
                             float* out, std::ptrdiff_t stride) {
#if ARTICULATE_AVX2_DISPATCH
  if (use_avx2()) return store_transposed_avx2(in, in_stride, quantum, out, stride);
#endif
  store_transposed_body<16>(in, in_stride, quantum, out, stride);
}

/// row_lanes parents' sums (see row_chunk_body), with the widest lanes the CPU has.
template <class T>
inline void row_chunk(const T* base, const std::ptrdiff_t* taps, std::size_t ntaps, const T* init,
                      T* out) {
#if ARTICULATE_AVX2_DISPATCH
  if (use_avx2()) return row_chunk_avx2(base, taps, ntaps, init, out);
#endif
  row_chunk_portable(base, taps, ntaps, init, out);
}
}  // namespace detail

}  // namespace articulate::search
