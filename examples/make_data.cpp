// Writes the bundled synthetic data of examples/data/ (see examples/data/README.md) with
// the scene generator and sensor models of include/articulate/sim/.
//
// Usage: make_data --output DIR [--only NAME] [--frames N] [--list]
//   --only NAME  writes only the sequence DIR/NAME (e.g. depth/SAPr_slow_B)
//   --frames N   renders only the first N images of each sequence (joints.csv, camera.txt
//                and model.txt are always complete): a quick sample for the regeneration test
//   --list       prints the sequences and exits
//   --length N   makes each selected sequence N frames long (1..1000) instead of its bundled
//                length, the motion continuing in time: e.g. --only kinect/TAM_slow_C
//                --length 60 for a two-second Kinect recording (not bundled)
//   --utkinect FILE [--start FRAME] [--subject A | --random-subject SEED] [--frames N]
//                writes DIR/real_utkinect: a 176x144 time-of-flight sequence driven by a
//                real Kinect skeleton recording (UTKinect-Action3D joints_sNN_eNN.txt; Xia,
//                Chen and Aggarwal, CVPR Workshops 2012) retargeted onto the subject. Not
//                bundled: the recordings are not ours to redistribute. --start skips to a
//                recorded frame number (actionLabel.txt gives each action's range).
//                --random-subject SEED (a whole number >= 0) renders it instead on a
//                random subject of sim/population.hpp in a random room, up to 0.3 m off
//                the optical axis, all drawn from SEED (model.txt names it R<SEED>).
//                With --stereo it is a 320x240 stereo sequence instead (rgb/, disparity/,
//                depth/ and stereo.txt as the bundled stereo sequence).
//   --stereo-eval [--frames F] [--only NAME] [--list]
//                writes the stereo evaluation set of chapter 6 into DIR: four 320x240
//                stereo sequences of F frames (default 40) at 15 fps (waving, pointing,
//                two arms, a subject 0.35 m off the axis), two with rgb/ and two without.
//   --colour-eval [--frames F] [--only NAME] [--list]
//                writes the colour evaluation set of chapters 3-4 into DIR: six 640x480
//                sequences of F frames (default 60) at 15 fps (slow and fast arms, short and
//                long sleeves, subjects A and B, 16 posters on the wall). With --faces the
//                heads have faces (eyes, brows, nose, mouth, hair) and the lens is 36 degrees
//                wide instead of 55, so faces are about 24-80 px across (not bundled).
//                With --seed S (1..1000000) the same six motions and sleeves from other
//                seeds, each on a random subject with a random skin tone and shirt colour
//                (held-out sets, named ..._S<S>); 0, the default, is the standard set.
//   --population N [--seed S] [--frames F] [--list]
//                writes a held-out set: N (1..10000) time-of-flight sequences
//                DIR/<category>_<pace>_<NNN>, each a random subject (sim/population.hpp)
//                performing a random motion of a random category in a random room, all
//                drawn from S (a whole number >= 0, default 1); F frames at 15 fps
//                (1..1000, default 30). The categories come in shuffled rounds of all
//                eight (SAPr, SAPt, TAM, BAM, walk, THR, PICK, LEAN), so every N >= 8
//                holds each. model.txt (the true shape) and sequence.txt (what was drawn)
//                are written beside the frames. --list prints the sequences instead.
//
// Deterministic: each sequence has a fixed seed; frame i's sensor noise comes from
// make_stream(seed, 100 + i), so a frame does not depend on which frames were rendered.

#include "common/cli.hpp"
#include "common/model_txt.hpp"
#include "common/pnm.hpp"
#include "common/sequence_io.hpp"

#include <articulate/core/random.hpp>
#include <articulate/sim/colour_camera.hpp>
#include <articulate/sim/generator.hpp>
#include <articulate/sim/population.hpp>
#include <articulate/sim/retarget.hpp>
#include <articulate/sim/stereo.hpp>
#include <articulate/sim/structured_light_sensor.hpp>
#include <articulate/sim/tof_sensor.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace articulate;

enum class sensor { tof, kinect, colour, stereo };

struct sequence_spec {
  std::string name;
  sensor kind = sensor::tof;
  char subject = 'A';
  sim::motion_kind motion = sim::motion_kind::single_arm_profile;
  sim::motion_pace pace = sim::motion_pace::slow;
  int frames = 8;
  double frame_rate = 15;
  std::uint64_t seed = 0;
  bool long_sleeves = false;
  double distance = 2.5;
  index_t stereo_width = 160, stereo_height = 120;  ///< stereo frames' size
  bool stereo_rgb = true;                           ///< stereo sequences also write rgb/
  double stereo_lateral = 0;                        ///< pelvis x of a stereo sequence, m
  index_t colour_width = 320, colour_height = 240;  ///< colour and stereo frames' size
  int posters = 6;                                  ///< textured rectangles on the wall
  bool faces = false;     ///< heads with facial features (sim::appearance::facial_features)
  double colour_fov = 0;  ///< colour camera's horizontal field of view, radians (0: default)
  /// A random subject (sim/population.hpp), skin tone and shirt colour drawn from `seed`
  /// instead of the fixed subject and clothes (the held-out colour sets, --colour-eval --seed).
  bool random_look = false;
};

