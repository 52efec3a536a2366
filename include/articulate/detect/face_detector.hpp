#pragma once
// Faces in a photograph (Fig. 3.1's face detection module): a frontal cascade and,
// optionally, a profile cascade run on the image and on its mirror image (a profile cascade
// is trained for one side; the mirror finds faces turned the other way), each as
// cv::CascadeClassifier::detectMultiScale would (haar_cascade_detector.hpp). The three
// lists are merged: faces are taken by decreasing neighbour count (frontal first on equal
// counts), and one overlapping an already taken face by IoU >= `overlap` is dropped.
//
// Colour images are converted to grey by BT.601 luma in OpenCV's fixed point
// ((4899 R + 9617 G + 1868 B + 8192) >> 14, what cv::cvtColor's RGB-to-grey computes), so a
// colour photograph gives the same faces as OpenCV run on that photograph.

#include <articulate/core/error.hpp>
#include <articulate/core/image.hpp>
#include <articulate/core/rect.hpp>
#include <articulate/detect/haar_cascade_detector.hpp>
#include <articulate/imgproc/colour.hpp>

#include <algorithm>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace articulate {

/// Which cascade found a face.
enum class face_view {
  frontal,          ///< the frontal cascade
  profile,          ///< the profile cascade on the image as given
  profile_mirrored  ///< the profile cascade on the mirror image (the other side)
};

/// A detected face: its box in image pixels, the size of its group of windows (more is more
/// confident) and the cascade that found it.
struct face {
  rect box;
  int neighbors = 0;
  face_view view = face_view::frontal;
};

struct face_detector_options {
  /// Search parameters of the frontal and the profile cascade (OpenCV's defaults: scale
  /// factor 1.1, 3 neighbours, no size limits).
  haar_detect_options frontal{};
  haar_detect_options profile{};
  /// Run the profile cascade on the mirror image too: default true.
  bool mirror_profile = true;
  /// Faces overlapping a more confident one by at least this IoU are the same face:
  /// default 0.3, range (0, 1].
  double overlap = 0.3;

  void validate() const {
    frontal.validate();
    profile.validate();
    require(std::isfinite(overlap) && overlap > 0 && overlap <= 1, "face_detector_options",
            "overlap", "must be in (0, 1]", overlap);
  }
};

/// BT.601 luma of an RGB image in OpenCV's fixed point (see the header comment).
[[nodiscard]] inline image<std::uint8_t> luma_bt601(image_view<const rgb8> rgb) {
  image<std::uint8_t> grey(rgb.height(), rgb.width());
  for (index_t y = 0; y < rgb.height(); ++y) {
    const rgb8* in = rgb.row(y);
    for (index_t x = 0; x < rgb.width(); ++x)
      grey(y, x) = static_cast<std::uint8_t>(
          (in[x].r * 4899 + in[x].g * 9617 + in[x].b * 1868 + 8192) >> 14);
  }
  return grey;
}

/// Intersection over union of two boxes (0 when either is empty).
[[nodiscard]] inline double box_iou(const rect& a, const rect& b) noexcept {
  const double inter = static_cast<double>(intersect(a, b).area());
  const double uni = static_cast<double>(a.area() + b.area()) - inter;
  return uni > 0 ? inter / uni : 0.0;
}

class face_detector {
 public:
  /// A frontal cascade only.
  explicit face_detector(haar_cascade frontal) : frontal_(std::move(frontal)) {}
  /// A frontal and a profile cascade.
  face_detector(haar_cascade frontal, haar_cascade profile)
      : frontal_(std::move(frontal)), profile_(haar_cascade_detector(std::move(profile))) {}

  [[nodiscard]] bool has_profile() const noexcept { return profile_.has_value(); }

  /// Faces in a grey image, the most confident first. An image smaller than the cascades'
  /// windows (a 1x1 image, say) has none; an empty image throws naming `image`.
  [[nodiscard]] std::vector<face> detect(image_view<const std::uint8_t> grey,
                                         const face_detector_options& options = {}) const {
    options.validate();
    require(!grey.empty(), "face_detector::detect", "image", "must not be empty",
            std::to_string(grey.width()) + "x" + std::to_string(grey.height()));
    std::vector<face> all;
    for (const haar_detection& d : frontal_.detect(grey, options.frontal))
      all.push_back({d.box, d.neighbors, face_view::frontal});
    if (profile_) {
      for (const haar_detection& d : profile_->detect(grey, options.profile))
        all.push_back({d.box, d.neighbors, face_view::profile});
      if (options.mirror_profile) {
        image<std::uint8_t> mirrored(grey.height(), grey.width());
        for (index_t y = 0; y < grey.height(); ++y)
          for (index_t x = 0; x < grey.width(); ++x) mirrored(y, grey.width() - 1 - x) = grey(x, y);
        for (const haar_detection& d : profile_->detect(mirrored, options.profile)) {
          rect b = d.box;
          b.x = grey.width() - b.x - b.width;
          all.push_back({b, d.neighbors, face_view::profile_mirrored});
        }
      }
    }
    std::stable_sort(all.begin(), all.end(), [](const face& a, const face& b) {
      if (a.neighbors != b.neighbors) return a.neighbors > b.neighbors;
      return a.view == face_view::frontal && b.view != face_view::frontal;
    });
    std::vector<face> kept;
    for (const face& f : all) {
      bool same = false;
      for (const face& k : kept) same = same || box_iou(f.box, k.box) >= options.overlap;
      if (!same) kept.push_back(f);
    }
    return kept;
  }

  /// Faces in a colour image (converted by luma_bt601).
  [[nodiscard]] std::vector<face> detect(image_view<const rgb8> rgb,
                                         const face_detector_options& options = {}) const {
    require(!rgb.empty(), "face_detector::detect", "image", "must not be empty",
            std::to_string(rgb.width()) + "x" + std::to_string(rgb.height()));
    return detect(image_view<const std::uint8_t>(luma_bt601(rgb)), options);
  }

 private:
  haar_cascade_detector frontal_;
  std::optional<haar_cascade_detector> profile_;
};

}  // namespace articulate
