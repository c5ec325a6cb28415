#include "mvtrack/io/opencv_storage.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <limits>
#include <optional>
#include <sstream>
#include <unordered_map>

#include <fmt/format.h>
#include <tinyxml2.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/exceptions.h>
#include <yaml-cpp/mark.h>
#include <yaml-cpp/parser.h>

#include "mvtrack/io/format_util.h"
#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

using Kind = StorageNode::Kind;

// A calibration nests four levels (cameras, camera, matrix, data) and holds a few hundred
// numbers; the limits keep a hostile file from costing more than a few megabytes.
constexpr int kMaxDepth = 32;
constexpr size_t kMaxNodes = 100000;
constexpr const char* kInvalid = "not a valid OpenCV FileStorage file";

// Numbers as OpenCV writes them ("1.5e+03", "0.", ".Nan", "-.Inf") and as people do ("nan").
bool ParseReal(const std::string& s, double* value) {
  std::string lower(s);
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  const size_t sign = !lower.empty() && (lower[0] == '+' || lower[0] == '-') ? 1 : 0;
  const std::string body = lower.substr(sign);
  if (body == ".nan" || body == ".inf") {
    *value = body == ".nan" ? std::numeric_limits<double>::quiet_NaN() : std::numeric_limits<double>::infinity();
    if (sign && lower[0] == '-') *value = -*value;
    return true;
  }
  if (const std::optional<double> parsed = TryParseDouble(s)) {
    *value = *parsed;
    return true;
  }
  // Beyond double's range (TryParseDouble refuses it): OpenCV reads 1e999 as infinite, 1e-999 as zero.
  const std::string_view digits = WithoutLeadingPlus(s);
  const char* end = digits.data() + digits.size();
  const auto [ptr, ec] = std::from_chars(digits.data(), end, *value);
  if (ptr != end || digits.empty() || ec != std::errc::result_out_of_range) return false;
  const size_t e = lower.find('e');
  const bool tiny = e != std::string::npos && e + 1 < lower.size() && lower[e + 1] == '-';
  *value = tiny ? 0.0 : std::numeric_limits<double>::infinity();
  if (s[0] == '-') *value = -*value;
  return true;
}

// A scalar: a number when it reads as one and was not quoted, else a string.
StorageNode Scalar(const std::string& value, bool quoted, int line) {
  StorageNode node;
  node.line = line;
  node.text = value;
  node.kind = Kind::kString;
  if (quoted) return node;
  if (const std::optional<long long> integer = TryParseInteger(value)) {
    node.integer = *integer;
    node.kind = Kind::kInt;
    node.real = static_cast<double>(node.integer);
  } else if (ParseReal(value, &node.real)) {
    node.kind = Kind::kReal;
  }
  return node;
}

// Builds the tree of maps and lists as they close; keys are checked once each per map.
class TreeBuilder {
 public:
  explicit TreeBuilder(const std::string& source) : source_(source) {}

  void Open(Kind kind, int line, const std::string& type_id) {
    if (static_cast<int>(open_.size()) >= kMaxDepth)
      throw ParseError(source_, line, fmt::format("{}: nested deeper than {} levels", kInvalid, kMaxDepth));
    Count(line);
    Frame frame;
    frame.node.kind = kind;
    frame.node.line = line;
    frame.node.type_id = type_id;
    open_.push_back(std::move(frame));
  }
  void Close() {
    StorageNode node = std::move(open_.back().node);
    open_.pop_back();
    Add(std::move(node));
  }
  bool InMap() const { return !open_.empty() && open_.back().node.kind == Kind::kMap; }
  // In a map: the next node is a key (else a value).
  void Key(const std::string& key, int line) {
    Frame& frame = open_.back();
    const auto [it, inserted] = frame.key_lines.emplace(key, line);
    if (!inserted)
      throw ParseError(source_, line, fmt::format("key '{}' listed twice (first at line {})", key, it->second));
    frame.pending_key = key;
    frame.has_key = true;
  }
  bool ExpectsKey() const { return InMap() && !open_.back().has_key; }
  void Add(StorageNode node) {
    if (node.kind != Kind::kSeq && node.kind != Kind::kMap) Count(node.line);
    if (open_.empty()) {
      root_ = std::move(node);
      return;
    }
    Frame& frame = open_.back();
    if (frame.node.kind == Kind::kMap) {
      MVTRACK_CHECK(frame.has_key);
      frame.has_key = false;
      // The JSON flavour writes a matrix's type as a key.
      if (frame.pending_key == "type_id" && node.kind == Kind::kString) {
        frame.node.type_id = node.text;
        return;
      }
      frame.node.keys.push_back(std::move(frame.pending_key));
    }
    frame.node.items.push_back(std::move(node));
  }
  StorageNode TakeRoot() { return std::move(root_); }

