#include "common/sequence_io.hpp"

#include "test_support.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>

using namespace articulate;
namespace fs = std::filesystem;

namespace {
std::string write_text(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / "articulate_test_seq";
  fs::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

void check_error(const std::string& path, bool joints, const std::string& why) {
  bool threw = false;
  try {
    if (joints)
      (void)io::read_joints_csv(path);
    else
      (void)io::read_camera(path);
  } catch (const std::runtime_error& e) {
    threw = true;
    INFO("message: ", e.what());
    CHECK(std::string(e.what()).find(why) != std::string::npos);
  }
  CHECK_MESSAGE(threw, path);
}
}  // namespace

TEST_CASE("camera.txt round trip and errors") {
  const pinhole_camera cam{594.21, 591.04, 339.31, 242.74, 640, 480};
  const std::string path = write_text("camera.txt", "");
  io::write_camera(path, cam);
  CHECK(io::read_camera(path) == cam);
  check_error(write_text("c1.txt", "640 480 594 591\n"), false, "expected");
  check_error(write_text("c2.txt", "640 480 0 591 1 1\n"), false, "fx");
  check_error(write_text("c3.txt", "640.5 480 5 5 1 1\n"), false, "whole numbers");
  check_error(write_text("c4.txt", "640 480 5 5 1 1 9\n"), false, "trailing");
  check_error(write_text("c5.txt", ""), false, "expected");
  check_error(write_text("c6.txt", "-1 480 5 5 1 1\n"), false, "whole numbers");
}

TEST_CASE("joints.csv round trip with NaN rows for 'no pose'") {
  const double nan = std::nan("");
  const std::vector<io::joint_row> rows = {{0, joint::top_head, 10.5, 20.25, 1.5},
                                           {0, joint::hand_r, 99, 1, 2.125},
                                           {1, joint::top_head, nan, nan, nan}};
  const std::string path = write_text("joints.csv", "");
  io::write_joints_csv(path, rows);
  const auto back = io::read_joints_csv(path);
  REQUIRE(back.size() == 3);
  CHECK(back[0].which == joint::top_head);
  CHECK(back[0].u == 10.5);
  CHECK(back[1].which == joint::hand_r);
  CHECK(back[1].z == 2.125);
  CHECK(back[2].frame == 1);
  CHECK(std::isnan(back[2].u));
}

TEST_CASE("malformed joints.csv is an error naming the line") {
  check_error(write_text("j0.csv", ""), true, "empty file");
  check_error(write_text("j1.csv", "frame,joint,x,y,z\n"), true, "header");
  check_error(write_text("j2.csv", "frame,joint,u,v,z\n0,top_head,1,2\n"), true,
              "line 2: expected 5 fields");
  check_error(write_text("j3.csv", "frame,joint,u,v,z\n0,knee_l,1,2,3\n"), true,
              "unknown joint name 'knee_l'");
  check_error(write_text("j4.csv", "frame,joint,u,v,z\n0,top_head,1,abc,3\n"), true, "field 'v'");
  check_error(write_text("j5.csv", "frame,joint,u,v,z\n0,top_head,1,2,3\n-1,top_head,1,2,3\n"),
              true, "line 3");
  check_error(write_text("j6.csv", "frame,joint,u,v,z\n1.5,top_head,1,2,3\n"), true,
              "whole number");
  check_error(write_text("j7.csv", "frame,joint,u,v,z\n0,top_head,1,2,3x\n"), true, "field 'z'");
  check_error(fs::temp_directory_path().string() + "/no/such/joints.csv", true, "cannot be opened");
  // Windows line endings are accepted.
  const auto crlf =
      io::read_joints_csv(write_text("crlf.csv", "frame,joint,u,v,z\r\n3,pelvis,1,2,3\r\n"));
  REQUIRE(crlf.size() == 1);
  CHECK(crlf[0].which == joint::pelvis);
}

TEST_CASE("frame paths and counting") {
  CHECK(io::frame_path("seq", "depth", 12, ".pgm") == "seq/depth/000012.pgm");
  const fs::path dir = fs::temp_directory_path() / "articulate_test_count";
  fs::remove_all(dir);
  fs::create_directories(dir / "depth");
  for (int i : {0, 1, 2, 4}) std::ofstream(io::frame_path(dir.string(), "depth", i, ".pgm")) << "x";
  // A gap is an error naming the missing frame, not a shorter sequence.
  CHECK_THROWS_WITH_AS(io::count_frames(dir.string(), "depth", ".pgm"),
                       doctest::Contains("frame 000003.pgm is missing but 000004.pgm exists"),
                       std::runtime_error);
  fs::remove(io::frame_path(dir.string(), "depth", 4, ".pgm"));
  CHECK(io::count_frames(dir.string(), "depth", ".pgm") == 3);
  CHECK(io::count_frames(dir.string(), "rgb", ".ppm") == 0);
}
