#pragma once
// `mvtrack config show`: the effective rig configuration, i.e. the scene plus every stage
// section with all of its options (the file's values over the defaults), each option followed
// by its one-line description as a YAML comment. The io module is below the stages, so it
// cannot name their options types: each layer that owns sections lists them as ConfigSection
// entries (pipeline/config_sections.h for the stages, ui/config_sections.h for the apps).

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "mvtrack/io/scene_config.h"

namespace mvtrack {

struct ConfigSection {
  std::string name;  // the section's key, one of RigConfig::SectionNames()
  // Emits the section's effective options as a YAML map (throws as RigConfig::Read).
  std::function<void(const RigConfig&, YAML::Emitter&)> write_effective;
};

// The section of Options::kSection, read with RigConfig::Read<Options>().
template <SectionOptions Options>
ConfigSection MakeConfigSection() {
  return {Options::kSection,
          [](const RigConfig& config, YAML::Emitter& out) { WriteOptions(out, config.Read<Options>()); }};
}

// The same with a reader of its own (e.g. one that applies a preset before the file's keys).
template <SectionOptions Options>
ConfigSection MakeConfigSection(std::function<Options(const RigConfig&)> read) {
  return {Options::kSection,
          [read](const RigConfig& config, YAML::Emitter& out) { WriteOptions(out, read(config)); }};
}

// Writes the scene and, in RigConfig::SectionNames() order, every section's effective options.
// `sections` must cover every name of RigConfig::SectionNames() once (a bug otherwise).
// ReadRigConfig of the output gives a config whose sections read the same options.
void WriteEffectiveRigConfig(std::ostream& out, const RigConfig& config, const std::vector<ConfigSection>& sections);

}  // namespace mvtrack
