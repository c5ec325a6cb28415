// libFuzzer harness: the ground-truth CSV reader
#include <sstream>

#include "fuzz_harness.h"
#include "mvtrack/io/ground_truth.h"

void FuzzOne(const std::string& bytes) {
  std::istringstream in(bytes);
  mvtrack::ReadGroundTruth(in, "fuzz.groundtruth.csv");
}
