# Bad input and injected faults against the real CLI (issue 16; python3 standard library only).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
# Every file of tests/data/bad/ fails as tests/data/bad/cases.tsv says: exit code, message naming
# the file, no crash or "internal error", nothing written before lost.
add_test(NAME reliability.bad_inputs
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs.py $<TARGET_FILE:mvtrack>
                 ${PROJECT_SOURCE_DIR}/tests/data/bad ${CMAKE_BINARY_DIR}/reliability/bad_inputs)
# kill -9 at 21 random moments of track, run and batch (rerun byte-identical), a full disk, and
# read-only trial folders (a read-only mount, a 555 folder, 444 outputs) under track, run, detect.
add_test(NAME reliability.faults
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/faults.py $<TARGET_FILE:mvtrack>
                 ${CMAKE_BINARY_DIR}/reliability/faults 7 --model ${PROJECT_SOURCE_DIR}/tests/data/tiny_yolo_v8.onnx)
# Videos with corrupt frames, one that ends early, one that does not open: detect goes on and
# reports the skipped frames, run's stage summary lists them, view serves around them.
add_test(NAME reliability.bad_videos
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/bad_videos.py $<TARGET_FILE:mvtrack>
                 ${PROJECT_SOURCE_DIR}/tests/data/tiny_yolo_v8.onnx ${CMAKE_BINARY_DIR}/reliability/bad_videos)
set_tests_properties(reliability.bad_inputs reliability.faults PROPERTIES TIMEOUT 900)
set_tests_properties(reliability.bad_videos PROPERTIES TIMEOUT 600)
