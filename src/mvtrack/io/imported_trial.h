#pragma once
// A trial assembled from another project's files (CMC, WILDTRACK): what `mvtrack track` and
// `mvtrack evaluate` need, written as a trial folder:
//   <prefix>.mocap.objecttracking.<camera>.yolodetections.yaml   per camera
//   <prefix>.mocap.objecttracking.cameraposes.yaml               the known poses
//   groundtruth.csv                                              when there is truth
//   rig.yaml                                                     cameras, fps, classes, preset
// so that `mvtrack track <dir> --config <dir>/rig.yaml` and `mvtrack evaluate <dir> --config
// <dir>/rig.yaml` run on it unchanged.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "mvtrack/io/calibration_import.h"
#include "mvtrack/io/detections.h"
#include "mvtrack/io/ground_truth.h"
#include "mvtrack/io/scene_config.h"

namespace mvtrack {

inline constexpr const char* kImportedRigFileName = "rig.yaml";

struct ImportedTrial {
  RigConfig rig;                                      // scene and preset; stage sections as wanted
  std::vector<ImportedCamera> cameras;                // intrinsics and poses, metres
  std::map<std::string, CameraDetections> detections; // camera name → its detections
  std::vector<GroundTruthRow> truth;                  // may be empty
};

// Puts the cameras (intrinsics, initial pose) into `trial->rig` and checks the scene. Throws
// DataError for a detections camera the cameras lack or a camera without detections.
void FinishImportedTrial(ImportedTrial* trial);

// Writes the files above into `dir` (created when missing), each atomically; returns their
// paths. `prefix` is the TSD trial prefix (sSSStTT).
std::vector<std::filesystem::path> WriteImportedTrial(const std::filesystem::path& dir, const std::string& prefix,
                                                      const ImportedTrial& trial);

// How many of `cameras` see `point_in_world`: in front of the camera and inside its image.
int CountCamerasSeeing(const Eigen::Vector3d& point_in_world, const std::vector<ImportedCamera>& cameras);

}  // namespace mvtrack
