#include "mvtrack/evaluation/evaluate.h"

#include <set>

#include <fmt/ranges.h>

#include "mvtrack/util/error.h"
#include "mvtrack/util/logging.h"

namespace mvtrack {

void EvaluationOptions::Check() const {
  MVTRACK_CHECK_OPTION(match_threshold_m > 0.0, "evaluation.match_threshold_m must be > 0, got {}",
                       match_threshold_m);
  MVTRACK_CHECK_OPTION(moving_speed_threshold_mps >= 0.0,
                       "evaluation.moving_speed_threshold_mps must be >= 0, got {}", moving_speed_threshold_mps);
  MVTRACK_CHECK_OPTION(final_position_radius_m > 0.0, "evaluation.final_position_radius_m must be > 0, got {}",
                       final_position_radius_m);
  for (const std::string& c : classes) MVTRACK_CHECK_OPTION(!c.empty(), "evaluation.classes: an empty class name");
}

MetricSet ComputeMetricSet(const EvalSequence& sequence, const EvaluationOptions& options) {
  MetricSet set;
  set.class_name = "all";
  std::set<int> truth_ids, track_ids;
  for (const EvalFrame& f : sequence.frames) {
    for (const EvalItem& t : f.truth) truth_ids.insert(t.id);
    for (const EvalItem& h : f.tracks) track_ids.insert(h.id);
  }
  set.num_truth_objects = static_cast<int>(truth_ids.size());
  set.num_tracks = static_cast<int>(track_ids.size());
  set.num_truth_points = CountTruthPoints(sequence);
  set.num_track_points = CountTrackPoints(sequence);
  const ClearMotResult clear = ComputeClearMot(sequence, options.match_threshold_m);
  const IdentityResult identity = ComputeIdentity(sequence, options.match_threshold_m);
  set.clear = clear.metrics;
  set.identity = identity.metrics;
  set.hota = ComputeHota(sequence, options.match_threshold_m);
  set.positions = ComputePositionErrors(sequence, clear, identity, options.moving_speed_threshold_mps,
                                        options.final_position_radius_m, options.ground_plane);
  set.errors = ComputeErrorAnatomy(sequence, clear, options.match_threshold_m, options.moving_speed_threshold_mps);
  return set;
}

namespace {

bool Selected(const std::string& class_name, const ClassMergeFunction& merge, const EvaluationOptions& options) {
  if (options.classes.empty()) return true;
  const std::string merged = merge(class_name);
  for (const std::string& c : options.classes)
    if (merge(c) == merged) return true;
  return false;
}

// The truth rows of the evaluated classes, on the ground plane when asked.
std::vector<GroundTruthRow> SelectTruth(const std::vector<GroundTruthRow>& truth, const ClassMergeFunction& merge,
                                        const EvaluationOptions& options) {
  std::vector<GroundTruthRow> out;
  out.reserve(truth.size());
  for (const GroundTruthRow& r : truth) {
    if (!Selected(r.class_name, merge, options)) continue;
    out.push_back(r);
    if (options.ground_plane) out.back().position_in_world.z() = 0.0;
  }
  return out;
}

std::vector<Tracklet> SelectTracklets(const std::vector<Tracklet>& tracklets, const ClassMergeFunction& merge,
                                      const EvaluationOptions& options) {
  std::vector<Tracklet> out;
  out.reserve(tracklets.size());
  for (const Tracklet& t : tracklets) {
    if (!Selected(t.class_name, merge, options)) continue;
    out.push_back(t);
    if (options.ground_plane)
      for (TrajectoryPoint& p : out.back().points) p.position_in_world.z() = 0.0;
  }
  return out;
}

}  // namespace

EvaluationReport EvaluateTrajectories(const std::vector<GroundTruthRow>& truth,
                                      const std::vector<Tracklet>& tracklets, const ClassMergeFunction& merge,
                                      double fps, const EvaluationOptions& options) {
  options.Check();
  if (truth.empty()) throw DataError("ground truth is empty: nothing to evaluate against");
  EvaluationReport report;
  report.options = options;
  report.fps = fps;
  const std::vector<GroundTruthRow> selected_truth = SelectTruth(truth, merge, options);
  if (selected_truth.empty())
    throw DataError(fmt::format("ground truth has no object of the evaluated classes ({})",
                                fmt::join(options.classes, ", ")));
  const EvalSequence sequence =
      BuildEvalSequence(selected_truth, SelectTracklets(tracklets, merge, options), merge, fps);
  report.first_frame = sequence.frames.front().frame;
  report.last_frame = sequence.frames.back().frame;
  MVTRACK_LOG_DEBUG("evaluating frames {}..{}, {} classes, threshold {} m", report.first_frame, report.last_frame,
                    sequence.class_names.size(), options.match_threshold_m);
  report.overall = ComputeMetricSet(sequence, options);
  if (options.per_class) {
    for (size_t c = 0; c < sequence.class_names.size(); ++c) {
      MetricSet set = ComputeMetricSet(FilterClass(sequence, static_cast<int>(c)), options);
      set.class_name = sequence.class_names[c];
      report.per_class.push_back(std::move(set));
    }
  }
  return report;
}

EvaluationReport EvaluateTrajectories(const std::vector<GroundTruthRow>& truth,
                                      const std::vector<Tracklet>& tracklets, const SceneConfig& scene,
                                      const EvaluationOptions& options) {
  return EvaluateTrajectories(
      truth, tracklets, [&scene](const std::string& name) { return scene.MergedClassName(name); }, scene.fps,
      options);
}

}  // namespace mvtrack
