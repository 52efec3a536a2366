// Looks at a sequence: draws the ground-truth skeleton (green) and an estimate (magenta)
// over a depth frame (grey-coded, near = bright, no return = black) or a colour frame,
// one frame or a contact sheet of N frames spread over the sequence. Run with --help.

#include "common/atomic_output.hpp"
#include "common/cli.hpp"
#include "common/draw.hpp"
#include "common/png.hpp"
#include "common/pnm.hpp"
#include "common/sequence_io.hpp"

#include <articulate/eval/joint_rows.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

namespace {

using namespace articulate;
namespace fs = std::filesystem;

constexpr const char* usage = R"(usage:
  view_sequence --input SEQ_DIR --output OUT.ppm|OUT.png [options]

Writes a PPM of frames of a sequence (docs/design.md, "File formats") with skeletons drawn on them:
ground truth (SEQ_DIR/joints.csv, if present) in green, the estimate in magenta.

  --input DIR          the sequence directory (depth/NNNNNN.pgm or rgb/NNNNNN.ppm)
  --output FILE        the picture to write: PPM, or PNG if FILE ends in .png
  --estimate FILE      an estimated joints.csv to overlay
  --truth FILE         ground truth joints.csv (default SEQ_DIR/joints.csv);
                       --truth none draws no truth
  --source depth|rgb|disparity
                       which frames to draw on (default: depth if present, else rgb,
                       else disparity; disparity is grey-coded large = bright)
  --frame K            the frame to draw (default 0)
  --contact-sheet N    instead, a grid of N frames evenly spread over the sequence,
                       each labelled with its frame number
  --columns C          columns of the contact sheet (default: ceil(sqrt(N)))
  --scale S            enlarge each frame S times before drawing (default 2 for
                       frames narrower than 320 pixels, else 1)
  --help               this text

Depth frames share one grey scale over all the frames drawn, so brightness compares
between tiles. Joints with NaN coordinates (no pose) are not drawn; a frame whose
estimate has no pose gets a magenta bar along its top edge.
)";

