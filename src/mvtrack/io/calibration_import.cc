// Format names, units and conversions between imported cameras, TSD poses and the rig config.

#include "mvtrack/io/calibration_import.h"

#include <algorithm>

#include <fmt/format.h>

#include "mvtrack/util/error.h"
#include "mvtrack/util/logging.h"

namespace mvtrack {
namespace {

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

}  // namespace

CalibrationFormat ParseCalibrationFormat(const std::string& name) {
  const std::string n = Lower(name);
  if (n == "opencv") return CalibrationFormat::kOpenCv;
  if (n == "toml" || n == "anipose") return CalibrationFormat::kToml;
  if (n == "pmatrix" || n == "p") return CalibrationFormat::kProjectionMatrix;
  if (n == "tsd" || n == "cameraposes") return CalibrationFormat::kTsd;
  if (n == "opencv-pairs" || n == "wildtrack") return CalibrationFormat::kOpenCvPairs;
  throw OptionError(
      fmt::format("unknown calibration format '{}' (known: opencv, toml, pmatrix, tsd, opencv-pairs)", name));
}

const char* CalibrationFormatName(CalibrationFormat format) {
  switch (format) {
    case CalibrationFormat::kOpenCv: return "opencv";
    case CalibrationFormat::kToml: return "toml";
    case CalibrationFormat::kProjectionMatrix: return "pmatrix";
    case CalibrationFormat::kTsd: return "tsd";
    case CalibrationFormat::kOpenCvPairs: return "opencv-pairs";
  }
  MVTRACK_CHECK(false);
  return "";
}

CalibrationFormat GuessCalibrationFormat(const std::filesystem::path& path) {
  if (std::filesystem::is_directory(path)) return CalibrationFormat::kOpenCvPairs;
  const std::string name = Lower(path.filename().string());
  const std::string ext = Lower(path.extension().string());
  if (EndsWith(name, "cameraposes.yaml") || EndsWith(name, "cameraposes.yml")) return CalibrationFormat::kTsd;
  if (ext == ".toml") return CalibrationFormat::kToml;
  if (ext == ".xml" || ext == ".yml" || ext == ".yaml" || ext == ".json") return CalibrationFormat::kOpenCv;
  if (ext == ".txt" || ext == ".p") return CalibrationFormat::kProjectionMatrix;
  throw OptionError(fmt::format("{}: cannot tell the calibration format from the name; give it "
                                "(opencv, toml, pmatrix, tsd)",
                                path.string()));
}

double MetresPerUnit(const std::string& unit) {
  const std::string u = Lower(unit);
  if (u == "m" || u == "metre" || u == "meter" || u == "metres" || u == "meters") return 1.0;
  if (u == "cm") return 0.01;
  if (u == "mm") return 0.001;
  throw OptionError(fmt::format("unknown world unit '{}' (known: m, cm, mm)", unit));
}

CameraPoses ToCameraPoses(const std::vector<ImportedCamera>& cameras) {
  CameraPoses poses;
  for (const ImportedCamera& c : cameras) poses.cameras.push_back({c.name, TsdFromWorldFromCam(c.world_from_cam)});
  return poses;
}

std::vector<ImportedCamera> FromCameraPoses(const CameraPoses& poses, const RigConfig& rig) {
  std::vector<ImportedCamera> out;
  for (const CameraPoseEntry& entry : poses.cameras) {
    const CameraConfig* config = rig.scene.FindCamera(entry.camera);
    if (config == nullptr)
      throw DataError(fmt::format("camera '{}' of the poses file is not in the rig config {} (its intrinsics "
                                  "are needed)",
                                  entry.camera, rig.source));
    out.push_back({entry.camera, config->intrinsics, true, WorldFromCamFromTsd(entry.pose)});
  }
  return out;
}

void FillMissingImageSizes(const RigConfig& rig, std::vector<ImportedCamera>* cameras) {
  for (ImportedCamera& c : *cameras) {
    if (c.image_size_known) continue;
    if (const CameraConfig* config = rig.scene.FindCamera(c.name)) {
      c.intrinsics.width_px = config->intrinsics.width_px;
      c.intrinsics.height_px = config->intrinsics.height_px;
      c.image_size_known = true;
    }
  }
}

void UpdateRigCameras(const std::vector<ImportedCamera>& cameras, RigConfig* rig) {
  for (const ImportedCamera& c : cameras) {
    auto it = std::find_if(rig->scene.cameras.begin(), rig->scene.cameras.end(),
                           [&](const CameraConfig& cc) { return cc.name == c.name; });
    if (it == rig->scene.cameras.end()) {
      CameraConfig added;
      added.name = c.name;
      rig->scene.cameras.push_back(added);
      it = rig->scene.cameras.end() - 1;
      if (!c.image_size_known)
        MVTRACK_LOG_WARN("camera '{}': the calibration has no image size; using {}x{}", c.name,
                         it->intrinsics.width_px, it->intrinsics.height_px);
    }
    const int width_px = it->intrinsics.width_px;
    const int height_px = it->intrinsics.height_px;
    it->intrinsics = c.intrinsics;
    if (!c.image_size_known) {
      it->intrinsics.width_px = width_px;
      it->intrinsics.height_px = height_px;
    }
    it->initial_pose = TsdFromWorldFromCam(c.world_from_cam);
  }
}

}  // namespace mvtrack
