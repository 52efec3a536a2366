# Example programs: the only code that reads or writes files.
# Photographs (PNG, JPEG) are decoded by stb_image from Debian's libstb-dev
# (common/image_file.hpp).
find_path(ARTICULATE_STB_INCLUDE_DIR stb/stb_image.h)
if(NOT ARTICULATE_STB_INCLUDE_DIR)
  message(FATAL_ERROR "stb/stb_image.h not found: install Debian's libstb-dev")
endif()
function(articulate_example name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE articulate::articulate)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${ARTICULATE_WARNINGS})
endfunction()

articulate_example(track_depth track_depth.cpp)
# Stereo arm tracker (ch. 6); evaluate_stereo.cmake runs the Fig. 6.8 evaluation.
articulate_example(track_stereo track_stereo.cpp)

# Four short programs, one per main entry point, that check their own result (ctest -L minimal).
add_subdirectory(minimal)

# The main example on bundled data (`cmake --workflow --preset demo` runs it): the
# chapter-7 tracker on a two-arm sequence, then the evaluator on its output.
add_test(NAME demo
         COMMAND ${CMAKE_COMMAND} -DTRACK=$<TARGET_FILE:track_depth> -DEVALUATE=$<TARGET_FILE:evaluate>
                 -DSEQUENCE=${CMAKE_CURRENT_SOURCE_DIR}/data/depth/TAM_slow_A
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/demo-output
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_demo.cmake)
set_tests_properties(demo PROPERTIES LABELS demo)

# Evaluation and viewers (sec. 7.4): evaluate compares joints.csv files, view_sequence
# draws skeletons on frames. tests/eval/run_tools.cmake runs both on small files.
articulate_example(evaluate evaluate.cpp)
articulate_example(view_sequence view_sequence.cpp)
add_test(NAME eval_tools
         COMMAND ${CMAKE_COMMAND} -DEVALUATE=$<TARGET_FILE:evaluate> -DVIEW=$<TARGET_FILE:view_sequence>
                 -DDATA=${PROJECT_SOURCE_DIR}/tests/eval/data
                 -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/eval-tools-output
                 -P ${PROJECT_SOURCE_DIR}/tests/eval/run_tools.cmake)
set_tests_properties(eval_tools PROPERTIES LABELS "eval;examples")

# Synthetic data of examples/data/ (sim/): the generator, and a check that a quick sample
# of it (the first frame of one sequence, plus its complete joints.csv) is still what the
# generator makes today. Regenerate everything with: make_data --output examples/data
articulate_example(make_data make_data.cpp)
add_test(NAME sim_data_fresh
         COMMAND ${CMAKE_COMMAND}
                 "-DGENERATOR=$<TARGET_FILE:make_data>;--only;depth/SAPr_slow_B;--frames;1"
                 -DBUNDLED=${CMAKE_CURRENT_SOURCE_DIR}/data
                 -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/sim-regenerated
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_bundled_data.cmake)
set_tests_properties(sim_data_fresh PROPERTIES LABELS "sim;examples")
articulate_example(search_image search_image.cpp)
# Colour video (ch. 3 forearm tracker, ch. 4 sequence estimator); evaluate_colour.cmake.
articulate_example(track_colour track_colour.cpp)

# track_colour on an empty folder, frames of different sizes, bad flags and frames without
# skin or a head: a clear message, or nan rows and exit 0.
add_test(NAME track_colour_robustness
         COMMAND ${CMAKE_COMMAND} -DTRACK=$<TARGET_FILE:track_colour>
                 -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/track-colour-robustness
                 -P ${PROJECT_SOURCE_DIR}/tests/estimators/track_colour_robustness.cmake)
set_tests_properties(track_colour_robustness PROPERTIES LABELS "estimators;examples")
# Colour photographs (ch. 3-5): the image pose estimator and its PCK evaluation.
articulate_example(estimate_image estimate_image.cpp)
# estimate_image reads OpenCV's XML face cascades with pugixml (libpugixml-dev) when found.
find_package(pugixml QUIET)
if(TARGET pugixml::pugixml)
  target_link_libraries(estimate_image PRIVATE pugixml::pugixml)
  target_compile_definitions(estimate_image PRIVATE ARTICULATE_HAVE_PUGIXML=1)
