#include "mvtrack/calibration/calibrate.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <fmt/format.h>

#include "mvtrack/calibration/joint_solver.h"
#include "mvtrack/calibration/observations.h"
#include "mvtrack/calibration/pnp_initialization.h"
#include "mvtrack/camera/camera.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/logging.h"

namespace mvtrack {
namespace {

// Cap on each camera's candidate list before enumerating combinations (3⁶ = 729 for six cameras).
constexpr size_t kMaxCandidatesPerCamera = 3;
constexpr double kRadToDeg = 180.0 / M_PI;

struct ActiveCamera {
  CameraObservations observations;
  std::vector<PoseCandidate> candidates;  // best first, filtered for combinations
};

// Combinations of per-camera candidates ordered by their summed per-camera squared error
// (what the joint cost is with all offsets at zero), best first, at most `max_starts`.
std::vector<std::vector<int>> BestCombinations(const std::vector<ActiveCamera>& active, int max_starts) {
  std::vector<std::vector<int>> combos = {{}};
  for (const ActiveCamera& cam : active) {
    std::vector<std::vector<int>> next;
    for (const auto& combo : combos)
      for (size_t k = 0; k < cam.candidates.size(); ++k) {
        next.push_back(combo);
        next.back().push_back(static_cast<int>(k));
      }
    combos = std::move(next);
  }
  auto score = [&](const std::vector<int>& combo) {
    double s = 0.0;
    for (size_t i = 0; i < combo.size(); ++i) {
      const double rms = active[i].candidates[combo[i]].rms_px;
      s += rms * rms * static_cast<double>(active[i].observations.points.size());
    }
    return s;
  };
  std::stable_sort(combos.begin(), combos.end(),
                   [&](const auto& a, const auto& b) { return score(a) < score(b); });
  if (combos.size() > static_cast<size_t>(max_starts)) combos.resize(max_starts);
  return combos;
}

struct StartResult {
  JointSolution solution;
  std::vector<std::string> start_labels;  // per active camera
};

StartResult SolveFromPnp(const SceneConfig& scene, const std::vector<ActiveCamera>& active,
                         const std::vector<CameraObservations>& cameras, const CalibrationOptions& options,
                         int* num_starts) {
  StartResult best;
  best.solution.final_cost = std::numeric_limits<double>::infinity();
  for (const auto& combo : BestCombinations(active, options.max_joint_starts)) {
    std::vector<Rigid3d> start;
    std::vector<std::string> labels;
    for (size_t i = 0; i < combo.size(); ++i) {
      start.push_back(active[i].candidates[combo[i]].world_from_cam);
      labels.push_back(active[i].candidates[combo[i]].method);
    }
    JointSolution s = SolveJoint(scene, cameras, start, {}, options, false);
    ++*num_starts;
    if (s.usable && s.final_cost < best.solution.final_cost) {
      best.solution = std::move(s);
      best.start_labels = labels;
    }
  }
  return best;
}

StartResult SolveFromGuess(const SceneConfig& scene, const std::vector<ActiveCamera>& active,
                           const std::vector<CameraObservations>& cameras, const CalibrationOptions& options,
                           int* num_starts) {
  StartResult result;
  std::vector<Rigid3d> start;
  for (const ActiveCamera& cam : active) {
    const CameraConfig& config = scene.cameras[cam.observations.camera_index];
    if (config.initial_pose) {
      start.push_back(WorldFromCamFromTsd(*config.initial_pose));
      result.start_labels.push_back("guess");
    } else {
      // A camera without a guess starts from its best PnP candidate.
      start.push_back(cam.candidates.front().world_from_cam);
      result.start_labels.push_back(cam.candidates.front().method);
    }
  }
  result.solution = SolveJoint(scene, cameras, start, {}, options, false);
  ++*num_starts;
  return result;
}

void CompareSolutions(const JointSolution& a, const JointSolution& b, const CalibrationOptions& options,
                      StartComparison* comparison) {
  comparison->max_centre_difference_m = 0.0;
  comparison->max_rotation_difference_deg = 0.0;
  for (size_t i = 0; i < a.world_from_cam.size(); ++i) {
    comparison->max_centre_difference_m =
        std::max(comparison->max_centre_difference_m,
                 (a.world_from_cam[i].translation - b.world_from_cam[i].translation).norm());
    comparison->max_rotation_difference_deg =
        std::max(comparison->max_rotation_difference_deg,
                 a.world_from_cam[i].rotation.angularDistance(b.world_from_cam[i].rotation) * kRadToDeg);
  }
  comparison->same_optimum = comparison->max_centre_difference_m <= options.same_optimum_tolerance_m &&
                             comparison->max_rotation_difference_deg <= options.same_optimum_tolerance_deg;
}

// RMS pixel distance over every point of a joint solution (behind the camera: infinite).
double SolutionRms(const SceneConfig& scene, const std::vector<CameraObservations>& cameras,
                   const JointSolution& solution) {
  double sum_sq = 0.0;
  size_t n = 0;
  for (size_t i = 0; i < cameras.size(); ++i) {
    const Camera camera(cameras[i].camera, scene.cameras[cameras[i].camera_index].intrinsics,
                        solution.world_from_cam[i]);
    for (const LandmarkObservation& p : cameras[i].points) {
      Eigen::Vector3d point = p.nominal_point_in_world;
      point.head<2>() += solution.offsets_m[p.group_index];
      const auto pixel = camera.ProjectWorld(point);
      if (!pixel) return std::numeric_limits<double>::infinity();
      sum_sq += (p.pixel - *pixel).squaredNorm();
      ++n;
    }
  }
  return std::sqrt(sum_sq / static_cast<double>(std::max<size_t>(1, n)));
}

void FillResiduals(const SceneConfig& scene, const CameraObservations& obs, const JointSolution& solution,
                   size_t active_index, const CalibrationOptions& options, CameraCalibration* out,
                   std::vector<std::string>* warnings) {
  const Camera camera(obs.camera, scene.cameras[obs.camera_index].intrinsics, solution.world_from_cam[active_index]);
  double sum_sq = 0.0;
  out->max_px = 0.0;
  for (const LandmarkObservation& p : obs.points) {
    PointResidual r;
    r.group = p.group;
    r.point = p.point;
    r.line = p.line;
    r.observed_px = p.pixel;
    Eigen::Vector3d point = p.nominal_point_in_world;
    point.head<2>() += solution.offsets_m[p.group_index];
    r.reprojected_px = camera.ProjectWorld(point);
    r.residual_px = r.reprojected_px ? (p.pixel - *r.reprojected_px).norm() : std::numeric_limits<double>::infinity();
    r.outlier = r.residual_px > options.outlier_warning_px;
    if (r.outlier)
      warnings->push_back(fmt::format("camera '{}': {}.{}{} is {:.1f} px from its reprojection (warning above {} px): "
                                      "check the click",
                                      obs.camera, p.group, p.point, p.line > 0 ? fmt::format(" (line {})", p.line) : "",
                                      r.residual_px, options.outlier_warning_px));
    sum_sq += r.residual_px * r.residual_px;
    out->max_px = std::max(out->max_px, r.residual_px);
    out->points.push_back(r);
  }
  out->num_points = static_cast<int>(obs.points.size());
  out->rms_px = std::sqrt(sum_sq / static_cast<double>(std::max<size_t>(1, obs.points.size())));
}

}  // namespace

const CameraCalibration* CalibrationResult::Find(const std::string& camera) const {
  for (const auto& c : cameras)
    if (c.camera == camera) return &c;
  return nullptr;
}

int CalibrationResult::NumSolved() const {
  return static_cast<int>(std::count_if(cameras.begin(), cameras.end(), [](const auto& c) { return c.solved; }));
}

CameraPoses CalibrationResult::ToCameraPoses() const {
  CameraPoses poses;
  for (const auto& c : cameras)
    if (c.solved) poses.cameras.push_back({c.camera, c.tsd_pose});
  for (const auto& o : offsets) poses.offsets.push_back({o.group, o.offset_m.x(), o.offset_m.y()});
  return poses;
}

CalibrationResult CalibrateTrial(const SceneConfig& scene, const ImageAnnotations& annotations,
                                 const CalibrationOptions& options) {
  options.Check();
  CalibrationResult result;
  if (annotations.cameras.empty()) throw DataError("the image annotations hold no camera");
  const std::vector<CameraObservations> observations = CollectObservations(scene, annotations, &result.warnings);

  for (const CameraConfig& config : scene.cameras) {
    CameraCalibration c;
    c.camera = config.name;
    c.left_out_reason = config.moving ? "it moves: posed per frame from its mocap body and mount (mvtrack calibrate-mount)"
                                      : "no annotations";
    result.cameras.push_back(c);
  }
  std::vector<ActiveCamera> active;
  std::vector<std::string> reasons;
  for (const CameraObservations& obs : observations) {
    // A moving camera's clicks pose it in single frames (the mount calibration's), not here.
    if (scene.cameras[obs.camera_index].moving) continue;
    CameraCalibration& out = result.cameras[obs.camera_index];
    out.num_points = static_cast<int>(obs.points.size());
    std::string reason = DegeneracyReason(obs.points, options);
    ActiveCamera cam;
    if (reason.empty()) {
      cam.candidates = PnpCandidates(scene.cameras[obs.camera_index].intrinsics, obs.points, options);
      if (cam.candidates.empty()) reason = "no PnP solution puts all annotated points in front of the camera";
    }
    if (!reason.empty()) {
      out.left_out_reason = reason;
      result.warnings.push_back(fmt::format("camera '{}' left out: {}", obs.camera, reason));
      reasons.push_back(fmt::format("{}: {}", obs.camera, reason));
      continue;
    }
    const double limit = cam.candidates.front().rms_px * options.candidate_rms_ratio + 1.0;
    std::erase_if(cam.candidates, [&](const PoseCandidate& p) { return p.rms_px > limit; });
    if (cam.candidates.size() > kMaxCandidatesPerCamera) cam.candidates.resize(kMaxCandidatesPerCamera);
    cam.observations = obs;
    out.left_out_reason.clear();
    active.push_back(std::move(cam));
  }
  for (const auto& c : result.cameras)
    if (c.left_out_reason == "no annotations" && c.num_points == 0)
      result.warnings.push_back(fmt::format("camera '{}' left out: no annotations", c.camera));
  if (active.empty()) {
    std::string list;
    for (const auto& r : reasons) list += "; " + r;
    throw DataError(fmt::format("no camera can be calibrated{}", list));
  }
  std::vector<CameraObservations> cameras;
  for (const ActiveCamera& cam : active) cameras.push_back(cam.observations);

  StartResult primary = options.use_config_guess ? SolveFromGuess(scene, active, cameras, options, &result.num_joint_starts)
                                                 : SolveFromPnp(scene, active, cameras, options, &result.num_joint_starts);
  if (options.compare_starts) {
    StartResult other = options.use_config_guess ? SolveFromPnp(scene, active, cameras, options, &result.num_joint_starts)
                                                 : SolveFromGuess(scene, active, cameras, options, &result.num_joint_starts);
    StartComparison& cmp = result.comparison;
    cmp.done = true;
    cmp.other_start = options.use_config_guess ? "pnp" : "guess";
    cmp.other_converged = other.solution.converged;
    cmp.other_rms_px = other.solution.usable ? SolutionRms(scene, cameras, other.solution)
                                             : std::numeric_limits<double>::infinity();
    if (other.solution.usable && primary.solution.usable) CompareSolutions(primary.solution, other.solution, options, &cmp);
    // Keep the lower cost: a start that fell into a local minimum must not decide the result.
    if (other.solution.usable && (!primary.solution.usable ||
                                  other.solution.final_cost < primary.solution.final_cost * (1.0 - 1e-9))) {
      if (!cmp.same_optimum)
        result.warnings.push_back(fmt::format("the {} start reached a lower cost than the chosen start; its result is used",
                                              cmp.other_start));
      std::swap(primary, other);
    }
  }
  if (!primary.solution.usable) throw DataError("the joint calibration failed from every start");

  // Once more from the optimum, for the covariance.
  JointSolution final_solution = SolveJoint(scene, cameras, primary.solution.world_from_cam,
                                            primary.solution.offsets_m, options, options.compute_covariance);
  if (!final_solution.usable) final_solution = primary.solution;
  result.final_cost = final_solution.final_cost;
  result.num_iterations = primary.solution.iterations;

  double sum_sq = 0.0;
  for (size_t i = 0; i < active.size(); ++i) {
    const CameraObservations& obs = active[i].observations;
    CameraCalibration& out = result.cameras[obs.camera_index];
    out.solved = true;
    out.left_out_reason.clear();
    out.start = primary.start_labels[i];
    out.world_from_cam = final_solution.world_from_cam[i];
    out.tsd_pose = TsdFromWorldFromCam(out.world_from_cam);
    FillResiduals(scene, obs, final_solution, i, options, &out, &result.warnings);
    if (i < final_solution.centre_sigma_m.size()) {
      out.centre_sigma_m = final_solution.centre_sigma_m[i];
      if (final_solution.rotation_sigma_rad[i]) out.rotation_sigma_deg = *final_solution.rotation_sigma_rad[i] * kRadToDeg;
    }
    sum_sq += out.rms_px * out.rms_px * out.num_points;
    result.num_points += out.num_points;
    result.max_px = std::max(result.max_px, out.max_px);
  }
  result.rms_px = std::sqrt(sum_sq / std::max(1, result.num_points));
  for (size_t g = 0; g < scene.landmarks.size(); ++g) {
    if (!scene.landmarks[g].movable) continue;
    GroupOffsetResult o;
    o.group = scene.landmarks[g].name;
    o.offset_m = final_solution.offsets_m[g];
    if (g < final_solution.offset_sigma_m.size()) o.sigma_m = final_solution.offset_sigma_m[g];
    for (const auto& cam : cameras)
      for (const auto& p : cam.points) o.num_observations += (p.group_index == static_cast<int>(g));
    result.offsets.push_back(o);
  }
  result.accepted = result.rms_px <= options.max_rms_px;
  if (!result.accepted)
    result.rejection = fmt::format("RMS reprojection error {:.2f} px exceeds calibration.max_rms_px = {} px: "
                                   "check the annotations (see the per-point residuals)",
                                   result.rms_px, options.max_rms_px);
  return result;
}

}  // namespace mvtrack
