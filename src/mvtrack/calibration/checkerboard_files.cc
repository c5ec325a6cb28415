#include "mvtrack/calibration/checkerboard_files.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "mvtrack/calibration/checkerboard_calibration.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/file_util.h"
#include "mvtrack/util/options_yaml.h"

namespace mvtrack {
namespace {

namespace fs = std::filesystem;

fs::path WithSuffix(const fs::path& path, const std::string& suffix) {
  fs::path p = path;
  return p.replace_extension("").string() + suffix;
}

void WriteIntrinsicsYaml(const fs::path& path, const CheckerboardCalibration& result) {
  static const char* names[Intrinsics::kNumParams] = {"fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2", "k3"};
  YAML::Emitter out;
  out.SetDoublePrecision(12);
  out << YAML::BeginMap << YAML::Key << "intrinsics" << YAML::Value << YAML::Flow;
  WriteOptions(out, result.intrinsics);
  out << YAML::Key << "sigma" << YAML::Value << YAML::Flow << YAML::BeginMap;
  for (int i = 0; i < Intrinsics::kNumParams; ++i) out << YAML::Key << names[i] << YAML::Value << result.sigma[i];
  out << YAML::EndMap;
  out << YAML::Key << "rms_px" << YAML::Value << result.rms_px;
  out << YAML::Key << "num_views" << YAML::Value << result.num_views << YAML::EndMap;
  WriteFileAtomically(path, [&](std::ostream& stream) { stream << out.c_str() << "\n"; });
}

}  // namespace

CheckerboardRunReport CalibrateIntrinsicsFromBoard(const RigConfig& config, const CheckerboardRunOptions& run,
                                                   const CheckerboardOptions& options) {
  if (!run.camera.empty() && !config.scene.FindCamera(run.camera))
    throw OptionError(fmt::format("--camera '{}': the config ({}) has no such camera", run.camera, config.source));
  const CheckerboardBoard board = ParseBoardSize(run.board, run.square_mm);
  CheckerboardDetections detections = DetectCheckerboards(run.input, board, options);
  const CheckerboardCalibration result = CalibrateFromCheckerboards(&detections, board, options);
  CheckerboardRunReport report;
  report.output = !run.output.empty() ? run.output : fs::path(run.camera.empty() ? "intrinsics.yaml" : "rig.intrinsics.yaml");
  if (run.camera.empty()) {
    WriteIntrinsicsYaml(report.output, result);
  } else {
    RigConfig updated = config;
    for (CameraConfig& c : updated.scene.cameras)
      if (c.name == run.camera) c.intrinsics = result.intrinsics;
    WriteRigConfig(report.output, updated);
  }
  report.text = FormatCheckerboardReport(detections, result);
  report.report_path = WithSuffix(report.output, ".report.txt");
  WriteFileAtomically(report.report_path, [&](std::ostream& out) { out << report.text; });
  report.picture_path = run.picture.empty() ? WithSuffix(report.output, ".corners.png") : run.picture;
  WriteCheckerboardPicture(report.picture_path, run.input, detections, result, board);
  return report;
}

}  // namespace mvtrack
