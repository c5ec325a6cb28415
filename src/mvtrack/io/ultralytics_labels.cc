#include "mvtrack/io/ultralytics_labels.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <map>
#include <set>

#include <fmt/format.h>

#include "mvtrack/io/text_fields.h"
#include "mvtrack/io/yaml_util.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/file_util.h"
#include "mvtrack/util/options_yaml.h"

namespace mvtrack {
namespace {

constexpr int kNumFields = 6;  // cls cx cy w h conf
constexpr const char* kFieldNames[kNumFields] = {"cls", "cx", "cy", "w", "h", "conf"};
// A centre this far outside [0, 1] is not a normalised coordinate (pixels, or another layout).
constexpr double kMinNormalisedCentre = -0.5;
constexpr double kMaxNormalisedCentre = 1.5;

void CheckNames(const std::vector<std::string>& names, const std::string& source) {
  if (names.empty()) throw ParseError(source, 0, "expected at least one class name");
  std::set<std::string> seen;
  for (size_t i = 0; i < names.size(); ++i) {
    if (names[i].empty()) throw ParseError(source, 0, fmt::format("class {}: empty name", i));
    if (!seen.insert(names[i]).second)
      throw ParseError(source, 0, fmt::format("class {}: duplicate name '{}'", i, names[i]));
  }
}

std::vector<std::string> ReadYamlNames(const std::filesystem::path& path) {
  const std::string source = path.string();
  const YAML::Node root = LoadYamlDocument(ReadFileToString(path), source);
  RequireMap(root, source, "names file");
  const YAML::Node names = root["names"];
  if (!names) throw ParseError(source, YamlLine(root), "expected a 'names:' list or map");
  std::vector<std::string> out;
  if (names.IsSequence()) {
    for (size_t i = 0; i < names.size(); ++i) out.push_back(ReadString(names[i], source, fmt::format("names[{}]", i)));
  } else if (names.IsMap()) {
    std::map<long, std::string> by_index;
    for (const auto& kv : names) {
      long index = -1;
      if (!YAML::convert<long>::decode(kv.first, index) || index < 0)
        throw ParseError(source, YamlLine(kv.first),
                         fmt::format("names: expected a class index as key, got '{}'", kv.first.Scalar()));
      by_index[index] = ReadString(kv.second, source, fmt::format("names[{}]", index));
    }
    long expected = 0;
    for (const auto& [index, name] : by_index) {
      if (index != expected)
        throw ParseError(source, YamlLine(names), fmt::format("names: class index {} is missing", expected));
      out.push_back(name);
      ++expected;
    }
  } else {
    throw ParseError(source, YamlLine(names), "names: expected a list or a map");
  }
  return out;
}

std::vector<std::string> ReadLineNames(const std::filesystem::path& path) {
  std::ifstream in = OpenForReading(path);
  std::vector<std::string> out;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    out.push_back(line);
  }
  while (!out.empty() && out.back().find_first_not_of(" \t") == std::string::npos) out.pop_back();
  return out;
}

struct LabelFile {
  std::filesystem::path path;
  long number = 0;
};

// Splits "video_12" into ("video_", 12); false when the name has no trailing digits.
bool SplitTrailingNumber(const std::string& name, std::string* stem, long* number) {
  size_t i = name.size();
  while (i > 0 && std::isdigit(static_cast<unsigned char>(name[i - 1]))) --i;
  if (i == name.size() || name.size() - i > 12) return false;
  *stem = name.substr(0, i);
  *number = std::stol(name.substr(i));
  return true;
}

void ReadLabelFile(const LabelFile& file, size_t frame, const UltralyticsImportOptions& options,
                   CameraDetections* out) {
  const std::string source = file.path.string();
  std::ifstream in = OpenForReading(file.path);
  ForEachDataLine(in, source, FieldSeparator::kWhitespace, [&](const DataLine& line) {
    const int line_number = line.number;
    const std::vector<std::string_view>& fields = line.fields;
    if (fields.size() != kNumFields)
      throw ParseError(source, line_number,
                       fmt::format("expected 6 fields 'cls cx cy w h conf' (ultralytics --save-txt "
                                   "--save-conf, detection boxes), got {}",
                                   fields.size()));
    double v[kNumFields];
    for (int i = 0; i < kNumFields; ++i)
      v[i] = ParseFiniteDoubleField(fields[i], {&source, line_number, i + 1, kFieldNames[i]});
    const long cls = ParseIntegerField(fields[0], {&source, line_number, 1, "cls"});
    if (cls < 0 || cls >= static_cast<long>(options.class_names.size()))
      throw ParseError(source, line_number,
                       fmt::format("column 1 (cls): expected a class index in [0, {}] of the names list, got {}",
                                   options.class_names.size() - 1, cls));
    for (int i : {1, 2})
      if (v[i] < kMinNormalisedCentre || v[i] > kMaxNormalisedCentre)
        throw ParseError(source, line_number,
                         fmt::format("column {} ({}): expected a coordinate normalised to the image size, got {}",
                                     i + 1, kFieldNames[i], fields[i]));
    for (int i : {3, 4})
      if (v[i] < 0)
        throw ParseError(source, line_number,
                         fmt::format("column {} ({}): expected a non-negative size, got {}", i + 1, kFieldNames[i],
                                     fields[i]));
    if (v[5] < 0 || v[5] > 1)
      throw ParseError(source, line_number, fmt::format("column 6 (conf): expected a confidence in [0, 1], got {}", fields[5]));
    Detection d;
    d.class_id = static_cast<int>(cls);
    d.x_centre_px = v[1] * options.image_width_px;
    d.y_centre_px = v[2] * options.image_height_px;
    d.width_px = v[3] * options.image_width_px;
    d.height_px = v[4] * options.image_height_px;
    d.confidence = v[5];
    out->frames[frame].push_back(d);
  });
}

}  // namespace

