# Benchmarks: one Google Benchmark program per module; figures in docs/results.md, 'Performance'.
function(mvtrack_add_benchmark name)
  add_executable(${name} ${name}.cc)
  target_compile_options(${name} PRIVATE ${MVTRACK_WARNINGS})
  target_compile_definitions(${name} PRIVATE MVTRACK_SHARED_DIR="${MVTRACK_SHARED_DIR}")
  target_link_libraries(${name} PRIVATE ${ARGN} benchmark::benchmark)
endfunction()

mvtrack_add_benchmark(io_benchmark mvtrack_io)
mvtrack_add_benchmark(evaluation_benchmark mvtrack_evaluation)
mvtrack_add_benchmark(simulation_benchmark mvtrack_simulation)
mvtrack_add_benchmark(detection_benchmark mvtrack_detection)
mvtrack_add_benchmark(calibration_benchmark mvtrack_calibration)
mvtrack_add_benchmark(tracking_benchmark mvtrack_tracking mvtrack_simulation mvtrack_evaluation)
