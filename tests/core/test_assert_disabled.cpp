// ARTICULATE_ASSERT disabled (NDEBUG defined, ARTICULATE_ENABLE_ASSERTS not): the macro
// compiles away to nothing. The condition is not evaluated, so a failing one does not
// abort and its side effects do not happen; it is still type-checked.
#undef ARTICULATE_ENABLE_ASSERTS
#ifndef NDEBUG
#define NDEBUG 1
#endif
#include <articulate/core/assert.hpp>

#include <doctest/doctest.h>

#include <type_traits>

TEST_CASE("ARTICULATE_ASSERT disabled: nothing is evaluated, a false condition is ignored") {
  static_assert(ARTICULATE_ASSERTS_ENABLED == 0);
  int evaluations = 0;
  ARTICULATE_ASSERT(++evaluations == 100, "never evaluated");
  ARTICULATE_ASSERT(false, "ignored when disabled");
  CHECK(evaluations == 0);
  static_assert(std::is_void_v<decltype(ARTICULATE_ASSERT(false, "a void expression"))>);
}
