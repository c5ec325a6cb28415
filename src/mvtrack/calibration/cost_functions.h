#pragma once
// Ceres cost functors of the joint pose calibration (style of Ceres'
// snavely_reprojection_error.h: small structs with a static Create()).
//
// Camera parameter blocks: `world_from_cam` rotation as an Eigen quaternion, memory order
// [x, y, z, w] (use ceres::EigenQuaternionManifold, non-singular everywhere, conventions.md §5), and the
// camera centre in the world (metres). A movable landmark group adds a block [dx, dy] (metres).

#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <ceres/autodiff_cost_function.h>

#include "mvtrack/camera/models.h"

namespace mvtrack {

// Pixel residual (observed − projected) of one known world point; `intrinsics` fixed.
// Returns false (Ceres rejects the step) when the point falls behind the camera or beyond the
// distortion fold radius.
template <typename T>
bool ProjectLandmark(const std::array<double, Intrinsics::kNumParams>& params, double max_r2,
                     const T* world_from_cam_q, const T* centre_in_world, const T* point_in_world,
                     T* pixel) {
  const Eigen::Map<const Eigen::Quaternion<T>> world_from_cam(world_from_cam_q);
  const Eigen::Matrix<T, 3, 1> point(point_in_world[0], point_in_world[1], point_in_world[2]);
  const Eigen::Matrix<T, 3, 1> centre(centre_in_world[0], centre_in_world[1], centre_in_world[2]);
  const Eigen::Matrix<T, 3, 1> point_in_cam = world_from_cam.conjugate() * (point - centre);
  T params_t[Intrinsics::kNumParams];
  for (int i = 0; i < Intrinsics::kNumParams; ++i) params_t[i] = T(params[i]);
  return ImgFromCam(params_t, point_in_cam.data(), pixel, max_r2);
}

// A landmark of a fixed group: residual = observed − ImgFromCam(R_wcᵀ (X − C)), pixels.
struct FixedLandmarkCost {
  FixedLandmarkCost(const Intrinsics& intrinsics, const Eigen::Vector2d& observed_px,
                    const Eigen::Vector3d& point_in_world)
      : params(intrinsics.Params()), max_r2(intrinsics.MaxRadiusSquared()), observed(observed_px),
        point(point_in_world) {}

  template <typename T>
  bool operator()(const T* world_from_cam_q, const T* centre_in_world, T* residual) const {
    const T point_t[3] = {T(point.x()), T(point.y()), T(point.z())};
    T pixel[2];
    if (!ProjectLandmark(params, max_r2, world_from_cam_q, centre_in_world, point_t, pixel)) return false;
    residual[0] = T(observed.x()) - pixel[0];
    residual[1] = T(observed.y()) - pixel[1];
    return true;
  }

  static ceres::CostFunction* Create(const Intrinsics& intrinsics, const Eigen::Vector2d& observed_px,
                                     const Eigen::Vector3d& point_in_world) {
    return new ceres::AutoDiffCostFunction<FixedLandmarkCost, 2, 4, 3>(
        new FixedLandmarkCost(intrinsics, observed_px, point_in_world));
  }

  std::array<double, Intrinsics::kNumParams> params;
  double max_r2;
  Eigen::Vector2d observed;
  Eigen::Vector3d point;
};

// A landmark of a movable group displaced by (dx, dy) in the world's x, y.
struct MovableLandmarkCost {
  MovableLandmarkCost(const Intrinsics& intrinsics, const Eigen::Vector2d& observed_px,
                      const Eigen::Vector3d& nominal_point_in_world)
      : params(intrinsics.Params()), max_r2(intrinsics.MaxRadiusSquared()), observed(observed_px),
        point(nominal_point_in_world) {}

  template <typename T>
  bool operator()(const T* world_from_cam_q, const T* centre_in_world, const T* offset_xy_m,
                  T* residual) const {
    const T point_t[3] = {T(point.x()) + offset_xy_m[0], T(point.y()) + offset_xy_m[1], T(point.z())};
    T pixel[2];
    if (!ProjectLandmark(params, max_r2, world_from_cam_q, centre_in_world, point_t, pixel)) return false;
    residual[0] = T(observed.x()) - pixel[0];
    residual[1] = T(observed.y()) - pixel[1];
    return true;
  }

