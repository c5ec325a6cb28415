#pragma once
// Internals of the mount calibration (mount_calibration.h) shared by mount_calibration.cc
// (data, stages), mount_calibration_search.cc (grid search) and mount_calibration_refine.cc
// (association, Ceres solves, covariance).

#include <algorithm>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "mvtrack/calibration/mount_calibration.h"

namespace mvtrack::mount_internal {

// One video frame's detections and landmarks.
struct FrameData {
  int frame = 0;
  double t_trial_s = 0.0;
  std::vector<Eigen::Vector2d> pixel;  // observations
  std::vector<int> observation_class;
  std::vector<Eigen::Vector3d> landmark_in_world;
  std::vector<Eigen::Matrix3d> landmark_covariance_m2;
  std::vector<int> landmark_class;
  std::vector<int> landmark_object;  // MountLandmark::object_id: the error a landmark shares over frames
  // Per observation: the landmarks of its class (the association candidates).
  std::vector<std::vector<int>> candidates;
};

// The projection shared by the search and the association.
struct Projector {
  explicit Projector(const Intrinsics& intrinsics)
      : params(intrinsics.Params()), max_r2(intrinsics.MaxRadiusSquared()), focal_px(0.5 * (intrinsics.fx + intrinsics.fy)) {}
  bool Project(const Eigen::Vector3d& point_in_cam, Eigen::Vector2d* pixel) const;

  std::array<double, Intrinsics::kNumParams> params;
  double max_r2;
  double focal_px;
};

// Whether the head has a pose all over [t - margin, t + margin] (checked every margin / 4, finer
// than the shortest dropout PoseSeries does not bridge): the solver moves the offset within
// that margin, and a pose that exists at t alone (a lone valid sample between dropouts) would
// make every step fail to evaluate and stall the solve.
inline bool PoseAround(const PoseSeries& series, double t_s, double margin_s) {
  for (int k = -4; k <= 4; ++k)
    if (!series.At(t_s + 0.25 * k * margin_s)) return false;
  return true;
}

// The grid search's answer: the mount's rotation (translation stays nominal) and the clock offset.
struct SearchResult {
  Eigen::Quaterniond head_from_cam_rotation = Eigen::Quaterniond::Identity();
  double time_offset_s = 0.0;
  // Truncation radius of the final score: the accuracy the search claims [px].
  double truncation_px = 0.0;
};

// The knots a, b around t and the weight u of b (clamped at the ends).
struct KnotBracket {
  size_t a = 0, b = 0;
  double u = 0.0;
};

template <typename GetT>
KnotBracket BracketKnots(size_t num_knots, GetT knot_t, double t_s) {
  if (num_knots <= 1 || t_s <= knot_t(0)) return {0, 0, 0.0};
  if (t_s >= knot_t(num_knots - 1)) return {num_knots - 1, num_knots - 1, 0.0};
  size_t a = 0;
  while (a + 2 < num_knots && knot_t(a + 1) <= t_s) ++a;
  const double u = (t_s - knot_t(a)) / (knot_t(a + 1) - knot_t(a));
  return {a, a + 1, std::clamp(u, 0.0, 1.0)};
}

inline Rigid3d InterpolateRigid(const Rigid3d& a, const Rigid3d& b, double u) {
  return Rigid3d(a.rotation.slerp(u, b.rotation), (1.0 - u) * a.translation + u * b.translation);
}

// The unknowns as Ceres parameter blocks (stable addresses: sized once per stage).
struct MountState {
  std::vector<double> knot_t_s;
  std::vector<Eigen::Quaterniond> reference;  // head_from_cam rotation = exp(delta) * reference
  std::vector<Eigen::Vector3d> delta_rad;
  std::vector<Eigen::Vector3d> translation_m;
  double time_offset_s = 0.0;
  // > 0: a prior N(nominal, sigma^2) on the offset (clicked frames only, see mount_calibration.h).
  double offset_prior_sigma_s = 0.0;

