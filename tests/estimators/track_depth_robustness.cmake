# track_depth on broken and degenerate sequences: it must exit with a clear message or
# report "no pose" rows (NaN) and go on, never crash.
#   cmake -DTRACK=track_depth -DSCRATCH=dir -P track_depth_robustness.cmake
file(REMOVE_RECURSE ${SCRATCH})

function(make_sequence name camera width height samples)
  file(MAKE_DIRECTORY ${SCRATCH}/${name}/depth)
  file(WRITE ${SCRATCH}/${name}/camera.txt "${camera}\n")
  file(WRITE ${SCRATCH}/${name}/depth/000000.pgm "P5\n${width} ${height}\n255\n${samples}")
endfunction()

# expect(name exit_code text): runs the tracker on SCRATCH/name and checks its exit code
# and that stderr (or the written CSV) contains text.
function(expect name code text)
  execute_process(COMMAND ${TRACK} --input ${SCRATCH}/${name} --output ${SCRATCH}/${name}.csv --quiet
                          --iterations-scale 0.05
                  RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_VARIABLE out)
  if(NOT rc STREQUAL "${code}")
    message(FATAL_ERROR "${name}: exit ${rc}, expected ${code}\n${err}")
  endif()
  set(haystack "${err}")
  if(EXISTS ${SCRATCH}/${name}.csv)
    file(READ ${SCRATCH}/${name}.csv csv)
    string(APPEND haystack "${csv}")
  endif()
  string(FIND "${haystack}" "${text}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "${name}: expected '${text}' in\n${haystack}")
  endif()
endfunction()

# A 1x1 frame: no pose, a NaN row for every joint.
make_sequence(tiny "1 1 1 1 0 0" 1 1 "A")
expect(tiny 0 "0,hand_r,nan,nan,nan")
# camera.txt disagrees with the frames.
make_sequence(mismatch "176 144 200 200 87.5 71.5" 1 1 "A")
expect(mismatch 1 "camera.txt says 176x144")
# A frame of noise (every byte a different 'depth' in millimetres) and a saturated one.
string(RANDOM LENGTH 192 ALPHABET "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz" noise)
make_sequence(noise "16 12 20 20 7.5 5.5" 16 12 "${noise}")
expect(noise 0 "frame,joint,u,v,z")
string(REPEAT "~" 192 saturated)
make_sequence(saturated "16 12 20 20 7.5 5.5" 16 12 "${saturated}")
expect(saturated 0 "frame,joint,u,v,z")
# Truncated frame data, a malformed camera.txt, no frames at all, a bad option.
make_sequence(truncated "16 12 20 20 7.5 5.5" 16 12 "ABC")
expect(truncated 1 "truncated")
make_sequence(badcamera "16 12 twenty" 16 12 "${saturated}")
expect(badcamera 1 "camera.txt")
file(MAKE_DIRECTORY ${SCRATCH}/empty/depth)
file(WRITE ${SCRATCH}/empty/camera.txt "16 12 20 20 7.5 5.5\n")
expect(empty 1 "no frames")
# --frame-by-frame runs (every frame an initialisation) and writes a row for every joint.
execute_process(COMMAND ${TRACK} --input ${SCRATCH}/noise --output ${SCRATCH}/fbf.csv --frame-by-frame --quiet
                        --iterations-scale 0.05
                RESULT_VARIABLE rc ERROR_VARIABLE err)
file(READ ${SCRATCH}/fbf.csv fbf)
if(NOT rc EQUAL 0 OR NOT fbf MATCHES "0,hand_r,")
  message(FATAL_ERROR "--frame-by-frame failed: exit ${rc}\n${err}")
endif()
# reject(text args...): track_depth with these options on SCRATCH/tiny exits non-zero,
# saying text on stderr.
function(reject text)
  execute_process(COMMAND ${TRACK} --input ${SCRATCH}/tiny --output ${SCRATCH}/x.csv ${ARGN}
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(rc EQUAL 0 OR NOT err MATCHES "${text}")
    message(FATAL_ERROR "'${ARGN}' was not rejected with '${text}': exit ${rc}\n${err}")
  endif()
endfunction()
reject("--frame-by-frame needs --method ddmcmc" --method icp-lp --frame-by-frame)
reject("--method must be" --method fast)
reject("--row-step must be" --row-step 0)
reject("--row-step must be" --row-step 9)
reject("reinitialise_energy_ratio" --reinitialise-ratio 0.5)
reject("--reinitialise-ratio needs a number" --reinitialise-ratio often)
reject("--jump-frames must be" --jump-frames -1)
reject("--jump-frames needs" --jump-frames many)
reject("--iterations-scale needs a number" --iterations-scale 1x)
reject("--gt-reset must be current or previous" --method icp-gt --gt-reset next)
reject("--gt-reset needs --method icp-gt" --method icp-lp --gt-reset previous)
