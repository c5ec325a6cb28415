# mvtrack evaluate on a hand-written trial folder: truth "salt" and a track "salt/sugar" that
# the built-in TSD config merges, 1 cm off in frames 0..9 -> MOTA 1, MOTP 1 cm; the JSON
# states the threshold. Then the explicit --truth/--tracks form with --threshold 0.005 m,
# where the 1 cm error no longer matches -> MOTA -1.
set(DIR ${OUT_DIR}/evaluate_trial)
file(REMOVE_RECURSE ${DIR})
file(MAKE_DIRECTORY ${DIR})
set(truth "frame,object_id,class,x_m,y_m,z_m,num_cameras\n")
set(tracks "tracklet_id,class,frame,t_s,x_m,y_m,z_m,cov_xx,cov_xy,cov_xz,cov_yy,cov_yz,cov_zz,num_cameras\n")
foreach(f RANGE 0 9)
  string(APPEND truth "${f},1,salt,0.5,0.2,0.8,3\n")
  string(APPEND tracks "0,salt/sugar,${f},0,0.51,0.2,0.8,0.0001,0,0,0.0001,0,0.0001,3\n")
endforeach()
file(WRITE ${DIR}/groundtruth.csv "${truth}")
file(WRITE ${DIR}/s001t01.mocap.objecttracking.3dtrajetories.csv "${tracks}")

execute_process(COMMAND ${MVTRACK} evaluate ${DIR} --per-class --json ${DIR}/eval.json
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "evaluate failed (${rc}): ${out} ${err}")
endif()
if(NOT out MATCHES "Match threshold 0.15 m" OR NOT out MATCHES "salt/sugar +1 +1 +1.000 +1.00")
  message(FATAL_ERROR "unexpected evaluate output:\n${out}")
endif()
file(READ ${DIR}/eval.json json)
if(NOT json MATCHES "\"match_threshold_m\": 0.15" OR NOT json MATCHES "\"mota\": 1,")
  message(FATAL_ERROR "unexpected evaluate JSON:\n${json}")
endif()

execute_process(COMMAND ${MVTRACK} evaluate --truth ${DIR}/groundtruth.csv
                        --tracks ${DIR}/s001t01.mocap.objecttracking.3dtrajetories.csv --threshold 0.005
                RESULT_VARIABLE rc2 OUTPUT_VARIABLE out2 ERROR_VARIABLE err2)
if(NOT rc2 EQUAL 0 OR NOT out2 MATCHES "Match threshold 0.005 m" OR NOT out2 MATCHES "all +1 +1 +-1.000")
  message(FATAL_ERROR "unexpected evaluate --threshold output (${rc2}):\n${out2} ${err2}")
endif()
