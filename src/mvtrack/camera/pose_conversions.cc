#include "mvtrack/camera/pose_conversions.h"

#include <cmath>

#include <Eigen/LU>
#include <Eigen/QR>

#include "mvtrack/util/error.h"

namespace mvtrack {

Eigen::Matrix3d RotationX(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d r;
  r << 1, 0, 0, 0, c, -s, 0, s, c;
  return r;
}

Eigen::Matrix3d RotationY(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d r;
  r << c, 0, s, 0, 1, 0, -s, 0, c;
  return r;
}

Eigen::Matrix3d RotationZ(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d r;
  r << c, -s, 0, s, c, 0, 0, 0, 1;
  return r;
}

Eigen::Matrix3d TsdBaseRotation() {
  Eigen::Matrix3d f;
  f << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  return f;
}

Rigid3d WorldFromCamFromTsd(const TsdPose& pose) {
  const Eigen::Matrix3d r = TsdBaseRotation() * RotationY(pose.pan) * RotationX(pose.tilt) * RotationZ(pose.roll);
  return Rigid3d(r, Eigen::Vector3d(pose.x, pose.y, pose.z));
}

TsdPose TsdFromWorldFromCam(const Rigid3d& world_from_cam) {
  // M = Fᵀ R = Ry(pan) Rx(tilt) Rz(roll) =
  //   [ ca cc + sa sb sc, -ca sc + sa sb cc, sa cb ]
  //   [ cb sc,             cb cc,            -sb   ]
  //   [ -sa cc + ca sb sc, sa sc + ca sb cc, ca cb ]
  const Eigen::Matrix3d m = TsdBaseRotation().transpose() * world_from_cam.rotation.toRotationMatrix();
  TsdPose pose;
  pose.x = world_from_cam.translation.x();
  pose.y = world_from_cam.translation.y();
  pose.z = world_from_cam.translation.z();
  const double cos_tilt = std::hypot(m(0, 2), m(2, 2));
  pose.tilt = std::atan2(-m(1, 2), cos_tilt);
  if (cos_tilt > 1e-9) {
    pose.pan = std::atan2(m(0, 2), m(2, 2));
    pose.roll = std::atan2(m(1, 0), m(1, 1));
  } else if (m(1, 2) < 0) {  // tilt = +π/2: row 0 = [cos(pan-roll), sin(pan-roll), 0]
    pose.pan = std::atan2(m(0, 1), m(0, 0));
    pose.roll = 0.0;
  } else {  // tilt = -π/2: row 0 = [cos(pan+roll), -sin(pan+roll), 0]
    pose.pan = std::atan2(-m(0, 1), m(0, 0));
    pose.roll = 0.0;
  }
  return pose;
}

Rigid3d WorldFromCamFromOpenCv(const OpenCvPose& pose) {
  const double angle = pose.rvec.norm();
  const Eigen::Matrix3d r_cam_from_world =
      angle > 0 ? Eigen::AngleAxisd(angle, pose.rvec / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
  const Rigid3d cam_from_world(r_cam_from_world, pose.tvec);
  return cam_from_world.Inverse();
}

OpenCvPose OpenCvFromWorldFromCam(const Rigid3d& world_from_cam) {
  const Rigid3d cam_from_world = world_from_cam.Inverse();
  const Eigen::AngleAxisd aa(cam_from_world.rotation);
  OpenCvPose pose;
  pose.rvec = aa.axis() * aa.angle();
  pose.tvec = cam_from_world.translation;
  return pose;
}

Eigen::Matrix<double, 3, 4> ProjectionMatrix(const Intrinsics& in, const Rigid3d& world_from_cam) {
  Eigen::Matrix3d k;
  k << in.fx, 0, in.cx, 0, in.fy, in.cy, 0, 0, 1;
  return k * world_from_cam.Inverse().ToMatrix();
}

DecomposedProjection DecomposeProjectionMatrix(const Eigen::Matrix<double, 3, 4>& projection) {
  Eigen::Matrix<double, 3, 4> p = projection;
  Eigen::Matrix3d m = p.leftCols<3>();
  if (!p.allFinite() || std::abs(m.determinant()) <= 1e-12 * std::pow(m.norm(), 3))
    throw DataError("projection matrix: the left 3x3 block is singular or not finite");
  // Points in front must have positive depth, i.e. det(R) = +1 with positive K diagonal.
  if (m.determinant() < 0) {
    p = -p;
    m = -m;
  }
  // RQ via QR of the row-reversed transpose: M = (J Uᵀ J)(J Qᵀ) with J the reversal.
  Eigen::Matrix3d j = Eigen::Matrix3d::Zero();
  j(0, 2) = j(1, 1) = j(2, 0) = 1.0;
  const Eigen::HouseholderQR<Eigen::Matrix3d> qr((j * m).transpose());
  const Eigen::Matrix3d q = qr.householderQ();
  const Eigen::Matrix3d u = qr.matrixQR().triangularView<Eigen::Upper>();
  Eigen::Matrix3d k = j * u.transpose() * j;
  Eigen::Matrix3d r = j * q.transpose();
  const Eigen::Matrix3d signs = Eigen::Vector3d(k(0, 0) < 0 ? -1 : 1, k(1, 1) < 0 ? -1 : 1, k(2, 2) < 0 ? -1 : 1).asDiagonal();
  k = k * signs;
  r = signs * r;
  const Eigen::Vector3d t = k.inverse() * p.col(3);
  k /= k(2, 2);
  DecomposedProjection out;
  out.intrinsics.fx = k(0, 0);
  out.intrinsics.fy = k(1, 1);
  out.intrinsics.cx = k(0, 2);
  out.intrinsics.cy = k(1, 2);
  out.skew = k(0, 1);
  out.world_from_cam = Rigid3d(r, t).Inverse();
  return out;
}

}  // namespace mvtrack
