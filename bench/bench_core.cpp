// Core costs: random variates, and this machine's ceilings for the rooflines of
// docs/performance.md:
//   BM_memcpy/<bytes>          memcpy between two buffers (bytes_per_second counts the
//                              bytes copied; each is read once and written once)
//   BM_peak_mul_add/<isa>      independent 8-lane float multiplies and adds (no FMA, as the
//                              library's kernels), items_per_second = float operations/s
//   BM_peak_div_sqrt/<isa>     independent 8-lane float divisions and square roots (the
//                              depth shading's per-pixel pair; with GCC the avx2 one takes
//                              the root in one instruction, as the shading does),
//                              items_per_second = lanes/s
// <isa> is sse2 (the baseline build) or avx2 (the dispatched kernels' target).
#include <articulate/core/image.hpp>
#include <articulate/core/random.hpp>
#include <articulate/core/simd_dispatch.hpp>

#include <benchmark/benchmark.h>

#include <cstddef>
#include <cstring>
#include <vector>

#if defined(__SSE__)
#include <xmmintrin.h>
#endif

static void BM_normal_variate(benchmark::State& state) {
  articulate::random_engine engine(1);
  for (auto _ : state) benchmark::DoNotOptimize(articulate::normal(engine));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_normal_variate);

static void BM_uniform01_variate(benchmark::State& state) {
  articulate::random_engine engine(1);
  for (auto _ : state) benchmark::DoNotOptimize(articulate::uniform01(engine));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_uniform01_variate);

static void BM_memcpy(benchmark::State& state) {
  const auto bytes = static_cast<std::size_t>(state.range(0));
  std::vector<unsigned char> a(bytes, 1), b(bytes, 2);
  bool flip = false;
  for (auto _ : state) {
    std::memcpy(flip ? a.data() : b.data(), flip ? b.data() : a.data(), bytes);
    benchmark::ClobberMemory();
    flip = !flip;
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(bytes));
}
// 100 KB (L2), 1.2 MB (a 640x480 float image: L2/L3), 2.4 MB (with the nearest map),
// 64 MB (memory).
BENCHMARK(BM_memcpy)->Arg(100 << 10)->Arg(1228800)->Arg(2457600)->Arg(64 << 20);

#if defined(__GNUC__)
namespace {
using vf8 = articulate::detail::vector_of<float, 32>::type;
constexpr int chains = 8;  // independent dependency chains, to reach throughput

// Per iteration: chains x 8 lanes x (one multiply + one add) on each of 64 steps.
template <int Dummy>
ARTICULATE_ALWAYS_INLINE void mul_add_body(benchmark::State& state) {
  vf8 v[chains];
  for (int c = 0; c < chains; ++c) v[c] = vf8{} + (1.0f + 0.001f * static_cast<float>(c));
  const vf8 m = vf8{} + 0.999999f, a = vf8{} + 1e-7f;
  for (auto _ : state) {
    for (int i = 0; i < 64; ++i)
      for (int c = 0; c < chains; ++c) v[c] = v[c] * m + a;
    benchmark::DoNotOptimize(v);
  }
  state.SetItemsProcessed(state.iterations() * 64 * chains * 8 * 2);
}
// Per iteration: chains x 8 lanes x (one division + one square root) on each of 16 steps.
template <int Dummy>
ARTICULATE_ALWAYS_INLINE void div_sqrt_body(benchmark::State& state) {
  vf8 v[chains];
  for (int c = 0; c < chains; ++c) v[c] = vf8{} + (2.0f + 0.001f * static_cast<float>(c));
  const vf8 k = vf8{} + 1.5f;
  for (auto _ : state) {
    for (int i = 0; i < 16; ++i)
      for (int c = 0; c < chains; ++c) {
        vf8 r = k / v[c];
#if defined(__x86_64__) && !defined(__clang__)
        if constexpr (Dummy == 1) {  // one 8-lane square root, as the AVX2 depth shading
          asm("vsqrtps %1, %0" : "=x"(r) : "x"(r));
          v[c] = r + 1.0f;
          continue;
        }
#endif
#if defined(__SSE__)
        __m128 lo = __builtin_shufflevector(r, r, 0, 1, 2, 3),
               hi = __builtin_shufflevector(r, r, 4, 5, 6, 7);
        lo = _mm_sqrt_ps(lo);
        hi = _mm_sqrt_ps(hi);
        r = __builtin_shufflevector(lo, hi, 0, 1, 2, 3, 4, 5, 6, 7);
#endif
        v[c] = r + 1.0f;  // stays in [1, 3]
      }
    benchmark::DoNotOptimize(v);
  }
  state.SetItemsProcessed(state.iterations() * 16 * chains * 8);
}
void BM_peak_mul_add_sse2(benchmark::State& state) { mul_add_body<0>(state); }
void BM_peak_div_sqrt_sse2(benchmark::State& state) { div_sqrt_body<0>(state); }
#if ARTICULATE_AVX2_DISPATCH
ARTICULATE_TARGET_AVX2 void BM_peak_mul_add_avx2(benchmark::State& state) {
  mul_add_body<1>(state);
}
ARTICULATE_TARGET_AVX2 void BM_peak_div_sqrt_avx2(benchmark::State& state) {
  div_sqrt_body<1>(state);
}
#endif
}  // namespace
BENCHMARK(BM_peak_mul_add_sse2)->Name("BM_peak_mul_add/sse2");
BENCHMARK(BM_peak_div_sqrt_sse2)->Name("BM_peak_div_sqrt/sse2");
#if ARTICULATE_AVX2_DISPATCH
BENCHMARK(BM_peak_mul_add_avx2)->Name("BM_peak_mul_add/avx2");
BENCHMARK(BM_peak_div_sqrt_avx2)->Name("BM_peak_div_sqrt/avx2");
#endif
#endif

BENCHMARK_MAIN();
