// The examples' drawing and SVG helpers (examples/common/draw.hpp, svg.hpp), and a
// round trip of a small sequence written to a temporary directory and evaluated from files.
#include "common/draw.hpp"
#include "common/sequence_io.hpp"
#include "common/svg.hpp"

#include <articulate/eval/joint_rows.hpp>
#include <articulate/eval/sequence_evaluation.hpp>

#include "eval_fixtures.hpp"
#include "test_support.hpp"

#include <filesystem>
#include <string>

using namespace eval_test;
using io::rgb8;

namespace {
std::size_t count_colour(const image<rgb8>& img, rgb8 c) {
  std::size_t n = 0;
  for (index_t y = 0; y < img.rows(); ++y)
    for (index_t x = 0; x < img.cols(); ++x) n += img(y, x) == c ? 1 : 0;
  return n;
}
std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}
const rgb8 red{255, 0, 0};
}  // namespace

TEST_CASE("depth_to_grey: near bright, far dark, no measurement black") {
  image<float> d(1, 5);
  d << 1.0f, 3.0f, 2.0f, 0.0f, std::numeric_limits<float>::quiet_NaN();
  const auto [lo, hi] = io::depth_range(d);
  CHECK(lo == 1.0f);
  CHECK(hi == 3.0f);
  const image<rgb8> g = io::depth_to_grey(d, lo, hi);
  CHECK(g(0, 0) == rgb8{235, 235, 235});
  CHECK(g(0, 1) == rgb8{60, 60, 60});
  CHECK(static_cast<int>(g(0, 2).r) == 148);  // halfway: 235 - 87.5, rounded
  CHECK(g(0, 3) == rgb8{0, 0, 0});
  CHECK(g(0, 4) == rgb8{0, 0, 0});
  const image<float> empty = image<float>::Zero(2, 2);
  CHECK(io::depth_range(empty) == std::pair<float, float>{0.0f, 0.0f});
}

TEST_CASE("draw_disc and draw_line fill exactly the pixels within reach (brute force)") {
  image<rgb8> img(12, 12);
  img.setConstant(rgb8{});
  io::draw_disc(img, point2d(5, 5), 2.0, red);
  std::size_t expected = 0;  // integer points with dx^2 + dy^2 <= 4
  for (int dy = -2; dy <= 2; ++dy)
    for (int dx = -2; dx <= 2; ++dx) expected += dx * dx + dy * dy <= 4 ? 1 : 0;
  CHECK(count_colour(img, red) == expected);
  CHECK(img(5, 7) == red);
  CHECK(img(7, 7) == rgb8{});

  img.setConstant(rgb8{});
  io::draw_line(img, point2d(2, 3), point2d(8, 3), red, 1.0);
  CHECK(count_colour(img, red) == 7);  // x = 2..8 on row 3
  for (int x = 2; x <= 8; ++x) CHECK(img(3, x) == red);

  // Clipping at the border and non-finite ends never write outside or crash.
  img.setConstant(rgb8{});
  io::draw_line(img, point2d(-50, -50), point2d(60, 60), red, 3.0);
  io::draw_disc(img, point2d(-1, 11), 3.0, red);
  io::draw_line(img, point2d(qnan, 1), point2d(5, 5), red);
  io::draw_disc(img, point2d(5, qnan), 2.0, red);
  CHECK(img(0, 0) == red);
  CHECK(img(11, 11) == red);
  CHECK(img(0, 11) == rgb8{});
}

TEST_CASE("draw_skeleton skips missing joints; no pose draws nothing") {
  image<rgb8> img(80, 120);
  img.setConstant(rgb8{});
  io::draw_skeleton(img, frame_joints{}, red);
  CHECK(count_colour(img, red) == 0);
  frame_joints pose = truth_pose();
  io::draw_skeleton(img, pose, red);
  const std::size_t full = count_colour(img, red);
  CHECK(full > 0);
  CHECK(img(30, 20) == red);  // top_head at (20, 30)
  img.setConstant(rgb8{});
  pose[index_of(joint::hand_r)] = joint_observation{};
  io::draw_skeleton(img, pose, red);
  CHECK(count_colour(img, red) < full);
  CHECK(img(70, 100) == rgb8{});  // hand_r at (100, 70) is gone, with its bone
}

TEST_CASE("upscale and scale_point keep pixel centres at integers") {
  image<rgb8> in(2, 3);
  in.setConstant(rgb8{});
  in(1, 2) = red;
  const image<rgb8> big = io::upscale(in, 3);
  CHECK(big.rows() == 6);
  CHECK(big.cols() == 9);
  CHECK(big(3, 6) == red);
  CHECK(big(5, 8) == red);
  CHECK(big(2, 6) == rgb8{});
  // Pixel (2, 1) covers big pixels 6..8 x 3..5; its centre is (7, 4).
  const point2d c = io::scale_point(2, 1, 3);
  CHECK(c.x() == doctest::Approx(7.0));
  CHECK(c.y() == doctest::Approx(4.0));
  // Same convention as pinhole_camera::scaled.
  const pinhole_camera cam{100, 100, 2, 1, 3, 2};
  CHECK(cam.scaled(3).cx == doctest::Approx(c.x()));
}

