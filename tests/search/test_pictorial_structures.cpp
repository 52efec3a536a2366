// Pictorial structures (ref. [24]) against exhaustive search over the discretised states.
#include <articulate/core/random.hpp>
#include <articulate/search/pictorial_structures.hpp>

#include "test_support.hpp"

#include <limits>
#include <vector>

using namespace articulate;
using namespace articulate::search;

TEST_CASE("pictorial_structures: optimum and every root state equal exhaustive search") {
  for (std::uint64_t seed = 1; seed <= 2; ++seed) {
    random_engine g(seed);
    const index_t w = 6, h = 5, thetas = 3;
    // Part 0 root, part 1 child of 0, part 2 child of 1 (seed 2: child of 0, a star).
    std::vector<ps_part> parts(3);
    parts[1] = ps_part{0, point2d(2.0, 1.0), 1, 0.7f, 0.4f, 0.9f};
    parts[2] = ps_part{seed == 2 ? 0 : 1, point2d(-1.0, 2.0), 0, 0.3f, 0.8f, 0.5f};
    std::vector<std::vector<image<float>>> cost(3, std::vector<image<float>>(thetas));
    for (auto& part : cost)
      for (auto& c : part) {
        c.resize(h, w);
        for (index_t y = 0; y < h; ++y)
          for (index_t x = 0; x < w; ++x) c(y, x) = static_cast<float>(uniform(g, 0.0, 10.0));
      }
    cost[2][1](3, 4) = std::numeric_limits<float>::infinity();  // a forbidden state
    const auto r = pictorial_structures(parts, cost);
    double best = std::numeric_limits<double>::infinity();
    std::vector<ps_state> s(3);
    for (index_t t0 = 0; t0 < thetas; ++t0)
      for (index_t y0 = 0; y0 < h; ++y0)
        for (index_t x0 = 0; x0 < w; ++x0) {
          double root_best = std::numeric_limits<double>::infinity();
          s[0] = {x0, y0, t0};
          for (index_t t1 = 0; t1 < thetas; ++t1)
            for (index_t y1 = 0; y1 < h; ++y1)
              for (index_t x1 = 0; x1 < w; ++x1)
                for (index_t t2 = 0; t2 < thetas; ++t2)
                  for (index_t y2 = 0; y2 < h; ++y2)
                    for (index_t x2 = 0; x2 < w; ++x2) {
                      s[1] = {x1, y1, t1};
                      s[2] = {x2, y2, t2};
                      root_best = std::min(root_best, ps_energy(parts, cost, s));
                    }
          // For every root state: the returned cost and configuration are optimal.
          CHECK(r.root_cost[static_cast<std::size_t>(t0)](y0, x0) ==
                doctest::Approx(root_best).epsilon(1e-4));
          const auto conf = r.configuration(s[0]);
          REQUIRE(conf.size() == 3);
          CHECK(ps_energy(parts, cost, conf) == doctest::Approx(root_best).epsilon(1e-4));
          best = std::min(best, root_best);
        }
    CHECK(r.best_cost == doctest::Approx(best).epsilon(1e-4));
    CHECK(r.gdt_calls == 2 * static_cast<std::size_t>(thetas));
  }
}

TEST_CASE("pictorial_structures: bad input names the problem") {
  std::vector<ps_part> parts(2);
  parts[1].parent = 0;
  std::vector<std::vector<image<float>>> cost(
      2, std::vector<image<float>>(2, image<float>::Zero(4, 4)));
  CHECK_NOTHROW((void)pictorial_structures(parts, cost));
  CHECK_THROWS_NAMING(pictorial_structures({}, {}), "parts");
  auto bad = parts;
  bad[1].parent = 1;
  CHECK_THROWS_NAMING(pictorial_structures(bad, cost), "parts");
  bad = parts;
  bad[1].k_x = -1.0f;
  CHECK_THROWS_NAMING(pictorial_structures(bad, cost), "parts");
  auto bad_cost = cost;
  bad_cost[1][1] = image<float>::Zero(3, 4);
  CHECK_THROWS_NAMING(pictorial_structures(parts, bad_cost), "cost");
  bad_cost = cost;
  bad_cost.pop_back();
  CHECK_THROWS_NAMING(pictorial_structures(parts, bad_cost), "cost");
}
