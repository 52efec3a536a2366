#pragma once
// Ties subject, motion and room together: the scene and the ground-truth joints at any
// time, and the scenes a sensor integrates over one exposure (motion blur, sec. 7.4.3).
//
//   random_engine engine(seed);
//   sim::scene_generator gen(sim::subject('A'), sim::motion(opts, sim::subject('A'), engine),
//                            sim::make_room({}, engine));
//   auto scenes = gen.exposure(t, tof.subframes, exposure_time);
//   auto frame = sim::render_tof(tof, scenes, engine);
//   auto truth = sim::project_joints(tof.camera(), gen.joints_at(t));

#include <articulate/core/error.hpp>
#include <articulate/core/joints.hpp>
#include <articulate/sim/body.hpp>
#include <articulate/sim/motion.hpp>
#include <articulate/sim/scene.hpp>

#include <cmath>
#include <string_view>
#include <vector>

namespace articulate::sim {

class scene_generator {
 public:
  scene_generator(const subject_shape& shape, motion m, room r, bool long_sleeves = false)
      : shape_(shape), motion_(std::move(m)), room_(std::move(r)), long_sleeves_(long_sleeves) {
    shape.validate("articulate::sim::scene_generator");
  }

  [[nodiscard]] const subject_shape& shape() const noexcept { return shape_; }
  [[nodiscard]] const motion& movement() const noexcept { return motion_; }
  [[nodiscard]] const room& space() const noexcept { return room_; }

  [[nodiscard]] body_pose pose_at(double t) const { return motion_.pose_at(t); }

  [[nodiscard]] joint_positions joints_at(double t) const {
    check_time(t);
    return pose_skeleton(shape_, pose_at(t)).joints;
  }

  [[nodiscard]] scene scene_at(double t) const {
    check_time(t);
    return scene{room_, pose_solids(shape_, pose_skeleton(shape_, pose_at(t)), long_sleeves_)};
  }

  /// The scenes at `subframes` evenly spaced instants of an exposure of `exposure_time`
  /// seconds centred on t (the ground truth of the frame is the pose at t).
  [[nodiscard]] std::vector<scene> exposure(double t, int subframes, double exposure_time) const {
    constexpr std::string_view where = "articulate::sim::scene_generator::exposure";
    require(subframes >= 1 && subframes <= 16, where, "subframes", "must be in [1, 16]", subframes);
    require(std::isfinite(exposure_time) && exposure_time >= 0 && exposure_time < 1, where,
            "exposure_time", "must be in [0, 1) s", exposure_time);
    check_time(t);
    std::vector<scene> out;
    out.reserve(static_cast<std::size_t>(subframes));
    for (int k = 0; k < subframes; ++k)
      out.push_back(scene_at(t + exposure_time * ((k + 0.5) / subframes - 0.5)));
    return out;
  }

 private:
  static void check_time(double t) {
    require(std::isfinite(t) && t > -1e6 && t < 1e6, "articulate::sim::scene_generator", "t",
            "must be finite (seconds)", t);
  }
  subject_shape shape_;
  motion motion_;
  room room_;
  bool long_sleeves_ = false;
};

}  // namespace articulate::sim
