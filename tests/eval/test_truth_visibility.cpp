// classify_truth_visibility: hand-made frames with known answers, and a brute-force
// oracle on random scenes.
#include <articulate/core/random.hpp>
#include <articulate/eval/truth_visibility.hpp>

#include "test_support.hpp"

#include <cmath>
#include <limits>

using namespace articulate;
using namespace articulate::eval;

namespace {
// Nine joints spread over a 20x16 frame, all at depth z.
frame_joints pose_at(double z) {
  frame_joints f;
  for (std::size_t j = 0; j < joint_count; ++j)
    f[j] = joint_observation{2.0 + 2.0 * static_cast<double>(j), 8.0, z};
  return f;
}
}  // namespace

TEST_CASE("truth_visibility: visible, hidden behind a nearer surface, outside the frame, absent") {
  image<float> depth(16, 20);  // rows, columns
  depth.setConstant(2.0f);
  const auto d = view(std::as_const(depth));
  // On the surface, or a limb's radius behind it: visible.
  CHECK(classify_truth_visibility(pose_at(2.0), d) == truth_visibility::visible);
  CHECK(classify_truth_visibility(pose_at(2.1), d) == truth_visibility::visible);
  // 30 cm behind every measured surface: hidden; with a 0.4 m slack visible again.
  CHECK(classify_truth_visibility(pose_at(2.3), d) == truth_visibility::hidden);
  CHECK(classify_truth_visibility(pose_at(2.3), d, {.slack_m = 0.4}) == truth_visibility::visible);
  // One joint behind a nearer patch one pixel off its point: hidden, unless the window is 0.
  frame_joints f = pose_at(2.0);
  depth(8, 5) = 1.5f;  // row 8, column 5; joint 1 sits at column 4
  CHECK(classify_truth_visibility(f, d) == truth_visibility::hidden);
  CHECK(classify_truth_visibility(f, d, {.window = 0}) == truth_visibility::visible);
  depth(8, 5) = 2.0f;
  // Unmeasured pixels say nothing, and a 2-D truth joint cannot be hidden.
  depth.setZero();
  CHECK(classify_truth_visibility(pose_at(3.0), d) == truth_visibility::visible);
  depth.setConstant(std::numeric_limits<float>::quiet_NaN());
  CHECK(classify_truth_visibility(pose_at(3.0), d) == truth_visibility::visible);
  depth.setConstant(1.0f);
  CHECK(classify_truth_visibility(pose_at(std::nan("")), d) == truth_visibility::visible);
  // Outside wins over hidden: a point rounding to column 20, or to row -1, or no point.
  f = pose_at(3.0);
  f[4].u = 19.6;
  CHECK(classify_truth_visibility(f, d) == truth_visibility::outside);
  f[4].u = 19.4;
  CHECK(classify_truth_visibility(f, d) == truth_visibility::hidden);
  f[4].v = -0.6;
  CHECK(classify_truth_visibility(f, d) == truth_visibility::outside);
  f[4] = joint_observation{};
  CHECK(classify_truth_visibility(f, d) == truth_visibility::outside);
  // No joint inside the image: absent (the subject has left the view); one back in: outside.
  CHECK(classify_truth_visibility(pose_at(2.0), image_view<const float>()) ==
        truth_visibility::absent);
  f = pose_at(2.0);
  for (auto& j : f) j.u += 20.0;  // columns 22-38 of a 20-wide frame
  CHECK(classify_truth_visibility(f, d) == truth_visibility::absent);
  f[0].u = 19.4;
  CHECK(classify_truth_visibility(f, d) == truth_visibility::outside);
  f[0] = joint_observation{};  // a joint without an image point is not inside either
  CHECK(classify_truth_visibility(f, d) == truth_visibility::absent);
  CHECK(name_of(truth_visibility::hidden) == "hidden");
  CHECK(name_of(truth_visibility::absent) == "absent");
}

TEST_CASE("truth_visibility: random scenes against a brute-force oracle") {
  random_engine g(12);
  image<float> depth(24, 30);
  int counts[4] = {0, 0, 0, 0};
  for (int k = 0; k < 400; ++k) {
    // A surface at 2.0-2.2 m with holes; the joints on it or about 0.15 m behind it.
    for (index_t y = 0; y < 24; ++y)
      for (index_t x = 0; x < 30; ++x)
        depth(y, x) = uniform01(g) < 0.2 ? 0.0f : static_cast<float>(uniform(g, 2.0, 2.2));
    const double behind = uniform01(g) < 0.5 ? 0.0 : 0.25;
    frame_joints f;
    // One scene in ten has walked off to the right, partly or wholly.
    const double shift = uniform01(g) < 0.1 ? uniform(g, 10.0, 40.0) : 0.0;
    for (auto& j : f)
      j = joint_observation{shift + uniform(g, -1.0, 31.0), uniform(g, -1.0, 25.0),
                            2.0 + behind + uniform(g, 0.0, 0.1)};
    // Oracle: no joint's rounded point in the frame (absent), some not (outside), then
    // any measured pixel within one pixel (Chebyshev) more than 12 cm nearer than a joint.
    bool outside = false, hidden = false;
    int inside = 0;
    for (const auto& j : f) {
      const long u = std::lround(j.u), v = std::lround(j.v);
      if (u < 0 || v < 0 || u >= 30 || v >= 24)
        outside = true;
      else
        ++inside;
    }
    if (!outside)
      for (const auto& j : f)
        for (long y = 0; y < 24; ++y)
          for (long x = 0; x < 30; ++x)
            if (std::labs(x - std::lround(j.u)) <= 1 && std::labs(y - std::lround(j.v)) <= 1 &&
                depth(y, x) > 0 && depth(y, x) < j.z - 0.12)
              hidden = true;
    const truth_visibility expected = inside == 0 ? truth_visibility::absent
                                      : outside   ? truth_visibility::outside
                                      : hidden    ? truth_visibility::hidden
                                                  : truth_visibility::visible;
    INFO("k=", k);
    CHECK(classify_truth_visibility(f, view(std::as_const(depth))) == expected);
    ++counts[static_cast<int>(expected)];
  }
  // The scenes reach every class.
  CHECK(counts[0] > 10);
  CHECK(counts[1] > 10);
  CHECK(counts[2] > 10);
  CHECK(counts[3] > 5);
}

TEST_CASE("truth_visibility: bad options throw naming them") {
  image<float> depth(4, 4);
  depth.setConstant(1.0f);
  const auto d = view(std::as_const(depth));
  CHECK_THROWS_NAMING(classify_truth_visibility(pose_at(1.0), d, {.slack_m = -0.1}), "slack_m");
  CHECK_THROWS_NAMING(classify_truth_visibility(pose_at(1.0), d, {.slack_m = std::nan("")}),
                      "slack_m");
  CHECK_THROWS_NAMING(classify_truth_visibility(pose_at(1.0), d, {.window = -1}), "window");
  CHECK_THROWS_NAMING(classify_truth_visibility(pose_at(1.0), d, {.window = 17}), "window");
}
