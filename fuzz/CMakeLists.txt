# libFuzzer harnesses, one per reader (configure with clang and -DMVTRACK_FUZZ=ON; see
# scripts/fuzz.sh). `fuzz_all` builds them and only the libraries they link.
set(MVTRACK_FUZZERS
  detections_yaml rig_config camera_poses image_annotations trajectories_yaml trajectories_csv
  ground_truth mot pmatrix opencv_calibration toml_calibration ultralytics_labels onnx_metadata)
# Harnesses of readers outside mvtrack_io link their module too.
set(MVTRACK_FUZZ_LINK_onnx_metadata mvtrack_detection)
add_custom_target(fuzz_all)
add_library(mvtrack_fuzz_main OBJECT fuzz_main.cc)
target_link_libraries(mvtrack_fuzz_main PRIVATE mvtrack_util)
foreach(name ${MVTRACK_FUZZERS})
  add_executable(${name}_fuzzer ${name}_fuzzer.cc $<TARGET_OBJECTS:mvtrack_fuzz_main>)
  target_compile_options(${name}_fuzzer PRIVATE ${MVTRACK_WARNINGS})
  target_link_libraries(${name}_fuzzer PRIVATE ${MVTRACK_FUZZ_LINK_${name}} mvtrack_io mvtrack_util)
  target_link_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzz_all ${name}_fuzzer)
endforeach()
# The web apps' harnesses (request bodies, access checks, path guard) need four sources of
# module ui, compiled here on their own: linking mvtrack_ui would also build calibration
# (Ceres), plotting, evaluation and image under the sanitizers, tripling the fuzz build for
# code these harnesses never call.
set(MVTRACK_UI_FUZZERS web_json web_access trial_path)
add_library(mvtrack_fuzz_ui STATIC
  ${PROJECT_SOURCE_DIR}/src/mvtrack/ui/annotate_requests.cc ${PROJECT_SOURCE_DIR}/src/mvtrack/ui/json_util.cc
  ${PROJECT_SOURCE_DIR}/src/mvtrack/ui/trial_file_guard.cc ${PROJECT_SOURCE_DIR}/src/mvtrack/ui/web_access.cc)
target_include_directories(mvtrack_fuzz_ui PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(mvtrack_fuzz_ui PUBLIC mvtrack_io mvtrack_util nlohmann_json::nlohmann_json)
foreach(name ${MVTRACK_UI_FUZZERS})
  add_executable(${name}_fuzzer ${name}_fuzzer.cc $<TARGET_OBJECTS:mvtrack_fuzz_main>)
  target_compile_options(${name}_fuzzer PRIVATE ${MVTRACK_WARNINGS})
  target_link_libraries(${name}_fuzzer PRIVATE mvtrack_fuzz_ui)
  target_link_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzz_all ${name}_fuzzer)
endforeach()
