#include "mvtrack/tracking/tracklet_linking.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include <Eigen/Cholesky>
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

// A displacement this unlikely under the two points' covariances (chi-square, 3 dof, 99 %) is a
// move; below it, the two are one place.
constexpr double kSamePlaceChi2 = 11.345;

// Whether `a` and `b` are one place within their uncertainty.
bool SamePlace(const TrajectoryPoint& a, const TrajectoryPoint& b) {
  const Eigen::Vector3d d = b.position_in_world - a.position_in_world;
  const Eigen::LDLT<Eigen::Matrix3d> s(a.covariance_m2 + b.covariance_m2);
  if (s.info() != Eigen::Success || !(s.vectorD().minCoeff() > 0.0)) return false;
  return d.dot(s.solve(d)) <= kSamePlaceChi2;
}

// A gap at one place in tracklet `tracklet` of the output, between `from` and `to`.
struct Fill {
  int tracklet;
  TrajectoryPoint from, to;
  int begin() const { return from.frame + 1; }
  int end() const { return to.frame; }
};

// Writes each fill's frames that lie between two sightings at most `reach_frames` apart (the
// frames `evidence` saw the object in, and the gap's ends), as a live track coasts between two
// measurements (without evidence every frame is a sighting): positions and covariances interpolated
// linearly, num_cameras 0 (no camera measured them). Returns the gaps written into.
int FillGaps(const std::vector<Fill>& fills, const GapEvidence& evidence, int reach_frames,
             std::vector<Tracklet>* tracklets) {
  std::vector<RestingGap> gaps;
  for (const Fill& fill : fills)
    gaps.push_back({(*tracklets)[fill.tracklet].class_name,
                    0.5 * (fill.from.position_in_world + fill.to.position_in_world), fill.begin(), fill.end(),
                    std::vector<char>(static_cast<size_t>(fill.end() - fill.begin()), 1)});
  if (evidence && !gaps.empty()) evidence(&gaps);
  int filled = 0;
  for (size_t g = 0; g < fills.size(); ++g) {
    const Fill& fill = fills[g];
    const RestingGap& gap = gaps[g];
    std::vector<TrajectoryPoint>& points = (*tracklets)[fill.tracklet].points;
    const size_t before = points.size();
    const double span = fill.to.frame - fill.from.frame;
    const auto write = [&](int f) {
      const double u = (f - fill.from.frame) / span;
      TrajectoryPoint p;
      p.frame = f;
      p.position_in_world = (1.0 - u) * fill.from.position_in_world + u * fill.to.position_in_world;
      p.covariance_m2 = (1.0 - u) * fill.from.covariance_m2 + u * fill.to.covariance_m2;
      p.num_cameras = 0;
      points.push_back(p);
    };
    // Between consecutive sightings (the ends at frames begin - 1 and end count), if close enough.
    for (int f = gap.begin, previous = gap.begin - 1; f <= gap.end; ++f) {
      if (f < gap.end && !gap.seen[static_cast<size_t>(f - gap.begin)]) continue;
      if (f - previous <= reach_frames)
        for (int k = previous + 1; k < f; ++k) write(k);
      if (f < gap.end) write(f);
      previous = f;
    }
    if (points.size() == before) continue;
    ++filled;
    // The points before are in order, and so are the written ones, all after the earlier piece.
    std::inplace_merge(points.begin(), points.begin() + static_cast<std::ptrdiff_t>(before), points.end(),
                       [](const TrajectoryPoint& a, const TrajectoryPoint& b) { return a.frame < b.frame; });
  }
  return filled;
}

// The tracklet's point at `frame`, if it has one.
const TrajectoryPoint* PointAt(const Tracklet& t, int frame) {
  auto it = std::lower_bound(t.points.begin(), t.points.end(), frame,
                             [](const TrajectoryPoint& p, int f) { return p.frame < f; });
  return it != t.points.end() && it->frame == frame ? &*it : nullptr;
}

// A filled point where another tracklet of its class is at that place in that frame is
// dropped: the object was seen there after all, as another identity, and writing it twice
// would count it twice.
void DropFillsAtOthers(const std::vector<Fill>& fills, std::vector<Tracklet>* tracklets) {
  std::vector<Tracklet>& all = *tracklets;
  for (const Fill& fill : fills) {
    Tracklet& t = all[fill.tracklet];
    std::vector<int> drop;
    for (const Tracklet& other : all) {
      if (&other == &t || other.class_name != t.class_name || other.points.empty() ||
          other.points.back().frame < fill.begin() || other.points.front().frame >= fill.end())
        continue;
      for (int f = std::max(fill.begin(), other.points.front().frame); f < fill.end(); ++f) {
        const TrajectoryPoint* mine = PointAt(t, f);
        const TrajectoryPoint* theirs = PointAt(other, f);
        if (mine && theirs && SamePlace(*mine, *theirs)) drop.push_back(f);
      }
    }
    if (drop.empty()) continue;
    std::sort(drop.begin(), drop.end());
    std::erase_if(t.points, [&](const TrajectoryPoint& p) {
      return p.frame >= fill.begin() && p.frame < fill.end() && std::binary_search(drop.begin(), drop.end(), p.frame);
    });
  }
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

TrackletLinkReport LinkTracklets(const TrackletLinkOptions& options, double fps, std::vector<Tracklet>* tracklets,
                                 const GapEvidence& evidence, double reach_s) {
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
  std::vector<Fill> fills;
  for (int i = 0; i < static_cast<int>(all.size()); ++i) {
    if (previous[i] >= 0) continue;
    Tracklet joined = std::move(all[i]);
    for (int j = next[i]; j >= 0; j = next[j]) {
      // What the earlier tracklet estimated after two cameras last fixed it goes too: the
      // link says the object was on its way to the later start by then.
      const TrajectoryPoint fixed = LastFixed(joined);
      const int start = std::min(all[j].points.front().frame, fixed.frame + 1);
      while (!joined.points.empty() && joined.points.back().frame >= start) joined.points.pop_back();
      if (options.fill_gaps_at_rest && SamePlace(fixed, all[j].points.front()) &&
          all[j].points.front().frame > fixed.frame + 1)
        fills.push_back({static_cast<int>(out.size()), fixed, all[j].points.front()});
      joined.points.insert(joined.points.end(), all[j].points.begin(), all[j].points.end());
      ++report.links;
    }
    out.push_back(std::move(joined));
  }
  report.gaps_filled = FillGaps(fills, evidence, static_cast<int>(std::lround(reach_s * fps)), &out);
  DropFillsAtOthers(fills, &out);
  std::stable_sort(out.begin(), out.end(), [](const Tracklet& a, const Tracklet& b) {
    return a.points.empty() ? false : b.points.empty() ? true : a.points.front().frame < b.points.front().frame;
  });
  for (int i = 0; i < static_cast<int>(out.size()); ++i) out[i].id = i;
  all = std::move(out);
  return report;
}

}  // namespace mvtrack
