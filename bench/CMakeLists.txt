# One Google Benchmark binary per layer: bench/bench_<layer>.cpp -> bench_<layer>.
# When Debian's OpenCV is found, the same binaries also time OpenCV's version of each
# operation on the identical input (ARTICULATE_HAVE_OPENCV), so ratios are meaningful
# on a noisy machine. Without OpenCV they still build: every OpenCV use in bench_*.cpp is
# inside #if defined(ARTICULATE_HAVE_OPENCV).
# The top-level CMakeLists.txt adds this folder only once Google Benchmark is found
# (ARTICULATE_BUILD_BENCH); REQUIRED here only guards an add_subdirectory(bench) elsewhere.
find_package(benchmark REQUIRED)
find_package(OpenCV QUIET COMPONENTS core imgproc ml objdetect)
# bench_detect reads OpenCV's XML cascades with the examples' reader (pugixml).
find_package(pugixml QUIET)

file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
if(NOT TARGET pugixml::pugixml)
  list(FILTER bench_sources EXCLUDE REGEX "bench_detect\\.cpp$")
  message(STATUS "articulate bench: pugixml not found, bench_detect skipped "
                 "(install libpugixml-dev)")
endif()
foreach(source IN LISTS bench_sources)
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE articulate::articulate benchmark::benchmark)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/examples ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE ARTICULATE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(${name} PRIVATE ${ARTICULATE_WARNINGS})
  if(name STREQUAL "bench_detect")
    target_link_libraries(${name} PRIVATE pugixml::pugixml)
  endif()
  if(OpenCV_FOUND)
    target_compile_definitions(${name} PRIVATE ARTICULATE_HAVE_OPENCV=1)
    target_include_directories(${name} SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
    target_link_libraries(${name} PRIVATE ${OpenCV_LIBS})
  endif()
endforeach()
if(OpenCV_FOUND)
  message(STATUS "articulate bench: OpenCV ${OpenCV_VERSION} found, peer comparisons enabled")
else()
  message(STATUS "articulate bench: OpenCV not found, peer comparisons skipped "
                 "(install libopencv-dev to time OpenCV alongside)")
endif()
