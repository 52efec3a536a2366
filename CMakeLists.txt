cmake_minimum_required(VERSION 3.25)
project(articulate VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Header-only C++20 upper-body pose estimation from a single viewpoint")

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Extras are built only when articulate is the top-level project, so that
# add_subdirectory(articulate) in a host project adds nothing but the target.
option(ARTICULATE_BUILD_TESTS "Build the tests" ${PROJECT_IS_TOP_LEVEL})
option(ARTICULATE_BUILD_EXAMPLES "Build the example programs" ${PROJECT_IS_TOP_LEVEL})
# Benchmarks: AUTO (the top-level default) builds bench/ only if Google Benchmark is
# found; ON requires it; OFF skips it.
if(PROJECT_IS_TOP_LEVEL)
  set(articulate_bench_default AUTO)
else()
  set(articulate_bench_default OFF)
endif()
set(ARTICULATE_BUILD_BENCH ${articulate_bench_default} CACHE STRING
    "Build the Google Benchmark programs: AUTO (if Google Benchmark is found), ON or OFF")
set_property(CACHE ARTICULATE_BUILD_BENCH PROPERTY STRINGS AUTO ON OFF)
option(ARTICULATE_INSTALL "Generate the install rules" ${PROJECT_IS_TOP_LEVEL})
option(ARTICULATE_HEADER_CHECK "Compile every public header alone (with the tests)" ON)
option(ARTICULATE_THREAD_TESTS
       "Add tests threads_*: only the test cases using thread_execution (the tsan preset)" OFF)

# Eigen 5's version file rejects a versioned request such as find_package(Eigen3 3.4),
# so look it up without a version and check the version by hand.
if(NOT TARGET Eigen3::Eigen)
  find_package(Eigen3 REQUIRED NO_MODULE)
  if(Eigen3_VERSION VERSION_LESS 3.4)
    message(FATAL_ERROR "articulate needs Eigen >= 3.4, found ${Eigen3_VERSION}")
  endif()
endif()

add_library(articulate INTERFACE)
add_library(articulate::articulate ALIAS articulate)
target_compile_features(articulate INTERFACE cxx_std_20)
target_include_directories(articulate INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(articulate INTERFACE Eigen3::Eigen)

if(ARTICULATE_INSTALL)
  set(ARTICULATE_CMAKE_DIR ${CMAKE_INSTALL_DATADIR}/articulate/cmake)
  install(TARGETS articulate EXPORT articulateTargets)
  install(DIRECTORY include/articulate DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT articulateTargets NAMESPACE articulate:: DESTINATION ${ARTICULATE_CMAKE_DIR})
  configure_package_config_file(cmake/articulateConfig.cmake.in
    ${PROJECT_BINARY_DIR}/articulateConfig.cmake INSTALL_DESTINATION ${ARTICULATE_CMAKE_DIR})
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/articulateConfigVersion.cmake
    COMPATIBILITY SameMajorVersion ARCH_INDEPENDENT)
  install(FILES ${PROJECT_BINARY_DIR}/articulateConfig.cmake
                ${PROJECT_BINARY_DIR}/articulateConfigVersion.cmake
          DESTINATION ${ARTICULATE_CMAKE_DIR})
endif()

# Warnings for the project's own programs. Because the library is header-only, a
# host that compiles with these flags compiles our headers with them too.
set(ARTICULATE_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Werror)
# Clang's -Wconversion also warns on every signed/unsigned index conversion, which
# GCC's C++ -Wconversion leaves out: keep the same set with both compilers.
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  list(APPEND ARTICULATE_WARNINGS -Wno-sign-conversion)
endif()

if(ARTICULATE_BUILD_TESTS OR ARTICULATE_BUILD_EXAMPLES)
  enable_testing()
endif()
if(ARTICULATE_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(ARTICULATE_BUILD_TESTS)
  add_subdirectory(tests)
  # ARTICULATE_ASSERT's abort path needs a program of its own, outside the layer glob.
  add_subdirectory(tests/core/assert_abort)
  if(ARTICULATE_THREAD_TESTS)
    include(cmake/thread_tests.cmake)
  endif()
endif()

if(ARTICULATE_BUILD_BENCH STREQUAL "AUTO")
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    message(STATUS "articulate benchmarks: Google Benchmark ${benchmark_VERSION} found, "
                   "building bench/")
    add_subdirectory(bench)
  else()
    message(STATUS "articulate benchmarks: Google Benchmark not found, bench/ skipped; "
                   "install libbenchmark-dev to build them")
  endif()
elseif(ARTICULATE_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(NOT benchmark_FOUND)
    message(FATAL_ERROR "ARTICULATE_BUILD_BENCH=ON but Google Benchmark was not found: "
                        "install libbenchmark-dev (or point CMAKE_PREFIX_PATH at it), or "
                        "configure with -DARTICULATE_BUILD_BENCH=AUTO or OFF")
  endif()
  message(STATUS "articulate benchmarks: Google Benchmark ${benchmark_VERSION} found, "
                 "building bench/")
  add_subdirectory(bench)
endif()
