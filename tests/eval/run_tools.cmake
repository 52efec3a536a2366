# Runs the evaluate and view_sequence examples on the small files in tests/eval/data
# and checks exit codes, printed numbers and error messages (ctest label eval).
# -DEVALUATE=... -DVIEW=... -DDATA=tests/eval/data -DSCRATCH=<empty dir to write into>
file(REMOVE_RECURSE ${SCRATCH})
file(MAKE_DIRECTORY ${SCRATCH})
set(failures 0)

# expect(<name> <exit code> <regex on stdout+stderr> <program> args...)
function(expect name code regex)
  execute_process(COMMAND ${ARGN} WORKING_DIRECTORY ${DATA}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  set(text "${out}${err}")
  if(NOT rc STREQUAL "${code}")
    message(SEND_ERROR "${name}: exit code ${rc}, expected ${code}\n${text}")
  elseif(NOT text MATCHES "${regex}")
    message(SEND_ERROR "${name}: output does not match '${regex}'\n${text}")
  else()
    message(STATUS "ok: ${name}")
  endif()
endfunction()

# The 88-pixel-wide sequence: threshold 15 * 88 / 176 = 7.5 px. est_good is 1 px off
# everywhere (3-D error 1/80 * z: 0.024 m for the hands at 1.9 m); est_mixed has an exact frame, a 10 px hand
# error (failure), a no-pose frame, a missing frame and an extra frame.
expect(good 0 "success threshold 7.50 px at width 88.*hand_r +1.000 +1.00 +1.00 +0.000 +0.000 +0.024.*success rate 1.000 \\(4 of 4 frames\\)"
       ${EVALUATE} --truth seq/joints.csv --estimate est_good.csv)
expect(mixed 0 "2 complete, 0 partial, 1 no pose, 1 missing.*1 estimate frame\\(s\\) not in the truth.*hand_r +0.500 +5.00.*success rate 0.250 \\(1 of 4 frames\\).*warning"
       ${EVALUATE} --truth seq/joints.csv --estimate est_mixed.csv
       --csv ${SCRATCH}/mixed.csv --frames-csv ${SCRATCH}/frames.csv --svg ${SCRATCH}/mixed)
expect(strict 1 "warning" ${EVALUATE} --truth seq/joints.csv --estimate est_mixed.csv --strict)
# --visibility reads seq/depth: the four frames' truth is in plain sight (the table's row
# and the frames CSV's last column say so); a truth without depth frames names the file.
expect(visibility 0 "per truth visibility.*visible +hidden +outside +absent +in view.*\\(none\\) +0.250 \\(4\\) +- \\(0\\) +- \\(0\\) +- \\(0\\) +0.250 \\(4\\)"
       ${EVALUATE} --truth seq/joints.csv --estimate est_mixed.csv --visibility --frames-csv ${SCRATCH}/visibility.csv)
file(STRINGS ${SCRATCH}/visibility.csv visibility_rows)
list(GET visibility_rows 0 visibility_header)
list(GET visibility_rows 1 visibility_first)
if(NOT visibility_header MATCHES ",visibility$" OR NOT visibility_first MATCHES "^est_mixed,0,complete,1,.*,visible$")
  message(SEND_ERROR "visibility: frames CSV lacks the visibility column:\n${visibility_header}\n${visibility_first}")
endif()
# Per category, then ALL over both (est_good: 4 of 4, est_mixed: 1 of 4, all in plain sight).
expect(visibility_list 0 "per truth visibility.*SAPr +1.000 \\(4\\) +- \\(0\\) +- \\(0\\) +- \\(0\\) +1.000 \\(4\\).*TAM +0.250 \\(4\\).*ALL +0.625 \\(8\\) +- \\(0\\) +- \\(0\\) +- \\(0\\) +0.625 \\(8\\)"
       ${EVALUATE} --list list.txt --visibility)
# The subject of frame 2 walked 200 px right (whole pixels), out of the 88-wide view: est_mixed's "no
# pose" there is now right (2 of 4), est_good's pose there wrong (3 of 4).
file(MAKE_DIRECTORY ${SCRATCH}/away)
file(COPY ${DATA}/seq/camera.txt ${DATA}/seq/depth DESTINATION ${SCRATCH}/away)
file(STRINGS ${DATA}/seq/joints.csv truth_rows)
set(away_rows "")
foreach(row IN LISTS truth_rows)
  if(row MATCHES "^2,([a-z_]+),([0-9]+)[.0-9]*,(.*)$")
    math(EXPR u "${CMAKE_MATCH_2} + 200")
    set(row "2,${CMAKE_MATCH_1},${u},${CMAKE_MATCH_3}")
  endif()
  string(APPEND away_rows "${row}\n")
endforeach()
file(WRITE ${SCRATCH}/away/joints.csv "${away_rows}")
expect(away_no_pose 0 "1 with the subject out of view \\(success = no pose\\).*success rate 0.500 \\(2 of 4 frames\\).*\\(none\\) +0.333 \\(3\\) +- \\(0\\) +- \\(0\\) +1.000 \\(1\\) +0.333 \\(3\\)"
       ${EVALUATE} --truth ${SCRATCH}/away/joints.csv --estimate est_mixed.csv --visibility)
expect(away_pose 0 "success rate 0.750 \\(3 of 4 frames\\)"
       ${EVALUATE} --truth ${SCRATCH}/away/joints.csv --estimate est_good.csv)
file(MAKE_DIRECTORY ${SCRATCH}/no_depth)
file(COPY ${DATA}/seq/joints.csv ${DATA}/seq/camera.txt DESTINATION ${SCRATCH}/no_depth)
expect(visibility_no_depth 1 "no_depth/depth/000000.pgm': no such file \\(--visibility reads the depth frames\\)"
       ${EVALUATE} --truth ${SCRATCH}/no_depth/joints.csv --estimate est_good.csv --visibility)
expect(no_camera_width 0 "threshold 15.00 px at width 176; no camera"
       ${EVALUATE} --truth est_good.csv --estimate est_good.csv)
expect(width_option 0 "threshold 30.00 px at width 352"
       ${EVALUATE} --truth est_good.csv --estimate est_good.csv --width 352)
expect(threshold_option 0 "threshold 5.00 px at width 88"
       ${EVALUATE} --truth seq/joints.csv --estimate est_good.csv --threshold 10)
expect(list 0 "SAPr +4 +1.000.*TAM +4 +0.250.*ALL +8 +0.625.*seq.model +A +B.*A +1.00 +0.25"
       ${EVALUATE} --list list.txt --csv ${SCRATCH}/list.csv --svg ${SCRATCH}/list)
# Bad input: a clear message and exit code 1, never a crash.
expect(unknown_joint 1 "line 3: unknown joint name 'wrist_l'"
       ${EVALUATE} --truth seq/joints.csv --estimate est_unknown_joint.csv)
expect(bad_number 1 "line 2: field 'u' is not a number"
       ${EVALUATE} --truth seq/joints.csv --estimate est_bad_number.csv)
expect(bad_header 1 "header must be 'frame,joint,u,v,z'"
       ${EVALUATE} --truth seq/joints.csv --estimate est_bad_header.csv)
expect(short_row 1 "expected 5 fields, found 4"
       ${EVALUATE} --truth seq/joints.csv --estimate est_short_row.csv)
expect(duplicate 1 "frame 0 joint top_head twice"
       ${EVALUATE} --truth seq/joints.csv --estimate est_duplicate.csv)
expect(truth_nan 1 "parameter 'truth'.*frame 1 joint shoulder_l"
       ${EVALUATE} --truth truth_nan/joints.csv --estimate est_good.csv)
expect(missing_file 1 "'absent.csv': no such file"
       ${EVALUATE} --truth seq/joints.csv --estimate absent.csv)
expect(missing_option 1 "missing required option --estimate" ${EVALUATE} --truth seq/joints.csv)
expect(bad_list 1 "unknown key 'colour'" ${EVALUATE} --list list_bad.txt)
expect(bad_threshold 1 "--threshold needs a number" ${EVALUATE} --truth seq/joints.csv --estimate est_good.csv --threshold x)
expect(bad_width 1 "parameter .image_width. must be > 0" ${EVALUATE} --truth est_good.csv --estimate est_good.csv --width -3)
expect(zero_threshold 1 "threshold_px" ${EVALUATE} --truth seq/joints.csv --estimate est_good.csv --threshold 0)
expect(help 0 "usage:.*--list FILE.*Protocol" ${EVALUATE} --help)

# --joints: est_no_pelvis is est_good without the pelvis rows. Scored on all nine joints every
# frame is partial; scored on the eight it has, every frame succeeds and no pelvis row is printed.
set(arm_joints top_head,lower_neck,shoulder_l,shoulder_r,elbow_l,elbow_r,hand_l,hand_r)
expect(joints_all_partial 0 "0 complete, 4 partial.*success rate 0.000 \\(0 of 4 frames\\)"
       ${EVALUATE} --truth seq/joints.csv --estimate est_no_pelvis.csv)
expect(joints_subset 0 "4 complete, 0 partial.*scored joints: top_head lower_neck shoulder_l.*lower_neck +1.000 +1.00 +1.00.*shoulder_l.*all +1.000 +1.00 +1.00.*success rate 1.000 \\(4 of 4 frames\\)"
       ${EVALUATE} --truth seq/joints.csv --estimate est_no_pelvis.csv --joints ${arm_joints}
       --csv ${SCRATCH}/subset.csv)
execute_process(COMMAND ${EVALUATE} --truth seq/joints.csv --estimate est_no_pelvis.csv --joints ${arm_joints}
                WORKING_DIRECTORY ${DATA} OUTPUT_VARIABLE subset_out)
file(READ ${SCRATCH}/subset.csv subset_csv)
if(subset_out MATCHES "pelvis +" OR subset_csv MATCHES "pelvis")
  message(SEND_ERROR "joints_subset: the unscored pelvis is reported:\n${subset_out}\n${subset_csv}")
endif()
# A frame without any scored joint is "no pose" even when it gives unscored ones.
expect(joints_none_scored 0 "0 complete, 0 partial, 4 no pose.*success rate 0.000"
       ${EVALUATE} --truth seq/joints.csv --estimate est_no_pelvis.csv --joints pelvis)
expect(joints_unknown 1 "--joints: unknown joint name 'wrist_l'"
       ${EVALUATE} --truth seq/joints.csv --estimate est_good.csv --joints top_head,wrist_l)
expect(joints_twice 1 "--joints: 'hand_l' given twice"
       ${EVALUATE} --truth seq/joints.csv --estimate est_good.csv --joints hand_l,hand_l)
# The ranked layout frame,rank,joint,u,v,z: in est_ranked rank 1 is 9 px right of est_good
# (10 px error, all frames fail at 7.5 px), rank 2 is est_good (1 px). Rank 1 fails every
# frame, Rank 2 (best of the first two by 3-D error) succeeds on every frame; --rank 1 makes
# the second table the first again.
expect(ranked 0 "Rank 1 \\(the highest-scoring candidate\\).*all +1.000 +10.00.*success rate 0.000 \\(0 of 4 frames\\).*Rank 2 \\(the best of the first 2 candidates by mean 3-D joint error\\).*all +1.000 +1.00 +1.00.*success rate 1.000 \\(4 of 4 frames\\)"
       ${EVALUATE} --truth seq/joints.csv --estimate est_ranked.csv --joints ${arm_joints})
expect(ranked_rank_option 0 "Rank 1 \\(the best of the first 1 candidates.*success rate 0.000 \\(0 of 4 frames\\)"
       ${EVALUATE} --truth seq/joints.csv --estimate est_ranked.csv --joints ${arm_joints} --rank 1)
expect(ranked_per_frame 0 "per frame.*R1 image px +R1 depth m +R2 image px +R2 depth m.*est_ranked +3 +10.00 +0.000 +1.00 +0.000"
       ${EVALUATE} --truth seq/joints.csv --estimate est_ranked.csv --joints ${arm_joints} --per-frame)
# est_ranked without depths (a colour estimator's z = nan), camera.txt still beside the
# truth: Rank 2 is picked by the image error (est_good, 1 px), not left at Rank 1 by an
# infinite 3-D error.
file(STRINGS ${DATA}/est_ranked.csv ranked_rows)
set(ranked_2d "")
foreach(row IN LISTS ranked_rows)
  string(REGEX REPLACE ",[^,]*$" ",nan" row "${row}")
  string(APPEND ranked_2d "${row}\n")
endforeach()
string(REGEX REPLACE "^frame,rank,joint,u,v,nan" "frame,rank,joint,u,v,z" ranked_2d "${ranked_2d}")
file(WRITE ${SCRATCH}/est_ranked_2d.csv "${ranked_2d}")
expect(ranked_no_depth 0 "Rank 1 \\(the highest-scoring candidate\\).*all +1.000 +10.00.*success rate 0.000 \\(0 of 4 frames\\).*Rank 2 \\(the best of the first 2 candidates by mean image joint error\\).*all +1.000 +1.00 .*success rate 1.000 \\(4 of 4 frames\\)"
       ${EVALUATE} --truth seq/joints.csv --estimate ${SCRATCH}/est_ranked_2d.csv --joints ${arm_joints})
expect(ranked_gap 1 "est_ranked_gap.csv': frame 0 lacks rank 2"
       ${EVALUATE} --truth seq/joints.csv --estimate est_ranked_gap.csv)
expect(ranked_bad_rank 1 "--rank"
       ${EVALUATE} --truth seq/joints.csv --estimate est_ranked.csv --rank 0)

# Outputs exist and say what they should.
foreach(f mixed.csv frames.csv mixed-frames.svg mixed-joints.svg mixed-success.svg list-success.svg)
  if(NOT EXISTS ${SCRATCH}/${f})
    message(SEND_ERROR "evaluate did not write ${f}")
  endif()
endforeach()
file(READ ${SCRATCH}/frames.csv frames_csv)
if(NOT frames_csv MATCHES "est_mixed,2,no_pose,0,inf,nan" OR NOT frames_csv MATCHES "est_mixed,3,missing,0")
  message(SEND_ERROR "frames.csv lacks the no-pose and missing frames:\n${frames_csv}")
endif()
file(READ ${SCRATCH}/list.csv list_csv)
if(NOT list_csv MATCHES "\nTAM,all,4,0.25," OR NOT list_csv MATCHES "\nALL,all,8,0.625,")
  message(SEND_ERROR "list.csv lacks the category rows:\n${list_csv}")
endif()
file(READ ${SCRATCH}/list-success.svg svg)
if(NOT svg MATCHES "<svg" OR NOT svg MATCHES ">SAPr<" OR NOT svg MATCHES ">ALL<")
  message(SEND_ERROR "list-success.svg is not the per-category bar chart")
endif()

# Viewer: one overlay and a contact sheet; sizes follow the frames (88x72, scale 2).
expect(view_one 0 "\\(176x144, 1 frame" ${VIEW} --input seq --estimate est_mixed.csv --output ${SCRATCH}/one.ppm --frame 1)
expect(view_sheet 0 "\\(364x300, 4 frame" ${VIEW} --input seq --estimate est_mixed.csv --output ${SCRATCH}/sheet.ppm --contact-sheet 4)
expect(view_sheet_clamped 0 "4 frame" ${VIEW} --input seq --output ${SCRATCH}/sheet9.ppm --contact-sheet 9 --columns 2)
expect(view_bad_frame 1 "--frame 9 is not between 0 and 3" ${VIEW} --input seq --output ${SCRATCH}/x.ppm --frame 9)
expect(view_rgb 0 "\\(176x144, 1 frame\\(s\\) from rgb" ${VIEW} --input seq --output ${SCRATCH}/rgb.ppm --source rgb)
expect(view_rgb_past_end 1 "--frame 1 is not between 0 and 0" ${VIEW} --input seq --output ${SCRATCH}/x.ppm --source rgb --frame 1)
expect(view_no_frames 1 "no rgb/000000.ppm" ${VIEW} --input truth_nan --output ${SCRATCH}/x.ppm)
expect(view_bad_source 1 "--source must be depth, rgb or disparity" ${VIEW} --input seq --output ${SCRATCH}/x.ppm --source ir)
expect(view_bad_estimate 1 "unknown joint name" ${VIEW} --input seq --estimate est_unknown_joint.csv --output ${SCRATCH}/x.ppm)
expect(view_disparity 0 "from disparity" ${VIEW} --input seq --estimate est_good.csv --output ${SCRATCH}/disp.ppm --source disparity)
expect(view_png 0 "s.png \\(364x300, 4 frame" ${VIEW} --input seq --estimate est_mixed.csv --output ${SCRATCH}/s.png --contact-sheet 4)
expect(view_no_input 1 "not a directory" ${VIEW} --input absent --output ${SCRATCH}/x.ppm)
