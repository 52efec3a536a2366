#include <articulate/core/random.hpp>
#include <articulate/imgproc/sobel.hpp>

#include "test_support.hpp"

#include <algorithm>
#include <cstdint>
#include <utility>

using namespace articulate;

namespace {
// Direct 3x3 convolution with reflect-101 borders: the oracle.
template <class T>
void direct_sobel(const image<T>& in, image<float>& gx, image<float>& gy) {
  const int kx[3][3] = {{-1, 0, 1}, {-2, 0, 2}, {-1, 0, 1}};
  const index_t w = in.cols(), h = in.rows();
  gx.resize(h, w);
  gy.resize(h, w);
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x) {
      double sx = 0, sy = 0;
      for (int j = -1; j <= 1; ++j)
        for (int i = -1; i <= 1; ++i) {
          const double v = static_cast<double>(in(reflect101(y + j, h), reflect101(x + i, w)));
          sx += kx[j + 1][i + 1] * v;
          sy += kx[i + 1][j + 1] * v;
        }
      gx(y, x) = static_cast<float>(sx);
      gy(y, x) = static_cast<float>(sy);
    }
}
}  // namespace

TEST_CASE("reflect-101 borders") {
  CHECK(reflect101(-1, 5) == 1);
  CHECK(reflect101(-2, 5) == 2);
  CHECK(reflect101(5, 5) == 3);
  CHECK(reflect101(6, 5) == 2);
  CHECK(reflect101(2, 5) == 2);
  CHECK(reflect101(-1, 1) == 0);
  CHECK(reflect101(1, 2) == 1);
  CHECK(reflect101(2, 2) == 0);
}

TEST_CASE("sobel equals a direct convolution on random images of many sizes") {
  random_engine engine(5);
  for (const auto& [w, h] : {std::pair{1, 1}, {1, 5}, {5, 1}, {2, 2}, {3, 7}, {17, 13}, {64, 48}}) {
    image<std::uint8_t> in(h, w);
    for (index_t i = 0; i < in.size(); ++i)
      in.data()[i] = static_cast<std::uint8_t>(uniform_index(engine, 256));
    image<float> gx(h, w), gy(h, w), ex, ey;
    sobel(in, gx, gy);
    direct_sobel(in, ex, ey);
    CHECK((gx - ex).abs().maxCoeff() == 0.0f);  // integers: exact
    CHECK((gy - ey).abs().maxCoeff() == 0.0f);
  }
}

TEST_CASE("sobel on float depth, on a strided sub-view, and the magnitude") {
  // A vertical step edge of height 1: |Sx| = 4 next to it, Sy = 0.
  image<float> depth = image<float>::Zero(6, 8);
  depth.rightCols(4).setConstant(1.0f);
  image<float> gx(6, 8), gy(6, 8);
  sobel(depth, gx, gy);
  CHECK(gx(2, 3) == 4.0f);
  CHECK(gx(2, 4) == 4.0f);
  CHECK(gx(2, 1) == 0.0f);
  CHECK(gy.abs().maxCoeff() == 0.0f);
  const image<float> m = sobel_magnitude(depth);
  CHECK(m(3, 3) == 4.0f);
  // A sub-view is processed as an image of its own (borders reflect inside it).
  const image_view<const float> roi = view(depth).sub(2, 1, 4, 4);
  image<float> rx(4, 4), ry(4, 4), ex, ey;
  sobel(roi, view(rx), view(ry));
  direct_sobel(image<float>(to_image(roi)), ex, ey);
  CHECK((rx - ex).abs().maxCoeff() == 0.0f);
  CHECK((ry - ey).abs().maxCoeff() == 0.0f);
}

TEST_CASE("sobel rejects empty and mismatched images") {
  image<float> in(4, 4), small(3, 4), out(4, 4);
  in.setZero();
  CHECK_THROWS_NAMING(sobel(image_view<const float>(), view(out), view(out)), "in");
  CHECK_THROWS_NAMING(sobel(in, view(small), view(out)), "gx");
  CHECK_THROWS_NAMING(sobel(in, view(out), view(small)), "gy");
  CHECK_THROWS_NAMING(sobel_magnitude(in, view(small)), "magnitude");
}

TEST_CASE("int16 sobel of 8-bit images is exact and equals the float version") {
  random_engine engine(6);
  for (const auto& [w, h] : {std::pair{1, 1}, {2, 3}, {31, 9}}) {
    image<std::uint8_t> in(h, w);
    for (index_t i = 0; i < in.size(); ++i)
      in.data()[i] = static_cast<std::uint8_t>(uniform_index(engine, 256));
    in(0, 0) = 255;  // extremes reach |S| = 1020
    image<std::int16_t> sx(h, w), sy(h, w);
    image<float> ex, ey;
    sobel(in, sx, sy);
    direct_sobel(in, ex, ey);
    CHECK((sx.cast<float>() - ex).abs().maxCoeff() == 0.0f);
    CHECK((sy.cast<float>() - ey).abs().maxCoeff() == 0.0f);
  }
  image<std::uint8_t> step = image<std::uint8_t>::Zero(3, 4);
  step.rightCols(2).setConstant(255);
  image<std::int16_t> sx(3, 4), sy(3, 4);
  sobel(step, sx, sy);
  CHECK(sx(1, 1) == 1020);
  image<std::int16_t> small(2, 4);
  CHECK_THROWS_NAMING(sobel(step, view(small), view(sy)), "gx");
}

TEST_CASE("replicated borders repeat the edge pixel") {
  random_engine g(5);
  for (const auto& [w, h] : {std::pair<index_t, index_t>{1, 1}, {1, 4}, {5, 1}, {7, 6}}) {
    image<std::uint8_t> img(h, w);
    for (index_t i = 0; i < img.size(); ++i)
      img.data()[i] = static_cast<std::uint8_t>(uniform_index(g, 256));
    const int kx[3][3] = {{-1, 0, 1}, {-2, 0, 2}, {-1, 0, 1}};
    image<std::int16_t> gx(h, w), gy(h, w);
    sobel(img, view(gx), view(gy), sobel_border::replicate);
    for (index_t y = 0; y < h; ++y)
      for (index_t x = 0; x < w; ++x) {
        int sx = 0, sy = 0;
        for (int j = -1; j <= 1; ++j)
          for (int i = -1; i <= 1; ++i) {
            const int v =
                img(std::clamp<index_t>(y + j, 0, h - 1), std::clamp<index_t>(x + i, 0, w - 1));
            sx += kx[j + 1][i + 1] * v;
            sy += kx[i + 1][j + 1] * v;
          }
        CHECK(gx(y, x) == sx);
        CHECK(gy(y, x) == sy);
      }
  }
}
