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
