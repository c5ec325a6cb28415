// libFuzzer entry points shared by every harness (see fuzz_harness.h).
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_harness.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/logging.h"


extern "C" int LLVMFuzzerInitialize(int*, char***) {
  mvtrack::SetLogLevel(mvtrack::LogLevel::kError);  // readers warn about odd but valid input
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    FuzzOne(std::string(reinterpret_cast<const char*>(data), size));
  } catch (const mvtrack::InputError&) {
    // The expected way to refuse bad input.
  }
  return 0;
}
