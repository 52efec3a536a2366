// Upper-body poses in colour photographs (thesis ch. 3-5): the image pose estimator on one
// image or every image of a folder.
//   estimate_image --input FILE_OR_DIR --output CSV [--top M] [--cascade FILE]
//                  [--detectors FILE] [--heads colour|silhouette] [--overlay DIR] [--quiet]
// Writes image,person,rank,joint,u,v,score rows: image = the file's stem, person 1 = the
// most confident person, rank 1 = the best candidate (lowest Psi); joints top_head,
// lower_neck, pelvis, shoulder_l/_r, elbow_l/_r, hand_l/_r (the hand's centre) and
// wrist_l/_r; _l = the subject's left. Images: PPM, PGM, PNG, JPEG (read by format, not by
// extension; a folder's files are taken in name order, those with another extension
// skipped). --cascade names an OpenCV face cascade (XML; the profile cascade beside it is
// used too); a missing default cascade is not an error: heads are then found from colour
// alone. --detectors names a learned part-detector model (ch. 5, written by train_detectors;
// common/part_detector_text.hpp) whose detectors' scores are added to the colour costs of
// their limbs; without it (or with `--detectors none`) the colour costs are used alone.
// The detectors are opt-in: they cost far more time per image than the colour search and
// gave no measurable gain on photographs (docs/photographs.md); the bundled model is
// examples/data/detectors/part_detectors.txt. --overlay writes <stem>.png with the top
// candidates drawn (rank 1 red on top, then green, blue, ...) and the head box in yellow.
// --heads chooses the head source: colour (detect::colour_head_finder, the default) or
// silhouette (detect::silhouette_head_finder: colour heads and heads by contrast with the
// local background).
#include <articulate/detect/silhouette_head_finder.hpp>
#include <articulate/estimators/image_pose_estimator.hpp>

#include "common/cli.hpp"
#include "common/draw.hpp"
#include "common/image_file.hpp"
#include "common/part_detector_text.hpp"
#include "common/png.hpp"
#include "common/progress.hpp"
#if defined(ARTICULATE_HAVE_PUGIXML)
#include <articulate/detect/haar_cascade_detector.hpp>

#include "common/cascade_xml.hpp"
#endif

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <string>
#include <vector>

using namespace articulate;
namespace fs = std::filesystem;

namespace {

constexpr const char* help =
    "estimate_image --input FILE_OR_DIR --output CSV [--top M] [--cascade FILE]\n"
    "               [--detectors FILE] [--heads colour|silhouette] [--overlay DIR] [--quiet]\n"
    "Upper-body poses of the people in colour photographs (PPM, PGM, PNG, JPEG).\n"
    "  --input      an image, or a folder whose .ppm/.pgm/.png/.jpg/.jpeg files are read\n"
    "  --output     CSV of image,person,rank,joint,u,v,score rows\n"
    "  --top        candidates per person, M (default 10, range 1-255)\n"
    "  --cascade    OpenCV face cascade XML (default: Debian's opencv-data frontal cascade\n"
    "               when installed, plus the profile cascade beside it; without one\n"
    "               heads are found from colour alone)\n"
    "  --detectors  learned part-detector model of train_detectors, added to the colour\n"
    "               costs (default: none, the colour costs alone; the bundled model is\n"
    "               examples/data/detectors/part_detectors.txt, several times slower)\n"
    "  --heads      head source: colour (default) or silhouette (colour heads and heads\n"
    "               by contrast with the local background)\n"
    "  --overlay    folder for one PNG per image with the top candidates drawn\n"
    "  --quiet      no progress bar\n";

// The part costs: the colour costs plus the learned detectors of `path` (none without one).
learned_colour_costs load_detectors(const std::string& path,
                                    const image_pose_estimator_options& o) {
  const double head_width = o.search_head_width;
  if (path.empty() || path == "none") return learned_colour_costs{};
  const io::part_detector_file f = io::load_part_detectors(path);
  if (f.head_width != head_width)
    throw std::runtime_error("--detectors '" + path + "': trained at head width " +
                             std::to_string(f.head_width) + " px, the estimator searches at " +
                             std::to_string(head_width) + " px");
  try {
    learned_cost_weights w;
    w.reference_head_width = o.reference_head_width;
    w.training_head_width = f.head_width;
    return learned_colour_costs(f.detectors, w);
  } catch (const std::exception& e) {
    throw std::runtime_error("--detectors '" + path + "': " + e.what());
  }
}

const std::string default_cascade =
    "/usr/share/opencv4/haarcascades/haarcascade_frontalface_default.xml";

// The face source: the frontal cascade and the profile cascade beside it, run on the luma
// (detectMultiScale's defaults: scale 1.1, 3 neighbours); none when no cascade was read.
struct cascade_faces {
#if defined(ARTICULATE_HAVE_PUGIXML)
  std::vector<std::shared_ptr<const haar_cascade_detector>> detectors;
#endif
  [[nodiscard]] std::vector<rect> operator()(image_view<const rgb8> img) const {
    std::vector<rect> faces;
#if defined(ARTICULATE_HAVE_PUGIXML)
    if (detectors.empty()) return faces;
    const image<std::uint8_t> grey = io::luma_of(img);
    for (const auto& d : detectors)
      for (const auto& f : d->detect(grey)) faces.push_back(f.box);
#else
    (void)img;
#endif
    return faces;
  }
};

cascade_faces load_faces(const std::string& path, bool given, bool quiet) {
  cascade_faces f;
  if (!fs::exists(path)) {
    if (given) throw std::runtime_error("--cascade '" + path + "' does not exist");
    if (!quiet)
      std::cerr << "estimate_image: no face cascade at " << path
                << ": heads are found from colour alone\n";
    return f;
  }
#if defined(ARTICULATE_HAVE_PUGIXML)
  f.detectors.push_back(std::make_shared<const haar_cascade_detector>(io::read_cascade_xml(path)));
  const fs::path profile = fs::path(path).parent_path() / "haarcascade_profileface.xml";
  if (fs::exists(profile))
    f.detectors.push_back(
        std::make_shared<const haar_cascade_detector>(io::read_cascade_xml(profile.string())));
#else
  if (given)
    throw std::runtime_error("--cascade '" + path +
                             "': this build has no XML reader (install libpugixml-dev)");
#endif
  return f;
}

bool image_extension(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e == ".ppm" || e == ".pgm" || e == ".png" || e == ".jpg" || e == ".jpeg";
}

std::vector<fs::path> input_files(const std::string& input) {
  const fs::path p(input);
  if (!fs::exists(p)) throw std::runtime_error("--input '" + input + "' does not exist");
  if (!fs::is_directory(p)) return {p};
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(p))
    if (e.is_regular_file() && image_extension(e.path())) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw std::runtime_error("--input folder '" + input + "' holds no image");
  return files;
}

