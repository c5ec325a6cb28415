// `mvtrack run` over a small simulated trial: stages that are up to date are skipped (and keep
// reporting their numbers), a changed option reruns its stage and the ones after it, a failing
// stage leaves what the earlier stages wrote intact, and the batch summary of a mixed dataset
// reports each trial as it is.

#include "mvtrack/pipeline/run_trial.h"

#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "mvtrack/pipeline/batch_summary.h"
#include "mvtrack/pipeline/trial_commands.h"
#include "mvtrack/pipeline/trial_stages.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/file_util.h"

namespace mvtrack {
namespace {

namespace fs = std::filesystem;

// One folder per test: ctest runs the tests of this file as parallel processes.
fs::path TestFolder() {
  const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path root =
      fs::temp_directory_path() / fmt::format("mvtrack_run_trial_test_{}_{}", test->test_suite_name(), test->name());
  fs::remove_all(root);
  fs::create_directories(root);
  return root;
}

// A 3-second simulated trial with 4 objects (annotations, detections, ground truth), as found.
TrialFiles SimulateSmallTrial(const RigConfig& config, const fs::path& dir, int session = 900) {
  SimulationOptions options = ReadSimulationOptions(config);
  options.duration_s = 3.0;
  options.num_objects = 4;
  options.seed = 7;
  return DiscoverTrial(SimulateTrialFolder(config, dir, options, {session, 1, false}).layout.dir);
}

RunTrialOptions NoImages() {
  RunTrialOptions options;
  options.calibration_images = false;
  return options;
}

StageStatus Status(const RunTrialReport& report, const std::string& stage) {
  const StageOutcome* s = report.Find(stage);
  EXPECT_NE(s, nullptr) << stage;
  return s ? s->status : StageStatus::kFailed;
}

// The built-in config with one stage section replaced.
RigConfig WithSection(const std::string& section, const std::string& yaml) {
  RigConfig config = BuiltinTsdConfig();
  config.sections[section] = YAML::Load(yaml);
  return config;
}

// A rig with a head camera (tsd-pov): the mount is calibrated between the stationary poses and
// the tracking, the track stage uses it, and a second run finds both up to date; without a
// moving camera the stage does not apply.
TEST(RunTrial, CalibratesAMovingCamerasMountBeforeTracking) {
  const RigConfig config = LoadRigConfigOrDefault(fs::path("tsd-pov"));
  SimulationOptions options = ReadSimulationOptions(config);
  options.duration_s = 30.0;
  options.seed = 2;
  const TrialFiles trial =
      DiscoverTrial(SimulateTrialFolder(config, TestFolder() / "s900t01", options, {900, 1, false}).layout.dir);
  const RunTrialReport first = RunTrial(config, trial.dir, NoImages());
  ASSERT_TRUE(first.ok) << first.ToText();
  for (const char* stage : {"calibrate", "calibrate-mount", "track"}) EXPECT_EQ(Status(first, stage), StageStatus::kRan);
  EXPECT_TRUE(fs::exists(trial.MountPath("pov")));
  EXPECT_TRUE(fs::exists(trial.CameraPathCsvPath("pov")));
  const RunTrialReport second = RunTrial(config, trial.dir, NoImages());
  for (const char* stage : {"calibrate-mount", "track"}) EXPECT_EQ(Status(second, stage), StageStatus::kUpToDate);

  const TrialFiles plain = SimulateSmallTrial(BuiltinTsdConfig(), TestFolder() / "s901t01", 901);
  const RunTrialReport without = RunTrial(BuiltinTsdConfig(), plain.dir, NoImages());
  ASSERT_TRUE(without.ok) << without.ToText();
  EXPECT_EQ(Status(without, "calibrate-mount"), StageStatus::kNotApplicable);
  EXPECT_EQ(without.Find("calibrate-mount")->note, "no moving camera");
}

TEST(RunTrial, SkipsUpToDateStagesAndRerunsFromAChangedOption) {
  const RigConfig config = BuiltinTsdConfig();
  const TrialFiles trial = SimulateSmallTrial(config, TestFolder() / "s900t01");
  const RunTrialReport first = RunTrial(config, trial.dir, NoImages());
  ASSERT_TRUE(first.ok) << first.ToText();
  EXPECT_EQ(Status(first, "detect"), StageStatus::kNotApplicable);  // no videos
  for (const char* stage : {"calibrate", "track", "plot", "evaluate"}) EXPECT_EQ(Status(first, stage), StageStatus::kRan);
  const std::string poses = ReadFileToString(trial.CameraPosesPath());
  const auto trajectories_time = fs::last_write_time(trial.TrajectoriesPath());

  const RunTrialReport second = RunTrial(config, trial.dir, NoImages());
  ASSERT_TRUE(second.ok) << second.ToText();
  for (const char* stage : {"calibrate", "track", "plot", "evaluate"}) {
    EXPECT_EQ(Status(second, stage), StageStatus::kUpToDate) << stage;
    // An up-to-date stage still reports the numbers it recorded when it ran.
    EXPECT_EQ(second.Find(stage)->summary, first.Find(stage)->summary) << stage;
  }
  EXPECT_EQ(fs::last_write_time(trial.TrajectoriesPath()), trajectories_time);
  EXPECT_GT(std::stoi(second.Find("track")->summary.at("tracklets")), 0);
  // ... and what the sequence showed: each camera's share of detected track-frames; no
  // accelerations for the tableware model (this 3-second trial's objects do not move).
  const StageSummary& track = second.Find("track")->summary;
  int cameras_detecting = 0;
  for (const auto& [key, value] : track) {
    if (!key.starts_with("detected:")) continue;
    ++cameras_detecting;
    EXPECT_GT(std::stod(value), 0.2) << key;
    EXPECT_LE(std::stod(value), 1.0) << key;
  }
  EXPECT_GE(cameras_detecting, 2);
  EXPECT_EQ(track.count("accelerations_m_per_s2"), 0u);

  // A plotting option changes: the plots and the stages after them rerun, the earlier ones
  // stay up to date.
  const RigConfig wider = WithSection("plotting", "{width_px: 1400}");
  const RunTrialReport third = RunTrial(wider, trial.dir, NoImages());
  ASSERT_TRUE(third.ok) << third.ToText();
  EXPECT_EQ(Status(third, "calibrate"), StageStatus::kUpToDate);
  EXPECT_EQ(Status(third, "track"), StageStatus::kUpToDate);
  for (const char* stage : {"plot", "evaluate"}) EXPECT_EQ(Status(third, stage), StageStatus::kRan) << stage;
  EXPECT_EQ(ReadFileToString(trial.CameraPosesPath()), poses);
  EXPECT_EQ(fs::last_write_time(trial.TrajectoriesPath()), trajectories_time);

  // --from reruns that stage and the later ones only.
  RunTrialOptions from_track = NoImages();
  from_track.from_stage = "track";
  const RunTrialReport fourth = RunTrial(wider, trial.dir, from_track);
  EXPECT_EQ(Status(fourth, "calibrate"), StageStatus::kUpToDate);
  for (const char* stage : {"track", "plot", "evaluate"}) EXPECT_EQ(Status(fourth, stage), StageStatus::kRan) << stage;
}

TEST(RunTrial, AFailingStageLeavesEarlierOutputsIntact) {
  const RigConfig config = BuiltinTsdConfig();
  const TrialFiles trial = SimulateSmallTrial(config, TestFolder() / "s900t01");
  ASSERT_TRUE(RunTrial(config, trial.dir, NoImages()).ok);
  const std::string poses = ReadFileToString(trial.CameraPosesPath());
  const std::string trajectories = ReadFileToString(trial.TrajectoriesPath());
  const std::string evaluation = ReadFileToString(TrialOutputPath(trial, "evaluation.json"));

  // One camera's detections become unreadable: tracking fails, the stages after it do not run.
  const fs::path broken = trial.detections.begin()->second;
  std::ofstream(broken) << "'0': 5\n";  // a frame's detections must be a list
  const RunTrialReport report = RunTrial(config, trial.dir, NoImages());
  EXPECT_FALSE(report.ok);
  EXPECT_EQ(Status(report, "calibrate"), StageStatus::kUpToDate);
  EXPECT_EQ(Status(report, "track"), StageStatus::kFailed);
  EXPECT_NE(report.Find("track")->note.find(broken.filename().string()), std::string::npos) << report.Find("track")->note;
  EXPECT_EQ(Status(report, "plot"), StageStatus::kNotApplicable);
  EXPECT_EQ(report.Find("plot")->note, "not run: an earlier stage failed");
  EXPECT_EQ(ReadFileToString(trial.CameraPosesPath()), poses);
  EXPECT_EQ(ReadFileToString(trial.TrajectoriesPath()), trajectories);
  EXPECT_EQ(ReadFileToString(TrialOutputPath(trial, "evaluation.json")), evaluation);
  // The run summary says so, for batch summaries.
  const std::optional<RunTrialReport> summary = ReadRunSummary(trial.dir);
  ASSERT_TRUE(summary.has_value());
  EXPECT_FALSE(summary->ok);
  EXPECT_EQ(summary->Find("track")->status, StageStatus::kFailed);
}

TEST(DatasetBatch, SummaryOfAMixedDataset) {
  const RigConfig config = BuiltinTsdConfig();
  const fs::path root = TestFolder();
  // s901t01: processed completely; s902t01: simulated, never run; s903t01: tracking failed.
  const TrialFiles done = SimulateSmallTrial(config, root / "s901" / "t01", 901);
  const RunTrialReport done_report = RunTrial(config, done.dir, NoImages());
  ASSERT_TRUE(done_report.ok) << done_report.ToText();
  SimulateSmallTrial(config, root / "s902" / "t01", 902);
  const TrialFiles failed = SimulateSmallTrial(config, root / "s903" / "t01", 903);
  std::ofstream(failed.detections.begin()->second) << "'0': 5\n";
  EXPECT_FALSE(RunTrial(config, failed.dir, NoImages()).ok);

  DatasetBatchOptions options;
  options.summary_only = true;
  const DatasetBatchReport report = RunDatasetBatch(root, options, "/nonexistent/mvtrack");
  ASSERT_EQ(report.rows.size(), 3u);
  EXPECT_EQ(report.rows[0].prefix, "s901t01");
  EXPECT_EQ(report.rows[0].status, "ok") << report.rows[0].error;
  EXPECT_EQ(report.rows[0].tracklets, std::stoi(done_report.Find("track")->summary.at("tracklets")));
  EXPECT_EQ(report.rows[0].cameras_used, 6);
  ASSERT_TRUE(report.rows[0].mota.has_value());
  EXPECT_NEAR(*report.rows[0].mota, std::stod(done_report.Find("evaluate")->summary.at("mota")), 5e-5);
  EXPECT_EQ(report.rows[1].status, "incomplete");
  EXPECT_EQ(report.rows[1].error, "missing s902t01.mocap.objecttracking.cameraposes.yaml");
  EXPECT_EQ(report.rows[2].status, "incomplete");
  EXPECT_EQ(report.rows[2].error, "missing s903t01.mocap.objecttracking.3dtrajetories.yaml");
  EXPECT_EQ(report.failed, 2);
  // The CSV has a row per trial and the plot is written beside it.
  std::istringstream csv(ReadFileToString(report.summary_csv));
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("prefix,status,", 0), 0u) << header;
  std::vector<std::string> statuses;
  while (std::getline(csv, line)) statuses.push_back(line.substr(0, line.find(',', 8)));
  EXPECT_EQ(statuses, (std::vector<std::string>{"s901t01,ok", "s902t01,incomplete", "s903t01,incomplete"}));
  EXPECT_TRUE(fs::exists(report.summary_plot));
  EXPECT_THROW(RunDatasetBatch(root / "s902" / "t01" / "nothing", options, "/nonexistent/mvtrack"), FileError);
}

}  // namespace
}  // namespace mvtrack
