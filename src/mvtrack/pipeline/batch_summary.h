#pragma once
// The summary of a batch: one row per trial (cameras used, calibration RMS, frames,
// tracklets per class, time taken, status, error), as CSV for pandas, as a printed table and
// as a dataset-level plot.

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "mvtrack/pipeline/batch.h"
#include "mvtrack/pipeline/stage_stamp.h"

namespace mvtrack {

struct BatchSummaryRow {
  std::string prefix;
  std::filesystem::path dir;
  std::string status;  // "ok" or "failed"
  std::string error;
  double seconds = 0.0;
  std::optional<int> cameras_used;
  std::optional<double> calibration_rms_px;
  std::optional<int> frames;
  std::optional<int> tracklets;
  std::map<std::string, int> tracklets_per_class;
  std::optional<double> mota;
  std::optional<double> idf1;
  // What the sequence showed (the track stage's record): the camera that detected the tracks
  // it had in view least often and that share, the 95th percentile of moving tracks' speed,
  // the accelerations of the people model's tracks.
  std::optional<double> detection_probability_min;
  std::string camera_detecting_least;
  std::optional<double> speed_p95_m_per_s;
  std::optional<double> accelerations_m_per_s2;
  // The cameras' persistent pixel error (tracking.uncertainty), and with a truth the share of
  // it inside the trajectories' 95 % ellipsoids.
  std::optional<double> persistent_error_px;
  std::optional<double> within_95_share;
};

// The track stage's record of what the sequence showed, into `row`'s fields for it.
void ReadSequenceColumns(const StageSummary& track, BatchSummaryRow* row);

// Joins the batch results with each trial's `.mvtrack/run_summary.yaml`.
std::vector<BatchSummaryRow> SummarizeBatch(const std::vector<BatchTrialResult>& results);

// Rows from the trial folders alone, without running anything (`mvtrack batch --summary-only`,
// the Snakemake workflow's summary rule): the numbers each stage recorded
// (`.mvtrack/<stage>.summary.yaml`), MOTA/IDF1 from `*.evaluation.json`, seconds the sum of
// the recorded stage times. Status "ok" when every output the folder's inputs call for
// exists, else "incomplete" with the first missing one as the error.
std::vector<BatchSummaryRow> SummarizeTrialFolders(const std::vector<DatasetTrial>& trials);

// Columns: prefix,status,seconds,cameras_used,calibration_rms_px,frames,tracklets,mota,idf1,
// detection_probability_min,camera_detecting_least,speed_p95_m_per_s,accelerations_m_per_s2,
// error,dir, then one `tracklets:<class>` column per class seen in any trial.
void WriteBatchSummaryCsv(std::ostream& out, const std::vector<BatchSummaryRow>& rows);
void WriteBatchSummaryCsv(const std::filesystem::path& path, const std::vector<BatchSummaryRow>& rows);
std::string FormatBatchSummary(const std::vector<BatchSummaryRow>& rows);
// Per-trial bars of calibration RMS, tracklets and time, failed trials marked (PNG or SVG).
void PlotBatchSummary(const std::vector<BatchSummaryRow>& rows, const std::filesystem::path& out_png_or_svg);

// `mvtrack batch ROOT`: the selected trials run (or, with `summary_only`, only summarised as
// they are), the summary written as CSV and as a plot beside it.
struct DatasetBatchOptions {
  std::string sessions;                // IndexRanges spec, e.g. "1-5,8" (empty: all)
  std::string trials;
  std::filesystem::path summary_path;  // empty: <root>/mvtrack_batch_summary.csv
  bool summary_only = false;
  BatchOptions batch;
};
struct DatasetBatchReport {
  std::vector<BatchSummaryRow> rows;
  std::filesystem::path summary_csv;
  std::filesystem::path summary_plot;  // the CSV's path with .png
  int failed = 0;  // rows whose status is not "ok"
};
// Throws DataError when the selection finds no trial, OptionError for bad ranges or options.
DatasetBatchReport RunDatasetBatch(const std::filesystem::path& root, const DatasetBatchOptions& options,
                                   const std::filesystem::path& mvtrack_exe);

}  // namespace mvtrack
