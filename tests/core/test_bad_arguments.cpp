// Bad arguments at the core layer's entry points: an exception naming the parameter, never
// a signed overflow.
#include <articulate/core/camera.hpp>
#include <articulate/core/image.hpp>
#include <articulate/core/rect.hpp>

#include "test_support.hpp"

#include <cstdint>
#include <limits>
#include <vector>

using namespace articulate;

namespace {
constexpr index_t big = std::numeric_limits<index_t>::max();
constexpr index_t small = std::numeric_limits<index_t>::min();
}  // namespace

TEST_CASE("rect: the ends and the area saturate instead of overflowing") {
  CHECK(rect{2, 0, big, 1}.right() == big);
  CHECK(rect{0, 5, 1, big}.bottom() == big);
  CHECK(rect{-3, 0, small, 1}.right() == small);
  CHECK(rect{0, 0, big, big}.area() == big);
  CHECK(rect{1, 2, 3, 4}.right() == 4);
  // Clipping a huge rectangle to an image gives the image's part.
  CHECK(intersect(rect{2, 0, big, 1}, rect{0, 0, 10, 10}) == rect{2, 0, 8, 1});
  CHECK(intersect(rect{small, small, big, big}, rect{0, 0, 10, 10}).empty());
  CHECK(unite(rect{small, 0, 1, 1}, rect{big - 1, 0, 1, 1}).width == big);
}

TEST_CASE("image_view::sub: a region whose end overflows is rejected, not wrapped") {
  std::vector<float> pixels(12, 0.0f);
  const image_view<float> v(pixels.data(), 4, 3);
  CHECK_THROWS_NAMING(v.sub(1, 0, big, 1), "region");
  CHECK_THROWS_NAMING(v.sub(big, 0, 1, 1), "region");
  CHECK_THROWS_NAMING(v.sub(0, big, 1, big), "region");
  CHECK(v.sub(1, 1, 3, 2).width() == 3);
}

TEST_CASE("image_view: sizes whose pixel count overflows are rejected") {
  const index_t huge = index_t{1} << 62;
  CHECK_THROWS_NAMING(image_view<const float>(nullptr, huge, 4, huge), "stride * height");
  std::vector<float> one(1);
  CHECK_THROWS_NAMING(image_view<float>(one.data(), 1, big, 2), "stride * height");
}

TEST_CASE("pinhole_camera::scaled: a factor making a side beyond 2^20 pixels is rejected") {
  const pinhole_camera c{525, 525, 319.5, 239.5, 640, 480};
  CHECK_THROWS_NAMING(c.scaled(1e300), "factor");
  CHECK_THROWS_NAMING(c.scaled(2000.0), "factor");
  const pinhole_camera half = c.scaled(0.5);
  CHECK(half.width == 320);
  CHECK(half.height == 240);
}
