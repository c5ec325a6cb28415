#pragma once
// The built-in presets, compiled in from configs/*.yaml so that `mvtrack demo` and
// `--config people.yaml` work from any folder. The first is the default rig (tsd).

#include <span>

namespace mvtrack {

struct BuiltinPreset {
  const char* name;  // "tsd", "people", ...
  const char* yaml;  // the file's text
};

const std::span<const BuiltinPreset> BuiltinPresets();

}  // namespace mvtrack
