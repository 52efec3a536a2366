# A frame whose 85 bytes claim a 32768x32768 16-bit image, read by track_depth and
# view_sequence under a 256 MB address-space limit: each must exit non-zero with the
# "truncated" message naming the frame (not std::bad_alloc, not a crash). Then inputs that
# must be reported clearly: frame gaps, a directory or FIFO as a frame, a truth with a
# repeated or missing joint, frames of the wrong size for evaluate --visibility, and a
# picture too large for view_sequence.
#   cmake -DTRACK=... -DVIEW=... -DEVALUATE=... -DSCRATCH=dir [-DSANITIZED=ON]
#         -P bounded_reader_memory.cmake
# Sanitized builds reserve terabytes of shadow memory, so they run without the limit.
file(REMOVE_RECURSE ${SCRATCH})
set(seq ${SCRATCH}/huge_header)
file(MAKE_DIRECTORY ${seq}/depth)
file(WRITE ${seq}/camera.txt "176 144 200 200 87.5 71.5\n")
set(header "P5\n32768 32768\n65535\n")
string(LENGTH "${header}" used)
math(EXPR padding "85 - ${used}")
string(REPEAT "x" ${padding} pad)
file(WRITE ${seq}/depth/000000.pgm "${header}${pad}")
file(SIZE ${seq}/depth/000000.pgm size)
if(NOT size EQUAL 85)
  message(FATAL_ERROR "the frame is ${size} bytes, expected 85")
endif()

find_program(PRLIMIT prlimit)
set(limit)
if(PRLIMIT AND NOT SANITIZED)
  set(limit ${PRLIMIT} --as=268435456)
endif()

function(expect_truncated)
  execute_process(COMMAND ${limit} ${ARGN} RESULT_VARIABLE rc ERROR_VARIABLE err
                  OUTPUT_VARIABLE out)
  if(rc EQUAL 0)
    message(FATAL_ERROR "${ARGN}: exit 0, expected an error")
  endif()
  foreach(text "truncated" "${seq}/depth/000000.pgm")
    string(FIND "${err}" "${text}" at)
    if(at EQUAL -1)
      message(FATAL_ERROR "${ARGN}: expected '${text}' in stderr, got\n${err}")
    endif()
  endforeach()
endfunction()

expect_truncated(${TRACK} --input ${seq} --output ${SCRATCH}/out.csv --quiet)
expect_truncated(${VIEW} --input ${seq} --output ${SCRATCH}/out.ppm)

# The same for the stereo tracker (an 85-byte disparity frame), the colour tracker and the
# photograph estimator (an 85-byte colour frame claiming 32768x32768 RGB pixels, 3 GB).
if(TRACK_STEREO AND TRACK_COLOUR AND ESTIMATE_IMAGE)
  function(huge_frame path magic maxval)
    set(text "${magic}\n32768 32768\n${maxval}\n")
    string(LENGTH "${text}" used)
    math(EXPR padding "85 - ${used}")
    string(REPEAT "x" ${padding} pad)
    file(WRITE ${path} "${text}${pad}")
  endfunction()
  set(stereo ${SCRATCH}/huge_stereo)
  file(WRITE ${stereo}/camera.txt "320 240 300 300 159.5 119.5\n")
  file(WRITE ${stereo}/stereo.txt "baseline 0.12\ndisparity_scale 16\n")
  huge_frame(${stereo}/disparity/000000.pgm P5 65535)
  set(colour ${SCRATCH}/huge_colour)
  huge_frame(${colour}/rgb/000000.ppm P6 255)
  foreach(run "${stereo}/disparity/000000.pgm;${TRACK_STEREO};--input;${stereo};--output;${SCRATCH}/s.csv;--heads;depth;--quiet"
              "${colour}/rgb/000000.ppm;${TRACK_COLOUR};--input;${colour};--output;${SCRATCH}/c.csv;--quiet"
              "${colour}/rgb/000000.ppm;${ESTIMATE_IMAGE};--input;${colour}/rgb/000000.ppm;--output;${SCRATCH}/e.csv;--quiet")
    list(POP_FRONT run frame)
    execute_process(COMMAND ${limit} ${run} RESULT_VARIABLE rc ERROR_VARIABLE err
                    OUTPUT_VARIABLE out)
    foreach(text "truncated" "${frame}")
      string(FIND "${err}" "${text}" at)
      if(rc EQUAL 0 OR at EQUAL -1)
        message(FATAL_ERROR "${run}: exit ${rc}, expected '${text}' in stderr, got\n${err}")
      endif()
    endforeach()
  endforeach()
