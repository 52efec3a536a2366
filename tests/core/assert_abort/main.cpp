// A failing ARTICULATE_ASSERT aborts: run without arguments, this program must die with
// the file, the line, the condition and the message on stderr (check_abort.cmake). With
// an argument the condition holds and it exits 0. Enabled explicitly, so NDEBUG (Release)
// does not turn it off.
#ifndef ARTICULATE_ENABLE_ASSERTS
#define ARTICULATE_ENABLE_ASSERTS 1
#endif
#include <articulate/core/assert.hpp>

#include <cstdio>

int main(int argc, char**) {
  ARTICULATE_ASSERT(argc > 1, "the abort test's expected failure");
  std::puts("assert held");
  return 0;
}
