// `mvtrack config show|check [--config FILE]`: prints the effective rig configuration (the
// scene and every stage section with all options, their values and a one-line description
// each) or validates a config file.

#include <filesystem>
#include <iostream>
#include <sstream>

#include "mvtrack/cli/command.h"
#include "mvtrack/io/config_sections.h"
#include "mvtrack/pipeline/stage_config_sections.h"
#include "mvtrack/ui/app_config_sections.h"
#include "mvtrack/util/file_util.h"
#include "mvtrack/util/logging.h"

namespace mvtrack {
namespace {

struct ConfigCommandOptions {
  std::string output_path;
};

std::vector<ConfigSection> AllConfigSections() {
  std::vector<ConfigSection> sections = StageConfigSections();
  for (ConfigSection& s : AppConfigSections()) sections.push_back(std::move(s));
  return sections;
}

void RunConfigShow(const ConfigCommandOptions& options) {
  const RigConfig config = LoadConfigOption(/*cameras_optional=*/true);
  if (options.output_path.empty()) {
    WriteEffectiveRigConfig(std::cout, config, AllConfigSections());
  } else {
    WriteFileAtomically(options.output_path,
                        [&](std::ostream& out) { WriteEffectiveRigConfig(out, config, AllConfigSections()); });
    MVTRACK_LOG_INFO("wrote {}", options.output_path);
  }
}

void RunConfigCheck() {
  const RigConfig config = LoadConfigOption(/*cameras_optional=*/true);
  // Every section read as its stage reads it: wrong values are found here, not mid-run.
  std::ostringstream sink;
  WriteEffectiveRigConfig(sink, config, AllConfigSections());
  std::cout << config.source << ": ok (" << config.scene.cameras.size() << " cameras, "
            << config.scene.landmarks.size() << " landmark groups, " << config.scene.TrackedClasses().size()
            << " tracked classes)\n";
}

}  // namespace

void SetupConfigCommand(CLI::App& app) {
  auto options = std::make_shared<ConfigCommandOptions>();
  CLI::App* config = app.add_subcommand("config", "Show or check a rig configuration");
  config->require_subcommand(1);
  CLI::App* show = config->add_subcommand(
      "show", "Print the effective configuration: every option with its value and a one-line description");
  AddConfigOption(show);
  show->add_option("--output,-o", options->output_path, "Write to this file instead of stdout");
  show->callback([options] { RunConfigShow(*options); });
  CLI::App* check = config->add_subcommand("check", "Validate a configuration file (scene and every section)");
  AddConfigOption(check);
  check->callback([] { RunConfigCheck(); });
}

}  // namespace mvtrack
