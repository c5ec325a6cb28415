// The beam search over histories and the likelihood terms a history adds beyond its
// assignments' costs (beam_search.h).

#include "mvtrack/tracking/beam_search.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include <Eigen/Cholesky>

#include "mvtrack/tracking/tracker_internal.h"
#include "mvtrack/util/error.h"

namespace mvtrack {

void HypothesesOptions::Check() const {
  MVTRACK_CHECK_OPTION(count >= 1 && count <= 1000, "tracking.hypotheses.count must be in [1, 1000], got {}", count);
  MVTRACK_CHECK_OPTION(margin > 0.0, "tracking.hypotheses.margin must be > 0, got {}", margin);
  MVTRACK_CHECK_OPTION(merge_chi2 >= 0.0 && std::isfinite(merge_chi2),
                       "tracking.hypotheses.merge_chi2 must be >= 0, got {}", merge_chi2);
  MVTRACK_CHECK_OPTION(detection_probability > 0.0 && detection_probability < 1.0,
                       "tracking.hypotheses.detection_probability must be in (0, 1), got {}", detection_probability);
  MVTRACK_CHECK_OPTION(occluded_detection_probability > 0.0 && occluded_detection_probability < 1.0,
                       "tracking.hypotheses.occluded_detection_probability must be in (0, 1), got {}",
                       occluded_detection_probability);
  MVTRACK_CHECK_OPTION(clutter_per_image > 0.0, "tracking.hypotheses.clutter_per_image must be > 0, got {}",
                       clutter_per_image);
  MVTRACK_CHECK_OPTION(new_track_cost >= 0.0, "tracking.hypotheses.new_track_cost must be >= 0, got {}", new_track_cost);
  MVTRACK_CHECK_OPTION(exclusion_distance_m >= 0.0 && std::isfinite(exclusion_distance_m),
                       "tracking.hypotheses.exclusion_distance_m must be >= 0, got {}", exclusion_distance_m);
  MVTRACK_CHECK_OPTION(exclusion_cost >= 0.0 && std::isfinite(exclusion_cost),
                       "tracking.hypotheses.exclusion_cost must be >= 0, got {}", exclusion_cost);
}

void AddDetectionCost(const HypothesesOptions& options, const std::vector<Camera>& cameras,
                      const std::vector<ClassConfig>& classes, const MeasurementModel& measurement,
                      const std::vector<Track>& tracks, HistoryScratch* scratch, double* cost) {
  const double p_seen = options.detection_probability;
  const double p_hidden = options.occluded_detection_probability;
  std::vector<int>& members = scratch->members;
  std::vector<LinearisedTrack>& linearised = scratch->linearised;
  std::vector<double>& depth_m = scratch->depth_m;
  for (size_t c = 0; c < cameras.size(); ++c) {
    const Camera& cam = cameras[c];
    const uint64_t bit = CameraBit(static_cast<int>(c));
    for (size_t cls = 0; cls < classes.size(); ++cls) {
      members.clear();
      linearised.clear();
      depth_m.clear();
      const double height_m = classes[cls].size_m.z();
      for (int i = 0; i < static_cast<int>(tracks.size()); ++i) {
        const Track& t = tracks[i];
        if (t.class_index != static_cast<int>(cls) || t.ended()) continue;
        const Eigen::Vector3d p = t.state.CombinedPosition().mean;
        const auto px = cam.ProjectWorld(p);
        if (!px || !cam.InImage(*px)) continue;
        LinearisedTrack lin;
        lin.visible = true;
        lin.pixel.predicted_px = *px;
        lin.predicted_height_px = measurement.PredictedHeightPx(cam, static_cast<int>(cls), p);
        members.push_back(i);
        linearised.push_back(lin);
        depth_m.push_back(cam.Depth(p));
      }
      for (size_t m = 0; m < members.size(); ++m) {
        const bool hidden = height_m > 0.0 &&
                            MayBeCutAtTheBottom(cam, classes[cls].size_m.x() / height_m, depth_m, linearised, m);
        const double p_d = hidden ? p_hidden : p_seen;
        const bool seen = (tracks[members[m]].cameras_this_frame & bit) != 0;
        *cost += seen ? -2.0 * std::log(p_d) : -2.0 * std::log(1.0 - p_d);
      }
    }
  }
}

void AddExclusionCost(const HypothesesOptions& options, const std::vector<Track>& tracks, HistoryScratch* scratch,
                      double* cost) {
  const double d_min = options.exclusion_distance_m;
  if (!(d_min > 0.0) || !(options.exclusion_cost > 0.0)) return;
  std::vector<Eigen::Vector2d>& floor_positions = scratch->floor_positions;
  std::vector<int>& floor_classes = scratch->floor_classes;
  floor_positions.clear();
  floor_classes.clear();
  for (const Track& t : tracks) {
    if (t.ended()) continue;
    floor_positions.push_back(t.state.CombinedPosition().mean.head<2>());
    floor_classes.push_back(t.class_index);
  }
  for (size_t a = 0; a < floor_positions.size(); ++a)
    for (size_t b = a + 1; b < floor_positions.size(); ++b) {
      if (floor_classes[a] != floor_classes[b]) continue;
      const double d = (floor_positions[a] - floor_positions[b]).norm();
      if (d >= d_min) continue;
      const double overlap = 1.0 - d / d_min;
      *cost += options.exclusion_cost * overlap * overlap;
    }
}

void HistoryScorer::AddFrameTerms(const std::vector<Camera>& cameras, const std::vector<ClassConfig>& classes,
                                  const MeasurementModel& measurement, const std::vector<Track>& tracks,
                                  double* cost) {
  if (!active()) return;
  AddDetectionCost(options_, cameras, classes, measurement, tracks, &scratch_, cost);
  AddExclusionCost(options_, tracks, &scratch_, cost);
}

namespace tracker_internal {

HypothesesResult::HypothesesResult() = default;
HypothesesResult::HypothesesResult(HypothesesResult&&) noexcept = default;
HypothesesResult& HypothesesResult::operator=(HypothesesResult&&) noexcept = default;
HypothesesResult::~HypothesesResult() = default;

namespace {

// A kept history's live tracks, for recognising children with the same future. Two copies of
// one history differ little in covariance: twice the kept one's stands for their sum.
struct LiveSummary {
  std::vector<int> ids;
  std::vector<Vector6d> means;
  std::vector<Eigen::LLT<Matrix6d>> twice_cov;
  bool comparable = true;  // every covariance positive definite
};

LiveSummary Summarise(const std::vector<int>& ids, const std::vector<Gaussian6>& states) {
  LiveSummary s;
  s.ids = ids;
  for (const Gaussian6& g : states) {
    s.means.push_back(g.mean);
    s.twice_cov.emplace_back(2.0 * g.cov);
    s.comparable = s.comparable && s.twice_cov.back().info() == Eigen::Success;
  }
  return s;
}

// True when `ids`/`states` are the kept history's tracks, each within max_chi2 of its state.
bool SameLiveTracks(const LiveSummary& kept, const std::vector<int>& ids, const std::vector<Gaussian6>& states,
                    double max_chi2) {
  if (!kept.comparable || ids != kept.ids) return false;
  for (size_t i = 0; i < ids.size(); ++i) {
    const Vector6d d = states[i].mean - kept.means[i];
    if (!(d.dot(kept.twice_cov[i].solve(d)) < max_chi2)) return false;
  }
  return true;
}

}  // namespace

// tracking.hypotheses.count > 1: a beam search over the frames' association choices. Each frame,
// every kept hypothesis (a whole tracker) is processed with each camera's best assignment
// and, once per association whose second best is within hypothesis_margin, with that one
// instead; the `hypotheses` children of least total cost are kept, a child whose live tracks
// are those of a likelier kept one in nearly the same states (hypothesis_merge_chi2) not: its
// future would be the same, and the beam keeps room for histories that differ.
HypothesesResult TrackWithHypotheses(const Tracker& initial, const DetectionSource& source,
                                     const HypothesesOptions& options, DetectionCounts* counts,
                                     ProgressReporter* progress) {
  HypothesesResult result;
  if (options.count == 1) {
    result.tracker = std::make_unique<Tracker>(initial);
    std::vector<PixelObservation> obs;
    for (int f = 0; f < source.num_frames(); ++f) {
      source.Frame(f, &obs, counts);
      result.tracker->ProcessFrame(f, &obs);
      if (progress) progress->Update(f + 1);
    }
    return result;
  }
  struct Hypothesis {
    double cost = 0.0;
    std::unique_ptr<Tracker> tracker;
    // The history of every camera's best assignment: never pruned, so the result is never
    // less likely than deciding at once (a beam may otherwise lose it to histories that are
    // cheaper for a while).
    bool greedy = false;
  };
  std::vector<Hypothesis> beam, children;
  beam.push_back({0.0, std::make_unique<Tracker>(initial), true});
  std::vector<PixelObservation> obs, copy;
  std::vector<double> gaps;
  std::vector<LiveSummary> kept;
  std::vector<int> child_ids;
  std::vector<Gaussian6> child_states;
  const bool merge = options.merge_chi2 > 0.0;
  for (int f = 0; f < source.num_frames(); ++f) {
    source.Frame(f, &obs, counts);
    children.clear();
    for (Hypothesis& h : beam) {
      auto best = std::make_unique<Tracker>(*h.tracker);
      copy = obs;
      best->ProcessFrame(f, &copy);
      gaps = best->run_gaps();
      children.push_back({h.cost + best->frame_cost(), std::move(best), h.greedy});
      for (size_t r = 0; r < gaps.size(); ++r) {
        if (!(gaps[r] < options.margin)) continue;
        auto other = std::make_unique<Tracker>(*h.tracker);
        copy = obs;
        other->ProcessFrame(f, &copy, static_cast<int>(r));
        children.push_back({h.cost + other->frame_cost(), std::move(other)});
        ++result.branches;
      }
    }
    std::stable_sort(children.begin(), children.end(),
                     [](const Hypothesis& a, const Hypothesis& b) { return a.cost < b.cost; });
    beam.clear();
    kept.clear();
    bool greedy_kept = false;
    for (Hypothesis& c : children) {
      const bool room = static_cast<int>(beam.size()) < options.count - (greedy_kept ? 0 : 1);
      if (!c.greedy && !room) continue;
      // The same choices reached in another order: one copy is enough.
      if (!c.greedy && !beam.empty() && std::abs(c.cost - beam.back().cost) <= 1e-9 * (1.0 + std::abs(c.cost)))
        continue;
      if (merge) {
        c.tracker->LiveStates(&child_ids, &child_states);
        const bool same = std::any_of(kept.begin(), kept.end(), [&](const LiveSummary& k) {
          return SameLiveTracks(k, child_ids, child_states, options.merge_chi2);
        });
        if (same && !c.greedy) {
          ++result.merged;
          continue;
        }
        kept.push_back(Summarise(child_ids, child_states));
      }
      greedy_kept = greedy_kept || c.greedy;
      beam.push_back(std::move(c));
    }
    if (progress) progress->Update(f + 1);
  }
  result.cost = beam.front().cost;
  for (const Hypothesis& h : beam)
    if (h.greedy) result.greedy_cost = h.cost;
  result.tracker = std::move(beam.front().tracker);
  return result;
}

}  // namespace tracker_internal
}  // namespace mvtrack
