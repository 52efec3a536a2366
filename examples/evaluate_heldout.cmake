# The range tracker on held-out data it was never tuned on: a population of random
# subjects (sim/population.hpp) performing random motions of eight categories (SAPr,
# SAPt, TAM, BAM, walk, and the leaning THR, PICK, LEAN of sim/motion.hpp) in random
# rooms, up to 0.3 m off the optical axis (make_data --population), and optionally the
# UTKinect-Action3D recordings on random subjects (make_real_motions.cmake
# SUBJECTS=random). Generated into the build folder from fixed seeds, never committed.
#   cmake -DBUILD=build/release [-DSEED=1] [-DCOUNT=24] [-DFRAMES=30] [-DUTKINECT=DIR]
#         [-DSHAPES="estimate;truth;truth-fixed;no-model-txt"] [-DSEEDS="1;2"] [-DSKIP_ICP=1]
#         [-DROW_STEP=K] [-DREINIT_RATIO=R] [-DJUMP_FRAMES=N] [-DITERATIONS_SCALE=S]
#         [-DSHOULDER_CAP=R] [-DHAND_OVERREACH=F] [-DSTEP_PATIENCE=N] -P examples/evaluate_heldout.cmake
# SEED (whole number in [0, 10^9], default 1) seeds the data; COUNT (1..10000, default
# 24: three of each category) sequences of FRAMES (1..1000, default 30) frames at 15 fps
# go to BUILD/heldout/<category>_<pace>_<NNN>/; with UTKINECT (the skeleton folder with
# actionLabel.txt) the first FRAMES frames of every labelled action of
# waveHands clapHands throw pickUp push pull carry walk, each on its own random subject,
# go to BUILD/heldout_utkinect/. Both folders are regenerated on every call.
# Each folder is then evaluated by examples/evaluate_range.cmake (DDMCMC per seed of
# SEEDS, default 1, and ICP-LP, ICP-GT unless SKIP_ICP=1; ROW_STEP, REINIT_RATIO,
# JUMP_FRAMES, ITERATIONS_SCALE, SHOULDER_CAP, HAND_OVERREACH, STEP_PATIENCE passed on), which prints the tables per
# category: success rate and image, depth and 3-D joint errors as in Fig. 7.10. SHAPES
# says how the tracker gets the shape, one evaluation each (default estimate):
#   estimate      track_depth's default (the sequences' model.txt is not passed):
#                 BUILD/evaluation-heldout
#   truth         the true shape, model.txt, as --model: BUILD/evaluation-heldout-truth
#   truth-fixed   the true shape kept fixed (--model, --fixed-shape):
#                 BUILD/evaluation-heldout-truth-fixed
#   no-model-txt  a copy of the data without model.txt (BUILD/heldout_no_model), tracker
#                 default: BUILD/evaluation-heldout_no_model; matches `estimate` exactly
#                 unless the tracker reads model.txt from the sequence folder
# (and the same with heldout_utkinect).
cmake_policy(VERSION 3.20)
include(${CMAKE_CURRENT_LIST_DIR}/common/evaluation_args.cmake)
articulate_require_build()
if(NOT EXISTS ${BUILD}/examples/make_data)
  message(FATAL_ERROR "BUILD must be a build folder holding examples/make_data (cmake --build it first), got '${BUILD}'")
endif()
articulate_whole_number(SEED 1 0 1000000000)
articulate_whole_number(COUNT 24 1 10000)
articulate_whole_number(FRAMES 30 1 1000)
articulate_seed_list(SEEDS)
if(DEFINED UTKINECT AND NOT UTKINECT STREQUAL "")
  get_filename_component(UTKINECT ${UTKINECT} ABSOLUTE)
  if(NOT EXISTS ${UTKINECT}/actionLabel.txt)
    message(FATAL_ERROR "UTKINECT must be the UTKinect-Action3D skeleton folder (with actionLabel.txt), got '${UTKINECT}'")
  endif()
endif()
if(NOT SHAPES)
  set(SHAPES estimate)
endif()
foreach(shape IN LISTS SHAPES)
  if(NOT shape MATCHES "^(estimate|truth|truth-fixed|no-model-txt)$")
    message(FATAL_ERROR "SHAPES must list estimate, truth, truth-fixed or no-model-txt, got '${SHAPES}'")
  endif()
endforeach()

# The population, written into a staging folder that replaces BUILD/heldout when complete.
set(population ${BUILD}/heldout)
file(REMOVE_RECURSE ${population}.partial)
execute_process(COMMAND ${BUILD}/examples/make_data --population ${COUNT} --seed ${SEED} --frames ${FRAMES}
                        --output ${population}.partial RESULT_VARIABLE rc ERROR_VARIABLE log)
if(NOT rc EQUAL 0)
  file(REMOVE_RECURSE ${population}.partial)
  message(FATAL_ERROR "make_data --population: ${log}")
