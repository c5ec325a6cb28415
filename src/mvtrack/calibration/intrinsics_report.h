#pragma once
// Reports of the intrinsics calibrations, as text (printed) and YAML (for scripts):
// `mvtrack calibrate --refine-intrinsics` (per camera old → new values with standard
// deviations or why they were kept; per trial RMS before/after).

#include <filesystem>
#include <iosfwd>
#include <string>

#include "mvtrack/calibration/intrinsics_refinement.h"

namespace mvtrack {

std::string FormatIntrinsicsRefinementReport(const IntrinsicsRefinementResult& result);

void WriteIntrinsicsRefinementReportYaml(std::ostream& out, const IntrinsicsRefinementResult& result);
void WriteIntrinsicsRefinementReportYaml(const std::filesystem::path& path, const IntrinsicsRefinementResult& result);

}  // namespace mvtrack
