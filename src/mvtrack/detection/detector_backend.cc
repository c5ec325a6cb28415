#include "mvtrack/detection/detector_backend.h"

#include <opencv2/dnn.hpp>

#include "mvtrack/detection/onnx_graph_rewrite.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/file_util.h"
#include "mvtrack/util/logging.h"

namespace mvtrack {
namespace {

cv::dnn::Net LoadNet(const std::string& bytes) {
  cv::dnn::Net net = cv::dnn::readNetFromONNX(bytes.data(), bytes.size());
  net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  return net;
}

class OpenCvDnnBackend : public DetectorBackend {
 public:
  OpenCvDnnBackend(std::string model_bytes, std::string source, cv::dnn::Net net)
      : model_bytes_(std::move(model_bytes)), source_(std::move(source)), net_(std::move(net)) {}

  bool SetInputSize(cv::Size input_size, std::string* why) override {
    std::string bytes;
    try {
      const OnnxRewriteReport report =
          RewriteOnnxForOpenCv(model_bytes_, source_, &bytes, input_size.width, input_size.height);
      net_ = LoadNet(bytes);
      MVTRACK_LOG_DEBUG("{}: {}", source_, report.Summary());
      return true;
    } catch (const cv::Exception& e) {
      if (why) *why = e.what();
      return false;
    }
  }

  cv::Mat Infer(const cv::Mat& letterboxed) override {
    // ultralytics' preprocessing: RGB, [0, 1], NCHW.
    cv::dnn::blobFromImage(letterboxed, blob_, 1.0 / 255.0, cv::Size(), cv::Scalar(), true, false);
    net_.setInput(blob_);
    return net_.forward();
  }

 private:
  std::string model_bytes_;  // as read: each input size is rewritten from these
  std::string source_;
  cv::dnn::Net net_;
  cv::Mat blob_;
};

}  // namespace

std::unique_ptr<DetectorBackend> CreateOpenCvDnnBackend(const std::filesystem::path& onnx_path) {
  if (!std::filesystem::is_regular_file(onnx_path))
    throw FileError(fmt::format("{}: model file not found", onnx_path.string()));
  std::string model_bytes = ReadFileToString(onnx_path);
  std::string bytes;
  const OnnxRewriteReport report = RewriteOnnxForOpenCv(model_bytes, onnx_path.string(), &bytes);
  MVTRACK_LOG_INFO("{}: {}", onnx_path.string(), report.Summary());
  try {
    cv::dnn::Net net = LoadNet(bytes);
    return std::make_unique<OpenCvDnnBackend>(std::move(model_bytes), onnx_path.string(), std::move(net));
  } catch (const cv::Exception& e) {
    throw DataError(fmt::format(
        "{}: OpenCV {} cannot load this ONNX graph ({}). Unmodified ultralytics 8.3/8.4 exports "
        "of YOLOv8, YOLO11 and YOLO26 load; for another exporter's graph see "
        "docs/detection_runtime.md (end it before the box decode)",
        onnx_path.string(), CV_VERSION, e.what()));
  }
}

}  // namespace mvtrack
