#include "mvtrack/detection/onnx_graph_rewrite.h"

#include <algorithm>
#include <cstring>
#include <map>
#include <set>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <onnx/onnx_pb.h>

#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

using onnx::GraphProto;
using onnx::NodeProto;
using onnx::TensorProto;

// Who produces and who consumes each tensor, and which tensors are constants.
class GraphIndex {
 public:
  explicit GraphIndex(const GraphProto& graph) : graph_(graph) {
    for (int i = 0; i < graph.node_size(); ++i) {
      const NodeProto& n = graph.node(i);
      for (const auto& out : n.output()) producer_[out] = i;
      for (const auto& in : n.input()) consumers_[in].push_back(i);
    }
    for (const auto& t : graph.initializer()) initializers_[t.name()] = &t;
  }
  // The node that writes `tensor` when it has `op_type` (any when empty), else null.
  const NodeProto* Producer(const std::string& tensor, const std::string& op_type = "") const {
    const auto it = producer_.find(tensor);
    if (it == producer_.end()) return nullptr;
    const NodeProto& n = graph_.node(it->second);
    return op_type.empty() || n.op_type() == op_type ? &n : nullptr;
  }
  int ProducerIndex(const std::string& tensor) const {
    const auto it = producer_.find(tensor);
    return it == producer_.end() ? -1 : it->second;
  }
  int NumConsumers(const std::string& tensor) const {
    const auto it = consumers_.find(tensor);
    return it == consumers_.end() ? 0 : static_cast<int>(it->second.size());
  }
  const TensorProto* Initializer(const std::string& name) const {
    const auto it = initializers_.find(name);
    return it == initializers_.end() ? nullptr : it->second;
  }
  // An initializer or the value of a Constant node.
  const TensorProto* Constant(const std::string& name) const {
    if (const TensorProto* t = Initializer(name)) return t;
    if (const NodeProto* n = Producer(name, "Constant"))
      for (const auto& a : n->attribute())
        if (a.name() == "value" && a.has_t()) return &a.t();
    return nullptr;
  }

 private:
  const GraphProto& graph_;
  std::map<std::string, int> producer_;
  std::map<std::string, std::vector<int>> consumers_;
  std::map<std::string, const TensorProto*> initializers_;
};

// A graph the rewrite recognises but whose constants contradict it (caught below and thrown as
// a ParseError naming the file).
[[noreturn]] void Malformed(const std::string& what) {
  throw DataError("ONNX rewrite: " + what);
}

// Sizes the rewrite multiplies or indexes with: channels, heads, anchors. Far above any
// detector (and small enough that products of two stay exact in int64).
constexpr int64_t kMaxDimension = int64_t{1} << 24;
bool PlausibleDimension(int64_t v) { return v >= 1 && v <= kMaxDimension; }

// The little-endian numbers of a tensor's raw_data (ONNX's layout). An empty raw_data gives an
// empty vector without touching memcpy: a null destination is undefined even for 0 bytes (the
// fuzzer's UBSan finding on a Split whose sizes constant held no data).
template <typename T>
std::vector<T> RawValues(const TensorProto& t) {
  const std::string& raw = t.raw_data();
  if (raw.size() % sizeof(T) != 0)
    Malformed(fmt::format("constant {} holds {} bytes, not a whole number of {}-byte values", t.name(), raw.size(),
                          sizeof(T)));
  std::vector<T> v(raw.size() / sizeof(T));
  if (!v.empty()) std::memcpy(v.data(), raw.data(), raw.size());
  return v;
}

std::vector<int64_t> Int64Values(const TensorProto& t) {
  if (t.data_type() != TensorProto::INT64) Malformed("constant " + t.name() + " is not int64");
  if (t.int64_data_size() > 0) return {t.int64_data().begin(), t.int64_data().end()};
  return RawValues<int64_t>(t);
}

