#pragma once
// OpenCV FileStorage documents read without OpenCV's parser (internal to the io module).
// OpenCV 4.6's cv::FileStorage parser reads a null pointer (SEGV) on some malformed XML, so
// untrusted bytes go to yaml-cpp (the YAML flavour, "%YAML:1.0" and !!opencv-matrix, and the
// JSON flavour, which yaml-cpp reads as YAML) or tinyxml2 (the XML flavour, <opencv_storage>
// with type_id="opencv-matrix" elements and whitespace-separated number lists), which build
// the same tree as OpenCV's FileNode: maps, lists, integers, reals and strings.

#include <string>
#include <vector>

namespace mvtrack {

struct StorageNode {
  enum class Kind { kNone, kInt, kReal, kString, kSeq, kMap };
  Kind kind = Kind::kNone;
  int line = 0;                    // 1-based line in the file where the node starts; 0 for the top-level map
  std::string type_id;             // "opencv-matrix" for a matrix (YAML tag, XML attribute or JSON key)
  std::string text;                // a scalar as written (a string's value, a number's digits)
  double real = 0;                 // kInt and kReal
  long long integer = 0;           // kInt
  std::vector<std::string> keys;   // kMap: the keys, in file order, each once
  std::vector<StorageNode> items;  // kSeq: the items; kMap: the value of keys[i]

  bool IsNumber() const { return kind == Kind::kInt || kind == Kind::kReal; }
  // The value of `key` in a map; nullptr when it is absent, empty (a key without a value,
  // like an empty element) or this is not a map.
  const StorageNode* Find(const std::string& key) const;
};

// The top-level map of an OpenCV FileStorage text. The flavour is OpenCV's: XML when the
// first non-blank character is '<', else YAML (JSON included); only the first YAML document
// is read. Throws ParseError(source, line, ...) for malformed text ("not a valid OpenCV
// FileStorage file: ..."), a top level that is not a map, a key listed twice, a YAML alias,
// an XML element mixing list items <_> with keys, nesting deeper than 32 levels or more than
// 100,000 values (a calibration holds a few hundred).
StorageNode ParseOpenCvStorage(const std::string& text, const std::string& source);

}  // namespace mvtrack
