#pragma once
// The dataset-level picture of a batch: one bar per trial in three stacked panels
// (calibration RMS in pixels, tracklets, time taken in seconds); failed trials in red, so a
// glance shows which trials need attention.

#include <filesystem>
#include <string>
#include <vector>

namespace mvtrack {

struct DatasetTrialBar {
  std::string label;  // trial prefix
  bool ok = true;
  double calibration_rms_px = 0.0;
  int tracklets = 0;
  double seconds = 0.0;
};

// Writes `.png` or `.svg` atomically.
void PlotDatasetSummary(const std::vector<DatasetTrialBar>& bars, const std::string& title,
                        const std::filesystem::path& out_png_or_svg);

}  // namespace mvtrack
