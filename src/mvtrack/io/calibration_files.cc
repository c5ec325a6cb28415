// File-level dispatch of the calibration formats, including the TSD camera-poses file.

#include <fstream>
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
    case CalibrationFormat::kTsd: {
      std::vector<ImportedCamera> scaled = cameras;
      for (ImportedCamera& c : scaled) c.world_from_cam.translation /= metres_per_unit;
      WriteCameraPoses(path, ToCameraPoses(scaled));
      return;
    }
  }
  MVTRACK_CHECK(false);
}

}  // namespace mvtrack
