# Synthetic time-of-flight sequences driven by real human motion: the arm and body
# actions of the UTKinect-Action3D skeleton recordings (Xia, Chen and Aggarwal, CVPR
# Workshops 2012), each retargeted onto one of the subjects A-E and rendered by
# make_data --utkinect. Not bundled: the recordings are not ours to redistribute.
#   cmake -DBUILD=build/release -DUTKINECT=DIR [-DFRAMES=40]
#         [-DACTIONS="waveHands;clapHands;throw;push;pull;carry;walk"]
#         [-DSUBJECTS=presets|random] [-DSEED=S] [-DOUTPUT=DIR] -P examples/make_real_motions.cmake
# Writes BUILD/real_motions/<action>_sNN_eNN/ (camera.txt, model.txt, depth/, joints.csv):
# the first FRAMES recorded frames of each labelled action of every recording in the
# folder. SUBJECTS=presets (the default) puts recording sNN on subject A-E in turn;
# SUBJECTS=random puts every sequence on its own random subject of sim/population.hpp,
# in its own random room and up to 0.3 m off the optical axis (make_data
# --random-subject), the k-th sequence written (k = 0, 1, ...) drawn from
# SEED * 100000 + k (SEED a whole number in [0, 10^9], default 1), into
# BUILD/real_motions_random unless OUTPUT names another folder. Evaluate them with
#   cmake -DBUILD=build/release -DDATA=build/release/real_motions -P examples/evaluate_range.cmake
cmake_policy(VERSION 3.20)
if(NOT BUILD)
  set(BUILD ${CMAKE_CURRENT_LIST_DIR}/../build/release)
endif()
get_filename_component(BUILD ${BUILD} ABSOLUTE)
if(NOT EXISTS ${BUILD}/examples/make_data)
  message(FATAL_ERROR "BUILD must be a build folder holding examples/make_data (cmake --build it first), got '${BUILD}'")
endif()
if(NOT UTKINECT OR NOT EXISTS ${UTKINECT}/actionLabel.txt)
  message(FATAL_ERROR "UTKINECT must be the UTKinect-Action3D skeleton folder (with actionLabel.txt), got '${UTKINECT}'")
endif()
if(NOT DEFINED FRAMES)
  set(FRAMES 40)
endif()
if(NOT FRAMES MATCHES "^[1-9][0-9]*$")
  message(FATAL_ERROR "FRAMES must be a whole number >= 1, got '${FRAMES}'")
endif()
if(NOT ACTIONS)
  set(ACTIONS waveHands clapHands throw push pull carry walk)
endif()
if(NOT SUBJECTS)
  set(SUBJECTS presets)
endif()
if(NOT SUBJECTS STREQUAL "presets" AND NOT SUBJECTS STREQUAL "random")
  message(FATAL_ERROR "SUBJECTS must be 'presets' (A-E in turn) or 'random' (sim/population.hpp), got '${SUBJECTS}'")
endif()
if(NOT DEFINED SEED OR SEED STREQUAL "")
  set(SEED 1)
endif()
if(NOT SEED MATCHES "^(0|[1-9][0-9]*)$" OR SEED GREATER 1000000000)
  message(FATAL_ERROR "SEED must be a whole number in [0, 1000000000], got '${SEED}'")
endif()
if(OUTPUT)
  get_filename_component(OUT ${OUTPUT} ABSOLUTE)
elseif(SUBJECTS STREQUAL "random")
  set(OUT ${BUILD}/real_motions_random)
else()
  set(OUT ${BUILD}/real_motions)
endif()
# Written into a staging folder that replaces OUT only when it is complete: a call that
# fails (no recordings, a make_data error) leaves an earlier OUT as it was.
set(STAGE ${OUT}.partial)
file(REMOVE_RECURSE ${STAGE})
file(MAKE_DIRECTORY ${STAGE})
set(subjects A B C D E)
file(STRINGS ${UTKINECT}/actionLabel.txt labels)
set(recording "")
set(count 0)
foreach(line IN LISTS labels)
  string(STRIP "${line}" line)
  if(line MATCHES "^(s([0-9][0-9])_e[0-9][0-9])$")
    set(recording ${CMAKE_MATCH_1})
    if(NOT EXISTS ${UTKINECT}/joints_${recording}.txt)
      set(recording "")  # labelled, but its skeletons are not in the folder
      continue()
    endif()
    math(EXPR subject_index "(${CMAKE_MATCH_2} - 1) % 5")
    list(GET subjects ${subject_index} subject)
  elseif(line MATCHES "^([A-Za-z]+): *([0-9]+) +([0-9]+)$" AND recording)
    set(action ${CMAKE_MATCH_1})
    set(first ${CMAKE_MATCH_2})
    math(EXPR length "${CMAKE_MATCH_3} - ${CMAKE_MATCH_2} + 1")
    if(NOT action IN_LIST ACTIONS)
      continue()
    endif()
    set(frames ${FRAMES})
    if(length LESS frames)
      set(frames ${length})
    endif()
    set(scratch ${STAGE}/.scratch)
    file(REMOVE_RECURSE ${scratch})
    if(SUBJECTS STREQUAL "random")
      math(EXPR subject_seed "${SEED} * 100000 + ${count}")
      set(subject_args --random-subject ${subject_seed})
    else()
      set(subject_args --subject ${subject})
    endif()
    execute_process(COMMAND ${BUILD}/examples/make_data --output ${scratch} --utkinect ${UTKINECT}/joints_${recording}.txt
                            --start ${first} ${subject_args} --frames ${frames}
                    RESULT_VARIABLE rc ERROR_VARIABLE log)
    if(NOT rc EQUAL 0)
      file(REMOVE_RECURSE ${STAGE})
      message(FATAL_ERROR "make_data ${recording} ${action}: ${log}")
    endif()
    file(RENAME ${scratch}/real_utkinect ${STAGE}/${action}_${recording})
    file(REMOVE_RECURSE ${scratch})
    math(EXPR count "${count} + 1")
  endif()
endforeach()
if(count EQUAL 0)
  file(REMOVE_RECURSE ${STAGE})
  message(FATAL_ERROR "UTKINECT holds no joints_sNN_eNN.txt of a recording actionLabel.txt labels with one of "
                      "ACTIONS (${ACTIONS}): '${UTKINECT}'")
endif()
file(REMOVE_RECURSE ${OUT})
file(RENAME ${STAGE} ${OUT})
message("wrote ${count} sequences of up to ${FRAMES} frames into ${OUT}")
