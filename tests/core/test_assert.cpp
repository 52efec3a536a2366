// ARTICULATE_ASSERT enabled (as in Debug and the sanitizer presets), whatever this build's
// NDEBUG: a condition that holds passes and is evaluated exactly once. That a failing one
// aborts with file, line, condition and message is checked by the core_assert_abort test
// (tests/core/assert_abort/), since doctest cannot survive an abort.
#ifndef ARTICULATE_ENABLE_ASSERTS
#define ARTICULATE_ENABLE_ASSERTS 1
#endif
#include <articulate/core/assert.hpp>

#include <doctest/doctest.h>

namespace {

constexpr int checked_half(int n) {
  ARTICULATE_ASSERT(n % 2 == 0, "checked_half needs an even number");
  return n / 2;
}

}  // namespace

TEST_CASE("ARTICULATE_ASSERT enabled: a condition that holds is evaluated once and passes") {
  static_assert(ARTICULATE_ASSERTS_ENABLED == 1);
  int evaluations = 0;
  ARTICULATE_ASSERT(++evaluations == 1, "evaluated once");
  CHECK(evaluations == 1);
  static_assert(checked_half(8) == 4);  // usable in constant expressions
  CHECK(checked_half(6) == 3);
}

namespace {
void quiet_handler(const char*, const char*, const char*, int) noexcept {}
}  // namespace

TEST_CASE("set_assertion_handler installs a handler and returns the previous one") {
  const articulate::assertion_handler before = articulate::set_assertion_handler(quiet_handler);
  const bool none_before = before == nullptr;
  CHECK(none_before);
  const bool returned_ours = articulate::set_assertion_handler(before) == &quiet_handler;
  CHECK(returned_ours);
  const bool none_left = articulate::set_assertion_handler(nullptr) == nullptr;
  CHECK(none_left);
}