  size_t size() const { return knot_t_s.size(); }
  Eigen::Quaterniond Rotation(size_t k) const {
    const double angle = delta_rad[k].norm();
    if (angle < 1e-15) return reference[k];
    return (Eigen::Quaterniond(Eigen::AngleAxisd(angle, delta_rad[k] / angle)) * reference[k]).normalized();
  }
  Rigid3d Knot(size_t k) const { return Rigid3d(Rotation(k), translation_m[k]); }
  KnotBracket Bracket(double t_s) const {
    return BracketKnots(size(), [&](size_t i) { return knot_t_s[i]; }, t_s);
  }
  Rigid3d BodyFromCamAt(double t_s) const {
    const KnotBracket k = Bracket(t_s);
    return InterpolateRigid(Knot(k.a), Knot(k.b), k.u);
  }
  // Folds delta into the reference, so the next solve linearises around the estimate.
  void Recentre() {
    for (size_t k = 0; k < size(); ++k) {
      reference[k] = Rotation(k);
      delta_rad[k].setZero();
    }
  }
};

// Detection `observation` of frames[frame_index] paired with its landmark, and the whitening of
// its residual (fixed during a solve).
struct Association {
  int frame_index = 0;
  int observation = 0;
  int landmark = 0;
  Eigen::Matrix2d sqrt_information = Eigen::Matrix2d::Identity();
};

// The association gate: Euclidean in pixels (early, while the mount is still off), or the
// Mahalanobis distance under the residual's noise (final).
struct Gate {
  bool mahalanobis = false;
  double value = 0.0;
};

// 1-sigma per knot (head frame, per axis) and of the offset, after the variance-factor scaling.
struct Covariances {
  std::vector<Eigen::Vector3d> rotation_sigma_rad, translation_sigma_m;
  double time_offset_sigma_s = 0.0;
  double variance_factor = 1.0;
  bool rank_deficient = false;
};

// The nearest projected landmark of its class for each detection of `frames`, within the gate
// and unambiguous; in frame order.
std::vector<Association> Associate(const std::vector<FrameData>& frames, const MountState& state,
                                   const MountProblem& problem, const MountCalibrationOptions& options,
                                   const Projector& projector, const Gate& gate);

// The pixel residual (observed - projected) of an association at the state; nullopt where not
// visible or without pose.
std::optional<Eigen::Vector2d> PixelResidual(const FrameData& frame, const Association& a, const MountState& state,
                                             const MountProblem& problem, const Projector& projector);

// One Ceres solve of the state over the associations (at most `max_iterations`); with
// `covariance`, also the 1-sigma of every knot and of the offset, scaled by the variance factor
// where above 1.
void Solve(const std::vector<FrameData>& frames, const std::vector<Association>& associations,
           const MountProblem& problem, const MountCalibrationOptions& options, int max_iterations,
           MountState* state, Covariances* covariance);

// Steps 1 and 2 of mount_calibration.h. `search_frames` for the rotation grid, `offset_frames`
// (more) for the one-frame offset grid. Throws DataError when the best offset is at the edge
// of the window.
SearchResult SearchMount(const std::vector<FrameData>& search_frames, const std::vector<FrameData>& offset_frames,
                         const MountProblem& problem, const MountCalibrationOptions& options,
                         std::vector<std::string>* notes);

// The clicked frames (MountProblem::clicks) as FrameData, one per frame: each click an
// observation with its own world point as the only candidate, no landmark covariance, and one
// covariance cluster per frame (its clicks share that frame's head-pose error).
std::vector<FrameData> BuildClickFrames(const MountProblem& problem);

// Every click of `frames` (association frame indices from `first_index` on) whose frame has a
// head pose all over +-2 video frames of the state's offset, whitened by click_sigma_px.
std::vector<Association> ClickAssociations(const std::vector<FrameData>& frames, size_t first_index,
                                           const MountState& state, const MountProblem& problem,
                                           const MountCalibrationOptions& options);

// The start from the clicks alone (mount_calibration.h, "Clicks"): a constant mount and an
// offset; nullopt when no frame has 4 clicks that PnP can solve. Appends a note.
std::optional<MountState> StartFromClicks(const std::vector<FrameData>& click_frames, const MountProblem& problem,
                                          const MountCalibrationOptions& options, std::vector<std::string>* notes);

// The DataError of an offset at the edge of the search window.
[[noreturn]] void ThrowOffsetAtEdge(double best_offset_s, const MountProblem& problem,
                                    const MountCalibrationOptions& options);

}  // namespace mvtrack::mount_internal
