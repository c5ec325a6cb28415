#include "mvtrack/io/opencv_matrix.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <iterator>

#include <fmt/format.h>

#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

using Kind = StorageNode::Kind;

// OpenCV allocates rows x cols before it reads `data`; a calibration matrix has at most a
// few dozen numbers.
constexpr int kMaxMatrixElements = 64;

// OpenCV's element types (dt): the range of the integer ones; 'f' rounds to float.
struct ElementType {
  char symbol;
  double lowest;
  double highest;
};
constexpr ElementType kElementTypes[] = {
    {'u', 0, 255}, {'c', -128, 127}, {'w', 0, 65535}, {'s', -32768, 32767},
    {'i', -2147483648.0, 2147483647.0}, {'f', 0, 0}, {'d', 0, 0}};  // f, d: no range to saturate to

// dt of a single-channel matrix ("d", "1d"); ParseError for another or several channels.
char ReadElementType(const StorageNode& dt, const std::string& source, const std::string& key) {
  const std::string& s = dt.text;
  size_t digits = 0;
  while (digits < s.size() && std::isdigit(static_cast<unsigned char>(s[digits]))) ++digits;
  const bool known = dt.kind == Kind::kString && s.size() == digits + 1 &&
                     std::any_of(std::begin(kElementTypes), std::end(kElementTypes),
                                 [&](const ElementType& t) { return t.symbol == s.back(); });
  if (!known)
    throw ParseError(
        source, dt.line,
        fmt::format("{}: dt: expected an OpenCV element type (u, c, w, s, i, f or d), got '{}'", key, dt.text));
  if (digits > 0 && s.substr(0, digits) != "1")
    throw ParseError(source, dt.line, fmt::format("{}: expected a single-channel matrix, got dt '{}'", key, s));
  return s.back();
}

// `value` stored as OpenCV stores it in an element of type `symbol` (rounded, saturated).
double AsElement(double value, char symbol) {
  if (symbol == 'd') return value;
  if (symbol == 'f') return static_cast<double>(static_cast<float>(value));
  for (const ElementType& t : kElementTypes)
    if (t.symbol == symbol) return std::clamp(std::nearbyint(value), t.lowest, t.highest);
  MVTRACK_CHECK(false);
  return value;
}

StorageMatrix ReadMatrixMap(const StorageNode& node, const std::string& source, const std::string& key) {
  const StorageNode *rows = node.Find("rows"), *cols = node.Find("cols"), *dt = node.Find("dt"),
                    *data = node.Find("data");
  if (!rows || !cols || !dt || rows->kind != Kind::kInt || cols->kind != Kind::kInt ||
      (data && data->kind != Kind::kSeq && !data->IsNumber()))
    throw ParseError(source, node.line, fmt::format("{}: expected an opencv-matrix (rows, cols, dt, data)", key));
  std::vector<const StorageNode*> numbers;
  if (data && data->kind == Kind::kSeq) {
    for (const StorageNode& x : data->items) numbers.push_back(&x);
  } else if (data) {
    numbers.push_back(data);  // OpenCV's XML writes a 1x1 matrix's data as one number
  }
  const long long r = rows->integer, c = cols->integer;
  if (r < 1 || c < 1 || r > kMaxMatrixElements || c > kMaxMatrixElements || r * c > kMaxMatrixElements ||
      static_cast<size_t>(r * c) != numbers.size())
    throw ParseError(source, node.line,
                     fmt::format("{}: rows {} x cols {} does not match {} data values (at most {} expected)", key, r, c,
                                 numbers.size(), kMaxMatrixElements));
  const char symbol = ReadElementType(*dt, source, key);
  StorageMatrix m;
  m.rows = static_cast<int>(r);
  m.cols = static_cast<int>(c);
  for (const StorageNode* x : numbers) {
    if (!x->IsNumber())
      throw ParseError(source, x->line, fmt::format("{}: data: expected numbers, got '{}'", key, x->text));
    m.values.push_back(std::isfinite(x->real) ? AsElement(x->real, symbol) : x->real);
  }
  return m;
}

// A list of numbers is one row, a list of lists of numbers one row per list.
StorageMatrix ReadMatrixList(const StorageNode& node, const std::string& source, const std::string& key) {
  StorageMatrix m;
  const bool nested = !node.items.empty() && node.items[0].kind == Kind::kSeq;
  for (const StorageNode& item : node.items) {
    const std::vector<StorageNode>& row = nested ? item.items : node.items;
    if (nested && item.kind != Kind::kSeq)
      throw ParseError(source, item.line, fmt::format("{}: expected numbers", key));
    if (nested && m.rows > 0 && static_cast<int>(row.size()) != m.cols)
      throw ParseError(source, item.line, fmt::format("{}: rows of unequal length", key));
    for (const StorageNode& x : row) {
      if (!x.IsNumber()) throw ParseError(source, x.line, fmt::format("{}: expected numbers", key));
      m.values.push_back(x.real);
    }
    m.rows += 1;
    m.cols = static_cast<int>(row.size());
    if (!nested) break;
  }
  return m;
}

}  // namespace

StorageMatrix ReadStorageMatrix(const StorageNode& node, const std::string& source, const std::string& key) {
  StorageMatrix m;
  if (node.kind == Kind::kMap) {
    m = ReadMatrixMap(node, source, key);
  } else if (node.kind == Kind::kSeq) {
    m = ReadMatrixList(node, source, key);
  } else {
    throw ParseError(source, node.line, fmt::format("{}: expected a matrix", key));
  }
  for (size_t i = 0; i < m.values.size(); ++i)
    if (!std::isfinite(m.values[i]))
      throw ParseError(source, node.line,
                       fmt::format("{}: element {}: expected a finite number, got {}", key, i, m.values[i]));
  return m;
}

}  // namespace mvtrack
