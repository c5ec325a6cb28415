#include "mvtrack/detection/yolo_decode.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include "mvtrack/io/detections.h"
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
    case YoloLayout::kDist: return "raw reg_max-1 head [1, 4+nc, N]";
    case YoloLayout::kDistTopK: return "raw end-to-end head [1, 4+nc, N], top-k";
    case YoloLayout::kEndToEnd: return "end-to-end [1, K, 6]";
  }
  return "?";
}

bool YoloLayoutNeedsNms(YoloLayout layout) {
  return layout != YoloLayout::kDistTopK && layout != YoloLayout::kEndToEnd;
}

namespace {

int BoxChannels(YoloLayout layout) { return layout == YoloLayout::kV8Dfl ? 4 * kDflBins : 4; }

YoloLayout LayoutFromHint(const std::string& hint) {
  if (hint == "v8") return YoloLayout::kV8;
  if (hint == "v8-dfl" || hint == "dfl") return YoloLayout::kV8Dfl;
  if (hint == "v5") return YoloLayout::kV5;
  if (hint == "end2end") return YoloLayout::kEndToEnd;
  if (hint == "dist") return YoloLayout::kDist;
  if (hint == "dist-e2e") return YoloLayout::kDistTopK;
  if (hint == "dfl-e2e")
    throw DataError("an end-to-end head with DFL boxes (YOLOv10-style TopK after a reg_max-16 "
                    "decode) is not supported; export the model with end2end=False");
  throw DataError(fmt::format("layout '{}': expected v8, v8-dfl, v5 or end2end", hint));
}

// Checks that `layout` explains dims {1, a, b}.
void CheckShapeFits(YoloLayout layout, int a, int b, int anchors, cv::Size input_size) {
  const bool channels_last = layout == YoloLayout::kV5 || layout == YoloLayout::kEndToEnd;
  if (channels_last) {
    if (b < 6 || (layout == YoloLayout::kEndToEnd && b != 6))
      throw DataError(fmt::format("model output [1, {}, {}] does not fit layout {}", a, b, YoloLayoutName(layout)));
    return;
  }
  if (b != anchors)
    throw DataError(fmt::format("model output [1, {}, {}]: expected {} boxes for a {}x{} input", a, b,
                                anchors, input_size.width, input_size.height));
  if (a <= BoxChannels(layout))
    throw DataError(fmt::format("model output [1, {}, {}] has no class channels for layout {}", a, b,
                                YoloLayoutName(layout)));
}

}  // namespace

YoloLayout DetectYoloLayout(const std::vector<int>& dims, cv::Size input_size, int num_classes,
                            const std::string& head_hint) {
  if (dims.size() != 3 || dims[0] != 1)
    throw DataError(fmt::format("model output has {} dimensions; a YOLO detector gives [1, a, b]",
                                dims.size()));
  const int a = dims[1], b = dims[2];
  const int anchors = NumAnchors(input_size);
  if (!head_hint.empty()) {
    const YoloLayout layout = LayoutFromHint(head_hint);
    CheckShapeFits(layout, a, b, anchors, input_size);
    return layout;
  }
  if (a > b) {  // channels last: v5, or an end-to-end head's [1, max_det, 6]
    if (b < 6) throw DataError(fmt::format("model output [1, {}, {}]: too few channels for v5", a, b));
    if (b == 6 && a != 3 * anchors) return YoloLayout::kEndToEnd;
    return YoloLayout::kV5;
  }
  CheckShapeFits(YoloLayout::kV8, a, b, anchors, input_size);
  if (num_classes > 0) {
    if (a == 4 + num_classes) return YoloLayout::kV8;
    if (a == 4 * kDflBins + num_classes) return YoloLayout::kV8Dfl;
    throw DataError(fmt::format("model output [1, {}, {}] does not fit {} class names (4 + {} or "
                                "64 + {} channels)", a, b, num_classes, num_classes, num_classes));
  }
  if (a > 4 * kDflBins)
    throw AmbiguousLayoutError(fmt::format(
        "model output [1, {}, {}] fits two layouts: v8 [1, 4+nc, N] with {} classes and the raw "
        "DFL head [1, 64+nc, N] with {} classes, and the model carries no class names; pass them "
        "(--names FILE) or the layout (--layout v8 or --layout v8-dfl)",
        a, b, a - 4, a - 4 * kDflBins));
  return YoloLayout::kV8;
}

int YoloNumClasses(YoloLayout layout, const std::vector<int>& dims) {
  switch (layout) {
    case YoloLayout::kV8:
    case YoloLayout::kDist:
    case YoloLayout::kDistTopK: return dims[1] - 4;
    case YoloLayout::kV8Dfl: return dims[1] - 4 * kDflBins;
    case YoloLayout::kV5: return dims[2] - 5;
    case YoloLayout::kEndToEnd: return 0;  // class ids are values, not channels
  }
  return 0;
}

