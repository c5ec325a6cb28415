#include "mvtrack/detection/onnx_model_info.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdint>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "mvtrack/util/error.h"
#include "mvtrack/util/file_util.h"

namespace mvtrack {
namespace {

// Class ids above this are a corrupt `names` value (ultralytics models have up to a few
// thousand classes).
constexpr int kMaxClassId = 100'000;

// Field numbers of onnx.proto3.
constexpr uint32_t kModelGraph = 7, kModelMetadata = 14;
constexpr uint32_t kGraphInput = 11, kGraphInitializer = 5;
constexpr uint32_t kValueInfoName = 1, kValueInfoType = 2;
constexpr uint32_t kTypeTensor = 1, kTensorShape = 2, kShapeDim = 1;
constexpr uint32_t kDimValue = 1, kDimParam = 2;
constexpr uint32_t kEntryKey = 1, kEntryValue = 2;

// A forward-only reader over one protobuf message.
class ProtoReader {
 public:
  ProtoReader(const char* begin, const char* end, const std::string* source)
      : p_(begin), end_(end), source_(source) {}
  bool Done() const { return p_ >= end_; }

  uint64_t Varint() {
    uint64_t v = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      if (p_ >= end_) Fail("truncated varint");
      const auto byte = static_cast<uint8_t>(*p_++);
      v |= static_cast<uint64_t>(byte & 0x7f) << shift;
      if (!(byte & 0x80)) return v;
    }
    Fail("varint too long");
    return 0;
  }

  // Reads a field key; returns the wire type and sets `field`.
  uint32_t Key(uint32_t* field) {
    const uint64_t key = Varint();
    *field = static_cast<uint32_t>(key >> 3);
    return static_cast<uint32_t>(key & 7);
  }

  // A length-delimited payload as a sub-reader.
  ProtoReader Bytes() {
    const uint64_t n = Varint();
    if (n > static_cast<uint64_t>(end_ - p_)) Fail("length beyond the end of the message");
    ProtoReader sub(p_, p_ + n, source_);
    p_ += n;
    return sub;
  }
  std::string String() {
    ProtoReader sub = Bytes();
    return std::string(sub.p_, sub.end_);
  }

  void Skip(uint32_t wire_type) {
    switch (wire_type) {
      case 0: Varint(); return;
      case 1: Advance(8); return;
      case 2: Bytes(); return;
      case 5: Advance(4); return;
      default: Fail(fmt::format("unsupported wire type {}", wire_type));
    }
  }

