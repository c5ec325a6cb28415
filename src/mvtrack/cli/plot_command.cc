// `mvtrack plot <trial-dir> [--config rig.yaml] [--svg] [--no-truth]`: the top-down
// trajectory and final-position plots of a tracked trial (`*.3dtrajetories.png`,
// `*.3dtrajetories.finalpositions.png`), with the ground truth underneath when present.

#include <iostream>
#include <optional>

#include "mvtrack/cli/command.h"
#include "mvtrack/pipeline/trial_commands.h"

namespace mvtrack {
namespace {

struct PlotCommandOptions {
  std::string trial_dir;
  bool svg = false;
  bool no_truth = false;
  std::optional<int> width_px;
  std::optional<int> height_px;
  std::optional<double> scale;
};

void RunPlotCommand(const PlotCommandOptions& o) {
  const RigConfig config = LoadConfigOption();
  PlotOptions plot = config.Read<PlotOptions>();
  if (o.width_px) plot.width_px = *o.width_px;
  if (o.height_px) plot.height_px = *o.height_px;
  if (o.scale) plot.scale = *o.scale;
  if (o.no_truth) plot.show_truth = false;
  plot.Check();
  for (const auto& path : PlotTrial(config, o.trial_dir, plot, o.svg))
    std::cout << "wrote " << path.string() << "\n";
}

}  // namespace

void SetupPlotCommand(CLI::App& app) {
  auto options = std::make_shared<PlotCommandOptions>();
  CLI::App* cmd = app.add_subcommand("plot", "Top-down plots of a tracked trial (trajectories, final positions)");
  cmd->add_option("trial_dir", options->trial_dir, "Trial folder")->required()->check(CLI::ExistingDirectory);
  AddConfigOption(cmd);
  cmd->add_flag("--svg", options->svg, "Also write SVG versions");
  cmd->add_flag("--no-truth", options->no_truth, "Do not draw the ground truth even when the trial has one");
  cmd->add_option("--width", options->width_px, "PNG width in pixels (default: the config's plotting.width_px)");
  cmd->add_option("--height", options->height_px, "PNG height in pixels");
  cmd->add_option("--scale", options->scale, "PNG pixels per point (text and line sizes)");
  cmd->callback([options] { RunPlotCommand(*options); });
}

}  // namespace mvtrack
