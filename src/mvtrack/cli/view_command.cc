// `mvtrack view <trial-dir> [--config rig.yaml] [--port 0] [--host 127.0.0.1]`: serves the
// trial viewer (ui/viewer_server.h) on loopback, prints its URL (with the run's access
// token) and serves until Ctrl-C.

#include <iostream>
#include <optional>

#include "mvtrack/cli/command.h"
#include "mvtrack/ui/viewer_server.h"

namespace mvtrack {
namespace {

struct ViewCommandOptions {
  std::string trial_dir;
  std::optional<int> port;
  std::optional<std::string> host;
};

void RunViewCommand(const ViewCommandOptions& cli) {
  const RigConfig config = LoadConfigOption();
  ViewerOptions options = config.Read<ViewerOptions>();
  if (cli.port) options.server.port = *cli.port;
  if (cli.host) options.server.host = *cli.host;
  // The URL alone on its line: scripts (and tests/e2e) wait for it.
  ServeViewer(config, cli.trial_dir, options, [](const std::string& url) { std::cout << url << std::endl; });
}

}  // namespace

void SetupViewCommand(CLI::App& app) {
  auto options = std::make_shared<ViewCommandOptions>();
  CLI::App* cmd = app.add_subcommand("view", "Look at a trial: videos, detections, 3D tracks and truth in the browser");
  cmd->add_option("trial-dir", options->trial_dir, "Trial folder (sSSStTT.* files)")->required();
  AddConfigOption(cmd);
  cmd->add_option("--port,-p", options->port, "Port (default: the config's viewer.server.port, 0: a free one)")
      ->check(CLI::Range(0, 65535));
  cmd->add_option("--host", options->host, "Loopback address to listen on (default 127.0.0.1; ::1 and localhost also work, nothing else)");
  cmd->callback([options] { RunViewCommand(*options); });
}

}  // namespace mvtrack
