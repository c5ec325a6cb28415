// libFuzzer harness: the anipose / Pose2Sim TOML calibration reader (toml++).
#include "fuzz_harness.h"
#include "mvtrack/io/calibration_import.h"

void FuzzOne(const std::string& bytes) { mvtrack::ReadTomlCalibration(bytes, "fuzz.calibration.toml", {}); }
