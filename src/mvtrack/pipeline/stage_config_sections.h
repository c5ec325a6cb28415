#pragma once
// The rig config sections of the pipeline's stages (calibration, detection, tracking,
// simulation, evaluation, plotting) for `mvtrack config show` (io/config_sections.h).

#include <vector>

#include "mvtrack/io/config_sections.h"

namespace mvtrack {

std::vector<ConfigSection> StageConfigSections();

}  // namespace mvtrack
