// libFuzzer harness: the streaming TSD detections reader (libyaml)
#include <sstream>

#include "fuzz_harness.h"
#include "mvtrack/io/detections.h"

void FuzzOne(const std::string& bytes) {
  std::istringstream in(bytes);
  mvtrack::ReadTsdDetections(in, "fuzz.yolodetections.yaml");
}
