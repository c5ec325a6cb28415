#include "mvtrack/io/mot.h"

#include <algorithm>
#include <fstream>
#include <istream>
#include <ostream>
#include <tuple>

#include <fmt/format.h>

#include "mvtrack/io/text_fields.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/file_util.h"

namespace mvtrack {
namespace {

constexpr int kMinFields = 7;   // frame .. conf
constexpr int kMaxFields = 10;  // + x, y, z
constexpr const char* kFieldNames[kMaxFields] = {"frame", "id", "bb_left", "bb_top", "bb_width",
                                                 "bb_height", "conf", "x", "y", "z"};
// Frames beyond this are surely a corrupt file (10 hours at 120 fps), not a real video.
constexpr long kMaxFrame = 5'000'000;
// Confidence written for a trajectory point the filter predicted without a measurement.
constexpr double kPredictedPointConfidence = 0.5;

}  // namespace

CameraDetections ReadMotDetections(std::istream& in, const std::string& source_name,
                                   const MotReadOptions& options) {
  const bool single_class = !options.class_name.empty();
  MVTRACK_CHECK_OPTION(single_class != !options.class_names.empty(),
                       "{}: MOT detections need either one class name for the file or a names list "
                       "(the id column as class index), not {}",
                       source_name, single_class ? "both" : "neither");
  CameraDetections out;
  out.class_names = single_class ? std::vector<std::string>{options.class_name} : options.class_names;
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    const std::string_view content = StripComment(line);
    if (content.empty()) continue;
    const std::vector<std::string_view> fields = SplitFields(content, /*comma_separated=*/true);
    const int n = static_cast<int>(fields.size());
    if (n < kMinFields || n > kMaxFields)
      throw ParseError(source_name, line_number,
                       fmt::format("expected 7 to 10 comma-separated fields "
                                   "(frame,id,bb_left,bb_top,bb_width,bb_height,conf[,x,y,z]), got {}",
                                   n));
    double values[kMaxFields];
    for (int i = 0; i < n; ++i)
      values[i] = ParseFiniteDoubleField(fields[i], {&source_name, line_number, i + 1, kFieldNames[i]});
    const long frame = ParseIntegerField(fields[0], {&source_name, line_number, 1, "frame"});
    if (frame < 1 || frame > kMaxFrame)
      throw ParseError(source_name, line_number,
                       fmt::format("column 1 (frame): expected a 1-based frame number, got {}", frame));
    Detection d;
    if (single_class) {
      d.class_id = 0;
    } else {
      const long id = ParseIntegerField(fields[1], {&source_name, line_number, 2, "id"});
      if (id < 0 || id >= static_cast<long>(options.class_names.size()))
        throw ParseError(source_name, line_number,
                         fmt::format("column 2 (id): expected a class index in [0, {}] of the names list, got {}",
                                     options.class_names.size() - 1, id));
      d.class_id = static_cast<int>(id);
    }
    for (int i : {4, 5})
      if (values[i] < 0)
        throw ParseError(source_name, line_number,
                         fmt::format("column {} ({}): expected a non-negative size, got {}", i + 1, kFieldNames[i],
                                     fields[i]));
    if (values[6] < 0 || values[6] > 1)
      throw ParseError(source_name, line_number,
                       fmt::format("column 7 (conf): expected a confidence in [0, 1], got {}", fields[6]));
    d.width_px = values[4];
    d.height_px = values[5];
    d.x_centre_px = values[2] + 0.5 * d.width_px;
    d.y_centre_px = values[3] + 0.5 * d.height_px;
    d.confidence = values[6];
    const size_t index = static_cast<size_t>(frame - 1);
    if (out.frames.size() <= index) out.frames.resize(index + 1);
    out.frames[index].push_back(d);
  }
  if (in.bad()) throw FileError(source_name + ": read error");
  if (out.frames.size() < static_cast<size_t>(std::max(0, options.min_num_frames)))
    out.frames.resize(static_cast<size_t>(options.min_num_frames));
  return out;
}

CameraDetections ReadMotDetections(const std::filesystem::path& path, const MotReadOptions& options) {
  std::ifstream in = OpenForReading(path);
  return ReadMotDetections(in, path.string(), options);
}

void WriteMotDetections(std::ostream& out, const CameraDetections& detections) {
  for (size_t f = 0; f < detections.frames.size(); ++f) {
    for (const Detection& d : detections.frames[f]) {
      MVTRACK_CHECK(d.class_id >= 0 && static_cast<size_t>(d.class_id) < detections.class_names.size());
      // {} prints the shortest representation that reads back as the same double.
      out << fmt::format("{},{},{},{},{},{},{},-1,-1,-1\n", f + 1, d.class_id, d.x_centre_px - 0.5 * d.width_px,
                         d.y_centre_px - 0.5 * d.height_px, d.width_px, d.height_px, d.confidence);
    }
  }
}

void WriteMotDetections(const std::filesystem::path& path, const CameraDetections& detections) {
  WriteFileAtomically(path, [&](std::ostream& out) { WriteMotDetections(out, detections); });
}

void WriteMot3dTrajectories(std::ostream& out, const std::vector<Tracklet>& tracklets) {
  // (frame, id, tracklet index, point index), sorted so the file reads frame by frame.
  std::vector<std::tuple<int, int, size_t, size_t>> order;
  for (size_t t = 0; t < tracklets.size(); ++t)
    for (size_t p = 0; p < tracklets[t].points.size(); ++p)
      order.emplace_back(tracklets[t].points[p].frame, tracklets[t].id, t, p);
  std::sort(order.begin(), order.end());
  for (const auto& [frame, id, t, p] : order) {
    const TrajectoryPoint& point = tracklets[t].points[p];
    MVTRACK_CHECK(frame >= 0 && id >= 0);
    const double conf = point.num_cameras > 0 ? 1.0 : kPredictedPointConfidence;
    out << fmt::format("{},{},-1,-1,-1,-1,{},{},{},{}\n", frame + 1, id + 1, conf, point.position_in_world.x(),
                       point.position_in_world.y(), point.position_in_world.z());
  }
}

void WriteMot3dTrajectories(const std::filesystem::path& path, const std::vector<Tracklet>& tracklets) {
  WriteFileAtomically(path, [&](std::ostream& out) { WriteMot3dTrajectories(out, tracklets); });
}

}  // namespace mvtrack
