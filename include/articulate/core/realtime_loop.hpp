#pragma once
// A pipelined real-time loop (sec. 3.3.1's pipelined system as a reusable piece): the
// acquisition side (a driver's callback thread) fills frames into a bounded queue, a
// worker thread processes them, and every result carries its frame's timestamp and
// latency. No I/O: the frames are whatever the host fills in.
//
//   realtime_loop<image<std::uint16_t>, range_frame_result> loop(
//       {.mode = realtime_mode::real_time, .queue_capacity = 1},
//       [&](const image<std::uint16_t>& mm, const frame_stamp&) {   // worker thread
//         return tracker.track(image_view<const std::uint16_t>(mm));
//       },
//       [&](realtime_result<range_frame_result>&& r) { ... });        // worker thread
//   // in the driver's callback (one acquisition thread):
//   loop.push([&](image<std::uint16_t>& slot) { convert(raw, slot); });
//   ...
//   loop.stop();   // or drain(): process what is queued first
//
// Frames live in queue_capacity + 2 slots owned by the loop (one being filled, up to
// queue_capacity queued, one being processed): push() hands the fill function a slot that
// is neither queued nor being processed, so a slot's buffer (an image resized once) is
// reused frame after frame with no allocation and no copy between acquisition and worker.
//
// Modes (realtime_options::mode):
//  - real_time: push() never waits for the worker; when the queue is full the oldest
//    queued frame is dropped (counted in realtime_stats::dropped) and the new one queued:
//    the newest frame wins, so the worker falls behind by at most queue_capacity frames;
//  - deterministic: push() waits while the queue is full, so no frame is dropped and the
//    worker sees every frame in order (tests, offline replays); the producer is slowed to
//    the worker's pace instead.
// The worker takes queued frames oldest first. Sequence numbers count pushed frames from
// 0; a processed frame's number is never processed again.
//
// Shutdown: stop() returns once the frame being processed (if any) is done; queued frames
// are discarded (realtime_stats::discarded), later push() calls return false, and a push()
// blocked in deterministic mode returns false at once. drain() first waits until every
// queued frame is processed (wait_idle(timeout): the same wait, bounded). An exception from the
// process or sink function stops the loop and is rethrown by stop() / drain() (once).
//
// Thread safety: push() from one acquisition thread at a time (another thread may call
// stop(), stats(), pushed_frames()); the process and sink functions run on the worker
// thread only.

#include <articulate/core/error.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace articulate {

/// How a full queue is handled (see the header comment).
enum class realtime_mode {
  real_time,     ///< drop the oldest queued frame: the newest wins (default)
  deterministic  ///< push() waits for room: no frame is dropped
};

struct realtime_options {
  realtime_mode mode = realtime_mode::real_time;

  /// Frames that may wait for the worker. 1 (default): the worker always gets the newest
  /// frame, the lowest latency; 2: one more frame of slack for a worker whose time per
  /// frame varies, at up to one frame more latency. Range [1, 2].
  std::size_t queue_capacity = 1;

  /// Throws articulate::invalid_argument naming the field.
  void validate(const char* where = "articulate::realtime_options") const {
    require(mode == realtime_mode::real_time || mode == realtime_mode::deterministic, where, "mode",
            "must be real_time or deterministic", static_cast<int>(mode));
    require(queue_capacity >= 1 && queue_capacity <= 2, where, "queue_capacity", "must be 1 or 2",
            queue_capacity);
  }
};

/// What the worker is told about the frame it processes.
struct frame_stamp {
  std::uint64_t sequence = 0;                       ///< 0, 1, ... in push order
  std::chrono::steady_clock::time_point timestamp;  ///< when it was acquired (push()'s argument)
};

/// A processed frame's result.
template <class Result>
struct realtime_result {
  frame_stamp stamp;
  /// From the frame's timestamp to the end of processing: acquisition-to-result latency,
  /// the queue wait included. Milliseconds, >= 0 for timestamps not in the future.
  double latency_ms = 0;
  double processing_ms = 0;  ///< the process function's own time, milliseconds, >= 0
  Result value;
};

/// Latency distribution by nearest rank: the q-quantile of n sorted values is the
/// ceil(q * n)-th (1-based). Milliseconds; all 0 for no values.
struct latency_summary {
  std::size_t count = 0;
  double median_ms = 0;  ///< q = 0.5
  double p95_ms = 0;     ///< q = 0.95
  double max_ms = 0;
  double mean_ms = 0;
};

