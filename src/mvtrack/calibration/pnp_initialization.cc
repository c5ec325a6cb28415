#include "mvtrack/calibration/pnp_initialization.h"

#include <algorithm>
#include <cmath>

#include <ceres/ceres.h>
#include <Eigen/SVD>
#include <opencv2/calib3d.hpp>

#include "mvtrack/calibration/cost_functions.h"
#include "mvtrack/calibration/solver_setup.h"
#include "mvtrack/camera/camera.h"
#include "mvtrack/camera/pose_conversions.h"
#include "mvtrack/util/logging.h"

namespace mvtrack {
namespace {

// Two candidates closer than this are the same solution.
constexpr double kDuplicateCentreM = 1e-3;
constexpr double kDuplicateAngleRad = 1e-3;
// Triples whose normal is shorter than this (m²) are treated as collinear.
constexpr double kMinTripleArea = 1e-6;

std::vector<Rigid3d> SolvePnpOpenCv(const std::vector<Eigen::Vector3d>& points_in_world,
                                    const std::vector<Eigen::Vector2d>& normalised, int method) {
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  for (size_t i = 0; i < points_in_world.size(); ++i) {
    object.emplace_back(points_in_world[i].x(), points_in_world[i].y(), points_in_world[i].z());
    image.emplace_back(normalised[i].x(), normalised[i].y());
  }
  std::vector<cv::Mat> rvecs, tvecs;
  std::vector<Rigid3d> result;
  try {
    cv::solvePnPGeneric(object, image, cv::Mat::eye(3, 3, CV_64F), cv::noArray(), rvecs, tvecs, false,
                        static_cast<cv::SolvePnPMethod>(method));
  } catch (const cv::Exception& e) {
    // Degenerate configurations make OpenCV assert; the other candidates may still work.
    MVTRACK_LOG_DEBUG("PnP method {} failed: {}", method, e.what());
    return result;
  }
  for (size_t i = 0; i < rvecs.size(); ++i) {
    OpenCvPose pose;
    for (int k = 0; k < 3; ++k) {
      pose.rvec(k) = rvecs[i].at<double>(k);
      pose.tvec(k) = tvecs[i].at<double>(k);
    }
    if (pose.rvec.allFinite() && pose.tvec.allFinite()) result.push_back(WorldFromCamFromOpenCv(pose));
  }
  return result;
}

// Per-camera LM from `start` with offsets at zero. Returns false when the start puts a point
// behind the camera or the solve fails.
bool RefineSingleCamera(const Intrinsics& intrinsics, const std::vector<LandmarkObservation>& points,
                        const CalibrationOptions& options, Rigid3d* world_from_cam, double* rms_px) {
  const Camera camera("", intrinsics, *world_from_cam);
  for (const auto& p : points)
    if (!camera.ProjectWorld(p.nominal_point_in_world)) return false;
  Eigen::Quaterniond q = world_from_cam->rotation.normalized();
  Eigen::Vector3d centre = world_from_cam->translation;
  ceres::Problem problem;
  for (const auto& p : points)
    problem.AddResidualBlock(FixedLandmarkCost::Create(intrinsics, p.pixel, p.nominal_point_in_world), nullptr,
                             q.coeffs().data(), centre.data());
  problem.SetManifold(q.coeffs().data(), new ceres::EigenQuaternionManifold);
  ceres::Solver::Summary summary;
  if (!SolveCalibrationProblem(CalibrationSolverOptions(options, ceres::DENSE_QR), &problem, &summary)) return false;
  *world_from_cam = Rigid3d(q, centre);
  *rms_px = std::sqrt(2.0 * summary.final_cost / static_cast<double>(points.size()));
  return true;
}

bool SamePose(const Rigid3d& a, const Rigid3d& b) {
  return (a.translation - b.translation).norm() < kDuplicateCentreM &&
         a.rotation.angularDistance(b.rotation) < kDuplicateAngleRad;
}

}  // namespace

std::vector<int> DominantPlaneInliers(const std::vector<Eigen::Vector3d>& points, double tolerance_m) {
  const int n = static_cast<int>(points.size());
  std::vector<int> best;
  double best_distance = 0.0;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      for (int k = j + 1; k < n; ++k) {
        const Eigen::Vector3d normal = (points[j] - points[i]).cross(points[k] - points[i]);
        if (normal.norm() < kMinTripleArea) continue;
        const Eigen::Vector3d unit = normal.normalized();
        std::vector<int> inliers;
        double total = 0.0;
        for (int m = 0; m < n; ++m) {
          const double d = std::abs(unit.dot(points[m] - points[i]));
          if (d <= tolerance_m) {
            inliers.push_back(m);
            total += d;
          }
        }
        if (inliers.size() > best.size() || (inliers.size() == best.size() && total < best_distance)) {
          best = inliers;
          best_distance = total;
        }
      }
  return best;
}

std::vector<PoseCandidate> PnpCandidates(const Intrinsics& intrinsics,
                                         const std::vector<LandmarkObservation>& points,
                                         const CalibrationOptions& options) {
  const double max_r2 = intrinsics.MaxRadiusSquared();
  std::vector<Eigen::Vector3d> world;
  std::vector<Eigen::Vector2d> normalised;
  std::vector<LandmarkObservation> usable;
  for (const auto& p : points) {
    const auto xy = CamFromImg(intrinsics, p.pixel, max_r2);
    if (!xy) continue;  // beyond the fold radius: cannot be undistorted
    world.push_back(p.nominal_point_in_world);
    normalised.push_back(*xy);
    usable.push_back(p);
  }
  std::vector<std::pair<Rigid3d, std::string>> raw;
  if (world.size() >= 4) {
    const std::vector<int> inliers = DominantPlaneInliers(world, options.coplanar_tolerance_m);
    if (inliers.size() >= 4) {
      // Project the inliers exactly onto their least-squares plane: IPPE assumes exact coplanarity.
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (int i : inliers) mean += world[i];
      mean /= static_cast<double>(inliers.size());
      Eigen::MatrixXd centred(inliers.size(), 3);
      for (size_t r = 0; r < inliers.size(); ++r) centred.row(r) = (world[inliers[r]] - mean).transpose();
      const Eigen::JacobiSVD<Eigen::MatrixXd> svd(centred, Eigen::ComputeFullV);
      const Eigen::Vector3d normal = svd.matrixV().col(2);
      std::vector<Eigen::Vector3d> plane_points;
      std::vector<Eigen::Vector2d> plane_pixels;
      for (int i : inliers) {
        plane_points.push_back(world[i] - normal * normal.dot(world[i] - mean));
        plane_pixels.push_back(normalised[i]);
      }
      for (const Rigid3d& pose : SolvePnpOpenCv(plane_points, plane_pixels, cv::SOLVEPNP_IPPE))
        raw.emplace_back(pose, "pnp-ippe");
    }
  }
  if (world.size() >= 3)
    for (const Rigid3d& pose : SolvePnpOpenCv(world, normalised, cv::SOLVEPNP_SQPNP))
      raw.emplace_back(pose, "pnp-sqpnp");

  std::vector<PoseCandidate> candidates;
  for (auto& [pose, method] : raw) {
    PoseCandidate c;
    c.world_from_cam = pose;
    c.method = method;
    if (!RefineSingleCamera(intrinsics, points, options, &c.world_from_cam, &c.rms_px)) continue;
    const bool duplicate = std::any_of(candidates.begin(), candidates.end(),
                                       [&](const PoseCandidate& o) { return SamePose(o.world_from_cam, c.world_from_cam); });
    if (!duplicate) candidates.push_back(c);
  }
  std::sort(candidates.begin(), candidates.end(),
            [](const PoseCandidate& a, const PoseCandidate& b) { return a.rms_px < b.rms_px; });
  return candidates;
}

}  // namespace mvtrack
