#include "mvtrack/io/imported_trial.h"

#include <regex>
#include <set>

#include <fmt/format.h>

#include "mvtrack/camera/models.h"
#include "mvtrack/io/camera_poses.h"
#include "mvtrack/io/trial.h"
#include "mvtrack/util/error.h"

namespace mvtrack {

void FinishImportedTrial(ImportedTrial* trial) {
  std::set<std::string> names;
  for (const ImportedCamera& c : trial->cameras) names.insert(c.name);
  for (const auto& [camera, detections] : trial->detections)
    if (names.count(camera) == 0)
      throw DataError(fmt::format("detections of camera '{}', which the calibration does not have", camera));
  for (const std::string& name : names)
    if (trial->detections.count(name) == 0)
      throw DataError(fmt::format("camera '{}' of the calibration has no detections", name));
  trial->rig.scene.cameras.clear();
  UpdateRigCameras(trial->cameras, &trial->rig);
  trial->rig.scene.Check();
}

std::vector<std::filesystem::path> WriteImportedTrial(const std::filesystem::path& dir, const std::string& prefix,
                                                      const ImportedTrial& trial) {
  static const std::regex kPrefix(R"(^s\d{3}t\d{2}$)");
  if (!std::regex_match(prefix, kPrefix))
    throw OptionError(fmt::format("trial prefix '{}': expected sSSStTT such as s001t01", prefix));
  std::filesystem::create_directories(dir);
  TrialFiles files;
  files.dir = dir;
  files.prefix = prefix;
  std::vector<std::filesystem::path> written;
  for (const auto& [camera, detections] : trial.detections) {
    written.push_back(files.DetectionsPath(camera));
    WriteTsdDetections(written.back(), detections);
  }
  written.push_back(files.CameraPosesPath());
  WriteCameraPoses(written.back(), ToCameraPoses(trial.cameras));
  if (!trial.truth.empty()) {
    written.push_back(files.GroundTruthPath());
    WriteGroundTruth(written.back(), trial.truth);
  }
  written.push_back(dir / kImportedRigFileName);
  WriteRigConfig(written.back(), trial.rig);
  return written;
}

int CountCamerasSeeing(const Eigen::Vector3d& point_in_world, const std::vector<ImportedCamera>& cameras) {
  int count = 0;
  for (const ImportedCamera& c : cameras) {
    const Eigen::Vector3d point_in_cam = c.world_from_cam.Inverse() * point_in_world;
    const auto params = c.intrinsics.Params();
    double pixel[2];
    if (ImgFromCam(params.data(), point_in_cam.data(), pixel, c.intrinsics.MaxRadiusSquared()) &&
        c.intrinsics.InImage(pixel[0], pixel[1]))
      ++count;
  }
  return count;
}

}  // namespace mvtrack
