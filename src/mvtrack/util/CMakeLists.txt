mvtrack_add_library(NAME mvtrack_util
  SRCS assignment.cc file_util.cc logging.cc timer.cc
  PUBLIC_LINK fmt::fmt spdlog::spdlog yaml-cpp Eigen3::Eigen)

mvtrack_add_test(NAME util_test
  SRCS assignment_test.cc chunked_vector_test.cc file_util_test.cc options_yaml_test.cc
  LINK mvtrack_util)
