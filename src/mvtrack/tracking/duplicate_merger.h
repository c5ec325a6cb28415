#pragma once
// The duplicate merger component: two tracks of one class closer than the class's duplicate
// distance are one object. A young one (born within young_track_s, near an older track) is
// deleted at once; tracks of any age that stay that close for merge_after_s are merged: one of
// them ends, keeping its part before they met. Which one: the one that came there, when one
// moved by more than the duplicate distance beyond the other's movement in the merge_after_s
// before they met and since (a carried object's track that slid onto a resting object of its
// class must not take the resting one's identity); otherwise the one measured by two cameras
// in fewer frames.

#include <vector>

#include <Eigen/Core>

#include "mvtrack/io/scene_config.h"
#include "mvtrack/tracking/track.h"

namespace mvtrack {

// `tracking: duplicates:`.
struct DuplicateOptions {
  bool enabled = true;
  // A track born within this long near an older one of its class is the older one's
  // duplicate (a second box of one object, a ray pair that met by chance).
  double young_track_s = 2.0;
  // Two tableware objects of one class do not stand within 5 cm of each other's centres; a
  // unique class's two tracks are one object within 30 cm.
  double merge_distance_m = 0.05;
  double unique_merge_distance_m = 0.3;
  double merge_after_s = 1.0;

  template <typename V>
  void VisitFields(V& v) {
    v("enabled", enabled, "delete and merge duplicate tracks (false: the paper's, which kept them)");
    v("young_track_s", young_track_s, "a track younger than this near an older one of its class is deleted [s]");
    v("merge_distance_m", merge_distance_m, "tracks of a class with several instances this close are duplicates [m]");
    v("unique_merge_distance_m", unique_merge_distance_m, "tracks of a unique class this close are duplicates [m]");
    v("merge_after_s", merge_after_s, "duplicates of any age that stay close this long are merged into the better-supported one [s]");
  }
  // Throws OptionError for values out of range.
  void Check() const;
};

class DuplicateMerger {
 public:
  DuplicateMerger(const DuplicateOptions& options, const std::vector<ClassConfig>& classes, double fps);

  // Deletes young duplicates from `tracks` (alive, in birth order) and ends merged ones.
  void Merge(int frame, std::vector<Track>* tracks);

  struct Counts {
    int deleted = 0;  // young tracks near an older one of their class
    int merged = 0;   // ended as the duplicate of another track
  };
  const Counts& counts() const { return counts_; }

 private:
  DuplicateOptions options_;
  std::vector<bool> unique_;
  int young_track_frames_, merge_after_frames_;
  Counts counts_;
  // Per-frame buffers.
  std::vector<Eigen::Vector3d> positions_;
  std::vector<char> remove_;
};

}  // namespace mvtrack
