#pragma once
// What mvtrack needs from an ONNX file that OpenCV's DNN does not expose: the metadata
// (ultralytics writes `names`, `stride`, `imgsz` there) and the input shape. Read with a
// minimal protobuf walk of ModelProto (fields: graph = 7, metadata_props = 14).

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace mvtrack {

struct OnnxModelInfo {
  std::map<std::string, std::string> metadata;
  // Dimensions of the first graph input (NCHW); -1 for a symbolic (dynamic) dimension.
  std::vector<long long> input_shape;

  // True when height and width are fixed numbers.
  bool HasStaticInputSize() const;
};

// Throws FileError when unreadable and ParseError when `path` is not a valid protobuf.
OnnxModelInfo ReadOnnxModelInfo(const std::filesystem::path& path);
OnnxModelInfo ParseOnnxModelInfo(const std::string& bytes, const std::string& source_name);

// Class names from ultralytics' `names` metadata, a Python dict literal such as
// "{0: 'person', 1: 'bicycle'}" (ids 0..n-1, any order). Throws ParseError otherwise.
std::vector<std::string> ParseUltralyticsNames(const std::string& text, const std::string& source_name);

// A names file: one class name per line (line i is class i), or a dict literal as above, or
// a YAML `names:` list / map (ultralytics' data.yaml). Blank lines and `#` comments skipped
// in the line format.
std::vector<std::string> ReadNamesFile(const std::filesystem::path& path);

}  // namespace mvtrack
