#include "mvtrack/calibration/intrinsics_refinement.h"

#include <algorithm>
#include <cmath>

#include <ceres/ceres.h>
#include <fmt/format.h>

#include "mvtrack/calibration/calibrate.h"
#include "mvtrack/calibration/cost_functions.h"
#include "mvtrack/calibration/observations.h"
#include "mvtrack/calibration/solver_setup.h"
#include "mvtrack/camera/camera.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/logging.h"

namespace mvtrack {
namespace {

constexpr int kNumIntrinsics = IntrinsicsLandmarkCost::kNumIntrinsics;
using IntrinsicsBlock = std::array<double, kNumIntrinsics>;  // [f, aspect, cx, cy, k1, k2]
// Above this many parameters the covariance uses sparse QR instead of a dense SVD.
constexpr int kMaxDenseCovarianceParameters = 400;

IntrinsicsBlock ToBlock(const Intrinsics& k) { return {k.fx, k.fy / k.fx, k.cx, k.cy, k.k1, k.k2}; }

Intrinsics FromBlock(const IntrinsicsBlock& b, Intrinsics base) {
  base.fx = b[0];
  base.fy = b[0] * b[1];
  base.cx = b[2];
  base.cy = b[3];
  base.k1 = b[4];
  base.k2 = b[5];
  return base;
}

// One trial's unknowns: the solved cameras' poses and every scene group's offset.
struct TrialState {
  std::string name;
  std::vector<CameraObservations> cameras;
  std::vector<Rigid3d> world_from_cam;
  std::vector<Eigen::Vector2d> offsets_m;  // per scene landmark group (0 for fixed groups)
  double rms_before_px = 0.0;
  int num_points = 0;
};

struct JointResult {
  bool usable = false;
  bool covariance_ok = true;
  std::vector<TrialState> trials;
  std::vector<IntrinsicsBlock> intrinsics;                      // per scene camera
  std::vector<std::optional<std::array<double, 6>>> sigma;      // per scene camera, free ones
};

// 1-sigma of [fx, fy, cx, cy, k1, k2] from the ambient covariance of a block (fy = f · aspect).
std::array<double, 6> SigmaFromCovariance(const Eigen::Matrix<double, 6, 6>& cov, const IntrinsicsBlock& b,
                                          double variance_scale) {
  Eigen::Matrix<double, 6, 6> j = Eigen::Matrix<double, 6, 6>::Identity();
  j(1, 0) = b[1];
  j(1, 1) = b[0];
  const Eigen::Matrix<double, 6, 6> c = j * cov * j.transpose() * variance_scale;
  std::array<double, 6> sigma;
  for (int i = 0; i < 6; ++i) sigma[i] = std::sqrt(std::max(0.0, c(i, i)));
  return sigma;
}

JointResult SolveJointIntrinsics(const SceneConfig& scene, const std::vector<TrialState>& start,
                                 const std::vector<bool>& free, const CalibrationOptions& options) {
  JointResult r;
  r.trials = start;
  for (const CameraConfig& c : scene.cameras) r.intrinsics.push_back(ToBlock(c.intrinsics));
  std::vector<Eigen::Vector4d> storage_q;
  std::vector<Eigen::Vector3d> storage_c;
  size_t total = 0;
  for (const TrialState& t : r.trials) total += t.cameras.size();
  storage_q.reserve(total);
  storage_c.reserve(total);
  ceres::Problem problem;
  int num_parameters = 0;
  for (TrialState& t : r.trials) {
    std::vector<bool> group_used(scene.landmarks.size(), false);
    for (size_t i = 0; i < t.cameras.size(); ++i) {
      storage_q.push_back(t.world_from_cam[i].rotation.normalized().coeffs());
      storage_c.push_back(t.world_from_cam[i].translation);
      double* q = storage_q.back().data();
      double* c = storage_c.back().data();
      const int cam = t.cameras[i].camera_index;
      for (const LandmarkObservation& obs : t.cameras[i].points) {
        group_used[obs.group_index] = true;
        problem.AddResidualBlock(
            IntrinsicsLandmarkCost::Create(scene.cameras[cam].intrinsics, obs.pixel, obs.nominal_point_in_world),
            MakeRobustLoss(options), q, c, t.offsets_m[obs.group_index].data(), r.intrinsics[cam].data());
      }
      problem.SetManifold(q, new ceres::EigenQuaternionManifold);
      num_parameters += 6;
    }
    for (size_t g = 0; g < scene.landmarks.size(); ++g) {
      if (!group_used[g]) continue;
      if (!scene.landmarks[g].movable) {
        problem.SetParameterBlockConstant(t.offsets_m[g].data());
        continue;
      }
      problem.AddResidualBlock(
          OffsetPriorCost::Create(scene.landmarks[g].offset_prior_sigma_m, options.annotation_sigma_px), nullptr,
          t.offsets_m[g].data());
      num_parameters += 2;
    }
  }
  const IntrinsicsRefinementOptions& ro = options.refine_intrinsics;
  std::vector<int> held_fixed;
  if (!ro.separate_focal_lengths) held_fixed.push_back(1);
  if (!ro.refine_principal_point) held_fixed.insert(held_fixed.end(), {2, 3});
  std::vector<std::pair<const double*, const double*>> pairs;
  for (size_t cam = 0; cam < scene.cameras.size(); ++cam) {
    double* block = r.intrinsics[cam].data();
    if (!problem.HasParameterBlock(block)) continue;
    if (!free[cam]) {
      problem.SetParameterBlockConstant(block);
      continue;
    }
    if (!held_fixed.empty()) problem.SetManifold(block, new ceres::SubsetManifold(kNumIntrinsics, held_fixed));
    pairs.emplace_back(block, block);
    num_parameters += kNumIntrinsics - static_cast<int>(held_fixed.size());
  }

  ceres::Solver::Summary summary;
  r.usable = SolveCalibrationProblem(CalibrationSolverOptions(options, ceres::SPARSE_NORMAL_CHOLESKY), &problem,
                                     &summary);
  if (!r.usable) return r;
  size_t k = 0;
  for (TrialState& t : r.trials)
    for (size_t i = 0; i < t.cameras.size(); ++i, ++k) {
      const Eigen::Vector4d& v = storage_q[k];
      t.world_from_cam[i] = Rigid3d(Eigen::Quaterniond(v(3), v(0), v(1), v(2)), storage_c[k]);
    }
  r.sigma.assign(scene.cameras.size(), std::nullopt);
  if (pairs.empty()) return r;
  ceres::Covariance::Options cov_options;
  cov_options.algorithm_type =
      num_parameters <= kMaxDenseCovarianceParameters ? ceres::DENSE_SVD : ceres::SPARSE_QR;
  ceres::Covariance covariance(cov_options);
  if (!covariance.Compute(pairs, &problem)) {
    r.covariance_ok = false;
    return r;
  }
  const double variance_scale = options.annotation_sigma_px * options.annotation_sigma_px;
  for (size_t cam = 0; cam < scene.cameras.size(); ++cam) {
    const double* block = r.intrinsics[cam].data();
    if (!free[cam] || !problem.HasParameterBlock(block)) continue;
    Eigen::Matrix<double, 6, 6, Eigen::RowMajor> cov;
    covariance.GetCovarianceBlock(block, block, cov.data());
    r.sigma[cam] = SigmaFromCovariance(cov, r.intrinsics[cam], variance_scale);
  }
  return r;
}

// Per-trial calibration with the config's intrinsics: the start of the joint problem.
std::optional<TrialState> StartTrial(const SceneConfig& scene, const TrialAnnotations& trial,
                                     const CalibrationOptions& options, std::vector<std::string>* warnings) {
  CalibrationOptions per_trial = options;
  per_trial.compare_starts = false;
  per_trial.compute_covariance = false;
  CalibrationResult calibrated;
  std::vector<CameraObservations> observations;
  try {
    calibrated = CalibrateTrial(scene, trial.annotations, per_trial);
    std::vector<std::string> ignored;  // the same warnings are in `calibrated`
    observations = CollectObservations(scene, trial.annotations, &ignored);
  } catch (const DataError& e) {
    throw DataError(fmt::format("trial {}: {}", trial.name, e.what()));
  }
  if (!calibrated.accepted) {
    warnings->push_back(fmt::format("trial {} left out: {}", trial.name, calibrated.rejection));
    return std::nullopt;
  }
  TrialState t;
  t.name = trial.name;
  for (CameraObservations& obs : observations) {
    const CameraCalibration& c = calibrated.cameras[obs.camera_index];
    if (!c.solved) continue;
    t.world_from_cam.push_back(c.world_from_cam);
    t.cameras.push_back(std::move(obs));
  }
  size_t next_offset = 0;
  for (const LandmarkGroup& g : scene.landmarks)
    t.offsets_m.push_back(g.movable ? calibrated.offsets[next_offset++].offset_m : Eigen::Vector2d::Zero());
  t.rms_before_px = calibrated.rms_px;
  t.num_points = calibrated.num_points;
  return t;
}

double TrialRms(const SceneConfig& scene, const TrialState& t, const std::vector<IntrinsicsBlock>& intrinsics) {
  double sum_sq = 0.0;
  int n = 0;
  for (size_t i = 0; i < t.cameras.size(); ++i) {
    const int cam = t.cameras[i].camera_index;
    const Camera camera(t.cameras[i].camera, FromBlock(intrinsics[cam], scene.cameras[cam].intrinsics),
                        t.world_from_cam[i]);
    for (const LandmarkObservation& p : t.cameras[i].points) {
      Eigen::Vector3d x = p.nominal_point_in_world;
      x.head<2>() += t.offsets_m[p.group_index];
      const auto pixel = camera.ProjectWorld(x);
      sum_sq += pixel ? (p.pixel - *pixel).squaredNorm() : std::numeric_limits<double>::infinity();
      ++n;
    }
  }
  return std::sqrt(sum_sq / std::max(1, n));
}

// Why a refined camera's values are not trusted, or "" when they are.
std::string UnobservableReason(const IntrinsicsBlock& b, const std::array<double, 6>& sigma,
                               const IntrinsicsRefinementOptions& ro) {
  const double focal_ratio = std::max(sigma[0] / b[0], sigma[1] / (b[0] * b[1]));
  if (focal_ratio > ro.max_focal_sigma_ratio)
    return fmt::format("f = {:.1f} ± {:.1f} px ({:.1f} % > max_focal_sigma_ratio {:.1f} %)", b[0], sigma[0],
                       100.0 * focal_ratio, 100.0 * ro.max_focal_sigma_ratio);
  if (std::max(sigma[4], sigma[5]) > ro.max_distortion_sigma)
    return fmt::format("k1 = {:.3f} ± {:.3f}, k2 = {:.3f} ± {:.3f} (above max_distortion_sigma {})", b[4], sigma[4],
                       b[5], sigma[5], ro.max_distortion_sigma);
  return "";
}

}  // namespace

int IntrinsicsRefinementResult::NumRefined() const {
  return static_cast<int>(std::count_if(cameras.begin(), cameras.end(), [](const auto& c) { return c.refined; }));
}

SceneConfig IntrinsicsRefinementResult::Apply(const SceneConfig& scene) const {
  SceneConfig out = scene;
  for (CameraConfig& c : out.cameras)
    for (const CameraIntrinsicsRefinement& r : cameras)
      if (r.refined && r.camera == c.name) c.intrinsics = r.after;
  return out;
}

IntrinsicsRefinementResult RefineIntrinsics(const SceneConfig& scene, const std::vector<TrialAnnotations>& trials,
                                            const CalibrationOptions& options) {
  options.Check();
  const IntrinsicsRefinementOptions& ro = options.refine_intrinsics;
  IntrinsicsRefinementResult result;
  std::vector<TrialState> start;
  for (const TrialAnnotations& trial : trials)
    if (auto t = StartTrial(scene, trial, options, &result.warnings)) start.push_back(std::move(*t));
  if (start.empty()) throw DataError(fmt::format("none of the {} trials could be calibrated", trials.size()));

  std::vector<bool> free(scene.cameras.size(), false);
  for (size_t cam = 0; cam < scene.cameras.size(); ++cam) {
    CameraIntrinsicsRefinement c;
    c.camera = scene.cameras[cam].name;
    c.before = c.after = scene.cameras[cam].intrinsics;
    for (const TrialState& t : start)
      for (const CameraObservations& obs : t.cameras)
        if (obs.camera_index == static_cast<int>(cam)) {
          ++c.num_trials;
          c.num_points += static_cast<int>(obs.points.size());
        }
    free[cam] = c.num_trials >= ro.min_trials && c.num_points >= ro.min_points;
    if (!free[cam])
      c.held_reason = fmt::format("solved in {} trials with {} points; refining needs at least {} trials and {} points "
                                  "(calibration.refine_intrinsics.min_trials, min_points)",
                                  c.num_trials, c.num_points, ro.min_trials, ro.min_points);
    result.cameras.push_back(c);
  }

  // Every camera with enough data is free in the joint solve, also one whose values turn out
  // too uncertain to write: held at wrong values it would bias the shared offsets and so the
  // other cameras.
  if (std::none_of(free.begin(), free.end(), [](bool f) { return f; })) {
    std::string reasons;
    for (const auto& c : result.cameras) reasons += fmt::format("; {}: {}", c.camera, c.held_reason);
    throw DataError(fmt::format("the intrinsics are not observable from these {} trials{}", start.size(), reasons));
  }
  ++result.num_rounds;
  const JointResult joint = SolveJointIntrinsics(scene, start, free, options);
  if (!joint.usable) throw DataError("the joint intrinsics solve failed (no usable solution)");
  if (!joint.covariance_ok) {
    std::string names;
    for (size_t cam = 0; cam < free.size(); ++cam)
      if (free[cam]) names += (names.empty() ? "" : ", ") + scene.cameras[cam].name;
    throw DataError(fmt::format("the intrinsics of {} are not observable from these {} trials: the joint covariance "
                                "is rank deficient (add trials, or points spread in depth)",
                                names, start.size()));
  }
  SceneConfig written = scene;
  for (size_t cam = 0; cam < free.size(); ++cam) {
    CameraIntrinsicsRefinement& c = result.cameras[cam];
    if (free[cam] && joint.sigma[cam]) {
      const std::string reason = UnobservableReason(joint.intrinsics[cam], *joint.sigma[cam], ro);
      if (reason.empty()) {
        c.refined = true;
        c.after = FromBlock(joint.intrinsics[cam], c.before);
        c.sigma = joint.sigma[cam];
        written.cameras[cam].intrinsics = c.after;
        continue;
      }
      c.held_reason = "not observable from these trials: " + reason;
    }
    result.warnings.push_back(fmt::format("camera '{}' keeps the config's intrinsics: {}", c.camera, c.held_reason));
  }
  if (result.NumRefined() == 0) {
    std::string reasons;
    for (const auto& c : result.cameras) reasons += fmt::format("; {}: {}", c.camera, c.held_reason);
    throw DataError(fmt::format("the intrinsics are not observable from these {} trials{}", start.size(), reasons));
  }
  // The RMS after is that of the intrinsics written: re-solve the poses with all of them fixed.
  JointResult fitted = joint;
  if (result.NumRefined() != static_cast<int>(std::count(free.begin(), free.end(), true))) {
    ++result.num_rounds;
    fitted = SolveJointIntrinsics(written, joint.trials, std::vector<bool>(free.size(), false), options);
    if (!fitted.usable) throw DataError("the joint solve with the refined intrinsics failed (no usable solution)");
  }
  double sum_before = 0.0, sum_after = 0.0;
  int n = 0;
  for (size_t i = 0; i < start.size(); ++i) {
    TrialRefinement t;
    t.name = start[i].name;
    t.num_cameras = static_cast<int>(start[i].cameras.size());
    t.num_points = start[i].num_points;
    t.rms_before_px = start[i].rms_before_px;
    t.rms_after_px = TrialRms(written, fitted.trials[i], fitted.intrinsics);
    sum_before += t.rms_before_px * t.rms_before_px * t.num_points;
    sum_after += t.rms_after_px * t.rms_after_px * t.num_points;
    n += t.num_points;
    result.trials.push_back(t);
  }
  result.rms_before_px = std::sqrt(sum_before / std::max(1, n));
  result.rms_after_px = std::sqrt(sum_after / std::max(1, n));
  MVTRACK_LOG_INFO("refine intrinsics: {} of {} cameras refined over {} trials, RMS {:.3f} → {:.3f} px",
                   result.NumRefined(), result.cameras.size(), result.trials.size(), result.rms_before_px,
                   result.rms_after_px);
  return result;
}

}  // namespace mvtrack
