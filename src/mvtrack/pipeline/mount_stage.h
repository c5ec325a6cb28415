#pragma once
// `mvtrack calibrate-mount`: the mount of each moving camera of a trial (io/moving_camera.h)
// from the trial itself, no clicks: the stationary cameras' tracks of objects at rest are the
// landmarks, the moving camera's detections of their class their images, the head's mocap
// poses the rest (calibration/mount_calibration.h). Writes `P.<camera>.mount.yaml`, which
// `mvtrack track` then uses, and a picture of the mount's drift over the trial.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "mvtrack/calibration/mount_calibration.h"
#include "mvtrack/io/annotations.h"
#include "mvtrack/io/camera_poses.h"
#include "mvtrack/io/moving_camera.h"
#include "mvtrack/io/scene_config.h"
#include "mvtrack/io/trajectories.h"
#include "mvtrack/io/trial.h"

namespace mvtrack {

// What an object at rest is, for the landmarks: every point of its track within `settled_s`
// before and after stays within `max_wander_m` of it (a resting object's track wanders by its
// noise only; one just put down or about to be lifted is still settling, and the wearer's head
// is turning towards or away from it then, so its error would look like a clock offset),
// measured by two cameras or more, with a position sigma below the limit.
struct RestingLandmarkRule {
  double max_wander_m = 0.02;
  double settled_s = 1.0;
  double max_sigma_m = 0.02;
};

// The resting points of `tracklets` as landmarks (class index of the scene's tracked classes).
// With `unsettled`, also, per frame (indexed by frame, grown as needed), a bit per tracked class
// (the first 64) that has a track there that is not at rest: a carried object, whose
// detections in the moving camera would be matched to a resting one of its class nearby (and
// the wearer's head follows it, so the mismatch would look like a clock offset).
std::vector<MountLandmark> RestingLandmarks(const std::vector<Tracklet>& tracklets, const SceneConfig& scene,
                                            const RestingLandmarkRule& rule,
                                            std::vector<uint64_t>* unsettled = nullptr);

// The mount against a simulated truth (`P.<camera>.mount.groundtruth.yaml`), over the frames.
struct MountTruthComparison {
  double rms_translation_m = 0.0;
  double rms_rotation_deg = 0.0;
  double max_translation_m = 0.0;
  double max_rotation_deg = 0.0;
  double time_offset_error_s = 0.0;
  // Largest error over the frames in units of the reported sigma (translation, rotation), and
  // the offset's.
  double worst_translation_sigmas = 0.0;
  double worst_rotation_sigmas = 0.0;
  double time_offset_sigmas = 0.0;
};
MountTruthComparison CompareMount(const CameraMount& estimate, const CameraMount& truth, double duration_s);

struct MountStageReport {
  std::string camera;
  CameraMount mount;
  MountCalibration calibration;
  int num_landmarks = 0;      // landmark-frames
  int num_observations = 0;   // detections of the moving camera offered
  int num_clicks = 0;         // landmark points clicked in its frames
  std::filesystem::path written;
  std::filesystem::path plot;
  std::optional<MountTruthComparison> truth;  // when the folder has a simulated truth
  double seconds_tracking = 0.0;
};

// The landmark points clicked in `camera`'s video frames (imageannotations.yaml, a moving
// camera's per-frame clicks), at the config's positions moved by the solved group offsets of
// `poses`. Throws DataError naming the file and line for an unknown group or point.
std::vector<MountClick> ClickedLandmarks(const SceneConfig& scene, const ImageAnnotations& annotations,
                                         const std::string& camera, const CameraPoses& poses);

// Every moving camera of the config with detections or clicked frames in the trial (or only
// `camera` when not empty: a DataError when it has neither), from the detections of resting
// objects and the clicked PoV frames (`clicks_only`: from the clicked frames alone). Throws
// FileError / DataError with what is missing (no moving camera, no mocap file, no body, too few
// landmarks); nothing is written for a camera whose calibration fails.
std::vector<MountStageReport> CalibrateMountTrialFolder(const RigConfig& config, const TrialFiles& trial,
                                                        const std::string& camera = "", bool clicks_only = false);
std::vector<MountStageReport> CalibrateMountTrialFolder(const RigConfig& config, const std::filesystem::path& dir,
                                                        const std::string& camera = "", bool clicks_only = false);

// What `mvtrack calibrate-mount` prints for one camera: the match, the clicks, the offset,
// the mount at t = 0 with its sigmas, the drift, the notes, the errors against a simulated
// truth, the files written.
std::string FormatMountStageReport(const MountStageReport& report);

}  // namespace mvtrack
