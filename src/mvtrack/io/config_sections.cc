#include "mvtrack/io/config_sections.h"

#include <algorithm>
#include <ostream>

#include "mvtrack/util/error.h"

namespace mvtrack {

void WriteEffectiveRigConfig(std::ostream& out, const RigConfig& config, const std::vector<ConfigSection>& sections) {
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << YAML::BeginMap;
  EmitSceneConfig(e, config.scene);
  for (const std::string& name : RigConfig::SectionNames()) {
    const auto count = std::count_if(sections.begin(), sections.end(), [&](const ConfigSection& s) { return s.name == name; });
    MVTRACK_CHECK_MSG(count == 1, "config section '{}' is described {} times (expected once)", name, count);
    const auto it = std::find_if(sections.begin(), sections.end(), [&](const ConfigSection& s) { return s.name == name; });
    e << YAML::Newline << YAML::Key << name << YAML::Value;
    it->write_effective(config, e);
  }
  MVTRACK_CHECK_MSG(sections.size() == RigConfig::SectionNames().size(), "{} config sections described, {} known",
                sections.size(), RigConfig::SectionNames().size());
  e << YAML::EndMap;
  out << e.c_str() << "\n";
}

}  // namespace mvtrack