std::vector<float> FloatValues(const TensorProto& t) {
  if (t.data_type() != TensorProto::FLOAT) Malformed("constant " + t.name() + " is not float");
  if (t.float_data_size() > 0) return {t.float_data().begin(), t.float_data().end()};
  return RawValues<float>(t);
}

void SetFloatValues(const std::vector<float>& v, TensorProto* t) {
  t->clear_float_data();
  t->set_raw_data(std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(float)));
}

int64_t IntAttribute(const NodeProto& n, const std::string& name, int64_t fallback) {
  for (const auto& a : n.attribute())
    if (a.name() == name) return a.i();
  return fallback;
}

std::vector<int64_t> IntsAttribute(const NodeProto& n, const std::string& name) {
  for (const auto& a : n.attribute())
    if (a.name() == name) return {a.ints().begin(), a.ints().end()};
  return {};
}

// Keeps the nodes whose flag is false.
void EraseNodes(const std::vector<bool>& erase, GraphProto* graph) {
  google::protobuf::RepeatedPtrField<NodeProto> kept;
  for (int i = 0; i < graph->node_size(); ++i)
    if (!erase[i]) *kept.Add() = std::move(*graph->mutable_node(i));
  graph->mutable_node()->Swap(&kept);
}

// Drops nodes and initializers that no graph output depends on.
void EraseDeadCode(GraphProto* graph) {
  const GraphIndex index(*graph);
  std::vector<bool> live(graph->node_size(), false);
  std::set<std::string> needed;
  std::vector<std::string> stack;
  for (const auto& o : graph->output()) stack.push_back(o.name());
  while (!stack.empty()) {
    const std::string t = stack.back();
    stack.pop_back();
    if (!needed.insert(t).second) continue;
    const int p = index.ProducerIndex(t);
    if (p < 0 || live[p]) continue;
    live[p] = true;
    for (const auto& in : graph->node(p).input()) stack.push_back(in);
  }
  std::vector<bool> erase(live.size());
  for (size_t i = 0; i < live.size(); ++i) erase[i] = !live[i];
  EraseNodes(erase, graph);
  google::protobuf::RepeatedPtrField<TensorProto> inits;
  for (auto& t : *graph->mutable_initializer())
    if (needed.count(t.name())) *inits.Add() = std::move(t);
  graph->mutable_initializer()->Swap(&inits);
}

// The first Concat over the anchor axis (2 or -1 of a rank-3 tensor) of per-level Reshapes
// found walking up from `tensor`: the head's logits before any decode arithmetic.
std::string FindLevelConcat(const GraphIndex& index, const std::string& tensor) {
  std::vector<std::string> stack = {tensor};
  std::set<std::string> seen;
  while (!stack.empty()) {
    const std::string t = stack.back();
    stack.pop_back();
    if (!seen.insert(t).second || index.Constant(t)) continue;
    const NodeProto* n = index.Producer(t);
    if (!n) continue;
    const int64_t axis = IntAttribute(*n, "axis", 0);
    if (n->op_type() == "Concat" && (axis == 2 || axis == -1) && n->input_size() >= 2) {
      bool all_reshapes = true;
      for (const auto& in : n->input()) all_reshapes &= index.Producer(in, "Reshape") != nullptr;
      if (all_reshapes) return t;
    }
    for (const auto& in : n->input()) stack.push_back(in);
  }
  return "";
}

// Channels (dimension 1) of a level Concat, read from its first Reshape's target shape.
int64_t LevelChannels(const GraphIndex& index, const std::string& level_concat) {
  const NodeProto* reshape = index.Producer(index.Producer(level_concat)->input(0), "Reshape");
  const TensorProto* shape = reshape->input_size() >= 2 ? index.Constant(reshape->input(1)) : nullptr;
  if (!shape) return 0;
  const std::vector<int64_t> dims = Int64Values(*shape);
  return dims.size() == 3 && PlausibleDimension(dims[1]) ? dims[1] : 0;
}

