# The chapter-6 stereo arm tracker evaluated as Fig. 6.8: Rank 1 and Rank N mean image and
# depth errors per joint and per frame, and the success rate (the largest error of the
# eight joints the model has under 15 px at 176 wide, scaled to the width).
#   cmake -DBUILD=build/release [-DFRAMES=40] [-DSEED=1] [-DTOP=64] [-DPARTICLES=N]
#         [-DLAYERS=L] [-DUTKINECT=DIR] [-DACTIONS="waveHands;clapHands;throw;push;pull"]
#         [-DMOTION_SEED=1] -P examples/evaluate_stereo.cmake
# 1. make_data --stereo-eval writes four 320x240 stereo sequences of FRAMES (1..1000,
#    default 40) frames into BUILD/stereo-eval (waving, pointing, two arms, a subject off
#    the axis; two with rgb/, two without), from fixed seeds, regenerated on every call.
# 2. With UTKINECT (the UTKinect-Action3D skeleton folder with actionLabel.txt), the first
#    FRAMES frames of every labelled action of ACTIONS in every recording are retargeted
#    onto a random subject each (make_data --utkinect --random-subject --stereo; the k-th
#    sequence from MOTION_SEED * 100000 + k) into BUILD/stereo-utkinect/<action>_<rec>.
# 3. track_stereo on every sequence (--seed SEED, default 1; --top TOP, default 64;
#    PARTICLES, LAYERS when given) into BUILD/evaluation-stereo[-utkinect]/, then
#    evaluate --joints (no pelvis) --per-frame: the Rank 1 and Rank TOP tables, per
#    category and per frame, written to evaluation.txt there too.
cmake_policy(VERSION 3.20)
if(NOT BUILD)
  set(BUILD ${CMAKE_CURRENT_LIST_DIR}/../build/release)
endif()
get_filename_component(BUILD ${BUILD} ABSOLUTE)
foreach(program make_data track_stereo evaluate)
  if(NOT EXISTS ${BUILD}/examples/${program})
    message(FATAL_ERROR "BUILD must be a build folder holding examples/make_data, examples/track_stereo "
                        "and examples/evaluate (cmake --build it first), got '${BUILD}'")
  endif()
endforeach()
include(${CMAKE_CURRENT_LIST_DIR}/common/evaluation_args.cmake)
articulate_whole_number(FRAMES 40 1 1000)
articulate_whole_number(SEED 1 0 1000000000)
articulate_whole_number(MOTION_SEED 1 0 1000000000)
articulate_whole_number(TOP 64 1 100000)
set(tracker_args --seed ${SEED} --top ${TOP} --quiet)
if(DEFINED PARTICLES AND NOT PARTICLES STREQUAL "")
  articulate_whole_number(PARTICLES 200 1 100000)
  list(APPEND tracker_args --particles ${PARTICLES})
endif()
if(DEFINED LAYERS AND NOT LAYERS STREQUAL "")
  articulate_whole_number(LAYERS 8 1 100)
  list(APPEND tracker_args --layers ${LAYERS})
endif()
if(DEFINED UTKINECT AND NOT UTKINECT STREQUAL "")
  get_filename_component(UTKINECT ${UTKINECT} ABSOLUTE)
  if(NOT EXISTS ${UTKINECT}/actionLabel.txt)
    message(FATAL_ERROR "UTKINECT must be the UTKinect-Action3D skeleton folder (with actionLabel.txt), got '${UTKINECT}'")
  endif()
endif()
if(NOT ACTIONS)
  set(ACTIONS waveHands clapHands throw push pull)
endif()
set(joints top_head,lower_neck,shoulder_l,shoulder_r,elbow_l,elbow_r,hand_l,hand_r)

