#include "mvtrack/evaluation/clear_mot.h"

#include <cmath>
#include <limits>
#include <map>

#include "mvtrack/util/assignment.h"

namespace mvtrack {
namespace {

// Matched/missed history of one truth object, in the order of the frames it is present.
struct ObjectHistory {
  std::vector<char> matched;
};

int CountFragmentations(const std::vector<char>& matched) {
  size_t first = matched.size(), last = 0;
  for (size_t k = 0; k < matched.size(); ++k)
    if (matched[k]) {
      first = std::min(first, k);
      last = k;
    }
  int count = 0;
  for (size_t k = first + 1; k <= last && first < matched.size(); ++k)
    if (matched[k - 1] && !matched[k]) ++count;
  return count;
}

}  // namespace

ClearMotResult ComputeClearMot(const EvalSequence& sequence, double threshold_m) {
  ClearMotResult result;
  ClearMotMetrics& m = result.metrics;
  std::map<int, int> last_track_of;        // truth id -> track it was last matched to
  std::map<int, int> previous_frame_match;  // truth id -> track, matches of the previous frame
  std::map<int, ObjectHistory> histories;
  double sum_distance_m = 0.0;

  for (size_t fi = 0; fi < sequence.frames.size(); ++fi) {
    const EvalFrame& frame = sequence.frames[fi];
    const Eigen::MatrixXd d = DistanceMatrix(frame);
    const size_t nt = frame.truth.size(), nh = frame.tracks.size();
    std::vector<int> truth_to_track(nt, -1);
    std::vector<char> track_taken(nh, 0);
    auto allowed = [&](size_t i, size_t j) {
      return d(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) <= threshold_m;
    };

    // 1. Keep last frame's correspondences that are still within the threshold.
    for (size_t i = 0; i < nt; ++i) {
      const auto it = previous_frame_match.find(frame.truth[i].id);
      if (it == previous_frame_match.end()) continue;
      for (size_t j = 0; j < nh; ++j)
        if (frame.tracks[j].id == it->second && !track_taken[j] && allowed(i, j)) {
          truth_to_track[i] = static_cast<int>(j);
          track_taken[j] = 1;
        }
    }
    // 2. Hungarian assignment of the rest.
    Eigen::MatrixXd cost = Eigen::MatrixXd::Constant(static_cast<Eigen::Index>(nt), static_cast<Eigen::Index>(nh),
                                                     std::numeric_limits<double>::infinity());
    for (size_t i = 0; i < nt; ++i)
      for (size_t j = 0; j < nh; ++j)
        if (truth_to_track[i] < 0 && !track_taken[j] && allowed(i, j))
          cost(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
              d(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
    const std::vector<int> assigned = MinCostAssignment(cost);
    std::vector<char> kept(nt, 0);
    for (size_t i = 0; i < nt; ++i) {
      kept[i] = truth_to_track[i] >= 0;
      if (!kept[i] && assigned[i] >= 0) {
        truth_to_track[i] = assigned[i];
        track_taken[static_cast<size_t>(assigned[i])] = 1;
      }
    }

    // 3. Events.
    std::map<int, int> this_frame_match;
    for (size_t i = 0; i < nt; ++i) {
      const int truth_id = frame.truth[i].id;
      ++m.num_truth;
      const bool matched = truth_to_track[i] >= 0;
      histories[truth_id].matched.push_back(matched ? 1 : 0);
      if (!matched) {
        ++m.false_negatives;
        continue;
      }
      const size_t j = static_cast<size_t>(truth_to_track[i]);
      const int track_id = frame.tracks[j].id;
      const auto last = last_track_of.find(truth_id);
      if (!kept[i] && last != last_track_of.end() && last->second != track_id) ++m.id_switches;
      last_track_of[truth_id] = track_id;
      this_frame_match[truth_id] = track_id;
      const double dist = d(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
      sum_distance_m += dist;
      ++m.num_matches;
      result.matches.push_back({fi, i, j, dist});
    }
    for (size_t j = 0; j < nh; ++j)
      if (!track_taken[j]) ++m.false_positives;
    previous_frame_match = std::move(this_frame_match);
  }

  m.num_objects = static_cast<int>(histories.size());
  for (const auto& [id, h] : histories) {
    m.fragmentations += CountFragmentations(h.matched);
    int matched = 0;
    for (char c : h.matched) matched += c;
    const double ratio = static_cast<double>(matched) / static_cast<double>(h.matched.size());
    if (ratio >= 0.8) ++m.mostly_tracked;
    else if (ratio < 0.2) ++m.mostly_lost;
    else ++m.partially_tracked;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  m.mota = m.num_truth > 0
               ? 1.0 - static_cast<double>(m.false_negatives + m.false_positives + m.id_switches) /
                           static_cast<double>(m.num_truth)
               : nan;
  m.motp_cm = m.num_matches > 0 ? 100.0 * sum_distance_m / static_cast<double>(m.num_matches) : nan;
  return result;
}

}  // namespace mvtrack
