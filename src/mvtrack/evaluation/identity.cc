#include "mvtrack/evaluation/identity.h"

#include <limits>

#include "mvtrack/util/assignment.h"

namespace mvtrack {

IdentityResult ComputeIdentity(const EvalSequence& sequence, double threshold_m) {
  IdentityResult result;
  IdentityMetrics& m = result.metrics;
  const std::map<int, Eigen::Index> truth_index = IndexIds(sequence, true);
  const std::map<int, Eigen::Index> track_index = IndexIds(sequence, false);
  Eigen::MatrixXd tp = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(truth_index.size()),
                                             static_cast<Eigen::Index>(track_index.size()));
  const int num_truth = CountTruthPoints(sequence);
  const int num_tracks = CountTrackPoints(sequence);
  for (const EvalFrame& f : sequence.frames) {
    const Eigen::MatrixXd d = DistanceMatrix(f);
    for (size_t i = 0; i < f.truth.size(); ++i)
      for (size_t j = 0; j < f.tracks.size(); ++j)
        if (d(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) <= threshold_m)
          tp(truth_index.at(f.truth[i].id), track_index.at(f.tracks[j].id)) += 1.0;
  }
  // Every pair is allowed (cost -IDTP, zero for pairs never close): the optimum maximises the
  // total IDTP. Pairs with no common frame are dropped afterwards, they change nothing.
  const std::vector<int> assigned = MinCostAssignment(-tp);
  std::vector<int> track_ids(track_index.size());
  for (const auto& [id, j] : track_index) track_ids[static_cast<size_t>(j)] = id;
  for (const auto& [truth_id, i] : truth_index) {
    const int j = assigned[static_cast<size_t>(i)];
    if (j < 0 || tp(i, j) <= 0.0) continue;
    m.idtp += static_cast<int>(tp(i, j));
    result.truth_to_track[truth_id] = track_ids[static_cast<size_t>(j)];
  }
  m.idfn = num_truth - m.idtp;
  m.idfp = num_tracks - m.idtp;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  m.idf1 = num_truth + num_tracks > 0 ? 2.0 * m.idtp / static_cast<double>(num_truth + num_tracks) : nan;
  m.idp = num_tracks > 0 ? m.idtp / static_cast<double>(num_tracks) : nan;
  m.idr = num_truth > 0 ? m.idtp / static_cast<double>(num_truth) : nan;
  return result;
}

}  // namespace mvtrack
