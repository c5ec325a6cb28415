#pragma once
// Ceres cost functors of the mount calibration (mount_calibration.h), in the style of
// cost_functions.h: small structs with a static Create().
//
// Parameter blocks:
//   a knot's rotation: a rotation vector delta (3, rad) around a fixed reference rotation,
//     head_from_cam rotation = exp(delta) * reference (delta in the head frame; re-centred
//     between solves, so delta stays small and its covariance is the rotation's, in rad^2);
//   a knot's translation: head_from_cam translation (3, m, head frame);
//   the clock offset t_mocap - t_trial (1, s).
// Quaternions inside are Ceres' (w, x, y, z), as PoseSeries::At writes them.

#include <array>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <ceres/autodiff_cost_function.h>
#include <ceres/rotation.h>

#include "mvtrack/camera/models.h"
#include "mvtrack/camera/pose_series.h"

namespace mvtrack {

// exp(delta) * reference as a (w, x, y, z) quaternion.
template <typename T>
void MountKnotRotation(const T* delta_rad, const Eigen::Quaterniond& reference, T* q_wxyz) {
  T q_delta[4];
  ceres::AngleAxisToQuaternion(delta_rad, q_delta);
  const T q_reference[4] = {T(reference.w()), T(reference.x()), T(reference.y()), T(reference.z())};
  ceres::QuaternionProduct(q_delta, q_reference, q_wxyz);
}

// slerp(qa, qb, u) = qa * exp(u * log(qa^-1 qb)) of unit (w, x, y, z) quaternions.
template <typename T>
void MountSlerp(const T* qa, const T* qb, double u, T* q) {
  const T qa_inverse[4] = {qa[0], -qa[1], -qa[2], -qa[3]};
  T relative[4];
  ceres::QuaternionProduct(qa_inverse, qb, relative);
  T angle_axis[3];
  ceres::QuaternionToAngleAxis(relative, angle_axis);
  for (T& x : angle_axis) x *= T(u);
  T partial[4];
  ceres::AngleAxisToQuaternion(angle_axis, partial);
  ceres::QuaternionProduct(qa, partial, q);
}

// The associated PoV detections of one video frame, as one residual block: the head pose and
// the camera pose are computed once per frame (the costly part under autodiff), and the robust
// loss is applied per detection inside the block (Ceres' LossFunction would act on the whole
// block): each whitened residual r is scaled to sqrt(rho(|r|^2) / |r|^2) r, so the block's cost
// is the sum of the detections' Cauchy costs rho(s) = a^2 log(1 + s / a^2).
struct MountFrameData {
  std::array<double, Intrinsics::kNumParams> params;
  double max_r2 = 0.0;
  const PoseSeries* world_from_head = nullptr;
  double t_trial_s = 0.0;
  double robust_scale = 3.0;  // a, in whitened units
  std::vector<Eigen::Vector2d> observed_px;
  std::vector<Eigen::Vector3d> point_in_world;
  // W with W^T W = S^-1 (S: pixel noise + projected landmark covariance): whitens a residual.
  std::vector<Eigen::Matrix2d> sqrt_information;

  int NumResiduals() const { return 2 * static_cast<int>(observed_px.size()); }