/// The nearest-rank summary of `values` (milliseconds; any order; NaN not allowed:
/// throws articulate::invalid_argument naming "values").
inline latency_summary summarise_latencies(std::vector<double> values) {
  latency_summary s;
  s.count = values.size();
  if (values.empty()) return s;
  double sum = 0;
  for (const double v : values) {
    require(!std::isnan(v), "articulate::summarise_latencies", "values", "must not hold NaN", v);
    sum += v;
  }
  std::sort(values.begin(), values.end());
  const auto rank = [&](double q) {
    const auto k = static_cast<std::size_t>(std::ceil(q * static_cast<double>(values.size())));
    return values[std::clamp<std::size_t>(k, 1, values.size()) - 1];
  };
  s.median_ms = rank(0.5);
  s.p95_ms = rank(0.95);
  s.max_ms = values.back();
  s.mean_ms = sum / static_cast<double>(values.size());
  return s;
}

/// Counts since the loop started. After stop(): pushed == processed + dropped + discarded
/// (+ 1 when a process or sink function threw on a frame, counted in `failed`).
struct realtime_stats {
  std::uint64_t pushed = 0;     ///< frames push() accepted
  std::uint64_t processed = 0;  ///< frames whose result reached the sink
  std::uint64_t dropped = 0;    ///< real_time: queued frames replaced by newer ones
  std::uint64_t discarded = 0;  ///< frames still queued when stop() was called
  std::uint64_t failed = 0;     ///< frames whose process or sink function threw (0 or 1)
  latency_summary latency;      ///< over every processed frame
  latency_summary processing;   ///< the process function's time, over every processed frame
  /// Processed frames per second, from the first push to the last result; 0 before two
  /// results.
  double processed_fps = 0;
};

template <class Frame, class Result>
class realtime_loop {
 public:
  using clock = std::chrono::steady_clock;
  using process_function = std::function<Result(const Frame&, const frame_stamp&)>;
  using sink_function = std::function<void(realtime_result<Result>&&)>;

  /// Starts the worker. `process` turns a frame into a result, `sink` receives each result
  /// (both on the worker thread; neither may be empty: throws articulate::invalid_argument
  /// naming it). `options` is validated.
  realtime_loop(const realtime_options& options, process_function process, sink_function sink)
      : options_(options), process_(std::move(process)), sink_(std::move(sink)) {
    options_.validate("articulate::realtime_loop");
    require(static_cast<bool>(process_), "articulate::realtime_loop", "process",
            "must not be empty", "empty");
    require(static_cast<bool>(sink_), "articulate::realtime_loop", "sink", "must not be empty",
            "empty");
    slots_.resize(options_.queue_capacity + 2);
    for (std::size_t i = 0; i < slots_.size(); ++i) free_.push_back(i);
    worker_ = std::thread([this] { work(); });
  }

  realtime_loop(const realtime_loop&) = delete;
  realtime_loop& operator=(const realtime_loop&) = delete;

  /// Stops (as stop(), an exception being swallowed).
  ~realtime_loop() {
    try {
      stop();
    } catch (...) {  // NOLINT(bugprone-empty-catch): a destructor must not throw
    }
  }

  /// Offers a frame acquired at `timestamp`: `fill(Frame&)` writes it into a free slot (on
  /// the calling thread, outside the loop's lock), then it is queued as described in the
  /// header comment. Returns false (the frame not queued) once the loop is stopping or has
  /// failed; an exception from `fill` propagates and queues nothing.
  template <class Fill>
  bool push(Fill&& fill, clock::time_point timestamp = clock::now()) {
    std::size_t slot = 0;
    {
      std::unique_lock lock(mutex_);
      changed_.wait(lock, [&] {
        return stopping_ || (!free_.empty() && (options_.mode == realtime_mode::real_time ||
                                                queue_.size() < options_.queue_capacity));
      });
      if (stopping_) return false;
      slot = free_.back();
      free_.pop_back();
    }
    try {
      fill(slots_[slot]);
    } catch (...) {
      const std::lock_guard lock(mutex_);
      free_.push_back(slot);
      changed_.notify_all();
      throw;
    }
    {
      std::unique_lock lock(mutex_);
      if (options_.mode == realtime_mode::deterministic)
        changed_.wait(lock, [&] { return stopping_ || queue_.size() < options_.queue_capacity; });
      if (stopping_) {
        free_.push_back(slot);
        changed_.notify_all();
        return false;
      }
      if (queue_.size() >= options_.queue_capacity) {  // real_time: the newest wins
        free_.push_back(queue_.front().slot);
        queue_.pop_front();
        ++stats_.dropped;
      }
      if (stats_.pushed == 0) first_push_ = timestamp;
      queue_.push_back(queued{slot, frame_stamp{stats_.pushed++, timestamp}});
    }
    changed_.notify_all();
    return true;
  }

