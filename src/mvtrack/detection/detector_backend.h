#pragma once
// The inference runtime behind one small interface. docs/detection_runtime.md records why
// OpenCV DNN is the one mvtrack ships (it runs the v8 graph, cut before the DFL decode,
// about twice as fast as libtorch here and is already a dependency).

#include <filesystem>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

namespace mvtrack {

class DetectorBackend {
 public:
  virtual ~DetectorBackend() = default;
  // Runs the network on one letterboxed BGR 8-bit image; returns the raw output tensor
  // (float, 3 dimensions). The returned Mat may share memory with the backend until the
  // next call.
  virtual cv::Mat Infer(const cv::Mat& letterboxed) = 0;
  // Makes a network with a static input run at `input_size` (width, height) from the next
  // Infer on; the size the graph was exported with when `input_size` is empty. False (the
  // network as it was) when the graph cannot be rewritten or loaded for it, with the reason in
  // `why`; a graph with the size baked in elsewhere may load and then throw on Infer (the
  // Detector probes once and goes back to the export's size).
  virtual bool SetInputSize(cv::Size input_size, std::string* why) = 0;
};

// OpenCV DNN on the CPU. Throws FileError when `onnx_path` is missing and DataError when
// OpenCV cannot import the graph (the message says how to export one that loads).
std::unique_ptr<DetectorBackend> CreateOpenCvDnnBackend(const std::filesystem::path& onnx_path);

}  // namespace mvtrack
