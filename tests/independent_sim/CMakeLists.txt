# Two trials of an independent TSD-like simulator (../shared/data/independent-sim, README
# there): `mvtrack track` with the built-in TSD config, then `mvtrack evaluate` at 0.15 m
# (salt/sugar and the salad utensils merged, as the paper scores). Each test unpacks its
# tarball into the build folder and is skipped (with a message) when the data is absent.
# Floors: issue 14's bars (s951t01 MOTA >= 0.90 and IDF1 >= 0.90, s952t01 MOTA >= 0.75), a
# little below what the tracker reaches today (s951t01 0.928 / 0.922, s952t01 0.887 / 0.929;
# 0.914 / 0.871 and 0.792 / 0.613 before the estimated pixel noise and the linking from the
# last frame two cameras fixed; 0.927 / 0.908 with a linking reach of 1 m/s).
set(MVTRACK_EXTERNAL_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder holding the shared data from elsewhere (independent-sim/, real/)")

# mvtrack_independent_sim_test(<name> <trial> <min MOTA> <min IDF1> [<cameras kept>;... <expected output>])
function(mvtrack_independent_sim_test name trial min_mota min_idf1)
  set(keep "")
  set(expect "")
  if(ARGC GREATER 4)
    set(keep "${ARGV4}")
    set(expect "${ARGV5}")
  endif()
  add_test(NAME independent_sim.${name} COMMAND ${CMAKE_COMMAND}
    -DMVTRACK=$<TARGET_FILE:mvtrack> -DDATA_DIR=${MVTRACK_EXTERNAL_DATA_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR} -DTRIAL=${trial} -DNAME=${name} -DMIN_MOTA=${min_mota}
    -DMIN_IDF1=${min_idf1} "-DKEEP_CAMERAS=${keep}" "-DEXPECT_OUTPUT=${expect}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/independent_sim_test.cmake)
  set_tests_properties(independent_sim.${name} PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED: " TIMEOUT 600)
endfunction()

mvtrack_independent_sim_test(s951t01 s951t01 0.90 0.90)
mvtrack_independent_sim_test(s952t01 s952t01 0.85 0.90)
# The same trials seen by two cameras only (table-side and front), built-in config: the
# third view a class with several instances waits for by default cannot come, and the track
# command says what it adapted; a resting object one camera sees and the other misses keeps its
# track (tracking.ending.max_cameras_missing_at_rest), and one that stayed at its place through
# a gap is written through it (tracking.linking.fill_gaps_at_rest). Floors a little below
# today's figures, 0.855 / 0.808 and 0.635 / 0.621 (docs/results.md, "Two cameras"; 0.808 /
# 0.784 and 0.558 / 0.587 without the filled gaps); issue 28's bar for held-out trials is 0.75 / 0.70.
mvtrack_independent_sim_test(s951t01_two_cameras s951t01 0.84 0.79 "table-side;front"
                             "adapted to this rig: tracking.initiation.multi_class_min_cameras 3 -> 2")
mvtrack_independent_sim_test(s952t01_two_cameras s952t01 0.62 0.60 "table-side;front"
                             "written through a gap at one place")

# The same trial through cameras of a third and of half the resolution (every box and the
# built-in intrinsics rescaled: a 4K and a 640 x 360 camera on the same mounts): the pixel noise
# is estimated and the gates are in sigmas, so the figures stay within a hundredth of the
# trial's own (docs/results.md, "Other image sizes").
find_package(Python3 REQUIRED COMPONENTS Interpreter)
foreach(scale 3 0.5)
  add_test(NAME independent_sim.s951t01_images_x${scale} COMMAND ${CMAKE_COMMAND}
    -DMVTRACK=$<TARGET_FILE:mvtrack> -DDATA_DIR=${MVTRACK_EXTERNAL_DATA_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR} -DTRIAL=s951t01 -DNAME=s951t01_images_x${scale} -DMIN_MOTA=0.91
    -DMIN_IDF1=0.90 -DSCALE=${scale} -DPYTHON=$<TARGET_FILE:Python3::Interpreter>
    -DRESCALE=${CMAKE_SOURCE_DIR}/scripts/rescale_trial.py
    -P ${CMAKE_CURRENT_SOURCE_DIR}/independent_sim_test.cmake)
  set_tests_properties(independent_sim.s951t01_images_x${scale} PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED: "
                       TIMEOUT 600)
endforeach()
