#include "mvtrack/io/mot.h"

#include <algorithm>
#include <fstream>
#include <istream>
#include <limits>
#include <map>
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
// MOT's marker of a field that is not used.
constexpr double kMotUnusedValue = -1.0;
// Confidence written for a trajectory point the filter predicted without a measurement.
constexpr double kPredictedPointConfidence = 0.5;

// Column 1 of every MOT line: a 1-based frame number.
long ParseFrameField(std::string_view field, const std::string& source_name, int line_number) {
  const long frame = ParseIntegerField(field, {&source_name, line_number, 1, "frame"});
  if (frame < 1 || frame > kMaxFrame)
    throw ParseError(source_name, line_number,
                     fmt::format("column 1 (frame): expected a 1-based frame number, got {}", frame));
  return frame;
}

// Column 7: a confidence in [0, 1], or MOT's -1 for "not given" (ground-truth-like files),
// which reads as certain.
double ParseConfidence(double value, std::string_view field, const std::string& source_name, int line_number) {
  if (value == kMotUnusedValue) return 1.0;
  if (value < 0 || value > 1)
    throw ParseError(source_name, line_number,
                     fmt::format("column 7 (conf): expected a confidence in [0, 1] (or -1: not given), got {}",
                                 field));
  return value;
}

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
  ForEachDataLine(in, source_name, FieldSeparator::kCommaOrWhitespace, [&](const DataLine& line) {
    const int line_number = line.number;
    const std::vector<std::string_view>& fields = line.fields;
    const int n = static_cast<int>(fields.size());
    if (n < kMinFields || n > kMaxFields)
      throw ParseError(source_name, line_number,
                       fmt::format("expected 7 to 10 comma- or whitespace-separated fields "
                                   "(frame,id,bb_left,bb_top,bb_width,bb_height,conf[,x,y,z]), got {}",
                                   n));
    double values[kMaxFields];
    for (int i = 0; i < n; ++i)
      values[i] = ParseFiniteDoubleField(fields[i], {&source_name, line_number, i + 1, kFieldNames[i]});
    const long frame = ParseFrameField(fields[0], source_name, line_number);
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
    d.width_px = values[4];
    d.height_px = values[5];
    d.x_centre_px = values[2] + 0.5 * d.width_px;
    d.y_centre_px = values[3] + 0.5 * d.height_px;
    d.confidence = ParseConfidence(values[6], fields[6], source_name, line_number);
    const size_t index = static_cast<size_t>(frame - 1);
    if (out.frames.size() <= index) out.frames.resize(index + 1);
    out.frames[index].push_back(d);
  });
  if (out.frames.size() < static_cast<size_t>(std::max(0, options.min_num_frames)))
    out.frames.resize(static_cast<size_t>(options.min_num_frames));
  return out;
}

CameraDetections ReadMotDetections(const std::filesystem::path& path, const MotReadOptions& options) {
  std::ifstream in = OpenForReading(path);
  return ReadMotDetections(in, path.string(), options);
}

std::vector<Mot3dRow> ReadMot3dRows(std::istream& in, const std::string& source_name,
                                    const Mot3dReadOptions& options) {
  MVTRACK_CHECK_OPTION(options.metres_per_unit > 0, "{}: metres per unit must be positive", source_name);
  std::vector<Mot3dRow> rows;
  ForEachDataLine(in, source_name, FieldSeparator::kCommaOrWhitespace, [&](const DataLine& line) {
    if (line.fields.size() < static_cast<size_t>(kMaxFields))
      throw ParseError(source_name, line.number,
                       fmt::format("expected at least 10 comma- or whitespace-separated fields "
                                   "(frame,id,-1,-1,-1,-1,conf,x,y,z) of a MOT 3D file, got {}",
                                   line.fields.size()));
    double values[kMaxFields];
    for (int i = 0; i < kMaxFields; ++i)
      values[i] = ParseFiniteDoubleField(line.fields[i], {&source_name, line.number, i + 1, kFieldNames[i]});
    Mot3dRow row;
    row.frame = static_cast<int>(ParseFrameField(line.fields[0], source_name, line.number) - 1);
    const long id = ParseIntegerField(line.fields[1], {&source_name, line.number, 2, "id"});
    if (id < 0 || id > std::numeric_limits<int>::max())
      throw ParseError(source_name, line.number, fmt::format("column 2 (id): expected an object id >= 0, got {}", id));
    row.id = static_cast<int>(id);
    row.confidence = ParseConfidence(values[6], line.fields[6], source_name, line.number);
    row.position = Eigen::Vector3d(values[7], values[8], values[9]) * options.metres_per_unit;
    rows.push_back(row);
  });
  return rows;
}

std::vector<Mot3dRow> ReadMot3dRows(const std::filesystem::path& path, const Mot3dReadOptions& options) {
  std::ifstream in = OpenForReading(path);
  return ReadMot3dRows(in, path.string(), options);
}

std::vector<Tracklet> Mot3dRowsToTracklets(const std::vector<Mot3dRow>& rows, const std::string& class_name,
                                           const std::string& source_name) {
  const bool one_based = std::all_of(rows.begin(), rows.end(), [](const Mot3dRow& r) { return r.id >= 1; });
  std::map<int, Tracklet> by_id;
  for (const Mot3dRow& r : rows) {
    Tracklet& t = by_id[r.id];
    t.id = one_based ? r.id - 1 : r.id;
    t.class_name = class_name;
    TrajectoryPoint p;
    p.frame = r.frame;
    p.position_in_world = r.position;
    p.covariance_m2 = Eigen::Matrix3d::Zero();
    p.num_cameras = r.confidence >= 1.0 ? 1 : 0;
    t.points.push_back(p);
  }
  std::vector<Tracklet> out;
  for (auto& [id, t] : by_id) {
    std::stable_sort(t.points.begin(), t.points.end(),
                     [](const TrajectoryPoint& a, const TrajectoryPoint& b) { return a.frame < b.frame; });
    for (size_t i = 1; i < t.points.size(); ++i)
      if (t.points[i].frame == t.points[i - 1].frame)
        throw DataError(fmt::format("{}: object id {} appears twice in frame {}", source_name, id,
                                    t.points[i].frame + 1));
    out.push_back(std::move(t));
  }
  return out;
}

void WriteMotDetections(std::ostream& out, const CameraDetections& detections) {
  CheckFiniteDetections(detections);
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
  CheckFiniteTracklets(tracklets);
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
