// Fuzz harness: the OpenCV Haar cascade reader (examples/common/cascade_xml.hpp). Any input
// gives a cascade that validate_cascade accepts, or std::runtime_error naming the file; an
// accepted cascade builds a detector that classifies a window and scans a small image
// without a crash or a sanitizer report.
#include <articulate/detect/haar_cascade_detector.hpp>

#include "common/cascade_xml.hpp"

#include "fuzz_support.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <stdexcept>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = articulate::fuzz::input_file(data, size, ".xml");
  try {
    const articulate::haar_cascade c = articulate::io::read_cascade_xml(path);
    const int ww = c.window_width, wh = c.window_height;
    if (ww < 3 || wh < 3) __builtin_trap();  // validated: the window is at least 3x3
    if (ww > 64 || wh > 64) return 0;        // keep the scan cheap
    const articulate::haar_cascade_detector detector(c);
    articulate::image<std::uint8_t> img(wh + 7, ww + 5);
    for (articulate::index_t i = 0; i < img.size(); ++i)
      img.data()[i] =
          static_cast<std::uint8_t>(size > 0 ? data[static_cast<std::size_t>(i) % size] : 0);
    const articulate::image_view<const std::uint8_t> view(img);
    // 1 accepted; -k rejected by stage k (0 the first), -1 also for a flat window.
    const int verdict = detector.classify_window(view, 0, 0);
    const int stages = static_cast<int>(c.stages.size());
    if (verdict > 1 || verdict < -std::max(1, stages - 1)) __builtin_trap();
    (void)detector.detect(view);
  } catch (const std::runtime_error&) {
  }
  return 0;
}
