#include "mvtrack/io/cmc_import.h"

#include <algorithm>
#include <fstream>
#include <regex>

#include <fmt/format.h>

#include "mvtrack/io/mot.h"
#include "mvtrack/io/text_fields.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/file_util.h"

namespace mvtrack {
namespace {

namespace fs = std::filesystem;

constexpr int kNumFields = 7;
constexpr const char* kFieldNames[kNumFields] = {"frame", "coco_class", "ymin", "xmin", "ymax", "xmax", "score"};
// A frame number beyond this is a corrupt name, not a recording (a day at 30 fps).
constexpr long kMaxFrameNumber = 2'592'000;

// The CMC room (gen_model.m) and the floor area the authors' gen_meas.m keeps, metres.
constexpr double kRoomLengthM = 7.67;
constexpr double kRoomWidthM = 3.41;
constexpr double kRoomHeightM = 2.7;
constexpr double kAreaMinXM = 2.03;
constexpr double kAreaMaxXM = 6.3;
// The class of CMC's ground truth (people), and sizes (width, depth, height) for the rig's
// class list: a person, and anything else COCO finds in a room (chairs).
constexpr const char* kPersonClass = "person";
const Eigen::Vector3d kPersonSizeM(0.5, 0.4, 1.7);
const Eigen::Vector3d kOtherSizeM(0.5, 0.5, 0.9);

LandmarkGroup FloorRectangle(const std::string& name, double x0, double y0, double x1, double y1) {
  LandmarkGroup g;
  g.name = name;
  g.points = {{"ul", {x0, y0, 0.0}}, {"ur", {x1, y0, 0.0}}, {"lr", {x1, y1, 0.0}}, {"ll", {x0, y1, 0.0}}};
  g.outline = {"ul", "ur", "lr", "ll"};
  return g;
}

}  // namespace

std::vector<Detection> ReadCmcDetectionFile(std::istream& in, const std::string& source_name, long frame_number,
                                            const CmcImportOptions& options,
                                            const std::vector<std::string>& class_names) {
  std::vector<Detection> out;
  ForEachDataLine(in, source_name, FieldSeparator::kComma, [&](const DataLine& line) {
    if (line.number == 1 && !line.fields.empty() && line.fields[0] == "frame") return;  // a header
    if (line.fields.size() != kNumFields)
      throw ParseError(source_name, line.number,
                       fmt::format("expected 7 fields frame,coco_class,ymin,xmin,ymax,xmax,score (CMC "
                                   "detections), got {}",
                                   line.fields.size()));
    double v[kNumFields];
    for (int i = 0; i < kNumFields; ++i)
      v[i] = ParseFiniteDoubleField(line.fields[i], {&source_name, line.number, i + 1, kFieldNames[i]});
    const long frame = ParseIntegerField(line.fields[0], {&source_name, line.number, 1, "frame"});
    if (frame != frame_number)
      throw ParseError(source_name, line.number,
                       fmt::format("column 1 (frame): expected {} (the file's number), got {}", frame_number, frame));
    const long coco_class = ParseIntegerField(line.fields[1], {&source_name, line.number, 2, "coco_class"});
    for (int i = 2; i <= 5; ++i)
      if (v[i] < 0.0 || v[i] > 1.0)
        throw ParseError(source_name, line.number,
                         fmt::format("column {} ({}): expected a coordinate normalised to [0, 1], got {}", i + 1,
                                     kFieldNames[i], line.fields[i]));
    if (v[2] > v[4] || v[3] > v[5])
      throw ParseError(source_name, line.number,
                       fmt::format("expected ymin <= ymax and xmin <= xmax, got ymin {} ymax {} xmin {} xmax {}",
                                   line.fields[2], line.fields[4], line.fields[3], line.fields[5]));
    if (v[6] < 0.0 || v[6] > 1.0)
      throw ParseError(source_name, line.number,
                       fmt::format("column 7 (score): expected a score in [0, 1], got {}", line.fields[6]));
    const auto kept = options.classes.find(static_cast<int>(coco_class));
    if (kept == options.classes.end() || v[6] < options.min_score) return;
    Detection d;
    d.class_id = static_cast<int>(std::find(class_names.begin(), class_names.end(), kept->second) -
                                  class_names.begin());
    d.x_centre_px = 0.5 * (v[3] + v[5]) * options.image_width_px;
    d.y_centre_px = 0.5 * (v[2] + v[4]) * options.image_height_px;
    d.width_px = (v[5] - v[3]) * options.image_width_px;
    d.height_px = (v[4] - v[2]) * options.image_height_px;
    d.confidence = v[6];
    out.push_back(d);
  });
  return out;
}

CameraDetections ReadCmcCameraFolder(const fs::path& folder, const CmcImportOptions& options) {
  if (!fs::is_directory(folder)) throw FileError(fmt::format("{}: not a folder of CMC detection files", folder.string()));
  static const std::regex kName(R"(^(\d{1,9})\.csv$)");
  std::vector<std::pair<long, fs::path>> files;
  for (const auto& entry : fs::directory_iterator(folder)) {
    std::smatch m;
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file() && std::regex_match(name, m, kName)) files.emplace_back(std::stol(m[1]), entry.path());
  }
  if (files.empty()) throw FileError(fmt::format("{}: no per-frame detection files NNNNNN.csv", folder.string()));
  std::sort(files.begin(), files.end());
  CameraDetections out;
  for (const auto& [id, name] : options.classes)
    if (std::find(out.class_names.begin(), out.class_names.end(), name) == out.class_names.end())
      out.class_names.push_back(name);
  for (size_t i = 0; i < files.size(); ++i) {
    const auto& [number, path] = files[i];
    if (number < 1 || number > kMaxFrameNumber)
      throw FileError(fmt::format("{}: expected a 1-based frame number in the name, got {}", path.string(), number));
    if (i > 0 && number == files[i - 1].first)
      throw FileError(fmt::format("{}: two files of frame {} ({})", folder.string(), number,
                                  files[i - 1].second.filename().string()));
    std::ifstream in = OpenForReading(path);
    const size_t frame = static_cast<size_t>(number - 1);
    if (out.frames.size() <= frame) out.frames.resize(frame + 1);
    out.frames[frame] = ReadCmcDetectionFile(in, path.string(), number, options, out.class_names);
  }
  return out;
}

