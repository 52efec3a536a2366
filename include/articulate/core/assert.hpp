#pragma once
// ARTICULATE_ASSERT(condition, message): a check of the library's own invariants, for
// programming errors only (see core/error.hpp for the other two kinds of failure).
//
// Enabled when ARTICULATE_ENABLE_ASSERTS is defined, and by default whenever NDEBUG is
// not defined (Debug builds). A failed assert calls the handler installed with
// set_assertion_handler (none by default) with the condition, the message, the file and
// the line, then std::abort: the library writes nothing itself, a host reports it the way
// it reports its own errors. Disabled, the macro evaluates nothing:
// the condition is only type-checked (inside sizeof) and the message is dropped.
//
// A bad argument from a caller is not a programming error of the library: public entry
// points check their arguments with require() and throw, in every build.

#include <cstdlib>

#if defined(ARTICULATE_ENABLE_ASSERTS) || !defined(NDEBUG)
#define ARTICULATE_ASSERTS_ENABLED 1
#else
#define ARTICULATE_ASSERTS_ENABLED 0
#endif

namespace articulate {

/// Called for a failed ARTICULATE_ASSERT, just before std::abort (it may also end the
/// process itself). Must not throw.
using assertion_handler = void (*)(const char* condition, const char* message, const char* file,
                                   int line) noexcept;

namespace detail {
inline assertion_handler& assertion_handler_slot() noexcept {
  static assertion_handler handler = nullptr;
  return handler;
}
}  // namespace detail

/// Installs `handler` (nullptr: none) and returns the previous one. Install it once, before
/// any thread runs library code: the slot is not synchronised.
inline assertion_handler set_assertion_handler(assertion_handler handler) noexcept {
  const assertion_handler previous = detail::assertion_handler_slot();
  detail::assertion_handler_slot() = handler;
  return previous;
}

namespace detail {
/// Reports a failed ARTICULATE_ASSERT to the installed handler and aborts.
[[noreturn]] inline void assert_failed(const char* condition, const char* message, const char* file,
                                       int line) noexcept {
  if (const assertion_handler handler = assertion_handler_slot())
    handler(condition, message, file, line);
  std::abort();
}
}  // namespace detail

}  // namespace articulate

#if ARTICULATE_ASSERTS_ENABLED
#define ARTICULATE_ASSERT(condition, message) \
  (static_cast<bool>(condition)               \
       ? static_cast<void>(0)                 \
       : ::articulate::detail::assert_failed(#condition, message, __FILE__, __LINE__))
#else
#define ARTICULATE_ASSERT(condition, message) static_cast<void>(sizeof(!(condition)))
#endif
