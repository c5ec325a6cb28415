#pragma once
// The 3D tracker (paper §4.4–4.5 with the improvements of docs/conventions.md §10): per-camera
// 2D detections and calibrated cameras in, 3D tracklets with covariance out.
//
// World frame (conventions.md §2): right-handed, metres, z up, the floor at z = 0, axes and
// origin those of the rig's landmarks (TSD: the tape marker between table and counter). Track
// states, tracklet positions (m) and covariances (m²) are in that frame; cameras map it to
// pixels with world_from_cam (conventions.md §3, §4).
//
// The tracker is composed of components, each constructed from its own options section
// (tracker_options.h), in the order its frame loop (tracker.cc: ProcessFrame) runs them: the
// motion model predicts every track (motion_model.h, imm_filter.h); the associator matches the
// frame's detections to the tracks, camera by camera through the hypothesiser's gated pair
// costs and the assignment (associator.h, hypothesiser.h, assignment.h), each match updating
// its track through the measurement model (measurement_model.h), which then fixes the depth of
// tracks one camera measured; the deleter ends tracks that left the volume or lost their
// position (deleter.h); the initiator starts new objects from rays that meet (initiator.h);
// the duplicate merger joins two tracks of one object (duplicate_merger.h); the deleter ends
// lost tracks. Finished tracks are smoothed (rts_smoother.h) and tracklets of one object
// joined (tracklet_linking.h). With hypotheses.count > 1 the decisions are deferred: a beam
// of whole trackers, one per history of assignments, and the likeliest at the end is the
// result (beam_search.h).
//
// Deterministic: cameras, classes, tracks and detections are visited in fixed orders, no
// threads; the same input gives the same output, bit for bit.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "mvtrack/camera/camera.h"
#include "mvtrack/io/detections.h"
#include "mvtrack/io/scene_config.h"
#include "mvtrack/io/trajectories.h"
#include "mvtrack/tracking/acceleration_noise_estimator.h"
#include "mvtrack/tracking/detection_source.h"
#include "mvtrack/tracking/persistent_error.h"
#include "mvtrack/tracking/pixel_noise_estimator.h"
#include "mvtrack/tracking/sequence_statistics.h"
#include "mvtrack/tracking/tracker_options.h"
#include "mvtrack/util/timer.h"

namespace mvtrack {

struct TrackerReport {
  int num_frames = 0;
  int num_cameras = 0;
  DetectionCounts detections;           // total and rejected
  int64_t detections_used = 0;          // updated a track or started one
  int64_t cut_boxes_used = 0;           // of those, updates read as a box cut at the bottom (cut_box_probability)
  int64_t box_heights_used = 0;         // whole boxes whose height also updated the track (box_from_floor)
  std::vector<std::string> unknown_classes;
  std::vector<std::string> image_size_warnings;  // cameras whose boxes lie outside their image (DetectionSource)
  int tracks_started = 0;
  int64_t detections_outside_volume = 0;  // unused detections whose ray misses the tracking volume
  int tracks_deleted_as_duplicates = 0; // near an older track of the class soon after birth
  int tracks_merged = 0;                // ended as the duplicate of another track
  // Why tracks ended (before the end of the input).
  int tracks_ended_missed = 0;          // no measurement for max_missed_s
  int tracks_ended_single_camera = 0;   // no second camera for max_single_camera_s
  int tracks_ended_outside_volume = 0;  // left the tracking volume
  int tracks_ended_uncertain = 0;       // position sigma above max_position_sigma_m
  int tracks_ended_behind_camera = 0;   // measured behind a camera
  int tracks_too_short = 0;             // measured by two cameras for less than min_measured_s
  int tracklets_linked = 0;             // joined onto an earlier tracklet of their object (link_*)
  int tracklets_linked_longer_gaps = 0; // ... of them over a gap longer than linking.max_gap_s
  int tracklet_gaps_filled = 0;         // ... of them at one place, written through the gap (linking.fill_gaps_at_rest)
  // tracking.hypotheses.count > 1: the histories branched (a frame's association took a second best),
  // the cost of the one chosen (twice its negative log-likelihood ratio against clutter) and
  // that of the history of each camera's best assignment, which hypotheses = 1 gives.
  int hypotheses = 1;  // histories kept (tracking.hypotheses.count)
  int64_t hypothesis_branches = 0;
  int64_t hypotheses_merged = 0;  // children dropped as the same as a likelier kept history
  double hypothesis_cost = 0.0;
  double greedy_cost = 0.0;
  std::map<std::string, int> tracklets_per_class;
  // tracking.measurement.estimate_noise: the scales found for the configured pixel noise.
  PixelNoiseEstimator::Summary noise;
  bool noise_estimated = false;  // tracking.measurement.estimate_noise was on
  // What the sequence says about its cameras, detector and objects (sequence_statistics.h).
  SequenceEstimates estimates;
  // tracking.uncertainty: each camera's persistent pixel error, as resting tracks showed it.
  PersistentErrorEstimate persistent_error;
  // hypotheses.from_sequence: the detection probability and clutter the histories were scored
  // with, measured by a first pass that decided at once (false: the configured values).
  bool hypotheses_from_sequence = false;
  double hypotheses_detection_probability = 0.0;
  double hypotheses_clutter_per_image = 0.0;
  // constant_velocity, where first passes run (hypotheses.from_sequence or
  // motion.acceleration_from_sequence): the likeliest horizontal acceleration density for the
  // sequence's own tracks after `acceleration_passes` passes (AccelerationSearch), with its
  // uncertainty (`acceleration_measured`: at least 3 tracks measured it); whether the tracks
  // were filtered with it (motion.acceleration_from_sequence) and the density they were filtered with.
  bool acceleration_measured = false;
  bool acceleration_from_sequence = false;
  double acceleration_noise_m_per_s2 = 0.0;
  int acceleration_passes = 0;
  AccelerationNoiseEstimate acceleration;
  // Defaults this rig cannot meet, and what they became (AdaptToRig), one line each.
  std::vector<std::string> adapted_to_rig;
  // How each moving camera was posed (the pipeline's lines: mount, frames without a pose).
  std::vector<std::string> moving_cameras;
  double seconds_total = 0.0;
  double seconds_smoothing = 0.0;
};

struct TrackerResult {
  std::vector<Tracklet> tracklets;  // ids 0..n-1 in order of birth
  TrackerReport report;
};

// `detections[i]` are the detections of `cameras[i]`; frame f of every camera is the same
// instant; dt = 1 / scene.fps. Throws DataError for mismatched inputs, OptionError for bad
// options. `progress`, when given, is told the frames done (its total should be the longest
// camera's frame count). `moving`: the per-frame poses of the cameras that move (their
// entry in `cameras` is a placeholder pose); a moving camera updates and starts tracks like
// any other, with its pose uncertainty in its noise, is unused in frames without a pose
// (counted in detections.without_camera_pose) and does not shape the default volume.
TrackerResult TrackObjects(const std::vector<Camera>& cameras, const std::vector<CameraDetections>& detections,
                           const SceneConfig& scene, const TrackerOptions& options,
                           ProgressReporter* progress = nullptr, const std::vector<CameraPath>& moving = {});


}  // namespace mvtrack
