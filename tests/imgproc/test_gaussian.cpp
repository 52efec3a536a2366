#include <articulate/core/random.hpp>
#include <articulate/imgproc/gaussian.hpp>

#include "test_support.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

using namespace articulate;

TEST_CASE("gaussian kernel: normalised, symmetric, radius ceil(3 sigma)") {
  for (const double sigma : {0.1, 0.5, 1.0, 2.3}) {
    const std::vector<float> k = gaussian_kernel(sigma);
    const auto r = static_cast<std::size_t>(std::max(1.0, std::ceil(3 * sigma)));
    CHECK(k.size() == 2 * r + 1);
    CHECK(std::accumulate(k.begin(), k.end(), 0.0) == doctest::Approx(1.0).epsilon(1e-6));
    for (std::size_t i = 0; i < k.size(); ++i) CHECK(k[i] == k[k.size() - 1 - i]);
    CHECK(k[r] == *std::max_element(k.begin(), k.end()));
  }
  CHECK_THROWS_NAMING(gaussian_kernel(0.0), "sigma");
  CHECK_THROWS_NAMING(gaussian_kernel(-1.0), "sigma");
  CHECK_THROWS_NAMING(gaussian_kernel(std::nan("")), "sigma");
}

TEST_CASE("gaussian blur equals a direct 2-D convolution with reflect-101 borders") {
  random_engine g(61);
  for (const auto& [w, h] : {std::pair{1, 1}, {2, 5}, {13, 9}}) {
    image<float> in(h, w);
    for (index_t i = 0; i < in.size(); ++i) in.data()[i] = static_cast<float>(uniform(g, 0, 10));
    const double sigma = 1.2;
    const std::vector<float> k = gaussian_kernel(sigma);
    const auto r = static_cast<index_t>(k.size() / 2);
    image<float> out(h, w);
    gaussian_blur(in, view(out), sigma);
    for (index_t y = 0; y < h; ++y)
      for (index_t x = 0; x < w; ++x) {
        double s = 0;
        for (index_t j = -r; j <= r; ++j)
          for (index_t i = -r; i <= r; ++i)
            s += double(k[std::size_t(j + r)]) * double(k[std::size_t(i + r)]) *
                 double(in(reflect101(y + j, h), reflect101(x + i, w)));
        CHECK(out(y, x) == doctest::Approx(s).epsilon(1e-5));
      }
  }
  const image<float> flat = make_image<float>(7, 4, 3.5f);
  image<float> out(4, 7), small(3, 7);
  gaussian_blur(flat, view(out), 2.0);
  CHECK((out - 3.5f).abs().maxCoeff() < 1e-5f);
  CHECK_THROWS_NAMING(gaussian_blur(flat, view(small), 1.0), "out");
  CHECK_THROWS_NAMING(gaussian_blur(image_view<const float>(), view(out), 1.0), "in");
  CHECK_THROWS_NAMING(gaussian_blur(flat, view(out), -1.0), "sigma");
}
