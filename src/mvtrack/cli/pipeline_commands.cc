// `mvtrack demo`, `mvtrack run <trial-dir>` and `mvtrack batch <data-root>`: the pipeline
// over a simulated trial, one trial folder, or a whole dataset.

#include <filesystem>
#include <iostream>
#include <optional>
#include <unistd.h>

#include "mvtrack/cli/command.h"
#include "mvtrack/pipeline/batch.h"
#include "mvtrack/pipeline/batch_summary.h"
#include "mvtrack/pipeline/demo.h"
#include "mvtrack/pipeline/run_trial.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/logging.h"

namespace mvtrack {
namespace {

std::optional<std::filesystem::path> OptionalPath(const std::string& s) {
  if (s.empty()) return std::nullopt;
  return std::filesystem::path(s);
}

struct DemoCommandOptions {
  std::string config_path;
  DemoOptions demo;
};

void RunDemoCommand(const DemoCommandOptions& o) {
  const RigConfig config = LoadRigConfigOrDefault(OptionalPath(o.config_path));
  const DemoReport report = RunDemo(config, o.demo);
  std::cout << report.ToText();
}

struct RunCommandOptions {
  std::string trial_dir;
  std::string config_path;
  RunTrialOptions run;
  bool no_images = false;
};

void RunRunCommand(RunCommandOptions o) {
  const RigConfig config = LoadRigConfigOrDefault(OptionalPath(o.config_path));
  o.run.calibration_images = !o.no_images;
  const RunTrialReport report = RunTrial(config, o.trial_dir, o.run);
  std::cout << report.ToText();
  if (!report.ok) {
    for (const auto& s : report.stages)
      if (s.status == StageStatus::kFailed) throw DataError(fmt::format("{}: stage {} failed: {}", report.prefix, s.stage, s.note));
  }
}

struct BatchCommandOptions {
  std::string data_root;
  std::string sessions;
  std::string trials;
  std::string summary_path;
  std::string model_path;
  bool list = false;
  bool summary_only = false;
  BatchOptions batch;
};

std::filesystem::path SelfExecutable() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw InternalError("cannot find the mvtrack executable (/proc/self/exe)");
  return exe;
}

void RunBatchCommand(BatchCommandOptions o) {
  if (!o.model_path.empty()) o.batch.extra_run_args = {"--model", o.model_path};
  const auto trials = FindDatasetTrials(o.data_root, IndexRanges(o.sessions), IndexRanges(o.trials));
  if (trials.empty()) throw DataError(fmt::format("{}: no trials found (expected <session>/<trial>/sSSStTT.* files)", o.data_root));
  if (o.list) {
    for (const auto& t : trials) std::cout << t.prefix << "\t" << t.dir.string() << "\n";
    return;
  }
  std::vector<BatchSummaryRow> rows;
  if (o.summary_only) {
    rows = SummarizeTrialFolders(trials);
  } else {
    MVTRACK_LOG_INFO("batch: {} trials, {} jobs", trials.size(), o.batch.jobs);
    rows = SummarizeBatch(RunBatch(trials, o.batch, SelfExecutable()));
  }
  const std::filesystem::path summary =
      o.summary_path.empty() ? std::filesystem::path(o.data_root) / "mvtrack_batch_summary.csv"
                            : std::filesystem::path(o.summary_path);
  WriteBatchSummaryCsv(summary, rows);
  const std::filesystem::path plot = std::filesystem::path(summary).replace_extension(".png");
  PlotBatchSummary(rows, plot);
  std::cout << FormatBatchSummary(rows) << "wrote " << summary.string() << "\n      " << plot.string() << "\n";
  if (o.summary_only) return;  // a report of the folders as they are; incomplete trials are in it
  int failed = 0;
  for (const auto& r : rows) failed += r.status == "ok" ? 0 : 1;
  if (failed > 0) throw DataError(fmt::format("{} of {} trials failed (see the summary)", failed, rows.size()));
}

}  // namespace

void SetupPipelineCommands(CLI::App& app) {
  {
    auto o = std::make_shared<DemoCommandOptions>();
    CLI::App* cmd = app.add_subcommand("demo", "The whole pipeline on a simulated TSD trial with ground truth");
    cmd->add_option("--config,-c", o->config_path, "Rig config YAML (default: built-in TSD)");
    cmd->add_option("--out,-o", o->demo.out_dir, "Folder for the simulated trial (replaced)")->capture_default_str();
    cmd->add_option("--preset", o->demo.preset, "Simulation preset: easy, paper, hard")->capture_default_str();
    cmd->add_option("--duration", o->demo.duration_s, "Trial length in seconds")->capture_default_str();
    cmd->add_option("--objects", o->demo.num_objects, "Number of objects")->capture_default_str();
    cmd->add_option("--seed", o->demo.seed, "Random seed")->capture_default_str();
    cmd->add_flag("!--no-paper-comparison", o->demo.compare_paper_mode, "Skip the paper-method comparison");
    cmd->callback([o] { RunDemoCommand(*o); });
  }
  {
    auto o = std::make_shared<RunCommandOptions>();
    CLI::App* cmd = app.add_subcommand("run", "Every stage that applies to a trial folder, skipping up-to-date ones");
    cmd->add_option("trial-dir", o->trial_dir, "Trial folder (sSSStTT.* files)")->required();
    cmd->add_option("--config,-c", o->config_path, "Rig config YAML (default: built-in TSD)");
    cmd->add_flag("--force", o->run.force, "Rerun every stage");
    cmd->add_option("--from", o->run.from_stage, "Rerun this stage and the ones after it (detect, calibrate, track, plot, evaluate)");
    cmd->add_option("--model", o->run.model_path, "YOLO ONNX model for the detect stage");
    cmd->add_option("--names", o->run.names_path, "Class names for the model");
    cmd->add_flag("--no-images", o->no_images, "No calibration pictures");
    cmd->callback([o] { RunRunCommand(*o); });
  }
  {
    auto o = std::make_shared<BatchCommandOptions>();
    CLI::App* cmd = app.add_subcommand("batch", "Run every trial of a dataset (<root>/<session>/<trial>/) in parallel");
    cmd->add_option("data-root", o->data_root, "Dataset folder")->required();
    cmd->add_option("--sessions", o->sessions, "Sessions to run, e.g. 1-5,8 (default: all)");
    cmd->add_option("--trials", o->trials, "Trials to run, e.g. 1-3 (default: all)");
    cmd->add_option("--jobs,-j", o->batch.jobs, "Trials run at the same time")->capture_default_str();
    cmd->add_option("--config,-c", o->batch.config_path, "Rig config YAML (default: built-in TSD)");
    cmd->add_option("--model", o->model_path, "YOLO ONNX model for the detect stage");
    cmd->add_flag("--force", o->batch.force, "Rerun every stage of every trial");
    cmd->add_option("--summary", o->summary_path, "Summary CSV (default: <data-root>/mvtrack_batch_summary.csv)");
    cmd->add_flag("--list", o->list, "Only print the selected trials (prefix, tab, folder), one a line");
    cmd->add_flag("--summary-only", o->summary_only,
                  "Run nothing: summarise the trial folders as they are (e.g. after the Snakemake workflow)");
    cmd->callback([o] { RunBatchCommand(*o); });
  }
}

}  // namespace mvtrack
