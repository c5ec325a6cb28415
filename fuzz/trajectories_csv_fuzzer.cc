// libFuzzer harness: the trajectories CSV reader
#include <sstream>

#include "fuzz_harness.h"
#include "mvtrack/io/trajectories.h"

void FuzzOne(const std::string& bytes) {
  std::istringstream in(bytes);
  mvtrack::ReadTrajectoriesCsv(in, "fuzz.3dtrajetories.csv");
}
