# Four short programs in the spirit of Ceres's helloworld.cc, one per main entry point:
# each builds its input in memory, prints a short result and exits non-zero if it is
# wrong. ctest -L minimal runs them.
foreach(name IN ITEMS edt tree_search particle_filter range_tracker)
  set(target minimal_${name})
  add_executable(${target} ${name}.cpp)
  target_link_libraries(${target} PRIVATE articulate::articulate)
  target_compile_options(${target} PRIVATE ${ARTICULATE_WARNINGS})
  add_test(NAME ${target} COMMAND ${target})
  set_tests_properties(${target} PROPERTIES LABELS "minimal;examples")
endforeach()
