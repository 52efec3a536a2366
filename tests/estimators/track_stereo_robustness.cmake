# track_stereo on the bundled stereo sequence and on broken ones: a clear message and exit
# code 1, or "no pose" rows (NaN) for frames it cannot use, never a crash.
#   cmake -DTRACK=track_stereo -DDATA=examples/data/stereo/SAPt_slow_A -DSCRATCH=dir
#         -P track_stereo_robustness.cmake
file(REMOVE_RECURSE ${SCRATCH})
file(MAKE_DIRECTORY ${SCRATCH})

# expect(name exit_code text args...): runs the tracker and checks its exit code and that
# stderr, stdout or the written CSV (SCRATCH/name.csv) contains text.
function(expect name code text)
  execute_process(COMMAND ${TRACK} --output ${SCRATCH}/${name}.csv ${ARGN}
                  RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_VARIABLE out)
  set(haystack "${out}${err}")
  if(EXISTS ${SCRATCH}/${name}.csv)
    file(READ ${SCRATCH}/${name}.csv csv)
    string(APPEND haystack "${csv}")
  endif()
  if(NOT rc STREQUAL "${code}")
    message(FATAL_ERROR "${name}: exit ${rc}, expected ${code}\n${haystack}")
  endif()
  string(FIND "${haystack}" "${text}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "${name}: expected '${text}' in\n${haystack}")
  endif()
  message(STATUS "ok: ${name}")
endfunction()

# A stereo sequence of one 8-bit disparity frame (maxval 255) of `samples`.
function(make_sequence name width height samples)
  file(MAKE_DIRECTORY ${SCRATCH}/${name}/disparity)
  math(EXPR cx "${width} / 2")
  math(EXPR cy "${height} / 2")
  file(WRITE ${SCRATCH}/${name}/camera.txt "${width} ${height} 100 100 ${cx} ${cy}\n")
  file(WRITE ${SCRATCH}/${name}/stereo.txt "baseline 0.12\ndisparity_scale 16\n")
  file(WRITE ${SCRATCH}/${name}/disparity/000000.pgm "P5\n${width} ${height}\n255\n${samples}")
endfunction()

# The bundled sequence (6 frames, 160x120): eight joints a frame, no pelvis, a pose each.
expect(bundled 0 "6 frames, head from depth" --input ${DATA} --heads depth --quiet)
file(STRINGS ${SCRATCH}/bundled.csv rows)
list(LENGTH rows count)
if(NOT count EQUAL 49)
  message(FATAL_ERROR "bundled: expected a header and 6 x 8 rows, got ${count} lines")
endif()
file(READ ${SCRATCH}/bundled.csv csv)
if(csv MATCHES "pelvis" OR csv MATCHES "nan")
  message(FATAL_ERROR "bundled: a pelvis row or a frame without a pose:\n${csv}")
endif()
# With rgb/: the colour head finder (auto), and the ranked layout with --top.
expect(colour 0 "head from colour" --input ${DATA} --quiet)
expect(ranked 0 "frame,rank,joint,u,v,z" --input ${DATA} --heads depth --top 4 --quiet)
file(STRINGS ${SCRATCH}/ranked.csv ranked_rows REGEX "^0,4,hand_r,")
list(LENGTH ranked_rows ranked_count)
if(NOT ranked_count EQUAL 1)
  message(FATAL_ERROR "ranked: frame 0 has no rank-4 candidate")
endif()
# Same seed, same output; one thread or two, same output.
expect(threads 0 "6 frames" --input ${DATA} --heads depth --threads 2 --quiet)
file(READ ${SCRATCH}/threads.csv threads_csv)
if(NOT threads_csv STREQUAL csv)
  message(FATAL_ERROR "threads: two threads wrote another estimate than one")
endif()

# A disparity of 1/16 px everywhere (nothing nearer than hundreds of metres): no head, a
# NaN row for every joint, exit 0.
string(ASCII 1 one)
string(REPEAT "${one}" 1200 far)
make_sequence(far 40 30 "${far}")
expect(far 0 "0,hand_r,nan,nan,nan" --input ${SCRATCH}/far --quiet)
expect(far_summary 0 "1 frame(s) without a pose" --input ${SCRATCH}/far --quiet)
# No disparity folder.
file(MAKE_DIRECTORY ${SCRATCH}/no_disparity)
file(COPY ${DATA}/camera.txt ${DATA}/stereo.txt DESTINATION ${SCRATCH}/no_disparity)
expect(no_disparity 1 "no disparity/ folder" --input ${SCRATCH}/no_disparity)
# stereo.txt without a baseline, with a bad one, missing.
make_sequence(no_baseline 40 30 "${far}")
file(WRITE ${SCRATCH}/no_baseline/stereo.txt "disparity_scale 16\n")
expect(no_baseline 1 "no baseline" --input ${SCRATCH}/no_baseline)
make_sequence(bad_baseline 40 30 "${far}")
file(WRITE ${SCRATCH}/bad_baseline/stereo.txt "baseline -1\n")
expect(bad_baseline 1 "baseline must be > 0" --input ${SCRATCH}/bad_baseline)
make_sequence(no_stereo 40 30 "${far}")
file(REMOVE ${SCRATCH}/no_stereo/stereo.txt)
expect(no_stereo 1 "stereo.txt': no such file" --input ${SCRATCH}/no_stereo)
# Frames of different sizes: the second frame is smaller than camera.txt says.
make_sequence(sizes 40 30 "${far}")
string(REPEAT "${one}" 300 small)
file(WRITE ${SCRATCH}/sizes/disparity/000001.pgm "P5\n20 15\n255\n${small}")
expect(sizes 1 "000001.pgm' is 20x15 but camera.txt says 40x30" --input ${SCRATCH}/sizes --quiet)
# Truncated frame data, no frames at all, bad options.
make_sequence(truncated 40 30 "abc")
expect(truncated 1 "truncated" --input ${SCRATCH}/truncated)
file(MAKE_DIRECTORY ${SCRATCH}/empty/disparity)
file(COPY ${DATA}/camera.txt ${DATA}/stereo.txt DESTINATION ${SCRATCH}/empty)
expect(empty 1 "no 000000.pgm" --input ${SCRATCH}/empty)
expect(bad_particles 1 "--particles" --input ${DATA} --particles 0)
expect(bad_top 1 "--top must not exceed --particles" --input ${DATA} --particles 10 --top 20)
expect(bad_heads 1 "--heads must be auto, depth or colour" --input ${DATA} --heads face)
expect(colour_without_rgb 1 "--heads colour needs" --input ${SCRATCH}/far --heads colour)
expect(no_input 1 "not a directory" --input ${SCRATCH}/absent)
expect(help 0 "usage:" --help)
