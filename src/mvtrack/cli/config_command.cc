// `mvtrack config show|check [--config FILE]`: prints the effective rig configuration (the
// scene and every stage section) or validates a config file.

#include <iostream>
#include <optional>

#include "mvtrack/cli/command.h"
#include "mvtrack/io/scene_config.h"
#include "mvtrack/util/logging.h"

namespace mvtrack {
namespace {

struct ConfigCommandOptions {
  std::string config_path;
  std::string output_path;
};

std::optional<std::filesystem::path> OptionalPath(const std::string& s) {
  if (s.empty()) return std::nullopt;
  return std::filesystem::path(s);
}

void RunConfigShow(const ConfigCommandOptions& options) {
  const RigConfig config = LoadRigConfigOrDefault(OptionalPath(options.config_path));
  if (options.output_path.empty()) {
    WriteRigConfig(std::cout, config);
  } else {
    WriteRigConfig(std::filesystem::path(options.output_path), config);
    MVTRACK_LOG_INFO("wrote {}", options.output_path);
  }
}

void RunConfigCheck(const ConfigCommandOptions& options) {
  const RigConfig config = LoadRigConfigOrDefault(OptionalPath(options.config_path));
  std::cout << config.source << ": ok (" << config.scene.cameras.size() << " cameras, "
            << config.scene.landmarks.size() << " landmark groups, " << config.scene.TrackedClasses().size()
            << " tracked classes)\n";
}

}  // namespace

void SetupConfigCommand(CLI::App& app) {
  auto options = std::make_shared<ConfigCommandOptions>();
  CLI::App* config = app.add_subcommand("config", "Show or check a rig configuration");
  config->require_subcommand(1);
  CLI::App* show = config->add_subcommand("show", "Print the configuration (built-in TSD by default)");
  show->add_option("--config,-c", options->config_path, "Rig config YAML (default: built-in TSD)");
  show->add_option("--output,-o", options->output_path, "Write to this file instead of stdout");
  show->callback([options] { RunConfigShow(*options); });
  CLI::App* check = config->add_subcommand("check", "Validate a configuration file");
  check->add_option("--config,-c", options->config_path, "Rig config YAML (default: built-in TSD)");
  check->callback([options] { RunConfigCheck(*options); });
}

}  // namespace mvtrack
