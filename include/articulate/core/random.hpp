#pragma once
// Reproducible random numbers: the same seed gives the same results on every compiler
// and platform.
//
// Every stochastic routine takes its engine by reference and never seeds one itself.
// The standard library's distributions are implementation-defined (libstdc++ and
// libc++ give different normals for the same engine), so variates here are made from
// the engine's raw bits with our own transforms: the same seed gives the same
// sequence on every compiler. (The normal variate uses std::log and std::sqrt;
// sqrt is exact in IEEE arithmetic and log is identical wherever the C library is.)
//
// Any std::uniform_random_bit_generator whose range is 32 or 64 full bits works
// (std::mt19937, std::mt19937_64, random_engine below). random_engine is
// xoshiro256**: small state, fast, and independent streams are cheap to derive.

#include <articulate/core/assert.hpp>

#include <array>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>
#include <random>

namespace articulate {

/// SplitMix64: used to expand a seed into engine state and to derive streams.
struct splitmix64 {
  using result_type = std::uint64_t;
  std::uint64_t state = 0;

  static constexpr result_type min() noexcept { return 0; }
  static constexpr result_type max() noexcept { return std::numeric_limits<result_type>::max(); }
  constexpr result_type operator()() noexcept {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
};

/// xoshiro256** (Blackman and Vigna 2018), seeded through SplitMix64.
class random_engine {
 public:
  using result_type = std::uint64_t;

  constexpr explicit random_engine(std::uint64_t seed = 0) noexcept { reseed(seed); }

  constexpr void reseed(std::uint64_t seed) noexcept {
    splitmix64 mix{seed};
    for (auto& word : s_) word = mix();
  }

  static constexpr result_type min() noexcept { return 0; }
  static constexpr result_type max() noexcept { return std::numeric_limits<result_type>::max(); }

  constexpr result_type operator()() noexcept {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  friend constexpr bool operator==(const random_engine&, const random_engine&) = default;

 private:
  static constexpr std::uint64_t rotl(std::uint64_t x, int k) noexcept {
    return (x << k) | (x >> (64 - k));
  }
  std::array<std::uint64_t, 4> s_{};
};

/// Stream `stream` of the family seeded by `seed`: streams with different indices are
/// statistically independent, and a stream depends only on (seed, stream), never on
/// how many threads run them. This is how parallel chains get their engines.
[[nodiscard]] constexpr random_engine make_stream(std::uint64_t seed,
                                                  std::uint64_t stream) noexcept {
  splitmix64 mix{seed ^ (0x6a09e667f3bcc909ULL * (stream + 1))};
  const std::uint64_t a = mix();
  const std::uint64_t b = mix();
  return random_engine(a ^ (b << 1) ^ stream);
}

/// An engine whose range is a full 32- or 64-bit word, so raw bits can be used directly.
template <class G>
concept bit_engine = std::uniform_random_bit_generator<std::remove_reference_t<G>> &&
                     std::remove_reference_t<G>::min() == 0 &&
                     (std::remove_reference_t<G>::max() == 0xffffffffULL ||
                      std::remove_reference_t<G>::max() == 0xffffffffffffffffULL);

/// 64 random bits (two draws from a 32-bit engine).
template <bit_engine G>
[[nodiscard]] std::uint64_t random_bits64(G& engine) {
  if constexpr (std::remove_reference_t<G>::max() == 0xffffffffULL) {
    const std::uint64_t hi = static_cast<std::uint64_t>(engine());
    const std::uint64_t lo = static_cast<std::uint64_t>(engine());
    return (hi << 32) | lo;
  } else {
    return static_cast<std::uint64_t>(engine());
  }
}

/// Uniform double in [0, 1), 53 random bits.
template <bit_engine G>
[[nodiscard]] double uniform01(G& engine) {
  return static_cast<double>(random_bits64(engine) >> 11) * 0x1.0p-53;
}

/// Uniform double in [lo, hi).
template <bit_engine G>
[[nodiscard]] double uniform(G& engine, double lo, double hi) {
  return lo + (hi - lo) * uniform01(engine);
}

namespace detail {
/// The full 128-bit product of two 64-bit words, as (high, low); portable, no __int128.
constexpr void multiply_64x64(std::uint64_t a, std::uint64_t b, std::uint64_t& high,
                              std::uint64_t& low) noexcept {
  const std::uint64_t a_lo = a & 0xffffffffULL, a_hi = a >> 32;
  const std::uint64_t b_lo = b & 0xffffffffULL, b_hi = b >> 32;
  const std::uint64_t lo_lo = a_lo * b_lo, hi_lo = a_hi * b_lo;
  const std::uint64_t lo_hi = a_lo * b_hi, hi_hi = a_hi * b_hi;
  const std::uint64_t cross = (lo_lo >> 32) + (hi_lo & 0xffffffffULL) + lo_hi;
  high = hi_hi + (hi_lo >> 32) + (cross >> 32);
  low = (cross << 32) | (lo_lo & 0xffffffffULL);
}
}  // namespace detail

/// Uniform integer in [0, n), unbiased (Lemire's multiply-and-reject). n must be > 0.
template <bit_engine G>
[[nodiscard]] std::uint64_t uniform_index(G& engine, std::uint64_t n) {
  ARTICULATE_ASSERT(n > 0, "uniform_index: n must be > 0 ([0, 0) is empty)");
  std::uint64_t high = 0, low = 0;
  detail::multiply_64x64(random_bits64(engine), n, high, low);
  if (low < n) {
    const std::uint64_t threshold = (0 - n) % n;
    while (low < threshold) detail::multiply_64x64(random_bits64(engine), n, high, low);
  }
  ARTICULATE_ASSERT(high < n, "uniform_index: the draw must lie in [0, n)");
  return high;
}

/// Standard normal variate (Marsaglia's polar method: no sine or cosine involved).
template <bit_engine G>
[[nodiscard]] double normal(G& engine) {
  for (;;) {
    const double u = 2.0 * uniform01(engine) - 1.0;
    const double v = 2.0 * uniform01(engine) - 1.0;
    const double s = u * u + v * v;
    if (s > 0.0 && s < 1.0) return u * std::sqrt(-2.0 * std::log(s) / s);
  }
}

/// Normal variate with the given mean and standard deviation.
template <bit_engine G>
[[nodiscard]] double normal(G& engine, double mean, double sigma) {
  return mean + sigma * normal(engine);
}

}  // namespace articulate
