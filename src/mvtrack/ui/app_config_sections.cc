#include "mvtrack/ui/app_config_sections.h"

#include "mvtrack/ui/annotate_server.h"
#include "mvtrack/ui/viewer_data.h"

namespace mvtrack {

std::vector<ConfigSection> AppConfigSections() {
  return {MakeConfigSection<ViewerOptions>(), MakeConfigSection<AnnotateOptions>()};
}

}  // namespace mvtrack
