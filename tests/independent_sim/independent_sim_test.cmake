# Unpacks ${DATA_DIR}/independent-sim/${TRIAL}.tar.xz into ${WORK_DIR} (with KEEP_CAMERAS, a
# list, only those cameras' detections are kept: a smaller rig; with SCALE, every box and the
# built-in config's intrinsics are multiplied by it, scripts/rescale_trial.py: cameras of another
# resolution), tracks it with the built-in config (its output must match EXPECT_OUTPUT when given), evaluates it against its gt.csv and asserts MOTA >= MIN_MOTA, IDF1 >=
# MIN_IDF1, and that every tracklet point lies in the tracking volume (none was ended there
# without its good part: the tracker writes only points inside; checked here on z).
cmake_policy(SET CMP0057 NEW)  # if(IN_LIST) in script mode
set(pack ${DATA_DIR}/independent-sim/${TRIAL}.tar.xz)
if(NOT EXISTS ${pack})
  message("SKIPPED: ${pack} is absent (configure with -DMVTRACK_EXTERNAL_DATA_DIR=<shared>/data)")
  return()
endif()
set(dir ${WORK_DIR}/${TRIAL})
if(KEEP_CAMERAS)  # a smaller rig: the other cameras' detections are removed
  set(dir ${WORK_DIR}/${NAME})
  file(REMOVE_RECURSE ${dir})
  file(ARCHIVE_EXTRACT INPUT ${pack} DESTINATION ${dir}.unpack)
  file(RENAME ${dir}.unpack/${TRIAL} ${dir})
  file(REMOVE_RECURSE ${dir}.unpack)
  file(GLOB all_detections ${dir}/*.yolodetections.yaml)
  foreach(f ${all_detections})
    string(REGEX REPLACE ".*objecttracking\\.([^.]+)\\.yolodetections\\.yaml$" "\\1" camera ${f})
    if(NOT camera IN_LIST KEEP_CAMERAS)
      file(REMOVE ${f})
    endif()
  endforeach()
elseif(SCALE)  # cameras of another resolution: boxes and intrinsics rescaled
  set(dir ${WORK_DIR}/${NAME})
  file(REMOVE_RECURSE ${dir} ${dir}.unpack)
  file(ARCHIVE_EXTRACT INPUT ${pack} DESTINATION ${dir}.unpack)
  execute_process(COMMAND ${MVTRACK} config show OUTPUT_FILE ${dir}.unpack/builtin.yaml RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "config show failed (${rc})")
  endif()
  execute_process(COMMAND ${PYTHON} ${RESCALE} ${dir}.unpack/${TRIAL} ${dir} ${SCALE}
                          --config ${dir}.unpack/builtin.yaml RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "rescale_trial failed (${rc}): ${out} ${err}")
  endif()
  message("${out}")
  file(REMOVE_RECURSE ${dir}.unpack)
  set(track_config --config ${dir}/rig.yaml)
else()
  file(REMOVE_RECURSE ${dir})
  file(ARCHIVE_EXTRACT INPUT ${pack} DESTINATION ${WORK_DIR})
endif()
execute_process(COMMAND ${MVTRACK} track ${dir} ${track_config} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "track failed (${rc}): ${out} ${err}")
endif()
message("${out}")
if(EXPECT_OUTPUT AND NOT out MATCHES "${EXPECT_OUTPUT}")
  message(FATAL_ERROR "track did not print '${EXPECT_OUTPUT}': ${out}")
endif()
execute_process(COMMAND ${MVTRACK} evaluate ${dir} --truth ${dir}/gt.csv --json ${dir}/eval.json
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "evaluate failed (${rc}): ${out} ${err}")
endif()
message("${out}")
file(READ ${dir}/eval.json json)
string(JSON mota GET "${json}" overall mota)
string(JSON idf1 GET "${json}" overall idf1)
message("${NAME}: MOTA ${mota} (floor ${MIN_MOTA}), IDF1 ${idf1} (floor ${MIN_IDF1}) at 0.15 m")
if(mota LESS MIN_MOTA OR idf1 LESS MIN_IDF1)
  message(FATAL_ERROR "${NAME}: MOTA ${mota} / IDF1 ${idf1} below the floors ${MIN_MOTA} / ${MIN_IDF1}")
endif()
# The derived volume of the TSD rig on these poses spans x -2.2..2.6 m, y -2.8..2.8 m (the
# landmarks and cameras plus 0.5 m) and z -0.5..5.4 m (the floor minus 0.5 m to 0.5 m above
# the ceiling camera): no written point may lie beyond |x|, |y| >= 3 m, z < -0.5 m or z >= 5.4 m.
set(lead "^[0-9]+,(\"[^\"]*\"|[^,]*),[0-9]+,[^,]*,")
set(big "-?([3-9]|[1-9][0-9]+)\\.[0-9]*,")
file(STRINGS ${dir}/${TRIAL}.mocap.objecttracking.3dtrajetories.csv outside
     REGEX "${lead}(${big}|[^,]*,${big}|[^,]*,[^,]*,(-([1-9][0-9]*\\.|0\\.[5-9])[0-9]*|([6-9]|[1-9][0-9]+)\\.[0-9]*|5\\.[4-9][0-9]*),)")
list(LENGTH outside n)
if(n GREATER 0)
  list(GET outside 0 first)
  message(FATAL_ERROR "${TRIAL}: ${n} tracklet points outside the tracking volume, e.g. ${first}")
endif()
