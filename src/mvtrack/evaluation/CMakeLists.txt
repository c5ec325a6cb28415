# module evaluation: see docs/architecture.md
mvtrack_add_library(NAME mvtrack_evaluation
  SRCS
    clear_mot.cc
    evaluate.cc
    hota.cc
    identity.cc
    position_errors.cc
    report_format.cc
    sequence.cc
  PUBLIC_LINK mvtrack_io
  PRIVATE_LINK mvtrack_util)

mvtrack_add_test(NAME evaluation_test
  SRCS evaluate_test.cc metrics_test.cc
  LINK mvtrack_evaluation)
