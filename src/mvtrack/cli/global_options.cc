#include <filesystem>
#include <optional>
#include <string>

#include "mvtrack/cli/command.h"
#include "mvtrack/util/logging.h"

namespace mvtrack {
namespace {

struct GlobalOptions {
  std::string config_path;
  bool verbose = false;
  bool quiet = false;
};

GlobalOptions& Globals() {
  static GlobalOptions options;
  return options;
}

constexpr const char* kConfigHelp = "Rig config YAML (default: built-in TSD)";

}  // namespace

void AddGlobalOptions(CLI::App& app) {
  GlobalOptions& g = Globals();
  app.add_flag("-v,--verbose", g.verbose, "Log debug details");
  app.add_flag("-q,--quiet", g.quiet, "Log only warnings and errors");
  app.add_option("-c,--config", g.config_path, kConfigHelp);
  // Flags a subcommand does not know are parsed by the app: they may follow the subcommand.
  app.fallthrough();
  app.parse_complete_callback([&g] {
    SetLogLevel(g.verbose ? LogLevel::kDebug : (g.quiet ? LogLevel::kWarning : LogLevel::kInfo));
  });
  SetLogLevel(LogLevel::kInfo);
}

void AddConfigOption(CLI::App* command) { command->add_option("-c,--config", Globals().config_path, kConfigHelp); }

const std::string& ConfigOptionPath() { return Globals().config_path; }

RigConfig LoadConfigOption(bool cameras_optional) {
  const std::string& path = Globals().config_path;
  RigConfig config = LoadRigConfigOrDefault(path.empty() ? std::nullopt : std::optional<std::filesystem::path>(path));
  if (!cameras_optional && config.scene.cameras.empty())
    throw OptionError(fmt::format("{}: no cameras: a preset names none; write a rig config with `preset: {}` and your "
                                  "cameras (examples/ has one; `mvtrack convert calibration ... --to config` writes one)",
                                  config.source, config.presets.empty() ? config.scene.name : config.presets[0]));
  return config;
}

}  // namespace mvtrack
