// A one-line progress bar on stderr for the example programs' long runs: `[####....] 12/40`
// followed by an optional rate ("94 fps", "7.3 ms/frame"). The line is redrawn in place with a
// carriage return; `finish()` ends it with a newline. Nothing is written when `quiet` is set,
// so programs call it unconditionally.
#pragma once

#include <algorithm>
#include <cstddef>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>

namespace articulate::io {

class progress_bar {
 public:
  // total: the number of steps of the run (0 draws a full bar); quiet: draw nothing.
  explicit progress_bar(std::size_t total, bool quiet = false) : total_(total), quiet_(quiet) {}

  // Redraws the bar after `done` steps. `rate` and `unit` form the suffix ("fps",
  // "ms/frame"); an empty unit draws no rate.
  void update(std::size_t done, double rate = 0.0, const std::string& unit = "") const {
    if (quiet_) return;
    constexpr std::size_t width = 30;
    const std::size_t filled = total_ > 0 ? std::min(width, done * width / total_) : width;
    // The rate is formatted in a local stream so that std::cerr's format (precision, fixed)
    // stays as the program set it.
    std::ostringstream line;
    line << "\r[" << std::string(filled, '#') << std::string(width - filled, '.') << "] " << done
         << "/" << total_;
    if (!unit.empty())
      line << "  " << std::fixed << std::setprecision(unit == "fps" ? 0 : 1) << rate << " " << unit;
    line << "   ";
    std::cerr << line.str() << std::flush;
  }

  // Ends the bar's line.
  void finish() const {
    if (!quiet_) std::cerr << "\n";
  }

 private:
  std::size_t total_;
  bool quiet_;
};

}  // namespace articulate::io
