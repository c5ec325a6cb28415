#include "mvtrack/pipeline/batch_summary.h"

#include <set>

#include "mvtrack/io/trial.h"
#include "mvtrack/io/yaml_util.h"
#include "mvtrack/pipeline/run_trial.h"
#include "mvtrack/pipeline/stage_stamp.h"
#include "mvtrack/pipeline/trial_stages.h"
#include "mvtrack/plotting/dataset_plot.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/file_util.h"
#include "mvtrack/util/logging.h"

namespace mvtrack {

namespace {

// A number of a stage summary; empty when absent or unparsable (a summary from another
// version of mvtrack: leave the cell empty rather than fail the whole table).
template <typename T>
std::optional<T> Number(const StageSummary& summary, const std::string& key) {
  const auto it = summary.find(key);
  if (it == summary.end()) return std::nullopt;
  try {
    if constexpr (std::is_same_v<T, int>) return std::stoi(it->second);
    else return std::stod(it->second);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

template <typename T>
std::optional<T> SummaryValue(const RunTrialReport& report, const std::string& stage, const std::string& key) {
  const StageOutcome* s = report.Find(stage);
  if (!s) return std::nullopt;
  return Number<T>(s->summary, key);
}

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// The first output the folder's inputs call for that is missing; empty when complete.
std::string FirstMissingOutput(const TrialFiles& t) {
  const auto name = [](const std::filesystem::path& p) { return p.filename().string(); };
  if (!t.camera_poses)
    return t.annotations ? "missing " + name(t.CameraPosesPath()) : "no camera poses and no image annotations";
  for (const auto& [camera, video] : t.videos)
    if (!t.detections.count(camera)) return "missing " + name(t.DetectionsPath(camera));
  if (t.detections.empty()) return "no detections";
  if (!t.trajectories) return "missing " + name(t.TrajectoriesPath());
  if (t.ground_truth && !std::filesystem::exists(TrialOutputPath(t, "evaluation.json")))
    return "missing " + name(TrialOutputPath(t, "evaluation.json"));
  return "";
}

void ReadEvaluationJson(const std::filesystem::path& path, BatchSummaryRow* row) {
  if (!std::filesystem::exists(path)) return;
  // JSON is YAML; the report's numbers sit under "overall".
  const YAML::Node overall = LoadYamlDocument(ReadFileToString(path), path.string())["overall"];
  const auto value = [&overall](const char* key) -> std::optional<double> {
    double v = 0.0;
    if (!overall || !overall[key] || !YAML::convert<double>::decode(overall[key], v)) return std::nullopt;
    return v;  // null (an undefined metric) leaves the cell empty
  };
  row->mota = value("mota");
  row->idf1 = value("idf1");
  row->within_95_share = value("within_95_share");
}

template <typename T>
std::string Cell(const std::optional<T>& v) {
  if (!v) return "";
  if constexpr (std::is_same_v<T, double>) return fmt::format("{:.4f}", *v);
  else return std::to_string(*v);
}

}  // namespace

void ReadSequenceColumns(const StageSummary& track, BatchSummaryRow* row) {
  for (const auto& [k, v] : track) {
    if (!k.starts_with("detected:")) continue;
    const std::optional<double> p = Number<double>(track, k);
    if (p && (!row->detection_probability_min || *p < *row->detection_probability_min)) {
      row->detection_probability_min = p;
      row->camera_detecting_least = k.substr(9);
    }
  }
  row->speed_p95_m_per_s = Number<double>(track, "speed_p95_m_per_s");
  row->accelerations_m_per_s2 = Number<double>(track, "accelerations_m_per_s2");
  row->persistent_error_px = Number<double>(track, "persistent_error_px");
}

std::vector<BatchSummaryRow> SummarizeBatch(const std::vector<BatchTrialResult>& results) {
  std::vector<BatchSummaryRow> rows;
  for (const BatchTrialResult& r : results) {
    BatchSummaryRow row;
    row.prefix = r.trial.prefix;
    row.dir = r.trial.dir;
    row.status = r.ok ? "ok" : "failed";
    row.error = r.error;
    row.seconds = r.seconds;
    if (const auto summary = ReadRunSummary(r.trial.dir)) {
      row.cameras_used = SummaryValue<int>(*summary, "track", "cameras");
      if (!row.cameras_used) row.cameras_used = SummaryValue<int>(*summary, "calibrate", "cameras");
      row.calibration_rms_px = SummaryValue<double>(*summary, "calibrate", "rms_px");
      row.frames = SummaryValue<int>(*summary, "track", "frames");
      row.tracklets = SummaryValue<int>(*summary, "track", "tracklets");
      row.mota = SummaryValue<double>(*summary, "evaluate", "mota");
      row.idf1 = SummaryValue<double>(*summary, "evaluate", "idf1");
      row.within_95_share = SummaryValue<double>(*summary, "evaluate", "within_95_share");
      if (const StageOutcome* t = summary->Find("track")) {
        for (const auto& [k, v] : t->summary)
          if (k.starts_with("class:")) row.tracklets_per_class[k.substr(6)] = std::stoi(v);
        ReadSequenceColumns(t->summary, &row);
      }
    }
    rows.push_back(row);
  }
  return rows;
}

std::vector<BatchSummaryRow> SummarizeTrialFolders(const std::vector<DatasetTrial>& trials) {
  std::vector<BatchSummaryRow> rows;
  for (const DatasetTrial& d : trials) {
    BatchSummaryRow row;
    row.prefix = d.prefix;
    row.dir = d.dir;
    const TrialFiles t = DiscoverTrial(d.dir);
    row.error = FirstMissingOutput(t);
    row.status = row.error.empty() ? "ok" : "incomplete";
    for (const std::string& stage : PipelineStageNames())
      row.seconds += Number<double>(ReadStageSummary(d.dir, stage), "seconds").value_or(0.0);
    const StageSummary calibrate = ReadStageSummary(d.dir, "calibrate");
    const StageSummary track = ReadStageSummary(d.dir, "track");
    row.cameras_used = Number<int>(track, "cameras");
    if (!row.cameras_used) row.cameras_used = Number<int>(calibrate, "cameras");
    row.calibration_rms_px = Number<double>(calibrate, "rms_px");
    row.frames = Number<int>(track, "frames");
    row.tracklets = Number<int>(track, "tracklets");
    for (const auto& [k, v] : track)
      if (k.starts_with("class:")) row.tracklets_per_class[k.substr(6)] = Number<int>(track, k).value_or(0);
    ReadSequenceColumns(track, &row);
    ReadEvaluationJson(TrialOutputPath(t, "evaluation.json"), &row);
    rows.push_back(row);
  }
  return rows;
}

void WriteBatchSummaryCsv(std::ostream& out, const std::vector<BatchSummaryRow>& rows) {
  std::set<std::string> classes;
  for (const auto& r : rows)
    for (const auto& [c, n] : r.tracklets_per_class) classes.insert(c);
  out << "prefix,status,seconds,cameras_used,calibration_rms_px,frames,tracklets,mota,idf1,"
         "detection_probability_min,camera_detecting_least,speed_p95_m_per_s,accelerations_m_per_s2,"
         "persistent_error_px,within_95_share,error,dir";
  for (const auto& c : classes) out << "," << CsvField("tracklets:" + c);
  out << "\n";
  for (const auto& r : rows) {
    out << r.prefix << "," << r.status << "," << fmt::format("{:.3f}", r.seconds) << "," << Cell(r.cameras_used)
        << "," << Cell(r.calibration_rms_px) << "," << Cell(r.frames) << "," << Cell(r.tracklets) << ","
        << Cell(r.mota) << "," << Cell(r.idf1) << "," << Cell(r.detection_probability_min) << ","
        << CsvField(r.camera_detecting_least) << "," << Cell(r.speed_p95_m_per_s) << ","
        << Cell(r.accelerations_m_per_s2) << "," << Cell(r.persistent_error_px) << "," << Cell(r.within_95_share)
        << "," << CsvField(r.error) << "," << CsvField(r.dir.string());
    for (const auto& c : classes) {
      const auto it = r.tracklets_per_class.find(c);
      out << "," << (it == r.tracklets_per_class.end() ? 0 : it->second);
    }
    out << "\n";
  }
}

void WriteBatchSummaryCsv(const std::filesystem::path& path, const std::vector<BatchSummaryRow>& rows) {
  WriteFileAtomically(path, [&](std::ostream& out) { WriteBatchSummaryCsv(out, rows); });
}

std::string FormatBatchSummary(const std::vector<BatchSummaryRow>& rows) {
  std::string out = fmt::format("{:<9} {:<10} {:>8} {:>4} {:>8} {:>6} {:>9} {:>6}  {}\n", "trial", "status", "time[s]",
                                "cams", "rms[px]", "frames", "tracklets", "MOTA", "error");
  int ok = 0;
  for (const auto& r : rows) {
    ok += r.status == "ok" ? 1 : 0;
    out += fmt::format("{:<9} {:<10} {:>8.1f} {:>4} {:>8} {:>6} {:>9} {:>6}  {}\n", r.prefix, r.status, r.seconds,
                       Cell(r.cameras_used), r.calibration_rms_px ? fmt::format("{:.2f}", *r.calibration_rms_px) : "",
                       Cell(r.frames), Cell(r.tracklets), r.mota ? fmt::format("{:.3f}", *r.mota) : "", r.error);
  }
  out += fmt::format("{} of {} trials ok\n", ok, rows.size());
  return out;
}

void PlotBatchSummary(const std::vector<BatchSummaryRow>& rows, const std::filesystem::path& out_png_or_svg) {
  std::vector<DatasetTrialBar> bars;
  for (const auto& r : rows) {
    DatasetTrialBar b;
    b.label = r.prefix;
    b.ok = r.status == "ok";
    b.calibration_rms_px = r.calibration_rms_px.value_or(0.0);
    b.tracklets = r.tracklets.value_or(0);
    b.seconds = r.seconds;
    bars.push_back(b);
  }
  PlotDatasetSummary(bars, "mvtrack batch", out_png_or_svg);
}

DatasetBatchReport RunDatasetBatch(const std::filesystem::path& root, const DatasetBatchOptions& options,
                                   const std::filesystem::path& mvtrack_exe) {
  const auto trials = SelectDatasetTrials(root, options.sessions, options.trials);
  DatasetBatchReport report;
  if (options.summary_only) {
    report.rows = SummarizeTrialFolders(trials);
  } else {
    MVTRACK_LOG_INFO("batch: {} trials, {} jobs", trials.size(), options.batch.jobs);
    report.rows = SummarizeBatch(RunBatch(trials, options.batch, mvtrack_exe));
  }
  report.summary_csv = options.summary_path.empty() ? root / "mvtrack_batch_summary.csv" : options.summary_path;
  report.summary_plot = std::filesystem::path(report.summary_csv).replace_extension(".png");
  WriteBatchSummaryCsv(report.summary_csv, report.rows);
  PlotBatchSummary(report.rows, report.summary_plot);
  for (const auto& r : report.rows) report.failed += r.status == "ok" ? 0 : 1;
  return report;
}

}  // namespace mvtrack
