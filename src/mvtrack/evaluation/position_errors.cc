#include "mvtrack/evaluation/position_errors.h"

#include <cmath>
#include <limits>
#include <map>

namespace mvtrack {
namespace {

double RmsCm(double sum_squared_m2, int count) {
  return count > 0 ? 100.0 * std::sqrt(sum_squared_m2 / count) : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

PositionErrorMetrics ComputePositionErrors(const EvalSequence& sequence, const ClearMotResult& clear,
                                           const IdentityResult& identity, double moving_speed_threshold_mps,
                                           double final_position_radius_m) {
  PositionErrorMetrics out;
  double resting_sq = 0.0, moving_sq = 0.0;
  for (const ClearMotMatch& match : clear.matches) {
    const EvalItem& truth = sequence.frames[match.frame_index].truth[match.truth_index];
    const double sq = match.distance_m * match.distance_m;
    if (truth.speed_mps > moving_speed_threshold_mps) {
      moving_sq += sq;
      ++out.num_moving_matches;
    } else {
      resting_sq += sq;
      ++out.num_resting_matches;
    }
  }
  out.rms_resting_cm = RmsCm(resting_sq, out.num_resting_matches);
  out.rms_moving_cm = RmsCm(moving_sq, out.num_moving_matches);

  // Last appearance of every truth object (frames are in increasing order).
  std::map<int, std::pair<size_t, const EvalItem*>> last_seen;
  for (size_t fi = 0; fi < sequence.frames.size(); ++fi)
    for (const EvalItem& t : sequence.frames[fi].truth) last_seen[t.id] = {fi, &t};
  out.num_objects = static_cast<int>(last_seen.size());
  for (const auto& [truth_id, seen] : last_seen) {
    const auto match = identity.truth_to_track.find(truth_id);
    if (match == identity.truth_to_track.end()) continue;
    for (const EvalItem& h : sequence.frames[seen.first].tracks)
      if (h.id == match->second &&
          (h.position_in_world - seen.second->position_in_world).norm() <= final_position_radius_m)
        ++out.num_final_within;
  }
  out.final_within_share = out.num_objects > 0
                               ? static_cast<double>(out.num_final_within) / out.num_objects
                               : std::numeric_limits<double>::quiet_NaN();
  return out;
}

}  // namespace mvtrack