endif()

# Inputs reported clearly: a gap in the frame numbers, a directory or a FIFO as a frame,
# and an ICP truth with a repeated or a missing joint.
function(expect_message text)
  execute_process(COMMAND timeout 60 ${ARGN} RESULT_VARIABLE rc ERROR_VARIABLE err
                  OUTPUT_VARIABLE out)
  if(rc EQUAL 0 OR rc EQUAL 124)
    message(FATAL_ERROR "${ARGN}: exit ${rc}, expected an error\n${err}")
  endif()
  string(FIND "${err}" "${text}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "${ARGN}: expected '${text}' in stderr, got\n${err}")
  endif()
endfunction()
set(small ${SCRATCH}/small)
file(MAKE_DIRECTORY ${small}/depth)
file(WRITE ${small}/camera.txt "16 12 20 20 7.5 5.5\n")
string(REPEAT "~" 192 samples)
file(WRITE ${small}/depth/000000.pgm "P5\n16 12\n255\n${samples}")
file(WRITE ${small}/depth/000005.pgm "P5\n16 12\n255\n${samples}")
expect_message("frame 000001.pgm is missing but 000005.pgm exists" ${TRACK} --input ${small}
               --output ${SCRATCH}/small.csv --quiet)
file(REMOVE ${small}/depth/000005.pgm)
file(MAKE_DIRECTORY ${small}/depth/000001.pgm)
expect_message("is a directory" ${TRACK} --input ${small} --output ${SCRATCH}/small.csv --quiet
               --iterations-scale 0.05)
file(REMOVE_RECURSE ${small}/depth/000001.pgm)
find_program(MKFIFO mkfifo)
if(MKFIFO)
  execute_process(COMMAND ${MKFIFO} ${small}/depth/000001.pgm)
  expect_message("is not a regular file" ${TRACK} --input ${small} --output ${SCRATCH}/small.csv
                 --quiet --iterations-scale 0.05)
  file(REMOVE ${small}/depth/000001.pgm)
endif()
set(rows "frame,joint,u,v,z\n")
foreach(j top_head lower_neck pelvis shoulder_l shoulder_r elbow_l elbow_r hand_l)
  string(APPEND rows "0,${j},8,6,2\n")
endforeach()
file(WRITE ${small}/joints.csv "${rows}")
expect_message("frame 0 lacks joint hand_r" ${TRACK} --input ${small} --output
               ${SCRATCH}/small.csv --quiet --method icp-gt)
file(WRITE ${small}/joints.csv "${rows}0,hand_r,8,6,2\n0,hand_r,8,6,2\n")
expect_message("frame 0 gives joint hand_r twice" ${TRACK} --input ${small} --output
               ${SCRATCH}/small.csv --quiet --method icp-lp)

# evaluate --visibility compares the frames' size with the camera; view_sequence bounds its
# picture (--scale 8 on an 1100x1100 frame would be 77 million pixels).
set(vis ${SCRATCH}/visibility)
file(MAKE_DIRECTORY ${vis}/depth)
file(WRITE ${vis}/camera.txt "16 12 20 20 7.5 5.5\n")
file(WRITE ${vis}/depth/000000.pgm "P5\n8 6\n255\n${pad}")
file(WRITE ${vis}/joints.csv "${rows}0,hand_r,8,6,2\n")
expect_message("the frame is 8x6 but the camera says 16x12" ${EVALUATE} --truth
               ${vis}/joints.csv --estimate ${vis}/joints.csv --visibility)
set(big ${SCRATCH}/big)
file(MAKE_DIRECTORY ${big}/depth)
file(WRITE ${big}/camera.txt "1100 1100 1000 1000 549.5 549.5\n")
string(REPEAT "~" 1100 line)
string(REPEAT "${line}" 1100 pixels)
file(WRITE ${big}/depth/000000.pgm "P5\n1100 1100\n255\n${pixels}")
expect_message("more than the limit of 67108864" ${VIEW} --input ${big} --output
               ${SCRATCH}/big.ppm --scale 8)
