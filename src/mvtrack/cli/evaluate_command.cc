// `mvtrack evaluate`: scores 3D trajectories against ground truth (CLEAR-MOT, IDF1, HOTA,
// position errors) and prints a table; `--json` also writes the numbers for scripts.
//
//   mvtrack evaluate <trial-dir>              groundtruth.csv + the trial's trajectories
//   mvtrack evaluate --truth groundtruth.csv --tracks x.3dtrajetories.yaml|csv

#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "mvtrack/cli/command.h"
#include "mvtrack/evaluation/evaluate.h"
#include "mvtrack/io/ground_truth.h"
#include "mvtrack/io/scene_config.h"
#include "mvtrack/io/trajectories.h"
#include "mvtrack/io/trial.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/file_util.h"
#include "mvtrack/util/logging.h"

namespace mvtrack {
namespace {

namespace fs = std::filesystem;

struct EvaluateCommandOptions {
  std::string trial_dir;
  std::string truth_path;
  std::string tracks_path;
  std::string config_path;
  std::optional<double> threshold_m;
  bool per_class = false;
  bool ground_plane = false;
  std::vector<std::string> classes;
  std::string json_path;
};

struct EvaluationInputs {
  fs::path truth;
  fs::path tracks;
};

// Explicit paths win; the rest comes from the trial folder.
EvaluationInputs FindInputs(const EvaluateCommandOptions& options) {
  EvaluationInputs inputs{options.truth_path, options.tracks_path};
  if (!options.trial_dir.empty()) {
    const TrialFiles trial = DiscoverTrial(options.trial_dir);
    if (inputs.truth.empty()) {
      if (!trial.ground_truth)
        throw FileError(fmt::format("{}: no ground truth ({}) in the trial folder", options.trial_dir,
                                    trial.GroundTruthPath().filename().string()));
      inputs.truth = *trial.ground_truth;
    }
    if (inputs.tracks.empty()) {
      if (trial.trajectories) inputs.tracks = *trial.trajectories;
      else if (fs::exists(trial.TrajectoriesCsvPath())) inputs.tracks = trial.TrajectoriesCsvPath();
      else
        throw FileError(fmt::format("{}: no trajectories ({} or .csv) in the trial folder; run `mvtrack track` first",
                                    options.trial_dir, trial.TrajectoriesPath().filename().string()));
    }
  }
  if (inputs.truth.empty() || inputs.tracks.empty())
    throw OptionError("evaluate: give a trial folder, or both --truth and --tracks");
  return inputs;
}

void RunEvaluateCommand(const EvaluateCommandOptions& options) {
  const EvaluationInputs inputs = FindInputs(options);
  const RigConfig config = LoadRigConfigOrDefault(
      options.config_path.empty() ? std::nullopt : std::optional<fs::path>(options.config_path));
  EvaluationOptions evaluation;
  config.ReadSection("evaluation", &evaluation);
  if (options.threshold_m) evaluation.match_threshold_m = *options.threshold_m;
  if (options.per_class) evaluation.per_class = true;
  if (options.ground_plane) evaluation.ground_plane = true;
  if (!options.classes.empty()) evaluation.classes = options.classes;

  const std::vector<GroundTruthRow> truth = ReadGroundTruth(inputs.truth);
  const std::vector<Tracklet> tracks = ReadTrajectories(inputs.tracks);
  MVTRACK_LOG_INFO("evaluating {} tracklets of {} against {}", tracks.size(), inputs.tracks.string(),
                   inputs.truth.string());
  const EvaluationReport report = EvaluateTrajectories(truth, tracks, config.scene, evaluation);
  std::cout << report.ToText();
  if (!options.json_path.empty()) {
    WriteFileAtomically(options.json_path, [&](std::ostream& out) { out << report.ToJson(); });
    MVTRACK_LOG_INFO("wrote {}", options.json_path);
  }
}

}  // namespace

void SetupEvaluateCommand(CLI::App& app) {
  auto options = std::make_shared<EvaluateCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "evaluate", "Score 3D trajectories against ground truth (MOTA, IDF1, HOTA, position errors)");
  cmd->add_option("trial_dir", options->trial_dir, "Trial folder with groundtruth.csv and trajectories");
  cmd->add_option("--truth", options->truth_path, "Ground truth CSV (default: the trial's groundtruth.csv)");
  cmd->add_option("--tracks", options->tracks_path,
                  "Trajectories, *.3dtrajetories.yaml or .csv (default: the trial's)");
  cmd->add_option("--config,-c", options->config_path, "Rig config YAML for class merges and fps (default: built-in TSD)");
  cmd->add_option("--threshold", options->threshold_m, "Match threshold in metres (default 0.15, or the config's)")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--per-class", options->per_class, "Also report every class on its own");
  cmd->add_flag("--ground-plane", options->ground_plane,
                "Distances in x, y only (truth on the floor, e.g. WILDTRACK; default: the config's, 3D)");
  cmd->add_option("--class", options->classes, "Evaluate only these classes, e.g. --class person (repeatable)")
      ->delimiter(',');
  cmd->add_option("--json", options->json_path, "Also write the report as JSON to this file");
  cmd->callback([options] { RunEvaluateCommand(*options); });
}

}  // namespace mvtrack
