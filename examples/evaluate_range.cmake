# The evaluation of sec. 7.4.1 on every bundled depth sequence: DDMCMC (ours), ICP-LP
# and ICP-GT, each evaluated per motion category (the tables of Fig. 7.10-7.11). ICP-GT
# runs twice: icp-gt checks and resets to the previous frame's truth (track_depth's
# default), icp-gt-current to the current frame's (--gt-reset current).
#   cmake -DBUILD=build/release [-DSEEDS="1;2;3"] [-DROW_STEP=K] [-DREINIT_RATIO=R] [-DJUMP_FRAMES=N]
#         [-DITERATIONS_SCALE=S] [-DSHOULDER_CAP=R] [-DHAND_OVERREACH=F]
#         [-DSTEP_PATIENCE=N] [-DSKIP_ICP=1] [-DDATA=dir] [-DMODEL=truth]
#         [-DFIXED_SHAPE=1] -P examples/evaluate_range.cmake
# Writes BUILD/evaluation/<method>.txt (the evaluate tables, with the success split by
# what the sensor saw of each true pose: evaluate --visibility) and prints them, and
# <method>-frames.csv (every frame's errors and success: evaluate --frames-csv). DATA is a
# folder of sequences (default: the bundled examples/data/depth; e.g. BUILD/real_motions
# of make_real_motions.cmake, evaluated into BUILD/evaluation-real_motions); a sequence's
# category is its name up to the first character that is not a letter. DDMCMC runs
# once per seed of SEEDS (whole numbers separated by ';' or ','; default 1); with
# several, its tables are ddmcmc-seedN, and ddmcmc-all pools every seed's frames (its
# success rate is the seeds' mean).
# ROW_STEP, REINIT_RATIO, JUMP_FRAMES, ITERATIONS_SCALE, SHOULDER_CAP, HAND_OVERREACH and
# STEP_PATIENCE are track_depth's --row-step, --reinitialise-ratio, --jump-frames,
# --iterations-scale, --shoulder-cap, --hand-overreach and --step-patience (default: the
# tracker's).
# SKIP_ICP=1 runs DDMCMC only.
# The shape: by default every method starts from track_depth's own (the sequence's
# model.txt, the simulator's truth, is not given to it). MODEL=truth passes each
# sequence's model.txt as --model (every sequence must have one) and FIXED_SHAPE=1 adds
# --fixed-shape (no shape estimation); the results then go to OUT-truth, OUT-fixed or
# OUT-truth-fixed. Each run's stdout (track_depth's final shape) is kept in
# OUT/<tag>-<sequence>-shape.txt.
include(${CMAKE_CURRENT_LIST_DIR}/common/evaluation_args.cmake)
articulate_require_build()
articulate_seed_list(SEEDS)
if(DEFINED MODEL AND NOT MODEL STREQUAL "" AND NOT MODEL STREQUAL "truth")
  message(FATAL_ERROR "MODEL must be 'truth' (each sequence's model.txt as --model) or unset, got '${MODEL}'")
endif()
if(DATA)
  get_filename_component(DATA ${DATA} ABSOLUTE)
  get_filename_component(data_name ${DATA} NAME)
  set(OUT ${BUILD}/evaluation-${data_name})
else()
  set(DATA ${CMAKE_CURRENT_LIST_DIR}/data/depth)
  set(OUT ${BUILD}/evaluation)
endif()
set(shape_args "")
if(MODEL)
  set(OUT ${OUT}-truth)
endif()
if(FIXED_SHAPE)
  set(OUT ${OUT}-fixed)
  list(APPEND shape_args --fixed-shape)
