// libFuzzer harness: the 3x4 projection-matrix calibration reader
#include <sstream>

#include "fuzz_harness.h"
#include "mvtrack/io/calibration_import.h"

void FuzzOne(const std::string& bytes) {
  std::istringstream in(bytes);
  mvtrack::ReadProjectionMatrices(in, "fuzz.pmatrix.txt", {});
}
