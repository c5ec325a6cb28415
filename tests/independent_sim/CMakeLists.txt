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

# mvtrack_independent_sim_test(<trial> <min MOTA> <min IDF1>)
function(mvtrack_independent_sim_test trial min_mota min_idf1)
  add_test(NAME independent_sim.${trial} COMMAND ${CMAKE_COMMAND}
    -DMVTRACK=$<TARGET_FILE:mvtrack> -DDATA_DIR=${MVTRACK_EXTERNAL_DATA_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR} -DTRIAL=${trial} -DMIN_MOTA=${min_mota} -DMIN_IDF1=${min_idf1}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/independent_sim_test.cmake)
  set_tests_properties(independent_sim.${trial} PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED: " TIMEOUT 600)
endfunction()

mvtrack_independent_sim_test(s951t01 0.90 0.90)
mvtrack_independent_sim_test(s952t01 0.85 0.90)
