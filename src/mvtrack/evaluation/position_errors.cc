#include "mvtrack/evaluation/position_errors.h"

#include <cmath>
#include <limits>
#include <map>
#include <optional>

#include <Eigen/Cholesky>

namespace mvtrack {
namespace {

// errorᵀ covariance⁻¹ error over the first N axes; nullopt where that block is not positive
// definite (a point written without a covariance).
template <int N>
std::optional<double> MahalanobisSq(const Eigen::Matrix3d& covariance, const Eigen::Vector3d& error) {
  const Eigen::Matrix<double, N, N> block = covariance.topLeftCorner<N, N>();
  if (!block.allFinite()) return std::nullopt;
  const Eigen::LLT<Eigen::Matrix<double, N, N>> llt(block);
  if (llt.info() != Eigen::Success) return std::nullopt;
  return llt.matrixL().solve(error.head<N>()).squaredNorm();
}

double RmsCm(double sum_squared_m2, int count) {
  return count > 0 ? 100.0 * std::sqrt(sum_squared_m2 / count) : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

PositionErrorMetrics ComputePositionErrors(const EvalSequence& sequence, const ClearMotResult& clear,
                                           const IdentityResult& identity, double moving_speed_threshold_mps,
                                           double final_position_radius_m, bool ground_plane) {
  PositionErrorMetrics out;
  double resting_sq = 0.0, moving_sq = 0.0;
  // The 0.95 quantile of a chi-square with 2 and 3 degrees of freedom.
  const int dims = ground_plane ? 2 : 3;
  const double chi2_95 = ground_plane ? 5.991464547107979 : 7.814727903251178;
  int within = 0, within_resting = 0, within_moving = 0, covariance_resting = 0, covariance_moving = 0;
  double mahalanobis_sq_sum = 0.0;
  for (const ClearMotMatch& match : clear.matches) {
    const EvalFrame& frame = sequence.frames[match.frame_index];
    const EvalItem& truth = frame.truth[match.truth_index];
    const EvalItem& track = frame.tracks[match.track_index];
    const Eigen::Vector3d error = track.position_in_world - truth.position_in_world;
    const std::optional<double> d2 = ground_plane ? MahalanobisSq<2>(track.covariance_m2, error)
                                                  : MahalanobisSq<3>(track.covariance_m2, error);
    const bool moving = truth.speed_mps > moving_speed_threshold_mps;
    if (d2) {
      ++out.num_covariance_matches;
      mahalanobis_sq_sum += *d2;
      const bool inside = *d2 <= chi2_95;
      within += inside;
      (moving ? within_moving : within_resting) += inside;
      ++(moving ? covariance_moving : covariance_resting);
    }
    const double sq = match.distance_m * match.distance_m;
    if (moving) {
      moving_sq += sq;
      ++out.num_moving_matches;
    } else {
      resting_sq += sq;
      ++out.num_resting_matches;
    }
  }
  out.rms_resting_cm = RmsCm(resting_sq, out.num_resting_matches);
  out.rms_moving_cm = RmsCm(moving_sq, out.num_moving_matches);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  out.within_95_share = out.num_covariance_matches > 0 ? static_cast<double>(within) / out.num_covariance_matches : nan;
  out.mahalanobis_sq_per_dim =
      out.num_covariance_matches > 0 ? mahalanobis_sq_sum / (dims * out.num_covariance_matches) : nan;
  out.within_95_share_resting = covariance_resting > 0 ? static_cast<double>(within_resting) / covariance_resting : nan;
  out.within_95_share_moving = covariance_moving > 0 ? static_cast<double>(within_moving) / covariance_moving : nan;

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
