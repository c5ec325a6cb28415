#pragma once
// The joint Levenberg-Marquardt problem of a trial: every camera's `world_from_cam` (Eigen
// quaternion on ceres::EigenQuaternionManifold + centre) and the x, y offset of every movable
// landmark group with a Gaussian prior, pixel residuals through the rig's distortion model.

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "mvtrack/calibration/calibration_options.h"
#include "mvtrack/calibration/observations.h"
#include "mvtrack/camera/rigid3.h"
#include "mvtrack/io/scene_config.h"

namespace mvtrack {

struct JointSolution {
  bool usable = false;     // Ceres reached a usable solution from this start
  bool converged = false;  // ... and stopped by a convergence criterion
  std::vector<Rigid3d> world_from_cam;        // per CameraObservations entry
  std::vector<Eigen::Vector2d> offsets_m;     // per SceneConfig::landmarks entry (0 when fixed)
  double final_cost = 0.0;                    // ½ Σ (robustified) squared residuals + priors
  int iterations = 0;
  // Filled by ComputeJointCovariance: per camera centre (world, m) and rotation (camera
  // axes, rad) 1-sigma; per group offset 1-sigma. nullopt where Ceres could not compute it.
  std::vector<std::optional<Eigen::Vector3d>> centre_sigma_m;
  std::vector<std::optional<Eigen::Vector3d>> rotation_sigma_rad;
  std::vector<std::optional<Eigen::Vector2d>> offset_sigma_m;
  // The same as full 3x3 covariances (centre: world, m²; rotation: camera axes, rad²), for
  // error bounds that need the correlations (Cramér–Rao analysis of the simulated rigs).
  std::vector<std::optional<Eigen::Matrix3d>> centre_covariance_m2;
  std::vector<std::optional<Eigen::Matrix3d>> rotation_covariance_rad2;
};

// Solves from `start` (one pose per entry of `cameras`) and `start_offsets_m` (one per scene
// landmark group; empty: all zero). With `with_covariance`, also fills the standard deviations
// (scaled by annotation_sigma_px).
JointSolution SolveJoint(const SceneConfig& scene, const std::vector<CameraObservations>& cameras,
                         const std::vector<Rigid3d>& start, const std::vector<Eigen::Vector2d>& start_offsets_m,
                         const CalibrationOptions& options, bool with_covariance);

}  // namespace mvtrack
