#pragma once
// How the library fails. Three kinds of failure, kept apart:
//  - a bad argument at a public entry point (empty image, mismatched sizes, M = 0, NaN
//    parameter) throws articulate::invalid_argument, in every build, whose message names
//    the function, the parameter, the requirement and the offending value (this header:
//    require, require_finite, require_positive, throw_invalid_argument);
//  - a programming error inside the library (a broken internal invariant) is an
//    ARTICULATE_ASSERT (core/assert.hpp): it prints where and what, then aborts, and is
//    checked only when ARTICULATE_ENABLE_ASSERTS is defined or NDEBUG is not, so
//    Release builds pay nothing for it;
//  - a numerical outcome (nothing survived pruning, no pose found) is a status in the
//    returned *_result, never an exception and never an abort.
// Hot loops check nothing: arguments are validated once, at entry.

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>

namespace articulate {

/// Thrown for a bad argument at a public entry point. Derives from
/// std::invalid_argument so callers can catch either.
class invalid_argument : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

namespace detail {

template <class Value>
std::string describe_value(const Value& value) {
  std::ostringstream out;
  if constexpr (std::is_same_v<Value, bool>) {
    out << (value ? "true" : "false");
  } else if constexpr (std::is_arithmetic_v<Value> && sizeof(Value) == 1) {
    out << static_cast<int>(value);  // a uint8_t is a number, not a character
  } else {
    out << value;
  }
  return out.str();
}

}  // namespace detail

/// Throws articulate::invalid_argument with the message
/// "<where>: parameter '<parameter>' <requirement> (got <value>)".
template <class Value>
[[noreturn]] void throw_invalid_argument(std::string_view where, std::string_view parameter,
                                         std::string_view requirement, const Value& value) {
  std::string message;
  message.append(where).append(": parameter '").append(parameter).append("' ");
  message.append(requirement).append(" (got ").append(detail::describe_value(value)).append(")");
  throw invalid_argument(message);
}

/// Throws unless `ok`; see throw_invalid_argument for the message. `value` may be a
/// callable returning the value's description: it is then called only on failure, so a
/// check in a per-evaluation path costs no string formatting.
template <class Value>
void require(bool ok, std::string_view where, std::string_view parameter,
             std::string_view requirement, const Value& value) {
  if (ok) [[likely]]
    return;
  if constexpr (std::is_invocable_v<const Value&>)
    throw_invalid_argument(where, parameter, requirement, value());
  else
    throw_invalid_argument(where, parameter, requirement, value);
}

/// Throws unless `value` is a finite number (not NaN, not infinite).
template <class Real>
void require_finite(Real value, std::string_view where, std::string_view parameter) {
  static_assert(std::is_floating_point_v<Real>);
  require(std::isfinite(value), where, parameter, "must be finite", value);
}

/// Throws unless `value` is finite and > 0 (lengths, widths, sigmas, thresholds).
template <class Real>
void require_positive(Real value, std::string_view where, std::string_view parameter) {
  static_assert(std::is_floating_point_v<Real>);
  require(std::isfinite(value) && value > 0, where, parameter, "must be finite and > 0", value);
}

}  // namespace articulate
