#include <articulate/core/random.hpp>
#include <articulate/detect/face_detector.hpp>
#include <articulate/sim/colour_camera.hpp>
#include <articulate/sim/generator.hpp>

#include "common/cascade_xml.hpp"

#include "test_support.hpp"

#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

using namespace articulate;

namespace {

struct close_up {
  image<std::uint8_t> grey;
  Eigen::Vector2d head_centre;  ///< 0.4 of the way from the top of the head to the neck, px
};

// A frontal subject (A, long sleeves, the colour set's darker skin) through the close-up
// lens of make_data --colour-eval --faces: 640x480, 36 degrees, axis at 0.58 of the height.
close_up render(bool faces) {
  const std::uint64_t seed = 3406;
  random_engine motion_engine = make_stream(seed, 0);
  random_engine room_engine = make_stream(seed, 1);
  sim::motion_options mo;
  mo.kind = sim::motion_kind::single_arm_profile;
  mo.pace = sim::motion_pace::fast;
  const sim::subject_shape shape = sim::subject('A');
  sim::room_options ro;
  ro.posters = 16;
  const sim::scene_generator gen(shape, sim::motion(mo, shape, motion_engine),
                                 sim::make_room(ro, room_engine), true);
  sim::colour_options co;
  co.width = 640;
  co.height = 480;
  co.horizontal_fov = 36 * std::numbers::pi / 180;
  co.principal_y = 0.58;
  sim::appearance a;
  a.long_sleeves = true;
  a.shirt = Eigen::Vector3d(0.65, 0.12, 0.12);
  a.striped_shirt = true;
  a.skin = Eigen::Vector3d(0.62, 0.42, 0.30);
  a.facial_features = faces;
  random_engine noise = make_stream(seed, 100);
  const auto rgb = sim::render_colour(co, gen.scene_at(0.0), a, sim::illumination{}, noise);
  close_up out;
  out.grey = image<std::uint8_t>(rgb.rows(), rgb.cols());
  for (index_t i = 0; i < rgb.size(); ++i) {
    const sim::colour8 c = rgb.data()[i];
    out.grey.data()[i] =
        static_cast<std::uint8_t>((c.r * 4899 + c.g * 9617 + c.b * 1868 + 8192) >> 14);
  }
  const auto joints = sim::project_joints(co.camera(), gen.joints_at(0.0));
  const Eigen::Vector3d top = joints[index_of(joint::top_head)];
  const Eigen::Vector3d neck = joints[index_of(joint::lower_neck)];
  out.head_centre = top.head<2>() + 0.4 * (neck.head<2>() - top.head<2>());
  return out;
}

}  // namespace

TEST_CASE("haar on simulated faces: the frontal cascade finds a painted face, 24-80 px") {
  const std::string path = "/usr/share/opencv4/haarcascades/haarcascade_frontalface_default.xml";
  if (!std::filesystem::exists(path)) {
    MESSAGE("skipped: Debian's opencv-data is not installed (" << path << ")");
    return;
  }
  const haar_cascade_detector det(io::read_cascade_xml(path));
  const close_up with = render(true);
  const std::vector<haar_detection> found = det.detect(with.grey);
  int on_head = 0;
  for (const haar_detection& d : found) {
    const bool inside = d.box.contains(static_cast<index_t>(with.head_centre.x()),
                                       static_cast<index_t>(with.head_centre.y()));
    if (!inside) continue;
    ++on_head;
    CHECK(d.box.width >= 24);
    CHECK(d.box.width <= 80);
  }
  CHECK(on_head == 1);
  // The same head without a face: skin with hair on top is no face to the cascade.
  const close_up without = render(false);
  for (const haar_detection& d : det.detect(without.grey))
    CHECK_FALSE(d.box.contains(static_cast<index_t>(without.head_centre.x()),
                               static_cast<index_t>(without.head_centre.y())));
}