/// The colour evaluation set of chapters 3-4 (--colour-eval): 640x480, 60 frames at 15 fps,
/// slow and fast arm motion, short and long sleeves, two subjects, 16 posters behind them.
/// With `set` > 0 (--seed) the same six motions and sleeves from other seeds, each on a
/// random subject with a random skin tone and shirt colour, named ..._S<set>.
std::vector<sequence_spec> colour_evaluation_sequences(int frames, std::uint64_t set = 0) {
  using sim::motion_kind;
  using sim::motion_pace;
  std::vector<sequence_spec> out;
  struct row {
    const char* name;
    motion_kind motion;
    motion_pace pace;
    char subject;
    bool long_sleeves;
  };
  const row rows[] = {
      {"TAM_slow_short_A", motion_kind::two_arm, motion_pace::slow, 'A', false},
      {"TAM_fast_short_A", motion_kind::two_arm, motion_pace::fast, 'A', false},
      {"SAPr_slow_short_B", motion_kind::single_arm_profile, motion_pace::slow, 'B', false},
      {"SAPt_fast_short_B", motion_kind::single_arm_pointing, motion_pace::fast, 'B', false},
      {"TAM_slow_long_B", motion_kind::two_arm, motion_pace::slow, 'B', true},
      {"SAPr_fast_long_A", motion_kind::single_arm_profile, motion_pace::fast, 'A', true}};
  std::uint64_t seed = 3401 + 1000 * set;
  for (const row& r : rows) {
    sequence_spec s;
    s.name = r.name;
    if (set > 0) {
      s.name = s.name.substr(0, s.name.size() - 1) + "S" + std::to_string(set);
      s.random_look = true;
    }
    s.kind = sensor::colour;
    s.motion = r.motion;
    s.pace = r.pace;
    s.subject = r.subject;
    s.long_sleeves = r.long_sleeves;
    s.frames = frames;
    s.seed = seed++;
    s.colour_width = 640;
    s.colour_height = 480;
    s.posters = 16;
    out.push_back(s);
  }
  return out;
}

/// The stereo evaluation set of chapter 6 (--stereo-eval, examples/evaluate_stereo.cmake):
/// 320x240, F frames at 15 fps: waving (SAPr), pointing (SAPt), two arms (TAM) and a
/// subject 0.35 m off the optical axis (TAM); the first and the last with rgb/.
std::vector<sequence_spec> stereo_evaluation_sequences(int frames) {
  using sim::motion_kind;
  struct row {
    const char* name;
    motion_kind motion;
    char subject;
    double lateral;
    bool rgb;
  };
  const row rows[] = {{"SAPr_wave_A", motion_kind::single_arm_profile, 'A', 0.0, true},
                      {"SAPt_point_B", motion_kind::single_arm_pointing, 'B', 0.0, false},
                      {"TAM_arms_C", motion_kind::two_arm, 'C', 0.0, false},
                      {"TAM_offaxis_D", motion_kind::two_arm, 'D', 0.35, true}};
  std::vector<sequence_spec> out;
  std::uint64_t seed = 6401;
  for (const row& r : rows) {
    sequence_spec s;
    s.name = r.name;
    s.kind = sensor::stereo;
    s.motion = r.motion;
    s.subject = r.subject;
    s.frames = frames;
    s.distance = 2.4;
    s.seed = seed++;
    s.stereo_width = 320;
    s.stereo_height = 240;
    s.stereo_rgb = r.rgb;
    s.stereo_lateral = r.lateral;
    out.push_back(s);
  }
  return out;
}

