#pragma once
// Shared helpers for the tests.
#include <doctest/doctest.h>

#include <string>

// Checks that `expr` throws articulate::invalid_argument whose message names `param`.
#define CHECK_THROWS_NAMING(expr, param)                                             \
  do {                                                                               \
    bool threw_ = false;                                                             \
    try {                                                                            \
      (void)(expr);                                                                  \
    } catch (const articulate::invalid_argument& e_) {                               \
      threw_ = true;                                                                 \
      const std::string message_ = e_.what();                                        \
      INFO("message: ", message_);                                                   \
      CHECK(message_.find(std::string("'") + (param) + "'") != std::string::npos);   \
    }                                                                                \
    CHECK_MESSAGE(threw_, "expected articulate::invalid_argument naming ", (param)); \
  } while (false)
