# mvtrack track on a short simulated trial with the issue's bad inputs (issue 5):
#   unknown classes and detections far outside the image: warned about / counted, skipped;
#   a NaN in a detections file and an empty detections file: exit 1 with a message naming
#   the file, and no trajectories, CSV or plots written;
#   poses that put a camera inside the table: a warning naming the camera, tracking still runs;
#   detections made on larger images than the rig says: a warning per camera saying so.
set(W ${OUT_DIR}/track_bad_input)
file(REMOVE_RECURSE ${W})
set(T ${W}/s910t01)
set(P ${T}/s910t01.mocap.objecttracking)
execute_process(COMMAND ${MVTRACK} --quiet simulate ${T} --duration 4 --objects 4 --seed 5 --session 910 --trial 1
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "simulate failed: ${err}")
endif()
file(COPY_FILE ${P}.cameraposes.groundtruth.yaml ${P}.cameraposes.yaml)
set(outputs ${P}.3dtrajetories.yaml ${P}.3dtrajetories.csv ${P}.3dtrajetories.png
            ${P}.3dtrajetories.finalpositions.png)

# track(<expected exit code> [extra arguments of mvtrack track...])
function(track expect_rc)
  file(REMOVE ${outputs})
  execute_process(COMMAND ${MVTRACK} track ${T} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL expect_rc)
    message(FATAL_ERROR "track ${ARGN}: exit ${rc}, expected ${expect_rc}\n${out}\n${err}")
  endif()
  set(LAST "${out}${err}" PARENT_SCOPE)
endfunction()

function(expect_match what)
  if(NOT LAST MATCHES "${what}")
    message(FATAL_ERROR "expected '${what}' in:\n${LAST}")
  endif()
endfunction()

function(expect_no_outputs)
  foreach(f ${outputs})
    if(EXISTS ${f})
      message(FATAL_ERROR "${f} written although track failed")
    endif()
  endforeach()
endfunction()

# The ceiling camera's detections replaced by junk: an unknown class every frame and a
# tracked class 1000 image widths outside the image.
file(RENAME ${P}.ceiling.yolodetections.yaml ${W}/ceiling.yaml)
set(junk "")
foreach(f RANGE 0 119)
  string(APPEND junk "'${f}':\n- [frisbee, [600, 300, 20, 20], 0.9]\n- [plate, [1000000, -1000000, 20, 20], 0.9]\n")
endforeach()
file(WRITE ${P}.ceiling.yolodetections.yaml "${junk}")
track(0)
expect_match("class 'frisbee' \\(camera ceiling\\) is not in the rig config; its detections are skipped")
expect_match("120 invalid, 120 unknown class")
foreach(f ${outputs})
  if(NOT EXISTS ${f})
    message(FATAL_ERROR "${f} missing after tracking with junk detections")
  endif()
endforeach()

# A NaN centre: a parse error naming the file and line, nothing written.
file(WRITE ${P}.ceiling.yolodetections.yaml "'0':\n- [plate, [600, 300, 20, 20], 0.9]\n'1':\n- [plate, [.nan, 300, 20, 20], 0.9]\n")
track(1)
expect_match("ceiling.yolodetections.yaml:4")
expect_match("expected a finite number, got '.nan'")
expect_no_outputs()

# An empty detections file.
file(WRITE ${P}.ceiling.yolodetections.yaml "")
track(1)
expect_match("ceiling.yolodetections.yaml")
expect_match("empty file")
expect_no_outputs()

# Poses with the table-top camera 0.5 m above the floor, under the table top.
file(RENAME ${W}/ceiling.yaml ${P}.ceiling.yolodetections.yaml)
file(READ ${P}.cameraposes.yaml poses)
string(REGEX REPLACE "(table-top:\n  x: [^\n]*\n  \"y\": [^\n]*\n  z: )[^\n]*" "\\10.5" poses "${poses}")
file(WRITE ${P}.cameraposes.yaml "${poses}")
track(0)
expect_match("camera 'table-top' at \\([-0-9.]+, [-0-9.]+, 0.50\\) m is inside/under the 'table' landmarks: check the poses")

# A preset that names no cameras given as the rig (people: a preset holds no room): exit 1
# saying to write a rig config on it, nothing written.
track(1 --config people.yaml)
expect_match("no cameras: a preset names none; write a rig config with `preset: people` and your cameras")
expect_no_outputs()

# A rig config with a flat tracking key of an earlier release: exit 1 naming its new place.
file(WRITE ${W}/old.yaml "preset: tsd\ntracking: {hypotheses: 8}\n")
track(1 --config ${W}/old.yaml)
expect_match("old.yaml:2: 'tracking.hypotheses' has moved: it is now 'tracking.hypotheses.count'")
expect_no_outputs()

# Detections made on 1280 x 720 frames with a rig config that says 640 x 360: tracking runs,
# and a warning per camera says how many boxes lie outside its image and what to give.
execute_process(COMMAND ${MVTRACK} --quiet config show RESULT_VARIABLE rc OUTPUT_VARIABLE shown)
string(REPLACE "width_px: 1280, height_px: 720" "width_px: 640, height_px: 360" small "${shown}")
if(small STREQUAL shown)
  message(FATAL_ERROR "config show: no 'width_px: 1280, height_px: 720' to replace")
endif()
file(WRITE ${W}/small.yaml "${small}")
track(0 --config ${W}/small.yaml)
expect_match("camera '[a-z-]+': [0-9]+ of [0-9]+ boxes \\([0-9]+ %\\) lie outside its 640 x 360 px image")
expect_match("Give the camera the intrinsics of the video they were made on")
