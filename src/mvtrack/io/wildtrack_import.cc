#include "mvtrack/io/wildtrack_import.h"

#include <algorithm>
#include <limits>
#include <regex>

#include <fmt/format.h>

#include "mvtrack/io/yaml_util.h"
#include "mvtrack/util/options_yaml.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/file_util.h"

namespace mvtrack {
namespace {

namespace fs = std::filesystem;

// The positionID grid: 480 columns (X first), 2.5 cm apart, origin (-300, -900) cm.
constexpr long kGridColumns = 480;
constexpr long kGridRows = 1440;
constexpr double kGridSpacingM = 0.025;
constexpr double kGridOriginXM = -3.0;
constexpr double kGridOriginYM = -9.0;
constexpr const char* kPersonClass = "person";
const Eigen::Vector3d kPersonSizeM(0.5, 0.4, 1.7);
// WILDTRACK marks a box that is not in a view with -1 in every coordinate.
constexpr double kNotVisible = -1.0;

long ReadInteger(const YAML::Node& node, const std::string& source, const std::string& context) {
  const double v = ReadFiniteDouble(node, source, context);
  if (v != static_cast<double>(static_cast<long>(v)))
    throw ParseError(source, YamlLine(node), fmt::format("{}: expected an integer, got {}", context, node.Scalar()));
  return static_cast<long>(v);
}

}  // namespace

std::vector<WildtrackPerson> ReadWildtrackAnnotation(const std::string& text, const std::string& source,
                                                     int num_views) {
  const YAML::Node root = LoadYamlDocument(text, source);
  RequireSequence(root, source, "annotation (a list of people)");
  std::vector<WildtrackPerson> people;
  for (size_t i = 0; i < root.size(); ++i) {
    const YAML::Node person = root[i];
    const std::string ctx = fmt::format("[{}]", i);
    RequireMap(person, source, ctx);
    CheckMapKeys(person, {"personID", "positionID", "views"}, source, ctx);
    for (const char* key : {"personID", "positionID", "views"})
      if (!person[key]) throw ParseError(source, YamlLine(person), fmt::format("{}.{}: missing key", ctx, key));
    WildtrackPerson p;
    const long person_id = ReadInteger(person["personID"], source, ctx + ".personID");
    if (person_id < 0 || person_id > std::numeric_limits<int>::max())
      throw ParseError(source, YamlLine(person["personID"]),
                       fmt::format("{}.personID: expected an id >= 0, got {}", ctx, person_id));
    p.person_id = static_cast<int>(person_id);
    p.position_id = ReadInteger(person["positionID"], source, ctx + ".positionID");
    if (p.position_id < 0 || p.position_id >= kGridColumns * kGridRows)
      throw ParseError(source, YamlLine(person["positionID"]),
                       fmt::format("{}.positionID: expected a cell of the 480x1440 grid, got {}", ctx, p.position_id));
    p.ground_position_m = Eigen::Vector3d(kGridOriginXM + kGridSpacingM * static_cast<double>(p.position_id % kGridColumns),
                                          kGridOriginYM + kGridSpacingM * static_cast<double>(p.position_id / kGridColumns),
                                          0.0);
    p.boxes.assign(static_cast<size_t>(num_views), std::nullopt);
    std::vector<bool> seen(static_cast<size_t>(num_views), false);
    RequireSequence(person["views"], source, ctx + ".views");
    for (size_t k = 0; k < person["views"].size(); ++k) {
      const YAML::Node view = person["views"][k];
      const std::string vctx = fmt::format("{}.views[{}]", ctx, k);
      RequireMap(view, source, vctx);
      CheckMapKeys(view, {"viewNum", "xmin", "ymin", "xmax", "ymax"}, source, vctx);
      for (const char* key : {"viewNum", "xmin", "ymin", "xmax", "ymax"})
        if (!view[key]) throw ParseError(source, YamlLine(view), fmt::format("{}.{}: missing key", vctx, key));
      const long view_num = ReadInteger(view["viewNum"], source, vctx + ".viewNum");
      if (view_num < 0 || view_num >= num_views)
        throw ParseError(source, YamlLine(view["viewNum"]),
                         fmt::format("{}.viewNum: expected a view in [0, {}] (one per calibrated camera), got {}", vctx,
                                     num_views - 1, view_num));
      if (seen[static_cast<size_t>(view_num)])
        throw ParseError(source, YamlLine(view), fmt::format("{}: view {} given twice", vctx, view_num));
      seen[static_cast<size_t>(view_num)] = true;
      const Eigen::Vector4d box(ReadFiniteDouble(view["xmin"], source, vctx + ".xmin"),
                                ReadFiniteDouble(view["ymin"], source, vctx + ".ymin"),
                                ReadFiniteDouble(view["xmax"], source, vctx + ".xmax"),
                                ReadFiniteDouble(view["ymax"], source, vctx + ".ymax"));
      if ((box.array() == kNotVisible).all()) continue;
      if (box[0] > box[2] || box[1] > box[3])
        throw ParseError(source, YamlLine(view),
                         fmt::format("{}: expected xmin <= xmax and ymin <= ymax (or all -1: not visible), got "
                                     "({}, {}, {}, {})",
                                     vctx, box[0], box[1], box[2], box[3]));
      p.boxes[static_cast<size_t>(view_num)] = box;
    }
    people.push_back(std::move(p));
  }
  return people;
}

ImportedTrial ImportWildtrackTrial(const WildtrackImportOptions& options) {
  MVTRACK_CHECK_OPTION(options.frame_step > 0 && options.fps > 0 && options.max_frames >= 0,
                       "WILDTRACK import: frame step and fps must be positive, max frames >= 0");
  MVTRACK_CHECK_OPTION(options.image_width_px > 0 && options.image_height_px > 0,
                       "WILDTRACK import: the image size must be positive");
  ImportedTrial trial;
  CalibrationReadOptions calibration;
  calibration.metres_per_unit = 0.01;  // WILDTRACK's tvec is in centimetres
  calibration.intrinsics_folder = options.intrinsics_folder;
  trial.cameras = ReadOpenCvCalibrationPairs(options.calibrations_dir, calibration);
  for (ImportedCamera& c : trial.cameras) {
    if (c.image_size_known) continue;
    c.intrinsics.width_px = options.image_width_px;
    c.intrinsics.height_px = options.image_height_px;
    c.image_size_known = true;
  }
  const int num_views = static_cast<int>(trial.cameras.size());

  if (!fs::is_directory(options.annotations_dir))
    throw FileError(fmt::format("{}: not a folder of WILDTRACK annotations", options.annotations_dir.string()));
  static const std::regex kName(R"(^(\d{1,9})\.json$)");
  std::vector<std::pair<long, fs::path>> files;
  for (const auto& entry : fs::directory_iterator(options.annotations_dir)) {
    std::smatch m;
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file() && std::regex_match(name, m, kName)) files.emplace_back(std::stol(m[1]), entry.path());
  }
  if (files.empty())
    throw FileError(fmt::format("{}: no annotation files NNNNNNNN.json", options.annotations_dir.string()));
  std::sort(files.begin(), files.end());
  if (options.max_frames > 0 && files.size() > static_cast<size_t>(options.max_frames))
    files.resize(static_cast<size_t>(options.max_frames));
  const long first_number = files.front().first;

