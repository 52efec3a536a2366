// A soak of the range tracker: tracks a sequence's frames over and over (10,000 frames by
// default) and samples the resident set size (RSS, /proc/self/statm) every --every frames.
// Once warmed up (--warm-up frames), the RSS must stay within --tolerance-kb of its value
// at the end of the warm-up: a leak or a cache growing without bound fails the run.
//   soak_range_tracker --input SEQ_DIR [--frames 10000] [--every 500] [--warm-up 1000]
//                      [--tolerance-kb 1024] [--iterations-scale S] [--quiet]
// Prints "frame rss_kb" rows, then the largest change after the warm-up; exits 1 when it
// exceeds the tolerance. Not a test (minutes of CPU): docs/reliability.md has the figures.
#include <articulate/estimators/range_tracker.hpp>

#include "common/cli.hpp"
#include "common/pnm.hpp"
#include "common/sequence_io.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <vector>

using namespace articulate;

namespace {

long long rss_kb() {
  std::ifstream statm("/proc/self/statm");
  long long pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * static_cast<long long>(::sysconf(_SC_PAGESIZE)) / 1024;
}

}  // namespace

int main(int argc, char** argv) try {
  const io::command_line cli(argc, argv,
                             {io::flag("help"),
                              {"input"},
                              {"frames"},
                              {"every"},
                              {"warm-up"},
                              {"tolerance-kb"},
                              {"iterations-scale"},
                              io::flag("quiet")});
  if (cli.has("help") || argc == 1) {
    std::cout
        << "usage: soak_range_tracker --input SEQ_DIR [--frames N] [--every N] [--warm-up N]\n"
           "                          [--tolerance-kb KB] [--iterations-scale S] [--quiet]\n"
           "Tracks SEQ_DIR's depth frames in a loop (default 10000 frames), sampling the\n"
           "resident set size every N frames (default 500); fails when it moves by more\n"
           "than KB (default 1024) after the warm-up (default 1000 frames).\n";
    return argc == 1 ? 2 : 0;
  }
  const std::string input = cli.require("input");
  const long long frames = cli.get_int("frames", 10000, 1, 100000000);
  const long long every = cli.get_int("every", 500, 1, 100000000);
  const long long warm_up = cli.get_int("warm-up", 1000, 0, 100000000);
  const long long tolerance = cli.get_int("tolerance-kb", 1024, 0, 100000000);
  const bool quiet = cli.has("quiet");
  const pinhole_camera camera = io::read_camera(input + "/camera.txt");
  const int count = io::count_frames(input, "depth", ".pgm");
  if (count == 0) throw std::runtime_error("no frames in '" + input + "/depth'");
  std::vector<image<std::uint16_t>> depth;
  for (int f = 0; f < count; ++f)
    depth.push_back(io::read_pgm(io::frame_path(input, "depth", f, ".pgm")));
  range_tracker_options options;
  options.iteration_scale = cli.get_double("iterations-scale", options.iteration_scale);
  range_tracker<> tracker(camera, options);
  long long reference = -1, worst = 0, tracked = 0;
  std::cout << "frame rss_kb\n";
  for (long long f = 0; f < frames; ++f) {
    // Loop forwards then backwards so the motion stays continuous at the seams.
    const long long period = count > 1 ? 2 * (count - 1) : 1;
    const long long k = f % period;
    const auto index = static_cast<std::size_t>(k < count ? k : period - k);
    const range_frame_result r = tracker.track(image_view<const std::uint16_t>(depth[index]));
    if (r.status == range_status::tracking) ++tracked;
    if ((f + 1) % every == 0 || f + 1 == warm_up) {
      const long long rss = rss_kb();
      if (f + 1 == warm_up) reference = rss;
      if ((f + 1) % every == 0) std::cout << f + 1 << ' ' << rss << std::endl;
      if (reference >= 0 && f + 1 > warm_up) worst = std::max(worst, std::llabs(rss - reference));
      if (!quiet)
        std::cerr << "\rsoak: frame " << f + 1 << " of " << frames << ", rss " << rss << " kB   ";
    }
  }
  if (!quiet) std::cerr << '\n';
  if (reference < 0) reference = rss_kb();
  std::cout << "tracked " << tracked << " of " << frames << " frames; rss after the warm-up "
            << reference << " kB, largest change after it " << worst << " kB (tolerance "
            << tolerance << " kB)\n";
  return worst > tolerance ? 1 : 0;
} catch (const std::exception& e) {
  std::cerr << "soak_range_tracker: " << e.what() << '\n';
  return 1;
}
