#include "mvtrack/detection/yolo_decode.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

constexpr std::array<int, 3> kStrides = {8, 16, 32};
constexpr int kDflBins = 16;  // ultralytics' reg_max

int NumAnchors(cv::Size input_size) {
  int n = 0;
  for (const int s : kStrides) n += (input_size.width / s) * (input_size.height / s);
  return n;
}

float Sigmoid(float x) { return 1.f / (1.f + std::exp(-x)); }

// Expected value of the softmax over `kDflBins` logits at stride `step` in `data`.
float DflDistance(const float* data, size_t step) {
  float max_logit = data[0];
  for (int k = 1; k < kDflBins; ++k) max_logit = std::max(max_logit, data[k * step]);
  float sum = 0.f, weighted = 0.f;
  for (int k = 0; k < kDflBins; ++k) {
    const float e = std::exp(data[k * step] - max_logit);
    sum += e;
    weighted += e * static_cast<float>(k);
  }
  return weighted / sum;
}

}  // namespace

const char* YoloLayoutName(YoloLayout layout) {
  switch (layout) {
    case YoloLayout::kV8: return "v8 [1, 4+nc, N]";
    case YoloLayout::kV8Dfl: return "v8 raw DFL head [1, 64+nc, N]";
    case YoloLayout::kV5: return "v5 [1, N, 5+nc]";
  }
  return "?";
}

YoloLayout DetectYoloLayout(const std::vector<int>& dims, cv::Size input_size, int num_classes,
                            const std::string& head_hint) {
  if (dims.size() != 3 || dims[0] != 1)
    throw DataError(fmt::format("model output has {} dimensions; a YOLO detector gives [1, a, b]",
                                dims.size()));
  const int a = dims[1], b = dims[2];
  if (a > b) {  // channels last: v5
    if (b < 6) throw DataError(fmt::format("model output [1, {}, {}]: too few channels for v5", a, b));
    return YoloLayout::kV5;
  }
  const int anchors = NumAnchors(input_size);
  if (b != anchors)
    throw DataError(fmt::format("model output [1, {}, {}]: expected {} boxes for a {}x{} input",
                                a, b, anchors, input_size.width, input_size.height));
  if (head_hint == "dfl") return YoloLayout::kV8Dfl;
  if (num_classes > 0) {
    if (a == 4 + num_classes) return YoloLayout::kV8;
    if (a == 4 * kDflBins + num_classes) return YoloLayout::kV8Dfl;
    throw DataError(fmt::format("model output [1, {}, {}] does not fit {} class names", a, b,
                                num_classes));
  }
  if (a < 5) throw DataError(fmt::format("model output [1, {}, {}]: too few channels", a, b));
  return YoloLayout::kV8;
}

int YoloNumClasses(YoloLayout layout, const std::vector<int>& dims) {
  switch (layout) {
    case YoloLayout::kV8: return dims[1] - 4;
    case YoloLayout::kV8Dfl: return dims[1] - 4 * kDflBins;
    case YoloLayout::kV5: return dims[2] - 5;
  }
  return 0;
}

