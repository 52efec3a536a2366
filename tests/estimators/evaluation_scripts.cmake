# The evaluation scripts of examples/ on bad arguments: each stops with a message naming
# the argument before running anything.
#   cmake -DBUILD=build_dir -DSOURCE=source_dir -DSCRATCH=dir -P evaluation_scripts.cmake
file(REMOVE_RECURSE ${SCRATCH})
file(MAKE_DIRECTORY ${SCRATCH}/empty ${SCRATCH}/no_build ${SCRATCH}/labels_only)
file(WRITE ${SCRATCH}/labels_only/actionLabel.txt "s01_e01\nwaveHands: 10 20\n")
file(WRITE ${SCRATCH}/kinect/camera.txt "")  # passes the folder check, never read

# fails(text script args...): cmake -P script with the args exits non-zero saying text.
function(fails text script)
  execute_process(COMMAND ${CMAKE_COMMAND} ${ARGN} -P ${SOURCE}/examples/${script}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(REPLACE "\n" " " flat "${err}")
  string(REGEX REPLACE " +" " " flat "${flat}")
  if(rc EQUAL 0 OR NOT flat MATCHES "${text}")
    message(FATAL_ERROR "${script} ${ARGN}: expected a failure saying '${text}', got exit ${rc}\n${err}")
  endif()
endfunction()

fails("BUILD must be a build folder" evaluate_range.cmake -DBUILD=${SCRATCH}/no_build)
fails("DATA must hold sequence folders" evaluate_range.cmake -DBUILD=${BUILD} -DDATA=${SCRATCH}/empty)
if(EXISTS ${BUILD}/evaluation-empty)
  message(FATAL_ERROR "evaluate_range.cmake with an empty DATA left ${BUILD}/evaluation-empty behind")
endif()
fails("BUILD must be a build folder" evaluate_kinect.cmake -DBUILD=${SCRATCH}/no_build)
fails("KINECT must be the folder of the Kinect frames" evaluate_kinect.cmake -DBUILD=${BUILD} -DKINECT=${SCRATCH}/empty)
fails("SEEDS must be whole numbers" evaluate_kinect.cmake -DBUILD=${BUILD} -DKINECT=${SCRATCH}/kinect -DSEEDS=one)
fails("BUILD must be a build folder" make_real_motions.cmake -DBUILD=${SCRATCH}/no_build -DUTKINECT=${SCRATCH}/labels_only)
fails("UTKINECT must be" make_real_motions.cmake -DBUILD=${BUILD} -DUTKINECT=${SCRATCH}/empty)
fails("UTKINECT must be" make_real_motions.cmake -DBUILD=${BUILD})
fails("FRAMES must be a whole number" make_real_motions.cmake -DBUILD=${BUILD} -DUTKINECT=${SCRATCH}/labels_only -DFRAMES=0)
# A failed call keeps the sequences an earlier call wrote (a marker stands for them).
set(marker ${BUILD}/real_motions/evaluation-scripts-marker)
if(EXISTS ${BUILD}/real_motions)
  set(made_folder FALSE)
else()
  set(made_folder TRUE)
endif()
file(WRITE ${marker} "")
fails("UTKINECT holds no joints" make_real_motions.cmake -DBUILD=${BUILD} -DUTKINECT=${SCRATCH}/labels_only)
if(NOT EXISTS ${marker})
  message(FATAL_ERROR "make_real_motions.cmake removed ${BUILD}/real_motions although it wrote nothing")
endif()
file(REMOVE ${marker})
if(made_folder)
  file(REMOVE_RECURSE ${BUILD}/real_motions)
endif()
