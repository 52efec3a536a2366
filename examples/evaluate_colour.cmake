# The colour-video evaluation (thesis Fig. 3.12, Fig. 4.4/4.6) in one command:
#   cmake -DBUILD=build/release -P examples/evaluate_colour.cmake [-DFRAMES=60] [-DOUT=DIR]
# 1. make_data --colour-eval writes six 640x480 sequences (slow and fast arms, short and
#    long sleeves, subjects A and B, 16 posters on the wall) into OUT (default
#    BUILD/colour-eval) from fixed seeds;
# 2. track_colour --method forearm on each, scored by evaluate on the joints the forearm
#    tracker reports (elbows and hands; a joint succeeds within 15 px at 640 wide), and the share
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
                            --output ${OUT}/${name}/forearm.csv --head ${HEAD} --quiet
                    RESULT_VARIABLE rc)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "track_colour failed on ${photo}")
    endif()
    file(STRINGS ${OUT}/${name}/forearm.csv rows)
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
if(NOT FRAMES)
  set(FRAMES 60)
endif()
if(NOT FRAMES MATCHES "^[0-9]+$" OR FRAMES LESS 3)
  message(FATAL_ERROR "FRAMES must be a whole number >= 3, got '${FRAMES}'")
endif()
if(NOT OUT)
  set(OUT ${BUILD}/colour-eval)
endif()
file(MAKE_DIRECTORY ${OUT})
execute_process(COMMAND ${BUILD}/examples/make_data --colour-eval --frames ${FRAMES} --output ${OUT}
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "make_data --colour-eval failed (${rc})")
endif()
execute_process(COMMAND ${BUILD}/examples/make_data --colour-eval --list OUTPUT_VARIABLE listing)
string(REGEX MATCHALL "[A-Za-z_]+_[AB]  colour" names "${listing}")
set(arms "elbow_l,elbow_r,hand_l,hand_r")
foreach(entry IN LISTS names)
  string(REGEX REPLACE "  colour" "" name "${entry}")
  set(seq ${OUT}/${name})
  message(STATUS "== ${name}: forearm tracker (ch. 3)")
  execute_process(COMMAND ${BUILD}/examples/track_colour --input ${seq} --output ${seq}/forearm.csv
                          --states ${seq}/forearm_states.csv --quiet RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "track_colour --method forearm failed on ${seq}")
  endif()
  # The truth without camera.txt beside it: evaluate then scores (and picks Rank N by)
  # image errors, as colour has no depth; 15 px at 640 wide is --threshold 4.125 at 176.
  file(MAKE_DIRECTORY ${seq}/truth-2d)
  configure_file(${seq}/joints.csv ${seq}/truth-2d/joints.csv COPYONLY)
  set(score --truth ${seq}/truth-2d/joints.csv --width 640 --height 480 --threshold 4.125)
  execute_process(COMMAND ${BUILD}/examples/evaluate ${score} --estimate ${seq}/forearm.csv
                          --joints ${arms})
  file(STRINGS ${seq}/forearm_states.csv rows)
  list(REMOVE_AT rows 0)
  list(LENGTH rows total)
  foreach(state "tracking,lateral" "tracking,three_quarter" "tracking,pointing"
                "re_detecting,lateral" "lost,none")
    set(n 0)
    foreach(row IN LISTS rows)
      if(row MATCHES ",${state}$")
        math(EXPR n "${n} + 1")
      endif()
    endforeach()
    message(STATUS "   state ${state}: ${n} of ${total} arm-frames")
  endforeach()
  message(STATUS "== ${name}: tree sequence estimator (sec. 4.7), Rank 1 and Rank 10")
  execute_process(COMMAND ${BUILD}/examples/track_colour --input ${seq} --output ${seq}/tree.csv
                          --method tree --top 10 --quiet RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "track_colour --method tree failed on ${seq}")
  endif()
  execute_process(COMMAND ${BUILD}/examples/evaluate ${score} --estimate ${seq}/tree.csv --rank 10)
endforeach()
