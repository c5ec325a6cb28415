// libFuzzer harness: the OpenCV FileStorage calibration reader (XML, YAML and JSON).
#include "fuzz_harness.h"
#include "mvtrack/io/calibration_import.h"

void FuzzOne(const std::string& bytes) { mvtrack::ReadOpenCvCalibration(bytes, "fuzz.calibration.yml", {}); }
