// libFuzzer harness: the streaming TSD trajectories reader (libyaml)
#include <sstream>

#include "fuzz_harness.h"
#include "mvtrack/io/trajectories.h"

void FuzzOne(const std::string& bytes) {
  std::istringstream in(bytes);
  mvtrack::ReadTsdTrajectories(in, "fuzz.3dtrajetories.yaml");
}
