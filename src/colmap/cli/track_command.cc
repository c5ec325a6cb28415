// `mvtrack track <trial-dir> [--config rig.yaml] [--paper-mode]`: reads the trial's camera
// poses and every camera's detections, runs the 3D tracker and writes the trajectories
// (`*.3dtrajetories.yaml`, SPEC §3), the CSV and the two top-down plots.

#include <algorithm>
#include <iostream>
#include <optional>

#include "colmap/cli/command.h"
#include "colmap/io/camera_poses.h"
#include "colmap/io/detections.h"
#include "colmap/io/rig_cameras.h"
#include "colmap/io/scene_config.h"
#include "colmap/io/trajectories.h"
#include "colmap/io/trial.h"
#include "colmap/plotting/trajectory_plot.h"
#include "colmap/tracking/tracker.h"
#include "colmap/util/error.h"
#include "colmap/util/logging.h"
#include "colmap/util/timer.h"

namespace mvtrack {
namespace {

struct TrackCommandOptions {
  std::string trial_dir;
  std::string config_path;
  bool paper_mode = false;
};

struct TrackInputs {
  std::vector<Camera> cameras;
  std::vector<CameraDetections> detections;
};

// A camera centre inside a landmark group's footprint and below its top (e.g. inside the
// table) means the poses are wrong; the tracker still runs, but the user must know.
void WarnAboutCamerasInsideLandmarks(const SceneConfig& scene, const std::vector<Camera>& cameras) {
  for (const LandmarkGroup& group : scene.landmarks) {
    if (group.points.size() < 3) continue;
    Eigen::Vector3d lo = group.points[0].position_in_world, hi = lo;
    for (const LandmarkPoint& p : group.points) {
      lo = lo.cwiseMin(p.position_in_world);
      hi = hi.cwiseMax(p.position_in_world);
    }
    for (const Camera& cam : cameras) {
      const Eigen::Vector3d c = cam.centre_in_world();
      if (c.x() >= lo.x() && c.x() <= hi.x() && c.y() >= lo.y() && c.y() <= hi.y() && c.z() <= hi.z())
        MVTRACK_LOG_WARN("camera '{}' at ({:.2f}, {:.2f}, {:.2f}) m is inside/under the '{}' landmarks: check the poses",
                         cam.name(), c.x(), c.y(), c.z(), group.name);
    }
  }
}

TrackInputs ReadInputs(const TrialFiles& trial, const SceneConfig& scene) {
  if (!trial.camera_poses)
    throw FileError(fmt::format("{}: no camera poses ({}); run `mvtrack calibrate` first", trial.dir.string(),
                                trial.CameraPosesPath().string()));
  const CameraPoses poses = ReadCameraPoses(*trial.camera_poses);
  TrackInputs in;
  Timer timer;
  for (const Camera& cam : MakeCameras(scene, poses)) {
    const auto it = trial.detections.find(cam.name());
    if (it == trial.detections.end()) {
      MVTRACK_LOG_WARN("camera '{}': no detections file ({}); skipped", cam.name(),
                       trial.DetectionsPath(cam.name()).string());
      continue;
    }
    in.detections.push_back(ReadTsdDetections(it->second));
    in.cameras.push_back(cam);
    MVTRACK_LOG_INFO("camera '{}': {} detections in {} frames", cam.name(), in.detections.back().NumDetections(),
                     in.detections.back().frames.size());
  }
  for (const auto& [name, path] : trial.detections)
    if (!poses.Find(name)) MVTRACK_LOG_WARN("camera '{}': detections but no pose in {}; skipped", name, trial.camera_poses->string());
  MVTRACK_LOG_INFO("read detections of {} cameras in {:.2f} s", in.cameras.size(), timer.ElapsedSeconds());
  if (in.cameras.size() < 2)
    throw DataError(fmt::format("{}: {} camera(s) with both a pose and detections; tracking needs at least 2",
                                trial.dir.string(), in.cameras.size()));
  size_t lo = in.detections[0].frames.size(), hi = lo;
  for (const CameraDetections& d : in.detections) {
    lo = std::min(lo, d.frames.size());
    hi = std::max(hi, d.frames.size());
  }
  if (lo != hi) {
    std::string counts;
    for (size_t c = 0; c < in.cameras.size(); ++c)
      counts += fmt::format("{}{}={}", c ? ", " : "", in.cameras[c].name(), in.detections[c].frames.size());
    MVTRACK_LOG_WARN("frame counts disagree ({}); tracking the common range 0..{}", counts, lo);
    for (CameraDetections& d : in.detections) d.frames.resize(lo);
  }
  return in;
}

void RunTrackCommand(const TrackCommandOptions& options) {
  const RigConfig config = LoadRigConfigOrDefault(
      options.config_path.empty() ? std::nullopt : std::optional<std::filesystem::path>(options.config_path));
  TrackerOptions tracker_options;
  config.ReadSection("tracking", &tracker_options);
  if (options.paper_mode) tracker_options.paper_mode = true;
  const TrialFiles trial = DiscoverTrial(options.trial_dir);
  const TrackInputs in = ReadInputs(trial, config.scene);
  WarnAboutCamerasInsideLandmarks(config.scene, in.cameras);

  int num_frames = 0;
  for (const CameraDetections& d : in.detections) num_frames = std::max(num_frames, static_cast<int>(d.frames.size()));
  ProgressReporter progress("track", num_frames);
  const TrackerResult result = TrackObjects(in.cameras, in.detections, config.scene, tracker_options, &progress);
  WriteTsdTrajectories(trial.TrajectoriesPath(), result.tracklets);
  WriteTrajectoriesCsv(trial.TrajectoriesCsvPath(), result.tracklets, config.scene.fps);

  const TrackerReport& r = result.report;
  std::cout << fmt::format("{} frames, {} cameras{}: {} detections, {} used, rejected {} low-confidence, {} invalid, "
                           "{} unknown class\n",
                           r.num_frames, r.num_cameras, tracker_options.paper_mode ? " (paper mode)" : "",
                           r.detections.total, r.detections_used, r.detections.low_confidence, r.detections.invalid,
                           r.detections.unknown_class);
  std::cout << fmt::format("{} tracklets ({} started, {} duplicates deleted, {} too short) in {:.2f} s ({:.0f} frames/s)\n",
                           result.tracklets.size(), r.tracks_started, r.tracks_deleted_as_duplicates,
                           r.tracks_too_short, r.seconds_total, r.num_frames / std::max(1e-9, r.seconds_total));
  for (const auto& [name, count] : r.tracklets_per_class) std::cout << fmt::format("  {}: {}\n", name, count);
  std::cout << "wrote " << trial.TrajectoriesPath().string() << "\n      " << trial.TrajectoriesCsvPath().string() << "\n";

  PlotOptions plot_options;
  config.ReadSection("plotting", &plot_options);
  if (plot_options.trial_name.empty()) plot_options.trial_name = trial.prefix;
  const CameraPoses poses = ReadCameraPoses(*trial.camera_poses);
  PlotTrajectories(config.scene, in.cameras, &poses, result.tracklets, nullptr, plot_options, trial.TrajectoriesPlotPath());
  PlotFinalPositions(config.scene, in.cameras, &poses, result.tracklets, nullptr, plot_options,
                     trial.FinalPositionsPlotPath());
  std::cout << "      " << trial.TrajectoriesPlotPath().string() << "\n      " << trial.FinalPositionsPlotPath().string()
            << "\n";
}

}  // namespace

void SetupTrackCommand(CLI::App& app) {
  auto options = std::make_shared<TrackCommandOptions>();
  CLI::App* cmd = app.add_subcommand("track", "3D trajectories from a trial's camera poses and detections");
  cmd->add_option("trial-dir", options->trial_dir, "Trial folder (sSSStTT.* files)")->required();
  cmd->add_option("--config,-c", options->config_path, "Rig config YAML (default: built-in TSD)");
  cmd->add_flag("--paper-mode", options->paper_mode,
                "The paper's configuration: random walk, greedy nearest ray, no smoothing, no distortion");
  cmd->callback([options] { RunTrackCommand(*options); });
}

}  // namespace mvtrack
