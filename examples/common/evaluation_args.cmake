# What the evaluation scripts (evaluate_range.cmake, evaluate_kinect.cmake,
# evaluate_heldout.cmake, evaluate_colour.cmake, evaluate_stereo.cmake) share.
#
# articulate_require_build(): BUILD (default: build/release of the source tree) made
# absolute; stops naming BUILD unless it holds examples/track_depth and examples/evaluate.
macro(articulate_require_build)
  if(NOT BUILD)
    set(BUILD ${CMAKE_CURRENT_LIST_DIR}/../build/release)
  endif()
  get_filename_component(BUILD ${BUILD} ABSOLUTE)
  if(NOT EXISTS ${BUILD}/examples/track_depth OR NOT EXISTS ${BUILD}/examples/evaluate)
    message(FATAL_ERROR "BUILD must be a build folder holding examples/track_depth and examples/evaluate "
                        "(cmake --build it first), got '${BUILD}'")
  endif()
endmacro()

# articulate_tracker_args(out): track_depth's tracker options from the script's
# arguments: ROW_STEP (--row-step), REINIT_RATIO (--reinitialise-ratio), JUMP_FRAMES
# (--jump-frames), ITERATIONS_SCALE (--iterations-scale), SHOULDER_CAP (--shoulder-cap)
# HAND_OVERREACH (--hand-overreach) and STEP_PATIENCE (--step-patience); unset ones keep
# the tracker's defaults.
function(articulate_tracker_args out)
  set(args "")
  if(ROW_STEP)
    list(APPEND args --row-step ${ROW_STEP})
  endif()
  if(DEFINED REINIT_RATIO)
    list(APPEND args --reinitialise-ratio ${REINIT_RATIO})
  endif()
  if(DEFINED JUMP_FRAMES)
    list(APPEND args --jump-frames ${JUMP_FRAMES})
  endif()
  if(DEFINED ITERATIONS_SCALE)
    if(NOT ITERATIONS_SCALE MATCHES "^[0-9]*\\.?[0-9]+$" OR ITERATIONS_SCALE EQUAL 0)
      message(FATAL_ERROR "ITERATIONS_SCALE must be a positive number, got '${ITERATIONS_SCALE}'")
    endif()
    list(APPEND args --iterations-scale ${ITERATIONS_SCALE})
  endif()
  if(DEFINED SHOULDER_CAP)
    if(NOT SHOULDER_CAP MATCHES "^[0-9]*\\.?[0-9]+$" OR SHOULDER_CAP GREATER 4)
      message(FATAL_ERROR "SHOULDER_CAP must be a number in [0, 4], got '${SHOULDER_CAP}'")
    endif()
    list(APPEND args --shoulder-cap ${SHOULDER_CAP})
  endif()
  if(DEFINED HAND_OVERREACH)
    if(NOT HAND_OVERREACH MATCHES "^[0-9]*\\.?[0-9]+$" OR HAND_OVERREACH GREATER 1)
      message(FATAL_ERROR "HAND_OVERREACH must be a number in [0, 1], got '${HAND_OVERREACH}'")
    endif()
    list(APPEND args --hand-overreach ${HAND_OVERREACH})
  endif()
  if(DEFINED STEP_PATIENCE)
    if(NOT STEP_PATIENCE MATCHES "^(0|[1-9][0-9]*)$" OR STEP_PATIENCE GREATER 100000)
      message(FATAL_ERROR "STEP_PATIENCE must be a whole number in [0, 100000], got '${STEP_PATIENCE}'")
    endif()
    list(APPEND args --step-patience ${STEP_PATIENCE})
  endif()
  set(${out} ${args} PARENT_SCOPE)
endfunction()

# articulate_whole_number(NAME DEFAULT MIN MAX): the script argument NAME (DEFAULT when
# unset) must be a whole number in [MIN, MAX]; stops naming NAME otherwise.
macro(articulate_whole_number name default min max)
  if(NOT DEFINED ${name} OR "${${name}}" STREQUAL "")
    set(${name} ${default})
  endif()
  if(NOT "${${name}}" MATCHES "^(0|[1-9][0-9]*)$" OR ${name} LESS ${min} OR ${name} GREATER ${max})
    message(FATAL_ERROR "${name} must be a whole number in [${min}, ${max}], got '${${name}}'")
  endif()
endmacro()

# articulate_seed_list(NAME): the script argument NAME, if set, must be whole numbers
# (track_depth --seed values) separated by ';' or ',' (a comma survives being passed on
# to another script); NAME becomes their ';' list. Stops naming NAME otherwise.
function(articulate_seed_list name)
  string(REPLACE "," ";" seeds "${${name}}")
  foreach(seed IN LISTS seeds)
    if(NOT seed MATCHES "^(0|[1-9][0-9]*)$")
      message(FATAL_ERROR "${name} must be whole numbers separated by ';' or ',', got '${${name}}'")
    endif()
  endforeach()
  set(${name} "${seeds}" PARENT_SCOPE)
endfunction()
