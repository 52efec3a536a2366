# ARTICULATE_ASSERT's failure path (core/assert.hpp): a program that must abort, and a
# script checking that it died and what it printed. Added by the top-level CMakeLists.txt
# with the tests (the per-layer glob of tests/CMakeLists.txt does not look in here).
add_executable(articulate_assert_abort main.cpp)
target_link_libraries(articulate_assert_abort PRIVATE articulate::articulate)
target_compile_options(articulate_assert_abort PRIVATE ${ARTICULATE_WARNINGS})
add_test(NAME core_assert_abort
         COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:articulate_assert_abort>
                 -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/main.cpp
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_abort.cmake)
set_tests_properties(core_assert_abort PROPERTIES LABELS core)
