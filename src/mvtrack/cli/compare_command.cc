// `mvtrack compare <trial-dir> [--reference mocap.csv] [--match body=class ...]
//  [--measured body=x,y,z ...] [--tracks file] [--config rig.yaml] [--no-plots]`: compares the
// trial's trajectories with a reference system (Motive CSV, plain CSV, another mvtrack run),
// prints the report and writes it beside the trial (pipeline/compare_trial.h).

#include <cmath>
#include <iostream>
#include <memory>
#include <optional>

#include "mvtrack/cli/command.h"
#include "mvtrack/pipeline/compare_trial.h"
#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

struct CompareCommandOptions {
  std::string trial_dir;
  std::string reference;
  std::string tracks;
  std::vector<std::string> matches;
  std::vector<std::string> measured;
  bool no_plots = false;
};

std::pair<std::string, std::string> SplitPair(const std::string& text, const char* flag) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw OptionError(fmt::format("{} {}: expected NAME=VALUE", flag, text));
  return {text.substr(0, eq), text.substr(eq + 1)};
}

Eigen::Vector3d ParsePoint(const std::string& text, const char* flag) {
  Eigen::Vector3d p;
  size_t start = 0;
  for (int a = 0; a < 3; ++a) {
    const size_t comma = text.find(',', start);
    if ((a < 2) == (comma == std::string::npos)) throw OptionError(fmt::format("{}: expected x,y,z in metres, got '{}'", flag, text));
    const std::string part = text.substr(start, a < 2 ? comma - start : std::string::npos);
    size_t used = 0;
    try {
      p[a] = std::stod(part, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != part.size() || !std::isfinite(p[a]))
      throw OptionError(fmt::format("{}: '{}' is not a number (expected x,y,z in metres)", flag, part));
    start = comma + 1;
  }
  return p;
}

void RunCompareCommand(const CompareCommandOptions& cli) {
  const RigConfig config = LoadConfigOption();
  CompareTrialRequest request;
  request.trial_dir = cli.trial_dir;
  request.reference = cli.reference;
  request.tracks = cli.tracks;
  request.plots = !cli.no_plots;
  for (const auto& m : cli.matches) {
    const auto [body, cls] = SplitPair(m, "--match");
    request.compare.body_class[body] = cls;
  }
  for (const auto& m : cli.measured) {
    const auto [body, xyz] = SplitPair(m, "--measured");
    request.compare.measured_final_in_world[body] = ParsePoint(xyz, "--measured");
  }
  const CompareTrialResult result = CompareTrial(config, request);
  std::cout << result.report.ToText();
  for (const auto& p : result.written) std::cout << "wrote " << p.string() << "\n";
}

}  // namespace

void SetupCompareCommand(CLI::App& app) {
  auto options = std::make_shared<CompareCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "compare", "Compare the trial's trajectories with a reference (Motive CSV, plain CSV, mvtrack trajectories)");
  cmd->add_option("trial_dir", options->trial_dir, "Trial folder with trajectories")->required();
  cmd->add_option("--reference,-r", options->reference, "Reference file (default: the trial's sSSStTT.mocap.motive.csv)");
  cmd->add_option("--tracks", options->tracks, "Trajectories to compare (default: the trial's CSV, else YAML)");
  cmd->add_option("--match", options->matches, "BODY=CLASS: compare reference body BODY with tracklets of CLASS "
                                               "(repeatable; default: every body, matched by distance)");
  cmd->add_option("--measured", options->measured, "BODY=x,y,z: a manual final position in world metres (repeatable)");
  AddConfigOption(cmd);
  cmd->add_flag("--no-plots", options->no_plots, "Do not draw the PNG/SVG figure");
  cmd->callback([options] { RunCompareCommand(*options); });
}

}  // namespace mvtrack
