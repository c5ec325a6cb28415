#include "mvtrack/io/detections.h"

#include <cmath>
#include <fstream>

#include "mvtrack/io/format_util.h"
#include "mvtrack/io/yaml_event_reader.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/file_util.h"
#include "mvtrack/util/logging.h"

namespace mvtrack {
namespace {

// Frame indices above this are taken as a corrupt key rather than allocated: one trial of up
// to 9 hours at 60 fps (18 at 30). Each frame up to the highest costs an empty list, so a
// claimed 10 million frames cost 280 MB and seconds before anything is read.
constexpr long long kMaxFrameIndex = 2'000'000;
// The writer hands the stream this much text at a time.
constexpr size_t kWriteChunkBytes = 1 << 20;

constexpr const char* kDetectionLayout = "[class, [x_centre, y_centre, w, h], conf]";

// Index of `name` in `names`, appending it when new. Linear: a camera sees a few dozen classes.
int InternName(std::vector<std::string>& names, std::string_view name) {
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  names.emplace_back(name);
  return static_cast<int>(names.size() - 1);
}

// The format lists every frame (`[]` when empty); a file that skips some (another tool's, or
// cut and merged by hand) is read with those frames empty, and said so: frames not seen
// (key_line[f] == 0) as ranges, the first few.
void WarnAboutMissingFrames(const std::vector<int>& key_line, const std::string& source_name) {
  constexpr int kMaxRanges = 8;
  std::string ranges;
  int missing = 0, listed = 0;
  for (size_t f = 0; f < key_line.size();) {
    if (key_line[f] != 0) {
      ++f;
      continue;
    }
    size_t end = f;
    while (end + 1 < key_line.size() && key_line[end + 1] == 0) ++end;
    missing += static_cast<int>(end - f + 1);
    if (listed++ < kMaxRanges)
      ranges += fmt::format("{}{}", ranges.empty() ? "" : ", ", end > f ? fmt::format("{}-{}", f, end) : std::to_string(f));
    f = end + 1;
  }
  if (missing == 0) return;
  if (listed > kMaxRanges) ranges += ", …";
  MVTRACK_LOG_WARN("{}: {} of {} frames are not listed ({}); read as frames without detections", source_name, missing,
                   key_line.size(), ranges);
}

// Reads one `[class, [x_centre, y_centre, w, h], conf]` whose SEQUENCE_START was just read.
Detection ReadDetection(YamlEventReader& reader, std::vector<std::string>& class_names) {
  Detection d;
  if (reader.Next() != YAML_SCALAR_EVENT || reader.scalar_is_null())
    reader.Fail(fmt::format("detection {}: expected a class name, got {}", kDetectionLayout, reader.Describe()));
  d.class_id = InternName(class_names, reader.scalar());
  reader.Expect(YAML_SEQUENCE_START_EVENT, "box [x_centre, y_centre, w, h]");
  d.x_centre_px = reader.NextNumber("box x_centre");
  d.y_centre_px = reader.NextNumber("box y_centre");
  d.width_px = reader.NextNumber("box w");
  d.height_px = reader.NextNumber("box h");
  if (reader.Next() != YAML_SEQUENCE_END_EVENT)
    reader.Fail(fmt::format("box: expected 4 numbers [x_centre, y_centre, w, h], got more: {}", reader.Describe()));
  if (d.width_px < 0 || d.height_px < 0)
    reader.Fail(fmt::format("box: expected a non-negative width and height, got w = {}, h = {}", d.width_px,
                            d.height_px));
  d.confidence = reader.NextNumber("confidence");
  if (d.confidence < 0 || d.confidence > 1)
    reader.Fail(fmt::format("confidence: expected a number in [0, 1], got {}", d.confidence));
  if (reader.Next() != YAML_SEQUENCE_END_EVENT)
    reader.Fail(fmt::format("detection: expected {}, got more: {}", kDetectionLayout, reader.Describe()));
  return d;
}

int ReadFrameKey(YamlEventReader& reader) {
  const std::string_view key = reader.scalar();
  const std::optional<long long> frame = TryParseInteger(key);
  if (!frame || reader.scalar_is_null())
    reader.Fail(fmt::format("frame key: expected a frame index ('0', '1', …), got {}", reader.Describe()));
  if (*frame < 0) reader.Fail(fmt::format("frame key '{}': expected a non-negative frame index", key));
  if (*frame > kMaxFrameIndex)
    reader.Fail(fmt::format("frame key '{}': frame index beyond {} (corrupt file?)", key, kMaxFrameIndex));
  return static_cast<int>(*frame);
}

void AppendDetection(fmt::memory_buffer& buf, const std::string& class_scalar, const Detection& d) {
  buf.append(std::string_view("- ["));
  buf.append(class_scalar);
  buf.append(std::string_view(", ["));
  AppendDouble(buf, d.x_centre_px);
  buf.append(std::string_view(", "));
  AppendDouble(buf, d.y_centre_px);
  buf.append(std::string_view(", "));
  AppendDouble(buf, d.width_px);
  buf.append(std::string_view(", "));
  AppendDouble(buf, d.height_px);
  buf.append(std::string_view("], "));
  AppendDouble(buf, d.confidence);
  buf.append(std::string_view("]\n"));
}

}  // namespace

int CameraDetections::InternClass(const std::string& name) { return InternName(class_names, name); }

int CameraDetections::FindClass(const std::string& name) const {
  for (size_t i = 0; i < class_names.size(); ++i)
    if (class_names[i] == name) return static_cast<int>(i);
  return -1;
}

size_t CameraDetections::NumDetections() const {
  size_t n = 0;
  for (const auto& f : frames) n += f.size();
  return n;
}

CameraDetections ReadTsdDetections(std::istream& in, const std::string& source_name) {
  YamlEventReader reader(in, source_name);
  if (!reader.BeginDocument())
    throw ParseError(source_name, 0, "empty file: expected a map from frame index ('0', '1', …) to detections");
  if (reader.Next() != YAML_MAPPING_START_EVENT)
    reader.Fail(fmt::format("top level: expected a map from frame index ('0', '1', …) to a list of {}, got {}",
                            kDetectionLayout, reader.Describe()));
  CameraDetections result;
  std::vector<int> key_line;  // key_line[f]: line of frame f's key, 0 while unseen
  while (reader.Next() != YAML_MAPPING_END_EVENT) {
    if (reader.type() != YAML_SCALAR_EVENT)
      reader.Fail(fmt::format("frame key: expected a frame index ('0', '1', …), got {}", reader.Describe()));
    const int frame = ReadFrameKey(reader);
    if (frame >= static_cast<int>(key_line.size())) {
      key_line.resize(frame + 1, 0);
      result.frames.resize(frame + 1);
    }
    if (key_line[frame] != 0)
      reader.Fail(fmt::format("frame key '{}': listed twice (first at line {})", frame, key_line[frame]));
    key_line[frame] = reader.line();
    reader.SetContext(fmt::format("frame '{}'", frame));
    if (reader.Next() != YAML_SEQUENCE_START_EVENT)
      reader.Fail(fmt::format("expected a list of detections {} (or [] for none), got {}", kDetectionLayout,
                              reader.Describe()));
    std::vector<Detection>& detections = result.frames[frame];
    while (reader.Next() != YAML_SEQUENCE_END_EVENT) {
      if (reader.type() != YAML_SEQUENCE_START_EVENT)
        reader.Fail(fmt::format("detection: expected {}, got {}", kDetectionLayout, reader.Describe()));
      detections.push_back(ReadDetection(reader, result.class_names));
    }
    reader.SetContext("");
  }
  reader.EndDocument();
  WarnAboutMissingFrames(key_line, source_name);
  return result;
}

CameraDetections ReadTsdDetections(const std::filesystem::path& path) {
  std::ifstream in = OpenForReading(path);
  return ReadTsdDetections(in, path.string());
}

void CheckFiniteDetections(const CameraDetections& detections) {
  for (size_t f = 0; f < detections.frames.size(); ++f) {
    for (size_t i = 0; i < detections.frames[f].size(); ++i) {
      const Detection& d = detections.frames[f][i];
      if (std::isfinite(d.x_centre_px) && std::isfinite(d.y_centre_px) && std::isfinite(d.width_px) &&
          std::isfinite(d.height_px) && std::isfinite(d.confidence))
        continue;
      throw DataError(fmt::format("frame {}, detection {}: non-finite box or confidence ({}, {}, {}, {}, {}); "
                                  "refusing to write detections with it",
                                  f, i, d.x_centre_px, d.y_centre_px, d.width_px, d.height_px, d.confidence));
    }
  }
}

void WriteTsdDetections(std::ostream& out, const CameraDetections& detections) {
  CheckFiniteDetections(detections);
  std::vector<std::string> class_scalars;
  class_scalars.reserve(detections.class_names.size());
  for (const auto& name : detections.class_names) class_scalars.push_back(YamlScalar(name));
  fmt::memory_buffer buf;
  const auto flush = [&] {
    out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
    buf.clear();
  };
  if (detections.frames.empty()) buf.append(std::string_view("{}\n"));
  for (size_t f = 0; f < detections.frames.size(); ++f) {
    const auto& frame = detections.frames[f];
    fmt::format_to(std::back_inserter(buf), "'{}':{}", f, frame.empty() ? " []\n" : "\n");
    for (const Detection& d : frame) {
      MVTRACK_CHECK_MSG(d.class_id >= 0 && d.class_id < static_cast<int>(class_scalars.size()),
                        "frame {}: class_id {} out of range", f, d.class_id);
      AppendDetection(buf, class_scalars[d.class_id], d);
    }
    if (buf.size() >= kWriteChunkBytes) flush();
  }
  flush();
}

void WriteTsdDetections(const std::filesystem::path& path, const CameraDetections& detections) {
  WriteFileAtomically(path, [&](std::ostream& out) { WriteTsdDetections(out, detections); });
}

}  // namespace mvtrack
