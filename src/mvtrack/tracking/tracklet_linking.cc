#include "mvtrack/tracking/tracklet_linking.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include <Eigen/Core>

#include "mvtrack/util/assignment.h"
#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

// The tracklet's point at `frame`, or its last one before it.
const TrajectoryPoint& PointAtOrBefore(const Tracklet& t, int frame) {
  auto it = std::upper_bound(t.points.begin(), t.points.end(), frame,
                             [](int f, const TrajectoryPoint& p) { return f < p.frame; });
  return it == t.points.begin() ? t.points.front() : *std::prev(it);
}

// The tracklet's last point two or more cameras measured, or its last point.
const TrajectoryPoint& LastFixed(const Tracklet& t) {
  for (auto it = t.points.rbegin(); it != t.points.rend(); ++it)
    if (it->num_cameras >= 2) return *it;
  return t.points.back();
}

}  // namespace

void TrackletLinkOptions::Check() const {
  MVTRACK_CHECK_OPTION(max_gap_s >= 0.0, "tracking.linking.max_gap_s must be >= 0, got {}", max_gap_s);
  MVTRACK_CHECK_OPTION(max_overlap_s >= 0.0, "tracking.linking.max_overlap_s must be >= 0, got {}", max_overlap_s);
  MVTRACK_CHECK_OPTION(distance_m > 0.0, "tracking.linking.distance_m must be > 0, got {}", distance_m);
  MVTRACK_CHECK_OPTION(speed_m_per_s >= 0.0, "tracking.linking.speed_m_per_s must be >= 0, got {}", speed_m_per_s);
}

namespace {

// One round of linking: the ends without a continuation yet (next < 0) to the starts without a
// predecessor yet (previous < 0) of their class, over gaps of at most `max_gap_frames`, by a
// minimum-cost assignment on the distance relative to the reach. Returns the links made.
int LinkRound(const TrackletLinkOptions& options, double fps, double max_gap_frames,
              const std::map<std::string, std::vector<int>>& by_class, const std::vector<Tracklet>& all,
              std::vector<int>* next, std::vector<int>* previous) {
  const double max_overlap_frames = options.max_overlap_s * fps;
  int links = 0;
  for (const auto& [name, members] : by_class) {
    const int n = static_cast<int>(members.size());
    if (n < 2) continue;
    // Rows: ends, columns: starts, then one "no link" column per end at the gate's cost 1.
    Eigen::MatrixXd cost = Eigen::MatrixXd::Constant(n, 2 * n, std::numeric_limits<double>::infinity());
    for (int a = 0; a < n; ++a) {
      cost(a, n + a) = 1.0;
      if ((*next)[members[a]] >= 0) continue;
      const Tracklet& ta = all[members[a]];
      // The gap counts from where two cameras last fixed a: single-camera updates and
      // predictions after that do not show the object still there (a lost track coasts, or
      // follows a ghost box, while the carried object is already elsewhere).
      const TrajectoryPoint& last = LastFixed(ta);
      for (int b = 0; b < n; ++b) {
        const Tracklet& tb = all[members[b]];
        if (a == b || (*previous)[members[b]] >= 0) continue;
        // b continues a: starts after a started, ends after a ended, within the gap limits.
        if (tb.points.front().frame <= ta.points.front().frame || tb.points.back().frame <= ta.points.back().frame)
          continue;
        const int gap = tb.points.front().frame - last.frame;
        if (gap > max_gap_frames || -gap > max_overlap_frames) continue;
        const TrajectoryPoint& end = gap >= 0 ? last : PointAtOrBefore(ta, tb.points.front().frame);
        const double d = (tb.points.front().position_in_world - end.position_in_world).norm();
        const double reach = options.distance_m + options.speed_m_per_s * std::max(0, gap) / fps;
        if (!(d <= reach)) continue;
        cost(a, b) = d / reach;
      }
    }
    const std::vector<int> match = MinCostAssignment(cost);
    for (int a = 0; a < n; ++a) {
      if (match[a] < 0 || match[a] >= n) continue;
      (*next)[members[a]] = members[match[a]];
      (*previous)[members[match[a]]] = members[a];
      ++links;
    }
  }
  return links;
}

}  // namespace

TrackletLinkReport LinkTracklets(const TrackletLinkOptions& options, double fps, std::vector<Tracklet>* tracklets) {
  TrackletLinkReport report;
  std::vector<Tracklet>& all = *tracklets;
  if (!options.enabled || all.size() < 2) return report;
  MVTRACK_CHECK(fps > 0.0);
  std::map<std::string, std::vector<int>> by_class;
  int first_frame = std::numeric_limits<int>::max(), last_frame = std::numeric_limits<int>::min();
  for (int i = 0; i < static_cast<int>(all.size()); ++i) {
    if (all[i].points.empty()) continue;
    by_class[all[i].class_name].push_back(i);
    first_frame = std::min(first_frame, all[i].points.front().frame);
    last_frame = std::max(last_frame, all[i].points.back().frame);
  }
  std::vector<int> next(all.size(), -1), previous(all.size(), -1);
  double max_gap_frames = options.max_gap_s * fps;
  LinkRound(options, fps, max_gap_frames, by_class, all, &next, &previous);
  // Doubling rounds until a round's gap spans every tracklet (a gap of 0 cannot double).
  while (options.longer_gaps && max_gap_frames > 0.0 && max_gap_frames < last_frame - first_frame) {
    max_gap_frames *= 2.0;
    report.links_longer_gaps += LinkRound(options, fps, max_gap_frames, by_class, all, &next, &previous);
  }

  // Chains from their first tracklet (a chain's links all start later, so none is a cycle).
  std::vector<Tracklet> out;
  for (int i = 0; i < static_cast<int>(all.size()); ++i) {
    if (previous[i] >= 0) continue;
    Tracklet joined = std::move(all[i]);
    for (int j = next[i]; j >= 0; j = next[j]) {
      // What the earlier tracklet estimated after two cameras last fixed it goes too: the
      // link says the object was on its way to the later start by then.
      const int start = std::min(all[j].points.front().frame, LastFixed(joined).frame + 1);
      while (!joined.points.empty() && joined.points.back().frame >= start) joined.points.pop_back();
      joined.points.insert(joined.points.end(), all[j].points.begin(), all[j].points.end());
      ++report.links;
    }
    out.push_back(std::move(joined));
  }
  std::stable_sort(out.begin(), out.end(), [](const Tracklet& a, const Tracklet& b) {
    return a.points.empty() ? false : b.points.empty() ? true : a.points.front().frame < b.points.front().frame;
  });
  for (int i = 0; i < static_cast<int>(out.size()); ++i) out[i].id = i;
  all = std::move(out);
  return report;
}

}  // namespace mvtrack
