// `mvtrack convert calibration|detections|trajectories <in> <out>`: converts between the
// TSD files and the formats other tools use (conventions.md §8). Formats are guessed from the file
// names unless --from/--to give them. `convert cmc|wildtrack` (convert_dataset_command.cc)
// turn public datasets into trial folders.

#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include <fmt/format.h>

#include "mvtrack/cli/command.h"
#include "mvtrack/io/calibration_import.h"
#include "mvtrack/io/detections.h"
#include "mvtrack/io/mot.h"
#include "mvtrack/io/scene_config.h"
#include "mvtrack/io/trajectories.h"
#include "mvtrack/io/ultralytics_labels.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/file_util.h"
#include "mvtrack/util/logging.h"

namespace mvtrack {
namespace {

struct ConvertCommandOptions {
  std::string input;
  std::string output;
  std::string from;
  std::string to;
  // calibration
  std::string units = "m";
  std::string out_units;
  std::vector<std::string> camera_names;
  std::string extrinsics_path;
  std::string intrinsics_folder;
  // detections
  std::string class_name;
  std::string names_path;
  std::string image_size;
  std::string stem;
  int first_frame_number = 1;
  int num_frames = 0;
};

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// "1280x720" → (1280, 720).
std::pair<int, int> ParseImageSize(const std::string& text) {
  int w = 0, h = 0;
  char x = 0;
  std::istringstream in(text);
  if (!(in >> w >> x >> h) || (x != 'x' && x != 'X') || w <= 0 || h <= 0 || !(in >> std::ws).eof())
    throw OptionError(fmt::format("--image-size: expected WIDTHxHEIGHT such as 1280x720, got '{}'", text));
  return {w, h};
}

void RunConvertCalibration(const ConvertCommandOptions& o) {
  // The base may be a preset without cameras: these cameras become the rig's.
  const RigConfig rig = LoadConfigOption(/*cameras_optional=*/true);
  const CalibrationFormat from = o.from.empty() ? GuessCalibrationFormat(o.input) : ParseCalibrationFormat(o.from);
  const bool to_config = Lower(o.to) == "config";
  CalibrationReadOptions read;
  read.metres_per_unit = MetresPerUnit(o.units);
  read.camera_names = o.camera_names;
  read.intrinsics_folder = o.intrinsics_folder;
  std::vector<ImportedCamera> cameras;
  if (!o.extrinsics_path.empty()) {
    if (from != CalibrationFormat::kOpenCv)
      throw OptionError("--extrinsics pairs an OpenCV intrinsics file (the input) with an OpenCV extrinsics file");
    const std::string name = o.camera_names.empty() ? std::filesystem::path(o.input).stem().string() : o.camera_names[0];
    cameras.push_back(ReadOpenCvCalibrationPair(ReadFileToString(o.input), o.input,
                                                ReadFileToString(o.extrinsics_path), o.extrinsics_path, name,
                                                read.metres_per_unit));
  } else {
    cameras = ReadCalibration(o.input, from, read, rig);
  }
  if (!o.image_size.empty()) {
    const auto [width_px, height_px] = ParseImageSize(o.image_size);
    for (ImportedCamera& c : cameras) {
      if (c.image_size_known) continue;
      c.intrinsics.width_px = width_px;
      c.intrinsics.height_px = height_px;
      c.image_size_known = true;
    }
  }
  FillMissingImageSizes(rig, &cameras);
  if (to_config) {
    RigConfig updated = rig;
    UpdateRigCameras(cameras, &updated);
    updated.scene.Check();
    WriteRigConfig(std::filesystem::path(o.output), updated);
    std::cout << fmt::format("{}: {} cameras ({}) written into the rig config {}\n", o.input, cameras.size(),
                             CalibrationFormatName(from), o.output);
    return;
  }
  const CalibrationFormat to = o.to.empty() ? GuessCalibrationFormat(o.output) : ParseCalibrationFormat(o.to);
  // TSD pose files are in metres by definition; other formats keep the input's unit unless told.
  if (to == CalibrationFormat::kTsd && !o.out_units.empty() && MetresPerUnit(o.out_units) != 1.0)
    throw OptionError("--out-units: TSD camera-poses files are in metres");
  const double out_metres_per_unit =
      to == CalibrationFormat::kTsd ? 1.0 : MetresPerUnit(o.out_units.empty() ? o.units : o.out_units);
  WriteCalibration(o.output, to, cameras, out_metres_per_unit);
  std::cout << fmt::format("{} ({}) -> {} ({}): {} cameras\n", o.input, CalibrationFormatName(from), o.output,
                           CalibrationFormatName(to), cameras.size());
}

enum class DetectionFormat { kTsd, kMot, kUltralytics };

DetectionFormat ParseDetectionFormat(const std::string& name) {
  const std::string n = Lower(name);
  if (n == "tsd" || n == "yaml") return DetectionFormat::kTsd;
  if (n == "mot" || n == "motchallenge") return DetectionFormat::kMot;
  if (n == "ultralytics" || n == "yolo") return DetectionFormat::kUltralytics;
  throw OptionError(fmt::format("unknown detections format '{}' (known: tsd, mot, ultralytics)", name));
}

DetectionFormat GuessDetectionFormat(const std::filesystem::path& path) {
  const std::string ext = Lower(path.extension().string());
  if (std::filesystem::is_directory(path)) return DetectionFormat::kUltralytics;
  if (ext == ".yaml" || ext == ".yml") return DetectionFormat::kTsd;
  if (ext == ".txt") return DetectionFormat::kMot;
  throw OptionError(fmt::format("{}: cannot tell the detections format from the name; give it (tsd, mot, "
                                "ultralytics)",
                                path.string()));
}

std::filesystem::path NamesFileBeside(const std::filesystem::path& path) {
  std::filesystem::path names = path;
  return names.replace_extension(".names");
}

CameraDetections ReadDetectionsAs(DetectionFormat format, const ConvertCommandOptions& o) {
  switch (format) {
    case DetectionFormat::kTsd:
      return ReadTsdDetections(std::filesystem::path(o.input));
    case DetectionFormat::kMot: {
      MotReadOptions mot;
      mot.min_num_frames = o.num_frames;
      if (!o.class_name.empty()) {
        mot.class_name = o.class_name;
      } else if (!o.names_path.empty()) {
        mot.class_names = ReadClassNames(o.names_path);
      } else if (std::filesystem::exists(NamesFileBeside(o.input))) {
        mot.class_names = ReadClassNames(NamesFileBeside(o.input));
        MVTRACK_LOG_INFO("class names from {}", NamesFileBeside(o.input).string());
      } else {
        throw OptionError(fmt::format("{}: MOT files have no classes: give --class NAME (one class for the file) "
                                      "or --names FILE (the id column as class index)",
                                      o.input));
      }
      return ReadMotDetections(std::filesystem::path(o.input), mot);
    }
    case DetectionFormat::kUltralytics: {
      if (o.names_path.empty()) throw OptionError("ultralytics labels need --names (a names file or data.yaml)");
      if (o.image_size.empty()) throw OptionError("ultralytics labels are normalised: give --image-size WxH");
      UltralyticsImportOptions u;
      u.class_names = ReadClassNames(o.names_path);
      std::tie(u.image_width_px, u.image_height_px) = ParseImageSize(o.image_size);
      u.stem = o.stem;
      u.first_frame_number = o.first_frame_number;
      u.min_num_frames = o.num_frames;
      return ReadUltralyticsLabels(o.input, u);
    }
  }
  MVTRACK_CHECK(false);
  return {};
}

void RunConvertDetections(const ConvertCommandOptions& o) {
  const DetectionFormat from = o.from.empty() ? GuessDetectionFormat(o.input) : ParseDetectionFormat(o.from);
  const DetectionFormat to = o.to.empty() ? GuessDetectionFormat(o.output) : ParseDetectionFormat(o.to);
  if (to == DetectionFormat::kUltralytics) throw OptionError("ultralytics labels are an input format only");
  const CameraDetections detections = ReadDetectionsAs(from, o);
  size_t count = 0;
  for (const auto& frame : detections.frames) count += frame.size();
  if (to == DetectionFormat::kTsd) {
    WriteTsdDetections(std::filesystem::path(o.output), detections);
  } else {
    WriteMotDetections(std::filesystem::path(o.output), detections);
    WriteClassNames(NamesFileBeside(o.output), detections.class_names);
    MVTRACK_LOG_INFO("class names of the id column in {}", NamesFileBeside(o.output).string());
  }
  std::cout << fmt::format("{} -> {}: {} detections in {} frames, {} classes\n", o.input, o.output, count,
                           detections.frames.size(), detections.class_names.size());
}

void RunConvertTrajectories(const ConvertCommandOptions& o) {
  const RigConfig rig = LoadConfigOption(/*cameras_optional=*/true);
  const std::string from = Lower(o.from.empty() ? std::filesystem::path(o.input).extension().string() : o.from);
  std::vector<Tracklet> tracklets;
  if (from == ".txt" || from == "mot3d" || from == "mot") {
    if (o.class_name.empty())
      throw OptionError(fmt::format("{}: MOT 3D files have no classes: give --class NAME", o.input));
    Mot3dReadOptions mot;
    mot.metres_per_unit = MetresPerUnit(o.units);
    tracklets = Mot3dRowsToTracklets(ReadMot3dRows(std::filesystem::path(o.input), mot), o.class_name, o.input);
  } else {
    tracklets = ReadTrajectories(o.input);
  }
  const std::string to = Lower(o.to.empty() ? std::filesystem::path(o.output).extension().string() : o.to);
  const std::filesystem::path out(o.output);
  if (to == ".csv" || to == "csv") {
    WriteTrajectoriesCsv(out, tracklets, rig.scene.fps);
  } else if (to == ".yaml" || to == ".yml" || to == "tsd") {
    WriteTsdTrajectories(out, tracklets);
  } else if (to == ".txt" || to == "mot3d" || to == "mot") {
    WriteMot3dTrajectories(out, tracklets);
  } else {
    throw OptionError(fmt::format("{}: unknown trajectories format '{}' (known: tsd, csv, mot3d)", o.output, to));
  }
  std::cout << fmt::format("{} -> {}: {} tracklets\n", o.input, o.output, tracklets.size());
}

void AddInOut(CLI::App* app, ConvertCommandOptions* o) {
  app->add_option("input", o->input, "Input file (a folder for ultralytics labels)")->required();
  app->add_option("output", o->output, "Output file")->required();
  AddConfigOption(app);
}

}  // namespace

void SetupConvertCommand(CLI::App& app) {
  auto o = std::make_shared<ConvertCommandOptions>();
  CLI::App* convert = app.add_subcommand("convert", "Convert calibrations, detections, trajectories between formats");
  convert->require_subcommand(1);

  CLI::App* calib = convert->add_subcommand(
      "calibration", "Camera calibrations: opencv (XML/YAML), toml (anipose/Pose2Sim), pmatrix (3x4 text), tsd "
                     "(cameraposes.yaml + rig intrinsics), or --to config (a rig config with these cameras)");
  AddInOut(calib, o.get());
  calib->add_option("--from", o->from,
                    "opencv|toml|pmatrix|tsd|opencv-pairs (default: from the name; a folder is opencv-pairs, "
                    "WILDTRACK's intr_<cam>.xml + extr_<cam>.xml)");
  calib->add_option("--to", o->to, "opencv|toml|pmatrix|tsd|config (default: from the name)");
  calib->add_option("--units", o->units, "World unit of the input: m, cm, mm")->capture_default_str();
  calib->add_option("--out-units", o->out_units, "World unit of the output (default: --units; tsd and config outputs are always m)");
  calib->add_option("--names", o->camera_names, "Camera names for files that have none, in file order")
      ->delimiter(',');
  calib->add_option("--extrinsics", o->extrinsics_path,
                    "OpenCV input: the extrinsics file (rvec, tvec) paired with the input's camera_matrix");
  calib->add_option("--intrinsics-folder", o->intrinsics_folder,
                    "opencv-pairs input: subfolder holding intr_<cam>.* (WILDTRACK: intrinsic_zero)");
  calib->add_option("--image-size", o->image_size, "Image size WxH for cameras whose file has none (e.g. 1920x1080)");
  calib->callback([o] { RunConvertCalibration(*o); });

  CLI::App* det = convert->add_subcommand(
      "detections", "2D detections of one camera: tsd (yolodetections.yaml), mot (MOTChallenge text), ultralytics "
                    "(a --save-txt --save-conf label folder, input only)");
  AddInOut(det, o.get());
  det->add_option("--from", o->from, "tsd|mot|ultralytics (default: from the name; a folder is ultralytics)");
  det->add_option("--to", o->to, "tsd|mot (default: from the name)");
  det->add_option("--class", o->class_name, "MOT input: one class for every detection");
  det->add_option("--names", o->names_path,
                  "Class names (one per line, or a YAML names: list/map): ultralytics cls / MOT id column");
  det->add_option("--image-size", o->image_size, "Ultralytics input: image size WxH, e.g. 1280x720");
  det->add_option("--stem", o->stem, "Ultralytics input: label files of this stem only (e.g. video_)");
  det->add_option("--first-frame-number", o->first_frame_number,
                  "Ultralytics input: number of the first frame's file (ultralytics counts from 1)")
      ->capture_default_str();
  det->add_option("--frames", o->num_frames, "At least this many frames in the output (e.g. the video length)");
  det->callback([o] { RunConvertDetections(*o); });

  CLI::App* traj = convert->add_subcommand("trajectories",
                                           "3D trajectories: tsd (3dtrajetories.yaml), csv, mot3d (MOTChallenge 3D "
                                           "text, output only)");
  AddInOut(traj, o.get());
  traj->add_option("--from", o->from, "tsd|csv|mot3d (default: from the name: .yaml, .csv; .txt is mot3d)");
  traj->add_option("--to", o->to, "tsd|csv|mot3d (default: from the name: .yaml, .csv, .txt)");
  traj->add_option("--class", o->class_name, "mot3d input: the class of every tracklet (MOT 3D has none)");
  traj->add_option("--units", o->units, "mot3d input: world unit of x, y, z: m, cm, mm")->capture_default_str();
  traj->callback([o] { RunConvertTrajectories(*o); });

  SetupConvertDatasetCommands(convert);

}

}  // namespace mvtrack
