#pragma once
// The renderer policy (sec. 7.2): turns a body into screen-space parts that can be
// drawn into a min-depth buffer one at a time, each with conservative screen bounds.
// The incremental evaluator (incremental_evaluator.hpp) relies on exactly this: it
// compares the parts of two bodies to find what changed, re-draws only the dirty
// rectangle, and gets bit-identical depths because draw() is a pure function of the
// part and the pixel. A finer body model plugs in by providing the same members.

#include <articulate/core/camera.hpp>
#include <articulate/core/image.hpp>
#include <articulate/core/rect.hpp>
#include <articulate/render/row_spans.hpp>

#include <concepts>
#include <cstddef>
#include <limits>
#include <string>
#include <string_view>

namespace articulate {

/// R renders `typename R::body_type` through `typename R::parts_type` (an indexable,
/// fixed-size container of equality-comparable parts, e.g. std::array):
///  - r.project(body, camera) validates the body (throws naming the bad parameter) and
///    returns its parts;
///  - R::bounds(part) is a rectangle inside the image holding every pixel draw() can
///    write (empty for a part that draws nothing, e.g. one behind the camera);
///  - R::draw(part, depth, clip) lowers depth(x, y) to the part's depth at the pixels of
///    `clip` it covers (min z-buffer), the same value whatever the clip.
template <class R>
concept depth_renderer =
    requires(const R& r, const typename R::body_type& body, const pinhole_camera& camera,
             const typename R::parts_type& parts, image_view<float> depth, const rect& clip) {
      { r.project(body, camera) } -> std::same_as<typename R::parts_type>;
      { parts.size() } -> std::convertible_to<std::size_t>;
      { parts[0] == parts[0] } -> std::convertible_to<bool>;
      { R::bounds(parts[0]) } -> std::same_as<rect>;
      R::draw(parts[0], depth, clip);
    };

/// A depth_renderer whose draw() splits into coverage and shading, so the incremental
/// evaluator can keep each part's coverage and re-render only the pixels a change can
/// reach instead of their bounding rectangle:
///  - R::for_each_span(part, clip, f) calls f(y, x0, x1) for each run [x0, x1) of row y
///    inside `clip` (a rect) that draw() writes, and for no other pixel;
///  - R::shade(part, row, y, x0, x1) lowers row[x] (row = pointer to the first pixel of
///    row y) to the part's depth for x in [x0, x1), exactly as draw() does there.
/// Optionally, R::shade_in_blocks(part, row, y, x0, x1) with a constant R::shade_block does
/// what shade() does but may read and rewrite unchanged every pixel of the shade_block-pixel
/// blocks the run touches (the evaluator's rows are padded for it): whole masked vectors.
template <class R>
concept span_renderer =
    depth_renderer<R> && requires(const typename R::parts_type& parts, const rect& clip, float* row,
                                  index_t y, void (*f)(index_t, index_t, index_t)) {
      R::for_each_span(parts[0], clip, f);
      R::shade(parts[0], row, y, y, y);
    };

/// The value of a depth-buffer pixel no part covers (has_depth() is false for it).
inline constexpr float no_model_depth = std::numeric_limits<float>::infinity();

/// Renders `body` into `depth` (camera-sized): every pixel is first set to
/// no_model_depth (+infinity), then each part is drawn. Allocates nothing.
template <depth_renderer Renderer>
void render_depth(const Renderer& renderer, const typename Renderer::body_type& body,
                  const pinhole_camera& camera, image_view<float> depth) {
  constexpr std::string_view where = "articulate::render_depth";
  camera.validate(where);
  if (depth.width() != camera.width || depth.height() != camera.height)
    throw_invalid_argument(where, "depth",
                           "must have the camera's size " + std::to_string(camera.width) + "x" +
                               std::to_string(camera.height),
                           std::to_string(depth.width()) + "x" + std::to_string(depth.height()));
  const auto parts = renderer.project(body, camera);
  depth.map().setConstant(no_model_depth);
  for (std::size_t i = 0; i < parts.size(); ++i) Renderer::draw(parts[i], depth, depth.bounds());
}

}  // namespace articulate