void draw_overlay(image<rgb8> img, const image_pose_result& r, std::size_t top,
                  const std::string& path) {
  const std::array<rgb8, 5> colours{rgb8{255, 0, 0}, rgb8{0, 220, 0}, rgb8{0, 80, 255},
                                    rgb8{255, 0, 255}, rgb8{0, 220, 220}};
  for (const auto& person : r.people) {
    const rect& b = person.head.box;
    const point2d c0(b.x, b.y), c1(b.right(), b.y), c2(b.right(), b.bottom()), c3(b.x, b.bottom());
    for (const auto& [a, e] :
         {std::pair{c0, c1}, std::pair{c1, c2}, std::pair{c2, c3}, std::pair{c3, c0}})
      io::draw_line(img, a, e, rgb8{255, 220, 0}, 1.0);
    const std::size_t shown = std::min(top, person.candidates.size());
    for (std::size_t k = shown; k-- > 0;) {
      const auto& cand = person.candidates[k];
      for (const auto& [a, e] : io::skeleton_bones)
        io::draw_line(img, cand.joints[index_of(a)], cand.joints[index_of(e)],
                      colours[k % colours.size()], k == 0 ? 2.0 : 1.0);
    }
  }
  io::write_png(path, img);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const io::command_line cli(argc, argv,
                               {{"input"},
                                {"output"},
                                {"top"},
                                {"cascade"},
                                {"detectors"},
                                {"heads"},
                                {"overlay"},
                                io::flag("quiet"),
                                io::flag("help")});
    if (cli.has("help")) {
      std::cout << help;
      return 0;
    }
    const std::string input = cli.require("input"), output = cli.require("output");
    image_pose_estimator_options o;
    o.top_m = static_cast<index_t>(cli.get_int("top", 10, 1, 255));
    const bool quiet = cli.has("quiet");
    const learned_colour_costs costs = load_detectors(cli.get("detectors", "none"), o);
    const cascade_faces faces =
        load_faces(cli.get("cascade", default_cascade), cli.has("cascade"), quiet);
    const std::string heads = cli.get("heads", "colour");
    if (heads != "colour" && heads != "silhouette")
      cli.fail("option --heads must be colour or silhouette, not '" + heads + "'");
    const std::string overlay = cli.get("overlay", "");
    if (!overlay.empty()) fs::create_directories(overlay);

    const auto files = input_files(input);
    io::atomic_output out_file(output, {input});  // whole or not at all; not inside --input
    std::ostream& out = out_file.stream();
    out << "image,person,rank,joint,u,v,score\n" << std::fixed << std::setprecision(2);
    const image_pose_estimator<cascade_faces, detect::colour_head_finder, learned_colour_costs>
        by_colour(o, faces, costs);
    const image_pose_estimator<cascade_faces, detect::silhouette_head_finder, learned_colour_costs>
        by_silhouette(o, faces, costs);
    std::size_t people = 0;
    const io::progress_bar progress(files.size(), quiet);
    for (std::size_t f = 0; f < files.size(); ++f) {
      const image<rgb8> img = io::read_image_file(files[f].string());
      const image_pose_result r =
          heads == "colour" ? by_colour.estimate(img) : by_silhouette.estimate(img);
      const std::string stem = files[f].stem().string();
      for (std::size_t p = 0; p < r.people.size(); ++p) {
        ++people;
        const auto& person = r.people[p];
        for (std::size_t k = 0; k < person.candidates.size(); ++k) {
          const auto& c = person.candidates[k];
          auto row = [&](std::string_view name, const point2d& q) {
            out << stem << ',' << p + 1 << ',' << k + 1 << ',' << name << ',' << q.x() << ','
                << q.y() << ',' << std::setprecision(4) << c.score << std::setprecision(2) << '\n';
          };
          for (joint j : all_joints) row(name_of(j), c.joints[index_of(j)]);
          row("wrist_l", c.wrist_l);
          row("wrist_r", c.wrist_r);
        }
      }
      if (!overlay.empty())
        draw_overlay(img, r, static_cast<std::size_t>(std::min<index_t>(o.top_m, 3)),
                     (fs::path(overlay) / (stem + ".png")).string());
      progress.update(f + 1);
    }
    progress.finish();
    out_file.commit();  // every write and the close checked, then renamed over --output
    if (!quiet)
      std::cerr << "estimate_image: " << files.size() << " image(s), " << people
                << " person(s); wrote " << output << "\n";
  } catch (const std::exception& e) {
    std::cerr << "estimate_image: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
