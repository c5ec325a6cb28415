// libFuzzer harness: what mvtrack reads from an ONNX model before OpenCV DNN sees it: the
// protobuf walk of the metadata (`names`, `stride`, `imgsz`, `mvtrack_head`) and the input
// shape, the class names' dict literal, and the in-memory graph rewrite (onnx_proto parse,
// head cut, Split / Identity / attention-scale rewrites, the rect-letterbox input resize,
// serialization). No inference.
#include "fuzz_harness.h"
#include "mvtrack/detection/detector.h"
#include "mvtrack/detection/onnx_graph_rewrite.h"

void FuzzOne(const std::string& bytes) {
  mvtrack::DescribeOnnxModelBytes(bytes, "fuzz.onnx");
  std::string rewritten;
  mvtrack::RewriteOnnxForOpenCv(bytes, "fuzz.onnx", &rewritten);
  mvtrack::RewriteOnnxForOpenCv(bytes, "fuzz.onnx", &rewritten, 640, 384);
}
