#pragma once
// One tracked object as the tracker's components see it: its IMM state, its history of
// filter steps (one per frame since birth, for the smoother) and the bookkeeping the end rules
// and the duplicate merger read.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <span>

#include "mvtrack/camera/camera.h"
#include "mvtrack/tracking/imm_filter.h"
#include "mvtrack/tracking/persistent_error.h"
#include "mvtrack/tracking/rts_smoother.h"
#include "mvtrack/util/chunked_vector.h"

namespace mvtrack {

struct Track {
  int id = 0;
  int class_index = 0;
  int birth_frame = 0;
  int last_measurement_frame = 0;    // last frame any camera updated it
  int last_multi_camera_frame = 0;   // last frame two or more cameras did
  int num_measurements = 0;          // frames with at least one update
  int num_multi_camera_frames = 0;   // frames with updates from two or more cameras
  // Frames since last_multi_camera_frame that the single_camera clock did not count: one
  // camera measured the track while it rested and another camera's miss was not evidence
  // against it (Deleter::ClockSingleCamera).
  int single_camera_clock_stopped_frames = 0;
  // >= 0 once the track has ended: the last frame of its good part (what is written).
  int keep_until_frame = -1;
  // The track of its class it has stayed within the duplicate distance of, and since when.
  int close_to_id = -1;
  int close_since_frame = 0;
  // The models' means before this frame's first update, and that update's camera: a frame
  // with one camera moves the track only across that camera's ray (single_camera_depth hold).
  std::array<Vector6d, kMaxModels> mean_before_update;
  int first_update_camera = -1;
  uint64_t cameras_this_frame = 0;  // bit c: camera c updated the track in this frame
  ImmState state;
  RestStretch rest;  // its pixels while it rests (tracking.uncertainty)
  // One per frame since birth. With hypotheses, small chunks: the hypotheses' copies of a
  // track share all but the chunk they write to (chunked_vector.h).
  ChunkedVector<FilterStep> steps;

  bool ended() const { return keep_until_frame >= 0; }
};

// The bit of camera c in Track::cameras_this_frame (cameras beyond 64 have none: the
// multi-view association refuses such rigs, the per-camera one needs none).
inline uint64_t CameraBit(int camera) { return camera < 64 ? uint64_t{1} << camera : 0; }

// The cameras among `among` (bits, CameraBit) that have `point_in_world` in their image.
inline uint64_t CamerasInView(std::span<const Camera> cameras, const Eigen::Vector3d& point_in_world, uint64_t among) {
  uint64_t in_view = 0;
  for (size_t c = 0; c < cameras.size(); ++c) {
    const uint64_t bit = CameraBit(static_cast<int>(c));
    if (!(among & bit)) continue;
    const std::optional<Eigen::Vector2d> px = cameras[c].ProjectWorld(point_in_world);
    if (px && cameras[c].InImage(*px)) in_view |= bit;
  }
  return in_view;
}

// Whole frames in a duration (at least one).
inline int FramesIn(double seconds, double fps) { return std::max(1, static_cast<int>(std::lround(seconds * fps))); }

}  // namespace mvtrack