  /// Waits until every queued frame has been processed, then stops as stop().
  void drain() {
    {
      std::unique_lock lock(mutex_);
      changed_.wait(lock, [&] { return stopping_ || (queue_.empty() && !busy_); });
    }
    stop();
  }

  /// Waits at most `timeout` until no frame is queued or being processed; returns whether
  /// that is so (false also once the loop is stopping). A host that must stay responsive
  /// (to a signal, say) calls it in a loop, then stop(), instead of drain().
  template <class Rep, class Period>
  [[nodiscard]] bool wait_idle(std::chrono::duration<Rep, Period> timeout) {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] {
      return stopping_ || (queue_.empty() && !busy_);
    }) && !stopping_;
  }

  /// Stops: waits for the frame being processed, discards the queued ones, joins the
  /// worker; rethrows (once) an exception the process or sink function threw. Idempotent.
  void stop() {
    {
      const std::lock_guard lock(mutex_);
      if (!stopping_) {
        stopping_ = true;
        stats_.discarded += queue_.size();
        for (const queued& q : queue_) free_.push_back(q.slot);
        queue_.clear();
      }
    }
    changed_.notify_all();
    if (worker_.joinable()) worker_.join();
    std::exception_ptr failure;
    {
      const std::lock_guard lock(mutex_);
      failure = std::exchange(failure_, nullptr);
    }
    if (failure) std::rethrow_exception(failure);
  }

  /// Whether stop() was called or a function threw (push() then returns false).
  [[nodiscard]] bool stopping() const {
    const std::lock_guard lock(mutex_);
    return stopping_;
  }

  /// A snapshot of the counts and the latency distribution so far.
  [[nodiscard]] realtime_stats stats() const {
    const std::lock_guard lock(mutex_);
    realtime_stats s = stats_;
    s.latency = summarise_latencies(latencies_);
    s.processing = summarise_latencies(processing_);
    if (s.processed >= 2) {
      const double seconds = std::chrono::duration<double>(last_result_ - first_push_).count();
      s.processed_fps = seconds > 0 ? static_cast<double>(s.processed) / seconds : 0;
    }
    return s;
  }

  [[nodiscard]] const realtime_options& options() const noexcept { return options_; }

 private:
  struct queued {
    std::size_t slot;
    frame_stamp stamp;
  };

  void work() {
    for (;;) {
      queued next{};
      {
        std::unique_lock lock(mutex_);
        changed_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
        if (stopping_) return;
        next = queue_.front();
        queue_.pop_front();
        busy_ = true;
      }
      changed_.notify_all();  // room in the queue for a waiting deterministic push()
      try {
        const auto start = clock::now();
        realtime_result<Result> r{next.stamp, 0, 0, process_(slots_[next.slot], next.stamp)};
        const auto end = clock::now();
        r.processing_ms = std::chrono::duration<double, std::milli>(end - start).count();
        r.latency_ms =
            std::chrono::duration<double, std::milli>(end - next.stamp.timestamp).count();
        {
          const std::lock_guard lock(mutex_);
          free_.push_back(next.slot);  // the result no longer needs the frame
        }
        changed_.notify_all();
        const double latency = r.latency_ms, processing = r.processing_ms;
        sink_(std::move(r));
        const std::lock_guard lock(mutex_);
        ++stats_.processed;
        latencies_.push_back(latency);
        processing_.push_back(processing);
        last_result_ = clock::now();
        busy_ = false;
      } catch (...) {
        {
          const std::lock_guard lock(mutex_);
          if (std::find(free_.begin(), free_.end(), next.slot) == free_.end())
            free_.push_back(next.slot);
          failure_ = std::current_exception();
          ++stats_.failed;
          stopping_ = true;
          stats_.discarded += queue_.size();
          for (const queued& q : queue_) free_.push_back(q.slot);
          queue_.clear();
          busy_ = false;
        }
        changed_.notify_all();
        return;
      }
      changed_.notify_all();
    }
  }

  realtime_options options_;
  process_function process_;
  sink_function sink_;
  std::vector<Frame> slots_;

  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<std::size_t> free_;  // slots neither queued, being filled, nor being processed
  std::deque<queued> queue_;
  bool stopping_ = false, busy_ = false;
  std::exception_ptr failure_;
  realtime_stats stats_;
  std::vector<double> latencies_, processing_;  // every processed frame's, for the summaries
  clock::time_point first_push_{}, last_result_{};
  std::thread worker_;  // last: started once everything above is initialised
};

}  // namespace articulate
