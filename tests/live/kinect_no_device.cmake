# track_kinect without fakenect and without a Kinect (ctest -L live): a clear "no device"
# exit (status 2; 0 if a Kinect is attached and tracked a frame), --help, bad arguments
# named (status 1), and a camera.txt that disagrees with the replayed frames' size.
# -DTRACK_KINECT=... -DFAKENECT=<wrapper> -DDATA=<live_data's SCRATCH> -DSCRATCH=<dir>
include(${CMAKE_CURRENT_LIST_DIR}/live_common.cmake)
file(REMOVE_RECURSE ${SCRATCH})
file(MAKE_DIRECTORY ${SCRATCH})
execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=FAKENECT_PATH ${TRACK_KINECT} --frames 1
                        --output ${SCRATCH}/one.csv
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 2 AND err MATCHES "^track_kinect: no device: ")
  message(STATUS "ok: no device: ${err}")
elseif(rc EQUAL 0 AND EXISTS ${SCRATCH}/one.csv)
  message(STATUS "ok: a Kinect is attached; one frame tracked")
else()
  message(SEND_ERROR "no device: exit code ${rc}, expected 2 and 'no device'\n${out}${err}")
endif()
live_expect(help 0 "usage: track_kinect.*fakenect RECORDING track_kinect.*--record DIR.*Exit status" ${TRACK_KINECT} --help)
live_expect(oni 1 "--oni is track_openni's" ${TRACK_KINECT} --oni x.oni)
live_expect(mode 1 "--mode must be realtime or deterministic, got 'fast'" ${TRACK_KINECT} --mode fast)
live_expect(frames 1 "--frames must be in \\[1, 100000000\\], got 0" ${TRACK_KINECT} --frames 0)
live_expect(seconds 1 "--seconds must be > 0" ${TRACK_KINECT} --seconds -1)
file(WRITE ${SCRATCH}/small.txt "176 144 200 200 88 72\n")
live_expect(size 1 "the sensor delivers 640x480 frames but the camera is 176x144 \\(give --camera FILE\\)"
            ${FAKENECT} ${DATA}/fakenect-real ${TRACK_KINECT} --camera ${SCRATCH}/small.txt)