eval::pose_sequence read_poses(const std::string& path) {
  if (!fs::exists(path)) throw std::runtime_error("'" + path + "': no such file");
  const auto rows = io::read_joints_csv(path);
  try {
    return eval::to_pose_sequence(std::span<const io::joint_row>(rows));
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error("'" + path + "': " + e.what());
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const io::command_line cli(argc, argv,
                               {io::flag("help"),
                                {"input"},
                                {"output"},
                                {"truth"},
                                {"estimate"},
                                {"frame"},
                                {"scale"},
                                {"source"},
                                {"contact-sheet"},
                                {"columns"}});
    if (cli.has("help") || argc == 1) {
      std::cout << usage;
      return argc == 1 ? 2 : 0;
    }
    const std::string input = cli.require("input");
    const std::string output = cli.require("output");
    if (!fs::is_directory(input)) throw std::runtime_error("'" + input + "': not a directory");
    // The picture never replaces an input (a frame, the truth or the estimate).
    io::refuse_overlap(output, {cli.get("truth"), cli.get("estimate")}, {input});

    std::string source = cli.get("source");
    const int depth_frames = io::count_frames(input, "depth", ".pgm");
    const int rgb_frames = io::count_frames(input, "rgb", ".ppm");
    const int disparity_frames = io::count_frames(input, "disparity", ".pgm");
    if (source.empty())
      source = depth_frames > 0                          ? "depth"
               : rgb_frames > 0 || disparity_frames == 0 ? "rgb"
                                                         : "disparity";
    if (source != "depth" && source != "rgb" && source != "disparity")
      throw std::runtime_error("--source must be depth, rgb or disparity, got '" + source + "'");
    const bool grey = source != "rgb";  // depth and disparity: one channel, grey-coded
    const int count = source == "depth" ? depth_frames
                      : source == "rgb" ? rgb_frames
                                        : disparity_frames;
    if (count == 0)
      throw std::runtime_error("'" + input + "': no " + source + "/000000." +
                               (grey ? "pgm" : "ppm") + " frames");

    eval::pose_sequence truth, estimate;
    const std::string truth_path = cli.get("truth", (fs::path(input) / "joints.csv").string());
    if (truth_path != "none" && (cli.has("truth") || fs::exists(truth_path)))
      truth = read_poses(truth_path);
    if (cli.has("estimate")) estimate = read_poses(cli.require("estimate"));

    // Which frames.
    std::vector<int> frames;
    const bool sheet = cli.has("contact-sheet");
    if (sheet) {
      const long long n = cli.get_int("contact-sheet", 0);
      if (n < 1) throw std::runtime_error("--contact-sheet needs a number of frames >= 1");
      const int tiles = static_cast<int>(std::min<long long>(n, count));
      for (int i = 0; i < tiles; ++i)
        frames.push_back(
            tiles == 1 ? 0
                       : static_cast<int>(static_cast<long long>(i) * (count - 1) / (tiles - 1)));
    } else {
      const long long k = cli.get_int("frame", 0);
      if (k < 0 || k >= count)
        throw std::runtime_error("--frame " + std::to_string(k) + " is not between 0 and " +
                                 std::to_string(count - 1));
      frames.push_back(static_cast<int>(k));
    }

    // Load the frames; depth shares one grey range over all of them.
    std::vector<image<float>> depths;
    std::vector<image<io::rgb8>> colours;
    float near = 0, far = 0;
    bool any_depth = false;
    for (const int f : frames) {
      if (source == "depth") {
        depths.push_back(
            io::depth_from_millimetres(io::read_pgm(io::frame_path(input, "depth", f, ".pgm"))));
      } else if (source == "disparity") {
        // Large disparity is near: store 1 / disparity so the depth colouring applies.
        const auto raw = io::read_pgm(io::frame_path(input, "disparity", f, ".pgm"));
        image<float> inverse(raw.rows(), raw.cols());
        for (index_t y = 0; y < raw.rows(); ++y)
          for (index_t x = 0; x < raw.cols(); ++x)
            inverse(y, x) = raw(y, x) > 0 ? 1.0f / static_cast<float>(raw(y, x)) : 0.0f;
        depths.push_back(std::move(inverse));
      }
      if (grey) {
        const auto [lo, hi] = io::depth_range(depths.back());
        if (hi > 0) {
          near = any_depth ? std::min(near, lo) : lo;
          far = any_depth ? std::max(far, hi) : hi;
          any_depth = true;
        }
      } else {
        colours.push_back(io::read_ppm(io::frame_path(input, "rgb", f, ".ppm")));
      }
    }
    const index_t width = grey ? depths.front().cols() : colours.front().cols();
    const int scale = static_cast<int>(cli.get_int("scale", width < 320 ? 2 : 1, 1, 16));
    // The picture is bounded like an input image: --scale 16 on large frames would make
    // gigabytes.
    const index_t height = grey ? depths.front().rows() : colours.front().rows();
    const double picture = static_cast<double>(width) * static_cast<double>(height) * scale *
                           scale * static_cast<double>(sheet ? frames.size() : 1);
    if (picture > static_cast<double>(io::max_image_pixels))
      throw std::runtime_error("--scale " + std::to_string(scale) + ": the picture would have " +
                               std::to_string(static_cast<long long>(picture)) +
                               " pixels, more than the limit of " +
                               std::to_string(io::max_image_pixels));

    std::vector<image<io::rgb8>> tiles;
    for (std::size_t i = 0; i < frames.size(); ++i) {
      image<io::rgb8> tile =
          io::upscale(grey ? io::depth_to_grey(depths[i], near, far) : colours[i], scale);
      if (const auto t = truth.find(frames[i]); t != truth.end())
        io::draw_skeleton(tile, t->second, io::truth_colour, scale, 2.0);
      if (cli.has("estimate")) {
        const auto e = estimate.find(frames[i]);
        if (e == estimate.end() || eval::estimated_joints(e->second) == 0)
          tile.topRows(std::min<index_t>(3 * scale, tile.rows())).setConstant(io::estimate_colour);
        else
          io::draw_skeleton(tile, e->second, io::estimate_colour, scale);
      }
      if (sheet) io::draw_number(tile, 2, 2 + 3 * scale, frames[i], io::rgb8{255, 255, 0}, 2);
      tiles.push_back(std::move(tile));
    }
    const int columns = static_cast<int>(cli.get_int(
        "columns", static_cast<long long>(std::ceil(std::sqrt(static_cast<double>(tiles.size())))),
        1, 1 << 16));
    const image<io::rgb8> out = sheet ? io::contact_sheet(tiles, columns) : tiles.front();
    if (fs::path(output).extension() == ".png")
      io::write_png(output, out);
    else
      io::write_ppm(output, out);
    std::cout << "wrote " << output << " (" << out.cols() << "x" << out.rows() << ", "
              << frames.size() << " frame(s) from " << source << ")\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "view_sequence: error: " << e.what() << '\n';
    return 1;
  }
}
