#pragma once
// In-memory rewrite of an ONNX detector so that OpenCV 4.6's importer runs it exactly.
//
// An unmodified ultralytics export (8.3 / 8.4: YOLOv8, YOLO11, YOLO26) does not load or, worse,
// loads and computes wrong numbers. The rewrite, found from the graph's structure (not node
// names), with ONNX's own protobuf classes (Debian's libonnx-dev):
//   * cut before the box decode: the head's [1, 4*reg_max + nc, N] tensor (8.3: the Concat in
//     front of the box/class Split; 8.4: box logits [1, 4*reg_max, N] and class logits
//     [1, nc, N] concatenated anew); mvtrack finishes the decode (and YOLO26's top-k);
//   * Split nodes with their sizes in a constant input get them as the `split` attribute
//     (4.6 reads only the attribute and asserts on unequal parts);
//   * attention scales: 4.6 silently drops the constant Mul after MatMul(q^T, k), so the
//     scale moves into the q rows of the qkv convolution's weights and the Mul goes;
//   * Identity(initializer) nodes (torch's deduplicated all-zero biases) become initializers;
//   * on request, a static input resized (ultralytics' rectangular letterbox on a square
//     export): the input's height and width, and every Reshape whose constant target holds a
//     feature map's grid (H/s, W/s) or its size H/s * W/s for a stride s in 8..64 (YOLO11's and
//     YOLO26's attention blocks bake them in at export).
// The metadata stays. Graphs that need none of this pass through unchanged.

#include <string>

namespace mvtrack {

struct OnnxRewriteReport {
  // The graph ends in ultralytics' decode and was cut before it.
  bool cut_before_decode = false;
  std::string cut_tensor;     // the graph's new output
  bool box_logits_joined = false;  // 8.4 layout: a new Concat joins box and class logits
  int reg_max = 0;             // DFL bins of the cut head (16; 1 for YOLO26)
  bool end_to_end = false;     // the decode was followed by TopK (YOLO26's NMS-free head)
  int splits_rewritten = 0;
  int attention_scales_folded = 0;
  int identities_inlined = 0;
  // The static input (width, height) before and after a requested resize (0: not resized).
  int input_width_from = 0, input_height_from = 0, input_width = 0, input_height = 0;
  int reshapes_resized = 0;

  bool Changed() const;
  // The ONNX metadata `mvtrack_head` value that names the cut head's layout ("" uncut).
  std::string HeadHint() const;
  // One line for the log.
  std::string Summary() const;
};

// Parses `bytes` (a serialized ModelProto), rewrites it as above and, when `rewritten` is
// not null, serializes the result there. When `input_width` and `input_height` are given and
// the graph's input has a static height and width, the graph is resized to run at that size
// (whether it then computes the same function at that size is for a run to show: a graph may
// bake a size in where the rewrite does not look). Throws ParseError naming `source_name` when the
// bytes are not an ONNX model or a constant the rewrite needs is malformed (weights or a bias
// that do not fit their convolution); a graph whose nodes do not form a pattern is left as
// it is, whatever their inputs, outputs and sizes.
OnnxRewriteReport RewriteOnnxForOpenCv(const std::string& bytes, const std::string& source_name,
                                       std::string* rewritten, int input_width = 0, int input_height = 0);

}  // namespace mvtrack
