# track_kinect under fakenect (the libfreenect API replaying a recording, as
# libfreenect-bin documents: `fakenect RECORDING program args`), deterministic mode (no
# frame dropped), against track_depth on the same frames (ctest -L live):
#  - the 60-frame synthetic Kinect sequence: track_kinect received all 60 frames in order
#    (--record), and track_depth on what it received gives the same joints.csv byte for
#    byte (the frames reached the tracker through the realtime loop unchanged); its success
#    against the truth is at most TOLERANCE frames (default 6, 0.1) under track_depth's on the original millimetres
#    (the 11-bit round trip quantises depth by about 7 mm at 2.2 m);
#  - the twelve real Kinect frames: the same comparison (but the byte-for-byte one), seed 1, at most REAL_TOLERANCE
#    frames (default 3) under track_depth (the seeds' spread: docs/live-sensors.md).
# -DTRACK_KINECT=... -DTRACK_DEPTH=... -DEVALUATE=... -DFAKENECT=<wrapper> -DKINECT_REAL=<dir>
# -DDATA=<live_data's SCRATCH> -DSCRATCH=<dir> [-DTOLERANCE=6 -DREAL_TOLERANCE=3]
# [-DLIGHT=ON: sanitizer builds, several times slower: every run at --iterations-scale 0.25,
# both programs alike, so the comparisons keep their meaning]
include(${CMAKE_CURRENT_LIST_DIR}/live_common.cmake)
set(tracker_args "")
if(LIGHT)
  set(tracker_args --iterations-scale 0.25)
endif()
file(REMOVE_RECURSE ${SCRATCH})
file(MAKE_DIRECTORY ${SCRATCH})
if(NOT DEFINED TOLERANCE)
  set(TOLERANCE 6)
endif()
if(NOT DEFINED REAL_TOLERANCE)
  set(REAL_TOLERANCE 3)
endif()

function(compare name sequence recording tolerance check_identical)
  live_expect(${name}_kinect 0 "fakenect replay, depth 11-bit raw, converted to millimetres, deterministic mode"
              ${FAKENECT} ${recording} ${TRACK_KINECT} --camera ${sequence}/camera.txt
              --mode deterministic ${tracker_args} --output ${SCRATCH}/${name}-kinect.csv
              --record ${SCRATCH}/${name}-received --stats ${SCRATCH}/${name}-stats.csv)
  live_summary(${name} "${${name}_kinect_output}")
  file(GLOB received ${sequence}/depth/*.pgm)
  list(LENGTH received frames)
  if(NOT ${name}_received EQUAL frames OR NOT ${name}_tracked EQUAL frames OR
     NOT ${name}_dropped EQUAL 0 OR NOT ${name}_discarded EQUAL 0)
    message(SEND_ERROR "${name}: expected ${frames} frames received and tracked, none dropped:\n${${name}_kinect_output}")
  endif()
  file(GLOB recorded ${SCRATCH}/${name}-received/depth/*.pgm)
  list(LENGTH recorded recorded_frames)
  if(NOT recorded_frames EQUAL frames OR NOT EXISTS ${SCRATCH}/${name}-received/camera.txt)
    message(SEND_ERROR "${name}: --record wrote ${recorded_frames} frames, expected ${frames}")
  endif()
  file(STRINGS ${SCRATCH}/${name}-stats.csv stats LIMIT_COUNT 1)
  if(NOT stats MATCHES "^second,received,tracked,received_fps,tracked_fps,latency_median_ms,latency_p95_ms,dropped")
    message(SEND_ERROR "${name}: --stats header is '${stats}'")
  endif()
  # The received frames, tracked offline: the same poses, byte for byte.
  if(check_identical)
  live_expect(${name}_received_depth 0 "" ${TRACK_DEPTH} ${tracker_args} --input ${SCRATCH}/${name}-received
              --output ${SCRATCH}/${name}-received-depth.csv --quiet)
  file(SHA256 ${SCRATCH}/${name}-kinect.csv live_hash)
  file(SHA256 ${SCRATCH}/${name}-received-depth.csv offline_hash)
  if(NOT live_hash STREQUAL offline_hash)
    message(SEND_ERROR "${name}: track_kinect's joints differ from track_depth's on the frames it received")
  endif()
  endif()
  # The original millimetres, tracked offline.
  live_expect(${name}_depth 0 "" ${TRACK_DEPTH} ${tracker_args} --input ${sequence} --output ${SCRATCH}/${name}-depth.csv --quiet)
  live_success(live ${EVALUATE} ${sequence}/joints.csv ${SCRATCH}/${name}-kinect.csv ${sequence}/camera.txt)
  live_success(offline ${EVALUATE} ${sequence}/joints.csv ${SCRATCH}/${name}-depth.csv ${sequence}/camera.txt)
  message(STATUS "${name}: success ${live} (${live_frames} of ${frames}) under fakenect (11-bit), ${offline} (${offline_frames}) by track_depth (millimetres); allowed ${tolerance} frame(s) fewer")
  math(EXPR gap "${offline_frames} - ${live_frames}")
  if(gap GREATER tolerance)
    message(SEND_ERROR "${name}: track_kinect succeeds on ${live_frames} frames, track_depth on ${offline_frames}: more than ${tolerance} apart")
  endif()
endfunction()

compare(synthetic ${DATA}/data/kinect/TAM_slow_C ${DATA}/fakenect-synthetic ${TOLERANCE} ON)
compare(real ${KINECT_REAL} ${DATA}/fakenect-real ${REAL_TOLERANCE} OFF)