  static ceres::CostFunction* Create(const Intrinsics& intrinsics, const Eigen::Vector2d& observed_px,
                                     const Eigen::Vector3d& nominal_point_in_world) {
    return new ceres::AutoDiffCostFunction<MovableLandmarkCost, 2, 4, 3, 2>(
        new MovableLandmarkCost(intrinsics, observed_px, nominal_point_in_world));
  }

  std::array<double, Intrinsics::kNumParams> params;
  double max_r2;
  Eigen::Vector2d observed;
  Eigen::Vector3d point;
};

// Gaussian prior on a group offset: residual = offset / sigma_m · scale_px, where scale_px
// (the annotation sigma) puts the prior on the same whitened scale as the pixel residuals.
struct OffsetPriorCost {
  OffsetPriorCost(double sigma_m, double scale_px) : weight(scale_px / sigma_m) {}

  template <typename T>
  bool operator()(const T* offset_xy_m, T* residual) const {
    residual[0] = T(weight) * offset_xy_m[0];
    residual[1] = T(weight) * offset_xy_m[1];
    return true;
  }

  static ceres::CostFunction* Create(double sigma_m, double scale_px) {
    return new ceres::AutoDiffCostFunction<OffsetPriorCost, 2, 2>(new OffsetPriorCost(sigma_m, scale_px));
  }

  double weight;
};

// A landmark seen by a camera whose intrinsics are unknowns too (intrinsics refinement over
// many trials). Intrinsics block [f, aspect, cx, cy, k1, k2] with fx = f, fy = f · aspect
// (hold `aspect` constant for one shared focal length); p1, p2, k3 fixed. The offset block
// [dx, dy] is held constant (zero) for a fixed landmark group.
struct IntrinsicsLandmarkCost {
  static constexpr int kNumIntrinsics = 6;

  IntrinsicsLandmarkCost(const Intrinsics& fixed, const Eigen::Vector2d& observed_px,
                         const Eigen::Vector3d& nominal_point_in_world)
      : p1(fixed.p1), p2(fixed.p2), k3(fixed.k3), max_r2(fixed.MaxRadiusSquared()), observed(observed_px),
        point(nominal_point_in_world) {}

  template <typename T>
  bool operator()(const T* world_from_cam_q, const T* centre_in_world, const T* offset_xy_m, const T* intrinsics,
                  T* residual) const {
    const Eigen::Map<const Eigen::Quaternion<T>> world_from_cam(world_from_cam_q);
    const Eigen::Matrix<T, 3, 1> x(T(point.x()) + offset_xy_m[0], T(point.y()) + offset_xy_m[1], T(point.z()));
    const Eigen::Matrix<T, 3, 1> centre(centre_in_world[0], centre_in_world[1], centre_in_world[2]);
    const Eigen::Matrix<T, 3, 1> point_in_cam = world_from_cam.conjugate() * (x - centre);
    const T params[Intrinsics::kNumParams] = {intrinsics[0], intrinsics[0] * intrinsics[1], intrinsics[2],
                                              intrinsics[3], intrinsics[4], intrinsics[5],
                                              T(p1), T(p2), T(k3)};
    T pixel[2];
    if (!ImgFromCam(params, point_in_cam.data(), pixel, max_r2)) return false;
    residual[0] = T(observed.x()) - pixel[0];
    residual[1] = T(observed.y()) - pixel[1];
    return true;
  }

  static ceres::CostFunction* Create(const Intrinsics& fixed, const Eigen::Vector2d& observed_px,
                                     const Eigen::Vector3d& nominal_point_in_world) {
    return new ceres::AutoDiffCostFunction<IntrinsicsLandmarkCost, 2, 4, 3, 2, kNumIntrinsics>(
        new IntrinsicsLandmarkCost(fixed, observed_px, nominal_point_in_world));
  }

  double p1, p2, k3, max_r2;
  Eigen::Vector2d observed;
  Eigen::Vector3d point;
};

}  // namespace mvtrack