std::vector<sequence_spec> all_sequences() {
  using sim::motion_kind;
  using sim::motion_pace;
  std::vector<sequence_spec> out;
  std::uint64_t seed = 7401;  // sec. 7.4.1
  for (const motion_kind m : {motion_kind::single_arm_profile, motion_kind::single_arm_pointing,
                              motion_kind::two_arm, motion_kind::body_arm})
    for (const motion_pace p : {motion_pace::slow, motion_pace::fast}) {
      sequence_spec s;
      s.name = "depth/" + std::string(sim::short_name(m)) +
               (p == motion_pace::slow ? "_slow" : "_fast") + "_A";
      s.motion = m;
      s.pace = p;
      s.seed = seed++;
      out.push_back(s);
    }
  seed = 8301;  // sec. 8.3: the other subjects on one category
  for (const char subject : {'B', 'C', 'D', 'E'}) {
    sequence_spec s;
    s.name = std::string("depth/SAPr_slow_") + subject;
    s.subject = subject;
    s.frames = 5;
    s.seed = seed++;
    out.push_back(s);
  }
  seed = 7421;  // sec. 7.4.2: walking at 0.5 m/s, 4 fps (a 15-20 fps recording subsampled)
  for (const motion_kind m : {motion_kind::walk_toward, motion_kind::walk_across}) {
    sequence_spec s;
    s.name = "depth/" + std::string(sim::short_name(m)) + "_A";
    s.motion = m;
    s.frames = 8;
    s.frame_rate = 4;
    s.distance = m == motion_kind::walk_toward ? 3.0 : 2.6;
    s.seed = seed++;
    out.push_back(s);
  }
  {
    sequence_spec s;
    s.name = "kinect/TAM_slow_C";
    s.kind = sensor::kinect;
    s.subject = 'C';
    s.motion = motion_kind::two_arm;
    s.frames = 2;
    s.frame_rate = 30;
    s.distance = 2.2;
    s.seed = 7501;
    out.push_back(s);
  }
  {
    sequence_spec s;
    s.name = "colour/TAM_short_sleeves_A";
    s.kind = sensor::colour;
    s.motion = motion_kind::two_arm;
    s.frames = 4;
    s.seed = 3301;
    out.push_back(s);
    s.name = "colour/SAPr_long_sleeves_B";
    s.subject = 'B';
    s.motion = motion_kind::single_arm_profile;
    s.long_sleeves = true;
    s.frames = 2;
    s.seed = 3302;
    out.push_back(s);
  }
  {
    sequence_spec s;
    s.name = "stereo/SAPt_slow_A";
    s.kind = sensor::stereo;
    s.motion = motion_kind::single_arm_pointing;
    s.frames = 6;
    s.distance = 2.0;
    s.seed = 6301;
    out.push_back(s);
  }
  return out;
}

const char* sensor_name(sensor k) {
  switch (k) {
    case sensor::tof:
      return "tof 176x144";
    case sensor::kinect:
      return "kinect 640x480";
    case sensor::colour:
      return "colour 320x240";
    case sensor::stereo:
      return "stereo 160x120";
  }
  return "?";
}

/// The light of frame i: a slow drift in brightness and direction, and the room light
/// dimmed by a third in the second half of colour sequences (an illumination change).
sim::illumination light_at(int i, int frames) {
  sim::illumination l;
  const double t = static_cast<double>(i);
  l.gain = (1.0 + 0.1 * std::sin(0.7 * t)) * (2 * i >= frames && frames > 2 ? 0.7 : 1.0);
  l.direction = Eigen::Vector3d(0.4 + 0.2 * std::sin(0.3 * t), 0.6, 0.7);
  return l;
}

sim::appearance appearance_for(const sequence_spec& s) {
  sim::appearance a;
  a.long_sleeves = s.long_sleeves;
  a.facial_features = s.faces;
  if (s.long_sleeves) {
    a.shirt = Eigen::Vector3d(0.65, 0.12, 0.12);
    a.striped_shirt = true;
    a.skin = Eigen::Vector3d(0.62, 0.42, 0.30);
  }
  if (s.random_look) {  // stream 4: the clothes and skin of a held-out colour sequence
    random_engine look = make_stream(s.seed, 4);
    const double tone = uniform(look, 0.75, 1.15);
    a.skin = Eigen::Vector3d(0.80, 0.56, 0.45) * tone;
    const Eigen::Vector3d shirts[] = {{0.15, 0.30, 0.65}, {0.65, 0.12, 0.12}, {0.15, 0.45, 0.20},
                                      {0.45, 0.45, 0.48}, {0.40, 0.18, 0.50}, {0.10, 0.10, 0.12},
                                      {0.85, 0.85, 0.80}, {0.55, 0.50, 0.15}};
    const std::uint64_t pick = uniform_index(look, std::size(shirts));
    const double shade = uniform(look, 0.8, 1.2);
    a.shirt = (shirts[pick] * shade).cwiseMin(1.0);
    a.striped_shirt = uniform01(look) < 0.5;
  }
  return a;
}

