# module tracking: see docs/architecture.md
mvtrack_add_library(NAME mvtrack_tracking
  SRCS
    acceleration_noise_estimator.cc
    assignment.cc
    associator.cc
    beam_search.cc
    deleter.cc
    detection_source.cc
    duplicate_merger.cc
    gap_evidence.cc
    ekf_update.cc
    hypothesiser.cc
    imm_filter.cc
    initiator.cc
    measurement_model.cc
    motion_model.cc
    multi_view_association.cc
    persistent_error.cc
    pixel_noise_estimator.cc
    rts_smoother.cc
    sequence_statistics.cc
    tracker.cc
    tracker_options.cc
    tracklet_linking.cc
    tracking_volume.cc
    triangulation.cc
  PUBLIC_LINK mvtrack_io mvtrack_camera mvtrack_util)

mvtrack_add_test(NAME tracking_test
  SRCS acceleration_noise_estimator_test.cc assignment_test.cc ekf_update_test.cc imm_filter_test.cc motion_model_test.cc initiator_test.cc multi_view_association_test.cc
       rts_smoother_test.cc tracker_test.cc tracklet_linking_test.cc detection_source_test.cc
       tracker_rules_test.cc tracking_volume_test.cc
       pixel_noise_estimator_test.cc persistent_error_test.cc beam_search_test.cc tracker_people_test.cc
       hypothesiser_test.cc measurement_model_test.cc measurement_boxes_test.cc measurement_depth_test.cc associator_test.cc deleter_test.cc
       duplicate_merger_test.cc gap_evidence_test.cc tracker_options_test.cc sequence_statistics_test.cc
  LINK mvtrack_tracking)

# The accuracy bars on a simulated 3-minute paper-preset trial (simulation + evaluation are
# test-only dependencies: the library itself stays on io, camera, util).
mvtrack_add_test(NAME tracking_accuracy_test
  SRCS tracker_accuracy_test.cc
  LINK mvtrack_tracking mvtrack_simulation mvtrack_evaluation)
