// `mvtrack annotate <trial-dir> [--from <other-trial-dir>] [--config rig.yaml] [--port 0]
// [--host 127.0.0.1]`: serves the landmark annotation page for a trial (ui/annotate_session.h)
// and prints its URL as one line on stdout. Every change is saved at once; Ctrl-C stops.

#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "mvtrack/cli/command.h"
#include "mvtrack/io/scene_config.h"
#include "mvtrack/io/trial.h"
#include "mvtrack/ui/annotate_server.h"
#include "mvtrack/ui/annotate_session.h"
#include "mvtrack/ui/web_server.h"

namespace mvtrack {
namespace {

struct AnnotateCommandOptions {
  std::string trial_dir;
  std::string from_dir;
  std::string config_path;
  std::optional<int> port;
  std::optional<std::string> host;
};

void RunAnnotateCommand(const AnnotateCommandOptions& cli) {
  RigConfig config = LoadRigConfigOrDefault(
      cli.config_path.empty() ? std::nullopt : std::optional<std::filesystem::path>(cli.config_path));
  AnnotateOptions annotate;
  config.ReadSection("annotate", &annotate);
  if (cli.port) annotate.server.port = *cli.port;
  if (cli.host) annotate.server.host = *cli.host;
  annotate.Check();
  AnnotateSessionOptions options;
  config.ReadSection("calibration", &options.calibration);
  options.transfer = annotate.transfer;
  TrialFiles trial = DiscoverTrial(cli.trial_dir);
  std::optional<TrialFiles> from;
  if (!cli.from_dir.empty()) from = DiscoverTrial(cli.from_dir);
  AnnotateSession session(std::move(config), std::move(trial), options, from);
  if (from) {
    const Json state = session.StateJson();
    for (const Json& camera : state["cameras"])
      if (!camera["transfer"].is_null())
        std::cerr << "from " << cli.from_dir << ": " << camera["name"].get<std::string>() << ": "
                  << camera["transfer"]["detail"].get<std::string>() << "\n";
  }
  WebServer server(annotate.server);
  AddAnnotateRoutes(server, session);
  server.Bind();
  std::cout << server.Url(kAnnotatePagePath) << std::endl;  // one line, flushed: tests wait for it
  server.Run();
  // Every change was written when it was made; there is nothing left to save here.
  std::cerr << "annotate: stopped; " << session.CurrentAnnotations().cameras.size()
            << " cameras with clicks (changes were saved to "
            << session.StateJson()["annotations_path"].get<std::string>() << " as they were made)\n";
}

}  // namespace

void SetupAnnotateCommand(CLI::App& app) {
  auto options = std::make_shared<AnnotateCommandOptions>();
  CLI::App* cmd = app.add_subcommand("annotate", "Click the landmarks of a trial in the browser (local web page)");
  cmd->add_option("trial-dir", options->trial_dir, "Trial folder")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--from", options->from_dir, "Start from this other trial's annotations (cameras that did not move)")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--config,-c", options->config_path, "Rig config YAML (default: built-in TSD)");
  cmd->add_option("--port", options->port, "Port (default: the config's annotate.server.port, 0: a free one)")->check(CLI::Range(0, 65535));
  cmd->add_option("--host", options->host, "Address to listen on (default: loopback only)");
  cmd->callback([options] { RunAnnotateCommand(*options); });
}

}  // namespace mvtrack