 private:
  void Advance(size_t n) {
    if (n > static_cast<size_t>(end_ - p_)) Fail("truncated fixed-size field");
    p_ += n;
  }
  [[noreturn]] void Fail(const std::string& what) const {
    throw ParseError(*source_, 0, "not a valid ONNX model: " + what);
  }
  const char* p_;
  const char* end_;
  const std::string* source_;
};

std::vector<long long> ReadInputShape(ProtoReader value_info) {
  std::vector<long long> shape;
  uint32_t field = 0;
  while (!value_info.Done()) {
    const uint32_t wt = value_info.Key(&field);
    if (field != kValueInfoType || wt != 2) { value_info.Skip(wt); continue; }
    ProtoReader type = value_info.Bytes();
    while (!type.Done()) {
      const uint32_t wt2 = type.Key(&field);
      if (field != kTypeTensor || wt2 != 2) { type.Skip(wt2); continue; }
      ProtoReader tensor = type.Bytes();
      while (!tensor.Done()) {
        const uint32_t wt3 = tensor.Key(&field);
        if (field != kTensorShape || wt3 != 2) { tensor.Skip(wt3); continue; }
        ProtoReader dims = tensor.Bytes();
        while (!dims.Done()) {
          const uint32_t wt4 = dims.Key(&field);
          if (field != kShapeDim || wt4 != 2) { dims.Skip(wt4); continue; }
          ProtoReader dim = dims.Bytes();
          long long value = -1;
          while (!dim.Done()) {
            const uint32_t wt5 = dim.Key(&field);
            if (field == kDimValue && wt5 == 0) value = static_cast<long long>(dim.Varint());
            else if (field == kDimParam) { dim.Skip(wt5); value = -1; }
            else dim.Skip(wt5);
          }
          shape.push_back(value);
        }
      }
    }
  }
  return shape;
}

// The shape of the first graph input that is not an initializer (old exporters list
// initializers among the inputs too).
std::vector<long long> ReadGraphInputShape(ProtoReader graph) {
  std::vector<std::pair<std::string, std::vector<long long>>> inputs;
  std::vector<std::string> initializers;
  uint32_t field = 0;
  while (!graph.Done()) {
    const uint32_t wt = graph.Key(&field);
    if (field == kGraphInput && wt == 2) {
      ProtoReader vi = graph.Bytes();
      ProtoReader name_reader = vi;
      std::string name;
      uint32_t f2 = 0;
      while (!name_reader.Done()) {
        const uint32_t wt2 = name_reader.Key(&f2);
        if (f2 == kValueInfoName && wt2 == 2) name = name_reader.String();
        else name_reader.Skip(wt2);
      }
      inputs.emplace_back(name, ReadInputShape(vi));
    } else if (field == kGraphInitializer && wt == 2) {
      ProtoReader tensor = graph.Bytes();
      uint32_t f2 = 0;
      while (!tensor.Done()) {
        const uint32_t wt2 = tensor.Key(&f2);
        if (f2 == 8 && wt2 == 2) initializers.push_back(tensor.String());  // TensorProto.name
        else tensor.Skip(wt2);
      }
    } else {
      graph.Skip(wt);
    }
  }
  for (const auto& [name, shape] : inputs) {
    if (std::find(initializers.begin(), initializers.end(), name) == initializers.end()) return shape;
  }
  return {};
}

std::string Trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r\n") - a + 1);
}

std::vector<std::string> NamesFromIdMap(const std::map<int, std::string>& by_id,
                                        const std::string& source_name) {
  std::vector<std::string> names;
  for (const auto& [id, name] : by_id) {
    if (id != static_cast<int>(names.size()))
      throw ParseError(source_name, 0, fmt::format("class names: ids must be 0..{} without gaps, "
                                                   "missing {}", by_id.size() - 1, names.size()));
    names.push_back(name);
  }
  return names;
}

}  // namespace

bool OnnxModelInfo::HasStaticInputSize() const {
  return input_shape.size() == 4 && input_shape[2] > 0 && input_shape[3] > 0;
}

OnnxModelInfo ParseOnnxModelInfo(const std::string& bytes, const std::string& source_name) {
  OnnxModelInfo info;
  ProtoReader model(bytes.data(), bytes.data() + bytes.size(), &source_name);
  uint32_t field = 0;
  bool has_graph = false;
  while (!model.Done()) {
    const uint32_t wt = model.Key(&field);
    if (field == kModelGraph && wt == 2) {
      info.input_shape = ReadGraphInputShape(model.Bytes());
      has_graph = true;
    } else if (field == kModelMetadata && wt == 2) {
      ProtoReader entry = model.Bytes();
      std::string key, value;
      uint32_t f2 = 0;
      while (!entry.Done()) {
        const uint32_t wt2 = entry.Key(&f2);
        if (f2 == kEntryKey && wt2 == 2) key = entry.String();
        else if (f2 == kEntryValue && wt2 == 2) value = entry.String();
        else entry.Skip(wt2);
      }
      info.metadata[key] = value;
    } else {
      model.Skip(wt);
    }
  }
  if (!has_graph) throw ParseError(source_name, 0, "not a valid ONNX model: no graph");
  return info;
}

OnnxModelInfo ReadOnnxModelInfo(const std::filesystem::path& path) {
  return ParseOnnxModelInfo(ReadFileToString(path), path.string());
}