void write_sequence(const sequence_spec& s, const std::string& root, int max_frames) {
  namespace fs = std::filesystem;
  const std::string dir = (fs::path(root) / s.name).string();
  random_engine subject_engine = make_stream(s.seed, 2);
  const sim::subject_shape shape =
      s.random_look ? sim::random_subject(subject_engine) : sim::subject(s.subject);
  random_engine motion_engine = make_stream(s.seed, 0);
  random_engine room_engine = make_stream(s.seed, 1);
  sim::motion_options mo;
  mo.kind = s.motion;
  mo.pace = s.pace;
  mo.distance = s.distance;
  mo.lateral = s.motion == sim::motion_kind::walk_across ? -0.6 : 0.0;
  if (s.kind == sensor::stereo) mo.lateral = s.stereo_lateral;
  sim::room_options ro;
  ro.posters = s.posters;
  const sim::scene_generator gen(shape, sim::motion(mo, shape, motion_engine),
                                 sim::make_room(ro, room_engine), s.long_sleeves);

  const sim::tof_options tof;
  const sim::structured_light_options kinect;
  sim::colour_options colour;
  colour.width = s.colour_width;
  colour.height = s.colour_height;
  if (s.colour_fov > 0) {  // a close-up: a narrow lens looking up a little
    colour.horizontal_fov = s.colour_fov;
    colour.principal_y = 0.58;
  }
  if (s.kind == sensor::stereo) {
    colour.width = s.stereo_width;
    colour.height = s.stereo_height;
  }
  const pinhole_camera camera = s.kind == sensor::tof      ? tof.camera()
                                : s.kind == sensor::kinect ? kinect.camera()
                                                           : colour.camera();
  const sim::stereo_options stereo;
  fs::create_directories(dir);
  io::write_camera((fs::path(dir) / "camera.txt").string(), camera);
  io::write_model_txt(
      (fs::path(dir) / "model.txt").string(),
      io::subject_model{s.random_look ? "R" + std::to_string(s.seed) : std::string(1, s.subject),
                        shape});
  if (s.kind == sensor::stereo) {
    io::atomic_output file((fs::path(dir) / "stereo.txt").string());  // whole or not at all
    file.stream() << "# right camera = left camera shifted by baseline (m) along +x; disparity "
                     "PGM = px * scale\n"
                  << "baseline " << stereo.baseline << "\ndisparity_scale 16\n";
    file.commit();
  }
  std::vector<io::joint_row> rows;
  const int rendered = std::min(s.frames, max_frames);
  for (int i = 0; i < s.frames; ++i) {
    const double t = static_cast<double>(i) / s.frame_rate;
    const auto truth = sim::project_joints(camera, gen.joints_at(t));
    for (std::size_t j = 0; j < joint_count; ++j)
      rows.push_back({i, all_joints[j], truth[j].x(), truth[j].y(), truth[j].z()});
    if (i >= rendered) continue;
    random_engine noise = make_stream(s.seed, 100 + static_cast<std::uint64_t>(i));
    switch (s.kind) {
      case sensor::tof: {
        fs::create_directories(fs::path(dir) / "depth");
        // The SR3000 integrates for about half of a 15 fps frame interval.
        const auto scenes = gen.exposure(t, tof.subframes, 0.5 / 15.0);
        const auto frame = sim::render_tof(tof, scenes, noise);
        io::write_pgm(io::frame_path(dir, "depth", i, ".pgm"),
                      io::depth_to_millimetres(view(frame.depth)));
        break;
      }
      case sensor::kinect: {
        fs::create_directories(fs::path(dir) / "depth");
        const auto depth = sim::render_structured_light(kinect, gen.scene_at(t), noise);
        io::write_pgm(io::frame_path(dir, "depth", i, ".pgm"),
                      io::depth_to_millimetres(view(depth)));
        break;
      }
      case sensor::colour:
      case sensor::stereo: {
        const bool write_rgb = s.kind != sensor::stereo || s.stereo_rgb;
        if (write_rgb) fs::create_directories(fs::path(dir) / "rgb");
        const sim::scene sc = gen.scene_at(t);
        const auto a = appearance_for(s);
        const auto light = light_at(i, s.frames);
        const auto rgb = sim::render_colour(colour, sc, a, light, noise);
        image<io::rgb8> out(rgb.rows(), rgb.cols());
        for (index_t k = 0; k < rgb.size(); ++k)
          out.data()[k] = io::rgb8{rgb.data()[k].r, rgb.data()[k].g, rgb.data()[k].b};
        if (write_rgb) io::write_ppm(io::frame_path(dir, "rgb", i, ".ppm"), out);
        if (s.kind == sensor::stereo) {
          fs::create_directories(fs::path(dir) / "disparity");
          fs::create_directories(fs::path(dir) / "depth");
          const image<float> d = sim::render_disparity(stereo, colour, sc, a, light, noise);
          image<std::uint16_t> scaled(d.rows(), d.cols());
          image<float> depth(d.rows(), d.cols());
          for (index_t k = 0; k < d.size(); ++k) {
            const float v = d.data()[k];
            scaled.data()[k] =
                static_cast<std::uint16_t>(std::lround(std::clamp(v * 16.0f, 0.0f, 65535.0f)));
            // Depth from the stored (rounded) disparity, as a consumer of the files would get it.
            const double stored = static_cast<double>(scaled.data()[k]) / 16.0;
            depth.data()[k] =
                stored > 0 ? static_cast<float>(camera.fx * stereo.baseline / stored) : 0.0f;
          }
          io::write_pgm(io::frame_path(dir, "disparity", i, ".pgm"), scaled);
          io::write_pgm(io::frame_path(dir, "depth", i, ".pgm"),
                        io::depth_to_millimetres(view(depth)));
        }
        break;
      }
    }
  }
  io::write_joints_csv((fs::path(dir) / "joints.csv").string(), rows);
}

