#include <articulate/core/realtime_loop.hpp>

#include "test_support.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <future>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

using namespace articulate;
using namespace std::chrono_literals;

namespace {

// A frame: its number written into every element, so a frame overwritten while the worker
// reads it shows as mixed numbers.
struct test_frame {
  std::vector<std::uint64_t> values;
};

// Pushes frame `n` (every value n); returns push()'s answer.
template <class Loop>
bool push_numbered(Loop& loop, std::uint64_t n) {
  return loop.push([n](test_frame& f) { f.values.assign(64, n); });
}

// Checks the frame is uniform and returns its number.
std::uint64_t frame_number(const test_frame& f) {
  REQUIRE(!f.values.empty());
  for (const std::uint64_t v : f.values)
    if (v != f.values.front()) throw std::runtime_error("a frame changed while processed");
  return f.values.front();
}

// Records what the sink saw.
struct recorder {
  std::mutex mutex;
  std::vector<realtime_result<std::uint64_t>> results;
  void operator()(realtime_result<std::uint64_t>&& r) {
    const std::lock_guard lock(mutex);
    results.push_back(std::move(r));
  }
  std::vector<std::uint64_t> sequences() {
    const std::lock_guard lock(mutex);
    std::vector<std::uint64_t> out;
    for (const auto& r : results) out.push_back(r.stamp.sequence);
    return out;
  }
};

using loop_type = realtime_loop<test_frame, std::uint64_t>;

}  // namespace

TEST_CASE("realtime_options and realtime_loop reject bad arguments") {
  realtime_options o;
  CHECK_NOTHROW(o.validate());
  o.queue_capacity = 0;
  CHECK_THROWS_WITH_AS(o.validate(), doctest::Contains("queue_capacity"), invalid_argument);
  o.queue_capacity = 3;
  CHECK_THROWS_WITH_AS(o.validate(), doctest::Contains("queue_capacity"), invalid_argument);
  CHECK_THROWS_WITH_AS(loop_type(
                           o, [](const test_frame&, const frame_stamp&) { return 0u; },
                           [](realtime_result<std::uint64_t>&&) {}),
                       doctest::Contains("queue_capacity"), invalid_argument);
  o.queue_capacity = 1;
  o.mode = static_cast<realtime_mode>(7);
  CHECK_THROWS_WITH_AS(o.validate(), doctest::Contains("mode"), invalid_argument);
  o.mode = realtime_mode::real_time;
  CHECK_THROWS_WITH_AS(loop_type(o, nullptr, [](realtime_result<std::uint64_t>&&) {}),
                       doctest::Contains("process"), invalid_argument);
  CHECK_THROWS_WITH_AS(loop_type(
                           o, [](const test_frame&, const frame_stamp&) { return 0u; }, nullptr),
                       doctest::Contains("sink"), invalid_argument);
}

TEST_CASE("summarise_latencies is the nearest-rank quantile of the sorted values") {
  CHECK(summarise_latencies({}).count == 0);
  CHECK(summarise_latencies({}).p95_ms == 0);
  // 1..20 shuffled: median = 10th value, p95 = 19th (ceil(0.95 * 20) = 19).
  std::vector<double> v;
  for (int i = 0; i < 20; ++i) v.push_back((i * 7) % 20 + 1);  // 7 is prime to 20
  std::vector<double> sorted = v;
  std::sort(sorted.begin(), sorted.end());
  const latency_summary s = summarise_latencies(v);
  CHECK(s.count == 20);
  CHECK(s.median_ms == sorted[9]);
  CHECK(s.p95_ms == sorted[18]);
  CHECK(s.max_ms == 20);
  CHECK(s.mean_ms == doctest::Approx(10.5));
  const latency_summary one = summarise_latencies({7.5});
  CHECK(one.median_ms == 7.5);
  CHECK(one.p95_ms == 7.5);
  CHECK_THROWS_WITH_AS(summarise_latencies({1.0, std::nan("")}), doctest::Contains("values"),
                       invalid_argument);
}

