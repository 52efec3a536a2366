# cmake -DPROGRAM=<articulate_assert_abort> -DSOURCE=<its main.cpp> -P check_abort.cmake
# Without arguments PROGRAM must fail (abort) and print "<file>:<line>: articulate
# assertion failed: <condition>: <message>"; with one argument it must exit 0.
foreach(var PROGRAM SOURCE)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "check_abort.cmake: -D${var}=... is required")
  endif()
endforeach()

file(STRINGS ${SOURCE} lines)
set(line_number 0)
set(assert_line 0)
foreach(line IN LISTS lines)
  math(EXPR line_number "${line_number} + 1")
  if(line MATCHES "^  ARTICULATE_ASSERT\\(argc > 1")
    set(assert_line ${line_number})
  endif()
endforeach()
if(assert_line EQUAL 0)
  message(FATAL_ERROR "no ARTICULATE_ASSERT(argc > 1, ...) line in ${SOURCE}")
endif()

execute_process(COMMAND ${PROGRAM} RESULT_VARIABLE result ERROR_VARIABLE err
                OUTPUT_VARIABLE out)
if(result EQUAL 0)
  message(FATAL_ERROR "expected an abort, the program exited 0; stdout: ${out}")
endif()
set(expected "main.cpp:${assert_line}: articulate assertion failed: argc > 1: "
             "the abort test's expected failure")
string(CONCAT expected ${expected})
string(FIND "${err}" "${expected}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "stderr lacks \"${expected}\"; got: ${err}")
endif()
message(STATUS "aborted as expected (${result}): ${err}")

execute_process(COMMAND ${PROGRAM} holds RESULT_VARIABLE result ERROR_VARIABLE err)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "with its condition true the program failed (${result}): ${err}")
endif()