// Cuts an ultralytics head before its decode: Concat(box branch, Sigmoid(class logits)).
void CutBeforeDecode(GraphProto* graph, OnnxRewriteReport* report) {
  const GraphIndex index(*graph);
  const NodeProto* decode = nullptr;
  for (const NodeProto& n : graph->node()) {
    if (n.op_type() != "Concat" || n.input_size() != 2 || IntAttribute(n, "axis", 0) != 1) continue;
    const NodeProto* sigmoid = index.Producer(n.input(1), "Sigmoid");
    if (!sigmoid || sigmoid->input_size() != 1) continue;
    if (decode) return;  // two candidates: not the graph we know, leave it
    decode = &n;
  }
  if (!decode) return;
  const std::string class_logits = index.Producer(decode->input(1))->input(0);
  std::string cut;
  const NodeProto* split = index.Producer(class_logits, "Split");
  if (split && split->input_size() >= 1 && split->output_size() == 2 && split->output(1) == class_logits) {
    // 8.3: Split([1, 4*reg_max + nc, N]) into box and class logits.
    const TensorProto* sizes = split->input_size() > 1 ? index.Constant(split->input(1)) : nullptr;
    std::vector<int64_t> parts = sizes ? Int64Values(*sizes) : IntsAttribute(*split, "split");
    if (parts.size() != 2 || !PlausibleDimension(parts[0]) || FindLevelConcat(index, split->input(0)) != split->input(0))
      return;
    cut = split->input(0);
    report->reg_max = static_cast<int>(parts[0] / 4);
  } else {
    // 8.4: class logits [1, nc, N] and box logits [1, 4*reg_max, N] concatenated apart.
    if (FindLevelConcat(index, class_logits) != class_logits) return;
    const std::string box_logits = FindLevelConcat(index, decode->input(0));
    if (box_logits.empty()) return;
    report->reg_max = static_cast<int>(LevelChannels(index, box_logits) / 4);
    if (report->reg_max < 1) return;
    cut = "mvtrack_head_output";
    NodeProto join;
    join.set_op_type("Concat");
    join.set_name("/mvtrack/head/Concat");
    join.add_input(box_logits);
    join.add_input(class_logits);
    join.add_output(cut);
    auto* axis = join.add_attribute();
    axis->set_name("axis");
    axis->set_type(onnx::AttributeProto::INT);
    axis->set_i(1);
    *graph->add_node() = std::move(join);
    report->box_logits_joined = true;
  }
  if (report->reg_max < 1) return;
  for (const NodeProto& n : graph->node()) report->end_to_end |= n.op_type() == "TopK";
  graph->clear_output();
  auto* out = graph->add_output();
  out->set_name(cut);
  auto* tensor_type = out->mutable_type()->mutable_tensor_type();
  tensor_type->set_elem_type(TensorProto::FLOAT);
  // OpenCV's importer wants a shape; [batch, 4*reg_max + nc, anchors] with symbolic sizes.
  for (const char* dim : {"batch", "channels", "anchors"})
    tensor_type->mutable_shape()->add_dim()->set_dim_param(dim);
  EraseDeadCode(graph);
  for (const NodeProto& n : graph->node()) report->end_to_end &= n.op_type() != "TopK";  // cut away
  report->cut_before_decode = true;
  report->cut_tensor = cut;
}

void InlineConstantIdentities(GraphProto* graph, OnnxRewriteReport* report) {
  const GraphIndex index(*graph);
  std::vector<bool> erase(graph->node_size(), false);
  std::vector<TensorProto> copies;
  for (int i = 0; i < graph->node_size(); ++i) {
    const NodeProto& n = graph->node(i);
    if (n.op_type() != "Identity" || n.input_size() != 1 || n.output_size() != 1) continue;
    const TensorProto* t = index.Initializer(n.input(0));
    if (!t) continue;
    copies.push_back(*t);
    copies.back().set_name(n.output(0));
    erase[i] = true;
    ++report->identities_inlined;
  }
  for (auto& c : copies) *graph->add_initializer() = std::move(c);
  EraseNodes(erase, graph);
}

