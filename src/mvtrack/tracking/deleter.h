#pragma once
// The deleter component: the rules that end a track, each its own, chosen by
// `tracking.ending.rules`:
//   missed          no camera measured it for max_missed_s;
//   single_camera   no two cameras measured it in one frame for max_single_camera_s: depth is
//                   observed only by two, and a track one camera kept alive that long has no
//                   position along that camera's ray any more. The clock stops while the track
//                   rests (the resting model of rest_move is the likelier), one camera measures
//                   it and at most max_cameras_missing_at_rest of the other cameras that have
//                   it in their image (and detected anything in the frame) miss it: a resting
//                   object keeps the depth the two-camera frames gave it;
//   outside_volume  it is further than the volume's end_margin_m outside the tracking volume;
//   uncertain       its position sigma (sqrt of the covariance trace) exceeds max_position_sigma_m;
//   behind_camera   a camera measured a point behind itself: the update pulled the track
//                   through the camera's centre, a depth its pixel cannot tell.
// A track ended by a rule keeps its good part: to its last measurement (missed, single
// camera) or to the frame before (the others). Finished tracks measured by
// min_measured_cameras cameras for less than min_measured_s in all are not written.

#include <cstdint>
#include <span>
#include <vector>

#include "mvtrack/camera/camera.h"
#include "mvtrack/tracking/track.h"
#include "mvtrack/tracking/tracking_volume.h"
#include "mvtrack/util/options_yaml.h"

namespace mvtrack {

enum class EndRule { kMissed, kSingleCamera, kOutsideVolume, kUncertain, kBehindCamera };
inline constexpr EnumName<EndRule> kEndRuleNames[] = {{EndRule::kMissed, "missed"},
                                                      {EndRule::kSingleCamera, "single_camera"},
                                                      {EndRule::kOutsideVolume, "outside_volume"},
                                                      {EndRule::kUncertain, "uncertain"},
                                                      {EndRule::kBehindCamera, "behind_camera"}};
constexpr std::span<const EnumName<EndRule>> EnumNames(EndRule) { return kEndRuleNames; }

// `tracking: ending:`.
struct EndingOptions {
  std::vector<EndRule> rules = {EndRule::kMissed, EndRule::kSingleCamera, EndRule::kOutsideVolume,
                                EndRule::kUncertain, EndRule::kBehindCamera};
  // A hand hides a carried object for up to a few seconds.
  double max_missed_s = 3.3333333333333335;
  double max_single_camera_s = 2.0;
  // The person handling things hides a resting object from one side at a time (the body from
  // one camera, a hand from another). A resting object that two or more of the cameras that
  // have it in view miss at once, while a third still sees something there, has most likely
  // been taken away: counting on, its track does not outlive it. -1: the clock never stops.
  int max_cameras_missing_at_rest = 1;
  // Beyond 1.5 m of uncertainty a position says nothing about a room-sized scene.
  double max_position_sigma_m = 1.5;
  // A second of two-camera measurements tells an object from a coincidence of rays.
  double min_measured_s = 1.0;
  // What counts as a measured frame for min_measured_s: 2, frames in which two or more cameras
  // fixed the track's depth; 1, any measured frame (the paper's).
  int min_measured_cameras = 2;

  bool Has(EndRule rule) const;

  template <typename V>
  void VisitFields(V& v) {
    v("rules", rules, "the end rules that apply, of missed, single_camera, outside_volume, uncertain, behind_camera");
    v("max_missed_s", max_missed_s, "missed: a track without any measurement for this long ends [s]");
    v("max_single_camera_s", max_single_camera_s, "single_camera: a track without two cameras measuring it in one frame for this long ends [s]");
    v("max_cameras_missing_at_rest", max_cameras_missing_at_rest, "single_camera: the clock stops while the track rests, one camera measures it and at most this many other cameras that have it in view miss it (-1: never stops) [cameras]");
    v("max_position_sigma_m", max_position_sigma_m, "uncertain: a track whose position sigma (sqrt of the covariance trace) exceeds this ends [m]");
    v("min_measured_s", min_measured_s, "tracks measured (see min_measured_cameras) for less than this in total are dropped [s]");
    v("min_measured_cameras", min_measured_cameras, "a frame counts as measured for min_measured_s when this many cameras updated the track (1 or 2)");
  }
  // Throws OptionError for values out of range.
  void Check() const;
};

class Deleter {
 public:
  Deleter(const EndingOptions& options, double fps);

  const EndingOptions& options() const { return options_; }

  // After each update of `track` by `camera` (behind_camera).
  void AfterUpdate(const Camera& camera, Track* track);
  // After the frame's updates: outside_volume and uncertain.
  void EndInvalid(int frame, const TrackingVolume& volume, std::vector<Track>* tracks);
  // After the frame's updates of `track` (its counts recorded): whether the single_camera
  // clock counts this frame (see the rule above). `working_cameras`: bits (CameraBit) of the
  // cameras with any detection in the frame; a camera without is blind, not missing it.
  void ClockSingleCamera(std::span<const Camera> cameras, uint64_t working_cameras, Track* track) const;
  // At the end of the frame: missed and single_camera.
  void EndLost(int frame, std::vector<Track>* tracks);
  // Whether a finished track was measured long enough to be written (counts those that were not).
  bool LongEnough(const Track& track);
  // Whether a track has been measured by two cameras for min_measured_s (its innovations are
  // no longer its own birth error).
  bool Established(const Track& track) const { return track.num_multi_camera_frames >= min_measured_frames_; }

  struct Counts {
    int missed = 0, single_camera = 0, outside_volume = 0, uncertain = 0, behind_camera = 0;
    int too_short = 0;  // measured for less than min_measured_s
  };
  const Counts& counts() const { return counts_; }

 private:
  EndingOptions options_;
  bool missed_, single_camera_, outside_volume_, uncertain_, behind_camera_;
  int max_missed_frames_, max_single_camera_frames_, min_measured_frames_;
  Counts counts_;
};

}  // namespace mvtrack
