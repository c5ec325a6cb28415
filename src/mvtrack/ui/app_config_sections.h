#pragma once
// The rig config sections of the local web apps (viewer, annotate) for `mvtrack config show`
// (io/config_sections.h).

#include <vector>

#include "mvtrack/io/config_sections.h"

namespace mvtrack {

std::vector<ConfigSection> AppConfigSections();

}  // namespace mvtrack
