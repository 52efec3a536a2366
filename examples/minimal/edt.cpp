// Minimal example: the exact Euclidean distance transform of a small binary mask.
// Two feature pixels; every pixel's squared distance is that to the nearer one.
#include <articulate/core/image.hpp>
#include <articulate/distance/euclidean_distance_transform.hpp>

#include <algorithm>
#include <cstdint>
#include <cstdio>

using namespace articulate;

int main() {
  const index_t width = 9, height = 5;
  image<std::uint8_t> mask(height, width);
  mask.setZero();
  mask(1, 1) = 1;  // (row, column): the feature at x = 1, y = 1
  mask(3, 7) = 1;  // and at x = 7, y = 3

  const edt_result r = nearest_feature_transform(mask);

  int wrong = 0;
  for (index_t y = 0; y < height; ++y) {
    for (index_t x = 0; x < width; ++x) {
      const index_t a = (x - 1) * (x - 1) + (y - 1) * (y - 1);
      const index_t b = (x - 7) * (x - 7) + (y - 3) * (y - 3);
      if (r.squared_distance(y, x) != static_cast<float>(std::min(a, b))) ++wrong;
      std::printf("%3.0f", static_cast<double>(r.squared_distance(y, x)));
    }
    std::printf("\n");
  }
  const point2i corner = nearest_point(r.nearest(height - 1, width - 1), width);
  std::printf("nearest feature to the bottom-right corner: (%ld, %ld)\n",
              static_cast<long>(corner.x()), static_cast<long>(corner.y()));
  if (corner != point2i(7, 3)) ++wrong;
  std::printf("%s: %d wrong pixels\n", wrong == 0 ? "ok" : "FAILED", wrong);
  return wrong == 0 ? 0 : 1;
}
