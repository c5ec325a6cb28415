#include "mvtrack/ui/viewer_projection.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace mvtrack {

PixelEllipse EllipseFromCovariance(const Eigen::Vector2d& centre_px, const Eigen::Matrix2d& covariance_px2,
                                   double sigma_scale) {
  // Symmetrised: the propagated covariance can be asymmetric by rounding.
  const Eigen::Matrix2d sym = 0.5 * (covariance_px2 + covariance_px2.transpose());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(sym);
  const Eigen::Vector2d values = eig.eigenvalues().cwiseMax(0.0);  // ascending
  const Eigen::Vector2d major = eig.eigenvectors().col(1);
  PixelEllipse e;
  e.centre_px = centre_px;
  e.semi_major_px = sigma_scale * std::sqrt(values(1));
  e.semi_minor_px = sigma_scale * std::sqrt(values(0));
  double angle = std::atan2(major.y(), major.x());
  if (angle <= -M_PI / 2) angle += M_PI;
  if (angle > M_PI / 2) angle -= M_PI;
  e.angle_rad = angle;
  return e;
}

std::optional<PixelEllipse> ProjectWithUncertainty(const Camera& camera, const Eigen::Vector3d& point_in_world,
                                                   const Eigen::Matrix3d& covariance_m2, double sigma_scale) {
  Eigen::Matrix<double, 2, 3> jacobian;
  const auto pixel = camera.ProjectWorld(point_in_world, &jacobian);
  if (!pixel) return std::nullopt;
  return EllipseFromCovariance(*pixel, jacobian * covariance_m2 * jacobian.transpose(), sigma_scale);
}

}  // namespace mvtrack
