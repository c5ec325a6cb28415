// `mvtrack calibrate <trial-dir> [--config rig.yaml] [--from-guess] [--no-images] [--no-mount]`: solves the
// camera poses of a trial from its `*.imageannotations.yaml`, writes `*.cameraposes.yaml`, the
// report (`*.calibration.report.yaml` / `.txt`) and one picture per camera, prints the report;
// then each moving camera's mount where the trial has what it needs (as calibrate-mount).
// A rejected trial (RMS above calibration.max_rms_px) writes the report but no poses: exit 1.
//
// `mvtrack calibrate --refine-intrinsics <trial-dir>... [-o rig.refined.yaml]`: refines the
// cameras' intrinsics jointly over the trials' annotations and writes the input config with
// them (plus `<output>.report.txt` / `.report.yaml`); no poses are written.

#include <iostream>
#include <memory>
#include <string>

#include "mvtrack/cli/command.h"
#include "mvtrack/pipeline/trial_commands.h"
#include "mvtrack/pipeline/trial_stages.h"
#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

struct CalibrateCommandOptions {
  std::vector<std::string> trial_dirs;
  bool from_guess = false;
  bool no_images = false;
  bool no_mount = false;
  bool refine_intrinsics = false;
  std::string output_config = "rig.refined.yaml";
};

void RunCalibrateCommand(const CalibrateCommandOptions& cli) {
  const RigConfig config = LoadConfigOption();
  CalibrationOptions options = config.Read<CalibrationOptions>();
  if (cli.from_guess) options.use_config_guess = true;
  if (cli.refine_intrinsics) {
    const RefineIntrinsicsReport report = RefineIntrinsicsOverTrials(
        config, std::vector<std::filesystem::path>(cli.trial_dirs.begin(), cli.trial_dirs.end()), options,
        cli.output_config);
    std::cout << report.text << "wrote " << report.config_path.string() << " and " << report.report_txt_path.string()
              << "\n";
    return;
  }
  if (cli.trial_dirs.size() != 1)
    throw OptionError(fmt::format("calibrate takes one trial folder (got {}); several only with --refine-intrinsics",
                                 cli.trial_dirs.size()));
  try {
    const CalibrateTrialReport report = CalibrateTrial(config, cli.trial_dirs.front(), options, !cli.no_images, !cli.no_mount);
    std::cout << report.text << "wrote " << report.trial.CameraPosesPath().string() << "\n" << report.mount_text;
  } catch (const CalibrationRejectedError& e) {
    std::cout << e.report_text();  // the rejected report before the one-line error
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
  AddConfigOption(cmd);
  cmd->add_flag("--from-guess", options->from_guess, "Start from the config's initial_pose instead of PnP");
  cmd->add_flag("--no-images", options->no_images, "Do not draw the per-camera pictures");
  cmd->add_flag("--no-mount", options->no_mount,
                "Only the stationary cameras' poses (a moving camera's mount: calibrate-mount)");
  cmd->add_flag("--refine-intrinsics", options->refine_intrinsics,
                "Refine the cameras' f, k1, k2 jointly over all given trials and write a rig config");
  cmd->add_option("--output-config,-o", options->output_config,
                  "With --refine-intrinsics: the rig config to write (default rig.refined.yaml; the report "
                  "goes next to it)");
  cmd->callback([options] { RunCalibrateCommand(*options); });
}

}  // namespace mvtrack
