#pragma once
// Hand-eye ("mount") calibration of a moving point-of-view (PoV) camera worn on a person's
// head: the camera's pose on the head's motion-capture rigid body, the mocap clock offset and
// a slow drift of the mount over the trial, from (b) the objects that the stationary cameras
// tracked while they rest (3D landmarks) and the PoV detector's boxes of their class, and/or
// (a) the rig's landmark points clicked in a few PoV video frames.
//
// Clicks: each is a known world point with its pixel in one frame (no association), whitened
// by click_sigma_px, under the same Cauchy loss, in every solve below. With detections the
// start is the grid search's (its one-frame offset grid over the whole window is what tells
// an offset outside the window). Without detections (use_detections false, or none with
// landmarks) the clicks alone are solved: PnP of the frame with the most clicks gives
// world_from_cam there, the mount follows from the head pose at each offset of the one-frame
// grid, the offset whose mount reprojects all clicks best starts the solve, and a prior of
// sigma time_offset_search_s holds the offset (one clicked frame cannot tell the offset from
// the mount: the covariance then says so); clicks whose RMS stays above 5 click sigmas are a
// DataError (a wrong clock window or a mis-clicked point).
//
// Model:
//   t_trial = frame / fps,  t_mocap = t_trial + time_offset_s
//   world_from_cam(frame) = world_from_head(t_mocap) * head_from_cam(t_trial)
//   world_from_head: the mocap PoseSeries (its own clock); a frame where PoseSeries::At gives
//     no pose is not used.
//   head_from_cam(t): knots every `drift_knot_spacing_s` over the trial, interpolated in time
//     (translation linearly, rotation by slerp, clamped at the ends). Consecutive knots follow
//     a random walk: their difference ~ N(0, (rate * dt)^2) per axis (translation in the head
//     frame, rotation as the rotation vector of R_{k+1} R_k^T), with rates
//     `drift_rate_m_per_min` and `drift_rate_deg_per_min`: an EEG cap's fabric slides slowly.
//     round(trial length / spacing) + 1 knots, evenly spread from t = 0 to the trial's end.
//     Drift off (spacing 0, or a trial shorter than half a spacing: one knot): one constant mount.
//   Pixel residual = observed box centre - ImgFromCam(cam_from_world * landmark), whitened by
//     S = sigma_px^2 I + J_px Sigma_landmark J_px^T (the landmark's covariance projected into
//     the image) and taken through a Cauchy loss at `robust_loss_sigmas` (whitened units).
//   The offset's sigma includes the mocap sample spacing's quantisation (spacing / sqrt(12)):
//     even through PoseSeries' smooth kernel, jittered samples leave a ripple of a sample's
//     period in the cost (all video frames fall at the same phase between samples).
//   Landmarks are associated only while they project into the image (grown by 10 %).
//
// Search (the nominal mount may be 10 cm and 20 degrees off, and several instances of a class
// make nearest-neighbour association at the nominal mostly wrong), see mount_calibration_search.cc:
//   1. on a subsample of frames, a coarse grid over rotation offsets of the mount (within
//      max_rotation_error_deg) jointly with a coarse grid over the clock offset, scored by the
//      truncated squared pixel distance of each detection to its nearest projected landmark of
//      the same class; local refinement (halving steps) of the best few candidates;
//   2. the clock offset on a grid of one video frame over the whole window (an edge optimum
//      throws DataError);
//   3. Ceres refinement of the constant mount and the offset with re-association under a
//      shrinking gate, then a final Mahalanobis gate;
//   4. the drift knots with the random-walk prior, re-associated; before the last solve the
//      offset is re-solved from starts one video frame apart (+-2) with the drift, keeping the
//      lowest truncated cost (step 2 ran with a constant mount, whose best may sit a frame off);
//   5. covariance: per parameter the larger of ceres::Covariance (scaled by the inliers'
//      variance factor when above 1) and the cluster-robust (sandwich) covariance with one
//      cluster per landmark object and knot interval: a resting object's landmark is off by the
//      same millimetres in every frame, so its detections are not independent.
// Association and solves are in mount_calibration_refine.cc. Bounded time: the grids have a
// fixed size and the refinement uses at most `max_refine_frames` frames (1-6 s for a 3-minute
// trial with drift, one core: docs/moving-camera.md). Deterministic: no threads, same
// input same output.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "mvtrack/camera/models.h"
#include "mvtrack/camera/pose_series.h"
#include "mvtrack/camera/rigid3.h"
#include "mvtrack/io/moving_camera.h"

namespace mvtrack {

// Rig config section `calibration: mount:`.
struct MountCalibrationOptions {
  double time_offset_search_s = 1.0;     // search the offset within nominal +- this
  double drift_knot_spacing_s = 20.0;    // 0: no drift (one constant mount)
  double drift_rate_m_per_min = 0.01;
  double drift_rate_deg_per_min = 1.0;
  double pixel_sigma_px = 2.0;           // box-centre noise of the PoV detector
  double max_rotation_error_deg = 25.0;  // how far the nominal mount may be off (search range)
  double max_translation_error_m = 0.15;
  // PoV detections below this confidence are mostly false positives: they only dilute the
  // association.
  double min_confidence = 0.3;
  // Frames (evenly spread over the trial) scored by the coarse search: enough views of the
  // table from around it, few enough to keep the grid search bounded in time.
  int search_frames = 120;
  // Step of the coarse rotation grid. The truncation radius of its score follows from it
  // (f * tan(step)); it is widened automatically so that the grid has at most 17^3 points.
  double coarse_rotation_step_deg = 5.0;
  // Step of the coarse clock-offset grid: head turns of up to ~60 deg/s move the view by a few
  // degrees within half a step, inside the coarse score's truncation radius.
  double coarse_time_step_s = 0.1;
  // Frames used by the refinement, spread evenly: consecutive video frames' detection errors
  // are correlated (the same box bias while the view hardly changes), so more frames add time
  // rather than information.
  int max_refine_frames = 1200;
  // Final association gate (Mahalanobis distance of observation and projected landmark).
  double inlier_gate_sigmas = 4.0;
  // Scale of the Cauchy loss on the whitened residuals: false associations that pass the gate.
  double robust_loss_sigmas = 3.0;
  // Fewer inliers than this: the mount is not determined (DataError). Clicks count as inliers.
  int min_inliers = 50;
  // A person clicks a landmark corner within about a pixel or two of where it is.
  double click_sigma_px = 2.0;
  // false: only the clicked PoV frames (a), even where detections and landmarks are given.
  bool use_detections = true;

