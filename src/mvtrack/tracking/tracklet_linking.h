#pragma once
// Linking tracklets of one object (issue 14, "one object, one track"): an object the tracker
// lost for a while (carried through a hand, occluded, a person behind another) comes back as a
// new track. A tracklet that ends and one of the same class that starts soon after, near
// where the first one was, are joined into one tracklet: the end of each tracklet is matched
// to the start of another by a minimum-cost assignment on their distance, relative to how
// far the object could have gone in the gap. The gap counts from the earlier tracklet's last
// point that two cameras measured: after that a lost track only coasts or follows one camera's
// boxes (a ghost, a neighbour), while the carried object is already elsewhere, and those
// points are dropped from the joined tracklet. Only the identity changes: every point written
// is a point the tracker estimated (an overlap keeps the later tracklet's points), and the
// gap stays a gap, except where the object is at one place before and after it
// (fill_gaps_at_rest): tableware that did not move is written there, its points interpolated
// and marked as measured by no camera.

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "mvtrack/io/trajectories.h"

namespace mvtrack {

// `tracking: linking:`.
struct TrackletLinkOptions {
  bool enabled = true;
  // Defaults for objects handled at a table: hidden by a hand or carried for up to 10 s,
  // coming back within 20 cm plus the reach of a hand moving them at up to 1.5 m/s (a hand
  // carrying tableware across a table).
  double max_gap_s = 10.0;        // longest gap between an end and a start
  double max_overlap_s = 1.0;     // a start may come this long before the end (a duplicate born early)
  double distance_m = 0.2;        // largest end-to-start distance at no gap
  double speed_m_per_s = 1.5;     // ... growing by this per second of gap
  // Tableware is not created or destroyed in the scene: an object lost for longer than
  // max_gap_s (carried where one camera alone sees it, left where no two cameras do) still
  // comes back as a later tracklet of its class. Links are decided shortest gap first, since
  // an object lost for a moment is more surely the one found again close by: every link within
  // max_gap_s, then, among the tracklets left, within twice that, four times, ... to the end.
  bool longer_gaps = true;
  // Tableware does not move by itself: an object joined across a gap that is at one place
  // before and after it (the end and the start within their covariances, 99 %) stayed there,
  // hidden or missed by the detector, and is written there through the gap, in the frames
  // between sightings of it there (gap_evidence.h) at most ending.max_missed_s apart.
  bool fill_gaps_at_rest = true;

  template <typename V>
  void VisitFields(V& v) {
    v("enabled", enabled, "join a tracklet that ends to one of its class that starts soon after nearby (one object, one id)");
    v("max_gap_s", max_gap_s, "longest gap between the tracklets joined [s]");
    v("max_overlap_s", max_overlap_s, "the later tracklet may start this long before the earlier one ends [s]");
    v("distance_m", distance_m, "largest distance from the earlier tracklet's end to the later one's start at no gap [m]");
    v("speed_m_per_s", speed_m_per_s, "... growing by this per second of gap [m/s]");
    v("longer_gaps", longer_gaps, "then join the tracklets left over gaps of twice max_gap_s, four times, ... to the end, shortest gaps first (objects are not created or destroyed in the scene)");
    v("fill_gaps_at_rest", fill_gaps_at_rest, "write a joined object through its gap where it is at one place before and after it (the end and the start within their covariances, 99 %): it stayed there, hidden or missed; only between sightings there (a box of its class that at most ending.max_cameras_missing_at_rest other cameras looking there miss) at most ending.max_missed_s apart (points interpolated, num_cameras 0)");
  }
  void Check() const;
};

struct TrackletLinkReport {
  int links = 0;             // tracklets joined onto an earlier one
  int links_longer_gaps = 0;  // ... of them over a gap longer than max_gap_s (longer_gaps)
  int gaps_filled = 0;        // ... of them at one place, written through the gap (fill_gaps_at_rest)
};

// A joined object at one place before and after a gap (fill_gaps_at_rest), and what the
// detections say of it there.
struct RestingGap {
  std::string class_name;
  Eigen::Vector3d position_in_world = Eigen::Vector3d::Zero();
  int begin = 0, end = 0;  // the gap's frames [begin, end)
  std::vector<char> seen;  // per gap frame: some camera detected the class at that place
};
// Sets each gap's `seen` (one entry per frame of [begin, end)).
using GapEvidence = std::function<void(std::vector<RestingGap>* gaps)>;

// Joins tracklets of one class per the options; `tracklets` keeps its order of first frame
// (ids renumbered 0..n-1). `fps` converts the options' seconds to frames. With `evidence`, a gap
// at one place is written only between two sightings there at most `reach_s` apart (frames some
// camera saw the object in, and the gap's ends): the tracker's own rule, under which a track
// coasts that long between measurements (tracking.ending.max_missed_s); without, through the
// whole gap.
TrackletLinkReport LinkTracklets(const TrackletLinkOptions& options, double fps, std::vector<Tracklet>* tracklets,
                                 const GapEvidence& evidence = {}, double reach_s = 0.0);

}  // namespace mvtrack
