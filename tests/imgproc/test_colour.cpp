#include <articulate/core/random.hpp>
#include <articulate/imgproc/colour.hpp>
#include <articulate/imgproc/colour_histogram.hpp>

#include "test_support.hpp"

#include <cmath>
#include <cstdint>
#include <numbers>

using namespace articulate;

namespace {
constexpr float pi = std::numbers::pi_v<float>;
}

TEST_CASE("rgb8 views a packed RGB buffer without a copy") {
  const std::uint8_t buffer[] = {10, 20, 30, 40, 50, 60, 70, 80, 90, 100, 110, 120};
  const image_view<const rgb8> v(reinterpret_cast<const rgb8*>(buffer), 2, 2);
  CHECK(v(1, 0) == rgb8{40, 50, 60});
  CHECK(v(0, 1) == rgb8{70, 80, 90});
}

TEST_CASE("rgb_to_hsv on the primaries, greys, and known colours") {
  const auto close = [](hsv a, float h, float s, float v) {
    return std::abs(a.h - h) < 1e-5f && std::abs(a.s - s) < 1e-6f && std::abs(a.v - v) < 1e-6f;
  };
  CHECK(close(rgb_to_hsv({255, 0, 0}), 0, 1, 1));
  CHECK(close(rgb_to_hsv({0, 255, 0}), 2 * pi / 3, 1, 1));
  CHECK(close(rgb_to_hsv({0, 0, 255}), 4 * pi / 3, 1, 1));
  CHECK(close(rgb_to_hsv({255, 255, 0}), pi / 3, 1, 1));
  CHECK(close(rgb_to_hsv({255, 0, 255}), 5 * pi / 3, 1, 1));
  CHECK(close(rgb_to_hsv({0, 0, 0}), 0, 0, 0));
  CHECK(close(rgb_to_hsv({128, 128, 128}), 0, 0, 128.0f / 255));
  CHECK(close(rgb_to_hsv({255, 0, 1}), 2 * pi - pi / 3 / 255, 1, 1));  // just below 2 pi
  CHECK(close(rgb_to_hsv({200, 100, 50}), pi / 3 * (50.0f / 150.0f), 0.75f, 200.0f / 255));
}

TEST_CASE("RGB -> HSV -> RGB round trips every 8-bit colour on a lattice") {
  index_t bad = 0;
  for (int r = 0; r < 256; r += 3)
    for (int g = 0; g < 256; g += 5)
      for (int b = 0; b < 256; b += 7) {
        const rgb8 c{std::uint8_t(r), std::uint8_t(g), std::uint8_t(b)};
        const hsv p = rgb_to_hsv(c);
        bad += !(p.h >= 0 && p.h < 2 * pi && p.s >= 0 && p.s <= 1 && p.v >= 0 && p.v <= 1);
        bad += !(hsv_to_rgb(p) == c);
      }
  CHECK(bad == 0);
  // Image versions, and hue taken modulo 2 pi / bad components clamped.
  image<rgb8> img(2, 3);
  for (index_t i = 0; i < img.size(); ++i)
    img.data()[i] = rgb8{std::uint8_t(40 * i), std::uint8_t(255 - 30 * i), std::uint8_t(7 * i)};
  image<hsv> h(2, 3);
  rgb_to_hsv(img, view(h));
  image<rgb8> back(2, 3);
  hsv_to_rgb(h, view(back));
  CHECK((back == img).all());
  CHECK(hsv_to_rgb(hsv{2 * pi + 2 * pi / 3, 1, 1}) == rgb8{0, 255, 0});
  CHECK(hsv_to_rgb(hsv{-2 * pi / 3, 1, 1}) == rgb8{0, 0, 255});
  CHECK(hsv_to_rgb(hsv{std::nanf(""), 2.0f, std::nanf("")}) == rgb8{0, 0, 0});
  image<rgb8> small(1, 3);
  CHECK_THROWS_NAMING(hsv_to_rgb(h, view(small)), "out");
  CHECK_THROWS_NAMING(rgb_to_hsv(image_view<const rgb8>(), view(h)), "input");
}

