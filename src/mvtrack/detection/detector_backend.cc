#include "mvtrack/detection/detector_backend.h"

#include <opencv2/dnn.hpp>

#include "mvtrack/util/error.h"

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
  try {
    return std::make_unique<OpenCvDnnBackend>(cv::dnn::readNetFromONNX(onnx_path.string()));
  } catch (const cv::Exception& e) {
    throw DataError(fmt::format(
        "{}: OpenCV {} cannot load this ONNX graph ({}). A YOLOv8/v11 export loads when the "
        "graph ends before the DFL decode: see docs/detection_runtime.md",
        onnx_path.string(), CV_VERSION, e.what()));
  }
}

}  // namespace mvtrack
