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
  // Whether the tracks' covariances tell their errors: of the CLEAR-MOT matches whose track
  // point has a positive-definite covariance (over x, y with `ground_plane`, else x, y, z),
  // the share whose truth lies inside the point's 95 % ellipse (ellipsoid), 0.95 where the
  // covariances are right, lower where they are too small; and the mean of the squared
  // Mahalanobis error per dimension, 1 where they are right. Only matches count, so errors
  // beyond the match threshold are left out: an upper bound of the share. NaN without such matches.
  int num_covariance_matches = 0;
  double within_95_share = 0.0;
  double mahalanobis_sq_per_dim = 0.0;
  // The same share over the matches whose truth rests and moves (moving_speed_threshold_mps):
  // a covariance can be right while an object is carried and wrong at rest, where frames average
  // the noise down and what does not average away remains.
  double within_95_share_resting = 0.0;
  double within_95_share_moving = 0.0;
};

PositionErrorMetrics ComputePositionErrors(const EvalSequence& sequence, const ClearMotResult& clear,
                                           const IdentityResult& identity, double moving_speed_threshold_mps,
                                           double final_position_radius_m, bool ground_plane = false);

}  // namespace mvtrack
