// `mvtrack annotate <trial-dir> [--from <other-trial-dir>] [--config rig.yaml] [--port 0]
// [--host 127.0.0.1]`: serves the landmark annotation page for a trial (ui/annotate_session.h)
// and prints its URL (with the run's access token) as one line on stdout. Every change is
// saved at once; Ctrl-C stops.

#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "mvtrack/cli/command.h"
#include "mvtrack/ui/annotate_server.h"

namespace mvtrack {
namespace {

struct AnnotateCommandOptions {
  std::string trial_dir;
  std::string from_dir;
  std::optional<int> port;
  std::optional<std::string> host;
};

void RunAnnotateCommand(const AnnotateCommandOptions& cli) {
  const RigConfig config = LoadConfigOption();
  AnnotateOptions options = config.Read<AnnotateOptions>();
  if (cli.port) options.server.port = *cli.port;
  if (cli.host) options.server.host = *cli.host;
  AnnotateServeCallbacks callbacks;
  callbacks.on_transfer = [&cli](const std::string& camera, const std::string& detail) {
    std::cerr << "from " << cli.from_dir << ": " << camera << ": " << detail << "\n";
  };
  // One line, flushed: tests wait for it.
  callbacks.on_listening = [](const std::string& url) { std::cout << url << std::endl; };
  const AnnotateServeReport report = ServeAnnotate(config, cli.trial_dir, cli.from_dir, options, callbacks);
  // Every change was written when it was made; there is nothing left to save here.
  std::cerr << "annotate: stopped; " << report.cameras_with_clicks << " cameras with clicks (changes were saved to "
            << report.annotations_path << " as they were made)\n";
}

}  // namespace

void SetupAnnotateCommand(CLI::App& app) {
  auto options = std::make_shared<AnnotateCommandOptions>();
  CLI::App* cmd = app.add_subcommand("annotate", "Click the landmarks of a trial in the browser (local web page)");
  cmd->add_option("trial-dir", options->trial_dir, "Trial folder")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--from", options->from_dir, "Start from this other trial's annotations (cameras that did not move)")
      ->check(CLI::ExistingDirectory);
  AddConfigOption(cmd);
  cmd->add_option("--port", options->port, "Port (default: the config's annotate.server.port, 0: a free one)")->check(CLI::Range(0, 65535));
  cmd->add_option("--host", options->host, "Loopback address to listen on (default 127.0.0.1; ::1 and localhost also work, nothing else)");
  cmd->callback([options] { RunAnnotateCommand(*options); });
}

}  // namespace mvtrack
