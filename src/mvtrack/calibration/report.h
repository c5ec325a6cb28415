#pragma once
// The calibration report of a trial, as text (printed by `mvtrack calibrate`) and YAML
// (`*.calibration.report.yaml`, for scripts): per camera the number of points, RMS and max
// residual, every point's residual, the pose with its standard deviations; group offsets;
// the start comparison; warnings; acceptance.

#include <filesystem>
#include <iosfwd>
#include <string>

#include "mvtrack/calibration/calibrate.h"

namespace mvtrack {

std::string FormatCalibrationReport(const CalibrationResult& result, const std::string& title);

void WriteCalibrationReportYaml(std::ostream& out, const CalibrationResult& result);
void WriteCalibrationReportYaml(const std::filesystem::path& path, const CalibrationResult& result);

}  // namespace mvtrack
