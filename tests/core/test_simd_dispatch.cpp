#include <articulate/core/simd_dispatch.hpp>

#include "test_support.hpp"

#include <vector>

using namespace articulate;

TEST_CASE("for_each_index_in_blocks visits every index below n once, in order") {
  for (int n = 0; n <= 50; ++n) {
    std::vector<int> seen;
    for_each_index_in_blocks<16>(n, [&](int i) { seen.push_back(i); });
    std::vector<int> want;
    for (int i = 0; i < n; ++i) want.push_back(i);
    CHECK(seen == want);
  }
  std::vector<long> seen;
  for_each_index_in_blocks<1>(3L, [&](long i) { seen.push_back(i); });
  CHECK(seen == std::vector<long>{0, 1, 2});
  for_each_index_in_blocks<8>(-5L, [&](long i) { seen.push_back(i); });  // nothing for n <= 0
  CHECK(seen.size() == 3);
}
