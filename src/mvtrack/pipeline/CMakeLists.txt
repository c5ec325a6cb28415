# module pipeline: the stages over a trial folder, `run`, `batch`, `demo`.
mvtrack_add_library(NAME mvtrack_pipeline
  SRCS
    batch.cc
    batch_summary.cc
    compare_trial.cc
    demo.cc
    run_trial.cc
    stage_stamp.cc
    trial_detection.cc
    trial_stages.cc
  PUBLIC_LINK mvtrack_calibration mvtrack_detection mvtrack_evaluation mvtrack_plotting mvtrack_simulation
    mvtrack_tracking mvtrack_io mvtrack_util)
target_compile_definitions(mvtrack_pipeline PRIVATE MVTRACK_VERSION_STRING="${PROJECT_VERSION}")

mvtrack_add_test(NAME pipeline_test
  SRCS batch_test.cc stage_stamp_test.cc
  LINK mvtrack_pipeline)
