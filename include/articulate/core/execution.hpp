#pragma once
// Execution policies: how independent work items (particles, chains, frames) are run.
//
// A policy offers for_each_index(n, f), calling f(i) once for every i in [0, n).
// Work items must not depend on each other or on the order they run in; each writes
// its own output slot and draws from its own random stream (make_stream), which is
// why results do not depend on the number of threads.

#include <articulate/core/assert.hpp>
#include <articulate/core/error.hpp>

#include <algorithm>
#include <atomic>
#include <concepts>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace articulate {

/// Runs the items one after another on the calling thread (the default everywhere).
struct sequential_execution {
  [[nodiscard]] static constexpr unsigned concurrency() noexcept { return 1; }
  template <class F>
  void for_each_index(std::size_t n, F&& f) const {
    for (std::size_t i = 0; i < n; ++i) f(i);
  }
};

/// Runs the items on `threads` std::threads (the caller's thread is one of them).
/// Items are handed out dynamically; the first exception thrown is rethrown.
struct thread_execution {
  unsigned threads = 2;  ///< threads in all, the caller's included: default 2, range [1, inf)

  explicit thread_execution(unsigned thread_count = 2) : threads(thread_count) {
    require(thread_count >= 1, "articulate::thread_execution", "threads", "must be >= 1",
            thread_count);
  }
  [[nodiscard]] unsigned concurrency() const noexcept { return threads; }

  template <class F>
  void for_each_index(std::size_t n, F&& f) const {
    const std::size_t workers = std::min<std::size_t>(threads, n);
    if (workers <= 1) {
      for (std::size_t i = 0; i < n; ++i) f(i);
      return;
    }
    std::atomic<std::size_t> next{0};
    std::exception_ptr error;
    std::mutex error_mutex;
    auto work = [&] {
      for (;;) {
        const std::size_t i = next.fetch_add(1, std::memory_order_relaxed);
        if (i >= n) return;
        try {
          f(i);
        } catch (...) {
          const std::lock_guard lock(error_mutex);
          if (!error) error = std::current_exception();
          next.store(n, std::memory_order_relaxed);  // stop handing out work
        }
      }
    };
    std::vector<std::thread> pool;
    pool.reserve(workers - 1);
    for (std::size_t t = 1; t < workers; ++t) pool.emplace_back(work);
    work();
    for (auto& th : pool) th.join();
    if (error) std::rethrow_exception(error);
    ARTICULATE_ASSERT(next.load(std::memory_order_relaxed) >= n,
                      "thread_execution: every item must have been handed out");
  }
};

/// What an execution policy must offer.
template <class P>
concept execution_policy = requires(const P& p, void (*f)(std::size_t)) {
  { p.concurrency() } -> std::convertible_to<unsigned>;
  p.for_each_index(std::size_t{1}, f);
};

static_assert(execution_policy<sequential_execution>);
static_assert(execution_policy<thread_execution>);

}  // namespace articulate