namespace {

// Candidate i of an anchor-grid head: its cell centre (in cells) and stride.
struct AnchorCell {
  float x = 0.f, y = 0.f, stride = 0.f;
};

std::vector<AnchorCell> AnchorCells(cv::Size input_size) {
  std::vector<AnchorCell> cells;
  for (const int s : kStrides) {
    const int w = input_size.width / s, h = input_size.height / s;
    for (int r = 0; r < h; ++r)
      for (int c = 0; c < w; ++c)
        cells.push_back({static_cast<float>(c) + 0.5f, static_cast<float>(r) + 0.5f, static_cast<float>(s)});
  }
  return cells;
}

// The box of candidate i from its left/top/right/bottom distances (in strides).
YoloBox BoxFromDistances(const AnchorCell& a, float l, float t, float r, float b, int cls, float score) {
  return {cls, (a.x + (r - l) / 2.f) * a.stride, (a.y + (b - t) / 2.f) * a.stride, (l + r) * a.stride,
          (t + b) * a.stride, score};
}

std::vector<YoloBox> DecodeV5(const float* data, int n, int c, float threshold) {
  std::vector<YoloBox> boxes;
  for (int i = 0; i < n; ++i) {
    const float* row = data + static_cast<size_t>(i) * c;
    const float* best = std::max_element(row + 5, row + c);
    const float conf = row[4] * *best;
    if (conf < threshold) continue;
    boxes.push_back({static_cast<int>(best - (row + 5)), row[0], row[1], row[2], row[3], conf});
  }
  return boxes;
}

std::vector<YoloBox> DecodeEndToEnd(const float* data, int k, float threshold) {
  std::vector<YoloBox> boxes;
  for (int i = 0; i < k; ++i) {
    const float* r = data + static_cast<size_t>(i) * 6;
    if (r[4] < threshold) continue;
    boxes.push_back({static_cast<int>(std::lround(r[5])), (r[0] + r[2]) / 2.f, (r[1] + r[3]) / 2.f,
                     r[2] - r[0], r[3] - r[1], r[4]});
  }
  return boxes;
}

// YOLO26's one2one selection: the top_k anchors by best class score, then the top_k
// (anchor, class) pairs among them; then the confidence threshold.
std::vector<YoloBox> DecodeDistTopK(const float* data, size_t n, int nc, cv::Size input_size,
                                    float threshold, int top_k) {
  const std::vector<AnchorCell> cells = AnchorCells(input_size);
  const float* cls = data + 4 * n;
  std::vector<float> best(n);
  for (size_t i = 0; i < n; ++i) {
    float m = cls[i];
    for (int k = 1; k < nc; ++k) m = std::max(m, cls[k * n + i]);
    best[i] = m;  // logits: sigmoid is monotonic
  }
  const size_t k = std::min(static_cast<size_t>(top_k), n);
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::partial_sort(order.begin(), order.begin() + k, order.end(),
                    [&](size_t x, size_t y) { return best[x] > best[y]; });
  std::vector<std::pair<float, size_t>> pairs;  // (logit, anchor * nc + class)
  for (size_t j = 0; j < k; ++j)
    for (int c = 0; c < nc; ++c) pairs.emplace_back(cls[c * n + order[j]], order[j] * nc + c);
  const size_t kp = std::min(k, pairs.size());
  std::partial_sort(pairs.begin(), pairs.begin() + kp, pairs.end(),
                    [](const auto& x, const auto& y) { return x.first > y.first; });
  std::vector<YoloBox> boxes;
  for (size_t j = 0; j < kp; ++j) {
    const float score = Sigmoid(pairs[j].first);
    if (score < threshold) break;
    const size_t i = pairs[j].second / nc;
    boxes.push_back(BoxFromDistances(cells[i], data[i], data[n + i], data[2 * n + i], data[3 * n + i],
                                     static_cast<int>(pairs[j].second % nc), score));
  }
  return boxes;
}

}  // namespace

std::vector<YoloBox> DecodeYoloOutput(const cv::Mat& output, YoloLayout layout,
                                      cv::Size input_size, float confidence_threshold, int top_k) {
  MVTRACK_CHECK(output.dims == 3 && output.type() == CV_32F && output.isContinuous());
  const std::vector<int> dims = {output.size[0], output.size[1], output.size[2]};
  const float* data = output.ptr<float>();
  if (layout == YoloLayout::kEndToEnd) return DecodeEndToEnd(data, dims[1], confidence_threshold);
  const int nc = YoloNumClasses(layout, dims);
  MVTRACK_CHECK(nc >= 1);
  if (layout == YoloLayout::kV5) return DecodeV5(data, dims[1], dims[2], confidence_threshold);
  const size_t n = static_cast<size_t>(dims[2]);
  if (layout == YoloLayout::kDistTopK)
    return DecodeDistTopK(data, n, nc, input_size, confidence_threshold, top_k);
  const bool raw = layout != YoloLayout::kV8;
  const std::vector<AnchorCell> cells = raw ? AnchorCells(input_size) : std::vector<AnchorCell>{};
  MVTRACK_CHECK(!raw || cells.size() == n);
  const size_t box_channels = static_cast<size_t>(BoxChannels(layout));
  std::vector<YoloBox> boxes;
  for (size_t i = 0; i < n; ++i) {
    const float* cls = data + box_channels * n + i;
    int best = 0;
    float best_score = cls[0];
    for (int k = 1; k < nc; ++k) {
      if (cls[k * n] > best_score) {
        best_score = cls[k * n];
        best = k;
      }
    }
    if (!raw) {
      if (best_score < confidence_threshold) continue;
      boxes.push_back({best, data[i], data[n + i], data[2 * n + i], data[3 * n + i], best_score});
      continue;
    }
    const float score = Sigmoid(best_score);
    if (score < confidence_threshold) continue;
    const float* d = data + i;
    if (layout == YoloLayout::kDist) {
      boxes.push_back(BoxFromDistances(cells[i], d[0], d[n], d[2 * n], d[3 * n], best, score));
    } else {
      boxes.push_back(BoxFromDistances(cells[i], DflDistance(d, n), DflDistance(d + kDflBins * n, n),
                                       DflDistance(d + 2 * kDflBins * n, n),
                                       DflDistance(d + 3 * kDflBins * n, n), best, score));
    }
  }
  return boxes;
}

float BoxIou(const YoloBox& a, const YoloBox& b) { return CentreBoxIou(a, b); }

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
