#include <articulate/core/image.hpp>

#include "test_support.hpp"

#include <cstdint>
#include <limits>
#include <numeric>
#include <vector>

using namespace articulate;

TEST_CASE("image is row-major with rows = height and (x, y) = (column, row)") {
  image<int> img = make_image<int>(5, 3, 0);  // width 5, height 3
  CHECK(img.rows() == 3);
  CHECK(img.cols() == 5);
  std::iota(img.data(), img.data() + img.size(), 0);
  const image_view<const int> v(img);
  CHECK(v.width() == 5);
  CHECK(v.height() == 3);
  CHECK(v.stride() == 5);
  CHECK(v(0, 0) == 0);
  CHECK(v(4, 0) == 4);   // last column of row 0
  CHECK(v(0, 1) == 5);   // first column of row 1
  CHECK(v(3, 2) == 13);  // 2 * 5 + 3
  CHECK(v(3, 2) == img(2, 3));
  CHECK(v.row(2)[1] == 11);
}

TEST_CASE("strided views over host memory and zero-copy sub-views") {
  // A 4x3 image inside a buffer with a row stride of 7 (padding after each row).
  std::vector<float> buffer(7 * 3, -1.0f);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 4; ++x)
      buffer[static_cast<std::size_t>(y * 7 + x)] = static_cast<float>(10 * y + x);
  const image_view<float> v(buffer.data(), 4, 3, 7);
  CHECK(v(3, 2) == 23.0f);
  CHECK(v.size() == 12);

  const image_view<float> roi = v.sub(1, 1, 2, 2);
  CHECK(roi.width() == 2);
  CHECK(roi.height() == 2);
  CHECK(roi.stride() == 7);
  CHECK(roi(0, 0) == 11.0f);
  CHECK(roi(1, 1) == 22.0f);
  CHECK(roi.data() == buffer.data() + 8);  // 1 * 7 + 1: no copy

  roi(1, 0) = 99.0f;  // writes through to the host buffer
  CHECK(buffer[9] == 99.0f);

  const image_view<float> nested = roi.sub(1, 1, 1, 1);
  CHECK(nested(0, 0) == 22.0f);
  CHECK(nested.data() == buffer.data() + 16);

  // The Eigen map shares pixels and honours the stride.
  auto m = roi.map();
  CHECK(m.rows() == 2);
  CHECK(m.cols() == 2);
  CHECK(m(1, 0) == 21.0f);
  CHECK(m.sum() == doctest::Approx(11 + 99 + 21 + 22));

  const image<float> copy = to_image(roi);
  CHECK(copy.rows() == 2);
  CHECK(copy(0, 1) == 99.0f);

  const image_view<const float> read_only = roi;  // writable converts to read-only
  CHECK(read_only(0, 1) == 21.0f);
}

TEST_CASE("sub-views at the border and empty sub-views") {
  image<int> img = make_image<int>(4, 4, 7);
  image_view<int> v(img);
  CHECK(v.sub(0, 0, 4, 4).size() == 16);
  CHECK(v.sub(3, 3, 1, 1)(0, 0) == 7);
  CHECK(v.sub(4, 4, 0, 0).empty());
  CHECK(v.sub(2, 1, 0, 3).empty());
  CHECK(v.bounds() == rect{0, 0, 4, 4});
  CHECK(v.contains(3, 3));
  CHECK_FALSE(v.contains(4, 0));
  CHECK_FALSE(v.contains(-1, 0));
}

TEST_CASE("sampled_rows keeps every step-th row from sampled_row_offset, sharing the pixels") {
  image<int> img = make_image<int>(4, 11, 0);
  for (index_t y = 0; y < 11; ++y)
    for (index_t x = 0; x < 4; ++x) img(y, x) = static_cast<int>(100 * y + x);
  const image_view<const int> v = view(img).sub(1, 1, 3, 10);  // a strided view to start from
  for (index_t step = 1; step <= 10; ++step) {
    const auto s = v.sampled_rows(step);
    const index_t first = sampled_row_offset(step);
    CHECK(s.width() == 3);
    CHECK(s.height() == (9 - first) / step + 1);
    for (index_t j = 0; j < s.height(); ++j)
      for (index_t x = 0; x < 3; ++x) CHECK(s(x, j) == v(x, first + j * step));
  }
  image_view<int> w = view(img);
  w.sampled_rows(3)(2, 1) = -7;  // a view: writes reach the image
  CHECK(img(4, 2) == -7);
  CHECK_THROWS_NAMING(v.sampled_rows(0), "step");
  CHECK_THROWS_NAMING(v.sampled_rows(11), "step");
  CHECK(image_view<const int>().sampled_rows(1).height() == 0);
  CHECK_THROWS_NAMING(image_view<const int>().sampled_rows(2), "step");
}

