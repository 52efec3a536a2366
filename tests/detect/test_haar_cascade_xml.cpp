#include <articulate/detect/haar_cascade_detector.hpp>

#include "common/cascade_xml.hpp"

#include "test_support.hpp"

#include <filesystem>
#include <fstream>
#include <string>

using namespace articulate;
namespace fs = std::filesystem;

namespace {

std::string write_text(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / "articulate_test_cascade_xml";
  fs::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

// The 6x6 "right half minus left half" stump of test_haar_cascade.cpp, plus a second
// stage with a two-node tree over a tilted feature, in the current layout.
const char* const current_xml = R"(<?xml version="1.0"?>
<opencv_storage>
<cascade type_id="opencv-cascade-classifier"><stageType>BOOST</stageType>
  <featureType>HAAR</featureType>
  <height>6</height>
  <width>6</width>
  <stageParams><maxWeakCount>1</maxWeakCount></stageParams>
  <featureParams><maxCatCount>0</maxCatCount></featureParams>
  <stageNum>2</stageNum>
  <stages>
    <_>
      <maxWeakCount>1</maxWeakCount>
      <stageThreshold>5.0e-01</stageThreshold>
      <weakClassifiers>
        <_>
          <internalNodes>
            0 -1 0 1.0</internalNodes>
          <leafValues>
            -1. 1.</leafValues></_></weakClassifiers></_>
    <_>
      <maxWeakCount>1</maxWeakCount>
      <stageThreshold>0.</stageThreshold>
      <weakClassifiers>
        <_>
          <internalNodes>
            0 1 0 2.0 -1 -2 1 0.2</internalNodes>
          <leafValues>
            -5. -1. 1.</leafValues></_></weakClassifiers></_></stages>
  <features>
    <_>
      <rects>
        <_>
          0 0 6 6 -1.</_>
        <_>
          3 0 3 6 2.</_></rects></_>
    <_>
      <rects>
        <_>
          3 0 2 2 1.</_></rects>
      <tilted>1</tilted></_></features></cascade>
</opencv_storage>
)";

// The same two stages in the older layout (features inside the nodes, leaves as
// left_val / right_val, children as left_node / right_node).
const char* const old_xml = R"(<?xml version="1.0"?>
<opencv_storage>
<tiny type_id="opencv-haar-classifier">
  <size>6 6</size>
  <stages>
    <_>
      <trees>
        <_>
          <_>
            <feature>
              <rects><_>0 0 6 6 -1.</_><_>3 0 3 6 2.</_></rects>
              <tilted>0</tilted></feature>
            <threshold>1.0</threshold>
            <left_val>-1.</left_val>
            <right_val>1.</right_val></_></_></trees>
      <stage_threshold>0.5</stage_threshold>
      <parent>-1</parent>
      <next>-1</next></_>
    <_>
      <trees>
        <_>
          <_>
            <feature>
              <rects><_>0 0 6 6 -1.</_><_>3 0 3 6 2.</_></rects>
              <tilted>0</tilted></feature>
            <threshold>2.0</threshold>
            <left_val>-5.</left_val>
            <right_node>1</right_node></_>
          <_>
            <feature>
              <rects><_>3 0 2 2 1.</_></rects>
              <tilted>1</tilted></feature>
            <threshold>0.2</threshold>
            <left_val>-1.</left_val>
            <right_val>1.</right_val></_></_></trees>
      <stage_threshold>0.</stage_threshold>
      <parent>0</parent>
      <next>-1</next></_></stages></tiny>
</opencv_storage>
)";

void check_rejected(const std::string& name, const std::string& text, const std::string& why) {
  const std::string path = write_text(name, text);
  bool threw = false;
  try {
    (void)io::read_cascade_xml(path);
  } catch (const std::runtime_error& e) {
    threw = true;
    const std::string message = e.what();
    INFO("message: ", message);
    CHECK(message.find(path) != std::string::npos);
    CHECK(message.find(why) != std::string::npos);
  }
  CHECK_MESSAGE(threw, name);
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  REQUIRE(at != std::string::npos);
  return s.replace(at, from.size(), to);
}

image<std::uint8_t> half_pattern(std::uint8_t a, std::uint8_t b) {
  image<std::uint8_t> img(6, 6);
  for (index_t y = 0; y < 6; ++y)
    for (index_t x = 0; x < 6; ++x) img(y, x) = x < 3 ? a : b;
  return img;
}

}  // namespace

