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
#include "mvtrack/io/moving_camera.h"
#include "mvtrack/io/scene_config.h"
#include "mvtrack/tracking/pixel_observation.h"
#include "mvtrack/tracking/measurement_model.h"
#include "mvtrack/util/options_yaml.h"

namespace mvtrack {

// `tracking: input:`.
struct InputOptions {
  double min_confidence = 0.5;
  // Boxes of one tracked class in one camera and frame that overlap more than this (IoU) are
  // one detection, the more confident kept: what a detector's NMS does (ultralytics' default
  // 0.7), for detection files from tools that skip it or merge two detectors' outputs. A
  // duplicate box otherwise goes to a second, uncertain track nearby. 1: off.
  double duplicate_box_iou = 0.7;
  // A box's measured point this far outside the image (a fraction of its size) is no
  // detection of anything in view.
  double max_outside_fraction = 0.25;

  template <typename V>
  void VisitFields(V& v) {
    v("min_confidence", min_confidence, "detections below this confidence are ignored [0..1]");
    v("duplicate_box_iou", duplicate_box_iou, "boxes of one class, camera and frame overlapping more than this (IoU) are one detection, the more confident kept (a detector's NMS; 1: off)");
    v("max_outside_fraction", max_outside_fraction, "a measured point further outside the image than this fraction of its size is rejected");
  }
  // Throws OptionError for values out of range.
  void Check() const;
};

struct DetectionCounts {
  int64_t total = 0;
  int64_t low_confidence = 0;
  int64_t invalid = 0;  // NaN / infinite values, far outside the image, not back-projectable
  int64_t unknown_class = 0;
  int64_t duplicate = 0;  // overlapping a more confident box of its class (tracking.duplicate_box_iou)
  int64_t without_camera_pose = 0;  // of a moving camera in a frame without its pose (a mocap dropout)
};

class DetectionSource {
 public:
  // `cameras[i]` saw `detections[i]`. Throws DataError when the sizes differ.
  // `measurement` makes each detection's observation (its measured pixel and noise).
  // `moving` (optional) are the paths of the cameras that move: Frame(f) first places each
  // at its frame-f pose in `*cameras` (the list the trackers share), or, without a pose
  // there, leaves its detections out. Their observations' noise grows by the path's pose
  // uncertainty.
  DetectionSource(const std::vector<Camera>& cameras, const std::vector<CameraDetections>& detections,
                  const SceneConfig& scene, const InputOptions& options, const MeasurementModel& measurement);
  DetectionSource(std::vector<Camera>* cameras, const std::vector<CameraPath>& moving,
                  const std::vector<CameraDetections>& detections, const SceneConfig& scene,
                  const InputOptions& options, const MeasurementModel& measurement);

  // The longest camera's frame count (shorter cameras have no detections beyond their end).
  int num_frames() const { return num_frames_; }
  // Detected classes no tracked class matches, in order of first appearance.
  const std::vector<std::string>& unknown_classes() const { return unknown_classes_; }
  // One line per camera of which more than kMaxShareOutsideImage of the boxes (of known
  // classes) measure a point beyond the image by more than max_outside_fraction: a detector's
  // boxes lie in the image it ran on, so the detections were made on images of another size
  // or the camera's intrinsics are not its own. Says how many, how far out, and what to check.
  const std::vector<std::string>& image_size_warnings() const { return image_size_warnings_; }
  static constexpr double kMaxShareOutsideImage = 0.05;

  // Valid observations of frame `frame` into *out (cleared first); counts what was rejected.
  void Frame(int frame, std::vector<PixelObservation>* out, DetectionCounts* counts) const;

 private:
  void SuppressDuplicates(size_t first, std::vector<PixelObservation>* out, DetectionCounts* counts) const;
  // The tracked class of camera `camera`'s detection `d`, or -1.
  int TrackedClass(size_t camera, const Detection& d) const;
  bool OutsideImage(const Intrinsics& intr, double x_px, double y_px) const;
  void CheckImageSizes();

  const std::vector<Camera>& cameras_;
  std::vector<Camera>* movable_cameras_ = nullptr;
  std::vector<CameraPath> moving_;
  // Per camera: the moving path's index or -1; the pose noise in px added in quadrature.
  std::vector<int> path_of_camera_;
  std::vector<double> pose_sigma_px_;
  const std::vector<CameraDetections>& detections_;
  InputOptions options_;
  const MeasurementModel& measurement_;
  std::vector<std::vector<int>> class_map_;  // per camera: class_id → tracked class or -1
  std::vector<std::string> unknown_classes_;
  std::vector<std::string> image_size_warnings_;
  int num_frames_ = 0;
  // Per accepted observation of the camera being read: its detection (for the duplicate
  // suppression); buffers reused between calls.
  mutable std::vector<const Detection*> boxes_;
  mutable std::vector<int> order_;
  mutable std::vector<char> drop_;
};

}  // namespace mvtrack