/// Reads a UTKinect-Action3D joints file: rows "frame x1 y1 z1 ... x20 y20 z20" in Kinect
/// skeleton space; repeated frame numbers keep their first row.
std::vector<sim::recorded_skeleton> read_utkinect(const std::string& path, long long first_frame) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("'" + path + "': cannot be opened for reading");
  std::map<long long, std::vector<double>> rows;
  std::string line;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    std::istringstream fields(line);
    long long frame = 0;
    if (!(fields >> frame) || frame < first_frame) continue;
    std::vector<double> v;
    for (double x = 0; fields >> x;) v.push_back(x);
    if (v.size() != 60)
      throw std::runtime_error("'" + path + "' line " + std::to_string(number) +
                               ": expected 60 coordinates");
    rows.emplace(frame, std::move(v));
  }
  // Kinect v1 joint order: 0 hip centre, 2 shoulder centre, 4-7 left shoulder, elbow,
  // wrist, hand, 8-11 the same on the right.
  std::vector<sim::recorded_skeleton> out;
  for (const auto& [frame, v] : rows) {
    auto at = [&](int j) {
      const auto k = static_cast<std::size_t>(3 * j);
      return sim::from_kinect_skeleton_space(Eigen::Vector3d(v[k], v[k + 1], v[k + 2]));
    };
    sim::recorded_skeleton r;
    r.pelvis = at(0);
    r.neck = at(2);
    r.shoulder = {at(4), at(8)};
    r.elbow = {at(5), at(9)};
    r.hand = {at(7), at(11)};
    out.push_back(r);
  }
  if (out.empty()) throw std::runtime_error("'" + path + "': no skeleton rows");
  return out;
}

/// A random room of the held-out data: the back wall 3.8-5 m away, the camera 1.1-1.4 m
/// above the floor, the cabinet present with probability 0.7.
sim::room_options random_room_options(random_engine& engine) {
  sim::room_options ro;
  ro.wall_distance = uniform(engine, 3.8, 5.0);
  ro.camera_height = uniform(engine, 1.1, 1.4);
  ro.furniture = uniform01(engine) < 0.7;
  return ro;
}

/// A ToF sequence of real motion: the recording's directions on the subject's body, the
/// pelvis kept at the recorded depth, centred horizontally and standing on the floor.
/// With `random_seed` >= 0 the subject, the room and a sideways offset of up to 0.3 m
/// are drawn from it (`who` is then unused).
void write_real_motion(const std::string& path, long long first_frame, char who, int max_frames,
                       const std::string& root, long long random_seed = -1, bool stereo = false) {
  namespace fs = std::filesystem;
  const auto recording = read_utkinect(path, first_frame);
  const bool random = random_seed >= 0;
  const auto seed = static_cast<std::uint64_t>(random ? random_seed : 9001);
  sim::subject_shape shape;
  sim::room_options ro;
  double offset = 0;
  std::string name(1, who);
  if (random) {
    random_engine subject_engine = make_stream(seed, 2), layout_engine = make_stream(seed, 3);
    shape = sim::random_subject(subject_engine);
    ro = random_room_options(layout_engine);
    offset = uniform(layout_engine, -0.3, 0.3);
    name = "R" + std::to_string(random_seed);
  } else {
    shape = sim::subject(who);
  }
  random_engine room_engine = make_stream(seed, 1);
  const sim::room r = sim::make_room(ro, room_engine);
  const sim::tof_options tof;
  sim::colour_options colour;  // --stereo: the 320x240 left camera of the stereo pair
  const sim::stereo_options stereo_rig;
  const pinhole_camera camera = stereo ? colour.camera() : tof.camera();
  const std::string dir = (fs::path(root) / "real_utkinect").string();
  fs::create_directories(fs::path(dir) / "depth");
  if (stereo) {
    fs::create_directories(fs::path(dir) / "rgb");
    fs::create_directories(fs::path(dir) / "disparity");
    io::atomic_output file((fs::path(dir) / "stereo.txt").string());  // whole or not at all
    file.stream() << "# right camera = left camera shifted by baseline (m) along +x; disparity "
                     "PGM = px * scale\n"
                  << "baseline " << stereo_rig.baseline << "\ndisparity_scale 16\n";
    file.commit();
  }
  io::write_camera((fs::path(dir) / "camera.txt").string(), camera);
  io::write_model_txt((fs::path(dir) / "model.txt").string(), io::subject_model{name, shape});
  const double x0 = recording.front().pelvis.x() - offset;
  const double ground = r.options.camera_height - sim::standing_pelvis_height(shape);
  std::vector<io::joint_row> rows;
  const int frames = std::min<int>(max_frames, static_cast<int>(recording.size()));
  for (int i = 0; i < frames; ++i) {
    sim::body_pose p = sim::pose_from_skeleton(recording[static_cast<std::size_t>(i)]);
    p.pelvis = Eigen::Vector3d(p.pelvis.x() - x0, ground, p.pelvis.z());
    const sim::body_skeleton k = sim::pose_skeleton(shape, p);
    const std::vector<sim::scene> scenes(static_cast<std::size_t>(tof.subframes),
                                         sim::scene{r, sim::pose_solids(shape, k)});
    random_engine noise = make_stream(seed, 100 + static_cast<std::uint64_t>(i));
    if (stereo) {
      const sim::appearance a;
      const sim::illumination light = light_at(i, frames);
      const auto rgb = sim::render_colour(colour, scenes.front(), a, light, noise);
      image<io::rgb8> left(rgb.rows(), rgb.cols());
      for (index_t q = 0; q < rgb.size(); ++q)
        left.data()[q] = io::rgb8{rgb.data()[q].r, rgb.data()[q].g, rgb.data()[q].b};
      io::write_ppm(io::frame_path(dir, "rgb", i, ".ppm"), left);
      const image<float> d =
          sim::render_disparity(stereo_rig, colour, scenes.front(), a, light, noise);
      image<std::uint16_t> scaled(d.rows(), d.cols());
      image<float> depth(d.rows(), d.cols());
      for (index_t q = 0; q < d.size(); ++q) {
        scaled.data()[q] = static_cast<std::uint16_t>(
            std::lround(std::clamp(d.data()[q] * 16.0f, 0.0f, 65535.0f)));
        const double stored = static_cast<double>(scaled.data()[q]) / 16.0;
        depth.data()[q] =
            stored > 0 ? static_cast<float>(camera.fx * stereo_rig.baseline / stored) : 0.0f;
      }
      io::write_pgm(io::frame_path(dir, "disparity", i, ".pgm"), scaled);
      io::write_pgm(io::frame_path(dir, "depth", i, ".pgm"), io::depth_to_millimetres(view(depth)));
    } else {
      const auto frame = sim::render_tof(tof, scenes, noise);
      io::write_pgm(io::frame_path(dir, "depth", i, ".pgm"),
                    io::depth_to_millimetres(view(frame.depth)));
    }
    const auto truth = sim::project_joints(camera, k.joints);
    for (std::size_t j = 0; j < joint_count; ++j)
      rows.push_back({i, all_joints[j], truth[j].x(), truth[j].y(), truth[j].z()});
  }
  io::write_joints_csv((fs::path(dir) / "joints.csv").string(), rows);
}