TEST_CASE("bad view arguments throw naming the parameter") {
  std::vector<int> buffer(16);
  CHECK_THROWS_NAMING(image_view<int>(buffer.data(), -1, 2), "width");
  CHECK_THROWS_NAMING(image_view<int>(buffer.data(), 2, -2), "height");
  CHECK_THROWS_NAMING(image_view<int>(buffer.data(), 4, 2, 3), "stride");
  CHECK_THROWS_NAMING(image_view<int>(nullptr, 2, 2), "data");
  CHECK_NOTHROW(image_view<int>(nullptr, 0, 0));
  const image_view<int> v(buffer.data(), 4, 4);
  CHECK_THROWS_NAMING(v.sub(3, 0, 2, 1), "region");   // past the right edge
  CHECK_THROWS_NAMING(v.sub(0, 3, 1, 2), "region");   // past the bottom
  CHECK_THROWS_NAMING(v.sub(-1, 0, 1, 1), "region");  // negative origin
  CHECK_THROWS_NAMING(v.sub(0, 0, -1, 1), "region");  // negative size
  CHECK_THROWS_NAMING(make_image<int>(-3, 2), "width");
  CHECK_THROWS_NAMING(make_image<int>(3, -2), "height");
  CHECK_THROWS_NAMING(require_non_empty(image_view<int>(), "f", "depth"), "depth");
  image<int> other = make_image<int>(3, 4);
  CHECK_THROWS_NAMING(require_same_size(v, image_view<int>(other), "f", "mask"), "mask");
}

TEST_CASE("error messages name where, the parameter, the rule and the value") {
  try {
    require(false, "articulate::f", "sigma", "must be >= 0", -2.5);
    FAIL("require(false) did not throw");
  } catch (const std::invalid_argument& e) {  // catchable as the standard type
    CHECK(std::string(e.what()) == "articulate::f: parameter 'sigma' must be >= 0 (got -2.5)");
  }
  CHECK_THROWS_NAMING(require_finite(std::nan(""), "f", "beta"), "beta");
  // A callable value is described only when the check fails.
  int described = 0;
  auto describe = [&] {
    ++described;
    return std::string("lazy");
  };
  require(true, "f", "x", "must hold", describe);
  CHECK(described == 0);
  try {
    require(false, "f", "x", "must hold", describe);
  } catch (const invalid_argument& e) {
    CHECK(std::string(e.what()) == "f: parameter 'x' must hold (got lazy)");
  }
  CHECK(described == 1);
  CHECK_NOTHROW(require_finite(1.0, "f", "beta"));
}

TEST_CASE("rect intersection and union") {
  const rect a{0, 0, 4, 4}, b{2, 3, 5, 5};
  CHECK(intersect(a, b) == rect{2, 3, 2, 1});
  CHECK(intersect(a, rect{10, 10, 1, 1}).empty());
  CHECK(unite(a, b) == rect{0, 0, 7, 8});
  CHECK(unite(rect{}, b) == b);
  CHECK(unite(a, rect{}) == a);
  CHECK(a.area() == 16);
  CHECK(rect{0, 0, -1, 5}.area() == 0);
}

// Owning images and views of either constness are image_like; other types are not.
static_assert(image_like<image<float>>);
static_assert(image_like<image_view<float>>);
static_assert(image_like<image_view<const std::uint8_t>>);
static_assert(!image_like<float>);
static_assert(!image_like<std::vector<float>>);
static_assert(std::is_same_v<pixel_type_t<image_view<const std::uint16_t>>, std::uint16_t>);

TEST_CASE("as_const_view accepts images and views alike") {
  image<int> img = make_image<int>(3, 2, 4);
  CHECK(as_const_view(img).data() == img.data());
  CHECK(as_const_view(view(img)).width() == 3);
  CHECK(as_const_view(image_view<const int>(img)).height() == 2);
}

TEST_CASE("require_positive") {
  CHECK_NOTHROW(require_positive(0.5, "f", "sigma"));
  CHECK_THROWS_NAMING(require_positive(0.0, "f", "sigma"), "sigma");
  CHECK_THROWS_NAMING(require_positive(-1.0f, "f", "width"), "width");
  CHECK_THROWS_NAMING(require_positive(std::numeric_limits<double>::infinity(), "f", "length"),
                      "length");
  CHECK_THROWS_NAMING(require_positive(std::nan(""), "f", "length"), "length");
}
