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
  for (const MountStageReport& r : CalibrateMountTrialFolder(config, cli.trial_dir, cli.camera, cli.clicks_only)) {
    const MountCalibration& c = r.calibration;
    const CameraMount& m = r.mount;
    const Rigid3d start = m.BodyFromCamAt(0.0);
    const Eigen::Vector3d rv = Eigen::AngleAxisd(start.rotation).angle() * Eigen::AngleAxisd(start.rotation).axis();
    std::cout << fmt::format("camera '{}' on body '{}': {} of {} detections matched {} resting landmark-frames, "
                             "RMS {:.2f} px, {:.1f} s\n",
                             r.camera, m.body, c.num_inliers, r.num_observations, r.num_landmarks, c.rms_px, c.seconds);
    if (r.num_clicks > 0)
      std::cout << fmt::format("  {} of {} clicked landmark points in {} frames used, RMS {:.2f} px\n", c.num_clicks,
                               r.num_clicks, c.num_clicked_frames, c.click_rms_px);
    std::cout << fmt::format("  time offset (mocap - trial) {:.4f} s ± {:.4f}\n", m.time_offset_s, m.time_offset_sigma_s);
    std::cout << fmt::format("  centre in body at t=0 [{:.4f}, {:.4f}, {:.4f}] m ± {:.2f} cm, rotation vector "
                             "[{:.2f}, {:.2f}, {:.2f}] deg ± {:.2f}\n",
                             start.translation.x(), start.translation.y(), start.translation.z(),
                             100.0 * m.TranslationSigmaAt(0.0), rv.x() * 180 / M_PI, rv.y() * 180 / M_PI,
                             rv.z() * 180 / M_PI, m.RotationSigmaAt(0.0) * 180 / M_PI);
    const double last = m.knots.back().t_s;
    const Rigid3d end = m.BodyFromCamAt(last);
    std::cout << fmt::format("  drift over {:.0f} s ({} knots): {:.2f} cm, {:.2f} deg\n", last, m.knots.size(),
                             100.0 * (end.translation - start.translation).norm(),
                             end.rotation.angularDistance(start.rotation) * 180 / M_PI);
    for (const std::string& note : c.notes) std::cout << "  " << note << "\n";
    if (r.truth) {
      const MountTruthComparison& t = *r.truth;
      std::cout << fmt::format("  against the simulated truth: centre RMS {:.2f} cm (max {:.2f}), rotation RMS {:.3f} deg "
                               "(max {:.3f}), offset {:+.1f} ms; worst error / sigma: centre {:.1f}, rotation {:.1f}, "
                               "offset {:.1f}\n",
                               100 * t.rms_translation_m, 100 * t.max_translation_m, t.rms_rotation_deg,
                               t.max_rotation_deg, 1000 * t.time_offset_error_s, t.worst_translation_sigmas,
                               t.worst_rotation_sigmas, t.time_offset_sigmas);
    }
    std::cout << "wrote " << r.written.string() << "\n      " << r.plot.string() << "\n";
  }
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
