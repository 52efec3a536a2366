# The colour-video evaluation (thesis Fig. 3.12, Fig. 4.4/4.6) in one command:
#   cmake -DBUILD=build/release -P examples/evaluate_colour.cmake [-DFRAMES=60] [-DOUT=DIR]
#         [-DSEED=S] [-DREDETECT_INTERVAL=N]
# -DSEED=S (1..1000000; default 0, the standard set) generates a held-out set instead: the
# same six motions and sleeves from other seeds, each on a random subject with a random skin
# tone and shirt colour (make_data --colour-eval --seed S), into BUILD/colour-eval-S<S>.
# 1. make_data --colour-eval writes six 640x480 sequences (slow and fast arms, short and
#    long sleeves, subjects A and B, 16 posters on the wall) into OUT (default
#    BUILD/colour-eval) from fixed seeds;
# 2. track_colour --method forearm on each, scored by evaluate on the joints the forearm
#    tracker reports (elbows and hands; a joint succeeds within 15 px at 640 wide; the totals
#    count joint-frames, and arm-frames whose elbow and hand both succeed), and the share
#    of arm-frames in each tracking state and model (Fig. 3.12(c));
# 3. track_colour --method tree --top 10 on each, scored by evaluate at Rank 1 and Rank 10.
# With -DPHOTOS=DIR (a folder of annotated photographs: rgb/NAME.ppm, joints2d.csv,
# torso.csv, as evaluate_image reads them) only the photographs are scored instead: each
# photograph as a one-frame sequence, whose frame is a detection (eq. 3.2, the best forearm
# per arm); its elbows and hand centres (scored as the wrists) go to evaluate_image
# (within 0.2 torso lengths). Needs examples/evaluate_image.
if(NOT BUILD)
  set(BUILD ${CMAKE_CURRENT_LIST_DIR}/../build/release)
endif()
get_filename_component(BUILD ${BUILD} ABSOLUTE)
foreach(tool make_data track_colour evaluate)
  if(NOT EXISTS ${BUILD}/examples/${tool})
    message(FATAL_ERROR "BUILD must be a build folder holding examples/${tool} (cmake --build it "
                        "first), got '${BUILD}'")
  endif()
