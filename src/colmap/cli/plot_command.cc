// `mvtrack plot <trial-dir> [--config rig.yaml] [--svg]`: the top-down plots of a tracked
// trial (`*.3dtrajetories.png` and `*.3dtrajetories.finalpositions.png`) from its poses,
// trajectories and, when present, ground truth.

#include <iostream>
#include <optional>

#include "colmap/cli/command.h"
#include "colmap/io/camera_poses.h"
#include "colmap/io/ground_truth.h"
#include "colmap/io/rig_cameras.h"
#include "colmap/io/scene_config.h"
#include "colmap/io/trajectories.h"
#include "colmap/io/trial.h"
#include "colmap/plotting/trajectory_plot.h"
#include "colmap/util/error.h"
#include "colmap/util/logging.h"

namespace mvtrack {
namespace {

struct PlotCommandOptions {
  std::string trial_dir;
  std::string config_path;
  bool svg = false;
  bool no_truth = false;
  PlotOptions plot;
};

// Cameras from the solved poses, else (with a warning) from the config's initial guesses.
std::vector<Camera> TrialCameras(const SceneConfig& scene, const TrialFiles& trial, std::optional<CameraPoses>* poses) {
  if (trial.camera_poses) {
    *poses = ReadCameraPoses(*trial.camera_poses);
    return MakeCameras(scene, **poses);
  }
  MVTRACK_LOG_WARN("{}: no camera poses file; drawing the config's initial camera poses", trial.dir.string());
  std::vector<Camera> cameras;
  for (const auto& c : scene.cameras)
    if (c.initial_pose) cameras.emplace_back(c.name, c.intrinsics, WorldFromCamFromTsd(*c.initial_pose));
  return cameras;
}

void RunPlotCommand(PlotCommandOptions options) {
  const RigConfig config = LoadRigConfigOrDefault(
      options.config_path.empty() ? std::nullopt : std::optional<std::filesystem::path>(options.config_path));
  const TrialFiles trial = DiscoverTrial(options.trial_dir);
  if (!trial.trajectories)
    throw DataError(trial.dir.string() + ": no trajectories (" + trial.TrajectoriesPath().filename().string() +
                    "); run `mvtrack track` first");
  std::optional<CameraPoses> poses;
  const std::vector<Camera> cameras = TrialCameras(config.scene, trial, &poses);
  const std::vector<Tracklet> tracklets = ReadTrajectories(*trial.trajectories);
  std::optional<std::vector<GroundTruthRow>> truth;
  if (trial.ground_truth && !options.no_truth) truth = ReadGroundTruth(*trial.ground_truth);
  if (options.plot.trial_name.empty()) options.plot.trial_name = trial.prefix;

  const CameraPoses* offsets = poses ? &*poses : nullptr;
  const std::vector<GroundTruthRow>* truth_rows = truth ? &*truth : nullptr;
  std::vector<std::filesystem::path> outputs = {trial.TrajectoriesPlotPath(), trial.FinalPositionsPlotPath()};
  if (options.svg) {
    outputs.push_back(std::filesystem::path(trial.TrajectoriesPlotPath()).replace_extension(".svg"));
    outputs.push_back(std::filesystem::path(trial.FinalPositionsPlotPath()).replace_extension(".svg"));
  }
  for (size_t i = 0; i < outputs.size(); ++i) {
    if (i % 2 == 0)
      PlotTrajectories(config.scene, cameras, offsets, tracklets, truth_rows, options.plot, outputs[i]);
    else
      PlotFinalPositions(config.scene, cameras, offsets, tracklets, truth_rows, options.plot, outputs[i]);
    std::cout << "wrote " << outputs[i].string() << "\n";
  }
}

}  // namespace

void SetupPlotCommand(CLI::App& app) {
  auto options = std::make_shared<PlotCommandOptions>();
  CLI::App* cmd = app.add_subcommand("plot", "Top-down plots of a tracked trial (trajectories, final positions)");
  cmd->add_option("trial_dir", options->trial_dir, "Trial folder")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--config,-c", options->config_path, "Rig config YAML (default: built-in TSD)");
  cmd->add_flag("--svg", options->svg, "Also write SVG versions");
  cmd->add_flag("--no-truth", options->no_truth, "Do not draw the ground truth even when the trial has one");
  cmd->add_option("--width", options->plot.width_px, "PNG width in pixels")->capture_default_str();
  cmd->add_option("--height", options->plot.height_px, "PNG height in pixels")->capture_default_str();
  cmd->add_option("--scale", options->plot.scale, "PNG pixels per point (text and line sizes)")->capture_default_str();
  cmd->callback([options] { RunPlotCommand(*options); });
}

}  // namespace mvtrack
