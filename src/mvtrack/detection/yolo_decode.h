#pragma once
// Decoding of YOLO output tensors into boxes, and per-class non-maximum suppression.
//
// Layouts (N candidate boxes, nc classes, boxes in letterboxed input pixels):
//   kV8     [1, 4 + nc, N]  cx, cy, w, h, then class scores (v8/v11 ultralytics export).
//   kV8Dfl  [1, 64 + nc, N] the v8 head before its DFL/anchor decode: 4 x 16 box-distance
//           logits, then class logits. OpenCV 4.6 DNN cannot run the v8 decode subgraph, so
//           scripts/yolov8_arch.py --raw-head exports this and we finish the decode here.
//   kV5     [1, N, 5 + nc]  cx, cy, w, h, objectness, class scores (conf = obj * score).
//   kDist   [1, 4 + nc, N]  a reg_max-1 head before its decode (YOLO26 exported without
//           end2end): left, top, right, bottom distances in strides, then class logits.
//   kDistTopK the same from YOLO26's end-to-end (one2one) head: candidates are selected as
//           its TopK does (max_det anchors by best score, then max_det (anchor, class)
//           pairs), no NMS. onnx_graph_rewrite.h cuts ultralytics exports to these heads.
//   kEndToEnd [1, K, 6]     x1, y1, x2, y2, score, class after an end-to-end head's TopK
//           (YOLO26 where the runtime runs TopK itself); no NMS.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "mvtrack/util/error.h"

namespace mvtrack {

// The output's layout cannot be told from its shape; the message says what to pass.
class AmbiguousLayoutError : public DataError {
 public:
  using DataError::DataError;
};

enum class YoloLayout { kV8, kV8Dfl, kV5, kDist, kDistTopK, kEndToEnd };

const char* YoloLayoutName(YoloLayout layout);

// False for the end-to-end layouts, whose selection replaces NMS.
bool YoloLayoutNeedsNms(YoloLayout layout);

// A candidate box in letterboxed input pixels.
struct YoloBox {
  int class_id = 0;
  float x_centre_px = 0.f;
  float y_centre_px = 0.f;
  float width_px = 0.f;
  float height_px = 0.f;
  float confidence = 0.f;
};

// The layout of an output tensor of shape `dims` ({1, a, b}) for a model with input
// `input_size` (strides 8, 16, 32). `num_classes` (0 when unknown) and `head_hint` settle
// shapes that fit two layouts. `head_hint` is the ONNX metadata `mvtrack_head`, the graph
// rewrite's finding or the user's --layout: "" (decide from the shape), "v8", "v8-dfl" (or
// "dfl"), "v5", "end2end", "dist", "dist-e2e". Throws DataError for a shape no layout
// explains, a hint the shape contradicts, and a shape that fits two layouts with no class
// count or hint to choose (AmbiguousLayoutError).
YoloLayout DetectYoloLayout(const std::vector<int>& dims, cv::Size input_size, int num_classes,
                            const std::string& head_hint);

// Number of classes that the output `dims` of `layout` carries.
int YoloNumClasses(YoloLayout layout, const std::vector<int>& dims);

// Every candidate whose best class scores at least `confidence_threshold` (one box per
// candidate, its best class, as ultralytics' non_max_suppression with multi_label=False).
// `output` is the float tensor of `layout`; `input_size` gives the kV8Dfl anchors.
// `top_k` is the end-to-end head's max_det (kDistTopK).
std::vector<YoloBox> DecodeYoloOutput(const cv::Mat& output, YoloLayout layout,
                                      cv::Size input_size, float confidence_threshold,
                                      int top_k = 300);

// Intersection over union of two centre-size boxes.
float BoxIou(const YoloBox& a, const YoloBox& b);

// Greedy NMS: boxes in decreasing confidence (ties keep input order); a box is dropped when
// it overlaps a kept box of the same class (any class when `class_agnostic`) with IoU
// above `iou_threshold`. Keeps at most `max_detections`.
std::vector<YoloBox> NonMaxSuppression(std::vector<YoloBox> boxes, float iou_threshold,
                                       int max_detections, bool class_agnostic);

}  // namespace mvtrack
