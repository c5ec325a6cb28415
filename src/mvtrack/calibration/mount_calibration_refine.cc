// Association and Ceres solves of the mount calibration (steps 3 to 5 of mount_calibration.h):
// re-association of each detection with its nearest projected landmark, the robust solve of
// the mount knots and the clock offset, and the covariance.

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <optional>

#include <ceres/ceres.h>
#include <ceres/covariance.h>
#include <Eigen/Eigenvalues>

#include "mvtrack/calibration/mount_calibration_internal.h"
#include "mvtrack/calibration/mount_cost_functions.h"
#include "mvtrack/util/logging.h"

namespace mvtrack::mount_internal {

namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
// Fraction of the distortion's fold radius (r^2) within which landmarks are associated.
constexpr double kFoldMargin = 0.8;
// A landmark is associated while it projects within the image grown by this fraction of its
// size (an object whose centre is just outside still shows a box).
constexpr double kImageMargin = 0.1;

// The cluster-robust ("sandwich") covariance of the solved parameters, H^-1 M H^-1 with
// H = J^T J and M = sum over clusters of (J_c^T r_c)(J_c^T r_c)^T: a resting object's
// landmark is off by the same few millimetres in every frame that sees it, so its detections
// are not independent measurements, and the plain H^-1 is too small by about the number of
// frames per object. Rows 2i, 2i+1 belong to cluster `cluster_of_pair[i]`; the rows after
// them (the priors) are clusters of one row each. Empty when the Jacobian cannot be evaluated.
Eigen::MatrixXd ClusterRobustCovariance(ceres::Problem* problem, const std::vector<double*>& blocks,
                                        const std::vector<int>& cluster_of_pair) {
  ceres::Problem::EvaluateOptions evaluate;
  evaluate.parameter_blocks = blocks;
  evaluate.num_threads = 1;
  std::vector<double> residuals;
  ceres::CRSMatrix crs;
  if (!problem->Evaluate(evaluate, nullptr, &residuals, nullptr, &crs)) return {};
  Eigen::MatrixXd jacobian = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int row = 0; row < crs.num_rows; ++row)
    for (int k = crs.rows[static_cast<size_t>(row)]; k < crs.rows[static_cast<size_t>(row) + 1]; ++k)
      jacobian(row, crs.cols[static_cast<size_t>(k)]) = crs.values[static_cast<size_t>(k)];
  const int n = crs.num_cols;
  const Eigen::MatrixXd h = jacobian.transpose() * jacobian;
  // Pseudo-inverse: directions the data do not determine stay unbounded in the plain
  // covariance's answer, not here.
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(h);
  const double floor = 1e-12 * std::max(1.0, eig.eigenvalues().maxCoeff());
  Eigen::VectorXd inverse_values = eig.eigenvalues();
  for (int i = 0; i < n; ++i) inverse_values[i] = inverse_values[i] > floor ? 1.0 / inverse_values[i] : 0.0;
  const Eigen::MatrixXd h_inverse = eig.eigenvectors() * inverse_values.asDiagonal() * eig.eigenvectors().transpose();
  std::map<int, Eigen::VectorXd> score;
  const Eigen::Map<const Eigen::VectorXd> r(residuals.data(), static_cast<Eigen::Index>(residuals.size()));
  Eigen::MatrixXd meat = Eigen::MatrixXd::Zero(n, n);
  for (int row = 0; row < crs.num_rows; ++row) {
    const Eigen::VectorXd g = jacobian.row(row).transpose() * r[row];
    const size_t pair = static_cast<size_t>(row / 2);
    if (pair < cluster_of_pair.size()) {
      auto [it, inserted] = score.emplace(cluster_of_pair[pair], g);
      if (!inserted) it->second += g;
    } else {
      meat += g * g.transpose();
    }
  }
  for (const auto& [cluster, g] : score) meat += g * g.transpose();
  const double clusters = static_cast<double>(score.size());
  if (clusters > 1.0) meat *= clusters / (clusters - 1.0);
  return h_inverse * meat * h_inverse;
}

}  // namespace