/// One sequence of the held-out population: everything drawn from (seed, index).
struct population_spec {
  std::string name;
  std::uint64_t seed = 0;  ///< the sequence's own seed: its streams 0-3 and 100 + frame
  sim::subject_factors factors;
  sim::subject_shape shape;
  sim::motion_options motion;
  sim::room_options room;
};

/// The eight categories of the held-out set; walk is toward or across the camera.
constexpr std::array<sim::motion_kind, 8> population_categories = {
    sim::motion_kind::single_arm_profile,
    sim::motion_kind::single_arm_pointing,
    sim::motion_kind::two_arm,
    sim::motion_kind::body_arm,
    sim::motion_kind::walk_toward,
    sim::motion_kind::throw_object,
    sim::motion_kind::pick_up,
    sim::motion_kind::side_lean};

std::vector<population_spec> population(std::uint64_t seed, int count) {
  std::vector<population_spec> out;
  std::array<sim::motion_kind, 8> round = population_categories;
  for (int i = 0; i < count; ++i) {
    const auto index = static_cast<std::uint64_t>(i);
    if (i % 8 == 0) {  // a new round: the categories in a random order (Fisher-Yates)
      random_engine shuffle = make_stream(seed, 1000000 + index / 8);
      round = population_categories;
      for (std::size_t k = round.size() - 1; k > 0; --k)
        std::swap(round[k], round[static_cast<std::size_t>(uniform_index(shuffle, k + 1))]);
    }
    population_spec p;
    random_engine derive = make_stream(seed, index);
    p.seed = random_bits64(derive);
    random_engine subject_engine = make_stream(p.seed, 2), layout = make_stream(p.seed, 3);
    p.shape = sim::random_subject(subject_engine, {}, &p.factors);
    p.room = random_room_options(layout);
    sim::motion_options& m = p.motion;
    m.kind = round[static_cast<std::size_t>(i % 8)];
    m.pace = uniform01(layout) < 0.5 ? sim::motion_pace::slow : sim::motion_pace::fast;
    m.left_arm = uniform01(layout) < 0.5;
    m.camera_height = p.room.camera_height;
    // Off the optical axis by up to 0.3 m, 2.2-3.2 m away; walks start farther (toward)
    // or to one side (across) so their path stays in that band.
    m.distance = uniform(layout, 2.2, 3.2);
    m.lateral = uniform(layout, -0.3, 0.3);
    if (m.kind == sim::motion_kind::walk_toward) {
      if (uniform01(layout) < 0.5) m.kind = sim::motion_kind::walk_across;
      m.walk_length = uniform(layout, 0.8, 1.0);
      if (m.kind == sim::motion_kind::walk_toward)
        m.distance = uniform(layout, 3.0, 3.4);
      else
        m.lateral -= 0.5 * m.walk_length;
    }
    m.validate("make_data --population");
    const std::string category(m.kind == sim::motion_kind::walk_toward ||
                                       m.kind == sim::motion_kind::walk_across
                                   ? std::string_view("walk")
                                   : sim::short_name(m.kind));
    std::ostringstream name;
    name << category << (m.pace == sim::motion_pace::slow ? "_slow_" : "_fast_");
    name.width(3);
    name.fill('0');
    name << i;
    p.name = name.str();
    out.push_back(p);
  }
  return out;
}

