# One test binary per layer: tests/<layer>/*.cpp become test_<layer>, labelled <layer>
# in ctest (ctest -L distance). A new layer needs only a new folder.
find_package(doctest REQUIRED)
# The examples' image reader (examples/common/image_file.hpp, tested in tests/io) decodes
# PNG and JPEG with stb_image from Debian's libstb-dev (<stb/stb_image.h>).
find_path(ARTICULATE_STB_INCLUDE_DIR stb/stb_image.h)
if(NOT ARTICULATE_STB_INCLUDE_DIR)
  message(FATAL_ERROR "stb/stb_image.h not found: install Debian's libstb-dev")
endif()

add_library(articulate_test_main STATIC test_main.cpp)
target_link_libraries(articulate_test_main PUBLIC articulate::articulate doctest::doctest)
target_compile_options(articulate_test_main PRIVATE ${ARTICULATE_WARNINGS})

file(GLOB layer_dirs LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
     CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT layer_dirs)
foreach(layer IN LISTS layer_dirs)
  if(NOT IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${layer} OR layer STREQUAL "consumer"
     OR layer STREQUAL "fuzz")
    continue()
  endif()
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*.cpp)
  if(NOT sources)
    continue()
  endif()
  add_executable(test_${layer} ${sources})
  target_link_libraries(test_${layer} PRIVATE articulate_test_main)
  # Tests may use the examples' file readers (examples/common) and bundled data.
  target_include_directories(test_${layer} PRIVATE ${PROJECT_SOURCE_DIR}/examples
                                                   ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(test_${layer} PRIVATE
    ARTICULATE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(test_${layer} PRIVATE ${ARTICULATE_WARNINGS})
  # One ctest entry per source file (<layer>_<file without test_>, label <layer>), so that
  # `ctest -j` spreads a slow layer over the cores; the sanitizer presets need that most.
  list(LENGTH sources source_count)
  if(source_count EQUAL 1)
    add_test(NAME ${layer} COMMAND test_${layer})
    set_tests_properties(${layer} PROPERTIES LABELS ${layer} TIMEOUT 900)
    continue()
  endif()
  foreach(source IN LISTS sources)
    get_filename_component(file_name ${source} NAME)
    get_filename_component(stem ${source} NAME_WE)
    string(REGEX REPLACE "^test_" "" stem ${stem})
    add_test(NAME ${layer}_${stem}
             COMMAND test_${layer} --source-file=*/${layer}/${file_name})
    # Fails, too, if the filter matched no test case (doctest would pass running nothing).
    set_tests_properties(${layer}_${stem} PROPERTIES LABELS ${layer} TIMEOUT 900
                         FAIL_REGULAR_EXPRESSION "test cases: +0 [|]")
    # The estimators' files run longest: a first `ctest -j` (no timings recorded yet)
    # starts them first, so that none is left running alone at the end.
    if(layer STREQUAL "estimators")
      set_tests_properties(${layer}_${stem} PROPERTIES COST 10)
    endif()
  endforeach()
endforeach()

# The cascade reader of the examples (common/cascade_xml.hpp, tested in tests/detect) parses
# XML with pugixml from Debian's libpugixml-dev.
if(TARGET test_detect)
  find_package(pugixml REQUIRED)
  target_link_libraries(test_detect PRIVATE pugixml::pugixml)
endif()

# Fuzz harnesses: their corpus replays in every build (ctest -L fuzz); see fuzz/CMakeLists.txt.
add_subdirectory(fuzz)

# The documentation: README.md's and docs/*.md's relative links resolve inside the
# repository, and no project file names a path outside it (tests/docs/check_docs.cmake).
add_test(NAME docs COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR}
                           -P ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_docs.cmake)
set_tests_properties(docs PROPERTIES LABELS docs)

# Every public header compiles on its own (one generated translation unit each) and with
# all the others (one more).
if(ARTICULATE_HEADER_CHECK)
  file(GLOB_RECURSE public_headers CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/include
       ${PROJECT_SOURCE_DIR}/include/articulate/*.hpp)
  set(header_units)
  set(all_headers)
  foreach(header IN LISTS public_headers)
    string(MAKE_C_IDENTIFIER ${header} unit)
    set(unit_file ${CMAKE_CURRENT_BINARY_DIR}/header_check/${unit}.cpp)
    file(CONFIGURE OUTPUT ${unit_file} CONTENT "#include <${header}>\n#include <${header}>\n")
    list(APPEND header_units ${unit_file})
    string(APPEND all_headers "#include <${header}>\n")
  endforeach()
  # Every header in one unit: no two define the same name.
  file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/header_check/all_headers.cpp
       CONTENT "${all_headers}")
  list(APPEND header_units ${CMAKE_CURRENT_BINARY_DIR}/header_check/all_headers.cpp)
  add_library(articulate_header_check OBJECT ${header_units})
  target_link_libraries(articulate_header_check PRIVATE articulate::articulate)
  target_compile_options(articulate_header_check PRIVATE ${ARTICULATE_WARNINGS})
endif()

# The installed package works for a separate project: install this tree into a
# staging prefix, then configure and build tests/consumer against it.
if(ARTICULATE_INSTALL)
  set(stage ${CMAKE_CURRENT_BINARY_DIR}/consumer-stage)
  add_test(NAME consumer_install
           COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${stage})
  add_test(NAME consumer_build
           COMMAND ${CMAKE_CTEST_COMMAND}
             --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/consumer
                              ${CMAKE_CURRENT_BINARY_DIR}/consumer-build
             --build-generator ${CMAKE_GENERATOR}
             --build-options -DCMAKE_PREFIX_PATH=${stage} -DCMAKE_BUILD_TYPE=Release
             --test-command consumer)
  set_tests_properties(consumer_install PROPERTIES LABELS "core;package"
                       FIXTURES_SETUP articulate_stage)
  set_tests_properties(consumer_build PROPERTIES LABELS "core;package"
                       FIXTURES_REQUIRED articulate_stage)
endif()