  // Robust whitened residuals of W (observed - ImgFromCam(cam_from_world * point)); false
  // (Ceres rejects the step) where the head has no pose at t_trial + offset or a point is not
  // visible.
  template <typename T>
  bool Residuals(const T* head_from_cam_q, const T* head_from_cam_t, const T* time_offset_s, T* residuals) const {
    T world_from_head_q[4], head_in_world[3];
    const T t_mocap_s = T(t_trial_s) + time_offset_s[0];
    if (!world_from_head->At(t_mocap_s, world_from_head_q, head_in_world)) return false;
    // cam_from_world = (world_from_head * head_from_cam)^-1: rotation R_cw = R_hc^T R_wh^T,
    // point_in_cam = R_cw (X - head_in_world) - R_hc^T t_hc.
    const T cam_from_head_q[4] = {head_from_cam_q[0], -head_from_cam_q[1], -head_from_cam_q[2], -head_from_cam_q[3]};
    const T head_from_world_q[4] = {world_from_head_q[0], -world_from_head_q[1], -world_from_head_q[2],
                                    -world_from_head_q[3]};
    T cam_from_world_q[4];
    ceres::QuaternionProduct(cam_from_head_q, head_from_world_q, cam_from_world_q);
    T rotation[9];  // row-major
    ceres::QuaternionToRotation(cam_from_world_q, rotation);
    T mount_offset[3];
    ceres::UnitQuaternionRotatePoint(cam_from_head_q, head_from_cam_t, mount_offset);
    T params_t[Intrinsics::kNumParams];
    for (int i = 0; i < Intrinsics::kNumParams; ++i) params_t[i] = T(params[i]);
    const double a2 = robust_scale * robust_scale;
    for (size_t i = 0; i < observed_px.size(); ++i) {
      const Eigen::Vector3d& x = point_in_world[i];
      const T d[3] = {T(x.x()) - head_in_world[0], T(x.y()) - head_in_world[1], T(x.z()) - head_in_world[2]};
      T point_in_cam[3];
      for (int r = 0; r < 3; ++r)
        point_in_cam[r] = rotation[3 * r] * d[0] + rotation[3 * r + 1] * d[1] + rotation[3 * r + 2] * d[2] - mount_offset[r];
      T pixel[2];
      if (!ImgFromCam(params_t, point_in_cam, pixel, max_r2)) return false;
      const T error[2] = {T(observed_px[i].x()) - pixel[0], T(observed_px[i].y()) - pixel[1]};
      const Eigen::Matrix2d& w = sqrt_information[i];
      T white[2] = {T(w(0, 0)) * error[0] + T(w(0, 1)) * error[1], T(w(1, 0)) * error[0] + T(w(1, 1)) * error[1]};
      const T s = white[0] * white[0] + white[1] * white[1];
      if (s > T(1e-12)) {
        using std::log;
        using std::sqrt;
        const T scale = sqrt(T(a2) * log(T(1) + s / T(a2)) / s);
        white[0] *= scale;
        white[1] *= scale;
      }
      residuals[2 * i] = white[0];
      residuals[2 * i + 1] = white[1];
    }
    return true;
  }
};

// A frame's detections under a constant mount (one knot).
struct ConstantMountCost {
  ConstantMountCost(MountFrameData frame_data, const Eigen::Quaterniond& reference_rotation)
      : data(std::move(frame_data)), reference(reference_rotation) {}

  template <typename T>
  bool operator()(const T* delta_rad, const T* translation_m, const T* time_offset_s, T* residuals) const {
    T q[4];
    MountKnotRotation(delta_rad, reference, q);
    return data.Residuals(q, translation_m, time_offset_s, residuals);
  }

  static ceres::CostFunction* Create(MountFrameData frame_data, const Eigen::Quaterniond& reference_rotation) {
    const int num_residuals = frame_data.NumResiduals();
    return new ceres::AutoDiffCostFunction<ConstantMountCost, ceres::DYNAMIC, 3, 3, 1>(
        new ConstantMountCost(std::move(frame_data), reference_rotation), num_residuals);
  }

  MountFrameData data;
  Eigen::Quaterniond reference;
};

// A frame's detections between drift knots a and b, at interpolation weight u (0 at a, 1 at b).
struct DriftMountCost {
  DriftMountCost(MountFrameData frame_data, const Eigen::Quaterniond& reference_rotation_a,
                 const Eigen::Quaterniond& reference_rotation_b, double weight_b)
      : data(std::move(frame_data)), reference_a(reference_rotation_a), reference_b(reference_rotation_b), u(weight_b) {}

  template <typename T>
  bool operator()(const T* delta_a, const T* translation_a, const T* delta_b, const T* translation_b,
                  const T* time_offset_s, T* residuals) const {
    T qa[4], qb[4], q[4];
    MountKnotRotation(delta_a, reference_a, qa);
    MountKnotRotation(delta_b, reference_b, qb);
    MountSlerp(qa, qb, u, q);
    const T translation[3] = {(T(1) - T(u)) * translation_a[0] + T(u) * translation_b[0],
                              (T(1) - T(u)) * translation_a[1] + T(u) * translation_b[1],
                              (T(1) - T(u)) * translation_a[2] + T(u) * translation_b[2]};
    return data.Residuals(q, translation, time_offset_s, residuals);
  }