endif()
file(REMOVE_RECURSE ${population})
file(RENAME ${population}.partial ${population})
message("wrote ${COUNT} held-out sequences of ${FRAMES} frames (seed ${SEED}) into ${population}")
set(folders ${population})
if(UTKINECT)
  execute_process(COMMAND ${CMAKE_COMMAND} -DBUILD=${BUILD} -DUTKINECT=${UTKINECT} -DFRAMES=${FRAMES}
                          "-DACTIONS=waveHands;clapHands;throw;pickUp;push;pull;carry;walk" -DSUBJECTS=random
                          -DSEED=${SEED} -DOUTPUT=${BUILD}/heldout_utkinect -P ${CMAKE_CURRENT_LIST_DIR}/make_real_motions.cmake
                  RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "make_real_motions.cmake SUBJECTS=random failed")
  endif()
  list(APPEND folders ${BUILD}/heldout_utkinect)
endif()

# evaluate_range.cmake on each folder, once per entry of SHAPES.
set(pass_on "")
string(REPLACE ";" "," seeds "${SEEDS}")
if(seeds)
  list(APPEND pass_on -DSEEDS=${seeds})
endif()
foreach(name SKIP_ICP ROW_STEP REINIT_RATIO JUMP_FRAMES ITERATIONS_SCALE SHOULDER_CAP HAND_OVERREACH
             STEP_PATIENCE)
  if(DEFINED ${name} AND NOT "${${name}}" STREQUAL "")
    list(APPEND pass_on "-D${name}=${${name}}")
  endif()
endforeach()
foreach(folder IN LISTS folders)
  foreach(shape IN LISTS SHAPES)
    set(data ${folder})
    set(shape_args "")
    if(shape STREQUAL "truth")
      set(shape_args -DMODEL=truth)
    elseif(shape STREQUAL "truth-fixed")
      set(shape_args -DMODEL=truth -DFIXED_SHAPE=1)
    elseif(shape STREQUAL "no-model-txt")
      set(data ${folder}_no_model)
      file(REMOVE_RECURSE ${data})
      file(COPY ${folder}/ DESTINATION ${data} PATTERN model.txt EXCLUDE)
    endif()
    message("==== ${folder}: shape ${shape}")
    execute_process(COMMAND ${CMAKE_COMMAND} -DBUILD=${BUILD} -DDATA=${data} ${shape_args} ${pass_on}
                            -P ${CMAKE_CURRENT_LIST_DIR}/evaluate_range.cmake RESULT_VARIABLE rc)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "evaluate_range.cmake on ${data} (shape ${shape}) failed")
    endif()
  endforeach()
endforeach()

# The summary: the per-category table (Fig. 7.10) of DDMCMC (every seed pooled) and of
# ICP-GT for each folder and shape, and whether the tracker read the sequences' model.txt
# (its estimates with and without the file differ).
list(LENGTH SEEDS seed_count)
set(ddmcmc_tag ddmcmc)
if(seed_count GREATER 1)
  set(ddmcmc_tag ddmcmc-all)
endif()
set(tags ${ddmcmc_tag})
if(NOT SKIP_ICP)
  list(APPEND tags icp-gt)
endif()
set(summary "")
foreach(folder IN LISTS folders)
  get_filename_component(name ${folder} NAME)
  foreach(shape IN LISTS SHAPES)
    set(out ${BUILD}/evaluation-${name})
    if(shape STREQUAL "truth")
      set(out ${out}-truth)
    elseif(shape STREQUAL "truth-fixed")
      set(out ${out}-truth-fixed)
    elseif(shape STREQUAL "no-model-txt")
      set(out ${BUILD}/evaluation-${name}_no_model)
    endif()
    foreach(tag IN LISTS tags)
      file(READ ${out}/${tag}.txt table)
      string(FIND "${table}" "per motion category" start)
      if(start LESS 0)
        continue()
      endif()
      string(SUBSTRING "${table}" ${start} -1 table)
      string(FIND "${table}" "\n\n" end)
      string(SUBSTRING "${table}" 0 ${end} table)
      string(APPEND summary "\n== ${name}, shape ${shape}, ${tag} (${out}/${tag}.txt)\n${table}\n")
    endforeach()
  endforeach()
  if("estimate" IN_LIST SHAPES AND "no-model-txt" IN_LIST SHAPES)
    file(GLOB estimates RELATIVE ${BUILD}/evaluation-${name} ${BUILD}/evaluation-${name}/ddmcmc*-*.csv)
    set(differ 0)
    foreach(f IN LISTS estimates)
      execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${BUILD}/evaluation-${name}/${f}
                              ${BUILD}/evaluation-${name}_no_model/${f} RESULT_VARIABLE diff)
      if(NOT diff EQUAL 0)
        math(EXPR differ "${differ} + 1")
      endif()
    endforeach()
    if(differ EQUAL 0)
      string(APPEND summary "\n${name}: the DDMCMC estimates with and without model.txt are identical: "
                            "the tracker did not read model.txt\n")
    else()
      string(APPEND summary "\n${name}: ${differ} DDMCMC result files differ with and without model.txt: "
                            "the tracker read model.txt from the sequence folder\n")
    endif()
  endif()
endforeach()
message("==== summary (SEED ${SEED}, COUNT ${COUNT}, FRAMES ${FRAMES})${summary}")