std::vector<YoloBox> DecodeYoloOutput(const cv::Mat& output, YoloLayout layout,
                                      cv::Size input_size, float confidence_threshold) {
  MVTRACK_CHECK(output.dims == 3 && output.type() == CV_32F && output.isContinuous());
  const std::vector<int> dims = {output.size[0], output.size[1], output.size[2]};
  const int nc = YoloNumClasses(layout, dims);
  MVTRACK_CHECK(nc >= 1);
  const float* data = output.ptr<float>();
  std::vector<YoloBox> boxes;
  if (layout == YoloLayout::kV5) {
    const int n = dims[1], c = dims[2];
    for (int i = 0; i < n; ++i) {
      const float* row = data + static_cast<size_t>(i) * c;
      const float* best = std::max_element(row + 5, row + c);
      const float conf = row[4] * *best;
      if (conf < confidence_threshold) continue;
      boxes.push_back({static_cast<int>(best - (row + 5)), row[0], row[1], row[2], row[3], conf});
    }
    return boxes;
  }
  const size_t n = static_cast<size_t>(dims[2]);
  const int box_channels = layout == YoloLayout::kV8 ? 4 : 4 * kDflBins;
  // Anchor cell of candidate i for the DFL decode: cells of stride 8, then 16, then 32.
  size_t level_start = 0;
  int level = 0;
  for (size_t i = 0; i < n; ++i) {
    const float* cls = data + static_cast<size_t>(box_channels) * n + i;
    int best = 0;
    float best_score = cls[0];
    for (int k = 1; k < nc; ++k) {
      if (cls[k * n] > best_score) {
        best_score = cls[k * n];
        best = k;
      }
    }
    if (layout == YoloLayout::kV8) {
      if (best_score < confidence_threshold) continue;
      boxes.push_back({best, data[i], data[n + i], data[2 * n + i], data[3 * n + i], best_score});
      continue;
    }
    // Advance to the pyramid level that holds candidate i.
    auto level_size = [&](int l) {
      return static_cast<size_t>(input_size.width / kStrides[l]) * (input_size.height / kStrides[l]);
    };
    while (i >= level_start + level_size(level)) {
      level_start += level_size(level);
      ++level;
      MVTRACK_CHECK(level < static_cast<int>(kStrides.size()));
    }
    const int stride = kStrides[level];
    const int cells_x = input_size.width / stride;
    const float score = Sigmoid(best_score);
    if (score < confidence_threshold) continue;
    const size_t cell = i - level_start;
    const float ax = static_cast<float>(cell % cells_x) + 0.5f;
    const float ay = static_cast<float>(cell / cells_x) + 0.5f;
    const float* dist = data + i;
    const float l = DflDistance(dist, n), t = DflDistance(dist + kDflBins * n, n);
    const float r = DflDistance(dist + 2 * kDflBins * n, n), b = DflDistance(dist + 3 * kDflBins * n, n);
    const float s = static_cast<float>(stride);
    boxes.push_back({best, (ax + (r - l) / 2.f) * s, (ay + (b - t) / 2.f) * s, (l + r) * s,
                     (t + b) * s, score});
  }
  return boxes;
}

float BoxIou(const YoloBox& a, const YoloBox& b) {
  const float ix = std::min(a.x_centre_px + a.width_px / 2, b.x_centre_px + b.width_px / 2) -
                   std::max(a.x_centre_px - a.width_px / 2, b.x_centre_px - b.width_px / 2);
  const float iy = std::min(a.y_centre_px + a.height_px / 2, b.y_centre_px + b.height_px / 2) -
                   std::max(a.y_centre_px - a.height_px / 2, b.y_centre_px - b.height_px / 2);
  if (ix <= 0.f || iy <= 0.f) return 0.f;
  const float inter = ix * iy;
  const float uni = a.width_px * a.height_px + b.width_px * b.height_px - inter;
  return uni > 0.f ? inter / uni : 0.f;
}

std::vector<YoloBox> NonMaxSuppression(std::vector<YoloBox> boxes, float iou_threshold,
                                       int max_detections, bool class_agnostic) {
  std::vector<size_t> order(boxes.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t x, size_t y) { return boxes[x].confidence > boxes[y].confidence; });
  std::vector<YoloBox> kept;
  for (const size_t i : order) {
    if (static_cast<int>(kept.size()) >= max_detections) break;
    bool suppressed = false;
    for (const YoloBox& k : kept) {
      if ((class_agnostic || k.class_id == boxes[i].class_id) && BoxIou(k, boxes[i]) > iou_threshold) {
        suppressed = true;
        break;
      }
    }
    if (!suppressed) kept.push_back(boxes[i]);
  }
  return kept;
}

}  // namespace mvtrack
