# Outputs of the programs are written whole or not at all:
#  - a killed track_depth (SIGKILL mid-run) leaves its previous output untouched and
#    OUT.partial holding whole frames (9 rows each) of what it finished;
#  - --output /dev/full, and a folder no file can be created in, exit non-zero naming the file;
#  - an output inside the input folder or onto an input file is refused before any work.
#   cmake -DTRACK=... -DEVALUATE=... -DVIEW=... -DDATA=examples/data -DSCRATCH=dir
#         -P interrupted_outputs.cmake
file(REMOVE_RECURSE ${SCRATCH})
set(source ${DATA}/depth/TAM_slow_A)
# A long sequence: the bundled frames repeated, 480 frames in all.
set(long ${SCRATCH}/long)
file(MAKE_DIRECTORY ${long}/depth)
file(COPY ${source}/camera.txt DESTINATION ${long})
file(GLOB frames ${source}/depth/*.pgm)
list(LENGTH frames count)
foreach(i RANGE 479)
  math(EXPR k "${i} % ${count}")
  list(GET frames ${k} frame)
  string(LENGTH "00000${i}" n)
  math(EXPR start "${n} - 6")
  string(SUBSTRING "00000${i}" ${start} 6 name)
  file(COPY_FILE ${frame} ${long}/depth/${name}.pgm)
endforeach()

function(expect_failure text)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_VARIABLE out)
  if(rc EQUAL 0)
    message(FATAL_ERROR "${ARGN}: exit 0, expected an error\n${err}")
  endif()
  string(FIND "${err}" "${text}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "${ARGN}: expected '${text}' in stderr, got\n${err}")
  endif()
endfunction()

# Killed (SIGKILL) once OUT.partial holds two frames, whatever the build's speed: the
# previous output stays, OUT.partial holds whole frames.
set(out ${SCRATCH}/joints.csv)
file(WRITE ${out} "previous\n")
execute_process(
  COMMAND ${CMAKE_COMMAND} -E env OUT=${out} sh -c [[
"$@" & pid=$!
i=0
while [ $i -lt 1200 ]; do
  n=$(cat "$OUT.partial" 2>/dev/null | wc -l)
  [ "$n" -ge 19 ] && break
  kill -0 $pid 2>/dev/null || exit 3
  sleep 0.1
  i=$((i + 1))
done
kill -9 $pid
wait $pid
exit 0]] kill_after_two_frames ${TRACK} --input ${long} --output ${out} --quiet
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "track_depth ended before it could be killed (exit ${rc})")
endif()
file(READ ${out} previous)
if(NOT previous STREQUAL "previous\n")
  message(FATAL_ERROR "the killed run changed its output:\n${previous}")
endif()
file(STRINGS ${out}.partial lines)
list(LENGTH lines n)
math(EXPR rows "${n} - 1")
math(EXPR rest "${rows} % 9")
list(GET lines 0 header)
file(READ ${out}.partial partial)
string(LENGTH "${partial}" length)
math(EXPR last "${length} - 1")
string(SUBSTRING "${partial}" ${last} 1 tail)
if(NOT header STREQUAL "frame,joint,u,v,z" OR rows LESS 9 OR NOT rest EQUAL 0
   OR NOT tail STREQUAL "\n")
  message(FATAL_ERROR "OUT.partial should hold whole frames, has ${rows} rows:\n${partial}")
endif()

# Write errors: /dev/full and a folder where no file can be created.
expect_failure("'/dev/full'" ${TRACK} --input ${source} --output /dev/full --quiet
               --iterations-scale 0.05)
expect_failure("'/dev/full'" ${EVALUATE} --truth ${source}/joints.csv --estimate
               ${source}/joints.csv --csv /dev/full)
expect_failure("'/dev/full'" ${EVALUATE} --truth ${source}/joints.csv --estimate
               ${source}/joints.csv --frames-csv /dev/full)
expect_failure("'/dev/full'" ${VIEW} --input ${source} --output /dev/full)
expect_failure("cannot be opened for writing" ${TRACK} --input ${source} --output
               /proc/articulate.csv --quiet --iterations-scale 0.05)

# Outputs onto inputs are refused, and the inputs are unchanged.
file(COPY ${source} DESTINATION ${SCRATCH})
set(copy ${SCRATCH}/TAM_slow_A)
file(SHA256 ${copy}/joints.csv before)
expect_failure("inside the input folder" ${TRACK} --input ${copy} --output ${copy}/joints.csv
               --quiet)
expect_failure("inside the input folder" ${TRACK} --input ${copy} --output ${copy}/camera.txt
               --quiet)
expect_failure("a file this run reads" ${EVALUATE} --truth ${copy}/joints.csv --estimate
               ${source}/joints.csv --csv ${copy}/joints.csv)
expect_failure("inside the input folder" ${VIEW} --input ${copy} --output
               ${copy}/depth/000000.pgm)
file(SHA256 ${copy}/joints.csv after)
if(NOT before STREQUAL after)
  message(FATAL_ERROR "an input was changed")
endif()

# The other trackers and the photograph estimator: /dev/full and an unwritable folder fail
# naming the file; a run that fails part-way (a broken frame) or is killed leaves the
# previous output as it was; an output inside the input folder is refused (track_stereo,
# estimate_image).
if(TRACK_STEREO AND TRACK_COLOUR AND ESTIMATE_IMAGE)
  set(stereo ${DATA}/stereo/SAPt_slow_A)
  set(colour ${DATA}/colour/TAM_short_sleeves_A)
  expect_failure("'/dev/full'" ${TRACK_STEREO} --input ${stereo} --output /dev/full --quiet)
  expect_failure("'/dev/full'" ${TRACK_COLOUR} --input ${colour} --output /dev/full --quiet)
  expect_failure("'/dev/full'" ${ESTIMATE_IMAGE} --input ${colour}/rgb/000000.ppm --output
                 /dev/full --quiet)
  expect_failure("cannot be opened for writing" ${TRACK_STEREO} --input ${stereo} --output
                 /proc/articulate.csv --quiet)
  expect_failure("cannot be opened for writing" ${TRACK_COLOUR} --input ${colour} --output
                 /proc/articulate.csv --quiet)
  expect_failure("cannot be opened for writing" ${ESTIMATE_IMAGE} --input
                 ${colour}/rgb/000000.ppm --output /proc/articulate.csv --quiet)

  # A broken third frame: the run fails after two frames, the previous output stays and
  # no temporary file is left beside it.
  set(broken ${SCRATCH}/broken)
  file(COPY ${colour}/camera.txt DESTINATION ${broken}/colour)
  file(COPY ${stereo}/camera.txt ${stereo}/stereo.txt DESTINATION ${broken}/stereo)
  file(MAKE_DIRECTORY ${broken}/colour/rgb ${broken}/stereo/disparity)
  foreach(i 0 1 2)
    file(COPY_FILE ${colour}/rgb/00000${i}.ppm ${broken}/colour/rgb/00000${i}.ppm)
    file(COPY_FILE ${stereo}/disparity/00000${i}.pgm ${broken}/stereo/disparity/00000${i}.pgm)
  endforeach()
  file(WRITE ${broken}/colour/rgb/000002.ppm "P6\n640 480\n255\nxyz")
  file(WRITE ${broken}/stereo/disparity/000002.pgm "P5\n320 240\n65535\nxyz")
  file(MAKE_DIRECTORY ${broken}/out)
  foreach(kind colour stereo)
    file(WRITE ${broken}/out/${kind}.csv "previous\n")
  endforeach()
  expect_failure("truncated" ${TRACK_COLOUR} --input ${broken}/colour --output
                 ${broken}/out/colour.csv --quiet)
  expect_failure("truncated" ${TRACK_STEREO} --input ${broken}/stereo --output
                 ${broken}/out/stereo.csv --heads depth --quiet)
  foreach(kind colour stereo)
    file(READ ${broken}/out/${kind}.csv previous)
    if(NOT previous STREQUAL "previous\n")
      message(FATAL_ERROR "the failed ${kind} run changed its output:\n${previous}")
    endif()
  endforeach()
  file(GLOB left ${broken}/out/.*)
  if(left)
    message(FATAL_ERROR "a failed run left temporary files: ${left}")
  endif()

  # Killed (SIGKILL) mid-run: track_stereo on the bundled disparity frames looped to 600
  # frames, killed once its temporary output exists; the previous output stays.
  set(looped ${SCRATCH}/stereo_loop)
  file(COPY ${stereo}/camera.txt ${stereo}/stereo.txt DESTINATION ${looped})
  file(MAKE_DIRECTORY ${looped}/disparity)
  file(GLOB disparities ${stereo}/disparity/*.pgm)
  list(LENGTH disparities count)
  foreach(i RANGE 599)
    math(EXPR k "${i} % ${count}")
    list(GET disparities ${k} frame)
    string(LENGTH "00000${i}" n)
    math(EXPR start "${n} - 6")
    string(SUBSTRING "00000${i}" ${start} 6 name)
    file(CREATE_LINK ${frame} ${looped}/disparity/${name}.pgm COPY_ON_ERROR)
  endforeach()
  file(MAKE_DIRECTORY ${SCRATCH}/killed)
  set(out ${SCRATCH}/killed/stereo.csv)
  file(WRITE ${out} "previous\n")
  execute_process(
    COMMAND ${CMAKE_COMMAND} -E env DIR=${SCRATCH}/killed sh -c [[
"$@" & pid=$!
i=0
while [ $i -lt 1200 ]; do
  ls -a "$DIR" | grep -q '^\.stereo\.csv\.tmp\.' && break
  kill -0 $pid 2>/dev/null || exit 3
  sleep 0.1
  i=$((i + 1))
done
sleep 0.3
kill -0 $pid 2>/dev/null || exit 3
kill -9 $pid
wait $pid
exit 0]] kill_mid_run ${TRACK_STEREO} --input ${looped} --output ${out} --heads depth --quiet
    RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "track_stereo ended before it could be killed (exit ${rc})")
  endif()
  file(READ ${out} previous)
  if(NOT previous STREQUAL "previous\n")
    message(FATAL_ERROR "the killed track_stereo run changed its output:\n${previous}")
  endif()

  # Outputs inside the input folder are refused and the inputs unchanged.
  file(COPY ${stereo} DESTINATION ${SCRATCH})
  file(SHA256 ${SCRATCH}/SAPt_slow_A/joints.csv before)
  expect_failure("inside the input folder" ${TRACK_STEREO} --input ${SCRATCH}/SAPt_slow_A
                 --output ${SCRATCH}/SAPt_slow_A/joints.csv --quiet)
  expect_failure("inside the input folder" ${ESTIMATE_IMAGE} --input ${SCRATCH}/SAPt_slow_A/rgb
                 --output ${SCRATCH}/SAPt_slow_A/rgb/estimate.csv --quiet)
  file(SHA256 ${SCRATCH}/SAPt_slow_A/joints.csv after)
  if(NOT before STREQUAL after OR EXISTS ${SCRATCH}/SAPt_slow_A/rgb/estimate.csv)
    message(FATAL_ERROR "an input folder was changed")
  endif()
endif()
