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
                  RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_VARIABLE out)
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
reject("--shoulder-cap must be" --shoulder-cap -0.5)
reject("--shoulder-cap must be" --shoulder-cap 4.5)
reject("--shoulder-cap needs a finite number" --shoulder-cap nan)
reject("--shoulder-cap needs a number" --shoulder-cap wide)
reject("shape_estimation.hand_overreach" --hand-overreach -0.1)
reject("shape_estimation.hand_overreach" --hand-overreach 1.5)
reject("--hand-overreach needs a finite number" --hand-overreach nan)
reject("--hand-overreach needs a number" --hand-overreach long)
reject("--step-patience must be" --step-patience -1)
reject("--step-patience must be" --step-patience 100001)
reject("--step-patience needs a whole number" --step-patience 2.5)
# The ranges' ends are accepted (the saturated frame tracks with either).
foreach(option "shoulder-cap 0" "shoulder-cap 4" "hand-overreach 0" "hand-overreach 1"
               "step-patience 1" "step-patience 100000")
  separate_arguments(option)
  execute_process(COMMAND ${TRACK} --input ${SCRATCH}/saturated --output ${SCRATCH}/cap.csv --quiet
                          --iterations-scale 0.05 --${option}
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "--${option} was rejected: exit ${rc}\n${err}")
  endif()
endforeach()
reject("--gt-reset must be current or previous" --method icp-gt --gt-reset next)
reject("--gt-reset needs --method icp-gt" --method icp-lp --gt-reset previous)

# The shape (chapter 8). A model.txt in the input folder (the simulator's truth) is not
# read: a broken one changes nothing.
make_sequence(with_model "16 12 20 20 7.5 5.5" 16 12 "${saturated}")
file(WRITE ${SCRATCH}/with_model/model.txt "not a model\n")
expect(with_model 0 "frame,joint,u,v,z")
# Bad --model files and --calibrate values: a clear message naming the file (and line).
file(WRITE ${SCRATCH}/malformed.txt "head_width\n")
file(WRITE ${SCRATCH}/unknown.txt "# a shape\nneck_width 0.1\n")
set(adult "head_width 0.18\ntorso_width 0.32\ntorso_depth 0.2\nupper_arm_width 0.1\n")
string(APPEND adult "forearm_width 0.08\nhead_length 0.26\ntorso_length 0.55\n")
string(APPEND adult "shoulder_width 0.36\nupper_arm_length 0.29\nforearm_length 0.28\n")
file(WRITE ${SCRATCH}/adult.txt "${adult}shoulder_drop 0.05\n")
file(WRITE ${SCRATCH}/negative.txt "${adult}shoulder_drop -0.05\n")
file(WRITE ${SCRATCH}/infinite.txt "${adult}shoulder_drop inf\n")
file(WRITE ${SCRATCH}/incomplete.txt "${adult}")
set(bundled ${CMAKE_CURRENT_LIST_DIR}/../../examples/data/depth/SAPr_slow_D)
file(READ ${bundled}/model.txt model)
string(REPLACE "\nhead_height " "\nhead_height -" bad_model "${model}")
file(WRITE ${SCRATCH}/bad_model.txt "${bad_model}")
reject("no_such.txt': cannot be opened" --model ${SCRATCH}/no_such.txt)
reject("--model needs a value" --model)
reject("malformed.txt' line 1: key 'head_width' has no value" --model ${SCRATCH}/malformed.txt)
reject("unknown.txt' line 2: unknown key 'neck_width'" --model ${SCRATCH}/unknown.txt)
reject("negative.txt' line 11: value of 'shoulder_drop' must be >= 0" --model ${SCRATCH}/negative.txt)
reject("infinite.txt' line 11: value of 'shoulder_drop' is not finite" --model ${SCRATCH}/infinite.txt)
reject("incomplete.txt': missing key 'shoulder_drop'" --model ${SCRATCH}/incomplete.txt)
reject("bad_model.txt': .*head_height" --model ${SCRATCH}/bad_model.txt)
reject("--calibrate must be a whole number of frames from 0 to 100000, got '-1'" --calibrate -1)
reject("--calibrate needs a whole number, got 'abc'" --calibrate abc)
reject("--calibrate must be a whole number of frames from 0 to 100000, got '99999999999999999999'"
       --calibrate 99999999999999999999)
reject("--calibrate must be" --calibrate 100001)
reject("--calibrate needs a value" --calibrate)
reject("--calibrate N or --fixed-shape, not both" --calibrate 3 --fixed-shape)
reject("--calibrate needs --method ddmcmc" --method icp-lp --calibrate 3)
reject("--write-shape needs a value" --write-shape)
# A good shape file and a generator model.txt are both accepted, for every method.
foreach(args "--model;${SCRATCH}/adult.txt" "--model;${bundled}/model.txt;--fixed-shape"
             "--method;icp-lp;--model;${SCRATCH}/adult.txt" "--calibrate;0")
  execute_process(COMMAND ${TRACK} --input ${SCRATCH}/noise --output ${SCRATCH}/x.csv --quiet
                          --iterations-scale 0.05 ${args}
                  RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_VARIABLE out)
  if(NOT rc EQUAL 0 OR NOT out MATCHES "\nshoulder_drop [0-9]")
    message(FATAL_ERROR "'${args}': exit ${rc}, no shape printed\n${err}\n${out}")
  endif()
endforeach()
# --write-shape -> --model round trip: the shape estimated on a bundled sequence, read
# back and kept fixed, is written again as the identical file; the printed shape is the
# file's text.
function(track_shape out)
  execute_process(COMMAND ${TRACK} --input ${bundled} --output ${SCRATCH}/${out}.csv --quiet
                          --iterations-scale 0.05 --write-shape ${SCRATCH}/${out}.txt ${ARGN}
                  RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_VARIABLE printed)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "track_depth ${ARGN}: exit ${rc}\n${err}")
  endif()
  file(READ ${SCRATCH}/${out}.txt written)
  if(NOT printed STREQUAL written)
    message(FATAL_ERROR "${out}: the printed shape\n${printed}\nis not the written one\n${written}")
  endif()
endfunction()
track_shape(estimated --calibrate 2)
track_shape(again --model ${SCRATCH}/estimated.txt --fixed-shape)
track_shape(from_model --model ${bundled}/model.txt --fixed-shape)
track_shape(from_model_again --model ${SCRATCH}/from_model.txt --fixed-shape)
foreach(pair "estimated;again" "from_model;from_model_again")
  list(GET pair 0 first)
  list(GET pair 1 second)
  file(READ ${SCRATCH}/${first}.txt a)
  file(READ ${SCRATCH}/${second}.txt b)
  if(NOT a STREQUAL b)
    message(FATAL_ERROR "round trip changed the shape file:\n${a}\n---\n${b}")
  endif()
endforeach()
