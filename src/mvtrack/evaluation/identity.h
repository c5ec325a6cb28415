#pragma once
// Identity metrics (Ristani et al. 2016) as py-motmetrics and TrackEval compute them: every
// truth object is paired with at most one track for the whole sequence by a global minimum
// cost bipartite matching that maximises IDTP, the number of frames in which the pair is
// present and within the threshold (same class). IDFN = truth points - IDTP,
// IDFP = track points - IDTP, IDF1 = 2 IDTP / (2 IDTP + IDFP + IDFN).

#include <map>

#include "mvtrack/evaluation/sequence.h"

namespace mvtrack {

struct IdentityMetrics {
  int idtp = 0;
  int idfp = 0;
  int idfn = 0;
  double idf1 = 0.0;  // NaN when there is neither a truth nor a track point
  double idp = 0.0;   // IDTP / track points (NaN without track points)
  double idr = 0.0;   // IDTP / truth points (NaN without truth points)
};

struct IdentityResult {
  IdentityMetrics metrics;
  // Truth object id -> track id of the global matching; only pairs with IDTP > 0.
  std::map<int, int> truth_to_track;
};

IdentityResult ComputeIdentity(const EvalSequence& sequence, double threshold_m);

}  // namespace mvtrack
