#pragma once
// The assignment component: one camera's detections of one class to the predicted tracks of
// that class (conventions.md §10), on the hypothesiser's gated pair costs (hypothesiser.h): a
// global minimum-cost assignment in which a track may stay unassigned at the cost of a
// detection on its gate, and, for multi-hypothesis tracking, the second-best assignment
// (Murty's first partition). At most one detection per track, one track per detection. The
// paper's greedy nearest-ray rule is here too (association mode nearest_ray).

#include <span>
#include <vector>

#include <Eigen/Core>

#include "mvtrack/camera/camera.h"
#include "mvtrack/tracking/ekf_update.h"
#include "mvtrack/tracking/hypothesiser.h"
#include "mvtrack/tracking/imm_filter.h"
#include "mvtrack/tracking/measurement_model.h"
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
  PairCosts pairs;
  Eigen::MatrixXd augmented;  // cost plus one "unassigned" column per track
};

// What an assignment costs and the best other one, for multi-hypothesis tracking
// (tracking.hypotheses.count > 1): the sums of the chosen pairs' costs (each d² + ln det S, plus the
// box terms: twice a negative log-likelihood up to ln 2pi) and the numbers of pairs. The
// second best is the next in the assignment's own ranking, where unassigned tracks count.
struct AssociationChoice {
  bool find_alternative = true;  // in: false skips the second best (has_alternative false)
  double cost = 0.0;
  int pairs = 0;
  bool has_alternative = false;  // some other assignment of the gated pairs exists
  double alternative_cost = 0.0;
  int alternative_pairs = 0;
  std::vector<int> alternative;  // per track, its detection or -1
  std::vector<bool> alternative_cut;
};

// Same on tracks already linearised in the camera, writing into *match (resized to the number
// of tracks). With box.height_log_sigma > 0, a pair whose track has a predicted_height_px and
// whose detection a box_height_px costs min(z², 4) more, z = ln(box / predicted) / sigma (the
// gate stays on the pixel alone). With box.cut_box_cost >= 0 such a pair whose box is shorter
// than predicted, whose top is known and whose track has a `top`, may also be read as a box
// cut at the bottom:
// its top_px against the track's top (gated alike) plus cut_box_cost, without the height term;
// the cheaper reading counts. `cut`, when given, gets per track whether its match was read as
// cut (the update then measures the top). `choice`, when given, gets the cost of *match (the
// same decision as without it) and the second-best assignment: the exact optimum with the
// "unassigned" choices where *match took a shortcut to another one (lone tracks or
// detections), else Murty's first partition (the best with one of the chosen pairs, or one
// track's staying unassigned, forbidden).
void AssociateGlobal(const std::vector<LinearisedTrack>& tracks, std::span<const PixelObservation> detections,
                     double gate_chi2, AssociationScratch* scratch, std::vector<int>* match,
                     const BoxTerms& box = {}, std::vector<bool>* cut = nullptr,
                     AssociationChoice* choice = nullptr);

// The paper's rule: each detection goes to the track whose position is nearest to its ray
// (in front of the camera), when nearer than max_distance_m. Several detections may go to
// one track. Returns, for each detection, its track or -1.
std::vector<int> AssociateNearestRay(const std::vector<Ray>& rays, const std::vector<Eigen::Vector3d>& track_positions,
                                     double max_distance_m);

}  // namespace mvtrack
