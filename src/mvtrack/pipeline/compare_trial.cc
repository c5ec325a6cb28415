#include "mvtrack/pipeline/compare_trial.h"

#include <functional>
#include <future>

#include <fmt/format.h>

#include "mvtrack/io/trajectories.h"
#include "mvtrack/io/trial.h"
#include "mvtrack/plotting/reference_compare_plot.h"
#include "mvtrack/simulation/mocap_reference.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/file_util.h"
#include "mvtrack/util/logging.h"

namespace mvtrack {

namespace fs = std::filesystem;

fs::path CompareOutputPath(const fs::path& trial_dir, const std::string& prefix, const std::string& suffix) {
  return trial_dir / (prefix + ".mocap.objecttracking.compare" + suffix);
}

CompareTrialResult CompareTrial(const RigConfig& config, const CompareTrialRequest& request) {
  const TrialFiles trial = DiscoverTrial(request.trial_dir);
  CompareOptions options = config.Read<CompareOptions>();
  fs::path reference = request.reference.empty() ? trial.MocapReferencePath() : request.reference;
  if (!fs::exists(reference))
    throw FileError(fmt::format("{}: no reference file{}; give one with --reference", reference.string(),
                                request.reference.empty() ? " (the trial's default name)" : ""));
  fs::path tracks = request.tracks;
  if (tracks.empty()) {
    if (fs::exists(trial.TrajectoriesCsvPath())) tracks = trial.TrajectoriesCsvPath();
    else if (trial.trajectories) tracks = *trial.trajectories;
    else
      throw FileError(fmt::format("{}: no trajectories ({} or .yaml); run `mvtrack track` first", trial.dir.string(),
                                  trial.TrajectoriesCsvPath().filename().string()));
  }
  CompareRequest compare = request.compare;
  compare.fps = config.scene.fps;
  // The two files are read on two threads (they are the larger part of the time).
  auto ref_future = std::async(std::launch::async,
                               [&] { return ReadReferenceTrajectories(reference, options.reference, compare.fps); });
  const std::vector<Tracklet> tracklets = ReadTrajectories(tracks);
  const ReferenceTrajectories ref = ref_future.get();
  MVTRACK_LOG_INFO("compare: {} bodies of {} against {} tracklets of {}", ref.bodies.size(), reference.string(),
                   tracklets.size(), tracks.string());
  CompareTrialResult result;
  result.report = CompareWithReference(ref, tracklets, compare, options);
  const CompareReport& report = result.report;
  auto write = [&](const std::string& suffix, const std::function<void(std::ostream&)>& f) {
    const fs::path path = CompareOutputPath(trial.dir, trial.prefix, suffix);
    WriteFileAtomically(path, f);
    result.written.push_back(path);
  };
  write(".txt", [&](std::ostream& out) { out << report.ToText(); });
  write(".csv", [&](std::ostream& out) { report.WriteCsv(out); });
  write(".samples.csv", [&](std::ostream& out) { report.WriteSamplesCsv(out); });
  write(".yaml", [&](std::ostream& out) { report.WriteYaml(out); });
  if (request.plots) {
    PlotOptions plot;
    config.ReadSection("plotting", &plot);
    plot.trial_name = trial.prefix;
    for (const char* ext : {".png", ".svg"}) {
      const fs::path path = CompareOutputPath(trial.dir, trial.prefix, ext);
      PlotReferenceComparison(report, config.scene, plot, path);
      result.written.push_back(path);
    }
  }
  return result;
}

}  // namespace mvtrack
