// libFuzzer harness: the TSD camera poses reader
#include <sstream>

#include "fuzz_harness.h"
#include "mvtrack/io/camera_poses.h"

void FuzzOne(const std::string& bytes) {
  std::istringstream in(bytes);
  mvtrack::ReadCameraPoses(in, "fuzz.cameraposes.yaml");
}
