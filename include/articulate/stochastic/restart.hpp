#pragma once
// APF initialisation and re-initialisation (thesis sec. 6.3.3): the first frame starts
// from a set of predefined postures (200 in the thesis), later frames from the previous
// frame's particles, and every `period` frames (10 in the thesis) the filter is forced
// back to the predefined postures so that it recovers from tracking failures.

#include <articulate/core/error.hpp>
#include <articulate/core/random.hpp>
#include <articulate/stochastic/state.hpp>

#include <cstddef>
#include <numeric>
#include <span>
#include <utility>
#include <vector>

namespace articulate {

struct apf_restart_options {
  /// Restart from the predefined postures every `period` frames: frames, default 10
  /// (sec. 6.3.3), range >= 1 (initial_particles() throws for 0; is_restart_frame()
  /// then restarts on frame 0 only). Bounds how long a tracking failure can last.
  std::size_t period = 10;
};

/// True when frame `frame` (0-based) restarts from the predefined postures.
[[nodiscard]] constexpr bool is_restart_frame(std::size_t frame,
                                              const apf_restart_options& options) noexcept {
  return options.period == 0 ? frame == 0 : frame % options.period == 0;
}

/// The initial particle set for frame `frame`: `count` particles drawn from `predefined`
/// on restart frames (or when `previous` is empty), otherwise the previous frame's set.
/// From the predefined set, every posture is used once while count allows (the rest are
/// uniform draws); fewer than all are drawn without replacement. A previous set of a
/// different size is resampled uniformly. Throws for an empty `predefined`, count == 0
/// or options.period == 0.
template <stochastic_state State, bit_engine Engine>
[[nodiscard]] std::vector<State> initial_particles(std::size_t frame,
                                                   std::span<const State> previous,
                                                   std::span<const State> predefined,
                                                   std::size_t count, Engine& engine,
                                                   const apf_restart_options& options = {}) {
  constexpr const char* where = "articulate::initial_particles";
  require(!predefined.empty(), where, "predefined", "must not be empty", predefined.size());
  require(count >= 1, where, "count", "must be >= 1", count);
  require(options.period >= 1, where, "options.period", "must be >= 1", options.period);
  std::vector<State> out;
  out.reserve(count);
  if (!is_restart_frame(frame, options) && !previous.empty()) {
    if (previous.size() == count) return {previous.begin(), previous.end()};
    for (std::size_t k = 0; k < count; ++k)
      out.push_back(previous[uniform_index(engine, previous.size())]);
    return out;
  }
  const std::size_t m = predefined.size();
  if (count >= m) {
    out.assign(predefined.begin(), predefined.end());
    while (out.size() < count) out.push_back(predefined[uniform_index(engine, m)]);
    return out;
  }
  std::vector<std::size_t> order(m);
  std::iota(order.begin(), order.end(), std::size_t{0});
  for (std::size_t k = 0; k < count; ++k) {  // partial Fisher-Yates
    const std::size_t j = k + static_cast<std::size_t>(uniform_index(engine, m - k));
    std::swap(order[k], order[j]);
    out.push_back(predefined[order[k]]);
  }
  return out;
}

}  // namespace articulate
