# One real-data check through the CLI, as a user from another lab would run it: unpack the
# shared tarball into the build folder, `mvtrack convert cmc|wildtrack`, `mvtrack track`,
# `mvtrack evaluate --json`, and compare MOTA / IDF1 with the floors given.
#
#   -DMVTRACK=<binary> -DDATA_DIR=<shared data> -DWORK_DIR=<build folder> -DCASE=<name>
#   -DMIN_MOTA=<x> -DMIN_IDF1=<y> -DMAX_MOTA=<x> -DMAX_IDF1=<y>
# CASE: cmc1, cmc2, wildtrack, wildtrack-preset (our tracker), cmc1-baseline, cmc2-baseline (the CMC authors'
# own tracker output EST_J_*, scored by our evaluator).
# Prints "SKIPPED: ..." (ctest SKIP_REGULAR_EXPRESSION) when the shared data is absent.

function(run_checked)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    string(REPLACE ";" " " cmd "${ARGN}")
    message(FATAL_ERROR "failed (${rc}): ${cmd}\n${out}\n${err}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

if(CASE MATCHES "^cmc([12])")
  set(k ${CMAKE_MATCH_1})
  set(tarball ${DATA_DIR}/real/cmc/CMC${k}.tar.xz)
  set(cameras ${DATA_DIR}/real/cmc/camera_matrices_P_3x4.txt)
  if(k EQUAL 1)
    set(gt_name J_1_1)
  else()
    set(gt_name J_5_2)
  endif()
elseif(CASE MATCHES "^wildtrack")
  set(tarball ${DATA_DIR}/real/wildtrack/wildtrack-first200.tar.xz)
else()
  message(FATAL_ERROR "unknown CASE '${CASE}'")
endif()
if(NOT EXISTS ${tarball})
  message("SKIPPED: ${tarball} is absent (configure with -DMVTRACK_EXTERNAL_DATA_DIR=<shared>/data)")
  return()
endif()

set(unpacked ${WORK_DIR}/unpacked/${CASE})
set(trial ${WORK_DIR}/${CASE})
file(REMOVE_RECURSE ${unpacked} ${trial})
file(ARCHIVE_EXTRACT INPUT ${tarball} DESTINATION ${unpacked})

if(CASE MATCHES "^cmc")
  set(devkit ${unpacked}/release/amilan-motchallenge-devkit-CLEARMOT)
  run_checked(${MVTRACK} convert cmc
              --detections ${unpacked}/Detections/results/faster_rcnn_resnet50_coco_2018_01_28/CMC${k}
              --cameras ${cameras} --truth ${devkit}/GT_${gt_name}_WORLD_CENTROID.txt ${trial})
  if(CASE MATCHES "baseline$")
    set(tracks ${trial}/baseline.3dtrajetories.csv)
    run_checked(${MVTRACK} convert trajectories ${devkit}/EST_${gt_name}_WORLD_CENTROID.txt ${tracks}
                --from mot3d --class person --config ${trial}/rig.yaml)
    set(evaluate_args --truth ${trial}/groundtruth.csv --tracks ${tracks})
  else()
    run_checked(${MVTRACK} track ${trial} --config ${trial}/rig.yaml)
    set(evaluate_args ${trial})
  endif()
  # CMC's CLEAR-MOT: 3D centroid distance, 0.5 m (the people preset's threshold).
  list(APPEND evaluate_args --threshold 0.5)
else()
  # The calibration pair alone (intr_/extr_ XML, tvec in cm) into a rig config in metres:
  # CVLab1 hangs 2.89 m above the ground.
  run_checked(${MVTRACK} convert calibration ${unpacked}/calibrations ${WORK_DIR}/${CASE}_cameras.yaml --to config
              --units cm --intrinsics-folder intrinsic_zero --image-size 1920x1080 --config people.yaml)
  file(READ ${WORK_DIR}/${CASE}_cameras.yaml cameras_yaml)
  if(NOT cameras_yaml MATCHES "name: CVLab1\n[^\n]*width_px: 1920, height_px: 1080}\n[^\n]*z: 2\\.88")
    message(FATAL_ERROR "convert calibration: unexpected rig config:\n${cameras_yaml}")
  endif()
  run_checked(${MVTRACK} convert wildtrack --annotations ${unpacked}/annotations_positions
              --calibrations ${unpacked}/calibrations ${trial})
  if(CASE STREQUAL "wildtrack-preset")
    # The people preset as it is, without the presets for what the importer knows of the data
    # (annotated boxes: three cameras to start a track, association camera by camera; truth on
    # the ground plane: the box centre tracked).
    file(READ ${trial}/rig.yaml rig_yaml)
    string(REGEX REPLACE "(^|\n)preset: [^\n]*\n" "\\1preset: people\n" rig_yaml "${rig_yaml}")
    if(NOT rig_yaml MATCHES "(^|\n)preset: people\n" OR rig_yaml MATCHES "\ntracking:")
      message(FATAL_ERROR "could not set the people preset alone in ${trial}/rig.yaml")
    endif()
    file(WRITE ${trial}/rig.yaml "${rig_yaml}")
  endif()
  run_checked(${MVTRACK} track ${trial} --config ${trial}/rig.yaml)
  # WILDTRACK's standard: ground-plane distance, 1 m.
  set(evaluate_args ${trial} --ground-plane --threshold 1)
endif()

run_checked(${MVTRACK} evaluate ${evaluate_args} --config ${trial}/rig.yaml --class person
            --json ${trial}/evaluation.json)
message("${last_output}")
file(READ ${trial}/evaluation.json json)
string(JSON mota GET "${json}" overall mota)
string(JSON idf1 GET "${json}" overall idf1)
message("${CASE}: MOTA ${mota}, IDF1 ${idf1} (expected MOTA in [${MIN_MOTA}, ${MAX_MOTA}], "
        "IDF1 in [${MIN_IDF1}, ${MAX_IDF1}])")
if(mota STREQUAL "null" OR idf1 STREQUAL "null" OR mota LESS MIN_MOTA OR idf1 LESS MIN_IDF1 OR
   mota GREATER MAX_MOTA OR idf1 GREATER MAX_IDF1)
  message(FATAL_ERROR "${CASE}: MOTA ${mota} / IDF1 ${idf1} outside [${MIN_MOTA}, ${MAX_MOTA}] / "
                      "[${MIN_IDF1}, ${MAX_IDF1}]")
endif()
