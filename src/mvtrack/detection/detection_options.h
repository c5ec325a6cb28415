#pragma once
// Options of the detection stage (rig config section `detection:`).

#include <span>
#include <string>

#include "mvtrack/util/error.h"
#include "mvtrack/util/options_yaml.h"

namespace mvtrack {

// How a frame is fitted to the network input. kRect: scaled to fit imgsz (a static model: its
// own size) and padded only to the next multiple of the stride, as ultralytics' predictor does
// for a PyTorch model (a 1280x720 frame at 640 runs at 640x384: 40 % fewer pixels than square).
// kSquare: padded to the whole imgsz x imgsz square, as ultralytics runs an ONNX export.
enum class LetterboxMode { kRect, kSquare };
inline constexpr EnumName<LetterboxMode> kLetterboxModeNames[] = {{LetterboxMode::kRect, "rect"},
                                                                  {LetterboxMode::kSquare, "square"}};
constexpr std::span<const EnumName<LetterboxMode>> EnumNames(LetterboxMode) { return kLetterboxModeNames; }

struct DetectionOptions {
  static constexpr const char* kSection = "detection";  // rig config section
  // Letterbox size in pixels (the paper ran YOLOv8 at 1280). A model with a static input
  // shape uses its own size instead.
  int imgsz = 1280;
  // Detections below this confidence are dropped (the paper's 0.2).
  double confidence_threshold = 0.2;
  // IoU above which the lower-confidence box of the same class is suppressed
  // (ultralytics' default 0.7).
  double nms_iou_threshold = 0.7;
  // Most detections kept per frame after NMS (ultralytics' default 300).
  int max_detections = 300;
  // Suppress across classes too (ultralytics' agnostic_nms).
  bool class_agnostic_nms = false;
  // Seconds between flushes of the resumable checkpoint; an interrupted run loses at most
  // this much work.
  double checkpoint_interval_s = 2.0;
  // Layout of the model's output: "auto" (from the graph, its metadata and the class count),
  // or "v8" [1, 4+nc, N], "v8-dfl" [1, 64+nc, N], "v5" [1, N, 5+nc], "end2end" [1, K, 6]
  // for a graph whose shape fits two of them.
  std::string layout = "auto";
  // Rect unless asked: the same boxes as ultralytics' predictor for a PyTorch model, at the
  // cost of the pixels the frame covers. A graph that cannot run another size runs square
  // (said once, at load).
  LetterboxMode letterbox = LetterboxMode::kRect;

  template <typename V>
  void VisitFields(V& v) {
    v("imgsz", imgsz, "letterbox size [px], a multiple of 32 (paper: 1280); a static model uses its own");
    v("confidence_threshold", confidence_threshold,
      "detections below this confidence are dropped (paper: 0.2)");
    v("nms_iou_threshold", nms_iou_threshold, "IoU above which the weaker box of a class is suppressed");
    v("max_detections", max_detections, "most detections kept per frame after NMS");
    v("class_agnostic_nms", class_agnostic_nms, "suppress across classes too");
    v("checkpoint_interval_s", checkpoint_interval_s,
      "time between checkpoint flushes of a resumable run [s]");
    v("layout", layout, "output layout: auto, or v8, v8-dfl, v5, end2end for a shape that fits two");
    v("letterbox", letterbox,
      "rect: pad to the next multiple of the stride (ultralytics' predictor; 1280x720 at 640 runs 640x384), "
      "square: pad to imgsz x imgsz");
  }

  void Check() const {
    MVTRACK_CHECK_OPTION(imgsz >= 32 && imgsz <= 8192 && imgsz % 32 == 0,
                         "detection.imgsz: expected a multiple of 32 in [32, 8192], got {}", imgsz);
    MVTRACK_CHECK_OPTION(confidence_threshold >= 0.0 && confidence_threshold <= 1.0,
                         "detection.confidence_threshold: expected a value in [0, 1], got {}",
                         confidence_threshold);
    MVTRACK_CHECK_OPTION(nms_iou_threshold > 0.0 && nms_iou_threshold <= 1.0,
                         "detection.nms_iou_threshold: expected a value in (0, 1], got {}",
                         nms_iou_threshold);
    MVTRACK_CHECK_OPTION(max_detections >= 1, "detection.max_detections: expected >= 1, got {}",
                         max_detections);
    MVTRACK_CHECK_OPTION(checkpoint_interval_s >= 0.0,
                         "detection.checkpoint_interval_s: expected >= 0, got {}",
                         checkpoint_interval_s);
    MVTRACK_CHECK_OPTION(layout == "auto" || layout == "v8" || layout == "v8-dfl" || layout == "v5" ||
                             layout == "end2end",
                         "detection.layout: expected auto, v8, v8-dfl, v5 or end2end, got '{}'", layout);
  }
};

}  // namespace mvtrack