/// sequence.txt: what was drawn for a held-out sequence, one "key value" a line.
std::string describe(const population_spec& p) {
  std::ostringstream out;
  const auto& f = p.factors;
  const auto& m = p.motion;
  out << "# held-out sequence (make_data --population): what was drawn; lengths in metres\n"
      << "seed " << p.seed << "\nmotion " << sim::short_name(m.kind) << "\npace "
      << (m.pace == sim::motion_pace::slow ? "slow" : "fast") << "\nactive_arm "
      << (m.left_arm ? "left" : "right") << "\ndistance " << m.distance << "\nlateral " << m.lateral
      << "\nwalk_length " << m.walk_length << "\ncamera_height " << p.room.camera_height
      << "\nwall_distance " << p.room.wall_distance << "\nfurniture " << (p.room.furniture ? 1 : 0)
      << "\nstature " << f.stature << "\ngirth " << f.girth << "\ntorso_leg " << f.torso_leg
      << "\nshoulder " << f.shoulder << "\narm " << f.arm << '\n';
  return out.str();
}

void write_population_sequence(const population_spec& p, const std::string& root, int frames) {
  namespace fs = std::filesystem;
  const std::string dir = (fs::path(root) / p.name).string();
  random_engine motion_engine = make_stream(p.seed, 0), room_engine = make_stream(p.seed, 1);
  const sim::scene_generator gen(p.shape, sim::motion(p.motion, p.shape, motion_engine),
                                 sim::make_room(p.room, room_engine));
  const sim::tof_options tof;
  const pinhole_camera camera = tof.camera();
  fs::create_directories(fs::path(dir) / "depth");
  io::write_camera((fs::path(dir) / "camera.txt").string(), camera);
  io::write_model_txt((fs::path(dir) / "model.txt").string(), io::subject_model{p.name, p.shape});
  {
    io::atomic_output file((fs::path(dir) / "sequence.txt").string());  // whole or not at all
    file.stream() << describe(p);
    file.commit();
  }
  std::vector<io::joint_row> rows;
  constexpr double frame_rate = 15;
  for (int i = 0; i < frames; ++i) {
    const double t = static_cast<double>(i) / frame_rate;
    const auto truth = sim::project_joints(camera, gen.joints_at(t));
    for (std::size_t j = 0; j < joint_count; ++j)
      rows.push_back({i, all_joints[j], truth[j].x(), truth[j].y(), truth[j].z()});
    random_engine noise = make_stream(p.seed, 100 + static_cast<std::uint64_t>(i));
    // The SR3000 integrates for about half of a 15 fps frame interval.
    const auto scenes = gen.exposure(t, tof.subframes, 0.5 / 15.0);
    const auto frame = sim::render_tof(tof, scenes, noise);
    io::write_pgm(io::frame_path(dir, "depth", i, ".pgm"),
                  io::depth_to_millimetres(view(frame.depth)));
  }
  io::write_joints_csv((fs::path(dir) / "joints.csv").string(), rows);
}

/// A whole number option in [lo, hi], else an error naming it.
long long bounded(const io::command_line& cli, const std::string& key, long long fallback,
                  long long lo, long long hi) {
  return cli.get_int(key, fallback, lo, hi);  // out of range: an error with the usage hint
}

}  // namespace