endforeach()
if(PHOTOS)
  get_filename_component(PHOTOS ${PHOTOS} ABSOLUTE)
  if(NOT EXISTS ${PHOTOS}/joints2d.csv OR NOT EXISTS ${PHOTOS}/torso.csv OR NOT EXISTS ${BUILD}/examples/evaluate_image)
    message(FATAL_ERROR "PHOTOS must hold rgb/*.ppm, joints2d.csv and torso.csv, and BUILD "
                        "examples/evaluate_image; got '${PHOTOS}'")
  endif()
  if(NOT OUT)
    set(OUT ${BUILD}/colour-photos)
  endif()
  if(NOT HEAD)
    set(HEAD finder)  # -DHEAD=blob|finder: track_colour --head
  endif()
  file(REMOVE_RECURSE ${OUT})
  file(GLOB photos ${PHOTOS}/rgb/*.ppm)
  set(estimate "image,person,rank,joint,u,v,score\n")
  foreach(photo IN LISTS photos)
    get_filename_component(name ${photo} NAME_WE)
    file(MAKE_DIRECTORY ${OUT}/${name}/rgb)
    configure_file(${photo} ${OUT}/${name}/rgb/000000.ppm COPYONLY)
    execute_process(COMMAND ${BUILD}/examples/track_colour --input ${OUT}/${name}
                            --output ${OUT}/${name}-forearm.csv --head ${HEAD} --quiet
                    RESULT_VARIABLE rc)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "track_colour failed on ${photo}")
    endif()
    file(STRINGS ${OUT}/${name}-forearm.csv rows)
    foreach(row IN LISTS rows)
      if(row MATCHES "^0,(elbow_l|elbow_r|hand_l|hand_r|shoulder_l|shoulder_r),([^,]+),([^,]+),")
        string(REPLACE "hand" "wrist" joint ${CMAKE_MATCH_1})
        if(NOT CMAKE_MATCH_2 STREQUAL "nan")
          string(APPEND estimate "${name},1,1,${joint},${CMAKE_MATCH_2},${CMAKE_MATCH_3},0\n")
        endif()
      endif()
    endforeach()
  endforeach()
  file(WRITE ${OUT}/estimate.csv "${estimate}")
  execute_process(COMMAND ${BUILD}/examples/evaluate_image --truth ${PHOTOS}/joints2d.csv
                          --torso ${PHOTOS}/torso.csv --estimate ${OUT}/estimate.csv --per-image)
  return()
endif()
include(${CMAKE_CURRENT_LIST_DIR}/common/evaluation_args.cmake)
articulate_whole_number(FRAMES 60 3 100000)
articulate_whole_number(SEED 0 0 1000000)
# -DREDETECT_INTERVAL=N: track_colour --redetect-interval N (unset: the tracker's default).
set(redetect "")
articulate_checked_arg(redetect REDETECT_INTERVAL --redetect-interval "^[0-9]+$" 1000 OFF
                       "a whole number in [1, 1000]")
if(NOT OUT)
  if(SEED EQUAL 0)
    set(OUT ${BUILD}/colour-eval)
  else()
    set(OUT ${BUILD}/colour-eval-S${SEED})
  endif()
endif()
file(MAKE_DIRECTORY ${OUT})
execute_process(COMMAND ${BUILD}/examples/make_data --colour-eval --seed ${SEED} --frames ${FRAMES}
                        --output ${OUT} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "make_data --colour-eval --seed ${SEED} failed (${rc})")
endif()
execute_process(COMMAND ${BUILD}/examples/make_data --colour-eval --seed ${SEED} --list
                OUTPUT_VARIABLE listing)
string(REGEX MATCHALL "[A-Za-z0-9_]+  colour" names "${listing}")
set(arms "elbow_l,elbow_r,hand_l,hand_r")
macro(bump var)  # a counter from 0
  if(NOT DEFINED ${var})
    set(${var} 0)
  endif()
  math(EXPR ${var} "${${var}} + 1")
endmacro()
foreach(entry IN LISTS names)
  string(REGEX REPLACE "  colour" "" name "${entry}")
  set(seq ${OUT}/${name})
  set(sleeves short_sleeves)
  if(name MATCHES "_long_")
    set(sleeves long_sleeves)
  endif()
  set(res ${OUT}/${name}-)  # results beside the sequence: track_colour refuses outputs inside it
  message(STATUS "== ${name}: forearm tracker (ch. 3)")
  execute_process(COMMAND ${BUILD}/examples/track_colour --input ${seq} --output ${res}forearm.csv
                          --states ${res}forearm_states.csv ${redetect} --quiet
                  RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "track_colour --method forearm failed on ${seq}")
  endif()
  # Colour has no depth (z = nan): evaluate scores image errors and picks Rank N by the
  # image error; 15 px at 640 wide is --threshold 4.125 (px at 176 wide).
  set(score --truth ${seq}/joints.csv --threshold 4.125)
  execute_process(COMMAND ${BUILD}/examples/evaluate ${score} --estimate ${res}forearm.csv
                          --joints ${arms} --frames-csv ${res}forearm_frames.csv)
  # Fig. 3.12(b): each elbow and hand's error by the state and model of its arm.
  file(STRINGS ${res}forearm_states.csv state_rows)
  list(REMOVE_AT state_rows 0)
  foreach(row IN LISTS state_rows)
    string(REPLACE "," ";" f "${row}")
    list(GET f 0 frame)
    list(GET f 1 arm)
    list(GET f 2 state)
    list(GET f 3 model)
    set(state_${arm}_${frame} "${state}_${model}")
  endforeach()
  file(STRINGS ${res}forearm_frames.csv frame_rows)
  list(REMOVE_AT frame_rows 0)
  foreach(row IN LISTS frame_rows)
    string(REPLACE "," ";" f "${row}")
    list(GET f 1 frame)
    # An arm-frame counts when the arm's elbow and hand are both within 15 px.
    foreach(arm_columns "11;13" "12;14")
      list(GET arm_columns 0 elbow_column)
      list(GET arm_columns 1 hand_column)
      list(GET f ${elbow_column} elbow_err)
      list(GET f ${hand_column} hand_err)
      bump(n_arm_frames)
      if(NOT elbow_err MATCHES "nan|inf" AND NOT hand_err MATCHES "nan|inf" AND
         elbow_err LESS_EQUAL 15 AND hand_err LESS_EQUAL 15)
        bump(ok_arm_frames)
      endif()
    endforeach()
    foreach(pair "11;elbow_l;left" "12;elbow_r;right" "13;hand_l;left" "14;hand_r;right")
      list(GET pair 0 column)
      list(GET pair 1 joint)
      list(GET pair 2 arm)
      list(GET f ${column} err)
      set(key ${state_${arm}_${frame}})
      foreach(bucket ${joint} ${key} ${sleeves} all)
        bump(n_${bucket})
        if(NOT err STREQUAL "nan" AND NOT err STREQUAL "inf" AND err LESS_EQUAL 15)
          bump(ok_${bucket})
        endif()
      endforeach()
      bump(n_${name}_${joint})
      if(NOT err STREQUAL "nan" AND NOT err STREQUAL "inf" AND err LESS_EQUAL 15)
        bump(ok_${name}_${joint})
      endif()
    endforeach()
  endforeach()
  set(line "   within 15 px:")
  foreach(joint elbow_l elbow_r hand_l hand_r)
    if(NOT DEFINED ok_${name}_${joint})
      set(ok_${name}_${joint} 0)
    endif()
    string(APPEND line " ${joint} ${ok_${name}_${joint}}/${n_${name}_${joint}}")
  endforeach()
  message(STATUS "${line}")
  file(STRINGS ${res}forearm_states.csv rows)
  list(REMOVE_AT rows 0)
  list(LENGTH rows total)
  foreach(state "tracking,lateral" "tracking,three_quarter" "tracking,pointing"
                "re_detecting,lateral" "re_detecting,pointing" "lost,none")
    set(n 0)
    foreach(row IN LISTS rows)
      if(row MATCHES ",${state}$")
        math(EXPR n "${n} + 1")
      endif()
    endforeach()
    message(STATUS "   state ${state}: ${n} of ${total} arm-frames")
  endforeach()
  message(STATUS "== ${name}: tree sequence estimator (sec. 4.7), Rank 1 and Rank 10")
  execute_process(COMMAND ${BUILD}/examples/track_colour --input ${seq} --output ${res}tree.csv
                          --method tree --top 10 --quiet RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "track_colour --method tree failed on ${seq}")
  endif()
  execute_process(COMMAND ${BUILD}/examples/evaluate ${score} --estimate ${res}tree.csv --rank 10)
endforeach()
# The forearm tracker over all sequences (Fig. 3.12(a, b)).
message(STATUS "== forearm tracker, all sequences: joint-frames within 15 px")
foreach(bucket all short_sleeves long_sleeves elbow_l elbow_r hand_l hand_r tracking_lateral
               tracking_three_quarter tracking_pointing re_detecting_lateral re_detecting_pointing
               lost_none)
  if(NOT n_${bucket})
    set(n_${bucket} 0)
  endif()
  if(NOT ok_${bucket})
    set(ok_${bucket} 0)
  endif()
  message(STATUS "   ${bucket}: ${ok_${bucket}} of ${n_${bucket}}")
endforeach()
if(NOT ok_arm_frames)
  set(ok_arm_frames 0)
endif()
message(STATUS "== forearm tracker, all sequences: arm-frames with elbow and hand within 15 px: "
               "${ok_arm_frames} of ${n_arm_frames}")
