// Multi-hypothesis association (tracking.hypotheses > 1): the likelihood terms a hypothesis
// adds beyond its assignments' costs, and the beam search over the trackers of the kept
// histories. The single tracker's frame loop is tracker.cc.

#include <algorithm>
#include <cmath>
#include <memory>

#include <Eigen/Cholesky>

#include "mvtrack/tracking/tracker_internal.h"

namespace mvtrack::tracker_internal {

// The likelihood of which cameras detected each track (hypotheses only): every track in a
// camera's image pays -2 ln P_D when that camera updated it and -2 ln (1 - P_D) when not, with
// P_D lower for a track that may be hidden there (MayBeCutAtTheBottom: behind a nearer one of
// its class, or cut by the image's bottom edge). With the pairs' costs (Associate), the
// frame's cost is then twice the negative log-likelihood ratio of the hypothesis against all
// detections being clutter: a track that exists but is not seen costs, a hidden one less.
void Tracker::AddDetectionCosts() {
  const double p_seen = options_.detection_probability;
  const double p_hidden = options_.occluded_detection_probability;
  for (size_t c = 0; c < cameras_.size(); ++c) {
    const Camera& cam = cameras_[c];
    const uint64_t bit = c < 64 ? uint64_t{1} << c : 0;
    for (size_t cls = 0; cls < classes_.size(); ++cls) {
      members_.clear();
      linearised_.clear();
      depth_m_.clear();
      const double height_m = classes_[cls].size_m.z();
      for (int i = 0; i < static_cast<int>(alive_.size()); ++i) {
        const Track& t = alive_[i];
        if (t.class_index != static_cast<int>(cls) || t.ended()) continue;
        const Eigen::Vector3d p = t.state.CombinedPosition().mean;
        const auto px = cam.ProjectWorld(p);
        if (!px || !cam.InImage(*px)) continue;
        LinearisedTrack lin;
        lin.visible = true;
        lin.pixel.predicted_px = *px;
        lin.predicted_height_px = PredictedHeightPx(cam, static_cast<int>(cls), p);
        members_.push_back(i);
        linearised_.push_back(lin);
        depth_m_.push_back(cam.Depth(p));
      }
      if (members_.empty()) continue;
      for (size_t m = 0; m < members_.size(); ++m) {
        const bool hidden = height_m > 0.0 && MayBeCutAtTheBottom(cam, classes_[cls].size_m.x() / height_m,
                                                                   depth_m_, linearised_, m);
        const double p_d = hidden ? p_hidden : p_seen;
        const bool seen = (alive_[members_[m]].cameras_this_frame & bit) != 0;
        frame_cost_ += seen ? -2.0 * std::log(p_d) : -2.0 * std::log(1.0 - p_d);
      }
    }
  }
}

void Tracker::LiveStates(std::vector<int>* ids, std::vector<Gaussian6>* states) const {
  ids->clear();
  states->clear();
  for (const Track& t : alive_) {
    if (t.ended()) continue;
    ids->push_back(t.id);
    states->push_back(t.state.Combined());
  }
}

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

// The soft hard-core prior on the tracks' positions (hypotheses only; exclusion_distance_m):
// of two histories that explain the boxes alike, the one in which two tracks of a class stand
// in one place is the less likely; this frame's updated positions, horizontally.
void Tracker::AddExclusionCosts() {
  const double d_min = options_.exclusion_distance_m;
  if (!(d_min > 0.0) || !(options_.exclusion_cost > 0.0)) return;
  floor_positions_.clear();
  floor_classes_.clear();
  for (const Track& t : alive_) {
    if (t.ended()) continue;
    floor_positions_.push_back(t.state.CombinedPosition().mean.head<2>());
    floor_classes_.push_back(t.class_index);
  }
  for (size_t a = 0; a < floor_positions_.size(); ++a)
    for (size_t b = a + 1; b < floor_positions_.size(); ++b) {
      if (floor_classes_[a] != floor_classes_[b]) continue;
      const double d = (floor_positions_[a] - floor_positions_[b]).norm();
      if (d >= d_min) continue;
      const double overlap = 1.0 - d / d_min;
      frame_cost_ += options_.exclusion_cost * overlap * overlap;
    }
}

// tracking.hypotheses > 1: a beam search over the frames' association choices. Each frame,
// every kept hypothesis (a whole tracker) is processed with each camera's best assignment
// and, once per association whose second best is within hypothesis_margin, with that one
// instead; the `hypotheses` children of least total cost are kept, a child whose live tracks
// are those of a likelier kept one in nearly the same states (hypothesis_merge_chi2) not: its
// future would be the same, and the beam keeps room for histories that differ.
HypothesesResult TrackWithHypotheses(const std::vector<Camera>& cameras, const DetectionSource& source,
                                     const SceneConfig& scene, const TrackerOptions& options, DetectionCounts* counts,
                                     ProgressReporter* progress) {
  HypothesesResult result;
  struct Hypothesis {
    double cost = 0.0;
    std::unique_ptr<Tracker> tracker;
    // The history of every camera's best assignment: never pruned, so the result is never
    // less likely than deciding at once (a beam may otherwise lose it to histories that are
    // cheaper for a while).
    bool greedy = false;
  };
  std::vector<Hypothesis> beam, children;
  beam.push_back({0.0, std::make_unique<Tracker>(cameras, scene, options), true});
  std::vector<PixelObservation> obs, copy;
  std::vector<double> gaps;
  std::vector<LiveSummary> kept;
  std::vector<int> child_ids;
  std::vector<Gaussian6> child_states;
  const bool merge = options.hypothesis_merge_chi2 > 0.0;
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
        if (!(gaps[r] < options.hypothesis_margin)) continue;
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
      const bool room = static_cast<int>(beam.size()) < options.hypotheses - (greedy_kept ? 0 : 1);
      if (!c.greedy && !room) continue;
      // The same choices reached in another order: one copy is enough.
      if (!c.greedy && !beam.empty() && std::abs(c.cost - beam.back().cost) <= 1e-9 * (1.0 + std::abs(c.cost)))
        continue;
      if (merge) {
        c.tracker->LiveStates(&child_ids, &child_states);
        const bool same = std::any_of(kept.begin(), kept.end(), [&](const LiveSummary& k) {
          return SameLiveTracks(k, child_ids, child_states, options.hypothesis_merge_chi2);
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

}  // namespace mvtrack::tracker_internal
