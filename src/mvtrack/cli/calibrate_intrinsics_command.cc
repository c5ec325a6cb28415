// `mvtrack calibrate-intrinsics <images-folder | video> --board COLSxROWS --square-mm S`:
// one camera's intrinsics from checkerboard views (OpenCV). With `--camera NAME` the rig
// config (`--config`, default the built-in TSD) is written with that camera's intrinsics
// replaced; otherwise a small YAML with the intrinsics and their standard deviations. The
// report goes next to the output (`.report.txt`) and is printed; the picture of the detected
// corners to `--picture` (default `<output>.corners.png`).

#include <iostream>
#include <memory>
#include <string>

#include "mvtrack/calibration/checkerboard_files.h"
#include "mvtrack/cli/command.h"

namespace mvtrack {
namespace {

struct CalibrateIntrinsicsCommandOptions {
  std::string input;
  std::string board;
  double square_mm = 0.0;
  std::string camera;
  std::string output;
  std::string picture;
  bool tangential = false;
  bool k3 = false;
  bool sector_based = false;
};

void RunCalibrateIntrinsicsCommand(const CalibrateIntrinsicsCommandOptions& cli) {
  const RigConfig config = LoadConfigOption();
  CheckerboardOptions options = config.Read<CalibrationOptions>().checkerboard;
  if (cli.tangential) options.tangential = true;
  if (cli.k3) options.k3 = true;
  if (cli.sector_based) options.sector_based = true;
  const CheckerboardRunReport report = CalibrateIntrinsicsFromBoard(
      config, {cli.input, cli.board, cli.square_mm, cli.camera, cli.output, cli.picture}, options);
  std::cout << report.text << "wrote " << report.output.string() << ", " << report.report_path.string() << ", "
            << report.picture_path.string() << "\n";
}

}  // namespace

void SetupCalibrateIntrinsicsCommand(CLI::App& app) {
  auto options = std::make_shared<CalibrateIntrinsicsCommandOptions>();
  CLI::App* cmd = app.add_subcommand("calibrate-intrinsics",
                                     "One camera's intrinsics (f, principal point, k1, k2) from checkerboard views");
  cmd->add_option("input", options->input, "Folder of checkerboard images, or a video")->required();
  cmd->add_option("--board", options->board, "Inner corners COLSxROWS, e.g. 9x6")->required();
  cmd->add_option("--square-mm", options->square_mm, "Side of one square in millimetres")->required();
  AddConfigOption(cmd);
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