void RewriteConstantSplits(GraphProto* graph, OnnxRewriteReport* report) {
  const GraphIndex index(*graph);
  for (NodeProto& n : *graph->mutable_node()) {
    if (n.op_type() != "Split" || n.input_size() != 2) continue;
    const TensorProto* sizes = index.Constant(n.input(1));
    if (!sizes) continue;
    auto* split = n.add_attribute();
    split->set_name("split");
    split->set_type(onnx::AttributeProto::INTS);
    for (const int64_t s : Int64Values(*sizes)) split->add_ints(s);
    n.mutable_input()->RemoveLast();
    ++report->splits_rewritten;
  }
}

// The initializer `node` reads as input `slot`, copied first when another node reads it too.
TensorProto* OwnInitializer(const GraphIndex& index, NodeProto* node, int slot, GraphProto* graph) {
  const std::string name = node->input(slot);
  if (index.NumConsumers(name) == 1)
    for (auto& t : *graph->mutable_initializer())
      if (t.name() == name) return &t;
  TensorProto* copy = graph->add_initializer();
  *copy = *index.Initializer(name);
  copy->set_name(name + "/mvtrack_scaled_" + node->name());
  node->set_input(slot, copy->name());
  return copy;
}

// Mul(MatMul(Transpose(Split(Reshape(Conv qkv))[0]), k), scale) -> the scale in the q rows.
void FoldAttentionScales(GraphProto* graph, OnnxRewriteReport* report) {
  std::vector<bool> erase(graph->node_size(), false);
  std::map<std::string, std::string> renamed;  // Mul output -> MatMul output
  const GraphIndex index(*graph);  // stays valid: nodes do not move, initializers are only added
  for (int i = 0; i < graph->node_size(); ++i) {
    const NodeProto& mul = graph->node(i);
    if (mul.op_type() != "Mul" || mul.input_size() != 2 || mul.output_size() != 1) continue;
    const int c = index.Constant(mul.input(1)) ? 1 : index.Constant(mul.input(0)) ? 0 : -1;
    if (c < 0) continue;
    const NodeProto* matmul = index.Producer(mul.input(1 - c), "MatMul");
    const NodeProto* transpose = matmul && matmul->input_size() == 2 ? index.Producer(matmul->input(0), "Transpose")
                                                                     : nullptr;
    const NodeProto* split = transpose && transpose->input_size() == 1 ? index.Producer(transpose->input(0), "Split")
                                                                       : nullptr;
    if (!split || split->input_size() < 1 || split->output_size() != 3 || split->output(0) != transpose->input(0))
      continue;
    const NodeProto* reshape = index.Producer(split->input(0), "Reshape");
    if (!reshape || reshape->input_size() != 2) continue;
    const NodeProto* conv = index.Producer(reshape->input(0), "Conv");
    const std::vector<int64_t> parts = IntsAttribute(*split, "split");
    const TensorProto* shape = index.Constant(reshape->input(1));
    if (!conv || !shape || parts.size() != 3 || IntAttribute(*split, "axis", 0) != 2 || conv->input_size() < 2 ||
        !index.Initializer(conv->input(1)) || (conv->input_size() > 2 && !index.Initializer(conv->input(2))))
      continue;
    // The pattern is there: from here on, constants that do not fit it are a malformed model.
    const std::vector<float> scale = FloatValues(*index.Constant(mul.input(c)));
    if (scale.size() != 1) continue;
    const std::vector<int64_t> dims = Int64Values(*shape);
    const TensorProto& weight_init = *index.Initializer(conv->input(1));
    if (dims.size() != 4 || weight_init.dims_size() < 1) continue;
    const int64_t out_channels = weight_init.dims(0);
    if (!PlausibleDimension(dims[1]) || !PlausibleDimension(dims[2]) || !PlausibleDimension(out_channels) ||
        dims[1] * dims[2] != out_channels)
      continue;
    if (!std::all_of(parts.begin(), parts.end(), [](int64_t p) { return p >= 0 && p <= kMaxDimension; }) ||
        parts[0] + parts[1] + parts[2] != dims[2])
      continue;
    NodeProto* conv_mut = graph->mutable_node(index.ProducerIndex(reshape->input(0)));
    TensorProto* weight = OwnInitializer(index, conv_mut, 1, graph);
    std::vector<float> w = FloatValues(*weight);
    if (w.empty() || w.size() % static_cast<size_t>(out_channels) != 0)
      Malformed(fmt::format("the attention's qkv weights '{}' hold {} numbers for {} output channels",
                            weight->name(), w.size(), out_channels));
    const size_t per_row = w.size() / static_cast<size_t>(out_channels);
    std::vector<float> b;
    TensorProto* bias = nullptr;
    if (conv_mut->input_size() > 2) {
      bias = OwnInitializer(index, conv_mut, 2, graph);
      b = FloatValues(*bias);
      if (b.size() != static_cast<size_t>(out_channels))
        Malformed(fmt::format("the attention's qkv bias '{}' holds {} numbers for {} output channels", bias->name(),
                              b.size(), out_channels));
    }
    for (int64_t h = 0; h < dims[1]; ++h) {
      for (int64_t r = h * dims[2]; r < h * dims[2] + parts[0]; ++r) {
        for (size_t k = 0; k < per_row; ++k) w[r * per_row + k] *= scale[0];
        if (bias) b[r] *= scale[0];
      }
    }
    SetFloatValues(w, weight);
    if (bias) SetFloatValues(b, bias);
    renamed[mul.output(0)] = mul.input(1 - c);
    erase[i] = true;
    ++report->attention_scales_folded;
  }
  for (NodeProto& n : *graph->mutable_node())
    for (int k = 0; k < n.input_size(); ++k)
      if (const auto it = renamed.find(n.input(k)); it != renamed.end()) n.set_input(k, it->second);
  EraseNodes(erase, graph);
}

