#pragma once
// Options of the 3D tracker (the rig config's `tracking:` section), one nested section per
// component, each documented where `mvtrack config show` prints it:
//
//   tracking:
//     input:        which detections are used (detection_source.h)
//     measurement:  what a detection measures and how well (measurement_model.h)
//     motion:       how a track moves (motion_model.h)
//     association:  which detection is which track (associator.h)
//     hypotheses:   deferred decisions, a beam of histories (beam_search.h)
//     initiation:   new tracks from rays that meet (initiator.h)
//     duplicates:   two tracks of one object (duplicate_merger.h)
//     ending:       the end rules (deleter.h)
//     volume:       where objects can be (tracking_volume.h)
//     linking:      one object, one tracklet (tracklet_linking.h)
//     smoothing:    the offline smoother (rts_smoother.h)
//     uncertainty:  what the written covariances hold (persistent_error.h)
//
// The paper's own configuration is a preset (configs/paper.yaml; `--paper-mode`). Durations
// are in seconds, so one config serves a 4 fps and a 60 fps rig alike. The flat keys of
// earlier releases are refused with their new place (RenamedKeys).

#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "mvtrack/tracking/associator.h"
#include "mvtrack/tracking/beam_search.h"
#include "mvtrack/tracking/deleter.h"
#include "mvtrack/tracking/detection_source.h"
#include "mvtrack/tracking/duplicate_merger.h"
#include "mvtrack/tracking/initiator.h"
#include "mvtrack/tracking/measurement_model.h"
#include "mvtrack/tracking/motion_model.h"
#include "mvtrack/tracking/persistent_error.h"
#include "mvtrack/tracking/rts_smoother.h"
#include "mvtrack/tracking/tracklet_linking.h"
#include "mvtrack/tracking/tracking_volume.h"
#include "mvtrack/util/options_yaml.h"

namespace mvtrack {

struct TrackerOptions {
  static constexpr const char* kSection = "tracking";  // rig config section
  InputOptions input;
  MeasurementOptions measurement;
  MotionOptions motion;
  AssociationOptions association;
  HypothesesOptions hypotheses;
  InitiationOptions initiation;
  DuplicateOptions duplicates;
  EndingOptions ending;
  TrackingVolumeOptions volume;
  TrackletLinkOptions linking;
  SmoothingOptions smoothing;
  UncertaintyOptions uncertainty;

  template <typename V>
  void VisitFields(V& v) {
    v("input", input, "which detections are used");
    v("measurement", measurement, "what a detection measures of a track, and how well");
    v("motion", motion, "how a track moves between frames");
    v("association", association, "which detection is which track");
    v("hypotheses", hypotheses, "deferred decisions: a beam of the likeliest histories of assignments");
    v("initiation", initiation, "new tracks from the rays of unused detections that meet");
    v("duplicates", duplicates, "two tracks of one object");
    v("ending", ending, "the rules that end a track");
    v("volume", volume, "the part of the world where objects can be");
    v("linking", linking, "joining the tracklets of an object the tracker lost for a while");
    v("smoothing", smoothing, "the offline smoother");
    v("uncertainty", uncertainty, "what the written covariances hold beyond the filter's");
  }
  // The flat keys of earlier releases and where each went.
  static std::span<const RenamedKey> RenamedKeys();

  // Throws OptionError for values out of range or options that cannot act together.
  void Check() const;
};

// `base` with the tracking section of the built-in preset `preset` applied over it (its own
// keys only): WithPreset(options, "paper") is what `--paper-mode` tracks with.
TrackerOptions WithPreset(const TrackerOptions& base, const std::string& preset);

// Fits `options` to a rig that gives `num_cameras` cameras (with poses and detections): a rule
// it can never meet is lowered to what it can (a class with several instances needs a third
// view by default; a two-camera rig has none, so it starts from two, as a unique class does),
// one line each for the log ("initiation.multi_class_min_cameras 3 -> 2: ..."). A key the
// user's own file sets to another value than the default is not changed: `where_set` (dotted
// key under `tracking.` -> "file:line", nullopt when the file does not set it) names it in the
// OptionError that says what to change. (A file that repeats the default, as a `mvtrack config
// show` dump does, is adapted like the default.)
// `num_moving` more cameras move (a head-worn camera): they see only where their wearer
// looks, so a default is lowered to what the stationary ones give everywhere (never below two
// views: one camera's ray fixes no depth), and a user's value is refused only beyond all of them.
std::vector<std::string> AdaptToRig(int num_cameras,
                                    const std::function<std::optional<std::string>(const std::string&)>& where_set,
                                    TrackerOptions* options, int num_moving = 0);

}  // namespace mvtrack
