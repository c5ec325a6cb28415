# Real data from elsewhere (../shared/data/real, README there): the CLI on CMC and WILDTRACK,
# and our evaluator on the CMC authors' published tracker output. Each test unpacks its
# tarball into the build folder and is skipped (with a message) when the data is absent.
#
# Floors: the issue's bars (issue 14) are CMC1 MOTA >= 0.90, CMC2 MOTA >= 0.85, IDF1 >= 0.85
# on both (0.5 m, 3D), WILDTRACK MOTA >= 0.85 / IDF1 >= 0.80 (1 m, ground plane). The tracker
# tests assert what the tracker reaches today (never below 0) and are raised as it improves.
set(MVTRACK_EXTERNAL_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder holding real/cmc and real/wildtrack (the shared data)")

# mvtrack_real_data_test(<case> <min MOTA> <min IDF1> [<max MOTA> <max IDF1>])
function(mvtrack_real_data_test case min_mota min_idf1)
  set(max_mota 1)
  set(max_idf1 1)
  if(ARGC GREATER 3)
    set(max_mota ${ARGV3})
    set(max_idf1 ${ARGV4})
  endif()
  add_test(NAME real_data.${case} COMMAND ${CMAKE_COMMAND}
    -DMVTRACK=$<TARGET_FILE:mvtrack> -DDATA_DIR=${MVTRACK_EXTERNAL_DATA_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR} -DCASE=${case} -DMIN_MOTA=${min_mota} -DMIN_IDF1=${min_idf1}
    -DMAX_MOTA=${max_mota} -DMAX_IDF1=${max_idf1}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/real_data_test.cmake)
  set_tests_properties(real_data.${case} PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED: " TIMEOUT 600)
endfunction()

# The CMC authors' GLMB output scored by our CLEAR-MOT/IDF1: their published figures are
# CMC1 1.000 / 1.000 and CMC2 MOTA 0.938 / IDF1 0.967 at 0.5 m; we reproduce them to 0.005.
mvtrack_real_data_test(cmc1-baseline 0.995 0.995 1 1)
mvtrack_real_data_test(cmc2-baseline 0.933 0.962 0.943 0.972)

# mvtrack with the people preset (`mvtrack convert cmc|wildtrack` -> track -> evaluate).
# Measured (0.5 m 3D for CMC, 1 m ground plane for WILDTRACK), floors a little below:
#   CMC1       0.992 / 0.996  (issue 14's bar 0.90 / 0.85: met; 0.994 / 0.997 keeping copies
#              of a history in the beam, hypothesis_merge_chi2: 0)
#   CMC2       0.980 / 0.971  (bar 0.85 / 0.85: met; over 32 perturbed runs 0.971 / 0.863;
#              0.974 / 0.871 allowing two tracks in one place, exclusion_distance_m: 0 (32
#              runs 0.967 / 0.832),
#              0.956 / 0.673 keeping copies of a history in the beam (32 runs 0.943 / 0.682),
#              0.875 / 0.606 before
#              boxes from the floor (over the 32 perturbed runs 0.881 / 0.566 -> 0.943 /
#              0.682), 0.587 / 0.311 before
#              box-size noise, one motion model, the 0.3 m merge distance and the geometric
#              gate, 0.860 / 0.511 before the box-height term, 0.868 / 0.574 before boxes
#              cut at the bottom were read, 0.851 / 0.525 before 32 hypotheses; CMC2's IDF1
#              swings by +-0.08 with any small change: over 32 runs with 5 % of the boxes
#              dropped, scripts/perturbed_runs.py, the cut boxes raised the mean from
#              0.832 / 0.493 to 0.860 / 0.571, the hypotheses to 0.881 / 0.566)
#   WILDTRACK  0.932 / 0.910  (bar 0.85 / 0.80: met; 0.925 / 0.908 keeping copies of a history
#              in the beam, 0.920 / 0.905 before the people
#              preset's vertical noise of its own) with the settings `convert wildtrack`
#              writes for annotated boxes (multi_view, two cameras to start a track, the
#              boxes' bottom centres tracked; 0.876 / 0.861 with their centres, 0.907 / 0.898
#              before the hypotheses);
#              the preset alone (wildtrack-preset) 0.878 / 0.887 (0.879 / 0.892 allowing two
#              tracks in one place, 0.867 / 0.888 keeping copies,
#              0.813 / 0.874 before boxes
#              from the floor, 0.772 / 0.820 before the
#              box-height term, 0.804 / 0.845 before cut boxes: annotated boxes are never cut,
#              0.790 / 0.831 before the hypotheses)
mvtrack_real_data_test(cmc1 0.98 0.98)
mvtrack_real_data_test(cmc2 0.97 0.94)
mvtrack_real_data_test(wildtrack 0.92 0.90)
mvtrack_real_data_test(wildtrack-preset 0.86 0.88)
