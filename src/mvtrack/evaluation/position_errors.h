#pragma once
// Position accuracy of the matched track points, split by whether the object moves, and how
// many objects end where they truly are.

#include "mvtrack/evaluation/clear_mot.h"
#include "mvtrack/evaluation/identity.h"

namespace mvtrack {

struct PositionErrorMetrics {
  // Root mean square 3D distance of the CLEAR-MOT matches whose truth object rests (true speed
  // <= moving_speed_threshold_mps) or moves; NaN when there is no such match.
  double rms_resting_cm = 0.0;
  double rms_moving_cm = 0.0;
  int num_resting_matches = 0;
  int num_moving_matches = 0;
  // "Ends within r" (the project's one definition of it; the final-positions plot only draws
  // distances): objects whose position in their last truth frame is within
  // final_position_radius_m of the point, in that frame, of the track the identity (IDF1)
  // matching gave them. An object without a matched track, or whose track has no point in
  // that frame, is not within.
  int num_final_within = 0;
  int num_objects = 0;
  double final_within_share = 0.0;  // NaN without objects
};

PositionErrorMetrics ComputePositionErrors(const EvalSequence& sequence, const ClearMotResult& clear,
                                           const IdentityResult& identity, double moving_speed_threshold_mps,
                                           double final_position_radius_m);

}  // namespace mvtrack
