# track_colour on bad and degenerate input: a clear message and a non-zero exit for an
# empty folder, frames of different sizes and bad flags; for a readable sequence without
# skin or a head, exit 0 with nan rows for every joint of every frame.
#   cmake -DTRACK=path/to/track_colour -DSCRATCH=dir -P track_colour_robustness.cmake
if(NOT TRACK OR NOT SCRATCH)
  message(FATAL_ERROR "usage: cmake -DTRACK=track_colour -DSCRATCH=dir -P track_colour_robustness.cmake")
endif()
file(REMOVE_RECURSE ${SCRATCH})
file(MAKE_DIRECTORY ${SCRATCH}/empty/rgb ${SCRATCH}/sizes/rgb ${SCRATCH}/grey/rgb)

function(expect_failure what pattern)
  execute_process(COMMAND ${TRACK} ${ARGN} RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
  if(rc EQUAL 0)
    message(FATAL_ERROR "${what}: expected a failure, got exit 0")
  endif()
  if(NOT err MATCHES "${pattern}")
    message(FATAL_ERROR "${what}: expected a message matching '${pattern}', got '${err}'")
  endif()
endfunction()

# Frames: binary PPM written as text (every byte 'A' = 65, a plain grey).
file(WRITE ${SCRATCH}/grey/rgb/000000.ppm "P6\n4 3\n255\nAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAA")
file(WRITE ${SCRATCH}/grey/rgb/000001.ppm "P6\n4 3\n255\nAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAA")
file(WRITE ${SCRATCH}/sizes/rgb/000000.ppm "P6\n4 3\n255\nAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAA")
file(WRITE ${SCRATCH}/sizes/rgb/000001.ppm "P6\n2 2\n255\nAAAAAAAAAAAA")

expect_failure("empty folder" "no frames" --input ${SCRATCH}/empty --output ${SCRATCH}/e.csv)
expect_failure("missing folder" "not a folder" --input ${SCRATCH}/nothing --output ${SCRATCH}/e.csv)
expect_failure("frame sizes" "2x2, but the frames before are 4x3" --input ${SCRATCH}/sizes
               --output ${SCRATCH}/s.csv --quiet)
expect_failure("bad method" "--method" --input ${SCRATCH}/grey --output ${SCRATCH}/g.csv --method x)
expect_failure("bad top" "top" --input ${SCRATCH}/grey --output ${SCRATCH}/g.csv --top 0)
expect_failure("no input" "input" --output ${SCRATCH}/g.csv)
expect_failure("bad redetect interval" "redetect-interval" --input ${SCRATCH}/grey
               --output ${SCRATCH}/g.csv --redetect-interval 0)
expect_failure("redetect interval not a number" "redetect-interval" --input ${SCRATCH}/grey
               --output ${SCRATCH}/g.csv --redetect-interval two)
expect_failure("output inside input" "inside the input folder" --input ${SCRATCH}/grey
               --output ${SCRATCH}/grey/g.csv)
expect_failure("states inside input" "inside the input folder" --input ${SCRATCH}/grey
               --output ${SCRATCH}/g.csv --states ${SCRATCH}/grey/s.csv)
expect_failure("states onto output" "must be different files" --input ${SCRATCH}/grey
               --output ${SCRATCH}/g.csv --states ${SCRATCH}/g.csv)
if(EXISTS ${SCRATCH}/grey/g.csv OR EXISTS ${SCRATCH}/grey/s.csv)
  message(SEND_ERROR "a refused output was written inside the input folder")
endif()

foreach(method forearm tree)
  execute_process(COMMAND ${TRACK} --input ${SCRATCH}/grey --output ${SCRATCH}/${method}.csv
                          --method ${method} --quiet RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${method} on a frame without skin or head: exit ${rc}: ${err}")
  endif()
  file(STRINGS ${SCRATCH}/${method}.csv rows)
  list(LENGTH rows n)
  if(NOT n EQUAL 19)
    message(FATAL_ERROR "${method}: expected the header and 2 x 9 rows, got ${n} lines")
  endif()
  list(GET rows 0 header)
  if(NOT header STREQUAL "frame,joint,u,v,z")
    message(FATAL_ERROR "${method}: header '${header}'")
  endif()
  list(REMOVE_AT rows 0)
  foreach(row IN LISTS rows)
    if(NOT row MATCHES ",nan,nan,nan$")
      message(FATAL_ERROR "${method}: expected a nan row (lost: no head, no skin), got '${row}'")
    endif()
  endforeach()
endforeach()
execute_process(COMMAND ${TRACK} --input ${SCRATCH}/grey --output ${SCRATCH}/top.csv --method tree
                        --top 3 --quiet RESULT_VARIABLE rc)
file(STRINGS ${SCRATCH}/top.csv rows)
list(GET rows 0 header)
list(GET rows 1 first)
if(NOT rc EQUAL 0 OR NOT header STREQUAL "frame,rank,joint,u,v,z" OR NOT first MATCHES "^0,1,top_head,nan")
  message(FATAL_ERROR "--top: exit ${rc}, header '${header}', first row '${first}'")
endif()
message(STATUS "track_colour robustness: all cases behaved")