  static ceres::CostFunction* Create(MountFrameData frame_data, const Eigen::Quaterniond& reference_rotation_a,
                                     const Eigen::Quaterniond& reference_rotation_b, double weight_b) {
    const int num_residuals = frame_data.NumResiduals();
    return new ceres::AutoDiffCostFunction<DriftMountCost, ceres::DYNAMIC, 3, 3, 3, 3, 1>(
        new DriftMountCost(std::move(frame_data), reference_rotation_a, reference_rotation_b, weight_b), num_residuals);
  }

  MountFrameData data;
  Eigen::Quaterniond reference_a, reference_b;
  double u;
};

// Random walk of the mount between consecutive knots a and b: residual = (t_b - t_a) / sigma_m
// and rotvec(R_b R_a^T) / sigma_rad, per axis (head frame).
struct MountRandomWalkCost {
  MountRandomWalkCost(const Eigen::Quaterniond& reference_rotation_a, const Eigen::Quaterniond& reference_rotation_b,
                      double step_sigma_m, double step_sigma_rad)
      : reference_a(reference_rotation_a), reference_b(reference_rotation_b), sigma_m(step_sigma_m),
        sigma_rad(step_sigma_rad) {}

  template <typename T>
  bool operator()(const T* delta_a, const T* translation_a, const T* delta_b, const T* translation_b,
                  T* residual) const {
    T qa[4], qb[4];
    MountKnotRotation(delta_a, reference_a, qa);
    MountKnotRotation(delta_b, reference_b, qb);
    const T qa_inverse[4] = {qa[0], -qa[1], -qa[2], -qa[3]};
    T relative[4];
    ceres::QuaternionProduct(qb, qa_inverse, relative);
    T angle_axis[3];
    ceres::QuaternionToAngleAxis(relative, angle_axis);
    for (int a = 0; a < 3; ++a) {
      residual[a] = (translation_b[a] - translation_a[a]) / T(sigma_m);
      residual[3 + a] = angle_axis[a] / T(sigma_rad);
    }
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Quaterniond& reference_a, const Eigen::Quaterniond& reference_b,
                                     double sigma_m, double sigma_rad) {
    return new ceres::AutoDiffCostFunction<MountRandomWalkCost, 6, 3, 3, 3, 3>(
        new MountRandomWalkCost(reference_a, reference_b, sigma_m, sigma_rad));
  }

  Eigen::Quaterniond reference_a, reference_b;
  double sigma_m, sigma_rad;
};

// Weak prior of a knot's translation around the nominal mount: residual = (t - nominal) /
// sigma_m, with sigma_m how far the nominal may be off. It only matters for a direction that
// the data leave unobserved.
struct MountTranslationPriorCost {
  MountTranslationPriorCost(const Eigen::Vector3d& nominal_m, double prior_sigma_m)
      : nominal(nominal_m), sigma_m(prior_sigma_m) {}

  template <typename T>
  bool operator()(const T* translation_m, T* residual) const {
    for (int a = 0; a < 3; ++a) residual[a] = (translation_m[a] - T(nominal[a])) / T(sigma_m);
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Vector3d& nominal_m, double sigma_m) {
    return new ceres::AutoDiffCostFunction<MountTranslationPriorCost, 3, 3>(
        new MountTranslationPriorCost(nominal_m, sigma_m));
  }

  Eigen::Vector3d nominal;
  double sigma_m;
};

// Prior of the clock offset around the nominal: residual = (offset - nominal) / sigma_s. Used
// when only clicked frames constrain the mount: one clicked frame cannot tell the offset from
// the mount, and without the prior that direction would be free.
struct MountOffsetPriorCost {
  MountOffsetPriorCost(double nominal_s, double prior_sigma_s) : nominal(nominal_s), sigma_s(prior_sigma_s) {}

  template <typename T>
  bool operator()(const T* offset_s, T* residual) const {
    residual[0] = (offset_s[0] - T(nominal)) / T(sigma_s);
    return true;
  }

  static ceres::CostFunction* Create(double nominal_s, double sigma_s) {
    return new ceres::AutoDiffCostFunction<MountOffsetPriorCost, 1, 1>(new MountOffsetPriorCost(nominal_s, sigma_s));
  }

  double nominal;
  double sigma_s;
};

}  // namespace mvtrack