// The nearest projected landmark of its class for each detection, within the gate and
// unambiguous (the second nearest is outside the gate or twice as far). Frames whose head pose
// is missing within two video frames of the current offset are left out, so the solver's
// offset steps do not fall into a mocap dropout.
std::vector<Association> Associate(const std::vector<FrameData>& frames, const MountState& state,
                                   const MountProblem& problem, const MountCalibrationOptions& options,
                                   const Projector& projector, const Gate& gate) {
  std::vector<Association> associations;
  const double margin_s = 2.0 / problem.fps;
  const double sigma2 = options.pixel_sigma_px * options.pixel_sigma_px;
  std::vector<Eigen::Vector2d> pixel;
  std::vector<Eigen::Matrix2d> information;
  std::vector<char> visible;
  for (size_t f = 0; f < frames.size(); ++f) {
    const FrameData& frame = frames[f];
    const double t_mocap_s = frame.t_trial_s + state.time_offset_s;
    const std::optional<Rigid3d> world_from_head = problem.world_from_head->At(t_mocap_s);
    if (!world_from_head || !PoseAround(*problem.world_from_head, t_mocap_s, margin_s)) continue;
    const Rigid3d cam_from_world = (*world_from_head * state.BodyFromCamAt(frame.t_trial_s)).Inverse();
    const Eigen::Matrix3d cam_from_world_rotation = cam_from_world.rotation.toRotationMatrix();
    const size_t n = frame.landmark_in_world.size();
    pixel.resize(n);
    information.resize(n);
    visible.assign(n, 0);
    for (size_t j = 0; j < n; ++j) {
      const Eigen::Vector3d point_in_cam = cam_from_world * frame.landmark_in_world[j];
      // Not near the distortion's fold radius: the solver's steps must not push it beyond (an
      // invalid residual rejects the whole step), and the lens model is least trusted there.
      if (!(point_in_cam.z() > 0.0) ||
          point_in_cam.head<2>().squaredNorm() > kFoldMargin * projector.max_r2 * point_in_cam.z() * point_in_cam.z())
        continue;
      if (!projector.Project(point_in_cam, &pixel[j])) continue;
      // Only landmarks the camera can see: one far outside the image (a wide-angle lens without
      // distortion projects points 80 degrees off-axis) has a huge projected covariance that
      // would let any detection through a Mahalanobis gate.
      const Intrinsics& in = problem.intrinsics;
      if (pixel[j].x() < -kImageMargin * in.width_px || pixel[j].x() > (1.0 + kImageMargin) * in.width_px ||
          pixel[j].y() < -kImageMargin * in.height_px || pixel[j].y() > (1.0 + kImageMargin) * in.height_px)
        continue;
      visible[j] = 1;
      const Eigen::Matrix<double, 2, 3> jacobian =
          ImgFromCamJacobian(problem.intrinsics, point_in_cam) * cam_from_world_rotation;
      const Eigen::Matrix2d noise =
          sigma2 * Eigen::Matrix2d::Identity() + jacobian * frame.landmark_covariance_m2[j] * jacobian.transpose();
      information[j] = noise.inverse();
    }
    for (size_t i = 0; i < frame.pixel.size(); ++i) {
      double nearest = std::numeric_limits<double>::infinity(), second = nearest;
      int nearest_j = -1;
      for (int j : frame.candidates[i]) {
        if (!visible[j]) continue;
        const Eigen::Vector2d error = frame.pixel[i] - pixel[j];
        const double distance = gate.mahalanobis ? std::sqrt(error.dot(information[j] * error)) : error.norm();
        if (distance < nearest) {
          second = nearest;
          nearest = distance;
          nearest_j = j;
        } else if (distance < second) {
          second = distance;
        }
      }
      if (nearest_j < 0 || nearest >= gate.value) continue;
      if (second < gate.value && second < 2.0 * nearest) continue;  // ambiguous
      Association a;
      a.frame_index = static_cast<int>(f);
      a.observation = static_cast<int>(i);
      a.landmark = nearest_j;
      // W = L^T for S^-1 = L L^T, so |W r|^2 = r^T S^-1 r.
      a.sqrt_information = information[nearest_j].llt().matrixL().transpose();
      associations.push_back(a);
    }
  }
  return associations;
}

// The pixel residual (observed - projected) of an association at the state; nullopt where not
// visible or without pose.
std::optional<Eigen::Vector2d> PixelResidual(const FrameData& frame, const Association& a, const MountState& state,
                                             const MountProblem& problem, const Projector& projector) {
  const std::optional<Rigid3d> world_from_head = problem.world_from_head->At(frame.t_trial_s + state.time_offset_s);
  if (!world_from_head) return std::nullopt;
  const Rigid3d cam_from_world = (*world_from_head * state.BodyFromCamAt(frame.t_trial_s)).Inverse();
  Eigen::Vector2d pixel;
  if (!projector.Project(cam_from_world * frame.landmark_in_world[a.landmark], &pixel)) return std::nullopt;
  return Eigen::Vector2d(frame.pixel[a.observation] - pixel);
}

