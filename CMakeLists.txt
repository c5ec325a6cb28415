cmake_minimum_required(VERSION 3.25)
project(mvtrack VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# ccache, when installed, shares object files between build folders (developers' machines).
find_program(MVTRACK_CCACHE ccache)
if(MVTRACK_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${MVTRACK_CCACHE})
endif()

option(MVTRACK_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MVTRACK_BUILD_TESTS "Build the unit tests" ON)
option(MVTRACK_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(MVTRACK_FUZZ "Build the libFuzzer harnesses of fuzz/ (clang; tests and benchmarks off)" OFF)

# Warnings: a deliberate subset. -Wconversion is left out because Eigen and OpenCV
# headers drown real findings in int/double noise; -Wshadow catches the bugs we care about.
set(MVTRACK_WARNINGS -Wall -Wextra -Wshadow -Wnon-virtual-dtor -Wpedantic)

if(MVTRACK_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MVTRACK_FUZZ needs clang (CXX=clang++), got ${CMAKE_CXX_COMPILER_ID}")
  endif()
  set(MVTRACK_BUILD_TESTS OFF CACHE BOOL "" FORCE)
  set(MVTRACK_BUILD_BENCHMARKS OFF CACHE BOOL "" FORCE)
  # As for MVTRACK_SANITIZE: our code is instrumented, the Debian libraries are not.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined -g)
  add_link_options(-fsanitize=address,undefined)
endif()

if(MVTRACK_SANITIZE)
  # Under ASan, Eigen switches to its own aligned malloc (it tests __SANITIZE_ADDRESS__), while
  # the uninstrumented libceres uses plain malloc: an Eigen temporary allocated on one side and
  # freed on the other crashes. glibc's malloc is 16-byte aligned on x86-64, which is all Eigen
  # needs without AVX, so tell our code what libceres assumes.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d dnn)
find_package(yaml-cpp REQUIRED)
# ONNX's protobuf classes (libonnx-dev, target onnx_proto): the in-memory rewrite of
# ultralytics exports before OpenCV imports them (detection/onnx_graph_rewrite.h).
find_package(Protobuf REQUIRED)
find_package(ONNX 1.12 REQUIRED CONFIG)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBYAML REQUIRED IMPORTED_TARGET yaml-0.1)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
pkg_check_modules(TOMLPLUSPLUS REQUIRED IMPORTED_TARGET tomlplusplus)
# OpenCV FileStorage XML, read without OpenCV's parser (io/opencv_storage.h).
pkg_check_modules(TINYXML2 REQUIRED IMPORTED_TARGET tinyxml2)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
pkg_check_modules(CPPHTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

if(MVTRACK_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

include(cmake/mvtrack_helpers.cmake)

# The folder holding data/tsd-s028t01 (the real TSD annotations the tests calibrate): the
# project's shared folder beside the checkout when there is one, else the copy in tests/ (a
# clone anywhere else must pass its tests too).
if(EXISTS "${CMAKE_SOURCE_DIR}/../shared/data/tsd-s028t01/s028t01.mocap.objecttracking.imageannotations.yaml")
  set(MVTRACK_SHARED_DEFAULT "${CMAKE_SOURCE_DIR}/../shared")
else()
  set(MVTRACK_SHARED_DEFAULT "${CMAKE_SOURCE_DIR}/tests")
endif()
set(MVTRACK_SHARED_DIR "${MVTRACK_SHARED_DEFAULT}" CACHE PATH "Folder holding data/tsd-s028t01")
set(MVTRACK_SOURCE_DIR "${CMAKE_SOURCE_DIR}")

add_subdirectory(src/mvtrack)
if(MVTRACK_FUZZ)
  add_subdirectory(fuzz)
endif()
if(MVTRACK_BUILD_TESTS)
  # Every module links what its files include, and docs/architecture.md's table is current.
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME layers.check COMMAND Python3::Interpreter ${CMAKE_SOURCE_DIR}/scripts/check_layers.py)
  add_test(NAME layers.check_catches_bad_links COMMAND Python3::Interpreter ${CMAKE_SOURCE_DIR}/scripts/check_layers_test.py)
  # The perturbation study behind docs/results.md's "mean of N runs with boxes dropped" figures.
  add_test(NAME scripts.perturbed_runs COMMAND Python3::Interpreter ${CMAKE_SOURCE_DIR}/scripts/perturbed_runs_test.py
           $<TARGET_FILE:mvtrack>)
  # The likeliest-acceleration fit that docs/results.md compares the tracker's own estimate with.
  add_test(NAME scripts.acceleration_fit COMMAND Python3::Interpreter ${CMAKE_SOURCE_DIR}/scripts/acceleration_fit_test.py)
  # The rescaling of a trial's pixels behind the independent_sim.*_images_x* tests.
  add_test(NAME scripts.rescale_trial COMMAND Python3::Interpreter ${CMAKE_SOURCE_DIR}/scripts/rescale_trial_test.py)
  # The generalisation protocol (scripts/generalisation.py, docs/results.md) on a small subset: two real
  # datasets, as they are, at half their frame rate and with 5 % of the boxes dropped once; --set with
  # the people preset's own end margin exercises the option change without changing a figure.
  add_test(NAME scripts.generalisation COMMAND Python3::Interpreter ${CMAKE_SOURCE_DIR}/scripts/generalisation.py
           --datasets cmc1 wildtrack --seeds 1 --min-mean 0.85 --mvtrack $<TARGET_FILE:mvtrack>
           --set tracking.volume.end_margin_m=0.25
           --work ${CMAKE_BINARY_DIR}/generalisation --json ${CMAKE_BINARY_DIR}/generalisation/quick.json)
  set_tests_properties(scripts.generalisation PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED: " TIMEOUT 600)
  add_subdirectory(tests/e2e)  # web apps in headless Chromium (node + playwright-core)
  add_subdirectory(tests/independent_sim)  # the tracker on an independent simulator's trials (issue 14)
  add_subdirectory(tests/real_data)  # CMC and WILDTRACK through the CLI (issue 14)
  add_subdirectory(tests/reliability)  # bad-input corpus and injected faults
endif()
if(MVTRACK_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