  template <typename V>
  void VisitFields(V& v) {
    v("time_offset_search_s", time_offset_search_s, "search the mocap clock offset within nominal +- this [s]");
    v("drift_knot_spacing_s", drift_knot_spacing_s, "time between drift knots of the mount; 0: no drift [s]");
    v("drift_rate_m_per_min", drift_rate_m_per_min, "random-walk rate of the mount's translation per axis [m/min]");
    v("drift_rate_deg_per_min", drift_rate_deg_per_min, "random-walk rate of the mount's rotation per axis [deg/min]");
    v("pixel_sigma_px", pixel_sigma_px, "box-centre noise of the PoV detector [px]");
    v("max_rotation_error_deg", max_rotation_error_deg, "how far the nominal mount's rotation may be off [deg]");
    v("max_translation_error_m", max_translation_error_m, "how far the nominal mount's translation may be off [m]");
    v("min_confidence", min_confidence, "ignore PoV detections below this confidence [0..1]");
    v("search_frames", search_frames, "frames scored by the coarse grid search [frames]");
    v("coarse_rotation_step_deg", coarse_rotation_step_deg, "step of the coarse rotation grid [deg]");
    v("coarse_time_step_s", coarse_time_step_s, "step of the coarse clock-offset grid [s]");
    v("max_refine_frames", max_refine_frames, "frames (evenly spread) used by the refinement [frames]");
    v("inlier_gate_sigmas", inlier_gate_sigmas, "final association gate, Mahalanobis distance [sigma]");
    v("robust_loss_sigmas", robust_loss_sigmas, "Cauchy loss scale on whitened residuals [sigma]");
    v("min_inliers", min_inliers, "refuse with fewer associated detections and clicks [detections]");
    v("click_sigma_px", click_sigma_px, "pixel noise of a landmark clicked in a PoV frame [px]");
    v("use_detections", use_detections, "use the PoV detections of resting objects; false: the clicked frames only");
  }
  // Throws OptionError for bad values.
  void Check() const;
};

// One PoV detection: the box centre of a detection of class `class_index` in video frame `frame`.
struct MountObservation {
  int frame = 0;
  int class_index = 0;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  double confidence = 1.0;
};

// An object at rest in video frame `frame`, as the stationary cameras estimated it.
struct MountLandmark {
  int frame = 0;
  int class_index = 0;
  int object_id = 0;
  Eigen::Vector3d position_in_world = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance_m2 = Eigen::Matrix3d::Identity() * 1e-6;
};

// A landmark point of the rig clicked in PoV video frame `frame` (imageannotations.yaml).
struct MountClick {
  int frame = 0;
  Eigen::Vector3d point_in_world = Eigen::Vector3d::Zero();
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  std::string name;  // "table.ul", for messages
};

struct MountProblem {
  Intrinsics intrinsics;
  double fps = 30.0;
  const PoseSeries* world_from_head = nullptr;  // mocap clock
  Rigid3d nominal_head_from_cam;                 // may be 10 cm and 20 degrees off
  double nominal_time_offset_s = 0.0;
  int num_frames = 0;
  std::vector<MountObservation> observations;    // PoV detections, any order
  std::vector<MountLandmark> landmarks;          // objects at rest per frame (from the stationary cameras)
  std::vector<MountClick> clicks;                // landmark points clicked in PoV frames
};

// The calibrated mount (io/moving_camera.h: knots of body_from_cam with their 1-sigma per axis,
// translation in the head frame and rotation as a rotation vector in the head frame, R =
// exp(delta) R_estimate; the clock offset and its sigma) and how it was found.
struct MountCalibration : CameraMount {
  // report: detections with confidence >= min_confidence; of them associated in the final solve
  // (over the refinement's frames); frames with at least one inlier.
  int num_observations = 0, num_inliers = 0, num_frames_used = 0;
  double rms_px = 0.0;  // inliers: sqrt(mean |observed - projected|^2)
  // Clicks used (in frames with a head pose) and their RMS reprojection error.
  int num_clicks = 0, num_clicked_frames = 0;
  double click_rms_px = 0.0;
  double seconds = 0.0;
  std::vector<std::string> notes;  // what the search did (coarse rotation found, offset grid best, ...)
};

// Throws DataError (util/error.h) with a clear message when: no frame has both a head pose and
// landmarks (or clicks); too few inliers; the best time offset lies at the edge of the search
// window; no detections are used and no clicked frame has 4 clicks to start from, or the
// clicks do not fit (RMS above 5 click sigmas). A clicked
// frame without a head pose is left out (a note says how many).
// Also DataError for a problem without a pose series or with fps <= 0; OptionError for bad options.
MountCalibration CalibrateMount(const MountProblem& problem, const MountCalibrationOptions& options);

}  // namespace mvtrack
