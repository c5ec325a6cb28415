# Benchmarks: one Google Benchmark program per target; see README 'Performance'.
add_executable(io_benchmark io_benchmark.cc)
target_compile_options(io_benchmark PRIVATE ${MVTRACK_WARNINGS})
target_link_libraries(io_benchmark PRIVATE mvtrack_io benchmark::benchmark)

add_executable(evaluation_benchmark evaluation_benchmark.cc)
target_compile_options(evaluation_benchmark PRIVATE ${MVTRACK_WARNINGS})
target_link_libraries(evaluation_benchmark PRIVATE mvtrack_evaluation benchmark::benchmark)

add_executable(simulation_benchmark simulation_benchmark.cc)
target_compile_options(simulation_benchmark PRIVATE ${MVTRACK_WARNINGS})
target_link_libraries(simulation_benchmark PRIVATE mvtrack_simulation benchmark::benchmark)

add_executable(detection_benchmark detection_benchmark.cc)
target_compile_options(detection_benchmark PRIVATE ${MVTRACK_WARNINGS})
target_link_libraries(detection_benchmark PRIVATE mvtrack_detection benchmark::benchmark)

add_executable(calibration_benchmark calibration_benchmark.cc)
target_compile_options(calibration_benchmark PRIVATE ${MVTRACK_WARNINGS})
target_compile_definitions(calibration_benchmark PRIVATE MVTRACK_SHARED_DIR="${MVTRACK_SHARED_DIR}")
target_link_libraries(calibration_benchmark PRIVATE mvtrack_calibration benchmark::benchmark)

add_executable(tracking_benchmark tracking_benchmark.cc)
target_compile_options(tracking_benchmark PRIVATE ${MVTRACK_WARNINGS})
target_link_libraries(tracking_benchmark PRIVATE mvtrack_tracking mvtrack_simulation mvtrack_evaluation benchmark::benchmark)