endif()
file(GLOB entries LIST_DIRECTORIES true ${DATA}/*)
list(SORT entries)
set(sequences "")
foreach(entry IN LISTS entries)
  if(IS_DIRECTORY ${entry} AND EXISTS ${entry}/joints.csv)
    list(APPEND sequences ${entry})
  endif()
endforeach()
if(NOT sequences)
  message(FATAL_ERROR "DATA must hold sequence folders with a joints.csv (docs/design.md, File formats), found none in '${DATA}'")
endif()
if(MODEL)
  foreach(seq IN LISTS sequences)
    if(NOT EXISTS ${seq}/model.txt)
      message(FATAL_ERROR "MODEL=truth needs a model.txt in every sequence of DATA, '${seq}' has none")
    endif()
  endforeach()
endif()
file(MAKE_DIRECTORY ${OUT})
if(NOT SEEDS)
  set(SEEDS 1)
endif()
list(LENGTH SEEDS seed_count)
set(runs "")
foreach(seed IN LISTS SEEDS)
  if(seed_count EQUAL 1)
    list(APPEND runs "ddmcmc:${seed}:ddmcmc:-")
  else()
    list(APPEND runs "ddmcmc:${seed}:ddmcmc-seed${seed}:-")
  endif()
endforeach()
if(NOT SKIP_ICP)
  # method:seed:tag:--gt-reset value (-: the default)
  list(APPEND runs "icp-lp:1:icp-lp:-" "icp-gt:1:icp-gt:-" "icp-gt:1:icp-gt-current:current")
endif()
articulate_tracker_args(tracker_args)
set(pooled_list ${OUT}/ddmcmc-all-list.txt)
file(WRITE ${pooled_list} "# ddmcmc, every seed of SEEDS\n")
foreach(run IN LISTS runs)
  string(REPLACE ":" ";" fields ${run})
  list(GET fields 0 method)
  list(GET fields 1 seed)
  list(GET fields 2 tag)
  list(GET fields 3 gt_reset)
  set(gt_reset_args "")
  if(NOT gt_reset STREQUAL "-")
    set(gt_reset_args --gt-reset ${gt_reset})
  endif()
  set(list_file ${OUT}/${tag}-list.txt)
  file(WRITE ${list_file} "# ${tag} on the sequences of ${DATA}\n")
  foreach(seq IN LISTS sequences)
    get_filename_component(name ${seq} NAME)
    string(REGEX MATCH "^[A-Za-z]+" category ${name})  # SAPr_slow_A -> SAPr, walk_toward_A -> walk
    set(model_args "")
    if(MODEL)
      set(model_args --model ${seq}/model.txt)
    endif()
    execute_process(COMMAND ${BUILD}/examples/track_depth --input ${seq} --output ${OUT}/${tag}-${name}.csv
                            --method ${method} ${gt_reset_args} --seed ${seed} ${model_args} ${shape_args}
                            ${tracker_args} --quiet RESULT_VARIABLE rc
                            OUTPUT_FILE ${OUT}/${tag}-${name}-shape.txt ERROR_VARIABLE log)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "track_depth ${method} ${name}: ${log}")
    endif()
    file(APPEND ${list_file} "truth=${seq}/joints.csv estimate=${tag}-${name}.csv camera=${seq}/camera.txt category=${category}\n")
    if(method STREQUAL "ddmcmc")
      file(APPEND ${pooled_list} "truth=${seq}/joints.csv estimate=${tag}-${name}.csv camera=${seq}/camera.txt category=${category}\n")
    endif()
  endforeach()
  execute_process(COMMAND ${BUILD}/examples/evaluate --list ${list_file} --csv ${OUT}/${tag}.csv --visibility
                          --frames-csv ${OUT}/${tag}-frames.csv --svg ${OUT}/${tag} OUTPUT_FILE ${OUT}/${tag}.txt
                          RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "evaluate ${tag} failed")
  endif()
  file(READ ${OUT}/${tag}.txt table)
  message("== ${tag}\n${table}")
endforeach()
if(seed_count GREATER 1)
  execute_process(COMMAND ${BUILD}/examples/evaluate --list ${pooled_list} --visibility --frames-csv ${OUT}/ddmcmc-all-frames.csv
                  OUTPUT_FILE ${OUT}/ddmcmc-all.txt RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "evaluate ddmcmc-all failed")
  endif()
  file(READ ${OUT}/ddmcmc-all.txt table)
  message("== ddmcmc-all (every seed's frames pooled)\n${table}")
endif()
