// Minimal example: the chapter-7 range tracker (estimators/range_tracker.hpp) on one
// simulated time-of-flight frame made in memory (sim/): subject A in an empty room, both
// arms raised, found from nothing and with no shape given. The joints must land within 15 px
// of the truth.
#include <articulate/estimators/range_tracker.hpp>
#include <articulate/sim/body.hpp>
#include <articulate/sim/scene.hpp>
#include <articulate/sim/tof_sensor.hpp>

#include <algorithm>
#include <cstdio>
#include <span>
#include <string>

using namespace articulate;

int main() {
  // The frame: the room, the posed body, the ToF camera.
  random_engine room_engine(7), noise(7);
  sim::room_options room;
  room.furniture = false;
  sim::scene scene;
  scene.space = sim::make_room(room, room_engine);
  const sim::subject_shape shape = sim::subject('A');
  sim::body_pose pose;
  pose.pelvis = Eigen::Vector3d(0.0, 0.25, 2.6);
  for (sim::arm_angles* arm : {&pose.left, &pose.right}) {
    arm->upper = sim::limb_direction{1.6, 0.15};  // radians from hanging: about horizontal
    arm->fore = sim::limb_direction{1.65, 0.15};
  }
  const sim::body_skeleton truth = sim::pose_skeleton(shape, pose);
  scene.body = sim::pose_solids(shape, truth);
  sim::tof_options sensor;
  sensor.subframes = 1;
  const sim::scene scenes[1] = {scene};
  const image<float> depth =
      sim::render_tof(sensor, std::span<const sim::scene>(scenes), noise).depth;

  // The tracker, told nothing about the subject: it starts from the average adult.
  const pinhole_camera camera = sensor.camera();
  range_tracker<> tracker(camera);
  const range_frame_result r = tracker.track(image_view<const float>(depth));
  if (r.status != range_status::tracking) {
    std::printf("FAILED: no pose\n");
    return 1;
  }
  double worst = 0;
  for (std::size_t k = 0; k < joint_count; ++k) {
    const double e = (camera.project(r.joints()[k]) - camera.project(truth.joints[k])).norm();
    std::printf("%-16s %5.1f px\n", std::string(joint_names[k]).c_str(), e);
    worst = std::max(worst, e);
  }
  std::printf("%s: largest joint error %.1f px (%zu evaluations)\n", worst < 15 ? "ok" : "FAILED",
              worst, r.evaluations);
  return worst < 15 ? 0 : 1;
}