// The graph's image input: the first input that is not an initializer.
onnx::ValueInfoProto* ImageInput(GraphProto* graph) {
  std::set<std::string> initializers;
  for (const auto& t : graph->initializer()) initializers.insert(t.name());
  for (auto& in : *graph->mutable_input())
    if (!initializers.count(in.name())) return &in;
  return nullptr;
}

// The grid a Reshape target holds for an input of h0 x w0, moved to h x w: (.., H/s, W/s) or
// (.., H/s * W/s) for a stride s that divides both sizes. False when it holds neither.
bool ResizeReshapeTarget(int64_t h0, int64_t w0, int64_t h, int64_t w, std::vector<int64_t>* dims) {
  const size_t n = dims->size();
  for (const int64_t s : {8, 16, 32, 64}) {
    if (h0 % s || w0 % s || h % s || w % s) continue;
    if (n >= 4 && (*dims)[n - 2] == h0 / s && (*dims)[n - 1] == w0 / s) {
      (*dims)[n - 2] = h / s;
      (*dims)[n - 1] = w / s;
      return true;
    }
    if (n >= 3 && (*dims)[n - 1] == (h0 / s) * (w0 / s)) {
      (*dims)[n - 1] = (h / s) * (w / s);
      return true;
    }
  }
  return false;
}

