#pragma once
// The tracker's view of the input detections: per frame, the valid detections of every
// camera with their tracked class (after the config's merges), measured point (the box's
// centre, or its bottom centre) and measurement noise, sorted by (camera, class, input order). Unknown classes are warned about once and skipped;
// detections below the confidence threshold, with NaN values or far outside the image are
// rejected and counted.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "mvtrack/camera/camera.h"
#include "mvtrack/io/detections.h"
#include "mvtrack/io/scene_config.h"
#include "mvtrack/tracking/pixel_observation.h"
#include "mvtrack/tracking/tracker_options.h"

namespace mvtrack {

struct DetectionCounts {
  int64_t total = 0;
  int64_t low_confidence = 0;
  int64_t invalid = 0;  // NaN / infinite values, far outside the image, not back-projectable
  int64_t unknown_class = 0;
  int64_t duplicate = 0;  // overlapping a more confident box of its class (tracking.duplicate_box_iou)
};

class DetectionSource {
 public:
  // `cameras[i]` saw `detections[i]`. Throws DataError when the sizes differ.
  DetectionSource(const std::vector<Camera>& cameras, const std::vector<CameraDetections>& detections,
                  const SceneConfig& scene, const TrackerOptions& options);

  // The longest camera's frame count (shorter cameras have no detections beyond their end).
  int num_frames() const { return num_frames_; }
  // Detected classes no tracked class matches, in order of first appearance.
  const std::vector<std::string>& unknown_classes() const { return unknown_classes_; }

  // Valid observations of frame `frame` into *out (cleared first); counts what was rejected.
  void Frame(int frame, std::vector<PixelObservation>* out, DetectionCounts* counts) const;

 private:
  void SuppressDuplicates(size_t first, std::vector<PixelObservation>* out, DetectionCounts* counts) const;

  const std::vector<Camera>& cameras_;
  const std::vector<CameraDetections>& detections_;
  TrackerOptions options_;
  std::vector<std::vector<int>> class_map_;  // per camera: class_id → tracked class or -1
  std::vector<std::string> unknown_classes_;
  int num_frames_ = 0;
  // Per accepted observation of the camera being read: its detection (for the duplicate
  // suppression); buffers reused between calls.
  mutable std::vector<const Detection*> boxes_;
  mutable std::vector<int> order_;
  mutable std::vector<char> drop_;
};

}  // namespace mvtrack
