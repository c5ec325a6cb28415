#pragma once
// The hypothesiser component: which detections of one camera may be which tracks, and at what
// cost. A pair is gated by a chi-square test on the pixel innovation (with the detection's
// gate noise: a low confidence need not widen it) and costs the negative log-likelihood
// d² + ln det S (pure Mahalanobis distance would favour uncertain tracks), plus the box terms
// of the measurement model (measurement_model.h): the box height's log-ratio, truncated at two
// sigmas, and the cheaper reading of a box that may be cut at the bottom.

#include <span>
#include <vector>

#include <Eigen/Core>

#include "mvtrack/tracking/measurement_model.h"
#include "mvtrack/tracking/pixel_observation.h"

namespace mvtrack {

// The gated costs of every (track, detection) pair of one camera and class.
struct PairCosts {
  Eigen::MatrixXd cost;  // +infinity outside the gates and for tracks the camera cannot see
  Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic> cut;  // the pair's cheaper reading: a cut box
  std::vector<double> min_log_det;                           // per track, over its candidates
  std::vector<int> candidates_per_detection;
  std::vector<int> last_candidate;  // per track, its last candidate detection (-1: none)
  bool any = false;       // some pair is inside the gates
  // Every track and every detection has at most one candidate: the only assignment with the
  // most pairs is then each track its candidate, without solving.
  bool disjoint = true;
};

// One pair's cost and whether its cut-box reading gave it (+infinity outside the gates);
// `log_det` is ln det S of the reading.
struct PairCost {
  double cost;
  double log_det = 0.0;
  bool cut = false;
};
PairCost ScorePair(const LinearisedTrack& track, const PixelObservation& detection, double gate_chi2,
                   const BoxTerms& box);

// Scores all pairs into *out (resized; its buffers reused between calls).
void ScorePairs(const std::vector<LinearisedTrack>& tracks, std::span<const PixelObservation> detections,
                double gate_chi2, const BoxTerms& box, PairCosts* out);

}  // namespace mvtrack
