#pragma once
// Joint camera-pose calibration of one trial (conventions.md §5, paper step 4.1.2): the pose of every
// camera and the x, y offsets of the movable landmark groups from clicked landmark pixels, in
// one Levenberg-Marquardt problem with pixel residuals through the rig's distortion model.
//
// Start: per-camera PnP on undistorted points (planar IPPE with both of its solutions on the
// dominant plane, SQPnP on all points); the best-scoring combinations of candidates are
// solved jointly and the lowest final cost wins. The config's initial_pose is an alternative
// start; the result records whether both starts reach the same optimum.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "mvtrack/calibration/calibration_options.h"
#include "mvtrack/camera/pose_conversions.h"
#include "mvtrack/camera/rigid3.h"
#include "mvtrack/io/annotations.h"
#include "mvtrack/io/camera_poses.h"
#include "mvtrack/io/scene_config.h"

namespace mvtrack {

// One annotated point after the solve.
struct PointResidual {
  std::string group;
  std::string point;
  int line = 0;  // line in the annotation file, 0 when unknown
  Eigen::Vector2d observed_px = Eigen::Vector2d::Zero();
  std::optional<Eigen::Vector2d> reprojected_px;  // nullopt: behind the camera
  double residual_px = 0.0;  // Euclidean distance observed − reprojected (inf when behind)
  bool outlier = false;      // residual above CalibrationOptions::outlier_warning_px
};

struct CameraCalibration {
  std::string camera;
  bool solved = false;
  std::string left_out_reason;  // why the camera was left out, when !solved
  Rigid3d world_from_cam;
  TsdPose tsd_pose;
  std::string start;  // "pnp-ippe", "pnp-sqpnp" or "guess": where the winning start came from
  int num_points = 0;
  double rms_px = 0.0;
  double max_px = 0.0;
  std::vector<PointResidual> points;
  // 1-sigma of the centre (world x, y, z, metres) and of the orientation about the camera's
  // own axes (x right, y down, z optical axis; degrees), from the solver's covariance scaled
  // by annotation_sigma_px. nullopt when the covariance could not be computed.
  std::optional<Eigen::Vector3d> centre_sigma_m;
  std::optional<Eigen::Vector3d> rotation_sigma_deg;
};

struct GroupOffsetResult {
  std::string group;
  Eigen::Vector2d offset_m = Eigen::Vector2d::Zero();  // world x, y displacement
  std::optional<Eigen::Vector2d> sigma_m;
  int num_observations = 0;
};

// How the alternative start compared with the chosen one.
struct StartComparison {
  bool done = false;
  std::string other_start;   // "guess" or "pnp"
  bool other_converged = false;
  double other_rms_px = 0.0;
  bool same_optimum = false;
  double max_centre_difference_m = 0.0;
  double max_rotation_difference_deg = 0.0;
};

struct CalibrationResult {
  std::vector<CameraCalibration> cameras;  // config order; cameras without annotations too
  std::vector<GroupOffsetResult> offsets;  // movable groups, config order
  int num_points = 0;                      // points used in the solve
  double rms_px = 0.0;                     // sqrt(mean squared pixel distance) over them
  double max_px = 0.0;
  double final_cost = 0.0;                 // Ceres cost (½ Σ squared, incl. priors)
  bool accepted = false;
  std::string rejection;                   // why not accepted
  std::vector<std::string> warnings;       // readable lines: bad points, left-out cameras
  int num_joint_starts = 0;
  int num_iterations = 0;
  StartComparison comparison;

  const CameraCalibration* Find(const std::string& camera) const;
  int NumSolved() const;
  // The solved cameras' poses (TSD pan/tilt/roll) and all movable group offsets.
  CameraPoses ToCameraPoses() const;
};

// Calibrates one trial. Never throws for data that merely lacks points: such cameras are left
// out with a reason. Throws DataError when the annotations name a camera, landmark group or
// point that the scene does not have, hold a non-finite pixel, or when no camera remains.
CalibrationResult CalibrateTrial(const SceneConfig& scene, const ImageAnnotations& annotations,
                                 const CalibrationOptions& options);

}  // namespace mvtrack
