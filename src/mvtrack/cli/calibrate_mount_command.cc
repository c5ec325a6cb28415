// `mvtrack calibrate-mount <trial-dir> [--config rig.yaml] [--camera pov] [--clicks-only]`: the
// mount of each moving camera (cameras[].moving) on its motion-captured body, the mocap clock
// offset and the mount's drift over the trial, from the trial alone (pipeline/mount_stage.h):
// the detections of resting objects and any landmarks clicked in its frames. Writes
// `*.<camera>.mount.yaml` (which `mvtrack track` then uses) and `*.<camera>.mount.png`.

#include <iostream>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "mvtrack/cli/command.h"
#include "mvtrack/pipeline/mount_stage.h"

namespace mvtrack {
namespace {

struct CalibrateMountCommandOptions {
  std::string trial_dir;
  std::string camera;
  bool clicks_only = false;
};

void RunCalibrateMountCommand(const CalibrateMountCommandOptions& cli) {
  const RigConfig config = LoadConfigOption();
  for (const MountStageReport& r : CalibrateMountTrialFolder(config, cli.trial_dir, cli.camera, cli.clicks_only))
    std::cout << FormatMountStageReport(r);
}

}  // namespace

void SetupCalibrateMountCommand(CLI::App& app) {
  auto options = std::make_shared<CalibrateMountCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "calibrate-mount", "Find a moving camera's mount on its mocap body, the mocap clock offset and the mount's drift");
  cmd->add_option("trial-dir", options->trial_dir, "Trial folder with detections, camera poses and the Motive CSV")
      ->required();
  AddConfigOption(cmd);
  cmd->add_option("--camera", options->camera, "Only this moving camera (default: every one)");
  cmd->add_flag("--clicks-only", options->clicks_only,
                "From the landmarks clicked in its video frames alone (mvtrack annotate), not the detections");
  cmd->callback([options] { RunCalibrateMountCommand(*options); });
}

}  // namespace mvtrack
