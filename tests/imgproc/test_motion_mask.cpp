#include <articulate/core/random.hpp>
#include <articulate/imgproc/motion_mask.hpp>

#include "test_support.hpp"

#include <cmath>
#include <cstdint>
#include <limits>

using namespace articulate;

TEST_CASE("motion mask of eq. 4.10: a moving square leaves no ghost") {
  // A bright 4x4 square moves right by 3 px per frame over a dark background.
  const auto frame = [](index_t x0) {
    image<std::uint8_t> f = make_image<std::uint8_t>(20, 8, 10);
    f.block(2, x0, 4, 4).setConstant(200);
    return f;
  };
  const image<std::uint8_t> f0 = frame(2), f1 = frame(5), f2 = frame(8);
  const image<std::uint8_t> m = motion_mask(f2, f1, f0, 30.0);
  // Differs from both earlier frames: columns 9..11 (in f2, in neither f1 at 5..8 nor
  // f0 at 2..5); column 8 is square in f1 too, so it is not in the mask; column 5 was
  // square in both f1 and f0 and is background now, so it is.
  for (index_t y = 0; y < 8; ++y)
    for (index_t x = 0; x < 20; ++x) {
      const bool expected = y >= 2 && y < 6 && ((x >= 9 && x < 12) || x == 5);
      CHECK(m(y, x) == (expected ? 255 : 0));
    }
  // The single difference with n-1 alone would also mark the ghost (columns 5..7).
  const image<std::uint8_t> single = motion_mask(f2, f1, f1, 30.0);
  CHECK(single(3, 6) == 255);
  CHECK(m(3, 6) == 0);
  // The threshold is strict: a difference equal to it does not count.
  CHECK(motion_mask(f2, f1, f0, 190.0).maxCoeff() == 0);
  CHECK(motion_mask(f2, f1, f0, 189.0).maxCoeff() == 255);
}

TEST_CASE("motion mask against a direct oracle on random frames, rgb and depth") {
  random_engine g(41);
  image<std::uint8_t> a(9, 13), b(9, 13), c(9, 13);
  for (index_t i = 0; i < a.size(); ++i) {
    a.data()[i] = static_cast<std::uint8_t>(uniform_index(g, 256));
    b.data()[i] = static_cast<std::uint8_t>(uniform_index(g, 256));
    c.data()[i] = static_cast<std::uint8_t>(uniform_index(g, 256));
  }
  const image<std::uint8_t> m = motion_mask(a, b, c, 60.0);
  for (index_t i = 0; i < a.size(); ++i) {
    const int da = std::abs(int(a.data()[i]) - int(b.data()[i])),
              dc = std::abs(int(a.data()[i]) - int(c.data()[i]));
    CHECK((m.data()[i] != 0) == (da > 60 && dc > 60));
  }
  // rgb8: the largest channel difference counts.
  image<rgb8> p = make_image<rgb8>(2, 1, rgb8{10, 10, 10}), q = p;
  q(0, 0) = rgb8{10, 50, 10};
  q(0, 1) = rgb8{30, 30, 30};
  const image<std::uint8_t> mr = motion_mask(q, p, p, 25.0);
  CHECK(mr(0, 0) == 255);
  CHECK(mr(0, 1) == 0);
  // Depth: NaN in any frame never moves.
  image<float> d0 = make_image<float>(3, 1, 2.0f), d1 = d0, d2 = make_image<float>(3, 1, 1.0f);
  d1(0, 1) = std::numeric_limits<float>::quiet_NaN();
  d2(0, 2) = std::numeric_limits<float>::quiet_NaN();
  const image<std::uint8_t> md = motion_mask(d2, d1, d0, 0.5);
  CHECK(md(0, 0) == 255);
  CHECK(md(0, 1) == 0);
  CHECK(md(0, 2) == 0);
  // A strided sub-view works as a frame.
  const image<std::uint8_t> sub =
      motion_mask(view(a).sub(1, 1, 4, 3), view(b).sub(1, 1, 4, 3), view(c).sub(1, 1, 4, 3), 60.0);
  CHECK((sub == m.block(1, 1, 3, 4)).all());
}

TEST_CASE("motion mask rejects bad input naming the parameter") {
  const image<std::uint8_t> a(4, 4), small(3, 4);
  image<std::uint8_t> out(4, 4), out_small(4, 3);
  CHECK_THROWS_NAMING(motion_mask(image_view<const std::uint8_t>(), a, a, 1.0, view(out)),
                      "frame_n");
  CHECK_THROWS_NAMING(motion_mask(a, small, a, 1.0, view(out)), "frame_n_minus_1");
  CHECK_THROWS_NAMING(motion_mask(a, a, small, 1.0, view(out)), "frame_n_minus_L");
  CHECK_THROWS_NAMING(motion_mask(a, a, a, 1.0, view(out_small)), "out_mask");
  CHECK_THROWS_NAMING(motion_mask(a, a, a, -1.0, view(out)), "threshold");
  CHECK_THROWS_NAMING(motion_mask(a, a, a, std::nan(""), view(out)), "threshold");
}
