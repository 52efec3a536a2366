#pragma once
// Drawing for the viewers: depth to grey, anti-alias-free lines and discs into an RGB
// image, the upper-body skeleton, frame-number labels and a contact sheet (grid of frames).
// Pixel (x, y) is img(y, x); drawing clips at the image border.

#include <articulate/core/image.hpp>
#include <articulate/core/joints.hpp>
#include <articulate/eval/pose_sequence.hpp>

#include "pnm.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace articulate::io {

inline constexpr rgb8 truth_colour{40, 220, 60};      ///< ground truth skeleton
inline constexpr rgb8 estimate_colour{255, 50, 200};  ///< estimated skeleton

/// The bones of the upper body drawn between joints (the joint names of core/joints.hpp).
inline constexpr std::array<std::pair<joint, joint>, 8> skeleton_bones = {{
    {joint::top_head, joint::lower_neck},
    {joint::lower_neck, joint::pelvis},
    {joint::lower_neck, joint::shoulder_l},
    {joint::lower_neck, joint::shoulder_r},
    {joint::shoulder_l, joint::elbow_l},
    {joint::shoulder_r, joint::elbow_r},
    {joint::elbow_l, joint::hand_l},
    {joint::elbow_r, joint::hand_r},
}};

/// The nearest and farthest measured depth (0 and NaN are no measurement); {0, 0} if none.
inline std::pair<float, float> depth_range(image_view<const float> depth) {
  float lo = 0, hi = 0;
  bool any = false;
  for (index_t y = 0; y < depth.height(); ++y)
    for (index_t x = 0; x < depth.width(); ++x) {
      const float d = depth(x, y);
      if (!has_depth(d)) continue;
      lo = any ? std::min(lo, d) : d;
      hi = any ? std::max(hi, d) : d;
      any = true;
    }
  return {lo, hi};
}

/// Grey-coded depth: `near` is bright (235), `far` dark (60), no measurement black, so a
/// person in front of a wall stands out and holes are visible.
inline image<rgb8> depth_to_grey(image_view<const float> depth, float near, float far) {
  image<rgb8> out(depth.height(), depth.width());
  const float span = far > near ? far - near : 1.0f;
  for (index_t y = 0; y < depth.height(); ++y)
    for (index_t x = 0; x < depth.width(); ++x) {
      const float d = depth(x, y);
      if (!has_depth(d)) {
        out(y, x) = rgb8{0, 0, 0};
        continue;
      }
      const float t = std::clamp((d - near) / span, 0.0f, 1.0f);
      const auto g = static_cast<std::uint8_t>(std::lround(235.0f - 175.0f * t));
      out(y, x) = rgb8{g, g, g};
    }
  return out;
}

/// Nearest-neighbour enlargement by an integer factor (thin skeletons on 176x144 frames).
inline image<rgb8> upscale(const image<rgb8>& in, int factor) {
  if (factor <= 1) return in;
  image<rgb8> out(in.rows() * factor, in.cols() * factor);
  for (index_t y = 0; y < out.rows(); ++y)
    for (index_t x = 0; x < out.cols(); ++x) out(y, x) = in(y / factor, x / factor);
  return out;
}

/// Image point of an original-resolution pixel coordinate after upscale(factor), keeping
/// pixel centres at integers (coordinates.hpp).
inline point2d scale_point(double u, double v, int factor) {
  const double f = static_cast<double>(factor);
  return point2d((u + 0.5) * f - 0.5, (v + 0.5) * f - 0.5);
}

/// Fills the pixels within `radius` of `centre`.
inline void draw_disc(image<rgb8>& img, const point2d& centre, double radius, rgb8 colour) {
  if (!std::isfinite(centre.x()) || !std::isfinite(centre.y()) || !(radius >= 0)) return;
  const double x0 = std::max(0.0, std::floor(centre.x() - radius));
  const double x1 = std::min(static_cast<double>(img.cols() - 1), std::ceil(centre.x() + radius));
  const double y0 = std::max(0.0, std::floor(centre.y() - radius));
  const double y1 = std::min(static_cast<double>(img.rows() - 1), std::ceil(centre.y() + radius));
  for (double y = y0; y <= y1; ++y)
    for (double x = x0; x <= x1; ++x)
      if ((x - centre.x()) * (x - centre.x()) + (y - centre.y()) * (y - centre.y()) <=
          radius * radius)
        img(static_cast<index_t>(y), static_cast<index_t>(x)) = colour;
}

