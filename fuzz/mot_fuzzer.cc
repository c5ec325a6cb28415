// libFuzzer harness: the MOTChallenge detections reader
#include <sstream>

#include "fuzz_harness.h"
#include "mvtrack/io/mot.h"

void FuzzOne(const std::string& bytes) {
  std::istringstream in(bytes);
  mvtrack::MotReadOptions options;
  options.class_name = "plate";
  mvtrack::ReadMotDetections(in, "fuzz.mot.txt", options);
}
