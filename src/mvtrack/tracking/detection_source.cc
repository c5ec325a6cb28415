#include "mvtrack/tracking/detection_source.h"

#include <algorithm>
#include <cmath>

#include "mvtrack/tracking/ekf_update.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/logging.h"

namespace mvtrack {

DetectionSource::DetectionSource(const std::vector<Camera>& cameras, const std::vector<CameraDetections>& detections,
                                 const SceneConfig& scene, const TrackerOptions& options)
    : cameras_(cameras), detections_(detections), options_(options) {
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
}

void DetectionSource::Frame(int frame, std::vector<FrameObservation>* out, DetectionCounts* counts) const {
  out->clear();
  for (size_t c = 0; c < cameras_.size(); ++c) {
    const auto& frames = detections_[c].frames;
    if (frame >= static_cast<int>(frames.size())) continue;
    const Intrinsics& intr = cameras_[c].intrinsics();
    const double margin_x = options_.max_outside_fraction * intr.width_px;
    const double margin_y = options_.max_outside_fraction * intr.height_px;
    const size_t first = out->size();
    for (const Detection& d : frames[frame]) {
      ++counts->total;
      const int class_index = (d.class_id >= 0 && d.class_id < static_cast<int>(class_map_[c].size()))
                                  ? class_map_[c][d.class_id] : -1;
      if (class_index < 0) {
        ++counts->unknown_class;
        continue;
      }
      if (!std::isfinite(d.x_centre_px) || !std::isfinite(d.y_centre_px) || !std::isfinite(d.confidence) ||
          d.x_centre_px < -margin_x || d.x_centre_px > intr.width_px + margin_x || d.y_centre_px < -margin_y ||
          d.y_centre_px > intr.height_px + margin_y) {
        ++counts->invalid;
        continue;
      }
      if (d.confidence < options_.min_confidence) {
        ++counts->low_confidence;
        continue;
      }
      FrameObservation o;
      o.camera = static_cast<int>(c);
      o.class_index = class_index;
      o.pixel = Eigen::Vector2d(d.x_centre_px, d.y_centre_px);
      o.sigma_px = MeasurementSigmaPx(options_.sigma_px, std::clamp(d.confidence, 0.0, 1.0), options_.confidence_exponent);
      out->push_back(o);
    }
    // Stable insertion sort by class: a camera sees a few dozen detections per frame, and
    // std::stable_sort would allocate a buffer every call.
    for (size_t i = first + 1; i < out->size(); ++i) {
      const FrameObservation o = (*out)[i];
      size_t k = i;
      for (; k > first && (*out)[k - 1].class_index > o.class_index; --k) (*out)[k] = (*out)[k - 1];
      (*out)[k] = o;
    }
  }
}

}  // namespace mvtrack
