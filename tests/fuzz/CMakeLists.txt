# Fuzz harnesses (fuzz_<name>.cpp, each defining LLVMFuzzerTestOneInput) for the examples'
# readers and the range tracker. Every build replays the committed corpus
# (corpus/<name>/) through replay_main.cpp with the normal compiler: ctest -L fuzz.
# With ARTICULATE_FUZZ=ON and Clang (Debian's clang-16 and libfuzzer-16-dev) each harness
# also builds as a libFuzzer binary fuzz_<name> (-fsanitize=fuzzer,address,undefined,
# -fno-sanitize-recover=all):
#   cmake -S . -B build/fuzz -DCMAKE_CXX_COMPILER=clang++-16 -DARTICULATE_FUZZ=ON
#   build/fuzz/tests/fuzz/fuzz_pnm -max_total_time=600 tests/fuzz/corpus/pnm
option(ARTICULATE_FUZZ "Build the libFuzzer harnesses (Clang only)" OFF)
file(GLOB harnesses CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
# The cascade reader parses XML with pugixml (Debian's libpugixml-dev).
find_package(pugixml QUIET)
foreach(source IN LISTS harnesses)
  get_filename_component(harness ${source} NAME_WE)
  string(REGEX REPLACE "^fuzz_" "" name ${harness})
  set(extra_libraries)
  if(name STREQUAL "cascade_xml")
    if(NOT TARGET pugixml::pugixml)
      continue()
    endif()
    set(extra_libraries pugixml::pugixml)
  endif()
  add_executable(replay_${name} ${source} replay_main.cpp)
  target_link_libraries(replay_${name} PRIVATE articulate::articulate ${extra_libraries})
  target_include_directories(replay_${name} PRIVATE ${PROJECT_SOURCE_DIR}/examples
                                                     ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(replay_${name} PRIVATE ${ARTICULATE_WARNINGS})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    add_test(NAME fuzz_replay_${name}
             COMMAND replay_${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    set_tests_properties(fuzz_replay_${name} PROPERTIES LABELS fuzz TIMEOUT 300)
  endif()
  if(ARTICULATE_FUZZ)
    add_executable(${harness} ${source})
    target_link_libraries(${harness} PRIVATE articulate::articulate ${extra_libraries})
    target_include_directories(${harness} PRIVATE ${PROJECT_SOURCE_DIR}/examples
                                                  ${CMAKE_CURRENT_SOURCE_DIR})
    # -fno-sanitize-recover: an undefined-behaviour report stops the run and is kept as a
    # crash input, like a memory error.
    target_compile_options(${harness} PRIVATE -fsanitize=fuzzer,address,undefined
                                              -fno-sanitize-recover=all -g -O1)
    target_link_options(${harness} PRIVATE -fsanitize=fuzzer,address,undefined)
  endif()
endforeach()
