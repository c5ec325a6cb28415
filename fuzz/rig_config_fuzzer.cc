// libFuzzer harness: the rig configuration reader
#include <sstream>

#include "fuzz_harness.h"
#include "mvtrack/io/scene_config.h"

void FuzzOne(const std::string& bytes) {
  std::istringstream in(bytes);
  mvtrack::ReadRigConfig(in, "fuzz.rig.yaml");
}
