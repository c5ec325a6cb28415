#include "mvtrack/detection/detector_backend.h"

#include <opencv2/dnn.hpp>

#include "mvtrack/detection/onnx_graph_rewrite.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/file_util.h"
#include "mvtrack/util/logging.h"

namespace mvtrack {
namespace {

class OpenCvDnnBackend : public DetectorBackend {
 public:
  explicit OpenCvDnnBackend(cv::dnn::Net net) : net_(std::move(net)) {
    net_.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
    net_.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  }

  cv::Mat Infer(const cv::Mat& letterboxed) override {
    // ultralytics' preprocessing: RGB, [0, 1], NCHW.
    cv::dnn::blobFromImage(letterboxed, blob_, 1.0 / 255.0, cv::Size(), cv::Scalar(), true, false);
    net_.setInput(blob_);
    return net_.forward();
  }

 private:
  cv::dnn::Net net_;
  cv::Mat blob_;
};

}  // namespace

std::unique_ptr<DetectorBackend> CreateOpenCvDnnBackend(const std::filesystem::path& onnx_path) {
  if (!std::filesystem::is_regular_file(onnx_path))
    throw FileError(fmt::format("{}: model file not found", onnx_path.string()));
  std::string bytes;
  const OnnxRewriteReport report = RewriteOnnxForOpenCv(ReadFileToString(onnx_path), onnx_path.string(), &bytes);
  MVTRACK_LOG_INFO("{}: {}", onnx_path.string(), report.Summary());
  try {
    return std::make_unique<OpenCvDnnBackend>(cv::dnn::readNetFromONNX(bytes.data(), bytes.size()));
  } catch (const cv::Exception& e) {
    throw DataError(fmt::format(
        "{}: OpenCV {} cannot load this ONNX graph ({}). Unmodified ultralytics 8.3/8.4 exports "
        "of YOLOv8, YOLO11 and YOLO26 load; for another exporter's graph see "
        "docs/detection_runtime.md (end it before the box decode)",
        onnx_path.string(), CV_VERSION, e.what()));
  }
}

}  // namespace mvtrack
