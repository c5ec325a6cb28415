#pragma once
// Per-camera pose candidates from PnP, so that calibration needs no hand-tuned guess.
// Pixels are undistorted first (the rig's k1, k2 bend straight table edges noticeably).
// Candidates: both IPPE solutions on the dominant plane of the points (planar PnP is two-fold
// ambiguous: keeping only one solution is how a calibration lands in the wrong minimum) and
// SQPnP on all points. Each is refined by a per-camera Levenberg-Marquardt with the group
// offsets at zero, and duplicates are merged.

#include <string>
#include <vector>

#include "mvtrack/calibration/calibration_options.h"
#include "mvtrack/calibration/observations.h"
#include "mvtrack/camera/models.h"
#include "mvtrack/camera/rigid3.h"

namespace mvtrack {

struct PoseCandidate {
  Rigid3d world_from_cam;
  std::string method;  // "pnp-ippe" or "pnp-sqpnp"
  double rms_px = 0.0; // per-camera RMS reprojection error after refinement (offsets 0)
};

// Candidates sorted by rms_px (best first); empty when no PnP solution puts every point in
// front of the camera. Precondition: DegeneracyReason(points) is empty.
std::vector<PoseCandidate> PnpCandidates(const Intrinsics& intrinsics,
                                         const std::vector<LandmarkObservation>& points,
                                         const CalibrationOptions& options);

// The largest subset (indices) of points lying within `tolerance_m` of one plane, found from
// every triple of non-collinear points; ties go to the smaller total distance.
std::vector<int> DominantPlaneInliers(const std::vector<Eigen::Vector3d>& points, double tolerance_m);

}  // namespace mvtrack