TEST_CASE("binning policies satisfy the concept and map colours to hand-computed bins") {
  static_assert(colour_binning<hs_binning>);
  static_assert(colour_binning<rgb_binning>);
  static_assert(!colour_binning<double>);
  const rgb_binning rgb{4};  // 64 levels per bin
  CHECK(rgb.bin_count() == 64);
  CHECK(rgb.bin({0, 0, 0}) == 0);
  CHECK(rgb.bin({255, 255, 255}) == 63);
  CHECK(rgb.bin({64, 0, 0}) == 16);
  CHECK(rgb.bin({63, 128, 200}) == 0 * 16 + 2 * 4 + 3);
  const hs_binning hs{6, 4};
  CHECK(hs.bin_count() == 24);
  CHECK(hs.bin({255, 0, 0}) == 0 * 4 + 3);      // hue 0, saturation 1 -> last s bin
  CHECK(hs.bin({0, 255, 0}) == 2 * 4 + 3);      // hue 2 pi / 3 -> bin 2 of 6
  CHECK(hs.bin({128, 128, 128}) == 0);          // grey: h = s = 0
  CHECK(hs.bin({200, 100, 50}) == 0 * 4 + 3);   // h = 20 deg, s = 0.75 -> s bin 3
  CHECK(hs.bin({100, 200, 150}) == 2 * 4 + 2);  // h = 150 deg, s = 0.5
}

TEST_CASE("histogram training under a mask and back-projection equal hand-computed bins") {
  // 4x2 training image; the mask selects 5 pixels: three of colour A, two of B.
  const rgb8 A{200, 120, 90}, B{30, 200, 40}, C{10, 10, 250};
  image<rgb8> train(2, 4);
  train << A, A, C, B, A, B, C, C;
  image<std::uint8_t> mask(2, 4);
  mask << 1, 255, 0, 1, 1, 7, 0, 0;
  for (int kind = 0; kind < 2; ++kind) {
    CAPTURE(kind);
    image<float> p;
    image<rgb8> test(1, 4);
    test << A, B, C, rgb8{201, 121, 91};  // the last shares A's bin in both models
    double expected_total = 0;
    if (kind == 0) {
      hs_histogram_model model;
      CHECK(model.empty());
      CHECK(model.train(train, mask) == 5);
      expected_total = model.total();
      CHECK(model.count(model.binning().bin(A)) == 3.0);
      p = model.back_project(test);
      CHECK(model.likelihood(A) == doctest::Approx(0.6));
    } else {
      rgb_histogram_model model;
      CHECK(model.train(train, mask) == 5);
      expected_total = model.total();
      p = model.back_project(test);
      CHECK(model.add(train) == 8);  // accumulates: now A 6, B 4, C 3 of 13
      CHECK(model.likelihood(A) == doctest::Approx(6.0 / 13.0));
    }
    CHECK(expected_total == 5.0);
    CHECK(p(0, 0) == doctest::Approx(0.6));
    CHECK(p(0, 1) == doctest::Approx(0.4));
    CHECK(p(0, 2) == 0.0f);
    CHECK(p(0, 3) == doctest::Approx(0.6));
  }
  // An all-zero mask leaves an empty model: likelihood 0 everywhere, no error.
  hs_histogram_model model;
  CHECK(model.train(train, image<std::uint8_t>(image<std::uint8_t>::Zero(2, 4))) == 0);
  CHECK(model.back_project(train).maxCoeff() == 0.0f);
}

TEST_CASE("histogram models reject bad bins, mismatched masks and outputs") {
  CHECK_THROWS_NAMING(hs_histogram_model(hs_binning{0, 32}), "hue_bins");
  CHECK_THROWS_NAMING(hs_histogram_model(hs_binning{30, -1}), "saturation_bins");
  CHECK_THROWS_NAMING(rgb_histogram_model(rgb_binning{300}), "bins_per_channel");
  hs_histogram_model model;
  const image<rgb8> img(3, 3);
  CHECK_THROWS_NAMING(model.train(img, image<std::uint8_t>(image<std::uint8_t>::Zero(2, 3))),
                      "mask");
  image<float> out(2, 3);
  CHECK_THROWS_NAMING(model.back_project(img, view(out)), "out");
  CHECK_THROWS_NAMING(model.back_project(image_view<const rgb8>(), view(out)), "pixels");
}
