#include <articulate/core/random.hpp>

#include "test_support.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

using namespace articulate;

TEST_CASE("SplitMix64 matches its published output") {
  splitmix64 mix{0};
  CHECK(mix() == 0xe220a8397b1dcdafULL);
  CHECK(mix() == 0x6e789e6aa1b965f4ULL);
  CHECK(mix() == 0x06c45d188009454fULL);
}

TEST_CASE("same seed, same sequence; different seeds or streams, different sequences") {
  random_engine a(42), b(42), c(43);
  std::vector<std::uint64_t> sa, sb, sc;
  for (int i = 0; i < 100; ++i) {
    sa.push_back(a());
    sb.push_back(b());
    sc.push_back(c());
  }
  CHECK(sa == sb);
  CHECK(sa != sc);
  random_engine s0 = make_stream(7, 0), s0again = make_stream(7, 0), s1 = make_stream(7, 1);
  CHECK(s0 == s0again);
  CHECK_FALSE(s0 == s1);
  CHECK(s0() != s1());
  // Variates too are identical for identical seeds.
  random_engine x(5), y(5);
  for (int i = 0; i < 100; ++i) {
    CHECK(normal(x) == normal(y));
    CHECK(uniform01(x) == uniform01(y));
    CHECK(uniform_index(x, 17) == uniform_index(y, 17));
  }
}

TEST_CASE("golden values pin the transforms (same on every compiler)") {
  random_engine engine(123456789);
  const double u = uniform01(engine);
  random_engine again(123456789);
  CHECK(u == static_cast<double>(again() >> 11) * 0x1.0p-53);
  // 32-bit engines are combined high word first.
  std::mt19937 mt(1), mt2(1);
  const std::uint64_t hi = mt2(), lo = mt2();
  CHECK(random_bits64(mt) == ((hi << 32) | lo));
}

TEST_CASE("uniform and normal moments") {
  random_engine engine(2024);
  const int n = 200000;
  double sum = 0, sum2 = 0, nsum = 0, nsum2 = 0, nsum3 = 0, nsum4 = 0;
  double lo = 1, hi = 0;
  for (int i = 0; i < n; ++i) {
    const double u = uniform01(engine);
    lo = std::min(lo, u);
    hi = std::max(hi, u);
    sum += u;
    sum2 += u * u;
    const double z = normal(engine);
    nsum += z;
    nsum2 += z * z;
    nsum3 += z * z * z;
    nsum4 += z * z * z * z;
  }
  // Standard errors: mean of U(0,1) 0.289/sqrt(n) = 6.5e-4; bounds below are > 5 s.e.
  CHECK(lo >= 0.0);
  CHECK(hi < 1.0);
  CHECK(sum / n == doctest::Approx(0.5).epsilon(0.008));
  CHECK(sum2 / n == doctest::Approx(1.0 / 3.0).epsilon(0.01));
  CHECK(std::abs(nsum / n) < 0.012);                       // s.e. 0.0022
  CHECK(nsum2 / n == doctest::Approx(1.0).epsilon(0.02));  // s.e. 0.0032
  CHECK(std::abs(nsum3 / n) < 0.05);                       // s.e. 0.0055
  CHECK(nsum4 / n == doctest::Approx(3.0).epsilon(0.05));  // s.e. 0.022
  random_engine e2(9);
  double shifted = 0;
  for (int i = 0; i < 10000; ++i) shifted += normal(e2, 5.0, 0.5);
  CHECK(shifted / 10000 == doctest::Approx(5.0).epsilon(0.01));
}

TEST_CASE("uniform_index is unbiased over small ranges (chi-square)") {
  random_engine engine(77);
  constexpr int k = 7, n = 70000;
  std::array<int, k> counts{};
  for (int i = 0; i < n; ++i) {
    const auto j = uniform_index(engine, k);
    REQUIRE(j < k);
    ++counts[j];
  }
  double chi2 = 0;
  for (const int c : counts) chi2 += (c - n / k) * (c - n / k) / double(n / k);
  CHECK(chi2 < 22.46);  // chi-square, 6 degrees of freedom, p = 0.001
  CHECK(uniform_index(engine, 1) == 0);
}

TEST_CASE("streams from one seed are uncorrelated") {
  random_engine a = make_stream(99, 0), b = make_stream(99, 1);
  const int n = 50000;
  double sab = 0;
  for (int i = 0; i < n; ++i) sab += normal(a) * normal(b);
  CHECK(std::abs(sab / n) < 0.02);  // s.e. 0.0045
}
