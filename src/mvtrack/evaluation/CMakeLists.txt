# module evaluation: see docs/architecture.md
mvtrack_add_library(NAME mvtrack_evaluation
  SRCS
    clear_mot.cc
    error_anatomy.cc
    evaluate.cc
    hota.cc
    identity.cc
    position_errors.cc
    reference_compare.cc
    reference_compare_report.cc
    reference_series.cc
    report_format.cc
    sequence.cc
  PUBLIC_LINK mvtrack_io mvtrack_util)

mvtrack_add_test(NAME evaluation_test
  SRCS error_anatomy_test.cc evaluate_test.cc metrics_test.cc reference_compare_test.cc
  LINK mvtrack_evaluation)

# The bar of `mvtrack compare`: a simulated trial with a Motive-layout reference, tracked.
mvtrack_add_test(NAME reference_compare_accuracy_test
  SRCS reference_compare_accuracy_test.cc
  LINK mvtrack_evaluation mvtrack_simulation mvtrack_tracking)