std::vector<std::string> ReadClassNames(const std::filesystem::path& path) {
  const std::string ext = path.extension().string();
  std::vector<std::string> names = (ext == ".yaml" || ext == ".yml") ? ReadYamlNames(path) : ReadLineNames(path);
  CheckNames(names, path.string());
  return names;
}

void WriteClassNames(const std::filesystem::path& path, const std::vector<std::string>& names) {
  WriteFileAtomically(path, [&](std::ostream& out) {
    for (const std::string& name : names) out << name << '\n';
  });
}

CameraDetections ReadUltralyticsLabels(const std::filesystem::path& folder, const UltralyticsImportOptions& options) {
  MVTRACK_CHECK_OPTION(!options.class_names.empty(), "{}: ultralytics labels need the class names (a names file)",
                       folder.string());
  MVTRACK_CHECK_OPTION(options.image_width_px > 0 && options.image_height_px > 0,
                       "{}: ultralytics labels are normalised: the image size (WxH) is required", folder.string());
  if (!std::filesystem::is_directory(folder))
    throw FileError(fmt::format("{}: not a folder of ultralytics label files", folder.string()));
  std::map<std::string, std::vector<LabelFile>> by_stem;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (!entry.is_regular_file() || entry.path().extension() != ".txt") continue;
    std::string stem;
    long number = 0;
    if (!SplitTrailingNumber(entry.path().stem().string(), &stem, &number)) continue;
    by_stem[stem].push_back({entry.path(), number});
  }
  std::vector<LabelFile>* files = nullptr;
  if (!options.stem.empty()) {
    const auto it = by_stem.find(options.stem);
    if (it != by_stem.end()) files = &it->second;
  } else if (by_stem.size() > 1) {
    std::string stems;
    for (const auto& [stem, list] : by_stem) stems += fmt::format("{}'{}' ({} files)", stems.empty() ? "" : ", ", stem, list.size());
    throw DataError(fmt::format("{}: label files of several videos ({}); choose one stem", folder.string(), stems));
  } else if (by_stem.size() == 1) {
    files = &by_stem.begin()->second;
  }
  if (files == nullptr)
    throw FileError(fmt::format("{}: no label files '<stem><frame>.txt'{}", folder.string(),
                                options.stem.empty() ? "" : " with stem '" + options.stem + "'"));
  std::sort(files->begin(), files->end(), [](const LabelFile& a, const LabelFile& b) { return a.number < b.number; });
  for (const LabelFile& f : *files)
    if (f.number < options.first_frame_number)
      throw ParseError(f.path.string(), 0,
                       fmt::format("frame number {} is below the first frame number {}", f.number,
                                   options.first_frame_number));
  CameraDetections out;
  out.class_names = options.class_names;
  const size_t num_frames = static_cast<size_t>(
      std::max<long>(files->back().number - options.first_frame_number + 1, options.min_num_frames));
  out.frames.resize(num_frames);
  for (size_t i = 0; i < files->size(); ++i) {
    const LabelFile& f = (*files)[i];
    if (i > 0 && f.number == (*files)[i - 1].number)
      throw DataError(fmt::format("{}: two label files for frame number {} ({} and {})", folder.string(), f.number,
                                  (*files)[i - 1].path.filename().string(), f.path.filename().string()));
    ReadLabelFile(f, static_cast<size_t>(f.number - options.first_frame_number), options, &out);
  }
  return out;
}

}  // namespace mvtrack
