// A failing ARTICULATE_ASSERT calls the installed handler, then aborts: run without
// arguments, this program must die with the file, the line, the condition and the message
// on stderr, written by its own handler (check_abort.cmake). With
// an argument the condition holds and it exits 0. Enabled explicitly, so NDEBUG (Release)
// does not turn it off.
#ifndef ARTICULATE_ENABLE_ASSERTS
#define ARTICULATE_ENABLE_ASSERTS 1
#endif
#include <articulate/core/assert.hpp>

#include <cstdio>

namespace {
void print_failure(const char* condition, const char* message, const char* file,
                   int line) noexcept {
  std::fprintf(stderr, "%s:%d: articulate assertion failed: %s: %s\n", file, line, condition,
               message);
  std::fflush(stderr);
}
}  // namespace

int main(int argc, char**) {
  articulate::set_assertion_handler(print_failure);
  ARTICULATE_ASSERT(argc > 1, "the abort test's expected failure");
  std::puts("assert held");
  return 0;
}