/// Fills the pixels within thickness / 2 of the segment a-b (a thick line with round caps).
inline void draw_line(image<rgb8>& img, const point2d& a, const point2d& b, rgb8 colour,
                      double thickness = 1.0) {
  if (!a.allFinite() || !b.allFinite()) return;
  const double r = std::max(0.5, thickness / 2);
  const double x0 = std::max(0.0, std::floor(std::min(a.x(), b.x()) - r));
  const double x1 =
      std::min(static_cast<double>(img.cols() - 1), std::ceil(std::max(a.x(), b.x()) + r));
  const double y0 = std::max(0.0, std::floor(std::min(a.y(), b.y()) - r));
  const double y1 =
      std::min(static_cast<double>(img.rows() - 1), std::ceil(std::max(a.y(), b.y()) + r));
  const point2d d = b - a;
  const double len2 = d.squaredNorm();
  for (double y = y0; y <= y1; ++y)
    for (double x = x0; x <= x1; ++x) {
      const point2d p(x, y);
      const double t = len2 > 0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
      if ((a + t * d - p).squaredNorm() <= r * r)
        img(static_cast<index_t>(y), static_cast<index_t>(x)) = colour;
    }
}

/// Draws the skeleton of `pose` (joint coordinates at original resolution) into `img`
/// enlarged by `factor`, lines `weight` times the default width (draw the truth heavier,
/// so an exact estimate on top of it leaves a visible rim). Bones with a missing end
/// and missing joints are not drawn.
inline void draw_skeleton(image<rgb8>& img, const eval::frame_joints& pose, rgb8 colour,
                          int factor = 1, double weight = 1.0) {
  const double f = static_cast<double>(std::max(1, factor));
  const auto at = [&](joint j) {
    const auto& o = pose[index_of(j)];
    return scale_point(o.u, o.v, static_cast<int>(f));
  };
  for (const auto& [a, b] : skeleton_bones)
    if (pose[index_of(a)].has_image() && pose[index_of(b)].has_image())
      draw_line(img, at(a), at(b), colour, weight * std::max(1.0, f * 0.75));
  for (const joint j : all_joints)
    if (pose[index_of(j)].has_image())
      draw_disc(img, at(j), weight * std::max(1.5, f * 1.2), colour);
}

/// Writes decimal digits in a 3x5 pixel font enlarged by `size`, top-left at (x, y),
/// on a black box so they read on any background.
inline void draw_number(image<rgb8>& img, index_t x, index_t y, int number, rgb8 colour,
                        int size = 2) {
  static constexpr std::array<const char*, 10> glyphs = {
      "111101101101111", "010110010010111", "111001111100111", "111001111001111",
      "101101111001001", "111100111001111", "111100111101111", "111001001001001",
      "111101111101111", "111101111001111"};
  const std::string text = std::to_string(std::max(0, number));
  const auto put = [&](index_t px, index_t py, rgb8 c) {
    if (px >= 0 && py >= 0 && px < img.cols() && py < img.rows()) img(py, px) = c;
  };
  const index_t w = static_cast<index_t>(text.size()) * 4 * size + size, h = 7 * size;
  for (index_t py = y; py < y + h; ++py)
    for (index_t px = x; px < x + w; ++px) put(px, py, rgb8{0, 0, 0});
  for (std::size_t k = 0; k < text.size(); ++k) {
    const char* g = glyphs[static_cast<std::size_t>(text[k] - '0')];
    for (int r = 0; r < 5; ++r)
      for (int c = 0; c < 3; ++c)
        if (g[r * 3 + c] == '1')
          for (int dy = 0; dy < size; ++dy)
            for (int dx = 0; dx < size; ++dx)
              put(x + size + static_cast<index_t>((4 * static_cast<int>(k) + c) * size + dx),
                  y + size + static_cast<index_t>(r * size + dy), colour);
  }
}

/// Tiles of equal size in a grid of `columns`, `gap` pixels apart on `background`.
/// Tiles of different sizes are placed in cells of the largest size.
inline image<rgb8> contact_sheet(const std::vector<image<rgb8>>& tiles, int columns, int gap = 4,
                                 rgb8 background = rgb8{255, 255, 255}) {
  if (tiles.empty()) return image<rgb8>(0, 0);
  const auto cols = static_cast<index_t>(std::max(1, columns));
  const auto n = static_cast<index_t>(tiles.size());
  const index_t rows = (n + cols - 1) / cols;
  index_t tw = 0, th = 0;
  for (const auto& t : tiles) {
    tw = std::max(tw, static_cast<index_t>(t.cols()));
    th = std::max(th, static_cast<index_t>(t.rows()));
  }
  const index_t g = gap;
  image<rgb8> sheet(rows * th + (rows + 1) * g,
                    std::min(cols, n) * tw + (std::min(cols, n) + 1) * g);
  sheet.setConstant(background);
  for (index_t i = 0; i < n; ++i) {
    const auto& t = tiles[static_cast<std::size_t>(i)];
    const index_t ox = g + (i % cols) * (tw + g), oy = g + (i / cols) * (th + g);
    sheet.block(oy, ox, t.rows(), t.cols()) = t;
  }
  return sheet;
}

}  // namespace articulate::io
