#include "mvtrack/calibration/joint_solver.h"

#include <cmath>
#include <memory>

#include <ceres/ceres.h>

#include "mvtrack/calibration/cost_functions.h"
#include "mvtrack/calibration/solver_setup.h"
#include "mvtrack/camera/camera.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/logging.h"

namespace mvtrack {
namespace {

struct Blocks {
  std::vector<Eigen::Vector4d> rotation_xyzw;  // Eigen quaternion coefficient order
  std::vector<Eigen::Vector3d> centre;
  std::vector<Eigen::Vector2d> offset;
};

void FillCovariance(ceres::Problem& problem, const CalibrationOptions& options, const std::vector<bool>& group_used,
                    Blocks& blocks, JointSolution* solution) {
  const size_t num_cameras = blocks.centre.size();
  solution->centre_sigma_m.assign(num_cameras, std::nullopt);
  solution->rotation_sigma_rad.assign(num_cameras, std::nullopt);
  solution->offset_sigma_m.assign(blocks.offset.size(), std::nullopt);
  solution->centre_covariance_m2.assign(num_cameras, std::nullopt);
  solution->rotation_covariance_rad2.assign(num_cameras, std::nullopt);
  ceres::Covariance::Options cov_options;
  cov_options.algorithm_type = ceres::DENSE_SVD;
  ceres::Covariance covariance(cov_options);
  std::vector<std::pair<const double*, const double*>> pairs;
  for (size_t i = 0; i < num_cameras; ++i) {
    pairs.emplace_back(blocks.rotation_xyzw[i].data(), blocks.rotation_xyzw[i].data());
    pairs.emplace_back(blocks.centre[i].data(), blocks.centre[i].data());
  }
  for (size_t g = 0; g < blocks.offset.size(); ++g)
    if (group_used[g]) pairs.emplace_back(blocks.offset[g].data(), blocks.offset[g].data());
  if (!covariance.Compute(pairs, &problem)) {
    MVTRACK_LOG_WARN("calibration: the pose covariance is rank deficient; no standard deviations");
    return;
  }
  // Residuals are in pixels with unit weight: scale by the assumed click noise.
  const double variance_scale = options.annotation_sigma_px * options.annotation_sigma_px;
  for (size_t i = 0; i < num_cameras; ++i) {
    Eigen::Matrix3d c;
    covariance.GetCovarianceBlock(blocks.centre[i].data(), blocks.centre[i].data(), c.data());
    solution->centre_covariance_m2[i] = c * variance_scale;
    solution->centre_sigma_m[i] = (c.diagonal() * variance_scale).cwiseSqrt();
    // Tangent δ of EigenQuaternionManifold: q ← [cos|δ|, sin|δ| δ/|δ|] · q, a world-frame rotation
    // vector of 2δ; expressed about the camera's own axes.
    Eigen::Matrix3d r;
    covariance.GetCovarianceBlockInTangentSpace(blocks.rotation_xyzw[i].data(), blocks.rotation_xyzw[i].data(),
                                                r.data());
    const Eigen::Quaterniond q(blocks.rotation_xyzw[i](3), blocks.rotation_xyzw[i](0), blocks.rotation_xyzw[i](1),
                               blocks.rotation_xyzw[i](2));
    const Eigen::Matrix3d cam_from_world = q.toRotationMatrix().transpose();
    const Eigen::Matrix3d r_cam = 4.0 * cam_from_world * r * cam_from_world.transpose();
    solution->rotation_covariance_rad2[i] = r_cam * variance_scale;
    solution->rotation_sigma_rad[i] = (r_cam.diagonal() * variance_scale).cwiseSqrt();
  }
  for (size_t g = 0; g < blocks.offset.size(); ++g) {
    if (!group_used[g]) continue;
    Eigen::Matrix2d o;
    covariance.GetCovarianceBlock(blocks.offset[g].data(), blocks.offset[g].data(), o.data());
    solution->offset_sigma_m[g] = (o.diagonal() * variance_scale).cwiseSqrt();
  }
}

}  // namespace

JointSolution SolveJoint(const SceneConfig& scene, const std::vector<CameraObservations>& cameras,
                         const std::vector<Rigid3d>& start, const std::vector<Eigen::Vector2d>& start_offsets_m,
                         const CalibrationOptions& options, bool with_covariance) {
  MVTRACK_CHECK(start.size() == cameras.size());
  MVTRACK_CHECK(start_offsets_m.empty() || start_offsets_m.size() == scene.landmarks.size());
  Blocks blocks;
  blocks.offset = start_offsets_m;
  if (blocks.offset.empty()) blocks.offset.assign(scene.landmarks.size(), Eigen::Vector2d::Zero());
  for (const Rigid3d& pose : start) {
    blocks.rotation_xyzw.push_back(pose.rotation.normalized().coeffs());
    blocks.centre.push_back(pose.translation);
  }
  // A start that puts a point behind a camera cannot be evaluated: report it unusable rather
  // than let Ceres fail on the first evaluation.
  for (size_t i = 0; i < cameras.size(); ++i) {
    const Camera camera(cameras[i].camera, scene.cameras[cameras[i].camera_index].intrinsics, start[i]);
    for (const LandmarkObservation& obs : cameras[i].points) {
      Eigen::Vector3d point = obs.nominal_point_in_world;
      point.head<2>() += blocks.offset[obs.group_index];
      if (!camera.ProjectWorld(point)) return JointSolution{};
    }
  }
  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  std::vector<bool> group_used(scene.landmarks.size(), false);
  for (size_t i = 0; i < cameras.size(); ++i) {
    const Intrinsics& intrinsics = scene.cameras[cameras[i].camera_index].intrinsics;
    double* q = blocks.rotation_xyzw[i].data();
    double* c = blocks.centre[i].data();
    for (const LandmarkObservation& obs : cameras[i].points) {
      if (obs.movable) {
        group_used[obs.group_index] = true;
        problem.AddResidualBlock(MovableLandmarkCost::Create(intrinsics, obs.pixel, obs.nominal_point_in_world),
                                 MakeRobustLoss(options), q, c, blocks.offset[obs.group_index].data());
      } else {
        problem.AddResidualBlock(FixedLandmarkCost::Create(intrinsics, obs.pixel, obs.nominal_point_in_world),
                                 MakeRobustLoss(options), q, c);
      }
    }
    problem.SetManifold(q, new ceres::EigenQuaternionManifold);
  }
  for (size_t g = 0; g < scene.landmarks.size(); ++g)
    if (group_used[g])
      problem.AddResidualBlock(
          OffsetPriorCost::Create(scene.landmarks[g].offset_prior_sigma_m, options.annotation_sigma_px), nullptr,
          blocks.offset[g].data());

  ceres::Solver::Options solver_options = CalibrationSolverOptions(options, ceres::DENSE_QR);
  solver_options.gradient_tolerance = 1e-14;
  solver_options.parameter_tolerance = 1e-12;
  ceres::Solver::Summary summary;
  JointSolution solution;
  solution.usable = SolveCalibrationProblem(solver_options, &problem, &summary);
  solution.converged = solution.usable && summary.termination_type == ceres::CONVERGENCE;
  solution.final_cost = summary.final_cost;
  solution.iterations = static_cast<int>(summary.iterations.size());
  for (size_t i = 0; i < cameras.size(); ++i) {
    const Eigen::Vector4d& v = blocks.rotation_xyzw[i];
    solution.world_from_cam.emplace_back(Eigen::Quaterniond(v(3), v(0), v(1), v(2)), blocks.centre[i]);
  }
  solution.offsets_m = blocks.offset;
  if (with_covariance && solution.usable) FillCovariance(problem, options, group_used, blocks, &solution);
  return solution;
}

}  // namespace mvtrack
