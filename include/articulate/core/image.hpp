#pragma once
// Owning images and non-owning strided views (x = column, y = row; see coordinates.hpp).
//
// An owning image is a plain Eigen row-major array, so all of Eigen's array
// arithmetic works on it. Algorithms take image_view<const T> as input and write into
// image_view<T>: a view wraps memory the host owns (a camera buffer, a cv::Mat,
// a libfreenect frame) without copying, with a row stride in elements, so a
// region of interest is itself a view. Bounds are checked when a view or sub-view
// is made, never per pixel.

#include <articulate/core/assert.hpp>
#include <articulate/core/coordinates.hpp>
#include <articulate/core/error.hpp>
#include <articulate/core/rect.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>

namespace articulate {

/// An owning image: rows = height, columns = width, row-major. Pixel (x, y) is img(y, x).
template <class T>
using image = Eigen::Array<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// A non-owning view of `height` rows of `width` pixels, rows `stride` elements apart.
/// T may be const (a read-only view). Copying a view copies the pointer, not pixels.
template <class T>
class image_view {
 public:
  using value_type = std::remove_const_t<T>;
  using eigen_map =
      Eigen::Map<std::conditional_t<std::is_const_v<T>, const image<value_type>, image<value_type>>,
                 Eigen::Unaligned, Eigen::OuterStride<>>;

  /// An empty view (0 x 0).
  image_view() = default;

  /// Wraps `height` rows of `width` pixels starting at `data`, rows `stride` elements apart.
  image_view(T* data, index_t width, index_t height, index_t stride)
      : data_(data), width_(width), height_(height), stride_(stride) {
    constexpr std::string_view where = "articulate::image_view";
    require(width >= 0, where, "width", "must be >= 0", width);
    require(height >= 0, where, "height", "must be >= 0", height);
    require(stride >= width, where, "stride", "must be >= width", stride);
    // Every element offset (up to stride * height) must be representable.
    require(height == 0 || stride <= std::numeric_limits<index_t>::max() / height, where,
            "stride * height", "must fit in index_t", stride);
    require(data != nullptr || width * height == 0, where, "data",
            "must not be null for a non-empty view", "nullptr");
  }

  /// Wraps a contiguous buffer (stride = width).
  image_view(T* data, index_t width, index_t height) : image_view(data, width, height, width) {}

  /// A view of a whole owning image.
  template <class U>
    requires std::is_same_v<std::remove_const_t<U>, value_type> &&
             (std::is_const_v<T> || !std::is_const_v<U>)
  image_view(Eigen::Array<U, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>& img)  // NOLINT
      : image_view(img.data(), img.cols(), img.rows(), img.cols()) {}

  template <class U>
    requires std::is_const_v<T> && std::is_same_v<U, value_type>
  image_view(const Eigen::Array<U, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>& img)  // NOLINT
      : image_view(img.data(), img.cols(), img.rows(), img.cols()) {}

  /// A writable view converts to a read-only one.
  template <class U>
    requires std::is_const_v<T> && std::is_same_v<U, value_type>
  image_view(const image_view<U>& other)  // NOLINT: implicit like T* -> const T*
      : data_(other.data()),
        width_(other.width()),
        height_(other.height()),
        stride_(other.stride()) {}

  [[nodiscard]] T* data() const noexcept { return data_; }
  [[nodiscard]] index_t width() const noexcept { return width_; }
  [[nodiscard]] index_t height() const noexcept { return height_; }
  [[nodiscard]] index_t stride() const noexcept { return stride_; }  ///< elements between rows
  [[nodiscard]] index_t size() const noexcept { return width_ * height_; }
  [[nodiscard]] bool empty() const noexcept { return width_ == 0 || height_ == 0; }
  [[nodiscard]] rect bounds() const noexcept { return rect{0, 0, width_, height_}; }
  [[nodiscard]] bool contains(index_t x, index_t y) const noexcept {
    return x >= 0 && y >= 0 && x < width_ && y < height_;
  }

  /// Pixel at column x, row y. Unchecked.
  [[nodiscard]] T& operator()(index_t x, index_t y) const noexcept {
    return data_[y * stride_ + x];
  }
  /// Pointer to the first pixel of row y. Unchecked.
  [[nodiscard]] T* row(index_t y) const noexcept { return data_ + y * stride_; }

  /// A zero-copy view of the region r, which must lie inside this view.
  [[nodiscard]] image_view sub(const rect& r) const {
    constexpr std::string_view where = "articulate::image_view::sub";
    // Checked on every call (hot paths take sub-views too): the messages are built only
    // on failure.
    const auto region = [&r] { return describe(r); };
    require(r.width >= 0 && r.height >= 0, where, "region", "must have a non-negative size",
            region);
    if (!(r.x >= 0 && r.y >= 0 && r.right() <= width_ && r.bottom() <= height_)) [[unlikely]]
      throw_invalid_argument(
          where, "region",
          "must lie inside the " + std::to_string(width_) + "x" + std::to_string(height_) + " view",
          describe(r));
    if (r.empty()) return image_view(data_, 0, 0, 0);
    return image_view(data_ + r.y * stride_ + r.x, r.width, r.height, stride_);
  }
  [[nodiscard]] image_view sub(index_t x, index_t y, index_t width, index_t height) const {
    return sub(rect{x, y, width, height});
  }

