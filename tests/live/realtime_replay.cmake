# track_kinect in real-time mode under fakenect, with a consumer slower than the stream
# (ctest -L live):
#  - the 60-frame synthetic recording replayed at 120 fps to a tracker run at
#    --iterations-scale 3 (several times slower than the stream): frames are dropped, and
#    counted exactly (received = tracked + dropped + discarded), the last frame received
#    (the newest) is tracked, every other frame with a pose in --output is one that was
#    tracked; with queue 1 and 2;
#  - SIGINT in the middle of a 30 fps replay: a clean exit (status 0, "interrupted", the
#    joints written) before the recording's end, no deadlock (killed 60 s after SIGINT; the
#    frame being tracked is finished first, an initialisation of seconds in a sanitizer build).
# LIGHT (sanitizer builds, several times slower): the slow consumer at --iterations-scale 1.
# -DTRACK_KINECT=... -DFAKENECT=<wrapper> -DFAKENECT_LIBRARY_DIR=<fakenect's libfreenect.so
# folder> -DTIMEOUT=<coreutils timeout or empty> -DDATA=<live_data's SCRATCH> -DSCRATCH=<dir>
cmake_policy(SET CMP0057 NEW)  # if(... IN_LIST ...)
include(${CMAKE_CURRENT_LIST_DIR}/live_common.cmake)
file(REMOVE_RECURSE ${SCRATCH})
file(MAKE_DIRECTORY ${SCRATCH})
set(camera ${DATA}/data/kinect/TAM_slow_C/camera.txt)
set(slow_scale 3)
if(LIGHT)
  set(slow_scale 1)
endif()

foreach(queue 1 2)
  live_expect(slow_queue${queue} 0 "real-time mode"
              ${FAKENECT} ${DATA}/fakenect-synthetic-fast ${TRACK_KINECT} --camera ${camera}
              --iterations-scale ${slow_scale} --queue ${queue} --output ${SCRATCH}/slow-${queue}.csv)
  live_summary(s "${slow_queue${queue}_output}")
  math(EXPR accounted "${s_tracked} + ${s_dropped} + ${s_discarded}")
  message(STATUS "queue ${queue}: ${s_received} received, ${s_tracked} tracked, ${s_dropped} dropped, ${s_discarded} discarded")
  if(NOT s_received EQUAL 60 OR NOT accounted EQUAL s_received OR s_dropped EQUAL 0 OR
     NOT s_discarded EQUAL 0)
    message(SEND_ERROR "queue ${queue}: expected 60 received = tracked + dropped (> 0), none discarded:\n${slow_queue${queue}_output}")
  endif()
  live_pose_frames(posed ${SCRATCH}/slow-${queue}.csv)
  list(LENGTH posed posed_count)
  math(EXPR tracked_with_pose "${s_tracked} - ${s_no_pose}")
  if(NOT posed_count EQUAL tracked_with_pose)
    message(SEND_ERROR "queue ${queue}: ${posed_count} frames with a pose in the CSV, ${tracked_with_pose} tracked with one")
  endif()
  if(NOT "59" IN_LIST posed)
    message(SEND_ERROR "queue ${queue}: the newest frame (59) was not tracked; frames with a pose: ${posed}")
  endif()
endforeach()

if(NOT TIMEOUT)
  message(STATUS "SIGINT part skipped: no coreutils 'timeout' found")
  return()
endif()
# The wrapper is a bash script that does not pass SIGINT on: run the program directly with
# the environment the wrapper sets (FAKENECT_PATH, fakenect's libfreenect first).
string(TIMESTAMP before "%s")
live_expect(sigint 0 "interrupted; [0-9]+ frames received"
            ${TIMEOUT} --preserve-status -s INT -k 60 1.5
            env FAKENECT_PATH=${DATA}/fakenect-synthetic LD_LIBRARY_PATH=${FAKENECT_LIBRARY_DIR}
            ${TRACK_KINECT} --camera ${camera} --output ${SCRATCH}/sigint.csv)
string(TIMESTAMP after "%s")
math(EXPR seconds "${after} - ${before}")
live_summary(i "${sigint_output}")
if(NOT EXISTS ${SCRATCH}/sigint.csv OR i_received GREATER_EQUAL 60 OR seconds GREATER 60)
  message(SEND_ERROR "SIGINT: ${i_received} frames received in ${seconds} s, expected fewer than 60 and a joints.csv:\n${sigint_output}")
endif()
