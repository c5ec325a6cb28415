#pragma once
// One frame in, detections in original image pixels out: letterbox, infer, decode,
// confidence threshold, NMS, map back.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "mvtrack/detection/detection_options.h"
#include "mvtrack/detection/detector_backend.h"
#include "mvtrack/detection/letterbox.h"
#include "mvtrack/detection/yolo_decode.h"

namespace mvtrack {

// A detection in original image pixels; class_id indexes the model's class names.
struct FrameDetection {
  int class_id = 0;
  double x_centre_px = 0.0;
  double y_centre_px = 0.0;
  double width_px = 0.0;
  double height_px = 0.0;
  double confidence = 0.0;
};

struct ModelDescription {
  // Fixed input (width, height), or empty for a dynamic-shape model.
  cv::Size static_input_size;
  std::vector<std::string> class_names;  // may be empty: names become "0", "1", …
  std::string head_hint;                 // ONNX metadata `mvtrack_head`
};

// Reads the input shape, `names` and `mvtrack_head` from an ONNX file's metadata;
// `names_file` (when non-empty) overrides the names.
ModelDescription DescribeOnnxModel(const std::filesystem::path& onnx_path,
                                   const std::filesystem::path& names_file = {});

class Detector {
 public:
  Detector(std::unique_ptr<DetectorBackend> backend, ModelDescription model, DetectionOptions options);

  // The letterbox a frame of `frame_size` gets.
  LetterboxTransform LetterboxFor(cv::Size frame_size) const;
  // Detections on a frame already letterboxed with `transform` (for a decode thread that
  // letterboxes ahead of inference).
  std::vector<FrameDetection> DetectLetterboxed(const cv::Mat& letterboxed,
                                                const LetterboxTransform& transform);
  // Detections on a BGR 8-bit frame.
  std::vector<FrameDetection> Detect(const cv::Mat& frame_bgr);

  const std::vector<std::string>& class_names() const { return model_.class_names; }
  // The layout of the last output (valid after the first frame).
  YoloLayout layout() const { return layout_; }

 private:
  std::unique_ptr<DetectorBackend> backend_;
  ModelDescription model_;
  DetectionOptions options_;
  YoloLayout layout_ = YoloLayout::kV8;
  bool layout_known_ = false;
};

}  // namespace mvtrack
