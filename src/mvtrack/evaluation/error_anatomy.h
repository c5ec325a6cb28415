#pragma once
// Where a score's errors are. Each missed truth point (a CLEAR-MOT false negative) and each
// unmatched track point (a false positive) is sorted by what lies near it in its frame, so a
// user can tell a rig that never saw an object (add a camera) from tracks that sit off their
// objects (calibration, wrong pairings) and from the detector's class confusions or ghosts:
//   missed:  at rest or moving (the truth's speed, as the position errors split them); with a
//            track point of its class within `near_m` (a track off it, or held by a neighbour)
//            or none (nothing of its class tracked there);
//   false positives: within `near_m` of a truth object of its class (a track off its object);
//            else within the match threshold of an object of another class (the detector's
//            class confusion); else a ghost (nothing of the truth near it: false boxes, or an
//            object the truth leaves out).
// near_m is twice the match threshold. Distances as the evaluation takes them (on the ground
// plane when it does).

#include "mvtrack/evaluation/clear_mot.h"
#include "mvtrack/evaluation/sequence.h"

namespace mvtrack {

struct ErrorAnatomy {
  double near_m = 0.0;
  int missed_at_rest = 0;
  int missed_at_rest_track_near = 0;  // of missed_at_rest
  int missed_moving = 0;
  int missed_moving_track_near = 0;  // of missed_moving
  int false_positives_near_own_class = 0;
  int false_positives_on_other_class = 0;
  int false_positives_ghost = 0;
};

// Sorts the errors of `clear` (computed on `sequence` at `threshold_m`). Its counts add up to
// clear's false negatives and false positives.
ErrorAnatomy ComputeErrorAnatomy(const EvalSequence& sequence, const ClearMotResult& clear, double threshold_m,
                                 double moving_speed_threshold_mps);

}  // namespace mvtrack
