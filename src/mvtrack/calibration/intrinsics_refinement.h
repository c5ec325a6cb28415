#pragma once
// The rig's intrinsics refined over many trials (`mvtrack calibrate --refine-intrinsics`): one
// Levenberg-Marquardt problem over every trial's annotations, each trial with its own camera
// poses and landmark-group offsets (with their priors), each camera's f (or fx, fy), k1, k2 (and
// optionally cx, cy) shared over the trials. The stationary cameras see 4–9 mostly coplanar
// points per trial, so observability is checked, not assumed: a camera solved in too few
// trials or with too few points is held at the config's intrinsics; one whose refined values
// come with standard deviations above the options' limits is solved too (so that its misfit
// does not bias the shared offsets) but keeps the config's values; the reasons are in the result.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "mvtrack/calibration/calibration_options.h"
#include "mvtrack/camera/models.h"
#include "mvtrack/io/annotations.h"
#include "mvtrack/io/scene_config.h"

namespace mvtrack {

struct TrialAnnotations {
  std::string name;  // for messages and the report, e.g. "s028t01"
  ImageAnnotations annotations;
};

struct CameraIntrinsicsRefinement {
  std::string camera;
  bool refined = false;
  std::string held_reason;  // why the config's intrinsics were kept, when !refined
  int num_trials = 0;       // trials in which the camera was solved
  int num_points = 0;       // annotated points over those trials
  Intrinsics before;
  Intrinsics after;         // == before when !refined
  // 1-sigma of [fx, fy, cx, cy, k1, k2] from the joint covariance scaled by
  // annotation_sigma_px (0 for a parameter held fixed); nullopt when not refined.
  std::optional<std::array<double, 6>> sigma;
};

struct TrialRefinement {
  std::string name;
  int num_cameras = 0;
  int num_points = 0;
  double rms_before_px = 0.0;  // per-trial calibration with the config's intrinsics
  double rms_after_px = 0.0;   // the joint solution with the refined intrinsics
};

struct IntrinsicsRefinementResult {
  std::vector<CameraIntrinsicsRefinement> cameras;  // scene order
  std::vector<TrialRefinement> trials;              // trials used, input order
  std::vector<std::string> warnings;                // trials left out, cameras held
  int num_rounds = 0;                               // joint solves (2 when the RMS after needs a re-fit)
  double rms_before_px = 0.0;                       // over all trials' points
  double rms_after_px = 0.0;

  int NumRefined() const;
  // `scene` with the refined cameras' intrinsics replaced.
  SceneConfig Apply(const SceneConfig& scene) const;
};

// Throws DataError when the annotations are invalid (as CalibrateTrial), when no trial can be
// calibrated, or when no camera's intrinsics are observable (the message lists each camera's
// reason). A trial whose per-trial calibration is rejected (RMS above max_rms_px) is left out
// with a warning.
IntrinsicsRefinementResult RefineIntrinsics(const SceneConfig& scene, const std::vector<TrialAnnotations>& trials,
                                            const CalibrationOptions& options);

}  // namespace mvtrack
