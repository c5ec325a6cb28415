#pragma once
// A calibrated camera: name, intrinsics and pose. The one object the tracker, simulator,
// calibration report and plots use to go between world points, pixels and rays, so every
// stage uses the same distortion model (conventions.md §3, §10: the paper's code ignored k1, k2 in rays).

#include <optional>
#include <string>

#include <Eigen/Core>

#include "mvtrack/camera/models.h"
#include "mvtrack/camera/rigid3.h"

namespace mvtrack {

// A half-line in the world: origin (camera centre) plus unit direction.
struct Ray {
  Eigen::Vector3d origin_in_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction_in_world = Eigen::Vector3d::UnitZ();
};

class Camera {
 public:
  Camera() = default;
  Camera(std::string name, const Intrinsics& intrinsics, const Rigid3d& world_from_cam);

  const std::string& name() const { return name_; }
  const Intrinsics& intrinsics() const { return intrinsics_; }
  const Rigid3d& world_from_cam() const { return world_from_cam_; }
  const Rigid3d& cam_from_world() const { return cam_from_world_; }
  Eigen::Vector3d centre_in_world() const { return world_from_cam_.translation; }
  // r² limit of the distortion model (Intrinsics::MaxRadiusSquared), cached.
  double max_r2() const { return max_r2_; }

  void SetPose(const Rigid3d& world_from_cam);

  // Pixel of a world point, or nullopt when it is behind the camera or beyond the fold
  // radius. The pixel may lie outside the image; use InImage() to check.
  std::optional<Eigen::Vector2d> ProjectWorld(const Eigen::Vector3d& point_in_world) const;
  // Same, also writing d(pixel)/d(point_in_world) (analytic, 2x3).
  std::optional<Eigen::Vector2d> ProjectWorld(const Eigen::Vector3d& point_in_world,
                                              Eigen::Matrix<double, 2, 3>* d_pixel_d_point) const;
  // Depth of a world point along the optical axis (metres); negative when behind.
  double Depth(const Eigen::Vector3d& point_in_world) const;

  // The ray through a (distorted) pixel, or nullopt when the pixel cannot be undistorted
  // (beyond the fold radius).
  std::optional<Ray> RayFromPixel(const Eigen::Vector2d& pixel) const;

  bool InImage(const Eigen::Vector2d& pixel) const { return intrinsics_.InImage(pixel.x(), pixel.y()); }

 private:
  std::string name_;
  Intrinsics intrinsics_;
  std::array<double, Intrinsics::kNumParams> params_{};
  double max_r2_ = std::numeric_limits<double>::infinity();
  Rigid3d world_from_cam_;
  Rigid3d cam_from_world_;
  Eigen::Matrix3d cam_from_world_rotation_ = Eigen::Matrix3d::Identity();
};

}  // namespace mvtrack
