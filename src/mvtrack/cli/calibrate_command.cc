// `mvtrack calibrate <trial-dir> [--config rig.yaml] [--from-guess] [--no-images]`: solves the
// camera poses of a trial from its `*.imageannotations.yaml`, writes `*.cameraposes.yaml`, the
// report (`*.calibration.report.yaml` / `.txt`) and one picture per camera, prints the report.
// A rejected trial (RMS above calibration.max_rms_px) writes the report but no poses: exit 1.
//
// `mvtrack calibrate --refine-intrinsics <trial-dir>... [-o rig.refined.yaml]`: refines the
// cameras' intrinsics jointly over the trials' annotations and writes the input config with
// them (plus `<output>.report.txt` / `.report.yaml`); no poses are written.

#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "mvtrack/calibration/calibrate.h"
#include "mvtrack/calibration/intrinsics_refinement.h"
#include "mvtrack/calibration/intrinsics_report.h"
#include "mvtrack/calibration/report.h"
#include "mvtrack/cli/command.h"
#include "mvtrack/pipeline/trial_stages.h"
#include "mvtrack/io/annotations.h"
#include "mvtrack/io/scene_config.h"
#include "mvtrack/io/trial.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/file_util.h"
#include "mvtrack/util/logging.h"

namespace mvtrack {
namespace {

struct CalibrateCommandOptions {
  std::vector<std::string> trial_dirs;
  std::string config_path;
  bool from_guess = false;
  bool no_images = false;
  bool refine_intrinsics = false;
  std::string output_config = "rig.refined.yaml";
};

// `rig.refined.yaml` → `rig.refined.report.txt`.
std::filesystem::path ReportPath(const std::filesystem::path& config_path, const std::string& extension) {
  std::filesystem::path p = config_path;
  return p.replace_extension("").string() + ".report" + extension;
}

void RunRefineIntrinsicsCommand(const CalibrateCommandOptions& cli) {
  const RigConfig config = LoadRigConfigOrDefault(
      cli.config_path.empty() ? std::nullopt : std::optional<std::filesystem::path>(cli.config_path));
  CalibrationOptions options;
  config.ReadSection("calibration", &options);
  if (cli.from_guess) options.use_config_guess = true;
  std::vector<TrialAnnotations> trials;
  for (const std::string& dir : cli.trial_dirs) {
    const TrialFiles trial = DiscoverTrial(dir);
    if (!trial.annotations)
      throw FileError(fmt::format("{}: no image annotations ({})", dir, trial.AnnotationsPath().string()));
    trials.push_back({trial.prefix, ReadImageAnnotations(*trial.annotations)});
  }
  const IntrinsicsRefinementResult result = RefineIntrinsics(config.scene, trials, options);
  RigConfig refined = config;
  refined.scene = result.Apply(config.scene);
  const std::string text = FormatIntrinsicsRefinementReport(result);
  WriteFileAtomically(ReportPath(cli.output_config, ".txt"), [&](std::ostream& out) { out << text; });
  WriteIntrinsicsRefinementReportYaml(ReportPath(cli.output_config, ".yaml"), result);
  WriteRigConfig(std::filesystem::path(cli.output_config), refined);
  std::cout << text << "wrote " << cli.output_config << " and " << ReportPath(cli.output_config, ".txt").string()
            << "\n";
}

void RunCalibrateCommand(const CalibrateCommandOptions& cli) {
  if (cli.refine_intrinsics) return RunRefineIntrinsicsCommand(cli);
  if (cli.trial_dirs.size() != 1)
    throw OptionError(fmt::format("calibrate takes one trial folder (got {}); several only with --refine-intrinsics",
                                 cli.trial_dirs.size()));
  const RigConfig config = LoadRigConfigOrDefault(
      cli.config_path.empty() ? std::nullopt : std::optional<std::filesystem::path>(cli.config_path));
  CalibrationOptions options;
  config.ReadSection("calibration", &options);
  if (cli.from_guess) options.use_config_guess = true;
  const TrialFiles trial = DiscoverTrial(cli.trial_dirs.front());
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
  cmd->add_option("trial-dir", options->trial_dirs, "Trial folder with *.imageannotations.yaml (several with "
                                                   "--refine-intrinsics)")
      ->required();
  cmd->add_option("--config,-c", options->config_path, "Rig config YAML (default: built-in TSD)");
  cmd->add_flag("--from-guess", options->from_guess, "Start from the config's initial_pose instead of PnP");
  cmd->add_flag("--no-images", options->no_images, "Do not draw the per-camera pictures");
  cmd->add_flag("--refine-intrinsics", options->refine_intrinsics,
                "Refine the cameras' f, k1, k2 jointly over all given trials and write a rig config");
  cmd->add_option("--output-config,-o", options->output_config,
                  "With --refine-intrinsics: the rig config to write (default rig.refined.yaml; the report "
                  "goes next to it)");
  cmd->callback([options] { RunCalibrateCommand(*options); });
}

}  // namespace mvtrack
