#include "mvtrack/detection/detector.h"

#include <algorithm>

#include <fmt/ranges.h>

#include "mvtrack/detection/onnx_graph_rewrite.h"
#include "mvtrack/detection/onnx_model_info.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/file_util.h"
#include "mvtrack/util/logging.h"

namespace mvtrack {

namespace {

// The largest static input side accepted (detection.imgsz goes to 8192).
constexpr long long kMaxInputSide = 16384;

ModelDescription Describe(const std::string& bytes, const std::string& source, const std::filesystem::path& names_file) {
  const OnnxModelInfo info = ParseOnnxModelInfo(bytes, source);
  ModelDescription model;
  model.source = source;
  model.fingerprint = ContentFingerprint(bytes);
  if (info.HasStaticInputSize()) {
    // The detector allocates frames of this size: refuse what no detector has.
    if (info.input_shape[2] > kMaxInputSide || info.input_shape[3] > kMaxInputSide)
      throw ParseError(source, 0, fmt::format("input shape [{}]: expected a height and width of at most {} px",
                                              fmt::join(info.input_shape, ", "), kMaxInputSide));
    model.static_input_size = cv::Size(static_cast<int>(info.input_shape[3]),
                                       static_cast<int>(info.input_shape[2]));
  }
  if (!names_file.empty()) {
    model.class_names = ReadNamesFile(names_file);
  } else if (const auto it = info.metadata.find("names"); it != info.metadata.end()) {
    model.class_names = ParseUltralyticsNames(it->second, source + " (metadata 'names')");
  }
  if (const auto it = info.metadata.find("mvtrack_head"); it != info.metadata.end())
    model.head_hint = it->second;
  const OnnxRewriteReport rewrite = RewriteOnnxForOpenCv(bytes, source, nullptr);
  if (rewrite.cut_before_decode) model.head_hint = rewrite.HeadHint();
  return model;
}

}  // namespace

ModelDescription DescribeOnnxModel(const std::filesystem::path& onnx_path,
                                   const std::filesystem::path& names_file) {
  return Describe(ReadFileToString(onnx_path), onnx_path.string(), names_file);
}

ModelDescription DescribeOnnxModelBytes(const std::string& bytes, const std::string& source_name) {
  return Describe(bytes, source_name, {});
}

Detector::Detector(std::unique_ptr<DetectorBackend> backend, ModelDescription model,
                   DetectionOptions options)
    : backend_(std::move(backend)), model_(std::move(model)), options_(options) {
  MVTRACK_CHECK(backend_ != nullptr);
  options_.Check();
  const cv::Size probe_size = model_.static_input_size.empty() ? cv::Size(options_.imgsz, options_.imgsz)
                                                              : model_.static_input_size;
  network_input_size_ = model_.static_input_size;
  const cv::Mat output = backend_->Infer(cv::Mat(probe_size, CV_8UC3, cv::Scalar::all(114)));
  const std::string hint = LayoutHint();
  const int names = static_cast<int>(model_.class_names.size());
  const std::string where = model_.source.empty() ? std::string("model") : model_.source;
  try {
    if (output.dims != 3)
      throw DataError(fmt::format("model output has {} dimensions; a YOLO detector gives 3", output.dims));
    const std::vector<int> dims = {output.size[0], output.size[1], output.size[2]};
    layout_ = DetectYoloLayout(dims, probe_size, names, hint);
    const int nc = YoloNumClasses(layout_, dims);
    if (names > 0 && nc > 0 && nc != names)
      throw DataError(fmt::format("model outputs {} classes ({}) but {} class names are in use; pass "
                                  "the model's own names (--names FILE)", nc, YoloLayoutName(layout_), names));
    MVTRACK_LOG_INFO("{}: output [1, {}, {}], layout {}, {} classes", where, dims[1], dims[2],
                     YoloLayoutName(layout_), nc > 0 ? nc : names);
  } catch (const AmbiguousLayoutError& e) {
    throw AmbiguousLayoutError(fmt::format("{}: {}", where, e.what()));
  } catch (const DataError& e) {
    throw DataError(fmt::format("{}: {}", where, e.what()));
  }
}

void Detector::PrepareFor(cv::Size frame_size) {
  if (model_.static_input_size.empty() || options_.letterbox != LetterboxMode::kRect ||
      frame_size == prepared_frame_size_ || frame_size.empty())
    return;
  const LetterboxTransform rect = ComputeLetterbox(frame_size, model_.static_input_size, /*minimal_padding=*/true);
  const cv::Size input(rect.width_px, rect.height_px);
  const std::string where = model_.source.empty() ? std::string("model") : model_.source;
  std::string why;
  if (input != network_input_size_) {
    const bool resized = backend_->SetInputSize(input, &why);
    bool ok = resized;
    if (resized) {  // it must run, and give the same head on the grid of the new size
      try {
        const cv::Mat out = backend_->Infer(cv::Mat(input, CV_8UC3, cv::Scalar::all(114)));
        const std::vector<int> dims = {out.size[0], out.size[1], out.size[2]};
        ok = out.dims == 3 &&
             DetectYoloLayout(dims, input, static_cast<int>(model_.class_names.size()), LayoutHint()) == layout_;
        if (!ok) why = fmt::format("its output [{}] is not the same head on a {}x{} grid", fmt::join(dims, ", "),
                                   input.width, input.height);
      } catch (const std::exception& e) {  // a size baked in where the rewrite does not look (cv::Exception)
        ok = false;
        why = e.what();
      }
    }
    if (!ok) {
      if (resized) MVTRACK_CHECK(backend_->SetInputSize(cv::Size(), nullptr));  // the export as it was
      network_input_size_ = model_.static_input_size;
      prepared_frame_size_ = cv::Size();
      if (!square_fallback_said_)
        MVTRACK_LOG_WARN("{}: the graph cannot run at {}x{} ({}); {}x{} frames run square at {}x{}", where,
                         input.width, input.height, why, frame_size.width, frame_size.height,
                         model_.static_input_size.width, model_.static_input_size.height);
      square_fallback_said_ = true;
      return;
    }
    network_input_size_ = input;
    MVTRACK_LOG_INFO("{}: {}x{} frames run at {}x{} (rect letterbox; the export's {}x{} padded only to the stride)",
                     where, frame_size.width, frame_size.height, input.width, input.height,
                     model_.static_input_size.width, model_.static_input_size.height);
  }
  prepared_frame_size_ = frame_size;
}

bool Detector::RectFor(cv::Size frame_size) const {
  if (options_.letterbox != LetterboxMode::kRect) return false;
  return model_.static_input_size.empty() || frame_size == prepared_frame_size_;
}

LetterboxTransform Detector::LetterboxFor(cv::Size frame_size) const {
  const cv::Size target = model_.static_input_size.empty() ? cv::Size(options_.imgsz, options_.imgsz)
                                                           : model_.static_input_size;
  return ComputeLetterbox(frame_size, target, /*minimal_padding=*/RectFor(frame_size));
}

std::string DetectionRecord(const ModelDescription& model, const DetectionOptions& options) {
  return fmt::format("fingerprint={} letterbox={} conf={} iou={} max_det={} agnostic={}", model.fingerprint,
                     EnumToString(options.letterbox), options.confidence_threshold, options.nms_iou_threshold,
                     options.max_detections, options.class_agnostic_nms ? 1 : 0);
}

std::string Detector::Record() const { return DetectionRecord(model_, options_); }

std::string Detector::InputDescription(cv::Size frame_size) const {
  const LetterboxTransform t = LetterboxFor(frame_size);
  return fmt::format("{} {}x{}", RectFor(frame_size) ? "rect" : "square", t.width_px, t.height_px);
}

std::vector<FrameDetection> Detector::DetectLetterboxed(const cv::Mat& letterboxed,
                                                        const LetterboxTransform& t) {
  const cv::Mat output = backend_->Infer(letterboxed);
  const cv::Size input_size(letterboxed.cols, letterboxed.rows);
  std::vector<YoloBox> boxes = DecodeYoloOutput(output, layout_, input_size,
                                                static_cast<float>(options_.confidence_threshold),
                                                options_.max_detections);
  if (YoloLayoutNeedsNms(layout_)) {
    boxes = NonMaxSuppression(std::move(boxes), static_cast<float>(options_.nms_iou_threshold),
                              options_.max_detections, options_.class_agnostic_nms);
  } else if (static_cast<int>(boxes.size()) > options_.max_detections) {
    boxes.resize(options_.max_detections);
  }
  std::vector<FrameDetection> out;
  out.reserve(boxes.size());
  const double w_max = t.original_width_px, h_max = t.original_height_px;
  for (const YoloBox& b : boxes) {
    // Clip to the image as ultralytics' scale_boxes does, in original pixels.
    const double x0 = std::clamp(t.XToOriginal(b.x_centre_px - b.width_px / 2.0), 0.0, w_max);
    const double x1 = std::clamp(t.XToOriginal(b.x_centre_px + b.width_px / 2.0), 0.0, w_max);
    const double y0 = std::clamp(t.YToOriginal(b.y_centre_px - b.height_px / 2.0), 0.0, h_max);
    const double y1 = std::clamp(t.YToOriginal(b.y_centre_px + b.height_px / 2.0), 0.0, h_max);
    out.push_back({b.class_id, (x0 + x1) / 2.0, (y0 + y1) / 2.0, x1 - x0, y1 - y0,
                   std::clamp(static_cast<double>(b.confidence), 0.0, 1.0)});
  }
  return out;
}

std::vector<FrameDetection> Detector::Detect(const cv::Mat& frame_bgr) {
  PrepareFor(frame_bgr.size());
  const LetterboxTransform t = LetterboxFor(frame_bgr.size());
  return DetectLetterboxed(ApplyLetterbox(frame_bgr, t), t);
}

}  // namespace mvtrack