endif()
articulate_example(evaluate_image evaluate_image.cpp)
articulate_example(train_detectors train_detectors.cpp)
add_test(NAME train_detectors_find_heads_options
         COMMAND ${CMAKE_COMMAND} -DTRAIN=$<TARGET_FILE:train_detectors>
                 -DESTIMATE=$<TARGET_FILE:estimate_image>
                 -P ${PROJECT_SOURCE_DIR}/tests/detect/train_detectors_find_heads_options.cmake)
set_tests_properties(train_detectors_find_heads_options PROPERTIES LABELS "estimators;examples")

# track_depth on degenerate and broken sequences (a 1x1 frame, a camera.txt that disagrees
# with the frames, noise, saturation...): a clear message or "no pose" rows, never a crash.
add_test(NAME track_depth_robustness
         COMMAND ${CMAKE_COMMAND} -DTRACK=$<TARGET_FILE:track_depth>
                 -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/track-depth-robustness
                 -P ${PROJECT_SOURCE_DIR}/tests/estimators/track_depth_robustness.cmake)
set_tests_properties(track_depth_robustness PROPERTIES LABELS "estimators;examples")
add_test(NAME track_stereo_robustness
         COMMAND ${CMAKE_COMMAND} -DTRACK=$<TARGET_FILE:track_stereo>
                 -DDATA=${CMAKE_CURRENT_SOURCE_DIR}/data/stereo/SAPt_slow_A
                 -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/track-stereo-robustness
                 -P ${PROJECT_SOURCE_DIR}/tests/estimators/track_stereo_robustness.cmake)
set_tests_properties(track_stereo_robustness PROPERTIES LABELS "estimators;examples")

# The evaluation scripts (evaluate_range, evaluate_kinect, evaluate_heldout and make_real_motions
# .cmake) on bad arguments.
add_test(NAME evaluation_scripts
         COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSOURCE=${PROJECT_SOURCE_DIR}
                 -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/evaluation-scripts
                 -P ${PROJECT_SOURCE_DIR}/tests/estimators/evaluation_scripts.cmake)
set_tests_properties(evaluation_scripts PROPERTIES LABELS "estimators;examples")

# shape_matrix.cmake (Fig. 8.4, subject x model) on bad arguments, then on two subjects.
add_test(NAME shape_matrix_args
         COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSOURCE=${PROJECT_SOURCE_DIR}
                 -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/shape-matrix-args
                 -P ${PROJECT_SOURCE_DIR}/tests/estimators/shape_matrix_args.cmake)
set_tests_properties(shape_matrix_args PROPERTIES LABELS "estimators;examples")

# Live sensors (docs/live-sensors.md): the range tracker in a host application on
# libfreenect (track_kinect) and OpenNI2 (track_openni), built where the drivers are found;
# fakenect_convert writes a sequence as a fakenect recording (libfreenect-bin replays it
# through the unchanged libfreenect API). tests/live/ runs them end to end (ctest -L live,
# -L openni).
articulate_example(fakenect_convert fakenect_convert.cpp)
find_path(ARTICULATE_FREENECT_INCLUDE libfreenect.h PATH_SUFFIXES libfreenect)
find_library(ARTICULATE_FREENECT_LIBRARY freenect)
if(ARTICULATE_FREENECT_INCLUDE AND ARTICULATE_FREENECT_LIBRARY)
  find_package(Threads REQUIRED)
  articulate_example(track_kinect track_kinect.cpp)
  target_include_directories(track_kinect SYSTEM PRIVATE ${ARTICULATE_FREENECT_INCLUDE})
  target_link_libraries(track_kinect PRIVATE ${ARTICULATE_FREENECT_LIBRARY} Threads::Threads)
else()
  message(STATUS "articulate: libfreenect not found (Debian: libfreenect-dev): no track_kinect")
endif()
find_path(ARTICULATE_OPENNI2_INCLUDE OpenNI.h PATH_SUFFIXES openni2)
find_library(ARTICULATE_OPENNI2_LIBRARY OpenNI2)
if(ARTICULATE_OPENNI2_INCLUDE AND ARTICULATE_OPENNI2_LIBRARY)
  find_package(Threads REQUIRED)
  articulate_example(track_openni track_openni.cpp)
  target_include_directories(track_openni SYSTEM PRIVATE ${ARTICULATE_OPENNI2_INCLUDE})
  target_link_libraries(track_openni PRIVATE ${ARTICULATE_OPENNI2_LIBRARY} Threads::Threads)
