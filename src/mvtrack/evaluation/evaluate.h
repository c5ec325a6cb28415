#pragma once
// Scores 3D trajectories against ground truth with the tracking literature's metrics
// (conventions.md §8): CLEAR-MOT as py-motmetrics, IDF1, HOTA as TrackEval, all on 3D distance with a
// threshold in metres that every output states; plus position errors for resting and moving
// objects and the share of objects that end within a radius of their true final position.
//
// Class names of truth and tracks pass through the rig's class merges, so truth "salt"
// matches a track "salt/sugar"; pairs of different classes never match. With
// `classes` set, truth objects and tracklets of other classes are left out before anything
// is counted; with `ground_plane`, every distance (matching, MOTP, position errors, speeds)
// is taken in x, y alone. Only frames in the
// truth's range count; a truth object counts in the frames it is present, a track in the
// frames it has points.

#include <string>
#include <vector>

#include "mvtrack/evaluation/clear_mot.h"
#include "mvtrack/evaluation/error_anatomy.h"
#include "mvtrack/evaluation/hota.h"
#include "mvtrack/evaluation/identity.h"
#include "mvtrack/evaluation/position_errors.h"
#include "mvtrack/evaluation/sequence.h"
#include "mvtrack/io/scene_config.h"

namespace mvtrack {

// The `evaluation:` section of the rig config.
struct EvaluationOptions {
  static constexpr const char* kSection = "evaluation";  // rig config section
  double match_threshold_m = 0.15;           // CLEAR-MOT/IDF1 gate; HOTA similarity reaches 0 here
  double moving_speed_threshold_mps = 0.05;  // true speed above which an object counts as moving
  double final_position_radius_m = 0.05;     // "ends within" radius
  bool per_class = false;                    // also report every class on its own
  // Distances on the ground plane (x, y only): for truth that is a floor position, such as
  // WILDTRACK's, compared with tracks of a body's centre.
  bool ground_plane = false;
  // Only these (merged) classes count, on both sides; empty: every class.
  std::vector<std::string> classes;

  template <typename V>
  void VisitFields(V& v) {
    v("match_threshold_m", match_threshold_m,
      "CLEAR-MOT/IDF1 match distance; HOTA similarity reaches 0 here [m]");
    v("moving_speed_threshold_mps", moving_speed_threshold_mps,
      "true speed above which an object counts as moving [m/s]");
    v("final_position_radius_m", final_position_radius_m,
      "an object ends correctly within this of its true final position [m]");
    v("per_class", per_class, "also report every class on its own");
    v("ground_plane", ground_plane, "distances on the ground plane (x, y only), as WILDTRACK is scored");
    v("classes", classes, "score only these classes (empty: every tracked class)");
  }
  void Check() const;
};

// Every metric for one set of classes.
struct MetricSet {
  std::string class_name;  // "all" for the overall set
  int num_truth_objects = 0;
  int num_tracks = 0;  // tracklets with a point in the evaluated frames
  int num_truth_points = 0;
  int num_track_points = 0;
  ClearMotMetrics clear;
  IdentityMetrics identity;
  HotaMetrics hota;
  PositionErrorMetrics positions;
  ErrorAnatomy errors;  // where the FN and FP are
};

struct EvaluationReport {
  EvaluationOptions options;
  double fps = 30.0;
  int first_frame = 0;  // the truth's frame range
  int last_frame = -1;
  MetricSet overall;
  std::vector<MetricSet> per_class;  // by class name; filled when options.per_class

  // An aligned, readable table; states the threshold.
  std::string ToText() const;
  // One JSON object (NaN written as null); states the threshold.
  std::string ToJson() const;
};

// Computes every metric on a built sequence (all its classes together).
MetricSet ComputeMetricSet(const EvalSequence& sequence, const EvaluationOptions& options);

EvaluationReport EvaluateTrajectories(const std::vector<GroundTruthRow>& truth,
                                      const std::vector<Tracklet>& tracklets, const ClassMergeFunction& merge,
                                      double fps, const EvaluationOptions& options);
// Merges classes and takes the frame rate from the scene.
EvaluationReport EvaluateTrajectories(const std::vector<GroundTruthRow>& truth,
                                      const std::vector<Tracklet>& tracklets, const SceneConfig& scene,
                                      const EvaluationOptions& options);

}  // namespace mvtrack
