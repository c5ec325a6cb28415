#pragma once
// `mvtrack compare <trial-dir>`: compares the trial's trajectories with a reference file
// (evaluation/reference_compare.h) and writes beside the trial, prefixed
// `sSSStTT.mocap.objecttracking.compare`: `.txt` (the report), `.csv` (one row per body),
// `.samples.csv` (per body per frame), `.yaml` (everything), `.png` and `.svg` (the figure,
// plotting/reference_compare_plot.h).

#include <filesystem>
#include <string>
#include <vector>

#include "mvtrack/evaluation/reference_compare.h"
#include "mvtrack/io/scene_config.h"

namespace mvtrack {

struct CompareTrialRequest {
  std::filesystem::path trial_dir;
  std::filesystem::path reference;  // empty: the trial's `sSSStTT.mocap.motive.csv`
  std::filesystem::path tracks;     // empty: the trial's trajectories (CSV, else YAML)
  CompareRequest compare;           // name map and measured positions; fps is the config's
  bool plots = true;
};

struct CompareTrialResult {
  CompareReport report;
  std::vector<std::filesystem::path> written;
};

// Paths the outputs of a trial get: `<dir>/<prefix>.mocap.objecttracking.compare<suffix>`.
std::filesystem::path CompareOutputPath(const std::filesystem::path& trial_dir, const std::string& prefix,
                                        const std::string& suffix);

// Throws FileError when the reference or the trajectories are missing, ParseError for
// malformed files, DataError when nothing matches.
CompareTrialResult CompareTrial(const RigConfig& config, const CompareTrialRequest& request);

}  // namespace mvtrack
