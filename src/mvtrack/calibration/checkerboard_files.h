#pragma once
// `mvtrack calibrate-intrinsics`: one camera's intrinsics from checkerboard views written to
// files. With `camera` set, the rig config with that camera's intrinsics replaced; otherwise a
// small YAML with the intrinsics and their standard deviations. The report goes next to the
// output (`<output stem>.report.txt`), the picture of the detected corners to `picture`
// (default `<output stem>.corners.png`).

#include <filesystem>
#include <string>

#include "mvtrack/calibration/calibration_options.h"
#include "mvtrack/io/scene_config.h"

namespace mvtrack {

struct CheckerboardRunOptions {
  std::filesystem::path input;    // folder of images, or a video
  std::string board;              // inner corners "COLSxROWS"
  double square_mm = 0.0;         // side of one square
  std::string camera;             // rig camera to update (empty: intrinsics file only)
  std::filesystem::path output;   // empty: intrinsics.yaml, or rig.intrinsics.yaml with `camera`
  std::filesystem::path picture;  // empty: <output stem>.corners.png
};

struct CheckerboardRunReport {
  std::string text;  // the report, as written
  std::filesystem::path output, report_path, picture_path;
};

// Throws OptionError for a camera the config does not have or a bad board, and what
// DetectCheckerboards / CalibrateFromCheckerboards throw.
CheckerboardRunReport CalibrateIntrinsicsFromBoard(const RigConfig& config, const CheckerboardRunOptions& run,
                                                   const CheckerboardOptions& options);

}  // namespace mvtrack