void ResizeInput(int64_t width, int64_t height, GraphProto* graph, OnnxRewriteReport* report) {
  onnx::ValueInfoProto* input = ImageInput(graph);
  if (!input || !input->type().has_tensor_type()) return;
  auto* shape = input->mutable_type()->mutable_tensor_type()->mutable_shape();
  if (shape->dim_size() != 4 || !shape->dim(2).has_dim_value() || !shape->dim(3).has_dim_value()) return;
  const int64_t h0 = shape->dim(2).dim_value(), w0 = shape->dim(3).dim_value();
  if (h0 == height && w0 == width) return;
  if (!PlausibleDimension(h0) || !PlausibleDimension(w0)) return;
  shape->mutable_dim(2)->set_dim_value(height);
  shape->mutable_dim(3)->set_dim_value(width);
  report->input_width_from = static_cast<int>(w0);
  report->input_height_from = static_cast<int>(h0);
  report->input_width = static_cast<int>(width);
  report->input_height = static_cast<int>(height);
  const GraphIndex index(*graph);
  std::vector<TensorProto> targets;
  for (NodeProto& n : *graph->mutable_node()) {
    if (n.op_type() != "Reshape" || n.input_size() != 2) continue;
    const TensorProto* target = index.Constant(n.input(1));
    if (!target || target->data_type() != TensorProto::INT64) continue;
    std::vector<int64_t> dims = Int64Values(*target);
    if (!ResizeReshapeTarget(h0, w0, height, width, &dims)) continue;
    // A new constant of this node's own: another reader of the old one keeps it.
    TensorProto t;
    t.set_name(fmt::format("{}/mvtrack_resized_{}", n.input(1), report->reshapes_resized));
    t.set_data_type(TensorProto::INT64);
    t.add_dims(static_cast<int64_t>(dims.size()));
    for (const int64_t d : dims) t.add_int64_data(d);
    n.set_input(1, t.name());
    targets.push_back(std::move(t));
    ++report->reshapes_resized;
  }
  for (auto& t : targets) *graph->add_initializer() = std::move(t);
  graph->clear_value_info();  // shapes recorded for the old size
}

}  // namespace

bool OnnxRewriteReport::Changed() const {
  return cut_before_decode || splits_rewritten > 0 || attention_scales_folded > 0 || identities_inlined > 0 ||
         input_width > 0;
}

std::string OnnxRewriteReport::HeadHint() const {
  if (!cut_before_decode) return "";
  if (reg_max > 1) return end_to_end ? "dfl-e2e" : "dfl";
  return end_to_end ? "dist-e2e" : "dist";
}

std::string OnnxRewriteReport::Summary() const {
  if (!Changed()) return "ONNX graph loaded unchanged";
  std::vector<std::string> parts;
  if (cut_before_decode)
    parts.push_back(fmt::format("cut before the box decode at '{}' ({}reg_max {}{})", cut_tensor,
                                box_logits_joined ? "box and class logits joined, " : "", reg_max,
                                end_to_end ? ", its top-k done by mvtrack" : ""));
  if (splits_rewritten) parts.push_back(fmt::format("{} constant-input Split -> attribute", splits_rewritten));
  if (attention_scales_folded)
    parts.push_back(fmt::format("{} attention scale(s) folded into the qkv weights", attention_scales_folded));
  if (identities_inlined) parts.push_back(fmt::format("{} Identity(initializer) inlined", identities_inlined));
  if (input_width > 0)
    parts.push_back(fmt::format("input {}x{} -> {}x{} ({} reshape(s) follow it)", input_width_from, input_height_from,
                                input_width, input_height, reshapes_resized));
  return "ONNX graph rewritten for OpenCV DNN: " + fmt::format("{}", fmt::join(parts, "; "));
}

OnnxRewriteReport RewriteOnnxForOpenCv(const std::string& bytes, const std::string& source_name,
                                       std::string* rewritten, int input_width, int input_height) {
  onnx::ModelProto model;
  if (!model.ParseFromString(bytes) || !model.has_graph())
    throw ParseError(source_name, 0, "not a valid ONNX model (no graph)");
  OnnxRewriteReport report;
  GraphProto* graph = model.mutable_graph();
  try {
    CutBeforeDecode(graph, &report);
    InlineConstantIdentities(graph, &report);
    RewriteConstantSplits(graph, &report);
    FoldAttentionScales(graph, &report);
    if (input_width > 0 && input_height > 0) ResizeInput(input_width, input_height, graph, &report);
  } catch (const DataError& e) {
    throw ParseError(source_name, 0, e.what());
  }
  if (rewritten) *rewritten = report.Changed() ? model.SerializeAsString() : bytes;
  return report;
}

}  // namespace mvtrack
