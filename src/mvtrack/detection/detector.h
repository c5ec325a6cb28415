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
  // The head layout the graph rewrite cut to (onnx_graph_rewrite.h), else the ONNX
  // metadata `mvtrack_head`; empty when the output shape decides.
  std::string head_hint;
  std::string source;                    // the model file, for messages
  std::string fingerprint;               // of the model file's bytes (ContentFingerprint)
};

// Reads the input shape, `names` and `mvtrack_head` from an ONNX file's metadata, and which
// head the load-time rewrite cuts it to; `names_file` (when non-empty) overrides the names.
// Throws ParseError naming the file for bytes that are not an ONNX model or metadata it
// cannot use (an input size that is not a number of pixels OpenCV can allocate).
ModelDescription DescribeOnnxModel(const std::filesystem::path& onnx_path,
                                   const std::filesystem::path& names_file = {});
// The same from the model's bytes (`source_name` names it in messages), names from the
// metadata: the ONNX metadata walk, layout detection and graph rewrite without OpenCV DNN.
ModelDescription DescribeOnnxModelBytes(const std::string& bytes, const std::string& source_name);

// What decides the boxes apart from the frames: "fingerprint=… letterbox=rect conf=0.2
// iou=0.7 max_det=300 agnostic=0". Detections with another record are not to be mixed.
std::string DetectionRecord(const ModelDescription& model, const DetectionOptions& options);

class Detector {
 public:
  // Runs the model once on a grey image to settle the output layout and the class count
  // before any frame: throws DataError naming the model file when the output fits no layout,
  // contradicts options.layout or the class names (AmbiguousLayoutError when it fits two
  // and nothing tells which).
  Detector(std::unique_ptr<DetectorBackend> backend, ModelDescription model, DetectionOptions options);

  // Readies the network for frames of `frame_size`: with the rect letterbox a static model is
  // rewritten to the rect input (640x384 for 1280x720 at 640) and probed once; a graph that
  // cannot run that size stays square, said once in the log. Call before LetterboxFor from
  // another thread; Detect calls it itself.
  void PrepareFor(cv::Size frame_size);
  // The letterbox a frame of `frame_size` gets (square for a static model not prepared for it).
  LetterboxTransform LetterboxFor(cv::Size frame_size) const;
  // "rect 640x384" or "square 640x640": what a frame of `frame_size` runs at, for the records.
  std::string InputDescription(cv::Size frame_size) const;
  // Detections on a frame already letterboxed with `transform` (for a decode thread that
  // letterboxes ahead of inference).
  std::vector<FrameDetection> DetectLetterboxed(const cv::Mat& letterboxed,
                                                const LetterboxTransform& transform);
  // Detections on a BGR 8-bit frame.
  std::vector<FrameDetection> Detect(const cv::Mat& frame_bgr);

  // DetectionRecord of this detector's model and options.
  std::string Record() const;

  const std::vector<std::string>& class_names() const { return model_.class_names; }
  const ModelDescription& model() const { return model_; }
  // The layout of the model's output.
  YoloLayout layout() const { return layout_; }

 private:
  std::unique_ptr<DetectorBackend> backend_;
  ModelDescription model_;
  DetectionOptions options_;
  YoloLayout layout_ = YoloLayout::kV8;
  // Whether a frame of `frame_size` gets the rect letterbox.
  bool RectFor(cv::Size frame_size) const;
  // What settles the output layout besides its shape: options.layout, else the model's hint.
  std::string LayoutHint() const { return options_.layout == "auto" ? model_.head_hint : options_.layout; }

  cv::Size prepared_frame_size_;  // the frame size the static network runs rect for
  cv::Size network_input_size_;   // what the backend runs now (a static model's own size at first)
  bool square_fallback_said_ = false;
};

}  // namespace mvtrack
