# train_detectors --find-heads trains nothing: each training option given with it must be
# refused (exit 1, a message naming the option and the usage hint), never silently ignored.
# estimate_image --heads takes colour or silhouette only.
#   cmake -DTRAIN=path/to/train_detectors -DESTIMATE=path/to/estimate_image
#         -P train_detectors_find_heads_options.cmake
foreach(option output scenes test iterations rounds positions)
  if(option STREQUAL "output")
    set(value out.txt)
  else()
    set(value 5)
  endif()
  execute_process(COMMAND ${TRAIN} --find-heads 1 --quiet --${option} ${value}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 1)
    message(FATAL_ERROR "--find-heads with --${option}: exit '${rc}', expected 1\n${out}${err}")
  endif()
  string(FIND "${err}" "option --${option} is not used with --find-heads (see " at)
  if(at EQUAL -1)
    message(FATAL_ERROR "--find-heads with --${option}: the option is not named\n${err}")
  endif()
endforeach()

# --heads names the head source of --find-heads: another value, or --heads without
# --find-heads, is refused naming the option.
foreach(args "--find-heads;1;--heads;skin" "--heads;colour;--output;out.txt")
  execute_process(COMMAND ${TRAIN} ${args} --quiet RESULT_VARIABLE rc OUTPUT_VARIABLE out
                  ERROR_VARIABLE err)
  if(NOT rc EQUAL 1)
    message(FATAL_ERROR "${args}: exit '${rc}', expected 1\n${out}${err}")
  endif()
  string(FIND "${err}" "option --heads " at)
  if(at EQUAL -1)
    message(FATAL_ERROR "${args}: --heads is not named\n${err}")
  endif()
endforeach()

execute_process(COMMAND ${ESTIMATE} --input missing.ppm --output out.csv --quiet --heads skin
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
string(FIND "${err}" "option --heads must be colour or silhouette, not 'skin' (see " at)
if(NOT rc EQUAL 1 OR at EQUAL -1)
  message(FATAL_ERROR "estimate_image --heads skin: exit '${rc}', expected 1 naming --heads\n${out}${err}")
endif()
