#pragma once
// `mvtrack batch`: every trial of a dataset in the TSD layout (`<root>/<session>/<trial>/`),
// each run as its own `mvtrack run` process (`jobs` at a time), so one failing or crashing
// trial never stops the others. Re-running a batch resumes: `run` skips stages whose stamps
// are current.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace mvtrack {

// "1-5,8,10-12" → a membership test; empty selects everything. Throws OptionError.
class IndexRanges {
 public:
  IndexRanges() = default;
  explicit IndexRanges(const std::string& spec);
  bool Contains(int index) const;
  bool empty() const { return ranges_.empty(); }

 private:
  std::vector<std::pair<int, int>> ranges_;
};

struct DatasetTrial {
  std::filesystem::path dir;
  std::string prefix;  // sSSStTT
  int session = 0;
  int trial = 0;
};

// Trials under `root`: folders at depth 1 or 2 holding files with one `sSSStTT.` prefix, in
// (session, trial) order. Throws FileError when `root` is not a folder.
std::vector<DatasetTrial> FindDatasetTrials(const std::filesystem::path& root, const IndexRanges& sessions,
                                            const IndexRanges& trials);

// FindDatasetTrials with the selections as IndexRanges specs ("1-5,8"; empty: all). Throws
// DataError when nothing is selected.
std::vector<DatasetTrial> SelectDatasetTrials(const std::filesystem::path& root, const std::string& sessions,
                                              const std::string& trials);

struct BatchOptions {
  int jobs = 2;
  bool force = false;
  std::string config_path;                 // passed to each run (empty: built-in TSD)
  std::vector<std::string> extra_run_args;  // e.g. {"--model", "yolo.onnx"}
  void Check() const;
};

struct BatchTrialResult {
  DatasetTrial trial;
  bool ok = false;
  int exit_code = 0;
  double seconds = 0.0;
  std::string error;  // last error line of the trial's log when it failed
  std::filesystem::path log_path;
};

// Runs `mvtrack_exe run <trial> …` for every trial, `jobs` processes at a time, logging
// progress over trials. Each child's output goes to `<trial>/.mvtrack/run.log`.
std::vector<BatchTrialResult> RunBatch(const std::vector<DatasetTrial>& trials, const BatchOptions& options,
                                       const std::filesystem::path& mvtrack_exe);

}  // namespace mvtrack
