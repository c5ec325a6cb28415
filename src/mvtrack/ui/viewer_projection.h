#pragma once
// Geometry of the viewer's overlays: a 3D track point and its covariance seen by a camera,
// as a pixel and an uncertainty ellipse (first-order propagation through the camera's
// projection Jacobian: Σ_px = J Σ_world Jᵀ).

#include <optional>

#include <Eigen/Core>

#include "mvtrack/camera/camera.h"

namespace mvtrack {

// An ellipse in pixels: centre, semi-axes (major ≥ minor) and the major axis' angle from the
// image x axis towards +y (radians, in (-π/2, π/2]).
struct PixelEllipse {
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();
  double semi_major_px = 0.0;
  double semi_minor_px = 0.0;
  double angle_rad = 0.0;
};

// The ellipse {x : (x-c)ᵀ Σ⁻¹ (x-c) = sigma_scale²} of a 2x2 covariance (px²). A covariance
// that is not positive semi-definite (numerically) has its negative eigenvalues clamped to 0.
PixelEllipse EllipseFromCovariance(const Eigen::Vector2d& centre_px, const Eigen::Matrix2d& covariance_px2,
                                   double sigma_scale);

// The pixel of `point_in_world` in `camera` with the sigma_scale ellipse of its 3x3
// covariance (m²), or nullopt when the point is behind the camera or beyond the fold radius.
std::optional<PixelEllipse> ProjectWithUncertainty(const Camera& camera, const Eigen::Vector3d& point_in_world,
                                                   const Eigen::Matrix3d& covariance_m2, double sigma_scale);

}  // namespace mvtrack