  for (const ImportedCamera& c : trial.cameras) trial.detections[c.name].class_names = {kPersonClass};
  const size_t num_frames = static_cast<size_t>((files.back().first - first_number) / options.frame_step) + 1;
  for (auto& [camera, d] : trial.detections) d.frames.resize(num_frames);
  for (const auto& [number, path] : files)
    if ((number - first_number) % options.frame_step != 0)
      throw FileError(fmt::format("{}: frame number {} is not {} + a multiple of the frame step {}", path.string(),
                                  number, first_number, options.frame_step));
  for (const auto& [number, path] : files) {
    const int frame = static_cast<int>((number - first_number) / options.frame_step);
    for (const WildtrackPerson& p : ReadWildtrackAnnotation(ReadFileToString(path), path.string(), num_views)) {
      GroundTruthRow row;
      row.frame = frame;
      row.object_id = p.person_id;
      row.class_name = kPersonClass;
      row.position_in_world = p.ground_position_m;
      for (int v = 0; v < num_views; ++v) {
        const auto& box = p.boxes[static_cast<size_t>(v)];
        if (!box) continue;
        ++row.num_cameras;
        Detection d;
        d.class_id = 0;
        d.x_centre_px = 0.5 * ((*box)[0] + (*box)[2]);
        d.y_centre_px = 0.5 * ((*box)[1] + (*box)[3]);
        d.width_px = (*box)[2] - (*box)[0];
        d.height_px = (*box)[3] - (*box)[1];
        d.confidence = 1.0;
        trial.detections[trial.cameras[static_cast<size_t>(v)].name].frames[static_cast<size_t>(frame)].push_back(d);
      }
      trial.truth.push_back(row);
    }
  }

  trial.rig.source = options.annotations_dir.string();
  trial.rig.scene.name = options.name;
  trial.rig.scene.fps = options.fps;
  const double x1 = kGridOriginXM + kGridSpacingM * kGridColumns;
  const double y1 = kGridOriginYM + kGridSpacingM * kGridRows;
  LandmarkGroup area;
  area.name = "annotated-area";
  area.points = {{"ul", {kGridOriginXM, kGridOriginYM, 0.0}},
                 {"ur", {x1, kGridOriginYM, 0.0}},
                 {"lr", {x1, y1, 0.0}},
                 {"ll", {kGridOriginXM, y1, 0.0}}};
  area.outline = {"ul", "ur", "lr", "ll"};
  trial.rig.scene.landmarks = {area};
  trial.rig.scene.classes = {{kPersonClass, false, kPersonSizeM}};
  // What the importer knows of the data, as presets named for it: the detections are the
  // dataset's annotated boxes, not a detector's (annotated-boxes), and the truth is where each
  // person stands, each box that of a cylinder standing there (ground-plane).
  trial.rig.presets = {"people", "annotated-boxes", "ground-plane"};
  FinishImportedTrial(&trial);
  return trial;
}

}  // namespace mvtrack
