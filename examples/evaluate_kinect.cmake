# The tracker on the twelve real Kinect v1 frames bundled in examples/data/kinect_real
# (640x480, Skeltrack's test data, LGPL-3.0), frame by frame and as a sequence, over
# several seeds, scored against the joints annotated by hand in that folder's joints.csv
# (how they were placed: its README.md; placed without looking at any tracker output).
#   cmake -DBUILD=build/release [-DKINECT=examples/data/kinect_real] [-DTRUTH=KINECT/joints.csv]
#         [-DSEEDS="1;2;3"] [-DROW_STEP=K] [-DREINIT_RATIO=R] [-DJUMP_FRAMES=N]
#         [-DITERATIONS_SCALE=S] [-DSHOULDER_CAP=R] [-DHAND_OVERREACH=F]
#         [-DSTEP_PATIENCE=N] [-DTHREADS=N]
#         -P examples/evaluate_kinect.cmake
# KINECT is a sequence folder (camera.txt, depth/NNNNNN.pgm); TRUTH, the poses to score
# against, defaults to KINECT/joints.csv. A frame succeeds when every joint lies within
# sec. 7.4.1's 15 px at 176 wide (54.5 px at 640), about 12 cm at 1.3 m. SEEDS defaults
# to 1-12. Writes BUILD/evaluation-kinect/ (kinect.txt: the evaluate table, one category
# per way of running; kinect-frames.csv: every frame's errors) and prints the table and
# the frames that failed.
include(${CMAKE_CURRENT_LIST_DIR}/common/evaluation_args.cmake)
articulate_require_build()
if(NOT KINECT)
  set(KINECT ${CMAKE_CURRENT_LIST_DIR}/data/kinect_real)
endif()
get_filename_component(KINECT ${KINECT} ABSOLUTE)
if(NOT EXISTS ${KINECT}/camera.txt)
  message(FATAL_ERROR "KINECT must be the folder of the Kinect frames (camera.txt, depth/), got '${KINECT}'")
endif()
if(NOT TRUTH)
  set(TRUTH ${KINECT}/joints.csv)
endif()
get_filename_component(TRUTH ${TRUTH} ABSOLUTE)
if(NOT EXISTS ${TRUTH})
  message(FATAL_ERROR "TRUTH must be a joints.csv of the Kinect frames (default KINECT/joints.csv), got '${TRUTH}'")
endif()
if(NOT SEEDS)
  set(SEEDS 1 2 3 4 5 6 7 8 9 10 11 12)
endif()
if(NOT THREADS)
  set(THREADS 2)
endif()
foreach(value IN LISTS SEEDS THREADS)
  if(NOT value MATCHES "^[0-9]+$")
    message(FATAL_ERROR "SEEDS must be whole numbers and THREADS one, got SEEDS='${SEEDS}' THREADS='${THREADS}'")
  endif()
endforeach()
articulate_tracker_args(tracker_args)
list(APPEND tracker_args --threads ${THREADS})
set(OUT ${BUILD}/evaluation-kinect)
file(MAKE_DIRECTORY ${OUT})
set(list_file ${OUT}/kinect-list.txt)
file(WRITE ${list_file} "# the Kinect frames, seeds ${SEEDS}\n")
foreach(mode frame-by-frame sequence)
  set(mode_args "")
  if(mode STREQUAL "frame-by-frame")
    set(mode_args --frame-by-frame)
  endif()
  foreach(seed IN LISTS SEEDS)
    set(estimate ${mode}-seed${seed}.csv)
    execute_process(COMMAND ${BUILD}/examples/track_depth --input ${KINECT} --output ${OUT}/${estimate} --seed ${seed}
                            ${mode_args} ${tracker_args} --quiet RESULT_VARIABLE rc ERROR_VARIABLE log)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "track_depth ${mode} seed ${seed}: ${log}")
    endif()
    file(APPEND ${list_file} "truth=${TRUTH} estimate=${estimate} camera=${KINECT}/camera.txt category=${mode}\n")
  endforeach()
endforeach()
execute_process(COMMAND ${BUILD}/examples/evaluate --list ${list_file} --frames-csv ${OUT}/kinect-frames.csv
                OUTPUT_FILE ${OUT}/kinect.txt RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "evaluate failed on ${list_file}")
endif()
file(READ ${OUT}/kinect.txt table)
string(REGEX MATCH "per motion category[^\n]*\n[^\n]*\n[^\n]*\n[^\n]*\n[^\n]*\n" categories "${table}")
# The failed frames: rows of kinect-frames.csv whose success column is 0.
file(STRINGS ${OUT}/kinect-frames.csv rows)
set(failed "")
foreach(row IN LISTS rows)
  string(REPLACE "," ";" fields "${row}")
  list(GET fields 3 success)
  if(success STREQUAL "0")
    list(GET fields 0 run)
    list(GET fields 1 frame)
    list(GET fields 4 max_px)
    list(APPEND failed "${run} frame ${frame} (${max_px} px)")
  endif()
endforeach()
list(JOIN failed "\n  " failed_text)
message("== Kinect frames against ${TRUTH}\n${categories}frames failed:\n  ${failed_text}")
