#pragma once
// ARTICULATE_ASSERT(condition, message): a check of the library's own invariants, for
// programming errors only (see core/error.hpp for the other two kinds of failure).
//
// Enabled when ARTICULATE_ENABLE_ASSERTS is defined, and by default whenever NDEBUG is
// not defined (Debug builds). A failed assert prints the file, the line, the condition
// and the message to stderr and calls std::abort. Disabled, the macro evaluates nothing:
// the condition is only type-checked (inside sizeof) and the message is dropped.
//
// A bad argument from a caller is not a programming error of the library: public entry
// points check their arguments with require() and throw, in every build.

#include <cstdio>
#include <cstdlib>

#if defined(ARTICULATE_ENABLE_ASSERTS) || !defined(NDEBUG)
#define ARTICULATE_ASSERTS_ENABLED 1
#else
#define ARTICULATE_ASSERTS_ENABLED 0
#endif

namespace articulate::detail {

/// Reports a failed ARTICULATE_ASSERT and aborts.
[[noreturn]] inline void assert_failed(const char* condition, const char* message, const char* file,
                                       int line) noexcept {
  std::fprintf(stderr, "%s:%d: articulate assertion failed: %s: %s\n", file, line, condition,
               message);
  std::fflush(stderr);
  std::abort();
}

}  // namespace articulate::detail

#if ARTICULATE_ASSERTS_ENABLED
#define ARTICULATE_ASSERT(condition, message) \
  (static_cast<bool>(condition)               \
       ? static_cast<void>(0)                 \
       : ::articulate::detail::assert_failed(#condition, message, __FILE__, __LINE__))
#else
#define ARTICULATE_ASSERT(condition, message) static_cast<void>(sizeof(!(condition)))
#endif