ImportedTrial ImportCmcTrial(const CmcImportOptions& options) {
  MVTRACK_CHECK_OPTION(!options.classes.empty(), "CMC import: keep at least one COCO class");
  MVTRACK_CHECK_OPTION(options.min_score >= 0.0 && options.min_score <= 1.0,
                       "CMC import: the minimum score must be in [0, 1], got {}", options.min_score);
  MVTRACK_CHECK_OPTION(options.image_width_px > 0 && options.image_height_px > 0 && options.fps > 0,
                       "CMC import: image size and fps must be positive");
  ImportedTrial trial;
  std::ifstream p_in = OpenForReading(options.projection_matrices);
  trial.cameras = ReadProjectionMatrices(p_in, options.projection_matrices.string(), CalibrationReadOptions());
  for (ImportedCamera& c : trial.cameras) {
    c.intrinsics.width_px = options.image_width_px;
    c.intrinsics.height_px = options.image_height_px;
    c.image_size_known = true;
  }
  static const std::regex kCamera(R"(^Cam_(\d+)$)");
  if (!fs::is_directory(options.detections_dir))
    throw FileError(fmt::format("{}: not a folder of CMC camera folders Cam_<k>", options.detections_dir.string()));
  for (const auto& entry : fs::directory_iterator(options.detections_dir)) {
    std::smatch m;
    const std::string name = entry.path().filename().string();
    if (!entry.is_directory() || !std::regex_match(name, m, kCamera)) continue;
    trial.detections["cam" + m[1].str()] = ReadCmcCameraFolder(entry.path(), options);
  }
  if (trial.detections.empty())
    throw FileError(fmt::format("{}: no camera folders Cam_<k>", options.detections_dir.string()));

  size_t num_frames = 0;
  for (const auto& [camera, d] : trial.detections) num_frames = std::max(num_frames, d.frames.size());
  if (!options.truth.empty()) {
    const std::string truth_class = kPersonClass;
    for (const Mot3dRow& r : ReadMot3dRows(options.truth, Mot3dReadOptions())) {
      GroundTruthRow row;
      row.frame = r.frame;
      row.object_id = r.id;
      row.class_name = truth_class;
      row.position_in_world = r.position;
      row.num_cameras = CountCamerasSeeing(r.position, trial.cameras);
      trial.truth.push_back(row);
      num_frames = std::max(num_frames, static_cast<size_t>(r.frame) + 1);
    }
  }
  for (auto& [camera, d] : trial.detections) d.frames.resize(num_frames);

  trial.rig.presets = {"people"};
  trial.rig.source = options.detections_dir.string();
  trial.rig.scene.name = options.name;
  trial.rig.scene.fps = options.fps;
  trial.rig.scene.landmarks = {FloorRectangle("room", 0.0, 0.0, kRoomLengthM, kRoomWidthM),
                               FloorRectangle("measurement-area", kAreaMinXM, 0.0, kAreaMaxXM, kRoomWidthM)};
  // The authors restrict measurements to the floor area of the measurement-area landmark
  // (their gen_meas.m), where the ground truth is: the tracking volume, up to the ceiling.
  // (Shortest round-trip text, so the file reads 2.03, not 2.0299999999999998.)
  const auto corner = [](double x, double y, double z) {
    YAML::Node n(YAML::NodeType::Sequence);
    n.SetStyle(YAML::EmitterStyle::Flow);
    for (double v : {x, y, z}) n.push_back(fmt::format("{}", v));
    return n;
  };
  YAML::Node volume;
  volume.SetStyle(YAML::EmitterStyle::Flow);
  volume["min_m"] = corner(kAreaMinXM, 0.0, 0.0);
  volume["max_m"] = corner(kAreaMaxXM, kRoomWidthM, kRoomHeightM);
  trial.rig.sections["tracking"]["volume"] = volume;
  for (const std::string& name : trial.detections.begin()->second.class_names)
    trial.rig.scene.classes.push_back({name, false, name == kPersonClass ? kPersonSizeM : kOtherSizeM});
  FinishImportedTrial(&trial);
  return trial;
}

}  // namespace mvtrack