  /// Every `step`-th row from row sampled_row_offset(step), sharing the pixels (a
  /// larger stride, no copy): a row-sampled frame, as pinhole_camera::sampled_rows sees
  /// it. Throws naming `step` unless 1 <= step <= height() (at least one row is kept).
  [[nodiscard]] image_view sampled_rows(index_t step) const {
    require(step >= 1 && step <= std::max<index_t>(1, height_),
            "articulate::image_view::sampled_rows", "step",
            "must be in [1, height] (height " + std::to_string(height_) + ")", step);
    if (step == 1 || height_ == 0) return *this;
    ARTICULATE_ASSERT(
        sampled_row_offset(step) + (sampled_row_count(height_, step) - 1) * step < height_,
        "image_view::sampled_rows: the last sampled row must lie inside the view");
    return image_view(data_ + sampled_row_offset(step) * stride_, width_,
                      sampled_row_count(height_, step), stride_ * step);
  }

  /// The view as an Eigen array expression (rows = height), sharing the pixels.
  [[nodiscard]] eigen_map map() const noexcept {
    return eigen_map(data_, height_, width_, Eigen::OuterStride<>(stride_));
  }

 private:
  static std::string describe(const rect& r) {
    return "x=" + std::to_string(r.x) + " y=" + std::to_string(r.y) +
           " width=" + std::to_string(r.width) + " height=" + std::to_string(r.height);
  }

  T* data_ = nullptr;
  index_t width_ = 0;
  index_t height_ = 0;
  index_t stride_ = 0;
};

template <class T>
image_view(Eigen::Array<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>&) -> image_view<T>;
template <class T>
image_view(const Eigen::Array<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>&)
    -> image_view<const T>;

/// A read-only view of an owning image.
template <class T>
[[nodiscard]] image_view<const T> view(const image<T>& img) {
  return image_view<const T>(img);
}
/// A writable view of an owning image.
template <class T>
[[nodiscard]] image_view<T> view(image<T>& img) {
  return image_view<T>(img);
}

/// Read-only view of an owning image or of any view: lets a generic algorithm accept
/// image<T>, image_view<T> and image_view<const T> alike. Algorithms whose pixel type
/// is fixed take image_view<const float> directly (implicit conversions do the rest);
/// algorithms generic over the pixel type take `const In&` constrained by image_like
/// and call as_const_view, because template deduction would not convert.
template <class T>
[[nodiscard]] image_view<const T> as_const_view(const image<T>& img) {
  return image_view<const T>(img);
}
template <class T>
[[nodiscard]] image_view<const std::remove_const_t<T>> as_const_view(const image_view<T>& v) {
  return v;
}

/// An owning image or a view (anything as_const_view accepts).
template <class X>
concept image_like = requires(const X& x) { as_const_view(x); };

/// The pixel type of an image_like type.
template <image_like X>
using pixel_type_t = typename decltype(as_const_view(std::declval<const X&>()))::value_type;

/// A contiguous owning copy of a view's pixels.
template <class T>
[[nodiscard]] image<std::remove_const_t<T>> to_image(const image_view<T>& v) {
  return v.map();
}

/// An owning image of the given width and height filled with `value`.
template <class T>
[[nodiscard]] image<T> make_image(index_t width, index_t height, T value = T{}) {
  constexpr std::string_view where = "articulate::make_image";
  require(width >= 0, where, "width", "must be >= 0", width);
  require(height >= 0, where, "height", "must be >= 0", height);
  return image<T>::Constant(height, width, value);
}

/// Throws unless `v` has at least one pixel.
template <class T>
void require_non_empty(const image_view<T>& v, std::string_view where, std::string_view parameter) {
  require(!v.empty(), where, parameter, "must not be empty",
          [&] { return std::to_string(v.width()) + "x" + std::to_string(v.height()); });
}

/// Throws unless `a` and `b` have the same width and height.
template <class T, class U>
void require_same_size(const image_view<T>& a, const image_view<U>& b, std::string_view where,
                       std::string_view parameter) {
  if (a.width() == b.width() && a.height() == b.height()) return;
  throw_invalid_argument(where, parameter,
                         "must be " + std::to_string(a.width()) + "x" + std::to_string(a.height()),
                         std::to_string(b.width()) + "x" + std::to_string(b.height()));
}

}  // namespace articulate
