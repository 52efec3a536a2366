#pragma once
// Per-image maps the model-based features of sec. 5.3 read (eq. 5.6-5.9).
//
// Every feature of every candidate pose looks up the same few maps, so they are computed
// once per image and a feature costs a handful of look-ups:
//  - edge_distance: Euclidean distance to the nearest Canny edge, D_dist (eq. 5.6);
//  - nearest_edge: linear index y * width + x of that edge, P_dist (eq. 5.7), -1 if none;
//  - sobel_x, sobel_y: Sobel responses S_x, S_y read at the nearest edge (eq. 5.7);
//  - foreground, skin: integral images of the foreground mask and skin saliency, for the
//    disc sums of eq. 5.8-5.9.
// The struct is plain data: a host with its own edge detector or skin model fills it
// directly; make_feature_maps builds it with the library's Canny, EDT and Sobel.

#include <articulate/core/coordinates.hpp>
#include <articulate/core/error.hpp>
#include <articulate/core/image.hpp>
#include <articulate/distance/euclidean_distance_transform.hpp>
#include <articulate/imgproc/canny.hpp>
#include <articulate/imgproc/integral_image.hpp>
#include <articulate/imgproc/sobel.hpp>

#include <cmath>
#include <cstdint>
#include <string_view>

namespace articulate {

struct feature_maps {
  image<float> edge_distance;         ///< D_dist: distance to the nearest edge (+inf: none)
  image<std::int32_t> nearest_edge;   ///< P_dist: y * width + x of the nearest edge, -1: none
  image<float> sobel_x;               ///< S_x of the grey image
  image<float> sobel_y;               ///< S_y of the grey image
  integral_image<double> foreground;  ///< of Fg (0/1 mask or [0, 1]); empty table = all 0
  integral_image<double> skin;        ///< of the skin saliency; empty table = all 0

  [[nodiscard]] index_t width() const noexcept { return edge_distance.cols(); }
  [[nodiscard]] index_t height() const noexcept { return edge_distance.rows(); }
};

/// Throws invalid_argument naming `parameter` unless the maps are non-empty and of one
/// size (an integral image may be empty, meaning "no such cue").
inline void validate_feature_maps(const feature_maps& maps, std::string_view where,
                                  std::string_view parameter) {
  const index_t w = maps.width(), h = maps.height();
  require(w > 0 && h > 0, where, parameter, "must hold non-empty maps", w * h);
  const bool same = maps.nearest_edge.cols() == w && maps.nearest_edge.rows() == h &&
                    maps.sobel_x.cols() == w && maps.sobel_x.rows() == h &&
                    maps.sobel_y.cols() == w && maps.sobel_y.rows() == h &&
                    (maps.foreground.width() == 0 ||
                     (maps.foreground.width() == w && maps.foreground.height() == h)) &&
                    (maps.skin.width() == 0 || (maps.skin.width() == w && maps.skin.height() == h));
  require(same, where, parameter, "must hold maps of one size",
          std::to_string(w) + "x" + std::to_string(h));
}

/// Builds the maps of one image: Canny edges of `grey` (with `canny`), their exact EDT and
/// nearest-edge map, Sobel of `grey`, integral images of `foreground` and `skin`. Pass an
/// empty image for a cue that is not available (its features then read 0). Throws naming
/// "grey" (empty), "foreground" or "skin" (size differs from grey). Allocates the maps.
template <image_like Grey, image_like Foreground, image_like Skin>
[[nodiscard]] feature_maps make_feature_maps(const Grey& grey, const Foreground& foreground,
                                             const Skin& skin,
                                             const canny_options& canny_opts = {}) {
  constexpr std::string_view where = "articulate::make_feature_maps";
  const auto g = as_const_view(grey);
  require_non_empty(g, where, "grey");
  const auto fg = as_const_view(foreground);
  const auto sk = as_const_view(skin);
  if (!fg.empty()) require_same_size(g, fg, where, "foreground");
  if (!sk.empty()) require_same_size(g, sk, where, "skin");
  const index_t w = g.width(), h = g.height();
  feature_maps maps;
  const image<std::uint8_t> edges = canny(g, canny_opts);
  maps.edge_distance.resize(h, w);
  maps.nearest_edge.resize(h, w);
  squared_distance_transform(edges, view(maps.edge_distance), view(maps.nearest_edge));
  // Scalar std::sqrt: Eigen 3.4's vectorised float sqrt turns +inf ("no edge") into NaN.
  for (index_t y = 0; y < h; ++y)
    for (index_t x = 0; x < w; ++x) maps.edge_distance(y, x) = std::sqrt(maps.edge_distance(y, x));
  maps.sobel_x.resize(h, w);
  maps.sobel_y.resize(h, w);
  sobel(g, view(maps.sobel_x), view(maps.sobel_y));
  if (!fg.empty()) maps.foreground = integral_image<double>(fg);
  if (!sk.empty()) maps.skin = integral_image<double>(sk);
  return maps;
}

}  // namespace articulate
