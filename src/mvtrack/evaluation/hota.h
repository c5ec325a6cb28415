#pragma once
// HOTA (Luiten et al. 2021) as TrackEval computes it, with a distance-based similarity
// S = max(0, 1 - d / threshold_m) (zero across classes), as TrackEval's Euclidean similarity
// with zero_distance = threshold_m:
//  - global alignment score A(t, h) = sum over frames of S / (row sum + column sum - S),
//    divided by (frames of t + frames of h - that sum);
//  - per frame one Hungarian assignment maximising A * S; for each alpha in 0.05, 0.10, ...,
//    0.95 the assigned pairs with S >= alpha are the true positives;
//  - DetA = TP / (TP + FN + FP), AssA = mean over TPs of the pair's
//    TPA / (TPA + FNA + FPA), LocA = mean S over TPs, HOTA(alpha) = sqrt(DetA * AssA);
//  - reported values are the means over the 19 alphas.

#include <array>

#include "mvtrack/evaluation/sequence.h"

namespace mvtrack {

inline constexpr int kNumHotaAlphas = 19;

// alpha_k = 0.05 (k + 1).
double HotaAlpha(int k);

struct HotaMetrics {
  double hota = 0.0;
  double deta = 0.0;
  double assa = 0.0;
  double loca = 0.0;
  double detre = 0.0;
  double detpr = 0.0;
  double assre = 0.0;
  double asspr = 0.0;
  std::array<double, kNumHotaAlphas> hota_at_alpha{};  // HOTA at each alpha
};

HotaMetrics ComputeHota(const EvalSequence& sequence, double threshold_m);

}  // namespace mvtrack
