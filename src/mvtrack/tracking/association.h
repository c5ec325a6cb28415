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
  Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic> cut;  // the pair's cheaper reading: a cut box
  std::vector<double> min_log_det;
  std::vector<int> candidates_per_detection;
};

// A track as one camera sees it: its position part linearised in that camera (LinearisePixel),
// or not visible there. The tracker keeps these for the update of the matched tracks.
struct LinearisedTrack {
  bool visible = false;
  PixelInnovation pixel;
  double predicted_height_px = 0.0;  // its class's box height there (0: no height term)
  // Its top (half its class's height above the tracked point) linearised in the camera, for a
  // box cut at the bottom; `top.linearised_at` is the tracked point, so the update applies to it.
  bool top_visible = false;
  PixelInnovation top;
};

// The box-height term's truncation, two sigmas squared (AssociateGlobal below): a box cut by
// an occluder or the image's edge costs no more, and with tracking.box_from_floor does not
// update its track's height.
inline constexpr double kBoxHeightTruncationD2 = 4.0;

// What a box's extent adds to the pixel cost (AssociateGlobal below).
struct BoxTerms {
  double height_log_sigma = 0.0;  // > 0: box heights compared with the predicted ones
  double cut_box_cost = -1.0;     // >= 0: a shorter box may be cut at the bottom, at this cost
};

// Whether track `a`'s lower part may be hidden in `camera`: its predicted box reaches the
// image's bottom edge, or a nearer visible track's predicted box overlaps it across (widths:
// predicted_height_px x width_over_height). `depth_m` per track.
bool MayBeCutAtTheBottom(const Camera& camera, double width_over_height, const std::vector<double>& depth_m,
                         const std::vector<LinearisedTrack>& tracks, size_t a);

// Keeps `top_visible` only where the camera can see the track's box cut at the bottom
// (MayBeCutAtTheBottom; width_over_height is the class's size_m x / z): the association reads
// the other tracks' boxes as whole, since without an occluder a short box is a short view, not
// a cut one. `depth_m` per track.
void KeepCutReadingsWhereOccluded(const Camera& camera, double width_over_height, const std::vector<double>& depth_m,
                                  std::vector<LinearisedTrack>* tracks);

// The cost of reading a box as cut at the bottom, for a prior probability p of such boxes
// (tracking.cut_box_probability): 2 ln((1 - p) / p), in the units of a squared Mahalanobis
// distance; -1 (off) for p = 0.
double CutBoxCost(double probability);

// What an assignment costs and the best other one, for multi-hypothesis tracking
// (tracking.hypotheses): the sums of the chosen pairs' costs (each d² + ln det S, plus the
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
