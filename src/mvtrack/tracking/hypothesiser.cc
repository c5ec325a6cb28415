#include "mvtrack/tracking/hypothesiser.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mvtrack/tracking/ekf_update.h"

namespace mvtrack {
namespace {

// Gates `pixel` with the detection's GateSigmaPx; inside the gate, *d2 and *log_det are those
// of its sigma_px (the cost), and the result is true.
bool GatedMahalanobis(const PixelInnovation& lin, const Eigen::Vector2d& pixel, const PixelObservation& detection,
                      double gate_chi2, double* d2, double* log_det) {
  PixelMahalanobis(lin, pixel, detection.GateSigmaPx(), d2, log_det);
  if (!(*d2 <= gate_chi2)) return false;
  if (detection.sigma_px != detection.GateSigmaPx()) PixelMahalanobis(lin, pixel, detection.sigma_px, d2, log_det);
  return true;
}

}  // namespace

PairCost ScorePair(const LinearisedTrack& track, const PixelObservation& detection, double gate_chi2,
                   const BoxTerms& box) {
  PairCost best{std::numeric_limits<double>::infinity()};
  double d2 = 0.0, log_det = 0.0;
  const bool heights = box.height_log_sigma > 0.0 && track.predicted_height_px > 0.0 && detection.box_height_px > 0.0;
  if (GatedMahalanobis(track.pixel, detection.pixel, detection, gate_chi2, &d2, &log_det)) {
    best.cost = d2 + log_det;
    best.log_det = log_det;
    if (heights) {
      const double z = std::log(detection.box_height_px / track.predicted_height_px) / box.height_log_sigma;
      best.cost += std::min(z * z, kBoxHeightTruncationD2);
    }
  }
  // A box cut at the bottom keeps its top: scored there, at the prior cost of the reading.
  if (box.cut_box_cost >= 0.0 && heights && track.top_visible && detection.top_known &&
      detection.box_height_px < track.predicted_height_px &&
      GatedMahalanobis(track.top, detection.top_px, detection, gate_chi2, &d2, &log_det)) {
    const double cut = d2 + log_det + box.cut_box_cost;
    if (cut < best.cost) best = {cut, log_det, true};
  }
  return best;
}

void ScorePairs(const std::vector<LinearisedTrack>& tracks, std::span<const PixelObservation> detections,
                double gate_chi2, const BoxTerms& box, PairCosts* out) {
  const int nt = static_cast<int>(tracks.size());
  const int nd = static_cast<int>(detections.size());
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (out->cost.rows() != nt || out->cost.cols() != nd) out->cost.resize(nt, nd);
  out->cost.setConstant(kInf);
  out->cut.setConstant(nt, nd, false);
  out->candidates_per_detection.assign(nd, 0);
  out->min_log_det.assign(nt, kInf);
  out->last_candidate.assign(nt, -1);
  out->any = false;
  out->disjoint = true;
  for (int t = 0; t < nt; ++t) {
    if (!tracks[t].visible) continue;
    int candidates = 0;
    for (int d = 0; d < nd; ++d) {
      const PairCost pair = ScorePair(tracks[t], detections[d], gate_chi2, box);
      if (!std::isfinite(pair.cost)) continue;
      out->cost(t, d) = pair.cost;
      out->cut(t, d) = pair.cut;
      out->min_log_det[t] = std::min(out->min_log_det[t], pair.log_det);
      out->last_candidate[t] = d;
      out->any = true;
      ++candidates;
      if (++out->candidates_per_detection[d] > 1 || candidates > 1) out->disjoint = false;
    }
  }
}

}  // namespace mvtrack
