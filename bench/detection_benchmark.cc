// Frames/s of the chosen detection backend (OpenCV DNN) on the real YOLOv8n/m graphs,
// per frame: letterbox, inference, decode, NMS. The models are generated, not committed:
//   scripts/bench_detection.sh    (exports them with python3-torch, then runs this)
// or set MVTRACK_DETECTION_BENCH_MODELS to a folder of yolov8{n,m}_{640,1280}_rawhead_op12.onnx.
// The *_full / ultralytics* cases are unmodified exports that load through the in-memory
// rewrite (detection/onnx_graph_rewrite.h): yolov8n_640_op17.onnx from scripts/yolov8_arch.py
// (another exporter's full graph) and ultralytics{83_yolov8n,84_yolo11n,84_yolo26n}_640.onnx
// from `scripts/ultralytics_graphs.py --bench`.

#include <cstdlib>
#include <filesystem>
#include <string>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>

#include "mvtrack/detection/detector.h"

namespace {

void BM_OnnxModel(benchmark::State& state, const std::string& file, int imgsz) {
  const char* dir = std::getenv("MVTRACK_DETECTION_BENCH_MODELS");
  const std::filesystem::path model = std::filesystem::path(dir ? dir : "bench_models") / file;
  if (!std::filesystem::exists(model)) {
    state.SkipWithError(("missing " + model.string() + " (run scripts/bench_detection.sh)").c_str());
    return;
  }
  mvtrack::DetectionOptions options;
  options.imgsz = imgsz;
  mvtrack::Detector detector(mvtrack::CreateOpenCvDnnBackend(model), mvtrack::DescribeOnnxModel(model), options);
  // A 1920x1080 frame as the TSD webcams give.
  cv::Mat frame(1080, 1920, CV_8UC3);
  cv::randu(frame, 0, 255);
  detector.Detect(frame);  // warm-up: graph allocation
  for (auto _ : state) benchmark::DoNotOptimize(detector.Detect(frame));
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                  benchmark::Counter::kIsRate);
}

void BM_OpenCvDnnYolov8(benchmark::State& state, const std::string& scale, int imgsz) {
  BM_OnnxModel(state, "yolov8" + scale + "_" + std::to_string(imgsz) + "_rawhead_op12.onnx", imgsz);
}

BENCHMARK_CAPTURE(BM_OpenCvDnnYolov8, n_640, std::string("n"), 640)->Unit(benchmark::kMillisecond)->MinTime(3.0);
BENCHMARK_CAPTURE(BM_OpenCvDnnYolov8, n_1280, std::string("n"), 1280)->Unit(benchmark::kMillisecond)->MinTime(3.0);
BENCHMARK_CAPTURE(BM_OpenCvDnnYolov8, m_640, std::string("m"), 640)->Unit(benchmark::kMillisecond)->MinTime(3.0);
BENCHMARK_CAPTURE(BM_OpenCvDnnYolov8, m_1280, std::string("m"), 1280)->Unit(benchmark::kMillisecond)->MinTime(3.0);
BENCHMARK_CAPTURE(BM_OnnxModel, yolov8n_640_full, std::string("yolov8n_640_op17.onnx"), 640)
    ->Unit(benchmark::kMillisecond)->MinTime(3.0);
BENCHMARK_CAPTURE(BM_OnnxModel, ultralytics83_yolov8n_640, std::string("ultralytics83_yolov8n_640.onnx"), 640)
    ->Unit(benchmark::kMillisecond)->MinTime(3.0);
BENCHMARK_CAPTURE(BM_OnnxModel, ultralytics84_yolo11n_640, std::string("ultralytics84_yolo11n_640.onnx"), 640)
    ->Unit(benchmark::kMillisecond)->MinTime(3.0);
BENCHMARK_CAPTURE(BM_OnnxModel, ultralytics84_yolo26n_640, std::string("ultralytics84_yolo26n_640.onnx"), 640)
    ->Unit(benchmark::kMillisecond)->MinTime(3.0);

}  // namespace

BENCHMARK_MAIN();
