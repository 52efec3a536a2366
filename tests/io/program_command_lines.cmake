# Every example program on a bad command line: an unknown option, a stray word and a number
# that overflows its type must each exit 1 with a message naming the option or word and
# ending with the usage hint "(see NAME --help)"; --help must exit 0 and print the usage.
#   cmake -DPROGRAMS="track_depth=PATH;evaluate=PATH;..." -DDATA=examples/data
#         -DSCRATCH=dir -P program_command_lines.cmake
file(REMOVE_RECURSE ${SCRATCH})
file(MAKE_DIRECTORY ${SCRATCH})
set(sequence ${DATA}/depth/TAM_slow_A)
# A joints.csv with no camera.txt beside it, so evaluate reads --width.
file(COPY ${sequence}/joints.csv DESTINATION ${SCRATCH}/nocamera)
set(huge 99999999999999999999999)

# expect_failure(name text args...): runs program `name` with args; it must exit 1 and its
# stderr must contain `text` followed by the usage hint " (see NAME --help)".
function(expect_failure name text)
  execute_process(COMMAND ${${name}} ${ARGN} RESULT_VARIABLE rc ERROR_VARIABLE err
                  OUTPUT_VARIABLE out)
  if(NOT rc EQUAL 1)
    message(FATAL_ERROR "${name} ${ARGN}: exit '${rc}', expected 1\n${out}${err}")
  endif()
  string(FIND "${err}" "${text}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "${name} ${ARGN}: expected '${text}' in stderr, got\n${err}")
  endif()
  string(FIND "${err}" " (see ${name} --help)" hint)
  if(hint LESS at)
    message(FATAL_ERROR "${name} ${ARGN}: no usage hint '(see ${name} --help)' after '${text}':\n${err}")
  endif()
endfunction()

list(LENGTH PROGRAMS program_count)
message(STATUS "${program_count} programs")
foreach(entry IN LISTS PROGRAMS)
  string(REPLACE "=" ";" pair "${entry}")
  list(GET pair 0 name)
  list(GET pair 1 path)
  set(${name} ${path})
  expect_failure(${name} "unknown option --bogus" --bogus 1)
  expect_failure(${name} "unknown option --iteration-scale" --iteration-scale 0.05)
  expect_failure(${name} "unexpected argument 'stray'" stray)
  expect_failure(${name} "unexpected argument 'extra'" --help extra)
  expect_failure(${name} "option --help given twice" --help --help)
  execute_process(COMMAND ${path} --help RESULT_VARIABLE rc OUTPUT_VARIABLE out
                  ERROR_VARIABLE err)
  string(LENGTH "${out}" printed)
  if(NOT rc EQUAL 0 OR printed LESS 20)
    message(FATAL_ERROR "${name} --help: exit '${rc}', ${printed} bytes of usage\n${out}${err}")
  endif()
endforeach()

# Overflow, with otherwise valid inputs so the program reaches the number.
expect_failure(track_depth "option --seed is out of range" --input ${sequence}
               --output ${SCRATCH}/t.csv --seed ${huge})
expect_failure(track_depth "option --threads" --input ${sequence} --output ${SCRATCH}/t.csv
               --threads -${huge})
expect_failure(evaluate "option --width is out of range" --truth ${SCRATCH}/nocamera/joints.csv
               --estimate ${SCRATCH}/nocamera/joints.csv --width ${huge})
expect_failure(evaluate "option --threshold needs a finite number" --truth
               ${sequence}/joints.csv --estimate ${sequence}/joints.csv --threshold 1e999)
expect_failure(view_sequence "option --scale is out of range" --input ${sequence}
               --output ${SCRATCH}/v.ppm --scale ${huge})
expect_failure(view_sequence "option --scale must be in [1, 16]" --input ${sequence}
               --output ${SCRATCH}/v.ppm --scale 4294967298)
expect_failure(make_data "option --frames is out of range" --output ${SCRATCH}/data
               --frames ${huge})
expect_failure(search_image "option --top is out of range" --top ${huge})
set(stereo ${DATA}/stereo/SAPt_slow_A)
set(colour ${DATA}/colour/TAM_short_sleeves_A)
expect_failure(track_stereo "option --particles is out of range" --input ${stereo}
               --output ${SCRATCH}/s.csv --particles ${huge})
expect_failure(track_colour "option --top is out of range" --input ${colour}
               --output ${SCRATCH}/c.csv --top ${huge})
expect_failure(estimate_image "option --top is out of range" --input ${colour}/rgb
               --output ${SCRATCH}/e.csv --top ${huge})
expect_failure(fakenect_convert "option --fps needs a finite number" --input ${sequence}
               --output ${SCRATCH}/fakenect --fps 1e999)
expect_failure(soak_range_tracker "option --frames is out of range" --input ${sequence}
               --frames ${huge})
