#include "mvtrack/pipeline/trial_commands.h"

#include <algorithm>
#include <cmath>

#include "mvtrack/calibration/intrinsics_refinement.h"
#include "mvtrack/calibration/intrinsics_report.h"
#include "mvtrack/calibration/report.h"
#include "mvtrack/io/annotations.h"
#include "mvtrack/io/ground_truth.h"
#include "mvtrack/io/trajectories.h"
#include "mvtrack/pipeline/moving_cameras.h"
#include "mvtrack/pipeline/trial_stages.h"
#include "mvtrack/plotting/palette.h"
#include "mvtrack/simulation/mocap_reference.h"
#include "mvtrack/simulation/simulator.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/file_util.h"
#include "mvtrack/util/logging.h"

namespace mvtrack {

namespace fs = std::filesystem;

namespace {

// `rig.refined.yaml` → `rig.refined.report.txt`.
fs::path ReportPath(const fs::path& config_path, const std::string& extension) {
  fs::path p = config_path;
  return p.replace_extension("").string() + ".report" + extension;
}

// Share of white mixed into the plots' class colours for the simulated videos' objects, so
// the viewer's overlays (drawn in the pure colours) stand out on them.
constexpr double kVideoColourWhite = 0.35;

ClassColourBgr LightPaletteColours(const SceneConfig& scene) {
  return [scene](const std::string& class_name) {
    const Rgb c = StyleColour(std::max(0, scene.TrackedClassIndex(class_name)));
    auto byte = [](double v) {
      return static_cast<std::uint8_t>(std::lround(255.0 * ((1.0 - kVideoColourWhite) * v + kVideoColourWhite)));
    };
    return std::array<std::uint8_t, 3>{byte(c.b), byte(c.g), byte(c.r)};
  };
}

}  // namespace

CalibrateTrialReport CalibrateTrial(const RigConfig& config, const fs::path& trial_dir,
                                    const CalibrationOptions& options, bool write_images, bool calibrate_mounts) {
  CalibrateTrialReport report;
  report.trial = DiscoverTrial(trial_dir);
  report.result = CalibrateTrialFolder(config, report.trial, options, write_images);
  report.text = FormatCalibrationReport(report.result, report.trial.prefix);
  if (!calibrate_mounts) return report;
  // The moving cameras' mounts need the poses just written: the folder is read again.
  const TrialFiles trial = DiscoverTrial(trial_dir);
  const ImageAnnotations annotations =
      trial.annotations ? ReadImageAnnotations(*trial.annotations) : ImageAnnotations{};
  for (const CameraConfig& camera : config.scene.cameras) {
    if (!camera.moving) continue;
    const fs::path mocap = MocapFileFor(trial, *camera.moving);
    const bool detections = trial.detections.count(camera.name) > 0;
    const CameraAnnotations* clicked = annotations.Find(camera.name);
    const bool clicks = clicked && std::any_of(clicked->points.begin(), clicked->points.end(),
                                               [](const PointAnnotation& p) { return p.frame >= 0 && p.pixel; });
    std::string missing;
    if (!fs::exists(mocap)) missing = fmt::format("no mocap file {}", mocap.filename().string());
    else if (!detections && !clicks) missing = "no detections of it and no clicked frames";
    if (!missing.empty()) {
      report.mount_text += fmt::format(
          "camera '{}' moves: its mount is not calibrated here ({}); `mvtrack calibrate-mount` does it once they exist\n",
          camera.name, missing);
      continue;
    }
    for (MountStageReport& mount : CalibrateMountTrialFolder(config, trial, camera.name, /*clicks_only=*/!detections)) {
      report.mount_text += FormatMountStageReport(mount);
      report.mounts.push_back(std::move(mount));
    }
  }
  return report;
}

RefineIntrinsicsReport RefineIntrinsicsOverTrials(const RigConfig& config, const std::vector<fs::path>& trial_dirs,
                                                  const CalibrationOptions& options, const fs::path& output_config) {
  std::vector<TrialAnnotations> trials;
  for (const fs::path& dir : trial_dirs) {
    const TrialFiles trial = DiscoverTrial(dir);
    if (!trial.annotations)
      throw FileError(fmt::format("{}: no image annotations ({})", dir.string(), trial.AnnotationsPath().string()));
    trials.push_back({trial.prefix, ReadImageAnnotations(*trial.annotations)});
  }
  const IntrinsicsRefinementResult result = RefineIntrinsics(config.scene, trials, options);
  RigConfig refined = config;
  refined.scene = result.Apply(config.scene);
  RefineIntrinsicsReport report{FormatIntrinsicsRefinementReport(result), output_config,
                                ReportPath(output_config, ".txt"), ReportPath(output_config, ".yaml")};
  WriteFileAtomically(report.report_txt_path, [&](std::ostream& out) { out << report.text; });
  WriteIntrinsicsRefinementReportYaml(report.report_yaml_path, result);
  WriteRigConfig(output_config, refined);
  return report;
}

TrackTrialReport TrackTrial(const RigConfig& config, const fs::path& trial_dir, const TrackerOptions& options) {
  TrackTrialReport report;
  report.result = TrackTrialFolder(config, DiscoverTrial(trial_dir), options);
  // Rediscovered so the plots see the new trajectories; they are drawn from memory: reading
  // the YAML back costs more than both plots.
  report.trial = DiscoverTrial(trial_dir);
  report.plots = PlotTrialFolder(config, report.trial, report.result.tracklets, config.Read<PlotOptions>(),
                                 /*svg=*/false);
  return report;
}

std::vector<fs::path> PlotTrial(const RigConfig& config, const fs::path& trial_dir, const PlotOptions& options,
                                bool svg) {
  return PlotTrialFolder(config, DiscoverTrial(trial_dir), options, svg);
}

EvaluationReport EvaluateTrial(const RigConfig& config, const EvaluationInputPaths& paths,
                               const EvaluationOptions& options) {
  fs::path truth_path = paths.truth_path, tracks_path = paths.tracks_path;
  if (!paths.trial_dir.empty()) {
    const TrialFiles trial = DiscoverTrial(paths.trial_dir);
    if (truth_path.empty()) {
      if (!trial.ground_truth)
        throw FileError(fmt::format("{}: no ground truth ({}) in the trial folder", paths.trial_dir.string(),
                                    trial.GroundTruthPath().filename().string()));
      truth_path = *trial.ground_truth;
    }
    if (tracks_path.empty()) {
      if (trial.trajectories) tracks_path = *trial.trajectories;
      else if (fs::exists(trial.TrajectoriesCsvPath())) tracks_path = trial.TrajectoriesCsvPath();
      else
        throw FileError(fmt::format("{}: no trajectories ({} or .csv) in the trial folder; run `mvtrack track` first",
                                    paths.trial_dir.string(), trial.TrajectoriesPath().filename().string()));
    }
  }
  if (truth_path.empty() || tracks_path.empty())
    throw OptionError("evaluate: give a trial folder, or both --truth and --tracks");
  const std::vector<GroundTruthRow> truth = ReadGroundTruth(truth_path);
  const std::vector<Tracklet> tracks = ReadTrajectories(tracks_path);
  MVTRACK_LOG_INFO("evaluating {} tracklets of {} against {}", tracks.size(), tracks_path.string(),
                   truth_path.string());
  EvaluationReport report = EvaluateTrajectories(truth, tracks, config.scene, options);
  if (!paths.json_path.empty()) {
    WriteFileAtomically(paths.json_path, [&](std::ostream& out) { out << report.ToJson(); });
    MVTRACK_LOG_INFO("wrote {}", paths.json_path.string());
  }
  return report;
}

SimulateTrialReport SimulateTrialFolder(const RigConfig& config, const fs::path& out_dir,
                                        const SimulationOptions& options, const SimulateTrialOptions& folder) {
  options.Check();
  const SimulatedTrial trial = SimulateTrial(config, options);
  SimulateTrialReport report;
  report.layout.dir = out_dir;
  report.layout.prefix = TrialPrefix(folder.session, folder.trial);
  WriteSimulatedTrial(trial, report.layout);
  report.summary = FormatSimulationSummary(trial);
  report.true_poses_path = report.layout.TrueCameraPosesPath();
  report.reference_summary = WriteMocapReference(trial, report.layout);
  if (folder.render_videos)
    report.videos = RenderSimulatedVideos(trial, LightPaletteColours(config.scene), report.layout, options.video);
  return report;
}

}  // namespace mvtrack
