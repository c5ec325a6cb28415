#include "mvtrack/tracking/triangulation.h"

#include <cmath>
#include <limits>

#include <Eigen/Dense>

namespace mvtrack {
namespace {
constexpr double kParallelSin2 = 1e-12;
}

RayApproach ClosestApproach(const Ray& a, const Ray& b) {
  const Eigen::Vector3d& da = a.direction_in_world;
  const Eigen::Vector3d& db = b.direction_in_world;
  const Eigen::Vector3d w = a.origin_in_world - b.origin_in_world;
  const double c = da.dot(db);
  const double d = da.dot(w);
  const double e = db.dot(w);
  const double denom = 1.0 - c * c;
  RayApproach r;
  if (denom < kParallelSin2) {
    r.t_a = 0.0;
    r.t_b = e;
  } else {
    r.t_a = (c * e - d) / denom;
    r.t_b = (e - c * d) / denom;
  }
  const Eigen::Vector3d pa = a.origin_in_world + r.t_a * da;
  const Eigen::Vector3d pb = b.origin_in_world + r.t_b * db;
  r.distance_m = (pa - pb).norm();
  r.midpoint_in_world = 0.5 * (pa + pb);
  return r;
}

double RayAngle(const Ray& a, const Ray& b) {
  const double c = std::abs(a.direction_in_world.dot(b.direction_in_world));
  return std::acos(std::min(1.0, c));
}

double PointRayDistance(const Eigen::Vector3d& point_in_world, const Ray& ray) {
  const Eigen::Vector3d w = point_in_world - ray.origin_in_world;
  return (w - w.dot(ray.direction_in_world) * ray.direction_in_world).norm();
}

bool IntersectRays(const std::vector<Ray>& rays, Eigen::Vector3d* point_in_world) {
  // Sum over rays of (I - d dᵀ)(x - o) = 0.
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (const Ray& ray : rays) {
    const Eigen::Matrix3d p = Eigen::Matrix3d::Identity() - ray.direction_in_world * ray.direction_in_world.transpose();
    a += p;
    b += p * ray.origin_in_world;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(a);
  if (rays.size() < 2 || eig.eigenvalues()(0) < 1e-9 * std::max(1.0, eig.eigenvalues()(2))) return false;
  *point_in_world = a.ldlt().solve(b);
  return true;
}

namespace {

// The RMS reprojection error at `x`, in pixels or (in_sigmas) in each observation's gated noise.
double ReprojectionRms(const std::vector<Camera>& cameras, const std::vector<PixelObservation>& observations,
                       const Eigen::Vector3d& x, bool in_sigmas) {
  double sum = 0.0;
  for (const PixelObservation& obs : observations) {
    const auto pixel = cameras[obs.camera].ProjectWorld(x);
    if (!pixel || cameras[obs.camera].Depth(x) <= 0.0) return std::numeric_limits<double>::infinity();
    const double sigma_px = in_sigmas ? obs.GateSigmaPx() : 1.0;
    sum += (*pixel - obs.pixel).squaredNorm() / (sigma_px * sigma_px);
  }
  return std::sqrt(sum / std::max<size_t>(1, observations.size()));
}

}  // namespace

double ReprojectionRmsSigmas(const std::vector<Camera>& cameras, const std::vector<PixelObservation>& observations,
                             const Eigen::Vector3d& point_in_world) {
  return ReprojectionRms(cameras, observations, point_in_world, true);
}

double RefineByReprojection(const std::vector<Camera>& cameras, const std::vector<PixelObservation>& observations,
                            int iterations,
                            Eigen::Vector3d* point_in_world) {
  const auto rms = [&](const Eigen::Vector3d& x) { return ReprojectionRms(cameras, observations, x, false); };
  double current = rms(*point_in_world);
  for (int it = 0; it < iterations && std::isfinite(current); ++it) {
    Eigen::Matrix3d jtj = Eigen::Matrix3d::Zero();
    Eigen::Vector3d jtr = Eigen::Vector3d::Zero();
    for (const PixelObservation& obs : observations) {
      Eigen::Matrix<double, 2, 3> jac;
      const auto pixel = cameras[obs.camera].ProjectWorld(*point_in_world, &jac);
      if (!pixel) return std::numeric_limits<double>::infinity();
      const double w = 1.0 / (obs.sigma_px * obs.sigma_px);
      jtj += w * jac.transpose() * jac;
      jtr += w * jac.transpose() * (obs.pixel - *pixel);
    }
    const Eigen::Vector3d step = jtj.ldlt().solve(jtr);
    if (!step.allFinite()) break;
    const Eigen::Vector3d candidate = *point_in_world + step;
    const double next = rms(candidate);
    // Gauss-Newton from a good linear start converges in a few steps; stop if it does not.
    if (!(next <= current)) break;
    *point_in_world = candidate;
    const bool converged = current - next < 1e-6;
    current = next;
    if (converged) break;
  }
  return current;
}

}  // namespace mvtrack
