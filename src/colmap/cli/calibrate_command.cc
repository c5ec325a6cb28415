// `mvtrack calibrate <trial-dir> [--config rig.yaml] [--from-guess] [--no-images]`: solves the
// camera poses of a trial from its `*.imageannotations.yaml`, writes `*.cameraposes.yaml`, the
// report (`*.calibration.report.yaml` / `.txt`) and one picture per camera, prints the report.
// A rejected trial (RMS above calibration.max_rms_px) writes the report but no poses: exit 1.

#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "colmap/calibration/background.h"
#include "colmap/calibration/calibrate.h"
#include "colmap/calibration/calibration_image.h"
#include "colmap/calibration/report.h"
#include "colmap/cli/command.h"
#include "colmap/io/annotations.h"
#include "colmap/io/camera_poses.h"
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

std::filesystem::path TrialOutput(const TrialFiles& trial, const std::string& suffix) {
  return trial.dir / (trial.prefix + "." + suffix);
}

void WritePictures(const TrialFiles& trial, const SceneConfig& scene, const CalibrationResult& result,
                   const ImageAnnotations& annotations, const CalibrationOptions& options) {
  for (const CameraConfig& camera : scene.cameras) {
    std::optional<ImageBgr8> background;
    const auto video = trial.videos.find(camera.name);
    if (video != trial.videos.end()) {
      try {
        background = MedianBackground(video->second, options.background_frames);
      } catch (const FileError& e) {
        MVTRACK_LOG_WARN("{}; picture drawn on a blank canvas", e.what());
      }
    }
    const std::filesystem::path path = TrialOutput(trial, "calibration." + camera.name + ".png");
    WritePng(path, DrawCalibrationImage(scene, result, camera.name, annotations.Find(camera.name),
                                        background ? &*background : nullptr));
    MVTRACK_LOG_INFO("wrote {}", path.string());
  }
}

void RunCalibrateCommand(const CalibrateCommandOptions& cli) {
  const RigConfig config = LoadRigConfigOrDefault(
      cli.config_path.empty() ? std::nullopt : std::optional<std::filesystem::path>(cli.config_path));
  CalibrationOptions options;
  config.ReadSection("calibration", &options);
  if (cli.from_guess) options.use_config_guess = true;
  const TrialFiles trial = DiscoverTrial(cli.trial_dir);
  if (!trial.annotations)
    throw FileError(fmt::format("{}: no image annotations ({})", cli.trial_dir, trial.AnnotationsPath().string()));
  const ImageAnnotations annotations = ReadImageAnnotations(*trial.annotations);
  const CalibrationResult result = CalibrateTrial(config.scene, annotations, options);

  const std::string text = FormatCalibrationReport(result, trial.prefix);
  WriteFileAtomically(TrialOutput(trial, "calibration.report.txt"), [&](std::ostream& out) { out << text; });
  WriteCalibrationReportYaml(TrialOutput(trial, "calibration.report.yaml"), result);
  if (!cli.no_images) WritePictures(trial, config.scene, result, annotations, options);
  std::cout << text;
  if (!result.accepted)
    throw DataError(fmt::format("calibration of {} rejected: {}; no camera poses written", trial.prefix,
                                result.rejection));
  WriteCameraPoses(trial.CameraPosesPath(), result.ToCameraPoses());
  MVTRACK_LOG_INFO("wrote {}", trial.CameraPosesPath().string());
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
