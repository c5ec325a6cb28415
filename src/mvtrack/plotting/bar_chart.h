#pragma once
// A per-camera bar chart of calibration residuals (RMS and max reprojection error, pixels)
// with the acceptance threshold as a dashed line: the picture for a calibration report.

#include <filesystem>
#include <string>
#include <vector>

namespace mvtrack {

struct CameraResidualBar {
  std::string camera;
  double rms_px = 0.0;
  double max_px = 0.0;
  int num_points = 0;
};

// Writes `.png` or `.svg` (atomically); `threshold_px` <= 0 draws no threshold line.
void PlotCalibrationResiduals(const std::vector<CameraResidualBar>& bars, double threshold_px,
                              const std::string& title, int width_px, int height_px, double scale,
                              const std::filesystem::path& out_png_or_svg);

}  // namespace mvtrack
