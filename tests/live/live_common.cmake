# What the live-sensor test scripts (tests/live/*.cmake) share.

# live_expect(<name> <exit code> <regex on stdout+stderr> <program> args...): runs the
# program, fails the test (SEND_ERROR) on another exit code or output; sets
# <name>_output to stdout+stderr in the caller.
function(live_expect name code regex)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  set(text "${out}${err}")
  if(NOT rc STREQUAL "${code}")
    message(SEND_ERROR "${name}: exit code ${rc}, expected ${code}\n${text}")
  elseif(NOT text MATCHES "${regex}")
    message(SEND_ERROR "${name}: output does not match '${regex}'\n${text}")
  else()
    message(STATUS "ok: ${name}")
  endif()
  set(${name}_output "${text}" PARENT_SCOPE)
endfunction()

# live_success(<out> <evaluate> <truth joints.csv> <estimate csv> <camera.txt>): the success
# rate evaluate prints ("success rate 0.917 (11 of 12 frames)") into <out>.
function(live_success out evaluate truth estimate camera)
  execute_process(COMMAND ${evaluate} --truth ${truth} --estimate ${estimate} --camera ${camera}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE text ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 OR NOT text MATCHES "success rate ([0-9.]+) \\(([0-9]+) of ([0-9]+) frames\\)")
    message(FATAL_ERROR "evaluate ${estimate}: exit code ${rc}\n${text}${err}")
  endif()
  set(${out} ${CMAKE_MATCH_1} PARENT_SCOPE)
  set(${out}_frames ${CMAKE_MATCH_2} PARENT_SCOPE)
endfunction()

# live_summary(<prefix> <text>): track_kinect's closing line "N frames received in ...
# T tracked (...), P without a pose, D dropped, X discarded at the end" into
# <prefix>_received, _tracked, _no_pose, _dropped, _discarded.
function(live_summary prefix text)
  if(NOT text MATCHES "([0-9]+) frames received in [^,]*, ([0-9]+) tracked \\([^)]*\\), ([0-9]+) without a pose, ([0-9]+) dropped, ([0-9]+) discarded at the end; latency median [0-9.e+-]+ ms, p95 [0-9.e+-]+ ms")
    message(FATAL_ERROR "${prefix}: no summary line with latency and drops in:\n${text}")
  endif()
  set(${prefix}_received ${CMAKE_MATCH_1} PARENT_SCOPE)
  set(${prefix}_tracked ${CMAKE_MATCH_2} PARENT_SCOPE)
  set(${prefix}_no_pose ${CMAKE_MATCH_3} PARENT_SCOPE)
  set(${prefix}_dropped ${CMAKE_MATCH_4} PARENT_SCOPE)
  set(${prefix}_discarded ${CMAKE_MATCH_5} PARENT_SCOPE)
endfunction()

# live_pose_frames(<out> <joints.csv>): the frames with a pose (no NaN in their rows),
# as a list.
function(live_pose_frames out csv)
  file(STRINGS ${csv} rows)
  list(REMOVE_AT rows 0)
  set(with "")
  set(without "")
  foreach(row IN LISTS rows)
    string(REGEX MATCH "^[0-9]+" f "${row}")
    if(row MATCHES "[Nn][Aa][Nn]")
      list(APPEND without ${f})
    else()
      list(APPEND with ${f})
    endif()
  endforeach()
  list(REMOVE_DUPLICATES with)
  list(REMOVE_DUPLICATES without)
  foreach(f IN LISTS without)
    list(REMOVE_ITEM with ${f})
  endforeach()
  set(${out} ${with} PARENT_SCOPE)
endfunction()
