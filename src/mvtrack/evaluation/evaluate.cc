#include "mvtrack/evaluation/evaluate.h"

#include <set>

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
                                        options.final_position_radius_m);
  return set;
}

EvaluationReport EvaluateTrajectories(const std::vector<GroundTruthRow>& truth,
                                      const std::vector<Tracklet>& tracklets, const ClassMergeFunction& merge,
                                      double fps, const EvaluationOptions& options) {
  options.Check();
  if (truth.empty()) throw DataError("ground truth is empty: nothing to evaluate against");
  EvaluationReport report;
  report.options = options;
  report.fps = fps;
  const EvalSequence sequence = BuildEvalSequence(truth, tracklets, merge, fps);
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
