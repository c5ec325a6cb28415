// libFuzzer harness: the TSD image annotations reader
#include <sstream>

#include "fuzz_harness.h"
#include "mvtrack/io/annotations.h"

void FuzzOne(const std::string& bytes) {
  std::istringstream in(bytes);
  mvtrack::ReadImageAnnotations(in, "fuzz.imageannotations.yaml");
}
