# mvtrack convert smoke test on the real binary: a calibration TOML (cm) → OpenCV YAML (m) →
# TOML (cm) must give back the translations to 10 digits (unit scaling rounds in the last
# bits, so no byte comparison); MOT detections → TSD YAML → MOT → TSD YAML likewise;
# a broken MOT file must fail with exit code 1 and a message naming file, line and column.
set(D ${OUT_DIR}/convert_smoke)
file(REMOVE_RECURSE ${D})
file(MAKE_DIRECTORY ${D})

function(run_ok)
  execute_process(COMMAND ${MVTRACK} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "mvtrack ${ARGN} failed (${rc}): ${out} ${err}")
  endif()
endfunction()

function(expect_same a b)
  file(READ ${a} ta)
  file(READ ${b} tb)
  if(NOT ta STREQUAL tb)
    message(FATAL_ERROR "${a} and ${b} differ:\n${ta}\n---\n${tb}")
  endif()
endfunction()

file(WRITE ${D}/anipose.toml [=[
[cam_0]
name = "table-side"
size = [1280, 720]
matrix = [[750.0, 0.0, 640.0], [0.0, 750.0, 360.0], [0.0, 0.0, 1.0]]
distortions = [0.0903886121, -0.189294119, 0.0, 0.0, 0.0]
rotation = [1.2, -1.1, 1.3]
translation = [12.5, -30.0, 210.0]

[cam_1]
name = "ceiling"
size = [1280, 720]
matrix = [[751.0, 0.0, 641.0], [0.0, 749.0, 359.0], [0.0, 0.0, 1.0]]
distortions = [0.09, -0.19]
rotation = [3.0, 0.1, -0.05]
translation = [-6.0, 28.0, 488.0]
]=])
run_ok(convert calibration ${D}/anipose.toml ${D}/opencv.yml --units cm --out-units m)
run_ok(convert calibration ${D}/opencv.yml ${D}/back.toml --out-units cm)
file(READ ${D}/back.toml back)
# 12.5, -30, 210 and -6, 28, 488 cm, each to 10 significant digits.
set(n125 "12\\.(5|4999999999)[0-9]*")
set(n30 "-(30\\.0|29\\.999999999)[0-9]*")
set(n210 "(210\\.0|209\\.999999999)[0-9]*")
set(n6 "-(6\\.0|5\\.9999999999)[0-9]*")
set(n28 "(28\\.0|27\\.999999999)[0-9]*")
set(n488 "(488\\.0|487\\.99999999)[0-9]*")
if(NOT back MATCHES "translation = \\[${n125}, ${n30}, ${n210}\\]" OR
   NOT back MATCHES "translation = \\[${n6}, ${n28}, ${n488}\\]")
  message(FATAL_ERROR "translations did not survive cm -> m -> cm:\n${back}")
endif()
file(READ ${D}/opencv.yml yml)
if(NOT yml MATCHES "camera_name: ceiling")
  message(FATAL_ERROR "opencv.yml lacks the camera names:\n${yml}")
endif()
run_ok(convert calibration ${D}/back.toml ${D}/s.mocap.objecttracking.cameraposes.yaml --units cm)
file(READ ${D}/s.mocap.objecttracking.cameraposes.yaml poses)
# The ceiling camera's centre is about 4.9 m up: the TSD file is in metres, whatever --units says.
if(NOT poses MATCHES "ceiling:\n  x: [-0-9.e]+\n  \"y\": [-0-9.e]+\n  z: 4\\.8")
  message(FATAL_ERROR "cameraposes.yaml not in metres:\n${poses}")
endif()
run_ok(convert calibration ${D}/back.toml ${D}/rig.yaml --units cm --to config)
run_ok(config check --config ${D}/rig.yaml)

file(WRITE ${D}/det.txt "1,-1,100,200,50,80,0.9,-1,-1,-1\n3,-1,10.5,20.25,4,6,0.25,-1,-1,-1\n")
run_ok(convert detections ${D}/det.txt ${D}/det.yaml --class cup-coffee)
run_ok(convert detections ${D}/det.yaml ${D}/det_back.txt)
run_ok(convert detections ${D}/det_back.txt ${D}/det_again.yaml)
expect_same(${D}/det.yaml ${D}/det_again.yaml)

file(WRITE ${D}/bad.txt "1,-1,100,200,50,80,0.9\n2,-1,nan,200,50,80,0.9\n")
execute_process(COMMAND ${MVTRACK} convert detections ${D}/bad.txt ${D}/bad.yaml --class cup
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 1 OR NOT err MATCHES "bad.txt:2: column 3 \\(bb_left\\)" OR EXISTS ${D}/bad.yaml)
  message(FATAL_ERROR "broken MOT file: expected exit 1 with file:line: column, got ${rc}: ${err}")
endif()

file(WRITE ${D}/traj.yaml "- [plate, [[0, [0.38, -1.6, 0.73], [[0.0001, 0, 0], [0, 0.0001, 0], [0, 0, 0.0001]]], [1, [0.4, -1.5, 0.74], [[0.0001, 0, 0], [0, 0.0001, 0], [0, 0, 0.0001]]]]]\n")
run_ok(convert trajectories ${D}/traj.yaml ${D}/traj.txt)
run_ok(convert trajectories ${D}/traj.yaml ${D}/traj.csv)
file(READ ${D}/traj.txt mot3d)
# The TSD YAML has no camera counts, so points read back as predicted (conf 0.5).
if(NOT mot3d STREQUAL "1,1,-1,-1,-1,-1,0.5,0.38,-1.6,0.73\n2,1,-1,-1,-1,-1,0.5,0.4,-1.5,0.74\n")
  message(FATAL_ERROR "MOT 3D output:\n${mot3d}")
endif()
run_ok(convert trajectories ${D}/traj.csv ${D}/traj_back.yaml)
run_ok(convert trajectories ${D}/traj.yaml ${D}/traj_written.yaml)
expect_same(${D}/traj_written.yaml ${D}/traj_back.yaml)