std::vector<std::string> ParseUltralyticsNames(const std::string& text, const std::string& source_name) {
  const std::string t = Trim(text);
  if (t.size() < 2 || t.front() != '{' || t.back() != '}')
    throw ParseError(source_name, 0, fmt::format("class names: expected a dict like "
                                                 "\"{{0: 'person'}}\", got '{}'", t.substr(0, 40)));
  // Entries `<int>: '<name>'` or `<int>: "<name>"`, comma-separated (a trailing comma too);
  // names with quotes of the other kind work. Read by hand: std::regex recurses per
  // character and overflows the stack on a long value.
  const std::string body = t.substr(1, t.size() - 2);
  const auto fail = [&](size_t at) -> void {
    throw ParseError(source_name, 0, fmt::format("class names: cannot parse near '{}'", body.substr(at, 30)));
  };
  const auto skip_space = [&](size_t i) {
    while (i < body.size() && std::isspace(static_cast<unsigned char>(body[i]))) ++i;
    return i;
  };
  std::map<int, std::string> by_id;
  size_t i = skip_space(0);
  while (i < body.size()) {
    const size_t entry = i;
    int id = 0;
    const auto [end, ec] = std::from_chars(body.data() + i, body.data() + body.size(), id);
    if (ec == std::errc::result_out_of_range || (ec == std::errc() && (id < 0 || id > kMaxClassId)))
      throw ParseError(source_name, 0, fmt::format("class names: class id '{}' is not in 0..{}",
                                                   body.substr(i, std::min<size_t>(end - body.data() - i, 30)),
                                                   kMaxClassId));
    if (ec != std::errc() || body[i] == '-' || body[i] == '+') fail(entry);
    i = skip_space(static_cast<size_t>(end - body.data()));
    if (i >= body.size() || body[i] != ':') fail(entry);
    i = skip_space(i + 1);
    if (i >= body.size() || (body[i] != '\'' && body[i] != '"')) fail(entry);
    const size_t close = body.find(body[i], i + 1);
    if (close == std::string::npos) fail(entry);
    if (!by_id.emplace(id, body.substr(i + 1, close - i - 1)).second)
      throw ParseError(source_name, 0, fmt::format("class names: duplicate id {}", id));
    i = skip_space(close + 1);
    if (i < body.size()) {
      if (body[i] != ',') fail(entry);
      i = skip_space(i + 1);
    }
  }
  if (by_id.empty()) throw ParseError(source_name, 0, "class names: empty dict");
  return NamesFromIdMap(by_id, source_name);
}

std::vector<std::string> ReadNamesFile(const std::filesystem::path& path) {
  const std::string text = ReadFileToString(path);
  const std::string trimmed = Trim(text);
  if (!trimmed.empty() && trimmed.front() == '{') return ParseUltralyticsNames(trimmed, path.string());
  if (trimmed.rfind("names:", 0) == 0 || text.find("\nnames:") != std::string::npos) {
    YAML::Node root;
    try {
      root = YAML::Load(text);
    } catch (const YAML::Exception& e) {
      throw ParseError(path.string(), e.mark.line + 1, e.msg);
    }
    const YAML::Node names = root["names"];
    try {
      if (names.IsSequence()) return names.as<std::vector<std::string>>();
      if (names.IsMap()) {
        std::map<int, std::string> by_id;
        for (const auto& kv : names) by_id[kv.first.as<int>()] = kv.second.as<std::string>();
        return NamesFromIdMap(by_id, path.string());
      }
    } catch (const YAML::Exception& e) {  // a name that is a list, an id that is not a number
      throw ParseError(path.string(), e.mark.line + 1,
                       "names: expected class names (a list, or a map from class id to name)");
    }
    throw ParseError(path.string(), 0, "names: expected a list or a map");
  }
  std::vector<std::string> names;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    line = Trim(line);
    if (line.empty() || line[0] == '#') continue;
    names.push_back(line);
  }
  if (names.empty()) throw ParseError(path.string(), 0, "no class names");
  return names;
}

}  // namespace mvtrack
