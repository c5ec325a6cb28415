#include "mvtrack/camera/camera.h"

namespace mvtrack {

Camera::Camera(std::string name, const Intrinsics& intrinsics, const Rigid3d& world_from_cam)
    : name_(std::move(name)),
      intrinsics_(intrinsics),
      params_(intrinsics.Params()),
      max_r2_(intrinsics.MaxRadiusSquared()) {
  SetPose(world_from_cam);
}

void Camera::SetPose(const Rigid3d& world_from_cam) {
  world_from_cam_ = world_from_cam;
  cam_from_world_ = world_from_cam.Inverse();
  cam_from_world_rotation_ = cam_from_world_.rotation.toRotationMatrix();
}

std::optional<Eigen::Vector2d> Camera::ProjectWorld(const Eigen::Vector3d& point_in_world) const {
  const Eigen::Vector3d p = cam_from_world_rotation_ * point_in_world + cam_from_world_.translation;
  Eigen::Vector2d pixel;
  if (!ImgFromCam(params_.data(), p.data(), pixel.data(), max_r2_)) return std::nullopt;
  return pixel;
}

std::optional<Eigen::Vector2d> Camera::ProjectWorld(const Eigen::Vector3d& point_in_world,
                                                    Eigen::Matrix<double, 2, 3>* d_pixel_d_point) const {
  const Eigen::Vector3d p = cam_from_world_rotation_ * point_in_world + cam_from_world_.translation;
  Eigen::Vector2d pixel;
  if (!ImgFromCam(params_.data(), p.data(), pixel.data(), max_r2_)) return std::nullopt;
  if (d_pixel_d_point) *d_pixel_d_point = ImgFromCamJacobian(intrinsics_, p) * cam_from_world_rotation_;
  return pixel;
}

double Camera::Depth(const Eigen::Vector3d& point_in_world) const {
  return cam_from_world_rotation_.row(2).dot(point_in_world) + cam_from_world_.translation.z();
}

std::optional<Ray> Camera::RayFromPixel(const Eigen::Vector2d& pixel) const {
  const auto xy = CamFromImg(intrinsics_, pixel, max_r2_);
  if (!xy) return std::nullopt;
  Ray ray;
  ray.origin_in_world = world_from_cam_.translation;
  ray.direction_in_world = (world_from_cam_.rotation * Eigen::Vector3d(xy->x(), xy->y(), 1.0)).normalized();
  return ray;
}

}  // namespace mvtrack
