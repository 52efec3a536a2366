# train_detectors --find-heads trains nothing: each training option given with it must be
# refused (exit 1, a message naming the option and the usage hint), never silently ignored.
# --crop is a --find-heads option in [0, 2]. estimate_image --heads takes colour or
# silhouette only.
#   cmake -DTRAIN=path/to/train_detectors -DESTIMATE=path/to/estimate_image
#         -P train_detectors_find_heads_options.cmake

# expect_refused(program text args...): `program args` must exit 1 with `text` in stderr.
function(expect_refused program text)
  execute_process(COMMAND ${program} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out
                  ERROR_VARIABLE err)
  string(FIND "${err}" "${text}" at)
  if(NOT rc EQUAL 1 OR at EQUAL -1)
    message(FATAL_ERROR "${ARGN}: exit '${rc}', expected 1 with '${text}'\n${out}${err}")
  endif()
endfunction()

foreach(option output scenes test iterations rounds positions)
  if(option STREQUAL "output")
    set(value out.txt)
  else()
    set(value 5)
  endif()
  expect_refused(${TRAIN} "option --${option} is not used with --find-heads (see "
                 --find-heads 1 --quiet --${option} ${value})
endforeach()

# --heads names the head source of --find-heads: another value, or --heads without
# --find-heads, is refused naming the option.
foreach(args "--find-heads;1;--heads;skin" "--heads;colour;--output;out.txt")
  expect_refused(${TRAIN} "option --heads " ${args} --quiet)
endforeach()

# --crop cuts the scenes of --find-heads: a value outside [0, 2], or --crop without
# --find-heads, is refused naming the option.
foreach(args "--find-heads;1;--crop;3" "--find-heads;1;--crop;-0.5" "--crop;0.35;--output;out.txt")
  expect_refused(${TRAIN} "option --crop " ${args} --quiet)
endforeach()

# --crop 0 keeps the whole 320x240 scene; --crop 0.35 cuts each scene to its person's
# joints widened by 35 % of their extent: every side shorter than the scene's (the person
# stands inside the room), none under the 16 px floor.
foreach(crop 0 0.35)
  execute_process(COMMAND ${TRAIN} --find-heads 2 --crop ${crop} --quiet RESULT_VARIABLE rc
                  OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(REGEX MATCH "scenes: ([0-9.]+) x ([0-9.]+) px" line "${out}")
  if(NOT rc EQUAL 0 OR line STREQUAL "")
    message(FATAL_ERROR "--find-heads 2 --crop ${crop}: exit '${rc}', no scene size\n${out}${err}")
  endif()
  set(cols ${CMAKE_MATCH_1})
  set(rows ${CMAKE_MATCH_2})
  if(crop STREQUAL "0")
    if(NOT cols STREQUAL "320.0" OR NOT rows STREQUAL "240.0")
      message(FATAL_ERROR "--crop 0: scenes ${cols} x ${rows}, expected 320.0 x 240.0")
    endif()
  elseif(NOT cols LESS 320 OR NOT rows LESS 240 OR cols LESS 16 OR rows LESS 16)
    message(FATAL_ERROR "--crop ${crop}: scenes ${cols} x ${rows}, expected inside (16, 320) x (16, 240)")
  endif()
endforeach()

expect_refused(${ESTIMATE} "option --heads must be colour or silhouette, not 'skin' (see "
               --input missing.ppm --output out.csv --quiet --heads skin)
