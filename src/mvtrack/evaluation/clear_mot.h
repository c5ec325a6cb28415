#pragma once
// CLEAR-MOT metrics (Bernardin & Stiefelhagen 2008) exactly as py-motmetrics computes them,
// on 3D distance with a threshold in metres:
//  - per frame, a truth object matched in the previous frame keeps its track when that track
//    is present and within the threshold; the remaining pairs are matched by Hungarian
//    assignment on distance (pairs beyond the threshold or of different classes forbidden;
//    most pairs first, then least total distance);
//  - an ID switch is a match of an object to a track other than the one it was last matched
//    to (at any earlier frame);
//  - a fragmentation is a change from matched to missed within an object's span from its
//    first to its last matched frame (frames where the object is absent do not count);
//  - MOTA = 1 - (FN + FP + IDSW) / num_truth, MOTP = mean matched distance;
//  - mostly tracked: matched in >= 80% of its frames, mostly lost: < 20%, partially: between.

#include <vector>

#include "mvtrack/evaluation/sequence.h"

namespace mvtrack {

// One truth-track correspondence the CLEAR-MOT matching made.
struct ClearMotMatch {
  size_t frame_index = 0;  // index into EvalSequence::frames
  size_t truth_index = 0;  // index into that frame's truth
  size_t track_index = 0;  // index into that frame's tracks
  double distance_m = 0.0;
};

struct ClearMotMetrics {
  int num_truth = 0;    // truth points (object x frame)
  int num_matches = 0;  // matched truth points, ID switches included
  int false_positives = 0;
  int false_negatives = 0;
  int id_switches = 0;
  int fragmentations = 0;
  int num_objects = 0;
  int mostly_tracked = 0;
  int partially_tracked = 0;
  int mostly_lost = 0;
  double mota = 0.0;     // NaN when there is no truth point
  double motp_cm = 0.0;  // NaN when nothing matched
};

struct ClearMotResult {
  ClearMotMetrics metrics;
  std::vector<ClearMotMatch> matches;
};

ClearMotResult ComputeClearMot(const EvalSequence& sequence, double threshold_m);

}  // namespace mvtrack