else()
  message(STATUS "articulate: OpenNI2 not found (Debian: libopenni2-dev): no track_openni")
endif()

# The live tests (tests/live/). ctest -L live: track_kinect under fakenect on a generated
# 60-frame Kinect sequence and the real Kinect frames, against track_depth, a slow consumer,
# SIGINT; ctest -L openni: track_openni without a sensor. Skipped, saying why, where the
# drivers or fakenect are missing.
find_program(ARTICULATE_FAKENECT fakenect)
find_path(ARTICULATE_FAKENECT_LIBRARY_DIR libfreenect.so
          PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/fakenect /usr/lib/fakenect
                /usr/local/lib/fakenect NO_DEFAULT_PATH)
find_program(ARTICULATE_TIMEOUT timeout)
set(live_scratch ${CMAKE_CURRENT_BINARY_DIR}/live)
# Sanitizer builds run the tracker several times slower: the scripts' LIGHT settings.
set(live_light OFF)
if(CMAKE_BUILD_TYPE STREQUAL "Sanitize")
  set(live_light ON)
endif()
if(TARGET track_kinect AND ARTICULATE_FAKENECT AND ARTICULATE_FAKENECT_LIBRARY_DIR)
  add_test(NAME live_data
           COMMAND ${CMAKE_COMMAND} -DMAKE_DATA=$<TARGET_FILE:make_data>
                   -DCONVERT=$<TARGET_FILE:fakenect_convert>
                   -DKINECT_REAL=${CMAKE_CURRENT_SOURCE_DIR}/data/kinect_real
                   -DSCRATCH=${live_scratch}/data -P ${PROJECT_SOURCE_DIR}/tests/live/live_data.cmake)
  add_test(NAME live_replay
           COMMAND ${CMAKE_COMMAND} -DTRACK_KINECT=$<TARGET_FILE:track_kinect>
                   -DTRACK_DEPTH=$<TARGET_FILE:track_depth> -DEVALUATE=$<TARGET_FILE:evaluate>
                   -DFAKENECT=${ARTICULATE_FAKENECT}
                   -DKINECT_REAL=${CMAKE_CURRENT_SOURCE_DIR}/data/kinect_real
                   -DDATA=${live_scratch}/data -DSCRATCH=${live_scratch}/replay
                   -DLIGHT=${live_light} -P ${PROJECT_SOURCE_DIR}/tests/live/fakenect_replay.cmake)
  add_test(NAME live_realtime
           COMMAND ${CMAKE_COMMAND} -DTRACK_KINECT=$<TARGET_FILE:track_kinect>
                   -DFAKENECT=${ARTICULATE_FAKENECT}
                   -DFAKENECT_LIBRARY_DIR=${ARTICULATE_FAKENECT_LIBRARY_DIR}
                   -DTIMEOUT=${ARTICULATE_TIMEOUT} -DDATA=${live_scratch}/data
                   -DSCRATCH=${live_scratch}/realtime -DLIGHT=${live_light}
                   -P ${PROJECT_SOURCE_DIR}/tests/live/realtime_replay.cmake)
  add_test(NAME live_no_device
           COMMAND ${CMAKE_COMMAND} -DTRACK_KINECT=$<TARGET_FILE:track_kinect>
                   -DFAKENECT=${ARTICULATE_FAKENECT} -DDATA=${live_scratch}/data
                   -DSCRATCH=${live_scratch}/no-device
                   -P ${PROJECT_SOURCE_DIR}/tests/live/kinect_no_device.cmake)
  # COST 10: started first, like the estimators' tests, since three tests wait for it.
  set_tests_properties(live_data PROPERTIES LABELS "live;examples" FIXTURES_SETUP live_recordings
                       COST 10)
  set_tests_properties(live_replay live_realtime live_no_device PROPERTIES LABELS "live;examples"
                       FIXTURES_REQUIRED live_recordings)
else()
  add_test(NAME live_skipped
           COMMAND ${CMAKE_COMMAND} -E echo
                   "SKIPPED: the live tests need libfreenect (libfreenect-dev) and fakenect (libfreenect-bin)")
  set_tests_properties(live_skipped PROPERTIES LABELS live SKIP_REGULAR_EXPRESSION "SKIPPED")
