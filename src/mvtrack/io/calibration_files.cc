// File-level dispatch of the calibration formats, including the TSD camera-poses file.

#include <fstream>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "mvtrack/io/calibration_import.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/file_util.h"
#include "mvtrack/util/logging.h"

namespace mvtrack {

std::vector<ImportedCamera> ReadCalibration(const std::filesystem::path& path, CalibrationFormat format,
                                            const CalibrationReadOptions& options, const RigConfig& rig) {
  const std::string source = path.string();
  switch (format) {
    case CalibrationFormat::kOpenCv:
      return ReadOpenCvCalibration(ReadFileToString(path), source, options);
    case CalibrationFormat::kToml:
      return ReadTomlCalibration(ReadFileToString(path), source, options);
    case CalibrationFormat::kProjectionMatrix: {
      std::ifstream in = OpenForReading(path);
      return ReadProjectionMatrices(in, source, options);
    }
    case CalibrationFormat::kOpenCvPairs:
      return ReadOpenCvCalibrationPairs(path, options);
    case CalibrationFormat::kTsd: {
      std::vector<ImportedCamera> cameras = FromCameraPoses(ReadCameraPoses(path), rig);
      for (ImportedCamera& c : cameras) c.world_from_cam.translation *= options.metres_per_unit;
      return cameras;
    }
  }
  MVTRACK_CHECK(false);
  return {};
}

void WriteCalibration(const std::filesystem::path& path, CalibrationFormat format,
                      const std::vector<ImportedCamera>& cameras, double metres_per_unit) {
  if (cameras.empty()) throw DataError(fmt::format("{}: no cameras to write", path.string()));
  for (const ImportedCamera& c : cameras)
    if (!c.image_size_known && format != CalibrationFormat::kProjectionMatrix && format != CalibrationFormat::kTsd)
      MVTRACK_LOG_WARN("camera '{}': image size unknown (give --config with the rig); writing {}x{}", c.name,
                       c.intrinsics.width_px, c.intrinsics.height_px);
  switch (format) {
    case CalibrationFormat::kOpenCv: {
      const std::string text = FormatOpenCvCalibration(cameras, metres_per_unit, path.extension().string());
      WriteFileAtomically(path, [&](std::ostream& out) { out << text; });
      return;
    }
    case CalibrationFormat::kToml: {
      const std::string text = FormatTomlCalibration(cameras, metres_per_unit);
      WriteFileAtomically(path, [&](std::ostream& out) { out << text; });
      return;
    }
    case CalibrationFormat::kProjectionMatrix:
      WriteFileAtomically(path, [&](std::ostream& out) { WriteProjectionMatrices(out, cameras, metres_per_unit); });
      return;
    case CalibrationFormat::kOpenCvPairs:
      throw OptionError(fmt::format("{}: opencv-pairs is an input format only; write opencv, toml, pmatrix, tsd or "
                                    "config",
                                    path.string()));
    case CalibrationFormat::kTsd: {
      std::vector<ImportedCamera> scaled = cameras;
      for (ImportedCamera& c : scaled) c.world_from_cam.translation /= metres_per_unit;
      WriteCameraPoses(path, ToCameraPoses(scaled));
      return;
    }
  }
  MVTRACK_CHECK(false);
}

namespace {

// "extr_CVLab1.xml" → "CVLab1" for prefix "extr_"; empty when the name does not match.
std::string PairName(const std::filesystem::path& path, const std::string& prefix) {
  const std::string stem = path.stem().string();
  if (stem.size() <= prefix.size() || stem.compare(0, prefix.size(), prefix) != 0) return "";
  return stem.substr(prefix.size());
}

}  // namespace

std::vector<ImportedCamera> ReadOpenCvCalibrationPairs(const std::filesystem::path& folder,
                                                       const CalibrationReadOptions& options) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(folder)) throw FileError(fmt::format("{}: not a folder of calibration pairs", folder.string()));
  const fs::path intrinsics_root = options.intrinsics_folder.empty() ? folder : folder / options.intrinsics_folder;
  if (!fs::is_directory(intrinsics_root))
    throw FileError(fmt::format("{}: no intrinsics folder '{}' there", folder.string(), options.intrinsics_folder));
  std::map<std::string, fs::path> extrinsics;
  std::map<std::string, std::vector<fs::path>> intrinsics;
  for (const auto& entry : fs::recursive_directory_iterator(folder)) {
    if (!entry.is_regular_file()) continue;
    if (const std::string name = PairName(entry.path(), "extr_"); !name.empty()) {
      if (!extrinsics.emplace(name, entry.path()).second)
        throw FileError(fmt::format("{}: two extrinsics files for camera '{}' ({} and {})", folder.string(), name,
                                    extrinsics[name].string(), entry.path().string()));
    }
  }
  for (const auto& entry : fs::recursive_directory_iterator(intrinsics_root))
    if (entry.is_regular_file())
      if (const std::string name = PairName(entry.path(), "intr_"); !name.empty())
        intrinsics[name].push_back(entry.path());
  if (extrinsics.empty())
    throw FileError(fmt::format("{}: no extrinsics files extr_<camera>.xml (OpenCV pairs, as WILDTRACK ships)",
                                folder.string()));
  std::vector<ImportedCamera> cameras;
  for (const auto& [name, extr_path] : extrinsics) {
    const auto it = intrinsics.find(name);
    if (it == intrinsics.end())
      throw FileError(fmt::format("{}: camera '{}' has no intrinsics file intr_{}.* under {}", extr_path.string(),
                                  name, name, intrinsics_root.string()));
    if (it->second.size() > 1)
      throw FileError(fmt::format("{}: camera '{}' has {} intrinsics files ({} and {}); choose the folder "
                                  "(--intrinsics-folder, e.g. intrinsic_zero)",
                                  folder.string(), name, it->second.size(), it->second[0].string(),
                                  it->second[1].string()));
    const fs::path& intr_path = it->second.front();
    cameras.push_back(ReadOpenCvCalibrationPair(ReadFileToString(intr_path), intr_path.string(),
                                                ReadFileToString(extr_path), extr_path.string(), name,
                                                options.metres_per_unit));
  }
  return cameras;
}

}  // namespace mvtrack
