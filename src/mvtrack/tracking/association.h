#pragma once
// Association of one camera's detections of one class with the predicted tracks of that
// class (conventions.md §10): a global assignment on the negative log-likelihood of the pixel
// innovation, gated by a chi-square test. At most one detection per track, one track per
// detection. The paper's greedy nearest-ray rule is here too, for paper_mode.

#include <span>
#include <vector>

#include <Eigen/Core>

#include "mvtrack/camera/camera.h"
#include "mvtrack/tracking/ekf_update.h"
#include "mvtrack/tracking/imm_filter.h"
#include "mvtrack/tracking/pixel_observation.h"

namespace mvtrack {

// For each track (row), the index of its detection or -1. Pairs with a squared Mahalanobis
// distance above gate_chi2 (with the detection's GateSigmaPx: its confidence does not widen
// the gate), and tracks the camera cannot see, are never assigned; among the rest the cost
// is the negative log-likelihood with sigma_px.
std::vector<int> AssociateGlobal(const Camera& camera, const std::vector<Gaussian6>& tracks,
                                 std::span<const PixelObservation> detections, double gate_chi2);

// Buffers AssociateGlobal reuses between calls, so the tracker's per-frame loop does not
// allocate once they have grown.
struct AssociationScratch {
  Eigen::MatrixXd cost;
  Eigen::MatrixXd augmented;  // cost plus one "unassigned" column per track
  std::vector<double> min_log_det;
  std::vector<int> candidates_per_detection;
};

// A track as one camera sees it: its position part linearised in that camera (LinearisePixel),
// or not visible there. The tracker keeps these for the update of the matched tracks.
struct LinearisedTrack {
  bool visible = false;
  PixelInnovation pixel;
  double predicted_height_px = 0.0;  // its class's box height there (0: no height term)
};

// Same on tracks already linearised in the camera, writing into *match (resized to the number
// of tracks). With box_height_log_sigma > 0, a pair whose track has a predicted_height_px and
// whose detection a box_height_px costs min(z², 4) more, z = ln(box / predicted) / sigma (the
// gate stays on the pixel alone).
void AssociateGlobal(const std::vector<LinearisedTrack>& tracks, std::span<const PixelObservation> detections,
                     double gate_chi2, AssociationScratch* scratch, std::vector<int>* match,
                     double box_height_log_sigma = 0.0);

// The height in `camera`'s image of an upright object `height_m` tall whose measured point is
// `point_in_world`: its centre (the object spans half its height below and above) or, with
// point_is_bottom, its bottom. The distance between the projections of its bottom and top;
// 0 when height_m is not positive or either end is not in front of the camera.
double PredictedBoxHeightPx(const Camera& camera, const Eigen::Vector3d& point_in_world, double height_m,
                            bool point_is_bottom);

// The paper's rule: each detection goes to the track whose position is nearest to its ray
// (in front of the camera), when nearer than max_distance_m. Several detections may go to
// one track. Returns, for each detection, its track or -1.
std::vector<int> AssociateNearestRay(const std::vector<Ray>& rays, const std::vector<Eigen::Vector3d>& track_positions,
                                     double max_distance_m);

}  // namespace mvtrack
