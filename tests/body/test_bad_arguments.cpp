// Bad arguments at the body layer's entry points: an exception naming the parameter, never
// a NaN pose.
#include <articulate/body/upper_body.hpp>

#include "test_support.hpp"

#include <cmath>
#include <limits>

using namespace articulate;

TEST_CASE("neutral_pose: a non-finite distance or a bad shape is rejected") {
  const body_shape s{};
  CHECK_THROWS_NAMING(neutral_pose(s, std::nan("")), "z");
  CHECK_THROWS_NAMING(neutral_pose(s, std::numeric_limits<double>::infinity()), "z");
  body_shape bad{};
  bad.forearm_length = std::nan("");
  CHECK_THROWS_NAMING(neutral_pose(bad, 2.0), "forearm_length");
  const upper_body_pose p = neutral_pose(s, 2.0);
  CHECK(p.lower_neck.z() == 2.0);
  CHECK(std::isfinite(p.hand_l.x()));
}
