// `mvtrack calibrate <trial-dir> [--config rig.yaml] [--from-guess] [--no-images]`: solves the
// camera poses of a trial from its `*.imageannotations.yaml`, writes `*.cameraposes.yaml`, the
// report (`*.calibration.report.yaml` / `.txt`) and one picture per camera, prints the report.
// A rejected trial (RMS above calibration.max_rms_px) writes the report but no poses: exit 1.

#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "colmap/calibration/calibrate.h"
#include "colmap/calibration/report.h"
#include "colmap/cli/command.h"
#include "colmap/pipeline/trial_stages.h"
#include "colmap/io/scene_config.h"
#include "colmap/io/trial.h"
#include "colmap/util/error.h"
#include "colmap/util/file_util.h"
#include "colmap/util/logging.h"

namespace mvtrack {
namespace {

struct CalibrateCommandOptions {
  std::string trial_dir;
  std::string config_path;
  bool from_guess = false;
  bool no_images = false;
};

void RunCalibrateCommand(const CalibrateCommandOptions& cli) {
  const RigConfig config = LoadRigConfigOrDefault(
      cli.config_path.empty() ? std::nullopt : std::optional<std::filesystem::path>(cli.config_path));
  CalibrationOptions options;
  config.ReadSection("calibration", &options);
  if (cli.from_guess) options.use_config_guess = true;
  const TrialFiles trial = DiscoverTrial(cli.trial_dir);
  try {
    const CalibrationResult result = CalibrateTrialFolder(config, trial, options, !cli.no_images);
    std::cout << FormatCalibrationReport(result, trial.prefix);
    std::cout << "wrote " << trial.CameraPosesPath().string() << "\n";
  } catch (const DataError&) {
    // Rejected: the report was written; show it before the one-line error.
    const auto report = TrialOutputPath(trial, "calibration.report.txt");
    if (std::filesystem::exists(report)) std::cout << ReadFileToString(report);
    throw;
  }
}

}  // namespace

void SetupCalibrateCommand(CLI::App& app) {
  auto options = std::make_shared<CalibrateCommandOptions>();
  CLI::App* cmd = app.add_subcommand("calibrate", "Solve the camera poses of a trial from its annotated landmarks");
  cmd->add_option("trial-dir", options->trial_dir, "Trial folder with *.imageannotations.yaml")->required();
  cmd->add_option("--config,-c", options->config_path, "Rig config YAML (default: built-in TSD)");
  cmd->add_flag("--from-guess", options->from_guess, "Start from the config's initial_pose instead of PnP");
  cmd->add_flag("--no-images", options->no_images, "Do not draw the per-camera pictures");
  cmd->callback([options] { RunCalibrateCommand(*options); });
}

}  // namespace mvtrack
