#pragma once
// `mvtrack run <trial-dir>`: every stage that applies to a trial folder, in order
//   detect    (videos present and a model given)
//   calibrate (image annotations present)
//   calibrate-mount (a moving camera in the config, camera poses and detections present)
//   track     (camera poses and detections present)
//   plot      (trajectories present)
//   evaluate  (ground truth present)
// A stage whose outputs exist and whose stamp (options, inputs, version; stage_stamp.h)
// still matches is skipped as up to date; `force` reruns everything, `from_stage` reruns that
// stage and those after it. The numbers a batch summary needs are kept per stage in
// `.mvtrack/<stage>.summary.yaml`, so an up-to-date stage still reports them.

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "mvtrack/io/scene_config.h"

namespace mvtrack {

struct RunTrialOptions {
  bool force = false;
  std::string from_stage;  // empty: none forced
  std::string model_path;  // YOLO ONNX model for the detect stage; empty: no detection
  std::string names_path;  // class names for the model, when its metadata has none
  bool calibration_images = true;
  void Check() const;
};

enum class StageStatus { kRan, kUpToDate, kNotApplicable, kFailed };
const char* StageStatusName(StageStatus status);

struct StageOutcome {
  std::string stage;
  StageStatus status = StageStatus::kNotApplicable;
  std::string note;  // why not applicable / the error / a one-line result
  double seconds = 0.0;
  std::map<std::string, std::string> summary;  // e.g. rms_px, tracklets, mota
};

struct RunTrialReport {
  std::filesystem::path dir;
  std::string prefix;
  std::vector<StageOutcome> stages;
  bool ok = true;  // no stage failed
  const StageOutcome* Find(const std::string& stage) const;
  // One line per stage for people.
  std::string ToText() const;
};

// The stage names in order.
const std::vector<std::string>& PipelineStageNames();

// Runs the stages; a failing stage stops the stages after it (they would read its missing
// outputs) and is reported, not thrown, so the report is always written to
// `.mvtrack/run_summary.yaml`. Throws only for an unusable folder or options, or FileError
// when the summary cannot be written after every stage succeeded (when a stage failed, the
// summary's failure is logged and the stage's error stays the one reported).
RunTrialReport RunTrial(const RigConfig& config, const std::filesystem::path& trial_dir,
                        const RunTrialOptions& options);

// `.mvtrack/run_summary.yaml` of a trial folder.
std::filesystem::path RunSummaryPath(const std::filesystem::path& trial_dir);
void WriteRunSummary(const RunTrialReport& report);
// Reads a summary written by WriteRunSummary; nullopt when absent or unreadable.
std::optional<RunTrialReport> ReadRunSummary(const std::filesystem::path& trial_dir);

}  // namespace mvtrack
