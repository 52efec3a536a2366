# The recordings the live tests replay (ctest -L live, fixture live_data), in SCRATCH:
#   data/kinect/TAM_slow_C      make_data's Kinect sequence, 60 frames at 30 fps (sequence layout)
#   fakenect-synthetic          it as a fakenect recording at 30 fps
#   fakenect-synthetic-fast     the same at 120 fps: four times what the tracker keeps up with
#   fakenect-real               the twelve real Kinect frames of examples/data/kinect_real, 30 fps
# -DMAKE_DATA=... -DCONVERT=<fakenect_convert> -DKINECT_REAL=<folder> -DSCRATCH=<dir>
file(REMOVE_RECURSE ${SCRATCH})
file(MAKE_DIRECTORY ${SCRATCH})
foreach(step
    "${MAKE_DATA};--only;kinect/TAM_slow_C;--length;60;--output;${SCRATCH}/data"
    "${CONVERT};--input;${SCRATCH}/data/kinect/TAM_slow_C;--output;${SCRATCH}/fakenect-synthetic;--quiet"
    "${CONVERT};--input;${SCRATCH}/data/kinect/TAM_slow_C;--output;${SCRATCH}/fakenect-synthetic-fast;--fps;120;--quiet"
    "${CONVERT};--input;${KINECT_REAL};--output;${SCRATCH}/fakenect-real;--quiet")
  execute_process(COMMAND ${step} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${step}: exit code ${rc}\n${out}${err}")
  endif()
endforeach()
file(STRINGS ${SCRATCH}/fakenect-synthetic/INDEX.txt index)
list(LENGTH index lines)
list(GET index 1 second)
if(NOT lines EQUAL 60 OR NOT second MATCHES "^d-1000\\.033333-2000000\\.pgm$")
  message(FATAL_ERROR "fakenect-synthetic/INDEX.txt: ${lines} lines, the second '${second}'")
endif()
# fakenect's layout: one header line, then 640 x 480 little-endian 16-bit raw values.
file(SIZE ${SCRATCH}/fakenect-synthetic/${second} bytes)
string(LENGTH "P5 640 480 65535\n" header)
math(EXPR expected "${header} + 640 * 480 * 2")
if(NOT bytes EQUAL expected)
  message(FATAL_ERROR "${second}: ${bytes} bytes, expected ${expected}")
endif()
# fakenect_convert refuses what fakenect cannot replay.
file(MAKE_DIRECTORY ${SCRATCH}/small/depth)
file(WRITE ${SCRATCH}/small/camera.txt "176 144 200 200 88 72\n")
execute_process(COMMAND ${CONVERT} --input ${SCRATCH}/small --output ${SCRATCH}/small-out
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 1 OR NOT err MATCHES "176x144: fakenect replays 640x480 depth only")
  message(FATAL_ERROR "fakenect_convert on 176x144: exit code ${rc}, '${err}'")
endif()
message(STATUS "recordings written to ${SCRATCH}")
