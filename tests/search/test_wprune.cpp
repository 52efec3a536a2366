// wprune (Fig. 4.2) against a literal transcription of the pseudo-code.
#include <articulate/core/random.hpp>
#include <articulate/search/detail/offset_wprune.hpp>
#include <articulate/search/detail/tree_search_tables.hpp>
#include <articulate/search/wprune.hpp>

#include "test_support.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

using namespace articulate;
using namespace articulate::search;

namespace {
struct cand {
  std::vector<point2i> joints;
  double score;
};

// Fig. 4.2 verbatim: remove the lowest, insert it, remove everything within sigma, repeat.
std::vector<cand> fig_4_2(std::vector<cand> in, double sigma, std::size_t m) {
  std::vector<cand> out;
  while (out.size() < m && !in.empty()) {
    auto best = std::min_element(in.begin(), in.end(),
                                 [](const cand& a, const cand& b) { return a.score < b.score; });
    const cand x = *best;
    in.erase(best);
    out.push_back(x);
    std::erase_if(in,
                  [&](const cand& c) { return max_joint_distance(c.joints, x.joints) < sigma; });
  }
  return out;
}
}  // namespace

TEST_CASE("wprune equals a direct implementation of Fig. 4.2") {
  random_engine g(42);
  for (int trial = 0; trial < 30; ++trial) {
    std::vector<cand> in;
    const auto n = 1 + uniform_index(g, 60);
    for (std::uint64_t i = 0; i < n; ++i) {
      cand c;
      for (int j = 0; j < 3; ++j)
        c.joints.emplace_back(static_cast<index_t>(uniform_index(g, 50)),
                              static_cast<index_t>(uniform_index(g, 50)));
      c.score = uniform01(g);  // distinct with probability 1
      in.push_back(c);
    }
    const double sigma = 5.0 + 3.0 * static_cast<double>(trial % 5);
    const auto m = static_cast<index_t>(1 + trial % 7);
    const auto kept = wprune(
        in, [](const cand& c) { return c.score; },
        [](const cand& a, const cand& b) { return max_joint_distance(a.joints, b.joints); },
        wprune_options{sigma, m});
    const auto ref = fig_4_2(in, sigma, static_cast<std::size_t>(m));
    REQUIRE(kept.size() == ref.size());
    for (std::size_t k = 0; k < ref.size(); ++k) {
      CHECK(in[kept[k]].score == ref[k].score);
      CHECK(in[kept[k]].joints == ref[k].joints);
    }
    for (std::size_t a = 0; a < kept.size(); ++a)
      for (std::size_t b = 0; b < a; ++b)
        CHECK(max_joint_distance(in[kept[a]].joints, in[kept[b]].joints) >= sigma);
  }
}

TEST_CASE("wprune: generic candidate type, empty input, bad options") {
  const std::vector<double> xs{5.0, 1.0, 1.5, 9.0, 3.0};
  auto kept = wprune(
      xs, [](double x) { return x; }, [](double a, double b) { return std::abs(a - b); },
      wprune_options{1.0, 10});
  // 1.0 kept, 1.5 dropped (within 1), 3.0, 5.0, 9.0 kept.
  REQUIRE(kept.size() == 4);
  CHECK(xs[kept[0]] == 1.0);
  CHECK(xs[kept[1]] == 3.0);
  CHECK(wprune(
            std::vector<double>{}, [](double x) { return x; }, [](double, double) { return 0.0; })
            .empty());
  CHECK_THROWS_NAMING(wprune(
                          xs, [](double x) { return x; }, [](double, double) { return 0.0; },
                          wprune_options{-1.0, 3}),
                      "sigma");
  CHECK_THROWS_NAMING(wprune(
                          xs, [](double x) { return x; }, [](double, double) { return 0.0; },
                          wprune_options{1.0, 0}),
                      "m");
}

// The leaf-fusion form (offset_wprune.hpp): candidates are offsets from one parent pixel,
// each with a score; its picks must be Fig. 4.2's on the same candidates (ties to the lower
// offset), on both the SSE2 and the AVX2 instance, with inadmissible (+inf, dead) offsets.
TEST_CASE("offset_wprune equals Fig. 4.2 on offset candidates, SSE2 and AVX2 alike") {
  random_engine g(7);
  for (int trial = 0; trial < 60; ++trial) {
    const auto n = 1 + uniform_index(g, 70);  // paddings of every residue
    std::vector<point2i> offs;
    for (std::uint64_t i = 0; i < n; ++i)
      offs.emplace_back(static_cast<index_t>(uniform_index(g, 61)) - 30,
                        static_cast<index_t>(uniform_index(g, 61)) - 30);
    const double sigma = uniform(g, 0.0, 25.0);
    const auto m = 1 + uniform_index(g, 12);
    std::vector<float> cost(n);
    for (auto& c : cost) {
      const double u = uniform01(g);
      // Few distinct values, so ties are common; some offsets inadmissible.
      c = u < 0.15 ? std::numeric_limits<float>::infinity()
                   : static_cast<float>(uniform_index(g, 8)) - 3.0f;
    }
    const float base = static_cast<float>(uniform(g, -2.0, 2.0));
    std::vector<cand> in;
    for (std::size_t l = 0; l < n; ++l)
      if (cost[l] < std::numeric_limits<float>::infinity())
        in.push_back({{offs[l], point2i(static_cast<index_t>(l), 0)},
                      static_cast<double>(base + (cost[l] + 0.0f))});
    // Fig. 4.2 on the child's position only (the second "joint" records the offset and is
    // excluded from diff by comparing the first joint alone).
    std::vector<cand> expect;
    {
      auto rest = in;
      while (expect.size() < m && !rest.empty()) {
        auto best = std::min_element(rest.begin(), rest.end(), [](const cand& a, const cand& b) {
          return a.score < b.score;
        });
        const cand x = *best;
        rest.erase(best);
        expect.push_back(x);
        std::erase_if(rest, [&](const cand& c) {
          return max_joint_distance({c.joints[0]}, {x.joints[0]}) < sigma;
        });
      }
    }
    const search::detail::offset_wprune w(offs, search::detail::sigma_threshold(sigma));
    for (const bool avx2 : {false, true}) {
      allow_avx2(avx2);
      std::vector<float> score(n);
      std::vector<std::uint32_t> keys(w.padded()), picked(m);
      const std::size_t alive = w.keys_from_costs(cost.data(), base, score.data(), keys.data());
      CHECK(alive == in.size());
      const std::size_t kept = w.pick(keys.data(), m, picked.data());
      REQUIRE(kept == expect.size());
      for (std::size_t k = 0; k < kept; ++k) {
        CHECK(static_cast<index_t>(picked[k]) == expect[k].joints[1].x());
        CHECK(static_cast<double>(score[picked[k]]) == expect[k].score);
      }
    }
    allow_avx2(true);
  }
  // More offsets than a table serves: refused, naming them (the search then takes its
  // merge path for such a leaf).
  const std::vector<point2i> many(search::detail::wprune_max_offsets + 1, point2i(0, 0));
  CHECK_THROWS_NAMING(search::detail::offset_wprune(many, 4), "offsets");
}