endif()
if(TARGET track_openni)
  add_test(NAME openni_no_device
           COMMAND ${CMAKE_COMMAND} -DTRACK_OPENNI=$<TARGET_FILE:track_openni>
                   -DSCRATCH=${live_scratch}/openni
                   -P ${PROJECT_SOURCE_DIR}/tests/live/openni_no_device.cmake)
  set_tests_properties(openni_no_device PROPERTIES LABELS "openni;examples")
else()
  add_test(NAME openni_skipped
           COMMAND ${CMAKE_COMMAND} -E echo "SKIPPED: track_openni needs OpenNI2 (libopenni2-dev)")
  set_tests_properties(openni_skipped PROPERTIES LABELS openni SKIP_REGULAR_EXPRESSION "SKIPPED")
endif()

# The range tracker's memory over a long run (RSS sampled; docs/reliability.md): a program,
# not a test, as it takes minutes.
articulate_example(soak_range_tracker soak_range_tracker.cpp)

# Every program on a bad command line (an unknown option, a stray word, an overflowing
# number): exit 1 and a message naming the option with the usage hint; --help exits 0
# (tests/io/program_command_lines.cmake).
set(cli_programs)
foreach(program track_depth track_stereo track_colour estimate_image evaluate_image evaluate
                view_sequence make_data search_image fakenect_convert soak_range_tracker
                track_kinect track_openni train_detectors)
  if(TARGET ${program})
    list(APPEND cli_programs "${program}=$<TARGET_FILE:${program}>")
  endif()
endforeach()
add_test(NAME program_command_lines
         COMMAND ${CMAKE_COMMAND}
                 "-DPROGRAMS=${cli_programs}"
                 -DDATA=${CMAKE_CURRENT_SOURCE_DIR}/data
                 -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/program-command-lines
                 -P ${PROJECT_SOURCE_DIR}/tests/io/program_command_lines.cmake)
set_tests_properties(program_command_lines PROPERTIES LABELS "io;examples")

# A reader never allocates what the file cannot hold: an 85-byte frame claiming a
# 32768x32768 image under a 256 MB memory limit (tests/io/bounded_reader_memory.cmake).
string(FIND "${CMAKE_CXX_FLAGS}" "sanitize" sanitized_at)
if(sanitized_at EQUAL -1)
  set(sanitized OFF)
else()
  set(sanitized ON)
endif()
add_test(NAME bounded_reader_memory
         COMMAND ${CMAKE_COMMAND} -DTRACK=$<TARGET_FILE:track_depth>
                 -DVIEW=$<TARGET_FILE:view_sequence> -DEVALUATE=$<TARGET_FILE:evaluate>
                 -DTRACK_STEREO=$<TARGET_FILE:track_stereo>
                 -DTRACK_COLOUR=$<TARGET_FILE:track_colour>
                 -DESTIMATE_IMAGE=$<TARGET_FILE:estimate_image>
                 -DSANITIZED=${sanitized}
                 -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/bounded-reader-memory
                 -P ${PROJECT_SOURCE_DIR}/tests/io/bounded_reader_memory.cmake)
set_tests_properties(bounded_reader_memory PROPERTIES LABELS "io;examples")

# Outputs written whole or not at all: a killed run, /dev/full, an unwritable folder and
# outputs onto inputs (tests/io/interrupted_outputs.cmake).
add_test(NAME interrupted_outputs
         COMMAND ${CMAKE_COMMAND} -DTRACK=$<TARGET_FILE:track_depth>
                 -DEVALUATE=$<TARGET_FILE:evaluate> -DVIEW=$<TARGET_FILE:view_sequence>
                 -DTRACK_STEREO=$<TARGET_FILE:track_stereo>
                 -DTRACK_COLOUR=$<TARGET_FILE:track_colour>
                 -DESTIMATE_IMAGE=$<TARGET_FILE:estimate_image>
                 -DDATA=${CMAKE_CURRENT_SOURCE_DIR}/data
                 -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/interrupted-outputs
                 -P ${PROJECT_SOURCE_DIR}/tests/io/interrupted_outputs.cmake)
set_tests_properties(interrupted_outputs PROPERTIES LABELS "io;examples")
