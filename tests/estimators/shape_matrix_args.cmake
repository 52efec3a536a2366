# examples/shape_matrix.cmake (Fig. 8.4) on bad arguments: each stops with a message naming
# the argument before running or removing anything; the tracker arguments every evaluation
# script shares (examples/common/evaluation_args.cmake) become their track_depth options;
# then a small matrix (subjects B and C, a short schedule) runs and writes its tables.
#   cmake -DBUILD=build_dir -DSOURCE=source_dir -DSCRATCH=dir -P shape_matrix_args.cmake
# (A list value given to fails() is written with "\;": its arguments pass through ARGN.)
file(REMOVE_RECURSE ${SCRATCH})
file(MAKE_DIRECTORY ${SCRATCH}/empty ${SCRATCH}/no_build ${SCRATCH}/wrong/SAPr_slow_A)
file(WRITE ${SCRATCH}/wrong/SAPr_slow_A/joints.csv "")
file(WRITE ${SCRATCH}/wrong/SAPr_slow_A/model.txt "subject B\n")

# fails(text args...): cmake -P shape_matrix.cmake with the args exits non-zero saying text.
function(fails text)
  execute_process(COMMAND ${CMAKE_COMMAND} ${ARGN} -P ${SOURCE}/examples/shape_matrix.cmake
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(REPLACE "\n" " " flat "${err}")
  string(REGEX REPLACE " +" " " flat "${flat}")
  if(rc EQUAL 0 OR NOT flat MATCHES "${text}")
    message(FATAL_ERROR "shape_matrix.cmake ${ARGN}: expected a failure saying '${text}', got exit ${rc}\n${err}")
  endif()
endfunction()

# A failed call leaves an earlier call's output alone (a marker stands for it).
set(out ${SCRATCH}/out)
file(WRITE ${out}/marker "")
fails("BUILD must be a build folder" -DBUILD=${SCRATCH}/no_build -DOUT=${out})
fails("SEEDS must be whole numbers" -DBUILD=${BUILD} -DOUT=${out} -DSEEDS=one)
fails("SEEDS must be whole numbers" -DBUILD=${BUILD} -DOUT=${out} "-DSEEDS=1\;-2")
fails("SUBJECTS must be subject names" -DBUILD=${BUILD} -DOUT=${out} "-DSUBJECTS=A\;estimated")
fails("SUBJECTS must be subject names" -DBUILD=${BUILD} -DOUT=${out} "-DSUBJECTS=A\;B-C")
fails("DATA holds no sequence of subject Z" -DBUILD=${BUILD} -DOUT=${out} "-DSUBJECTS=A\;Z")
fails("DATA holds no sequence of subject A" -DBUILD=${BUILD} -DOUT=${out} -DDATA=${SCRATCH}/empty)
fails("DATA must be a folder" -DBUILD=${BUILD} -DOUT=${out} -DDATA=${SCRATCH}/none)
fails("should say 'subject A', says 'subject B'" -DBUILD=${BUILD} -DOUT=${out} -DDATA=${SCRATCH}/wrong
      -DSUBJECTS=A)
fails("CALIBRATE must be a whole number" -DBUILD=${BUILD} -DOUT=${out} -DCALIBRATE=-1)
fails("CALIBRATE must be a whole number" -DBUILD=${BUILD} -DOUT=${out} -DCALIBRATE=abc)
fails("ITERATIONS_SCALE must be a positive number" -DBUILD=${BUILD} -DOUT=${out} -DITERATIONS_SCALE=fast)
fails("ITERATIONS_SCALE must be a positive number" -DBUILD=${BUILD} -DOUT=${out} -DITERATIONS_SCALE=0)
fails("ITERATIONS_SCALE must be a positive number" -DBUILD=${BUILD} -DOUT=${out} -DITERATIONS_SCALE=0.0)
fails("SHOULDER_CAP must be a number" -DBUILD=${BUILD} -DOUT=${out} -DSHOULDER_CAP=)
fails("SHOULDER_CAP must be a number" -DBUILD=${BUILD} -DOUT=${out} -DSHOULDER_CAP=-1)
fails("SHOULDER_CAP must be a number" -DBUILD=${BUILD} -DOUT=${out} -DSHOULDER_CAP=4.5)
fails("HAND_OVERREACH must be a number" -DBUILD=${BUILD} -DOUT=${out} -DHAND_OVERREACH=)
fails("HAND_OVERREACH must be a number" -DBUILD=${BUILD} -DOUT=${out} -DHAND_OVERREACH=half)
fails("HAND_OVERREACH must be a number" -DBUILD=${BUILD} -DOUT=${out} -DHAND_OVERREACH=-0.5)
fails("HAND_OVERREACH must be a number" -DBUILD=${BUILD} -DOUT=${out} -DHAND_OVERREACH=1.5)
fails("STEP_PATIENCE must be a whole number" -DBUILD=${BUILD} -DOUT=${out} -DSTEP_PATIENCE=)
fails("STEP_PATIENCE must be a whole number" -DBUILD=${BUILD} -DOUT=${out} -DSTEP_PATIENCE=-5)
fails("STEP_PATIENCE must be a whole number" -DBUILD=${BUILD} -DOUT=${out} -DSTEP_PATIENCE=1e3)
fails("STEP_PATIENCE must be a whole number" -DBUILD=${BUILD} -DOUT=${out} -DSTEP_PATIENCE=100001)
if(NOT EXISTS ${out}/marker)
  message(FATAL_ERROR "a failed shape_matrix.cmake call removed OUT")
endif()

# Every tracker argument becomes its track_depth option, in order, and an unset one none.
include(${SOURCE}/examples/common/evaluation_args.cmake)
function(expect_tracker_args expected)
  articulate_tracker_args(got)
  if(NOT "${got}" STREQUAL "${expected}")
    message(FATAL_ERROR "articulate_tracker_args gave '${got}', expected '${expected}'")
  endif()
endfunction()
expect_tracker_args("")
function(all_set)  # a function's scope keeps these out of the rest of the script
  set(ROW_STEP 2)
  set(REINIT_RATIO 1.5)
  set(JUMP_FRAMES 0)
  set(ITERATIONS_SCALE 0.5)
  set(SHOULDER_CAP 0)
  set(HAND_OVERREACH 1)
  set(STEP_PATIENCE 200)
  expect_tracker_args("--row-step;2;--reinitialise-ratio;1.5;--jump-frames;0;--iterations-scale;0.5;--shoulder-cap;0;--hand-overreach;1;--step-patience;200")
endfunction()
all_set()
function(patience_zero)
  set(STEP_PATIENCE 0)
  expect_tracker_args("--step-patience;0")
endfunction()
patience_zero()

# A small matrix: every cell of B, C x B, C, estimated in the CSV, the SVG and the table.
execute_process(COMMAND ${CMAKE_COMMAND} -DBUILD=${BUILD} -DOUT=${out} "-DSUBJECTS=B;C"
                        -DITERATIONS_SCALE=0.05 -DCALIBRATE=2 -P ${SOURCE}/examples/shape_matrix.cmake
                RESULT_VARIABLE rc OUTPUT_VARIABLE stdout ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "shape_matrix.cmake on B, C: exit ${rc}\n${err}")
endif()
if(EXISTS ${out}/marker)
  message(FATAL_ERROR "shape_matrix.cmake did not empty OUT")
endif()
file(STRINGS ${out}/matrix.csv rows)
list(LENGTH rows count)
if(NOT count EQUAL 7)  # the header and 2 x 3 cells
  message(FATAL_ERROR "matrix.csv has ${count} lines, expected 7:\n${rows}")
endif()
foreach(cell "B,B,1,5," "B,C,1,5," "B,estimated,1,5," "C,B,1,5," "C,C,1,5," "C,estimated,1,5,")
  string(FIND "${rows}" "${cell}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "matrix.csv lacks '${cell}...':\n${rows}")
  endif()
endforeach()
file(READ ${out}/matrix.txt table)
file(READ ${out}/matrix.svg svg)
file(READ ${out}/evaluate.txt report)
file(STRINGS ${out}/shapes.csv shapes)
list(LENGTH shapes shape_rows)
if(NOT table MATCHES "success rate\nseq.model +B +C +estimated\nB +[0-9.]+ +[0-9.]+ +[0-9.]+\nC "
   OR NOT svg MATCHES "^<svg .*</svg>\n$" OR NOT report MATCHES "Fig. 8.4"
   OR NOT shape_rows EQUAL 5)  # the header, B and C true and estimated
  message(FATAL_ERROR "shape_matrix.cmake output incomplete:\n${table}\n${shape_rows} shapes.csv rows")
endif()
