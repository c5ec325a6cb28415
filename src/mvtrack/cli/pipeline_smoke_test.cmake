# End-to-end smoke test of the pipeline commands on short simulated trials:
#   demo; run (twice: the second run finds every stage up to date; --from track reruns);
#   batch over three trials, one of them broken, which fails alone;
#   calibrate on a copy of the real s028t01 annotations.
include(${CMAKE_CURRENT_LIST_DIR}/run_checked.cmake)

set(W ${OUT_DIR}/pipeline_smoke)
file(REMOVE_RECURSE ${W})
file(MAKE_DIRECTORY ${W})

run_checked(${MVTRACK} --quiet demo --out ${W}/demo --duration 20 --objects 6 --seed 2)
if(NOT LAST_OUT MATCHES "MOTA" OR NOT LAST_OUT MATCHES "paper's method")
  message(FATAL_ERROR "demo summary lacks metrics:\n${LAST_OUT}")
endif()
foreach(f s900t01.mocap.objecttracking.3dtrajetories.yaml s900t01.mocap.objecttracking.3dtrajetories.csv
          s900t01.mocap.objecttracking.3dtrajetories.png s900t01.mocap.objecttracking.cameraposes.yaml
          s900t01.evaluation.json)
  if(NOT EXISTS ${W}/demo/${f})
    message(FATAL_ERROR "demo did not write ${f}")
  endif()
endforeach()

run_checked(${MVTRACK} --quiet simulate ${W}/data/s901/t01 --duration 10 --objects 5 --session 901 --trial 1)
run_checked(${MVTRACK} --quiet run ${W}/data/s901/t01)
if(NOT LAST_OUT MATCHES "evaluate +ran")
  message(FATAL_ERROR "first run did not evaluate:\n${LAST_OUT}")
endif()
run_checked(${MVTRACK} --quiet run ${W}/data/s901/t01)
if(LAST_OUT MATCHES " ran ")
  message(FATAL_ERROR "second run reran a stage:\n${LAST_OUT}")
endif()
run_checked(${MVTRACK} --quiet run ${W}/data/s901/t01 --from track)
if(NOT LAST_OUT MATCHES "track +ran" OR LAST_OUT MATCHES "calibrate +ran")
  message(FATAL_ERROR "--from track did not rerun exactly track and later:\n${LAST_OUT}")
endif()

run_checked(${MVTRACK} --quiet simulate ${W}/data/s901/t02 --duration 10 --objects 5 --session 901 --trial 2)
run_checked(${MVTRACK} --quiet simulate ${W}/data/s902/t01 --duration 10 --objects 5 --session 902 --trial 1)
file(WRITE ${W}/data/s902/t01/s902t01.mocap.objecttracking.imageannotations.yaml "table-side: [1, 2\n")
execute_process(COMMAND ${MVTRACK} --quiet batch ${W}/data --jobs 2 RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0)
  message(FATAL_ERROR "batch with a broken trial exited 0:\n${out}")
endif()
if(NOT out MATCHES "2 of 3 trials ok" OR NOT out MATCHES "s902t01 +failed")
  message(FATAL_ERROR "batch summary wrong:\n${out}\n${err}")
endif()
if(NOT EXISTS ${W}/data/mvtrack_batch_summary.csv OR NOT EXISTS ${W}/data/mvtrack_batch_summary.png)
  message(FATAL_ERROR "batch wrote no summary CSV/plot")
endif()

if(EXISTS ${SHARED}/data/tsd-s028t01/s028t01.mocap.objecttracking.imageannotations.yaml)
  file(COPY ${SHARED}/data/tsd-s028t01/s028t01.mocap.objecttracking.imageannotations.yaml DESTINATION ${W}/s028t01)
  run_checked(${MVTRACK} --quiet calibrate ${W}/s028t01 --no-images)
  if(NOT EXISTS ${W}/s028t01/s028t01.mocap.objecttracking.cameraposes.yaml)
    message(FATAL_ERROR "calibrate wrote no poses")
  endif()
endif()
