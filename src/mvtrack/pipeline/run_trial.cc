#include "mvtrack/pipeline/run_trial.h"

#include <algorithm>
#include <fstream>
#include <functional>
#include <sstream>

#include "mvtrack/pipeline/moving_cameras.h"
#include "mvtrack/pipeline/mount_stage.h"
#include "mvtrack/pipeline/stage_stamp.h"
#include "mvtrack/pipeline/trial_stages.h"
#include "mvtrack/pipeline/trial_detection.h"
#include "mvtrack/io/yaml_util.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/file_util.h"
#include "mvtrack/util/logging.h"
#include "mvtrack/util/timer.h"

namespace mvtrack {

namespace fs = std::filesystem;

void RunTrialOptions::Check() const {
  if (!from_stage.empty()) {
    const auto& names = PipelineStageNames();
    MVTRACK_CHECK_OPTION(std::find(names.begin(), names.end(), from_stage) != names.end(),
                         "--from: unknown stage '{}' (stages: detect, calibrate, calibrate-mount, track, plot, evaluate)", from_stage);
  }
}

const char* StageStatusName(StageStatus status) {
  switch (status) {
    case StageStatus::kRan: return "ran";
    case StageStatus::kUpToDate: return "up to date";
    case StageStatus::kNotApplicable: return "skipped";
    case StageStatus::kFailed: return "FAILED";
  }
  return "?";
}

const std::vector<std::string>& PipelineStageNames() {
  static const std::vector<std::string> kNames = {"detect", "calibrate", "calibrate-mount", "track", "plot",
                                                  "evaluate"};
  return kNames;
}

const StageOutcome* RunTrialReport::Find(const std::string& stage) const {
  for (const auto& s : stages)
    if (s.stage == stage) return &s;
  return nullptr;
}

std::string RunTrialReport::ToText() const {
  std::string out = fmt::format("{} ({})\n", prefix, dir.string());
  for (const auto& s : stages) {
    out += fmt::format("  {:<15} {:<11} {:>7.2f} s  {}\n", s.stage, StageStatusName(s.status), s.seconds, s.note);
  }
  return out;
}

namespace {

// What one stage is: when it applies, what it reads and writes, and how to run it.
struct StageSpec {
  std::string name;
  std::function<std::string(const TrialFiles&)> not_applicable;  // reason, or "" when it applies
  std::function<std::vector<fs::path>(const TrialFiles&)> inputs;
  std::function<std::vector<fs::path>(const TrialFiles&)> outputs;
  std::string options_text;
  // Runs the stage; the stage function records its summary (stage_stamp.h).
  std::function<void(const TrialFiles&)> run;
};

template <SectionOptions Options>
std::string OptionsText(const RigConfig& config) {
  const Options options = config.Read<Options>();
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  WriteOptions(e, options);
  return e.c_str();
}

std::string ScenesText(const RigConfig& config) {
  std::ostringstream ss;
  RigConfig copy = config;
  copy.sections.clear();
  WriteRigConfig(ss, copy);
  return ss.str();
}

std::vector<fs::path> DetectionPaths(const TrialFiles& t) {
  std::vector<fs::path> out;
  for (const auto& [camera, path] : t.detections) out.push_back(path);
  return out;
}

std::vector<StageSpec> BuildStages(const RigConfig& config, const RunTrialOptions& options) {
  const std::string scene = ScenesText(config);
  std::vector<StageSpec> stages;
  stages.push_back(
      {"detect",
       [&options](const TrialFiles& t) -> std::string {
         if (t.videos.empty()) return "no videos";
         if (options.model_path.empty()) return t.detections.empty() ? "no model given (--model)" : "detections present";
         return "";
       },
       [&options](const TrialFiles& t) {
         std::vector<fs::path> in = {options.model_path};
         for (const auto& [camera, path] : t.videos) in.push_back(path);
         return in;
       },
       [](const TrialFiles& t) {
         std::vector<fs::path> out;
         for (const auto& [camera, path] : t.videos) out.push_back(t.DetectionsPath(camera));
         return out;
       },
       scene + OptionsText<DetectionOptions>(config) + options.names_path,
       [&config, &options](const TrialFiles& t) { DetectTrialFolder(config, t, options.model_path, options.names_path); }});
  stages.push_back(
      {"calibrate", [](const TrialFiles& t) -> std::string { return t.annotations ? "" : "no image annotations"; },
       [](const TrialFiles& t) { return std::vector<fs::path>{t.AnnotationsPath()}; },
       [](const TrialFiles& t) { return std::vector<fs::path>{t.CameraPosesPath()}; },
       scene + OptionsText<CalibrationOptions>(config),
       [&config, &options](const TrialFiles& t) {
         CalibrateTrialFolder(config, t, config.Read<CalibrationOptions>(), options.calibration_images);
       }});
  // Each moving camera's mount on its mocap body, from the stationary cameras' resting objects
  // (and any clicked PoV frames); the track stage takes the mount files as inputs.
  stages.push_back(
      {"calibrate-mount",
       [&config](const TrialFiles& t) -> std::string {
         if (std::none_of(config.scene.cameras.begin(), config.scene.cameras.end(),
                          [](const CameraConfig& c) { return c.moving.has_value(); }))
           return "no moving camera";
         if (!t.camera_poses) return "no camera poses";
         return t.detections.empty() ? "no detections" : "";
       },
       [&config](const TrialFiles& t) {
         std::vector<fs::path> in = DetectionPaths(t);
         in.push_back(t.CameraPosesPath());
         in.push_back(t.AnnotationsPath());
         for (const CameraConfig& c : config.scene.cameras)
           if (c.moving) in.push_back(MocapFileFor(t, *c.moving));
         return in;
       },
       [&config](const TrialFiles& t) {
         std::vector<fs::path> out;
         for (const CameraConfig& c : config.scene.cameras)
           if (c.moving) out.push_back(t.MountPath(c.name));
         return out;
       },
       scene + OptionsText<CalibrationOptions>(config) + OptionsText<TrackerOptions>(config),
       [&config](const TrialFiles& t) { CalibrateMountTrialFolder(config, t); }});
  stages.push_back(
      {"track",
       [](const TrialFiles& t) -> std::string {
         if (!t.camera_poses) return "no camera poses";
         return t.detections.empty() ? "no detections" : "";
       },
       [&config](const TrialFiles& t) {
         std::vector<fs::path> in = DetectionPaths(t);
         in.push_back(t.CameraPosesPath());
         // A moving camera is posed from the mocap and its mount: a new calibrate-mount retracks.
         for (const CameraConfig& c : config.scene.cameras)
           if (c.moving) {
             in.push_back(MocapFileFor(t, *c.moving));
             in.push_back(t.MountPath(c.name));
           }
         return in;
       },
       [](const TrialFiles& t) { return std::vector<fs::path>{t.TrajectoriesPath(), t.TrajectoriesCsvPath()}; },
       scene + OptionsText<TrackerOptions>(config),
       [&config](const TrialFiles& t) { TrackTrialFolder(config, t, config.Read<TrackerOptions>()); }});
  stages.push_back(
      {"plot", [](const TrialFiles& t) -> std::string { return t.trajectories ? "" : "no trajectories"; },
       [](const TrialFiles& t) {
         std::vector<fs::path> in = {t.TrajectoriesPath(), t.CameraPosesPath()};
         if (t.ground_truth) in.push_back(*t.ground_truth);
         return in;
       },
       [](const TrialFiles& t) { return std::vector<fs::path>{t.TrajectoriesPlotPath(), t.FinalPositionsPlotPath()}; },
       scene + OptionsText<PlotOptions>(config),
       [&config](const TrialFiles& t) { PlotTrialFolder(config, t, config.Read<PlotOptions>(), /*svg=*/false); }});
  stages.push_back(
      {"evaluate",
       [](const TrialFiles& t) -> std::string {
         if (!t.ground_truth) return "no ground truth";
         return t.trajectories ? "" : "no trajectories";
       },
       [](const TrialFiles& t) { return std::vector<fs::path>{t.GroundTruthPath(), t.TrajectoriesPath()}; },
       [](const TrialFiles& t) { return std::vector<fs::path>{TrialOutputPath(t, "evaluation.json")}; },
       scene + OptionsText<EvaluationOptions>(config),
       [&config](const TrialFiles& t) { EvaluateTrialFolder(config, t, config.Read<EvaluationOptions>()); }});
  return stages;
}

std::string SummaryNote(const std::map<std::string, std::string>& s) {
  std::string note;
  for (const char* key : {"detections", "skipped_frames", "cameras", "rms_px", "frames", "tracklets", "mota",
                          "idf1", "hota"}) {
    const auto it = s.find(key);
    if (it != s.end() && std::string(key) == "skipped_frames" && it->second == "0") continue;
    if (it != s.end()) note += fmt::format("{}{}={}", note.empty() ? "" : ", ", key, it->second);
  }
  return note;
}

}  // namespace

RunTrialReport RunTrial(const RigConfig& config, const fs::path& trial_dir, const RunTrialOptions& options) {
  options.Check();
  RunTrialReport report;
  report.dir = trial_dir;
  const std::vector<StageSpec> stages = BuildStages(config, options);
  bool forced = options.force;
  bool failed = false;
  for (const StageSpec& stage : stages) {
    // Rediscover: an earlier stage may have written this one's inputs.
    const TrialFiles trial = DiscoverTrial(trial_dir);
    report.prefix = trial.prefix;
    forced = forced || stage.name == options.from_stage;
    StageOutcome outcome;
    outcome.stage = stage.name;
    if (failed) {
      outcome.note = "not run: an earlier stage failed";
      report.stages.push_back(outcome);
      continue;
    }
    const std::string reason = stage.not_applicable(trial);
    if (!reason.empty()) {
      outcome.note = reason;
      report.stages.push_back(outcome);
      continue;
    }
    const std::string fingerprint = StageFingerprint(stage.name, stage.options_text, stage.inputs(trial));
    if (!forced && StageIsUpToDate(trial.dir, stage.name, fingerprint, stage.outputs(trial))) {
      outcome.status = StageStatus::kUpToDate;
      outcome.summary = ReadStageSummary(trial.dir, stage.name);
      outcome.note = SummaryNote(outcome.summary);
      report.stages.push_back(outcome);
      continue;
    }
    RemoveStageStamp(trial.dir, stage.name);
    Timer timer;
    try {
      stage.run(trial);
      outcome.status = StageStatus::kRan;
      outcome.summary = ReadStageSummary(trial.dir, stage.name);
      outcome.note = SummaryNote(outcome.summary);
      WriteStageStamp(trial.dir, stage.name, fingerprint);
      // Later stages read this one's outputs: they must rerun.
      forced = true;
    } catch (const InputError& e) {
      outcome.status = StageStatus::kFailed;
      outcome.note = e.what();
      failed = true;
      MVTRACK_LOG_ERROR("{}: {} failed: {}", trial.prefix, stage.name, e.what());
    }
    outcome.seconds = timer.ElapsedSeconds();
    report.stages.push_back(outcome);
  }
  report.ok = !failed;
  try {
    WriteRunSummary(report);
  } catch (const FileError& e) {
    if (!failed) throw;
    // The stage's error is the one to report (the CLI throws it); this one follows from it
    // in a read-only folder.
    MVTRACK_LOG_ERROR("{}: {}", report.prefix, e.what());
  }
  return report;
}

fs::path RunSummaryPath(const fs::path& trial_dir) { return trial_dir / ".mvtrack" / "run_summary.yaml"; }

void WriteRunSummary(const RunTrialReport& report) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  e << YAML::Key << "prefix" << YAML::Value << report.prefix;
  e << YAML::Key << "ok" << YAML::Value << report.ok;
  e << YAML::Key << "stages" << YAML::Value << YAML::BeginSeq;
  for (const auto& s : report.stages) {
    e << YAML::BeginMap << YAML::Key << "stage" << YAML::Value << s.stage;
    e << YAML::Key << "status" << YAML::Value << StageStatusName(s.status);
    e << YAML::Key << "seconds" << YAML::Value << s.seconds;
    e << YAML::Key << "note" << YAML::Value << s.note;
    e << YAML::Key << "summary" << YAML::Value << YAML::BeginMap;
    for (const auto& [k, v] : s.summary) e << YAML::Key << k << YAML::Value << v;
    e << YAML::EndMap << YAML::EndMap;
  }
  e << YAML::EndSeq << YAML::EndMap;
  WriteFileAtomically(RunSummaryPath(report.dir), [&](std::ostream& out) { out << e.c_str() << "\n"; });
}

std::optional<RunTrialReport> ReadRunSummary(const fs::path& trial_dir) {
  const fs::path path = RunSummaryPath(trial_dir);
  if (!fs::exists(path)) return std::nullopt;
  const YAML::Node node = LoadYamlDocument(ReadFileToString(path), path.string());
  if (!node.IsMap() || !node["stages"]) return std::nullopt;
  RunTrialReport r;
  r.dir = trial_dir;
  r.prefix = node["prefix"].Scalar();
  r.ok = node["ok"].as<bool>();
  for (const auto& s : node["stages"]) {
    StageOutcome o;
    o.stage = s["stage"].Scalar();
    const std::string status = s["status"].Scalar();
    for (StageStatus st : {StageStatus::kRan, StageStatus::kUpToDate, StageStatus::kNotApplicable, StageStatus::kFailed})
      if (status == StageStatusName(st)) o.status = st;
    o.seconds = s["seconds"].as<double>();
    o.note = s["note"].Scalar();
    for (const auto& kv : s["summary"]) o.summary[kv.first.Scalar()] = kv.second.Scalar();
    r.stages.push_back(o);
  }
  return r;
}

}  // namespace mvtrack
