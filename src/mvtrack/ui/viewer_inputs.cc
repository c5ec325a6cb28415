// Reading what the viewer shows from a trial folder (see viewer_data.h).

#include <algorithm>
#include <filesystem>

#include <fmt/format.h>

#include "mvtrack/evaluation/reference_compare.h"
#include "mvtrack/io/camera_poses.h"
#include "mvtrack/io/moving_camera.h"
#include "mvtrack/io/rig_cameras.h"
#include "mvtrack/ui/viewer_data.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/logging.h"

namespace mvtrack {
namespace {

CameraPoses ReadViewerPoses(const SceneConfig& scene, const TrialFiles& trial, std::string* source) {
  if (trial.camera_poses) {
    *source = trial.camera_poses->filename().string();
    return ReadCameraPoses(*trial.camera_poses);
  }
  const std::filesystem::path truth = trial.TrueCameraPosesPath();
  if (std::filesystem::exists(truth)) {
    MVTRACK_LOG_WARN("view: no solved camera poses; showing the simulated true poses ({})", truth.filename().string());
    *source = truth.filename().string();
    return ReadCameraPoses(truth);
  }
  MVTRACK_LOG_WARN("view: no camera poses in {}; using the config's initial poses", trial.dir.string());
  *source = "config initial_pose";
  CameraPoses poses;
  for (const CameraConfig& c : scene.cameras)
    if (c.initial_pose) poses.cameras.push_back({c.name, *c.initial_pose});
  return poses;
}

// Each moving camera of the config with its per-frame poses, appended to `in` (stationary
// cameras first, so their indices do not depend on whether a moving camera has poses).
void AddMovingCameras(const SceneConfig& scene, const TrialFiles& trial, ViewerInputs* in) {
  for (const CameraConfig& c : scene.cameras) {
    if (!c.moving) continue;
    if (std::any_of(in->cameras.begin(), in->cameras.end(), [&](const Camera& k) { return k.name() == c.name; }))
      continue;  // a poses file that has it too: shown as posed there
    std::filesystem::path file = trial.CameraPathCsvPath(c.name);
    if (!std::filesystem::exists(file)) {
      file = trial.ObjectTrackingPath(c.name + ".poses.groundtruth.csv");
      if (!std::filesystem::exists(file)) {
        MVTRACK_LOG_WARN("view: moving camera {} has no poses ({} is written by mvtrack track); not shown", c.name,
                         trial.CameraPathCsvPath(c.name).filename().string());
        continue;
      }
      MVTRACK_LOG_WARN("view: moving camera {}: no tracked poses; showing the simulated true poses ({})", c.name,
                       file.filename().string());
    }
    CameraPath path = ReadCameraPathCsv(file);
    const auto first = std::find_if(path.world_from_cam.begin(), path.world_from_cam.end(),
                                    [](const std::optional<Rigid3d>& p) { return p.has_value(); });
    if (first == path.world_from_cam.end()) {
      MVTRACK_LOG_WARN("view: moving camera {}: {} has no posed frame; not shown", c.name, file.filename().string());
      continue;
    }
    in->camera_paths.resize(in->cameras.size());
    in->camera_path_sources.resize(in->cameras.size());
    in->cameras.emplace_back(c.name, c.intrinsics, **first);
    in->camera_paths.push_back(std::move(path.world_from_cam));
    in->camera_path_sources.push_back(file.filename().string());
  }
  if (!in->camera_paths.empty()) {
    in->camera_paths.resize(in->cameras.size());
    in->camera_path_sources.resize(in->cameras.size());
  }
}

}  // namespace

ViewerInputs LoadViewerInputs(const RigConfig& config, const TrialFiles& trial) {
  ViewerInputs in;
  in.name = trial.prefix;
  in.fps = config.scene.fps;
  const CameraPoses poses = ReadViewerPoses(config.scene, trial, &in.poses_source);
  in.cameras = MakeCameras(config.scene, poses);
  if (in.cameras.empty())
    throw DataError(fmt::format("{}: no camera has a pose ({}); calibrate the trial first", trial.dir.string(),
                                in.poses_source));
  AddMovingCameras(config.scene, trial, &in);
  for (const Camera& camera : in.cameras) {
    const auto it = trial.detections.find(camera.name());
    in.detections.push_back(it == trial.detections.end() ? CameraDetections{} : ReadTsdDetections(it->second));
  }
  if (std::filesystem::exists(trial.TrajectoriesCsvPath())) {
    in.tracklets = ReadTrajectoriesCsv(trial.TrajectoriesCsvPath());
    in.trajectories_source = trial.TrajectoriesCsvPath().filename().string();
  } else if (trial.trajectories) {
    in.tracklets = ReadTsdTrajectories(*trial.trajectories);
    in.trajectories_source = trial.trajectories->filename().string();
  } else {
    MVTRACK_LOG_WARN("view: {} has no trajectories yet (mvtrack track); showing detections only", trial.dir.string());
  }
  if (trial.ground_truth) in.truth = ReadGroundTruth(*trial.ground_truth);
  if (std::filesystem::exists(trial.MocapReferencePath())) {
    CompareOptions compare;
    config.ReadSection(CompareOptions::kSection, &compare);
    in.reference = ReadReferenceTrajectories(trial.MocapReferencePath(), compare.reference, config.scene.fps).bodies;
    in.reference_source = trial.MocapReferencePath().filename().string();
  }
  in.landmarks_in_world = config.scene.landmarks;
  for (LandmarkGroup& group : in.landmarks_in_world)
    if (const GroupOffset* o = poses.FindOffset(group.name))
      for (LandmarkPoint& p : group.points) p.position_in_world += Eigen::Vector3d(o->dx_m, o->dy_m, 0.0);
  return in;
}

}  // namespace mvtrack