TEST_CASE(
    "realtime_loop thread_execution: deterministic mode processes every frame once, in order") {
  for (const std::size_t capacity : {1u, 2u}) {
    recorder seen;
    loop_type loop(
        {realtime_mode::deterministic, capacity},
        [](const test_frame& f, const frame_stamp& s) {
          const std::uint64_t n = frame_number(f);
          if (n != s.sequence) throw std::runtime_error("stamp does not match frame");
          if (n % 7 == 0) std::this_thread::sleep_for(1ms);  // an uneven worker
          return n * 3;
        },
        std::ref(seen));
    const std::uint64_t frames = 120;
    for (std::uint64_t n = 0; n < frames; ++n) REQUIRE(push_numbered(loop, n));
    loop.drain();
    const realtime_stats s = loop.stats();
    CHECK(s.pushed == frames);
    CHECK(s.processed == frames);
    CHECK(s.dropped == 0);
    CHECK(s.discarded == 0);
    const auto order = seen.sequences();
    REQUIRE(order.size() == frames);
    for (std::uint64_t n = 0; n < frames; ++n) {
      CHECK(order[n] == n);
      CHECK(seen.results[n].value == 3 * n);
      CHECK(seen.results[n].latency_ms >= seen.results[n].processing_ms);
      CHECK(seen.results[n].processing_ms >= 0);
    }
    CHECK(s.latency.count == frames);
    CHECK(s.processing.count == frames);
    // Every frame's latency includes its processing, so every quantile does too.
    CHECK(s.latency.median_ms >= s.processing.median_ms);
    CHECK(s.latency.p95_ms >= s.processing.p95_ms);
    CHECK(s.latency.max_ms >= s.processing.max_ms);
    CHECK(!push_numbered(loop, frames));  // stopped
  }
}

TEST_CASE(
    "realtime_loop thread_execution: a slow consumer drops exactly the frames it missed, keeping "
    "the newest") {
  for (const std::size_t capacity : {1u, 2u}) {
    recorder seen;
    std::promise<void> started;
    std::promise<void> release;
    std::shared_future<void> released = release.get_future().share();
    loop_type loop(
        {realtime_mode::real_time, capacity},
        [&, first = true](const test_frame& f, const frame_stamp&) mutable {
          if (first) {  // hold the worker on frame 0 until the test lets it go
            first = false;
            started.set_value();
            released.wait();
          }
          return frame_number(f);
        },
        std::ref(seen));
    REQUIRE(push_numbered(loop, 0));
    started.get_future().wait();  // the worker holds frame 0; the queue is empty
    const std::uint64_t more = 9;
    for (std::uint64_t n = 1; n <= more; ++n) REQUIRE(push_numbered(loop, n));
    // Only the newest `capacity` frames wait: 1..9 minus those.
    CHECK(loop.stats().dropped == more - capacity);
    CHECK_FALSE(loop.wait_idle(5ms));  // the worker is held
    release.set_value();
    CHECK(loop.wait_idle(10s));
    CHECK(loop.stats().processed == capacity + 1);
    loop.drain();
    const realtime_stats s = loop.stats();
    std::vector<std::uint64_t> expected{0};
    for (std::uint64_t n = more - capacity + 1; n <= more; ++n) expected.push_back(n);
    CHECK(seen.sequences() == expected);
    for (const auto& r : seen.results) CHECK(r.value == r.stamp.sequence);
    CHECK(s.pushed == more + 1);
    CHECK(s.processed == expected.size());
    CHECK(s.dropped == more - capacity);
    CHECK(s.discarded == 0);
  }
}

