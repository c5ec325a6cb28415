# mvtrack compare end to end: a simulated 3-minute trial with a Motive-layout reference for two
# carried objects, calibrated and tracked; compare with a name map and a measured final
# position must write the report files and figure and find the simulated 0.37 s offset. A
# reference with a non-numeric cell must fail (exit 1) naming the file, line and column.
set(DIR ${OUT_DIR}/compare_trial)
file(REMOVE_RECURSE ${DIR})
foreach(step "simulate;${DIR};--seed;1;--reference;cereal,bread" "calibrate;${DIR}" "track;${DIR}")
  execute_process(COMMAND ${MVTRACK} --quiet ${step} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "mvtrack ${step} failed (${rc}): ${out} ${err}")
  endif()
endforeach()
set(REF ${DIR}/s900t01.mocap.motive.csv)
execute_process(COMMAND ${MVTRACK} --quiet compare ${DIR} --match cereal=cereal --match bread=bread
                        --measured bread=0.7,-0.5,0.75
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "time offset t_ref - t_trial: 0\\.3[4-9]" OR NOT out MATCHES "bread: measured final position")
  message(FATAL_ERROR "unexpected compare output (${rc}):\n${out} ${err}")
endif()
foreach(suffix .txt .csv .samples.csv .yaml .png .svg)
  if(NOT EXISTS ${DIR}/s900t01.mocap.objecttracking.compare${suffix})
    message(FATAL_ERROR "compare did not write s900t01.mocap.objecttracking.compare${suffix}")
  endif()
endforeach()
file(READ ${REF} text)
string(REGEX REPLACE "\n0,0\\.000000," "\n0,abc," text "${text}")
file(WRITE ${DIR}/bad.csv "${text}")
execute_process(COMMAND ${MVTRACK} --quiet compare ${DIR} --reference ${DIR}/bad.csv
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 1 OR NOT err MATCHES "bad.csv:9: column 2: Time: expected a number, got 'abc'")
  message(FATAL_ERROR "a non-numeric cell should fail naming file, line and column (${rc}):\n${out} ${err}")
endif()
