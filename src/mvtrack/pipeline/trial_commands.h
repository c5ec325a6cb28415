#pragma once
// What the trial subcommands of the CLI do, each as one call on a trial folder and the rig
// config: the folder is discovered here, the options of the stages that follow (the plots
// after `track`) are read from the config's sections, and a report comes back for the CLI to
// print. The stage functions themselves are in trial_stages.h.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "mvtrack/calibration/calibrate.h"
#include "mvtrack/calibration/calibration_options.h"
#include "mvtrack/evaluation/evaluate.h"
#include "mvtrack/io/scene_config.h"
#include "mvtrack/io/trial.h"
#include "mvtrack/pipeline/mount_stage.h"
#include "mvtrack/plotting/plot_options.h"
#include "mvtrack/simulation/simulation_options.h"
#include "mvtrack/simulation/video_renderer.h"
#include "mvtrack/tracking/tracker.h"

namespace mvtrack {

struct CalibrateTrialReport {
  TrialFiles trial;
  CalibrationResult result;
  std::string text;  // the report as written to `*.calibration.report.txt`
  // Each moving camera of the config: its mount calibration, or why it was not done here.
  std::vector<MountStageReport> mounts;
  std::string mount_text;
};
// `mvtrack calibrate DIR`: CalibrateTrialFolder on the discovered folder, then the mount of
// each moving camera whose mocap file and detections (or clicked frames) the trial has
// (CalibrateMountTrialFolder; a camera without them is left for `mvtrack calibrate-mount`,
// mount_text says why; `calibrate_mounts` false: none, as the calibrate stage of `mvtrack run`).
// Throws CalibrationRejectedError for a rejected trial; an error of the mount calibration
// propagates after the camera poses are written.
CalibrateTrialReport CalibrateTrial(const RigConfig& config, const std::filesystem::path& trial_dir,
                                    const CalibrationOptions& options, bool write_images, bool calibrate_mounts = true);

struct RefineIntrinsicsReport {
  std::string text;  // the refinement report
  std::filesystem::path config_path, report_txt_path, report_yaml_path;
};
// `mvtrack calibrate --refine-intrinsics DIR...`: the cameras' intrinsics refined over the
// trials' annotations; writes `output_config` (the input config with them) and its reports
// `<output stem>.report.{txt,yaml}`. Throws FileError for a folder without annotations.
RefineIntrinsicsReport RefineIntrinsicsOverTrials(const RigConfig& config,
                                                  const std::vector<std::filesystem::path>& trial_dirs,
                                                  const CalibrationOptions& options,
                                                  const std::filesystem::path& output_config);

struct TrackTrialReport {
  TrialFiles trial;  // as discovered after tracking
  TrackerResult result;
  std::vector<std::filesystem::path> plots;  // written after the trajectories
};
// `mvtrack track DIR`: tracks with `options`, writes the trajectories (YAML, CSV) and draws
// both plots from memory with the config's `plotting:` options.
TrackTrialReport TrackTrial(const RigConfig& config, const std::filesystem::path& trial_dir,
                            const TrackerOptions& options);

// `mvtrack plot DIR`: PlotTrialFolder on the discovered folder; returns the files written.
std::vector<std::filesystem::path> PlotTrial(const RigConfig& config, const std::filesystem::path& trial_dir,
                                             const PlotOptions& options, bool svg);

// `mvtrack evaluate`: inputs from a trial folder, explicit files, or both (explicit files win).
struct EvaluationInputPaths {
  std::filesystem::path trial_dir;    // empty: none
  std::filesystem::path truth_path;   // empty: the trial's groundtruth.csv
  std::filesystem::path tracks_path;  // empty: the trial's trajectories (YAML, else CSV)
  std::filesystem::path json_path;    // also write the report as JSON here (empty: no)
};
// Throws OptionError when neither a folder nor both files are given, FileError when an
// input is missing.
EvaluationReport EvaluateTrial(const RigConfig& config, const EvaluationInputPaths& paths,
                               const EvaluationOptions& options);

struct SimulateTrialOptions {
  int session = 900;  // file prefix sSSStTT.
  int trial = 1;
  bool render_videos = false;
};
struct SimulateTrialReport {
  TrialFiles layout;
  std::string summary;  // FormatSimulationSummary
  std::filesystem::path true_poses_path;
  std::optional<VideoRenderReport> videos;  // with render_videos
  std::string reference_summary;  // WriteMocapReference: what the mocap reference holds ("" without one)
};
// `mvtrack simulate DIR`: a simulated trial (and its videos when asked) written to `out_dir`.
SimulateTrialReport SimulateTrialFolder(const RigConfig& config, const std::filesystem::path& out_dir,
                                        const SimulationOptions& options, const SimulateTrialOptions& folder);

}  // namespace mvtrack
