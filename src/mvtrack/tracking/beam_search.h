#pragma once
// The beam search over histories (tracking.hypotheses.count > 1): each frame, every kept
// history of association choices (a whole tracker) is processed with each camera's best
// assignment and, once per assignment whose second best is within `margin`, with that one
// instead; the `count` likeliest children are kept, less a child whose live tracks are those
// of a likelier kept one in nearly the same states (`merge_chi2`): its future would be the
// same, and the beam keeps room for histories that differ. The history of every best
// assignment is never pruned, so the result is never less likely than deciding at once.
//
// A history's cost is twice its negative log-likelihood ratio against all detections being
// clutter: the pairs' costs (associator.h), which cameras detected each track (AddDetectionCost),
// new tracks (new_track_cost) and two objects in one place (AddExclusionCost).

#include <cstdint>
#include <memory>
#include <vector>

#include "mvtrack/camera/camera.h"
#include "mvtrack/tracking/detection_source.h"
#include "mvtrack/tracking/measurement_model.h"
#include "mvtrack/tracking/track.h"
#include "mvtrack/util/options_yaml.h"
#include "mvtrack/util/timer.h"

namespace mvtrack {

// `tracking: hypotheses:`. Every key but count acts only with count > 1.
struct HypothesesOptions {
  // 1: each camera's best assignment decides at once. N > 1: the N likeliest histories are
  // kept; time grows about N x (1 + branches).
  int count = 1;
  // A second best within 8 (squared Mahalanobis units: a 2.8-sigma difference) of the best
  // is a real alternative.
  double margin = 8.0;
  // Two histories whose tracks differ by 0.1 squared Mahalanobis units are one history.
  double merge_chi2 = 0.1;
  // How likely a camera detects an object in its image, in the open and behind a nearer one
  // of its class (whose predicted box overlaps it across).
  double detection_probability = 0.9;
  double occluded_detection_probability = 0.5;
  // What a new object costs a history (-2 ln of its prior odds).
  double new_track_cost = 20.0;
  // False detections of a class per camera and frame, spread over the image.
  double clutter_per_image = 1.0;
  // A detector's miss rate and false boxes differ by rig, crowd and detector (a people
  // detector misses 1-16 % of the people in view, and leaves 0.1-3.5 boxes a frame to no
  // track): with count > 1 a first pass that decides at once measures both on its established
  // tracks (sequence_statistics.h), and the histories are scored with those; the two values
  // above remain where the first pass has no established track in view.
  bool from_sequence = true;
  // Two objects of one class cannot stand in one place: a history in which two tracks'
  // centres are closer than exclusion_distance_m on the floor pays exclusion_cost (1 - d /
  // exclusion_distance_m)² per frame (twice the negative log of a soft hard-core prior).
  // 0: off (stacked tableware).
  double exclusion_distance_m = 0.0;
  double exclusion_cost = 20.0;

