#include "mvtrack/tracking/detection_source.h"

#include <algorithm>
#include <cmath>

#include "mvtrack/tracking/ekf_update.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/logging.h"

namespace mvtrack {

void InputOptions::Check() const {
  MVTRACK_CHECK_OPTION(min_confidence >= 0.0 && min_confidence <= 1.0,
                       "tracking.input.min_confidence must be in [0, 1], got {}", min_confidence);
  MVTRACK_CHECK_OPTION(max_outside_fraction >= 0.0, "tracking.input.max_outside_fraction must be >= 0, got {}",
                       max_outside_fraction);
  MVTRACK_CHECK_OPTION(duplicate_box_iou > 0.0 && duplicate_box_iou <= 1.0,
                       "tracking.input.duplicate_box_iou must be in (0, 1] (1: off), got {}", duplicate_box_iou);
}

DetectionSource::DetectionSource(const std::vector<Camera>& cameras, const std::vector<CameraDetections>& detections,
                                 const SceneConfig& scene, const InputOptions& options,
                                 const MeasurementModel& measurement)
    : cameras_(cameras), detections_(detections), options_(options), measurement_(measurement) {
  if (cameras.size() != detections.size())
    throw DataError(fmt::format("tracker: {} cameras but {} detection sets", cameras.size(), detections.size()));
  class_map_.resize(cameras.size());
  for (size_t c = 0; c < cameras.size(); ++c) {
    for (const std::string& name : detections[c].class_names) {
      const int index = scene.TrackedClassIndex(name);
      class_map_[c].push_back(index);
      if (index < 0 && std::find(unknown_classes_.begin(), unknown_classes_.end(), name) == unknown_classes_.end()) {
        unknown_classes_.push_back(name);
        MVTRACK_LOG_WARN("tracker: class '{}' (camera {}) is not in the rig config; its detections are skipped", name,
                         cameras[c].name());
      }
    }
    num_frames_ = std::max(num_frames_, static_cast<int>(detections[c].frames.size()));
  }
  path_of_camera_.assign(cameras.size(), -1);
  pose_sigma_px_.assign(cameras.size(), 0.0);
  CheckImageSizes();
}

int DetectionSource::TrackedClass(size_t camera, const Detection& d) const {
  const std::vector<int>& map = class_map_[camera];
  return d.class_id >= 0 && d.class_id < static_cast<int>(map.size()) ? map[static_cast<size_t>(d.class_id)] : -1;
}

bool DetectionSource::OutsideImage(const Intrinsics& intr, double x_px, double y_px) const {
  const double margin_x = options_.max_outside_fraction * intr.width_px;
  const double margin_y = options_.max_outside_fraction * intr.height_px;
  return x_px < -margin_x || x_px > intr.width_px + margin_x || y_px < -margin_y || y_px > intr.height_px + margin_y;
}

void DetectionSource::CheckImageSizes() {
  for (size_t c = 0; c < cameras_.size(); ++c) {
    const Intrinsics& intr = cameras_[c].intrinsics();
    int64_t boxes = 0, outside = 0;
    double max_x = 0.0, max_y = 0.0;
    for (const std::vector<Detection>& frame : detections_[c].frames)
      for (const Detection& d : frame) {
        const double x = d.x_centre_px, y = measurement_.MeasuredY(d);
        if (TrackedClass(c, d) < 0 || !std::isfinite(x) || !std::isfinite(y)) continue;
        ++boxes;
        max_x = std::max(max_x, x);
        max_y = std::max(max_y, y);
        outside += OutsideImage(intr, x, y);
      }
    if (boxes == 0 || static_cast<double>(outside) <= kMaxShareOutsideImage * static_cast<double>(boxes)) continue;
    image_size_warnings_.push_back(fmt::format(
        "camera '{}': {} of {} boxes ({:.0f} %) lie outside its {} x {} px image (their points reach {:.0f} x "
        "{:.0f} px) and are not used: were the detections made on images of another size? Give the camera the "
        "intrinsics of the video they were made on (width_px, height_px, fx, fy, cx, cy; `mvtrack "
        "calibrate-intrinsics`)",
        cameras_[c].name(), outside, boxes, 100.0 * static_cast<double>(outside) / static_cast<double>(boxes),
        intr.width_px, intr.height_px, max_x, max_y));
    MVTRACK_LOG_WARN("tracker: {}", image_size_warnings_.back());
  }
}

DetectionSource::DetectionSource(std::vector<Camera>* cameras, const std::vector<CameraPath>& moving,
                                 const std::vector<CameraDetections>& detections, const SceneConfig& scene,
                                 const InputOptions& options, const MeasurementModel& measurement)
    : DetectionSource(*cameras, detections, scene, options, measurement) {
  movable_cameras_ = cameras;
  moving_ = moving;
  for (size_t k = 0; k < moving_.size(); ++k) {
    const CameraPath& p = moving_[k];
    MVTRACK_CHECK(p.camera >= 0 && p.camera < static_cast<int>(cameras->size()));
    path_of_camera_[static_cast<size_t>(p.camera)] = static_cast<int>(k);
    // A pose error moves a detection's ray by its angle: f * rotation sigma, plus the
    // position's angle at arm's length (the 0.5 m a head camera sees handled objects at).
    const Intrinsics& intr = (*cameras)[static_cast<size_t>(p.camera)].intrinsics();
    constexpr double kArmsLengthM = 0.5;
    pose_sigma_px_[static_cast<size_t>(p.camera)] =
        0.5 * (intr.fx + intr.fy) * std::hypot(p.rotation_sigma_rad, p.position_sigma_m / kArmsLengthM);
  }
}

// Greedy NMS per tracked class over the camera's observations out[first..]: in order of
// confidence (ties: input order), a box overlapping a kept one of its class by more than
// duplicate_box_iou is dropped.
void DetectionSource::SuppressDuplicates(size_t first, std::vector<PixelObservation>* out,
                                         DetectionCounts* counts) const {
  const int n = static_cast<int>(out->size() - first);
  if (n < 2) return;
  order_.resize(n);
  for (int i = 0; i < n; ++i) order_[i] = i;
  std::stable_sort(order_.begin(), order_.end(),
                   [&](int a, int b) { return boxes_[a]->confidence > boxes_[b]->confidence; });
  drop_.assign(n, 0);
  bool any = false;
  for (int a = 0; a < n; ++a) {
    const int i = order_[a];
    if (drop_[i]) continue;
    for (int b = a + 1; b < n; ++b) {
      const int j = order_[b];
      if (drop_[j] || (*out)[first + j].class_index != (*out)[first + i].class_index) continue;
      if (CentreBoxIou(*boxes_[i], *boxes_[j]) > options_.duplicate_box_iou) drop_[j] = 1, any = true;
    }
  }
  if (!any) return;
  size_t keep = first;
  for (int i = 0; i < n; ++i) {
    if (drop_[i]) {
      ++counts->duplicate;
      continue;
    }
    (*out)[keep++] = (*out)[first + i];
  }
  out->resize(keep);
}

void DetectionSource::Frame(int frame, std::vector<PixelObservation>* out, DetectionCounts* counts) const {
  out->clear();
  for (size_t c = 0; c < cameras_.size(); ++c) {
    const auto& frames = detections_[c].frames;
    if (frame >= static_cast<int>(frames.size())) continue;
    const int path = path_of_camera_[c];
    if (path >= 0) {
      const auto& pose = moving_[static_cast<size_t>(path)].world_from_cam;
      if (frame >= static_cast<int>(pose.size()) || !pose[static_cast<size_t>(frame)]) {
        counts->total += static_cast<int64_t>(frames[frame].size());
        counts->without_camera_pose += static_cast<int64_t>(frames[frame].size());
        continue;
      }
      (*movable_cameras_)[c].SetPose(*pose[static_cast<size_t>(frame)]);
    }
    const Intrinsics& intr = cameras_[c].intrinsics();
    const size_t first = out->size();
    boxes_.clear();
    for (const Detection& d : frames[frame]) {
      ++counts->total;
      const int class_index = TrackedClass(c, d);
      if (class_index < 0) {
        ++counts->unknown_class;
        continue;
      }
      const double x = d.x_centre_px;
      const double y = measurement_.MeasuredY(d);
      if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(d.confidence) || !std::isfinite(d.width_px) ||
          !std::isfinite(d.height_px) || OutsideImage(intr, x, y)) {
        ++counts->invalid;
        continue;
      }
      if (d.confidence < options_.min_confidence) {
        ++counts->low_confidence;
        continue;
      }
      out->push_back(measurement_.Observe(d, static_cast<int>(c), class_index));
      if (pose_sigma_px_[c] > 0.0) {
        PixelObservation& o = out->back();
        if (o.gate_sigma_px > 0.0) o.gate_sigma_px = std::hypot(o.gate_sigma_px, pose_sigma_px_[c]);
        o.sigma_px = std::hypot(o.sigma_px, pose_sigma_px_[c]);
      }
      boxes_.push_back(&d);
    }
    if (options_.duplicate_box_iou < 1.0) SuppressDuplicates(first, out, counts);
    // Stable insertion sort by class: a camera sees a few dozen detections per frame, and
    // std::stable_sort would allocate a buffer every call.
    for (size_t i = first + 1; i < out->size(); ++i) {
      const PixelObservation o = (*out)[i];
      size_t k = i;
      for (; k > first && (*out)[k - 1].class_index > o.class_index; --k) (*out)[k] = (*out)[k - 1];
      (*out)[k] = o;
    }
  }
}

}  // namespace mvtrack