// One Ceres solve of the state over the associations; with `covariance`, also the 1-sigma of
// every knot and of the offset, scaled by the variance factor where above 1.
void Solve(const std::vector<FrameData>& frames, const std::vector<Association>& associations,
           const MountProblem& problem, const MountCalibrationOptions& options, int max_iterations,
           MountState* state, Covariances* covariance) {
  ceres::Problem ceres_problem;
  double* offset = &state->time_offset_s;
  ceres_problem.AddParameterBlock(offset, 1);
  ceres_problem.SetParameterLowerBound(offset, 0, problem.nominal_time_offset_s - options.time_offset_search_s);
  ceres_problem.SetParameterUpperBound(offset, 0, problem.nominal_time_offset_s + options.time_offset_search_s);
  for (size_t k = 0; k < state->size(); ++k) {
    ceres_problem.AddParameterBlock(state->delta_rad[k].data(), 3);
    ceres_problem.AddParameterBlock(state->translation_m[k].data(), 3);
  }

  // One residual block per frame (associations come in frame order). Each detection's cluster
  // for the covariance: its landmark's object within its knot interval (a drift knot sees an
  // object's bias only while it is in view).
  std::vector<int> cluster_of_pair;
  std::map<std::pair<int, size_t>, int> clusters;
  MountFrameData frame_data;
  frame_data.params = problem.intrinsics.Params();
  frame_data.max_r2 = problem.intrinsics.MaxRadiusSquared();
  frame_data.world_from_head = problem.world_from_head;
  frame_data.robust_scale = options.robust_loss_sigmas;
  for (size_t begin = 0; begin < associations.size();) {
    const int frame_index = associations[begin].frame_index;
    size_t end = begin;
    while (end < associations.size() && associations[end].frame_index == frame_index) ++end;
    const FrameData& frame = frames[frame_index];
    MountFrameData data = frame_data;
    data.t_trial_s = frame.t_trial_s;
    const size_t interval = state->Bracket(frame.t_trial_s).a;
    for (size_t i = begin; i < end; ++i) {
      const int object = frame.landmark_object.empty() ? 0 : frame.landmark_object[associations[i].landmark];
      cluster_of_pair.push_back(clusters.emplace(std::make_pair(object, interval), static_cast<int>(clusters.size())).first->second);
      data.observed_px.push_back(frame.pixel[associations[i].observation]);
      data.point_in_world.push_back(frame.landmark_in_world[associations[i].landmark]);
      data.sqrt_information.push_back(associations[i].sqrt_information);
    }
    begin = end;
    const KnotBracket k = state->Bracket(frame.t_trial_s);
    if (k.a == k.b) {
      ceres_problem.AddResidualBlock(ConstantMountCost::Create(std::move(data), state->reference[k.a]), nullptr,
                                     state->delta_rad[k.a].data(), state->translation_m[k.a].data(), offset);
    } else {
      ceres_problem.AddResidualBlock(
          DriftMountCost::Create(std::move(data), state->reference[k.a], state->reference[k.b], k.u), nullptr,
          state->delta_rad[k.a].data(), state->translation_m[k.a].data(), state->delta_rad[k.b].data(),
          state->translation_m[k.b].data(), offset);
    }
  }
  for (size_t k = 0; k < state->size(); ++k)
    ceres_problem.AddResidualBlock(
        MountTranslationPriorCost::Create(problem.nominal_head_from_cam.translation, options.max_translation_error_m),
        nullptr, state->translation_m[k].data());
  if (state->offset_prior_sigma_s > 0.0)
    ceres_problem.AddResidualBlock(
        MountOffsetPriorCost::Create(problem.nominal_time_offset_s, state->offset_prior_sigma_s), nullptr, offset);
  for (size_t k = 0; k + 1 < state->size(); ++k) {
    const double dt_min = (state->knot_t_s[k + 1] - state->knot_t_s[k]) / 60.0;
    ceres_problem.AddResidualBlock(
        MountRandomWalkCost::Create(state->reference[k], state->reference[k + 1], options.drift_rate_m_per_min * dt_min,
                                    options.drift_rate_deg_per_min * kDegToRad * dt_min),
        nullptr, state->delta_rad[k].data(), state->translation_m[k].data(), state->delta_rad[k + 1].data(),
        state->translation_m[k + 1].data());
  }

  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.num_threads = 1;
  solver_options.max_num_iterations = max_iterations;
  solver_options.function_tolerance = 1e-10;
  solver_options.parameter_tolerance = 1e-10;
  solver_options.logging_type = ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, &ceres_problem, &summary);
  MVTRACK_LOG_DEBUG("mount calibration solve: {}", summary.BriefReport());
  if (covariance == nullptr) return;

  // Variance factor of the whitened detections (unit when the noise model is right).
  double sum2 = 0.0;
  int count = 0;
  const Projector projector(problem.intrinsics);
  for (const Association& a : associations) {
    const std::optional<Eigen::Vector2d> r = PixelResidual(frames[a.frame_index], a, *state, problem, projector);
    if (!r) continue;
    sum2 += (a.sqrt_information * *r).squaredNorm();
    ++count;
  }
  const int num_parameters = static_cast<int>(6 * state->size() + 1);
  covariance->variance_factor = sum2 / std::max(1, 2 * count - num_parameters);
  const double scale = std::max(1.0, covariance->variance_factor);

  ceres::Covariance::Options covariance_options;
  covariance_options.algorithm_type = ceres::DENSE_SVD;
  covariance_options.num_threads = 1;
  std::vector<std::pair<const double*, const double*>> blocks = {{offset, offset}};
  for (size_t k = 0; k < state->size(); ++k) {
    blocks.emplace_back(state->delta_rad[k].data(), state->delta_rad[k].data());
    blocks.emplace_back(state->translation_m[k].data(), state->translation_m[k].data());
  }
  auto compute = [&](int null_space_rank) {
    covariance_options.null_space_rank = null_space_rank;
    auto c = std::make_unique<ceres::Covariance>(covariance_options);
    if (!c->Compute(blocks, &ceres_problem)) return std::unique_ptr<ceres::Covariance>();
    return c;
  };
  std::unique_ptr<ceres::Covariance> c = compute(0);
  if (!c) {
    covariance->rank_deficient = true;
    c = compute(-1);  // drop the unobservable directions rather than report nothing
  }
  covariance->rotation_sigma_rad.assign(state->size(), Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()));
  covariance->translation_sigma_m = covariance->rotation_sigma_rad;
  covariance->time_offset_sigma_s = std::numeric_limits<double>::infinity();
  if (!c) return;
  // The larger of the plain (scaled) and the cluster-robust variance of each parameter.
  std::vector<double*> blocks_in_order = {offset};
  for (size_t k = 0; k < state->size(); ++k) {
    blocks_in_order.push_back(state->delta_rad[k].data());
    blocks_in_order.push_back(state->translation_m[k].data());
  }
  const Eigen::MatrixXd robust = ClusterRobustCovariance(&ceres_problem, blocks_in_order, cluster_of_pair);
  const auto robust_variance = [&](int index) { return robust.size() > 0 ? std::max(0.0, robust(index, index)) : 0.0; };
  double offset_variance = 0.0;
  c->GetCovarianceBlock(offset, offset, &offset_variance);
  covariance->time_offset_sigma_s = std::sqrt(std::max(std::max(0.0, offset_variance) * scale, robust_variance(0)));
  for (size_t k = 0; k < state->size(); ++k) {
    Eigen::Matrix<double, 3, 3, Eigen::RowMajor> block;
    const int first = 1 + 6 * static_cast<int>(k);
    c->GetCovarianceBlock(state->delta_rad[k].data(), state->delta_rad[k].data(), block.data());
    for (int a = 0; a < 3; ++a)
      covariance->rotation_sigma_rad[k][a] = std::sqrt(std::max(std::max(0.0, block(a, a)) * scale, robust_variance(first + a)));
    c->GetCovarianceBlock(state->translation_m[k].data(), state->translation_m[k].data(), block.data());
    for (int a = 0; a < 3; ++a)
      covariance->translation_sigma_m[k][a] =
          std::sqrt(std::max(std::max(0.0, block(a, a)) * scale, robust_variance(first + 3 + a)));
  }
}

}  // namespace mvtrack::mount_internal
