// libFuzzer harness: the OpenCV FileStorage calibration reader (XML, YAML and JSON), which
// parses with io/opencv_storage.h (yaml-cpp, tinyxml2), not OpenCV's parser.
#include "fuzz_harness.h"
#include "mvtrack/io/calibration_import.h"

void FuzzOne(const std::string& bytes) { mvtrack::ReadOpenCvCalibration(bytes, "fuzz.calibration.yml", {}); }
