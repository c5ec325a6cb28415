// `mvtrack calibrate-intrinsics <images-folder | video> --board COLSxROWS --square-mm S`:
// one camera's intrinsics from checkerboard views (OpenCV). With `--camera NAME` the rig
// config (`--config`, default the built-in TSD) is written with that camera's intrinsics
// replaced; otherwise a small YAML with the intrinsics and their standard deviations. The
// report goes next to the output (`.report.txt`) and is printed; the picture of the detected
// corners to `--picture` (default `<output>.corners.png`).

#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "mvtrack/calibration/checkerboard_calibration.h"
#include "mvtrack/cli/command.h"
#include "mvtrack/io/scene_config.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/file_util.h"
#include "mvtrack/util/options_yaml.h"

namespace mvtrack {
namespace {

struct CalibrateIntrinsicsCommandOptions {
  std::string input;
  std::string board;
  double square_mm = 0.0;
  std::string config_path;
  std::string camera;
  std::string output;
  std::string picture;
  bool tangential = false;
  bool k3 = false;
  bool sector_based = false;
};

std::filesystem::path WithSuffix(const std::filesystem::path& path, const std::string& suffix) {
  std::filesystem::path p = path;
  return p.replace_extension("").string() + suffix;
}

void WriteIntrinsicsYaml(const std::filesystem::path& path, const CheckerboardCalibration& result) {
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

void RunCalibrateIntrinsicsCommand(const CalibrateIntrinsicsCommandOptions& cli) {
  const RigConfig config = LoadRigConfigOrDefault(
      cli.config_path.empty() ? std::nullopt : std::optional<std::filesystem::path>(cli.config_path));
  CalibrationOptions options;
  config.ReadSection("calibration", &options);
  CheckerboardOptions& board_options = options.checkerboard;
  if (cli.tangential) board_options.tangential = true;
  if (cli.k3) board_options.k3 = true;
  if (cli.sector_based) board_options.sector_based = true;
  if (!cli.camera.empty() && !config.scene.FindCamera(cli.camera))
    throw OptionError(fmt::format("--camera '{}': the config ({}) has no such camera", cli.camera, config.source));
  const CheckerboardBoard board = ParseBoardSize(cli.board, cli.square_mm);

  CheckerboardDetections detections = DetectCheckerboards(cli.input, board, board_options);
  const CheckerboardCalibration result = CalibrateFromCheckerboards(&detections, board, board_options);
  const std::filesystem::path output =
      !cli.output.empty() ? std::filesystem::path(cli.output)
                          : std::filesystem::path(cli.camera.empty() ? "intrinsics.yaml" : "rig.intrinsics.yaml");
  if (cli.camera.empty()) {
    WriteIntrinsicsYaml(output, result);
  } else {
    RigConfig updated = config;
    for (CameraConfig& c : updated.scene.cameras)
      if (c.name == cli.camera) c.intrinsics = result.intrinsics;
    WriteRigConfig(output, updated);
  }
  const std::string text = FormatCheckerboardReport(detections, result);
  const std::filesystem::path report = WithSuffix(output, ".report.txt");
  WriteFileAtomically(report, [&](std::ostream& out) { out << text; });
  const std::filesystem::path picture = cli.picture.empty() ? WithSuffix(output, ".corners.png")
                                                                    : std::filesystem::path(cli.picture);
  WriteCheckerboardPicture(picture, cli.input, detections, result, board);
  std::cout << text << "wrote " << output.string() << ", " << report.string() << ", " << picture.string() << "\n";
}

}  // namespace

void SetupCalibrateIntrinsicsCommand(CLI::App& app) {
  auto options = std::make_shared<CalibrateIntrinsicsCommandOptions>();
  CLI::App* cmd = app.add_subcommand("calibrate-intrinsics",
                                     "One camera's intrinsics (f, principal point, k1, k2) from checkerboard views");
  cmd->add_option("input", options->input, "Folder of checkerboard images, or a video")->required();
  cmd->add_option("--board", options->board, "Inner corners COLSxROWS, e.g. 9x6")->required();
  cmd->add_option("--square-mm", options->square_mm, "Side of one square in millimetres")->required();
  cmd->add_option("--config,-c", options->config_path, "Rig config YAML (default: built-in TSD)");
  cmd->add_option("--camera", options->camera,
                  "Write the result into this camera of the rig config (else a small intrinsics YAML)");
  cmd->add_option("--output,-o", options->output,
                  "Output YAML (default intrinsics.yaml, or rig.intrinsics.yaml with --camera)");
  cmd->add_option("--picture", options->picture, "PNG of the detected corners (default <output>.corners.png)");
  cmd->add_flag("--tangential", options->tangential, "Also solve p1, p2");
  cmd->add_flag("--k3", options->k3, "Also solve k3");
  cmd->add_flag("--sector-based", options->sector_based,
                "Use findChessboardCornersSB (more robust on blurred images, slower)");
  cmd->callback([options] { RunCalibrateIntrinsicsCommand(*options); });
}

}  // namespace mvtrack
