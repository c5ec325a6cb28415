#pragma once
// `mvtrack demo` (README command 1): the whole pipeline on a simulated trial with known
// truth: simulate a TSD trial into a folder, calibrate the cameras from its simulated clicks,
// track, plot, evaluate against the truth, and (optionally) run the paper's configuration on
// the same detections for comparison.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "mvtrack/evaluation/evaluate.h"
#include "mvtrack/io/scene_config.h"
#include "mvtrack/tracking/tracker.h"

namespace mvtrack {

struct DemoOptions {
  std::filesystem::path out_dir = "demo-trial";
  std::string preset = "paper";  // simulation preset: easy, paper, hard
  double duration_s = 180.0;
  int num_objects = 20;
  int seed = 1;
  bool compare_paper_mode = true;
  void Check() const;
};

struct DemoStageTiming {
  std::string stage;
  double seconds = 0.0;
};

struct DemoReport {
  std::filesystem::path trial_dir;
  std::string prefix;
  std::string simulation_summary;
  int num_frames = 0;
  int num_cameras = 0;
  int num_detections = 0;
  int calibrated_cameras = 0;
  double calibration_rms_px = 0.0;
  double max_centre_error_m = 0.0;     // calibrated vs true camera centres
  double max_rotation_error_deg = 0.0;
  TrackerReport tracking;
  EvaluationReport evaluation;
  std::optional<EvaluationReport> paper_mode_evaluation;
  std::vector<std::filesystem::path> plots;
  std::vector<DemoStageTiming> timings;

  // The short summary printed at the end of the demo.
  std::string ToText() const;
};

DemoReport RunDemo(const RigConfig& config, const DemoOptions& options);

}  // namespace mvtrack