 private:
  struct Frame {
    StorageNode node;
    std::unordered_map<std::string, int> key_lines;
    std::string pending_key;
    bool has_key = false;
  };
  void Count(int line) {
    if (++nodes_ > kMaxNodes)
      throw ParseError(source_, line, fmt::format("{}: more than {} values", kInvalid, kMaxNodes));
  }

  const std::string& source_;
  std::vector<Frame> open_;
  StorageNode root_;
  size_t nodes_ = 0;
};

// yaml-cpp's events into the tree. Tags: "!" marks a quoted scalar, "?" a plain one,
// "tag:yaml.org,2002:opencv-matrix" is OpenCV's "!!opencv-matrix".
class YamlTreeHandler : public YAML::EventHandler {
 public:
  explicit YamlTreeHandler(const std::string& source) : source_(source), tree_(source) {}
  StorageNode TakeRoot() { return tree_.TakeRoot(); }

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override {
    if (tree_.ExpectsKey()) throw ParseError(source_, Line(mark), "expected a key, got nothing");
    StorageNode node;
    node.line = Line(mark);
    tree_.Add(std::move(node));
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override {
    throw ParseError(source_, Line(mark), fmt::format("{}: YAML aliases (*name) are not supported", kInvalid));
  }
  void OnScalar(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t, const std::string& value) override {
    if (tree_.ExpectsKey()) {
      tree_.Key(value, Line(mark));
      return;
    }
    const bool quoted = tag == "!" || tag == "tag:yaml.org,2002:str";
    tree_.Add(Scalar(value, quoted, Line(mark)));
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    Open(Kind::kSeq, mark, tag);
  }
  void OnSequenceEnd() override { tree_.Close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t, YAML::EmitterStyle::value) override {
    Open(Kind::kMap, mark, tag);
  }
  void OnMapEnd() override { tree_.Close(); }

 private:
  static int Line(const YAML::Mark& mark) { return mark.line >= 0 ? mark.line + 1 : 0; }
  void Open(Kind kind, const YAML::Mark& mark, const std::string& tag) {
    if (tree_.ExpectsKey()) throw ParseError(source_, Line(mark), "expected a key, got a list or map");
    const std::string yaml_prefix = "tag:yaml.org,2002:";
    const std::string type_id = tag.rfind(yaml_prefix, 0) == 0 ? tag.substr(yaml_prefix.size())
                                : tag == "?" || tag == "!"     ? std::string()
                                                               : tag;
    tree_.Open(kind, Line(mark), type_id);
  }

  const std::string& source_;
  TreeBuilder tree_;
};

// yaml-cpp quotes the offending byte in some messages ("unknown escape character: \xff").
std::string Printable(const std::string& message) {
  std::string out;
  for (const unsigned char c : message) out += c >= 0x20 && c < 0x7f ? std::string(1, c) : fmt::format("\\x{:02x}", c);
  return out;
}

StorageNode ParseYaml(std::string text, const std::string& source) {
  // OpenCV writes "%YAML:1.0", which is not YAML's "%YAML 1.0": blank the line (keeping
  // the line numbers).
  const size_t start = text.find_first_not_of(" \t\r\n\xEF\xBB\xBF");
  if (start != std::string::npos && text.compare(start, 5, "%YAML") == 0)
    std::fill(text.begin() + start, std::find(text.begin() + start, text.end(), '\n'), ' ');
  std::istringstream in(text);
  YamlTreeHandler handler(source);
  try {
    YAML::Parser parser(in);
    if (!parser.HandleNextDocument(handler)) throw ParseError(source, 0, "empty file: expected a map of keys");
  } catch (const YAML::Exception& e) {
    throw ParseError(source, e.mark.line >= 0 ? e.mark.line + 1 : 0,
                     fmt::format("{}: invalid YAML: {}", kInvalid, Printable(e.msg)));
  }
  return handler.TakeRoot();
}

// An XML element's text as OpenCV reads it: whitespace-separated tokens, a "quoted" one
// holding spaces; each a number or a string, with its own line (tinyxml2 gives a text the
// line of its first non-blank character).
void AddXmlTokens(const std::string& text, int first_line, const std::string& source,
                  std::vector<StorageNode>* tokens) {
  size_t i = 0, counted = std::min(text.find_first_not_of(" \t\r\n"), text.size());
  int line = first_line;
  while (true) {
    i = text.find_first_not_of(" \t\r\n", i);
    if (i == std::string::npos) return;
    line += static_cast<int>(std::count(text.begin() + counted, text.begin() + i, '\n'));
    counted = i;
    if (tokens->size() >= kMaxNodes)
      throw ParseError(source, line, fmt::format("{}: more than {} values", kInvalid, kMaxNodes));
    if (text[i] == '"') {
      const size_t close = text.find('"', i + 1);
      if (close == std::string::npos)
        throw ParseError(source, line, fmt::format("{}: a string opened with \" is not closed", kInvalid));
      tokens->push_back(Scalar(text.substr(i + 1, close - i - 1), true, line));
      i = close + 1;
    } else {
      const size_t end = std::min(text.find_first_of(" \t\r\n", i), text.size());
      tokens->push_back(Scalar(text.substr(i, end - i), false, line));
      i = end;
    }
  }
}

void AddXmlElement(const tinyxml2::XMLElement& element, const std::string& source, TreeBuilder* tree, int depth);

// The content of `element`: child elements make a map (or a list when all are <_>), text
// one scalar or a list of them, nothing an empty node.
void AddXmlContent(const tinyxml2::XMLElement& element, const std::string& source, TreeBuilder* tree, int depth) {
  const int line = element.GetLineNum();
  const char* type_id = element.Attribute("type_id");
  std::vector<StorageNode> tokens;
  int items = 0, keys = 0;
  for (const tinyxml2::XMLNode* child = element.FirstChild(); child; child = child->NextSibling()) {
    if (const tinyxml2::XMLElement* e = child->ToElement()) {
      (std::string(e->Name()) == "_" ? items : keys) += 1;
    } else if (const tinyxml2::XMLText* t = child->ToText()) {
      AddXmlTokens(t->Value(), t->GetLineNum(), source, &tokens);
    }
  }
  if (items > 0 && keys > 0)
    throw ParseError(source, line, fmt::format("{}: <{}> mixes list items <_> with keys", kInvalid, element.Name()));
  if ((items > 0 || keys > 0) && !tokens.empty())
    throw ParseError(source, line, fmt::format("{}: <{}> mixes text with elements", kInvalid, element.Name()));
  if (items > 0 || keys > 0 || tokens.size() > 1) {
    tree->Open(keys > 0 ? Kind::kMap : Kind::kSeq, line, type_id ? type_id : "");
    for (StorageNode& token : tokens) tree->Add(std::move(token));
    for (const tinyxml2::XMLElement* e = element.FirstChildElement(); e; e = e->NextSiblingElement())
      AddXmlElement(*e, source, tree, depth + 1);
    tree->Close();
  } else if (tokens.size() == 1) {
    tree->Add(std::move(tokens[0]));
  } else {
    StorageNode empty;
    empty.line = line;
    tree->Add(std::move(empty));
  }
}

void AddXmlElement(const tinyxml2::XMLElement& element, const std::string& source, TreeBuilder* tree, int depth) {
  if (depth > kMaxDepth)
    throw ParseError(source, element.GetLineNum(),
                     fmt::format("{}: nested deeper than {} levels", kInvalid, kMaxDepth));
  if (tree->InMap()) tree->Key(element.Name(), element.GetLineNum());
  AddXmlContent(element, source, tree, depth);
}

StorageNode ParseXml(const std::string& text, const std::string& source) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS)
    throw ParseError(source, doc.ErrorLineNum(), fmt::format("{}: invalid XML: {}", kInvalid, doc.ErrorName()));
  const tinyxml2::XMLElement* root = doc.RootElement();
  if (!root || std::string(root->Name()) != "opencv_storage")
    throw ParseError(source, root ? root->GetLineNum() : 0,
                     fmt::format("{}: expected the root element <opencv_storage>", kInvalid));
  TreeBuilder tree(source);
  tree.Open(Kind::kMap, root->GetLineNum(), "");
  for (const tinyxml2::XMLElement* e = root->FirstChildElement(); e; e = e->NextSiblingElement())
    AddXmlElement(*e, source, &tree, 1);
  tree.Close();
  return tree.TakeRoot();
}

}  // namespace

const StorageNode* StorageNode::Find(const std::string& key) const {
  if (kind != Kind::kMap) return nullptr;
  for (size_t i = 0; i < keys.size(); ++i)
    if (keys[i] == key) return items[i].kind == Kind::kNone ? nullptr : &items[i];
  return nullptr;
}

StorageNode ParseOpenCvStorage(const std::string& text, const std::string& source) {
  const size_t start = text.find_first_not_of(" \t\r\n\xEF\xBB\xBF");
  if (start == std::string::npos) throw ParseError(source, 0, "empty file: expected an OpenCV FileStorage map");
  StorageNode root = text[start] == '<' ? ParseXml(text, source) : ParseYaml(text, source);
  if (root.kind != Kind::kMap)
    throw ParseError(source, root.line, fmt::format("{}: expected a map of keys at the top level", kInvalid));
  root.line = 0;  // a key missing at the top level is missing from the whole file
  return root;
}

}  // namespace mvtrack