# evaluate_folders(<name> <output folder> <sequence folders...>): track and evaluate.
function(evaluate_folders name out)
  file(REMOVE_RECURSE ${out})
  file(MAKE_DIRECTORY ${out})
  set(list_text "")
  foreach(seq IN LISTS ARGN)
    get_filename_component(label ${seq} NAME)
    if(label STREQUAL "real_utkinect")
      get_filename_component(parent ${seq} DIRECTORY)
      get_filename_component(label ${parent} NAME)
    endif()
    string(REGEX REPLACE "_.*" "" category ${label})
    execute_process(COMMAND ${BUILD}/examples/track_stereo --input ${seq} --output ${out}/${label}.csv
                            ${tracker_args}
                    RESULT_VARIABLE rc ERROR_VARIABLE log)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "track_stereo on ${seq}: ${log}")
    endif()
    string(STRIP "${log}" log)
    message("${label}: ${log}")
    string(APPEND list_text "truth=${seq}/joints.csv estimate=${label}.csv category=${category}\n")
  endforeach()
  file(WRITE ${out}/list.txt "${list_text}")
  execute_process(COMMAND ${BUILD}/examples/evaluate --list ${out}/list.txt --joints ${joints} --per-frame
                          --csv ${out}/summary.csv --frames-csv ${out}/frames.csv
                  RESULT_VARIABLE rc OUTPUT_VARIABLE report ERROR_VARIABLE log)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "evaluate on ${out}/list.txt: ${log}")
  endif()
  file(WRITE ${out}/evaluation.txt "${report}")
  message("==== ${name} (Rank 1 and Rank ${TOP}; ${out}/evaluation.txt)\n${report}")
endfunction()

# 1. The generated stereo sequences.
set(data ${BUILD}/stereo-eval)
file(REMOVE_RECURSE ${data}.partial)
execute_process(COMMAND ${BUILD}/examples/make_data --stereo-eval --frames ${FRAMES} --output ${data}.partial
                RESULT_VARIABLE rc ERROR_VARIABLE log)
if(NOT rc EQUAL 0)
  file(REMOVE_RECURSE ${data}.partial)
  message(FATAL_ERROR "make_data --stereo-eval: ${log}")
endif()
file(REMOVE_RECURSE ${data})
file(RENAME ${data}.partial ${data})
file(GLOB sequences LIST_DIRECTORIES true ${data}/*)
list(SORT sequences)
evaluate_folders("generated stereo sequences (${FRAMES} frames each)" ${BUILD}/evaluation-stereo ${sequences})

# 2. The UTKinect motions on random subjects.
if(UTKINECT)
  set(real ${BUILD}/stereo-utkinect)
  file(REMOVE_RECURSE ${real})
  file(STRINGS ${UTKINECT}/actionLabel.txt labels)
  set(recording "")
  set(count 0)
  set(real_sequences "")
  foreach(line IN LISTS labels)
    string(STRIP "${line}" line)
    if(line MATCHES "^(s[0-9][0-9]_e[0-9][0-9])$")
      set(recording ${CMAKE_MATCH_1})
      if(NOT EXISTS ${UTKINECT}/joints_${recording}.txt)
        set(recording "")
      endif()
    elseif(line MATCHES "^([A-Za-z]+): *([0-9]+) +([0-9]+)$" AND recording)
      set(action ${CMAKE_MATCH_1})
      set(first ${CMAKE_MATCH_2})
      if(NOT action IN_LIST ACTIONS)
        continue()
      endif()
      math(EXPR subject_seed "${MOTION_SEED} * 100000 + ${count}")
      set(out ${real}/${action}_${recording})
      execute_process(COMMAND ${BUILD}/examples/make_data --utkinect ${UTKINECT}/joints_${recording}.txt
                              --start ${first} --frames ${FRAMES} --random-subject ${subject_seed} --stereo
                              --output ${out}
                      RESULT_VARIABLE rc ERROR_VARIABLE log)
      if(NOT rc EQUAL 0)
        message(FATAL_ERROR "make_data --utkinect ${recording} (${action}): ${log}")
      endif()
      list(APPEND real_sequences ${out}/real_utkinect)
      math(EXPR count "${count} + 1")
    endif()
  endforeach()
  if(count EQUAL 0)
    message(FATAL_ERROR "no labelled action of '${ACTIONS}' with its recording in '${UTKINECT}'")
  endif()
  message("wrote ${count} UTKinect stereo sequences of up to ${FRAMES} frames into ${real}")
  evaluate_folders("UTKinect motions on random subjects (${count} sequences)" ${BUILD}/evaluation-stereo-utkinect
                   ${real_sequences})
endif()