TEST_CASE("contact_sheet: grid size and tile placement") {
  std::vector<image<rgb8>> tiles;
  for (int i = 0; i < 5; ++i) {
    image<rgb8> t(8, 10);
    t.setConstant(rgb8{static_cast<std::uint8_t>(10 * i), 0, 0});
    tiles.push_back(t);
  }
  const image<rgb8> sheet = io::contact_sheet(tiles, 3, 4);
  CHECK(sheet.cols() == 3 * 10 + 4 * 4);
  CHECK(sheet.rows() == 2 * 8 + 3 * 4);
  CHECK(sheet(4, 4) == tiles[0](0, 0));
  CHECK(sheet(4 + 8 + 4, 4 + 10 + 4) == tiles[4](0, 0));  // tile 4: row 1, column 1
  CHECK(sheet(0, 0) == rgb8{255, 255, 255});
  CHECK(io::contact_sheet({}, 3).size() == 0);
  io::draw_number(tiles[0], 7, 5, 1234, red, 2);  // mostly outside: clips, no crash
  image<rgb8> label(20, 40);
  label.setConstant(rgb8{1, 1, 1});
  io::draw_number(label, 0, 0, 10, red, 1);
  // "1" then "0" in a 3x5 font: 1 has 8 lit cells, 0 has 12; the box behind is black.
  CHECK(count_colour(label, red) == 20);
  CHECK(label(0, 0) == rgb8{});
  CHECK(label(19, 39) == rgb8{1, 1, 1});
}

TEST_CASE("svg: gaps for missing values, marks, escaping, n/a bars") {
  io::svg::line_plot p;
  p.title = "errors <per> frame & more";
  p.lines.push_back({"largest", {0, 1, 2, 3, 4}, {1, 2, qnan, 4, 5}, "#000", false});
  p.references.push_back({"threshold", 3, "#f00"});
  p.marks = {2};
  const std::string s = io::svg::render(p);
  CHECK(s.rfind("<svg", 0) == 0);
  CHECK(count_of(s, "<polyline") == 2);  // the NaN splits the line
  CHECK(count_of(s, "<path") == 1);
  CHECK(s.find("errors &lt;per&gt; frame &amp; more") != std::string::npos);
  CHECK(s.find("</svg>") != std::string::npos);
  CHECK(s.find("nan") == std::string::npos);

  io::svg::bar_plot b;
  b.labels = {"SAPr", "TAM", "ALL"};
  b.values = {0.9, qnan, 0.5};
  b.y_max = 1;
  const std::string t = io::svg::render(b);
  CHECK(count_of(t, "<rect") == 4);  // background, two bars, frame
  CHECK(t.find("n/a") != std::string::npos);
  CHECK(t.find(">0.90<") != std::string::npos);
  CHECK(io::svg::detail::nice_step(100) == doctest::Approx(20));
  CHECK(io::svg::detail::nice_step(0.7) == doctest::Approx(0.1));
  CHECK(io::svg::detail::nice_step(0) == 1);
}

TEST_CASE("a sequence written to files evaluates like the same poses in memory") {
  const auto dir = std::filesystem::temp_directory_path() / "articulate_test_eval_roundtrip";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "depth");
  pose_sequence truth, estimate;
  std::vector<io::joint_row> truth_rows, estimate_rows;
  for (int f = 0; f < 3; ++f) {
    truth[f] = truth_pose(f);
    estimate[f] = f == 1 ? frame_joints{} : moved(truth[f], 0.5, -0.25, 0.01);  // frame 1: no pose
    for (std::size_t j = 0; j < joint_count; ++j) {
      truth_rows.push_back({f, all_joints[j], truth[f][j].u, truth[f][j].v, truth[f][j].z});
      estimate_rows.push_back(
          {f, all_joints[j], estimate[f][j].u, estimate[f][j].v, estimate[f][j].z});
    }
    io::write_pgm(io::frame_path(dir.string(), "depth", f, ".pgm"),
                  make_image<std::uint16_t>(176, 144, static_cast<std::uint16_t>(2000 + f)), 65535);
  }
  const pinhole_camera camera = pinhole_camera::from_horizontal_fov(176, 144, 0.82);
  io::write_camera((dir / "camera.txt").string(), camera);
  io::write_joints_csv((dir / "joints.csv").string(), truth_rows);
  io::write_joints_csv((dir / "estimate.csv").string(), estimate_rows);

  const auto t_rows = io::read_joints_csv((dir / "joints.csv").string());
  const auto e_rows = io::read_joints_csv((dir / "estimate.csv").string());
  const auto from_files =
      evaluate_sequence(to_pose_sequence(std::span<const io::joint_row>(t_rows)),
                        to_pose_sequence(std::span<const io::joint_row>(e_rows)),
                        io::read_camera((dir / "camera.txt").string()));
  const auto in_memory = evaluate_sequence(truth, estimate, camera);
  CHECK(from_files.summary.success.hits == 2);
  CHECK(from_files.summary.no_pose_frames == 1);
  CHECK(in_memory.summary.no_pose_frames == 1);
  CHECK(*from_files.summary.overall.image_px.mean() ==
        doctest::Approx(*in_memory.summary.overall.image_px.mean()).epsilon(1e-6));
  CHECK(*from_files.summary.overall.image_px.mean() == doctest::Approx(std::hypot(0.5, 0.25)));
  CHECK(*from_files.summary.overall.depth_m.mean() == doctest::Approx(0.01).epsilon(1e-4));
  CHECK(io::count_frames(dir.string(), "depth", ".pgm") == 3);

  // An overlay of frame 0 written and read back as PPM.
  const image<float> depth =
      io::depth_from_millimetres(io::read_pgm(io::frame_path(dir.string(), "depth", 0, ".pgm")));
  image<rgb8> overlay = io::depth_to_grey(depth, 1.0f, 3.0f);
  io::draw_skeleton(overlay, truth[0], io::truth_colour);
  io::write_ppm((dir / "overlay.ppm").string(), overlay);
  const image<rgb8> back = io::read_ppm((dir / "overlay.ppm").string());
  CHECK(back.cols() == 176);
  CHECK((back == overlay).all());
  CHECK(back(30, 20) == io::truth_colour);
  std::filesystem::remove_all(dir);
}
