mvtrack_add_library(NAME mvtrack_pipeline
  SRCS batch.cc stage_stamp.cc
  PUBLIC_LINK mvtrack_io mvtrack_util)
target_compile_definitions(mvtrack_pipeline PRIVATE MVTRACK_VERSION_STRING="${PROJECT_VERSION}")

mvtrack_add_test(NAME pipeline_test
  SRCS batch_test.cc stage_stamp_test.cc
  LINK mvtrack_pipeline)
