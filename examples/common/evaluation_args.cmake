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

# articulate_checked_arg(ARGS NAME FLAG PATTERN MAX ZERO WHAT): when the script argument
# NAME is set, its value must match PATTERN, be at most MAX (no bound: "") and, unless ZERO
# is ON, not be zero; FLAG and the value are then appended to the list ARGS. Stops with
# "NAME must be WHAT, got '<value>'" otherwise.
function(articulate_checked_arg list_var name flag pattern max zero what)
  if(NOT DEFINED ${name})
    return()
  endif()
  set(value "${${name}}")
  if(NOT value MATCHES "${pattern}" OR (NOT max STREQUAL "" AND value GREATER max)
     OR (NOT zero AND value EQUAL 0))
    message(FATAL_ERROR "${name} must be ${what}, got '${value}'")
  endif()
  set(${list_var} ${${list_var}} ${flag} ${value} PARENT_SCOPE)
endfunction()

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
  # A number's text: digits with at most one decimal point, no sign or exponent.
  set(number "^[0-9]*\\.?[0-9]+$")
  articulate_checked_arg(args ITERATIONS_SCALE --iterations-scale "${number}" "" OFF
                         "a positive number")
  articulate_checked_arg(args SHOULDER_CAP --shoulder-cap "${number}" 4 ON "a number in [0, 4]")
  articulate_checked_arg(args HAND_OVERREACH --hand-overreach "${number}" 1 ON
                         "a number in [0, 1]")
  articulate_checked_arg(args STEP_PATIENCE --step-patience "^(0|[1-9][0-9]*)$" 100000 ON
                         "a whole number in [0, 100000]")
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
