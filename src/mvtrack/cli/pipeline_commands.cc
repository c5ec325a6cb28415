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

struct DemoCommandOptions {
  DemoOptions demo;
};

void RunDemoCommand(const DemoCommandOptions& o) {
  const RigConfig config = LoadConfigOption();
  const DemoReport report = RunDemo(config, o.demo);
  std::cout << report.ToText();
}

struct RunCommandOptions {
  std::string trial_dir;
  RunTrialOptions run;
  bool no_images = false;
};

void RunRunCommand(RunCommandOptions o) {
  const RigConfig config = LoadConfigOption();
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
  std::string model_path;
  bool list = false;
  DatasetBatchOptions dataset;
};

std::filesystem::path SelfExecutable() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw InternalError("cannot find the mvtrack executable (/proc/self/exe)");
  return exe;
}

void RunBatchCommand(BatchCommandOptions o) {
  if (o.list) {
    for (const auto& t : SelectDatasetTrials(o.data_root, o.dataset.sessions, o.dataset.trials))
      std::cout << t.prefix << "\t" << t.dir.string() << "\n";
    return;
  }
  o.dataset.batch.config_path = ConfigOptionPath();
  if (!o.model_path.empty()) o.dataset.batch.extra_run_args = {"--model", o.model_path};
  const DatasetBatchReport report = RunDatasetBatch(o.data_root, o.dataset, SelfExecutable());
  std::cout << FormatBatchSummary(report.rows) << "wrote " << report.summary_csv.string() << "\n      "
            << report.summary_plot.string() << "\n";
  // --summary-only reports the folders as they are; incomplete trials are in it.
  if (!o.dataset.summary_only && report.failed > 0)
    throw DataError(fmt::format("{} of {} trials failed (see the summary)", report.failed, report.rows.size()));
}

}  // namespace

void SetupPipelineCommands(CLI::App& app) {
  {
    auto o = std::make_shared<DemoCommandOptions>();
    CLI::App* cmd = app.add_subcommand("demo", "The whole pipeline on a simulated TSD trial with ground truth");
    AddConfigOption(cmd);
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
    AddConfigOption(cmd);
    cmd->add_flag("--force", o->run.force, "Rerun every stage");
    cmd->add_option("--from", o->run.from_stage, "Rerun this stage and the ones after it (detect, calibrate, calibrate-mount, track, plot, evaluate)");
    cmd->add_option("--model", o->run.model_path, "YOLO ONNX model for the detect stage");
    cmd->add_option("--names", o->run.names_path, "Class names for the model");
    cmd->add_flag("--no-images", o->no_images, "No calibration pictures");
    cmd->callback([o] { RunRunCommand(*o); });
  }
  {
    auto o = std::make_shared<BatchCommandOptions>();
    CLI::App* cmd = app.add_subcommand("batch", "Run every trial of a dataset (<root>/<session>/<trial>/) in parallel");
    cmd->add_option("data-root", o->data_root, "Dataset folder")->required();
    cmd->add_option("--sessions", o->dataset.sessions, "Sessions to run, e.g. 1-5,8 (default: all)");
    cmd->add_option("--trials", o->dataset.trials, "Trials to run, e.g. 1-3 (default: all)");
    cmd->add_option("--jobs,-j", o->dataset.batch.jobs, "Trials run at the same time")->capture_default_str();
    AddConfigOption(cmd);
    cmd->add_option("--model", o->model_path, "YOLO ONNX model for the detect stage");
    cmd->add_flag("--force", o->dataset.batch.force, "Rerun every stage of every trial");
    cmd->add_option("--summary", o->dataset.summary_path, "Summary CSV (default: <data-root>/mvtrack_batch_summary.csv)");
    cmd->add_flag("--list", o->list, "Only print the selected trials (prefix, tab, folder), one a line");
    cmd->add_flag("--summary-only", o->dataset.summary_only,
                  "Run nothing: summarise the trial folders as they are (e.g. after the Snakemake workflow)");
    cmd->callback([o] { RunBatchCommand(*o); });
  }
}

}  // namespace mvtrack