TEST_CASE(
    "realtime_loop thread_execution: under a flood no frame is processed twice and the counts add "
    "up") {
  recorder seen;
  loop_type loop(
      {realtime_mode::real_time, 2},
      [](const test_frame& f, const frame_stamp& s) {
        // Reads the frame slowly: a producer writing into a slot the worker holds
        // would show as a mixed frame (and as a race under the thread sanitizer).
        std::uint64_t n = frame_number(f);
        std::this_thread::sleep_for(200us);
        if (frame_number(f) != n || n != s.sequence) throw std::runtime_error("frame changed");
        return n;
      },
      std::ref(seen));
  const std::uint64_t frames = 3000;
  for (std::uint64_t n = 0; n < frames; ++n) {
    REQUIRE(push_numbered(loop, n));
    if (n % 50 == 0) std::this_thread::sleep_for(300us);  // let some frames through
  }
  loop.stop();
  const realtime_stats s = loop.stats();
  const auto order = seen.sequences();
  CHECK(std::is_sorted(order.begin(), order.end()));
  CHECK(std::set<std::uint64_t>(order.begin(), order.end()).size() == order.size());
  CHECK(s.processed == order.size());
  CHECK(s.pushed == frames);
  CHECK(s.pushed == s.processed + s.dropped + s.discarded);
  CHECK(s.dropped > 0);
  CHECK(s.processed > 1);
  CHECK(s.failed == 0);
}

TEST_CASE(
    "realtime_loop thread_execution: stop() returns within 100 ms and unblocks a waiting "
    "producer") {
  for (const realtime_mode mode : {realtime_mode::real_time, realtime_mode::deterministic}) {
    recorder seen;
    std::atomic<bool> producing{true};
    auto loop = std::make_unique<loop_type>(
        realtime_options{mode, 1},
        [](const test_frame& f, const frame_stamp&) {
          std::this_thread::sleep_for(5ms);  // a consumer far slower than its producer
          return frame_number(f);
        },
        std::ref(seen));
    std::atomic<std::uint64_t> refused{0};
    std::thread producer([&] {
      for (std::uint64_t n = 0; producing; ++n)
        if (!push_numbered(*loop, n)) {
          ++refused;
          break;
        }
    });
    std::this_thread::sleep_for(30ms);
    const auto start = std::chrono::steady_clock::now();
    loop->stop();
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    // Every push after stop() is refused, so the producer ends by itself; give it time to
    // be scheduled on a loaded machine before the flag ends it anyway.
    const auto deadline = std::chrono::steady_clock::now() + 5s;
    while (refused == 0 && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(1ms);
    producing = false;
    producer.join();
    CHECK(ms < 100);
    CHECK(refused == 1);  // the producer's next push (or its blocked one) was refused
    const realtime_stats s = loop->stats();
    CHECK(s.pushed == s.processed + s.dropped + s.discarded);
    if (mode == realtime_mode::deterministic) CHECK(s.dropped == 0);
    loop.reset();  // the destructor after stop() is harmless
  }
}

TEST_CASE("realtime_loop thread_execution: a failing worker stops the loop and stop() rethrows") {
  recorder seen;
  loop_type loop(
      {realtime_mode::deterministic, 1},
      [](const test_frame& f, const frame_stamp&) -> std::uint64_t {
        if (frame_number(f) == 3) throw std::runtime_error("frame 3 is bad");
        return 0;
      },
      std::ref(seen));
  bool refused = false;
  for (std::uint64_t n = 0; n < 20 && !refused; ++n) refused = !push_numbered(loop, n);
  CHECK(refused);
  CHECK(loop.stopping());
  CHECK_THROWS_WITH_AS(loop.stop(), "frame 3 is bad", std::runtime_error);
  CHECK_NOTHROW(loop.stop());  // rethrown once
  const realtime_stats s = loop.stats();
  CHECK(s.processed == 3);
  CHECK(s.failed == 1);
  CHECK(s.pushed == s.processed + s.dropped + s.discarded + s.failed);
  // A fill function that throws queues nothing.
  loop_type other(
      {realtime_mode::real_time, 1},
      [](const test_frame& f, const frame_stamp&) { return frame_number(f); }, std::ref(seen));
  CHECK_THROWS_AS(other.push([](test_frame&) { throw std::runtime_error("driver"); }),
                  std::runtime_error);
  other.drain();
  CHECK(other.stats().pushed == 0);
}
