# track_openni where no OpenNI2 sensor is attached (ctest -L openni): a clear "no device"
# exit (status 2; status 0 if a sensor is attached and tracked a frame), --help, and bad
# arguments named in the message (status 1).
# -DTRACK_OPENNI=... -DSCRATCH=<dir>
include(${CMAKE_CURRENT_LIST_DIR}/live_common.cmake)
# OpenNI2 and its driver modules leak at shutdown (LeakSanitizer reports them in sanitizer
# builds, from libOpenNI2 and unloaded drivers): leak checking off for this program only.
set(openni ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 ${TRACK_OPENNI})
file(REMOVE_RECURSE ${SCRATCH})
file(MAKE_DIRECTORY ${SCRATCH})
execute_process(COMMAND ${openni} --frames 1 --output ${SCRATCH}/one.csv
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 2 AND err MATCHES "^track_openni: no device: ")
  message(STATUS "ok: no device: ${err}")
elseif(rc EQUAL 0 AND EXISTS ${SCRATCH}/one.csv)
  message(STATUS "ok: a sensor is attached; one frame tracked")
else()
  message(SEND_ERROR "no device: exit code ${rc}, expected 2 and 'no device'\n${out}${err}")
endif()
live_expect(help 0 "usage: track_openni.*--oni FILE.*--mode M.*Exit status: 0 done, 1 error, 2 no device" ${openni} --help)
live_expect(missing_oni 1 "cannot open recording '${SCRATCH}/none.oni': no such file"
            ${openni} --oni ${SCRATCH}/none.oni)
file(WRITE ${SCRATCH}/junk.oni "not a recording\n")
live_expect(junk_oni 1 "cannot open recording '${SCRATCH}/junk.oni'" ${openni} --oni ${SCRATCH}/junk.oni)
live_expect(both 1 "give --device URI or --oni FILE, not both" ${openni} --device x --oni y)
live_expect(mode 1 "--mode must be realtime or deterministic, got 'fast'" ${openni} --mode fast)
live_expect(queue 1 "--queue must be in \\[1, 2\\], got 3" ${openni} --queue 3)
live_expect(unknown 1 "unknown option --colour" ${openni} --colour)
live_expect(camera 1 "${SCRATCH}/none.txt" ${openni} --camera ${SCRATCH}/none.txt)