  template <typename V>
  void VisitFields(V& v) {
    v("count", count, "1: each camera's best assignment decides at once; N > 1: the N most likely histories of assignments are kept and the likeliest wins at the end (crowds; time grows about N x)");
    v("margin", margin, "a camera's second-best assignment within this cost of its best branches a history (squared Mahalanobis units)");
    v("merge_chi2", merge_chi2, "a history whose tracks all lie this close (squared Mahalanobis, position and velocity) to a likelier one's is the same and dropped, keeping the beam diverse (0: exact copies only)");
    v("detection_probability", detection_probability, "probability that a camera detects a track in its image (0..1)");
    v("occluded_detection_probability", occluded_detection_probability, "the same for a track behind a nearer one of its class there (0..1)");
    v("new_track_cost", new_track_cost, "what a new track costs a history (-2 ln of its prior odds; squared Mahalanobis units)");
    v("clutter_per_image", clutter_per_image, "false detections of a class per camera and frame expected, spread over the image");
    v("from_sequence", from_sequence, "with count > 1: detection_probability and clutter_per_image measured on the sequence by a first pass that decides at once (the values above where it has no established track in view)");
    v("exclusion_distance_m", exclusion_distance_m, "two tracks of a class closer than this on the floor are improbable (0: off; stacked objects) [m]");
    v("exclusion_cost", exclusion_cost, "what two tracks at one place cost a history per frame, falling as (1 - d / exclusion_distance_m)^2 (squared Mahalanobis units)");
  }
  // Throws OptionError for values out of range.
  void Check() const;
};

// Buffers the terms reuse between calls: they run for every child of every history, every frame.
struct HistoryScratch {
  std::vector<int> members;
  std::vector<LinearisedTrack> linearised;
  std::vector<double> depth_m;
  std::vector<Eigen::Vector2d> floor_positions;
  std::vector<int> floor_classes;
};

// The likelihood of which cameras detected each track: every live track in a camera's image
// pays -2 ln P_D when that camera updated it and -2 ln (1 - P_D) when not, with P_D lower for
// a track that may be hidden there (MayBeCutAtTheBottom). Adds each term to *cost in turn (the
// order of the sum is the history's).
void AddDetectionCost(const HypothesesOptions& options, const std::vector<Camera>& cameras,
                      const std::vector<ClassConfig>& classes, const MeasurementModel& measurement,
                      const std::vector<Track>& tracks, HistoryScratch* scratch, double* cost);
// The soft hard-core prior on the live tracks' horizontal positions (exclusion_distance_m),
// added to *cost pair by pair.
void AddExclusionCost(const HypothesesOptions& options, const std::vector<Track>& tracks, HistoryScratch* scratch,
                      double* cost);

// The terms above that a history adds in a frame, for the tracker's frame loop: none with
// count = 1 (deciding at once compares no histories).
class HistoryScorer {
 public:
  explicit HistoryScorer(const HypothesesOptions& options) : options_(options) {}

  // Whether histories are compared (count > 1).
  bool active() const { return options_.count > 1; }
  // After the frame's association: which cameras detected each track, two in one place.
  void AddFrameTerms(const std::vector<Camera>& cameras, const std::vector<ClassConfig>& classes,
                     const MeasurementModel& measurement, const std::vector<Track>& tracks, double* cost);
  // For each new track.
  void AddNewTrack(double* cost) const { *cost += options_.new_track_cost; }
  // Steps per chunk of a new track's history: with histories, small chunks, so that the copies
  // of a track share all but the chunk they write to (chunked_vector.h); 0: the default.
  size_t StepChunk() const { return active() ? kHistoryStepChunk : 0; }


 private:
  // A copy's first write copies this many steps at most (the default 1024 fills faster but
  // would copy a whole history per hypothesis).
  static constexpr size_t kHistoryStepChunk = 32;
  HypothesesOptions options_;
  HistoryScratch scratch_;
};

namespace tracker_internal {
class Tracker;

struct HypothesesResult {
  std::unique_ptr<Tracker> tracker;  // the likeliest history, fed every frame
  int64_t branches = 0;     // children that took a second best
  int64_t merged = 0;       // children dropped as the same as a likelier kept history
  double cost = 0.0;        // the chosen history's
  double greedy_cost = 0.0; // that of every camera's best assignment (count = 1)
  HypothesesResult();
  HypothesesResult(HypothesesResult&&) noexcept;
  HypothesesResult& operator=(HypothesesResult&&) noexcept;
  ~HypothesesResult();
};

// The beam search from `initial` (a tracker before the first frame) over the source's frames;
// with count = 1 the one history of every best assignment, without the search's costs.
HypothesesResult TrackWithHypotheses(const Tracker& initial, const DetectionSource& source,
                                     const HypothesesOptions& options, DetectionCounts* counts,
                                     ProgressReporter* progress);
}  // namespace tracker_internal

}  // namespace mvtrack
