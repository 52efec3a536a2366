// The progress bar of examples/common/progress.hpp: what it draws, that `quiet` draws
// nothing, and that it leaves std::cerr's number format as the program set it.
#include "common/progress.hpp"

#include "test_support.hpp"

#include <iostream>
#include <sstream>
#include <string>

namespace {

// Captures what std::cerr receives while alive.
struct cerr_capture {
  std::ostringstream text;
  std::streambuf* saved = std::cerr.rdbuf(text.rdbuf());
  ~cerr_capture() { std::cerr.rdbuf(saved); }
};

}  // namespace

TEST_CASE("progress_bar draws done/total with its rate and ends the line on finish") {
  const cerr_capture capture;
  const articulate::io::progress_bar bar(4);
  bar.update(1, 93.6, "fps");
  bar.update(2, 7.25, "ms/frame");
  bar.update(4);
  bar.finish();
  const std::string out = capture.text.str();
  CHECK(out.find("\r[#######.......................] 1/4  94 fps") != std::string::npos);
  CHECK(out.find("] 2/4  7.2 ms/frame") != std::string::npos);  // 7.25 rounds to even
  CHECK(out.find("\r[##############################] 4/4   ") != std::string::npos);
  CHECK(out.back() == '\n');
}

TEST_CASE("progress_bar: quiet draws nothing, a zero total a full bar, done beyond total clamps") {
  {
    const cerr_capture capture;
    const articulate::io::progress_bar quiet(10, true);
    quiet.update(3, 50, "fps");
    quiet.finish();
    CHECK(capture.text.str().empty());
  }
  const cerr_capture capture;
  articulate::io::progress_bar(0).update(0);
  articulate::io::progress_bar(2).update(5);
  const std::string out = capture.text.str();
  CHECK(out.find("[##############################] 0/0") != std::string::npos);
  CHECK(out.find("[##############################] 5/2") != std::string::npos);
}

TEST_CASE("progress_bar leaves std::cerr's precision and float format unchanged") {
  const cerr_capture capture;
  const std::streamsize precision = std::cerr.precision();
  const std::ios_base::fmtflags flags = std::cerr.flags();
  articulate::io::progress_bar(3).update(1, 120.4, "fps");
  CHECK(std::cerr.precision() == precision);
  CHECK(std::cerr.flags() == flags);
  std::cerr << 12.345;
  CHECK(capture.text.str().find("12.345") != std::string::npos);
}