int main(int argc, char** argv) try {
  const io::command_line cli(argc, argv,
                             {{"output"},
                              io::flag("list"),
                              {"only"},
                              {"frames"},
                              {"length"},
                              {"population"},
                              {"seed"},
                              {"utkinect"},
                              io::flag("stereo"),
                              io::flag("stereo-eval"),
                              {"start"},
                              {"subject"},
                              {"random-subject"},
                              io::flag("colour-eval"),
                              io::flag("faces"),
                              io::flag("help")});
  if (cli.has("help")) {  // the modes and options are described at the top of this file
    std::cout << "usage: make_data --output DIR [--only NAME] [--frames N] [--length N] [--list]\n"
                 "       make_data --output DIR --utkinect FILE [--start FRAME] [--subject A |"
                 " --random-subject SEED] [--stereo] [--frames N]\n"
                 "       make_data --output DIR --stereo-eval [--frames F] [--only NAME] [--list]\n"
                 "       make_data --output DIR --colour-eval [--faces] [--seed S] [--frames F]"
                 " [--only NAME] [--list]\n"
                 "       make_data --output DIR --population N [--seed S] [--frames F] [--list]\n"
                 "Writes the bundled synthetic sequences (examples/data/README.md) or the named"
                 " set into DIR.\n";
    return 0;
  }
  if (cli.has("colour-eval")) {  // the colour evaluation set (examples/evaluate_colour.cmake)
    const int frames = static_cast<int>(bounded(cli, "frames", 60, 1, 1000));
    const auto set = static_cast<std::uint64_t>(bounded(cli, "seed", 0, 0, 1000000));
    auto specs = colour_evaluation_sequences(frames, set);
    if (cli.has("faces"))  // close-ups of faces: a 36-degree lens, faces 24-80 px
      for (auto& s : specs) {
        s.faces = true;
        s.colour_fov = 36 * std::numbers::pi / 180;
      }
    if (cli.has("list")) {
      for (const auto& s : specs)
        std::cout << s.name << "  colour 640x480  seed " << s.seed << '\n';
      return 0;
    }
    const std::string out = cli.require("output");
    const std::string only = cli.get("only");
    for (const auto& s : specs)
      if (only.empty() || s.name == only) write_sequence(s, out, frames);
    return 0;
  }
  if (cli.has("stereo-eval")) {  // the stereo evaluation set (examples/evaluate_stereo.cmake)
    const int frames = static_cast<int>(bounded(cli, "frames", 40, 1, 1000));
    const auto specs = stereo_evaluation_sequences(frames);
    if (cli.has("list")) {
      for (const auto& s : specs)
        std::cout << s.name << "  stereo 320x240" << (s.stereo_rgb ? " with rgb" : "") << "  seed "
                  << s.seed << '\n';
      return 0;
    }
    const std::string out = cli.require("output");
    const std::string only = cli.get("only");
    for (const auto& s : specs)
      if (only.empty() || s.name == only) write_sequence(s, out, frames);
    return 0;
  }
  if (cli.has("population")) {
    const int count = static_cast<int>(bounded(cli, "population", 0, 1, 10000));
    const auto seed = static_cast<std::uint64_t>(
        bounded(cli, "seed", 1, 0, std::numeric_limits<long long>::max()));
    const int frames = static_cast<int>(bounded(cli, "frames", 30, 1, 1000));
    const auto specs = population(seed, count);
    if (cli.has("list")) {
      for (const auto& p : specs)
        std::cout << p.name << "  stature " << p.factors.stature << " girth " << p.factors.girth
                  << "  distance " << p.motion.distance << " lateral " << p.motion.lateral
                  << "  seed " << p.seed << '\n';
      return 0;
    }
    const std::string out = cli.require("output");
    for (const auto& p : specs) write_population_sequence(p, out, frames);
    return 0;
  }
  const auto sequences = all_sequences();
  if (cli.has("list")) {
    for (const auto& s : sequences)
      std::cout << s.name << "  " << sensor_name(s.kind) << "  subject " << s.subject << "  "
                << s.frames << " frames at " << s.frame_rate << " fps  seed " << s.seed << '\n';
    return 0;
  }
  const std::string out = cli.require("output");
  if (cli.has("utkinect")) {
    const std::string who = cli.get("subject", "A");
    if (who.size() != 1) throw std::runtime_error("--subject must be one letter A-E");
    long long random_seed = -1;
    if (cli.has("random-subject")) {
      if (cli.has("subject"))
        throw std::runtime_error("--subject and --random-subject exclude each other");
      random_seed = bounded(cli, "random-subject", 0, 0, std::numeric_limits<long long>::max());
    }
    write_real_motion(cli.require("utkinect"), cli.get_int("start", 0), who[0],
                      static_cast<int>(cli.get_int("frames", 30)), out, random_seed,
                      cli.has("stereo"));
    return 0;
  }
  const std::string only = cli.get("only");
  const long long frames = cli.get_int("frames", 1000000);
  if (frames < 0) throw std::runtime_error("--frames must be >= 0");
  bool any = false;
  const int length = static_cast<int>(bounded(cli, "length", 1, 1, 1000));
  for (auto s : sequences) {
    if (!only.empty() && s.name != only) continue;
    if (cli.has("length")) s.frames = length;
    write_sequence(s, out, static_cast<int>(std::min<long long>(frames, 1000000)));
    any = true;
  }
  if (!any) throw std::runtime_error("no sequence named '" + only + "' (see --list)");
  return 0;
} catch (const std::exception& e) {
  std::cerr << "make_data: " << e.what() << '\n';
  return 1;
}