TEST_CASE("cascade xml: both layouts read to the same cascade") {
  const haar_cascade a = io::read_cascade_xml(write_text("current.xml", current_xml));
  const haar_cascade b = io::read_cascade_xml(write_text("old.xml", old_xml));
  for (const haar_cascade* c : {&a, &b}) {
    CHECK(c->window_width == 6);
    CHECK(c->window_height == 6);
    REQUIRE(c->stages.size() == 2);
    CHECK(c->stages[0].threshold == 0.5f);
    REQUIRE(c->stages[1].trees.size() == 1);
    const haar_tree& t = c->stages[1].trees[0];
    REQUIRE(t.nodes.size() == 2);
    CHECK(t.nodes[0].left == 0);
    CHECK(t.nodes[0].right == 1);
    CHECK(t.nodes[1].left == -1);
    CHECK(t.nodes[1].right == -2);
    CHECK(t.leaves == std::vector<float>{-5.0f, -1.0f, 1.0f});
    CHECK(c->features[static_cast<std::size_t>(t.nodes[1].feature)].tilted);
    CHECK(c->has_tilted_features());
    CHECK_FALSE(c->stumps_only());
    // Verdicts as hand-computed in test_haar_cascade.cpp: the tilted diamond of the
    // 0 | 100 pattern normalises to 0.25 >= 0.2, so the second stage accepts.
    const haar_cascade_detector det(*c);
    CHECK(det.classify_window(half_pattern(0, 100), 0, 0) == 1);
    CHECK(det.classify_window(half_pattern(100, 0), 0, 0) == 0);
  }
  CHECK(a.features.size() == 2);
  CHECK(b.features.size() == 3);  // the older layout repeats a feature per node
}

TEST_CASE("cascade xml: malformed files name the file and the element") {
  check_rejected("missing.xml", "", "is not valid XML");
  {
    const std::string nowhere = (fs::temp_directory_path() / "no_such_cascade.xml").string();
    bool threw = false;
    try {
      (void)io::read_cascade_xml(nowhere);
    } catch (const std::runtime_error& e) {
      threw = true;
      CHECK(std::string(e.what()).find("cannot be opened") != std::string::npos);
    }
    CHECK(threw);
  }
  check_rejected("syntax.xml", "<opencv_storage><cascade>", "is not valid XML");
  check_rejected("foreign.xml", "<html/>", "no <opencv_storage>");
  check_rejected("lbp.xml", replaced(current_xml, "<featureType>HAAR", "<featureType>LBP"),
                 "only HAAR");
  const std::string head =
      std::string(current_xml).substr(0, std::string(current_xml).find("<stages>"));
  check_rejected("zero_stages.xml",
                 head + "<stages></stages><features/></cascade></opencv_storage>",
                 "'stages' must hold at least one stage");
  check_rejected("bad_number.xml", replaced(current_xml, "5.0e-01", "half"),
                 "stages[0].stageThreshold");
  check_rejected("short_nodes.xml", replaced(current_xml, "0 -1 0 1.0", "0 -1 0"),
                 "4 numbers per node");
  check_rejected("bad_feature.xml", replaced(current_xml, "0 -1 0 1.0", "0 -1 9 1.0"),
                 "stages[0].trees[0].nodes[0].feature");
  check_rejected("outside.xml", replaced(current_xml, "3 0 3 6 2.", "4 0 3 6 2."),
                 "features[0].rects[1]");
  check_rejected("five_numbers.xml", replaced(current_xml, "3 0 3 6 2.", "3 0 3 6"),
                 "x y width height weight");
  check_rejected("no_leaf.xml", replaced(old_xml, "<left_val>-5.</left_val>", ""),
                 "neither <left_val> nor <left_node>");
  check_rejected("branching.xml", replaced(old_xml, "<parent>0</parent>", "<parent>-1</parent>"),
                 "only a chain of stages");
}

TEST_CASE("cascade xml: Debian's frontal and profile face cascades, where installed") {
  const std::string dir = "/usr/share/opencv4/haarcascades/";
  if (!fs::exists(dir + "haarcascade_frontalface_default.xml")) {
    MESSAGE("skipped: Debian's opencv-data is not installed (" << dir << ")");
    return;
  }
  const haar_cascade frontal = io::read_cascade_xml(dir + "haarcascade_frontalface_default.xml");
  CHECK(frontal.window_width == 24);
  CHECK(frontal.window_height == 24);
  CHECK(frontal.stages.size() == 25);
  CHECK(frontal.stumps_only());
  CHECK(frontal.stages[0].trees.size() == 9);
  const haar_cascade alt2 = io::read_cascade_xml(dir + "haarcascade_frontalface_alt2.xml");
  CHECK(alt2.window_width == 20);
  CHECK(alt2.stages.size() == 20);
  CHECK_FALSE(alt2.stumps_only());
  const haar_cascade profile = io::read_cascade_xml(dir + "haarcascade_profileface.xml");
  CHECK(profile.window_width == 20);
  CHECK(profile.window_height == 20);
  // A flat grey image has no face (every window is too flat to normalise).
  const image<std::uint8_t> flat = image<std::uint8_t>::Constant(60, 80, 128);
  CHECK(haar_cascade_detector(frontal).detect(flat).empty());
}
