#pragma once
// Conversions between `world_from_cam` and the pose conventions users bring:
// - TSD pan/tilt/roll (conventions.md §5): R = F·Ry(pan)·Rx(tilt)·Rz(roll), F = [[1,0,0],[0,0,1],[0,-1,0]],
//   camera centre (x, y, z). Exact both ways.
// - OpenCV rvec/tvec: Rodrigues vector and translation of cam_from_world.
// - 3x4 projection matrix P = K [R | t] (cam_from_world), by RQ decomposition.

#include <Eigen/Core>

#include "mvtrack/camera/models.h"
#include "mvtrack/camera/rigid3.h"

namespace mvtrack {

// TSD pose: centre in metres, angles in radians (conventions.md §5).
struct TsdPose {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
  double pan = 0.0;
  double tilt = 0.0;
  double roll = 0.0;

  template <typename V>
  void VisitFields(V& v) {
    v("x", x); v("y", y); v("z", z); v("pan", pan); v("tilt", tilt); v("roll", roll);
  }
};

// Right-handed elementary rotations of conventions.md §5.
Eigen::Matrix3d RotationX(double angle_rad);
Eigen::Matrix3d RotationY(double angle_rad);
Eigen::Matrix3d RotationZ(double angle_rad);
// F of conventions.md §5: maps the TSD "camera looks along world +y" frame onto camera axes.
Eigen::Matrix3d TsdBaseRotation();

Rigid3d WorldFromCamFromTsd(const TsdPose& pose);

// Angles with tilt in [-π/2, π/2] and pan, roll in (-π, π]. At tilt = ±π/2 pan and roll are
// one rotation (conventions.md §5); the whole rotation goes into pan and roll is 0. The rotation
// reconstructed from the result equals the input to ~1e-9.
TsdPose TsdFromWorldFromCam(const Rigid3d& world_from_cam);

// OpenCV's rvec (Rodrigues, radians) and tvec of cam_from_world.
struct OpenCvPose {
  Eigen::Vector3d rvec = Eigen::Vector3d::Zero();
  Eigen::Vector3d tvec = Eigen::Vector3d::Zero();
};
Rigid3d WorldFromCamFromOpenCv(const OpenCvPose& pose);
OpenCvPose OpenCvFromWorldFromCam(const Rigid3d& world_from_cam);

// P = K [R | t] with R, t of cam_from_world and K from fx, fy, cx, cy (distortion ignored).
Eigen::Matrix<double, 3, 4> ProjectionMatrix(const Intrinsics& intrinsics, const Rigid3d& world_from_cam);

struct DecomposedProjection {
  Intrinsics intrinsics;  // fx, fy, cx, cy from K; no distortion; image size left default
  double skew = 0.0;      // K(0,1), which the camera model does not represent
  Rigid3d world_from_cam;
};
// RQ decomposition of any non-zero multiple of P (the sign is fixed so that points in front
// of the camera have positive depth). Throws DataError for a rank-deficient P.
DecomposedProjection DecomposeProjectionMatrix(const Eigen::Matrix<double, 3, 4>& projection);

}  // namespace mvtrack
