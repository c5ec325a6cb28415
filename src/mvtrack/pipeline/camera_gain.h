#pragma once
// `mvtrack evaluate --camera-gain <camera>`: what one camera adds to a trial's tracking. The
// trial is tracked again in memory without the camera (the same config, the same other
// cameras) and both results are scored against the truth; with a truth that says which
// cameras see each object (groundtruth.csv's `seen_by`, simulated trials with a moving
// camera), also the object-frames the trial's stationary cameras cover poorly (fewer than two
// of them see the object) and the camera sees: the share tracked within `within_m`, and of
// those the share the camera's detector found.

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "mvtrack/evaluation/evaluate.h"
#include "mvtrack/io/ground_truth.h"
#include "mvtrack/io/scene_config.h"
#include "mvtrack/io/trajectories.h"
#include "mvtrack/io/trial.h"

namespace mvtrack {

// Object-frames of a kind and how many a track of their class was within the distance of.
struct CoverageShare {
  int64_t object_frames = 0;
  int64_t tracked_within = 0;
  double Share() const { return object_frames > 0 ? static_cast<double>(tracked_within) / object_frames : 0.0; }
};

struct CameraGainReport {
  std::string camera;
  std::vector<std::string> stationary_cameras;  // the trial's, besides `camera`
  EvaluationReport with;     // the trial's trajectories file
  EvaluationReport without;  // tracked again without the camera
  double within_m = 0.05;
  bool has_visibility = false;  // the truth has seen_by
  // Fewer than two stationary cameras see the object, `camera` does: tracked with / without it.
  CoverageShare poorly_covered_seen_with, poorly_covered_seen_without;
  // ... and `camera` detected it: a box of its tracked class (merged classes alike) holds the
  // projection of its position (at that frame's pose, for a moving camera). What a tracker can
  // use at most of the shares above: a detector that misses the object leaves nothing to track.
  CoverageShare poorly_covered_detected_with, poorly_covered_detected_without;
  // Fewer than two stationary cameras see the object, whoever else does.
  CoverageShare poorly_covered_with, poorly_covered_without;
  std::string ToText() const;
};

// The share of `truth` rows selected by `select` that a tracklet point of the same (merged)
// class is within `within_m` of in the same frame.
CoverageShare TrackedWithin(const std::vector<GroundTruthRow>& truth, const std::vector<Tracklet>& tracklets,
                            const SceneConfig& scene, double within_m,
                            const std::function<bool(const GroundTruthRow&)>& select);

// Throws FileError without trajectories or truth, DataError when `camera` is not one of the
// trial's tracked cameras.
CameraGainReport EvaluateCameraGain(const RigConfig& config, const TrialFiles& trial, const std::string& camera,
                                    const EvaluationOptions& options);
CameraGainReport EvaluateCameraGain(const RigConfig& config, const std::filesystem::path& trial_dir,
                                    const std::string& camera, const EvaluationOptions& options);

}  // namespace mvtrack
