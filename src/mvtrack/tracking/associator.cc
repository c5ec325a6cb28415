#include "mvtrack/tracking/associator.h"

#include <cmath>
#include <limits>
#include <numbers>

#include "mvtrack/tracking/multi_view_association.h"
#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

// Ranges [begin, end) of one (camera, class) in the sorted observations.
template <typename F>
void ForEachCameraClassRun(const std::vector<PixelObservation>& obs, F&& f) {
  size_t begin = 0;
  while (begin < obs.size()) {
    size_t end = begin + 1;
    while (end < obs.size() && obs[end].camera == obs[begin].camera && obs[end].class_index == obs[begin].class_index)
      ++end;
    f(begin, end);
    begin = end;
  }
}

}  // namespace

void AssociationOptions::Check() const {
  MVTRACK_CHECK_OPTION(gate_chi2 > 0.0, "tracking.association.gate_chi2 must be > 0, got {}", gate_chi2);
  MVTRACK_CHECK_OPTION(multi_view_gate_chi2 > 0.0, "tracking.association.multi_view_gate_chi2 must be > 0, got {}",
                       multi_view_gate_chi2);
  MVTRACK_CHECK_OPTION(nearest_ray_distance_m > 0.0, "tracking.association.nearest_ray_distance_m must be > 0, got {}",
                       nearest_ray_distance_m);
}

void Associator::CheckRig(int num_cameras) const {
  MVTRACK_CHECK_OPTION(options_.mode != AssociationMode::kMultiView || num_cameras <= 64,
                       "tracking.association.mode: multi_view supports up to 64 cameras, the rig has {}", num_cameras);
}

// Per class, the frame's detections are clustered across cameras and the clusters matched to
// the tracks in 3D; every member of a matched cluster updates its track.
void Associator::AssociateMultiView(const AssociationContext& context, const std::vector<PixelObservation>& obs,
                                    std::vector<Track>* tracks, TrackUpdater* updater, std::vector<char>* used) {
  std::vector<Track>& alive = *tracks;
  const size_t num_classes = static_cast<size_t>(context.measurement.num_classes());
  by_class_.resize(num_classes);
  for (std::vector<int>& c : by_class_) c.clear();
  for (size_t o = 0; o < obs.size(); ++o) by_class_[obs[o].class_index].push_back(static_cast<int>(o));
  for (size_t cls = 0; cls < num_classes; ++cls) {
    if (by_class_[cls].size() < 2) continue;
    members_.clear();
    track_positions_.clear();
    for (int i = 0; i < static_cast<int>(alive.size()); ++i) {
      if (alive[i].class_index != static_cast<int>(cls)) continue;
      members_.push_back(i);
      track_positions_.push_back(alive[i].state.CombinedPosition());
    }
    if (members_.empty()) continue;
    const std::vector<ViewCluster> clusters =
        ClusterViews(context.cameras, obs, by_class_[cls], context.volume, context.initiation);
    const std::vector<int> match = AssociateClusters(track_positions_, clusters, options_.multi_view_gate_chi2);
    for (size_t m = 0; m < members_.size(); ++m) {
      if (match[m] < 0) continue;
      Track& t = alive[members_[m]];
      for (int o : clusters[match[m]].observations) {
        const Camera& cam = context.cameras[obs[o].camera];
        PixelInnovation linearised;
        if (!LinearisePixel(cam, t.state.CombinedPosition(), &linearised)) continue;
        updater->Update(cam, linearised, obs[o], true, &t);
        (*used)[o] = 1;
      }
    }
  }
}

// The paper's rule on one camera's detections of one class: each to the track nearest its
// ray (several may go to one track), updating it as it comes.
void Associator::AssociateNearestRay(const Camera& cam, const std::vector<PixelObservation>& obs, size_t begin,
                                     size_t end, std::vector<Track>* tracks, TrackUpdater* updater,
                                     std::vector<char>* used) {
  rays_.clear();
  ray_obs_.clear();
  for (size_t o = begin; o < end; ++o) {
    const auto ray = cam.RayFromPixel(obs[o].pixel);
    if (!ray) continue;
    rays_.push_back(*ray);
    ray_obs_.push_back(static_cast<int>(o));
  }
  positions_.clear();
  for (int m : members_) positions_.push_back((*tracks)[m].state.CombinedPosition().mean);
  const std::vector<int> match = mvtrack::AssociateNearestRay(rays_, positions_, options_.nearest_ray_distance_m);
  for (size_t d = 0; d < match.size(); ++d) {
    if (match[d] < 0) continue;
    Track& t = (*tracks)[members_[match[d]]];
    PixelInnovation linearised;
    if (!LinearisePixel(cam, t.state.CombinedPosition(), &linearised)) continue;
    updater->Update(cam, linearised, obs[ray_obs_[d]], true, &t);
    (*used)[ray_obs_[d]] = 1;
  }
}

void Associator::Associate(const AssociationContext& context, const std::vector<PixelObservation>& obs,
                           std::vector<Track>* tracks, TrackUpdater* updater, std::vector<char>* used,
                           FrameChoices* choices) {
  std::vector<Track>& alive = *tracks;
  const bool multi_view = options_.mode == AssociationMode::kMultiView;
  if (multi_view) AssociateMultiView(context, obs, tracks, updater, used);
  const MeasurementModel& measurement = context.measurement;
  const BoxTerms box = measurement.box_terms();
  ForEachCameraClassRun(obs, [&](size_t begin, size_t end) {
    const int camera = obs[begin].camera;
    const int cls = obs[begin].class_index;
    members_.clear();
    const uint64_t camera_bit = CameraBit(camera);
    for (int i = 0; i < static_cast<int>(alive.size()); ++i)
      if (alive[i].class_index == cls && !(alive[i].cameras_this_frame & camera_bit)) members_.push_back(i);
    if (members_.empty()) return;
    const Camera& cam = context.cameras[camera];
    if (options_.mode == AssociationMode::kNearestRay) {
      AssociateNearestRay(cam, obs, begin, end, tracks, updater, used);
      return;
    }
    // One linearisation per track and camera, at the IMM mixture's position, serves the
    // association and the update of both models.
    linearised_.resize(members_.size());
    const bool cut_boxes = measurement.CutBoxes(cls);
    depth_m_.clear();
    for (size_t m = 0; m < members_.size(); ++m) {
      const Gaussian3 position = alive[members_[m]].state.CombinedPosition();
      measurement.Linearise(cam, cls, position, cut_boxes, &linearised_[m]);
      if (cut_boxes) depth_m_.push_back(cam.Depth(position.mean));
    }
    if (cut_boxes) KeepCutReadingsWhereOccluded(cam, measurement.WidthOverHeight(cls), depth_m_, &linearised_);
    // After the multi-view pass only the detections its clusters left are candidates.
    std::span<const PixelObservation> candidates(obs.data() + begin, end - begin);
    if (multi_view) {
      run_obs_.clear();
      run_index_.clear();
      for (size_t o = begin; o < end; ++o) {
        if ((*used)[o]) continue;
        run_obs_.push_back(obs[o]);
        run_index_.push_back(static_cast<int>(o));
      }
      if (run_obs_.empty()) return;
      candidates = std::span<const PixelObservation>(run_obs_);
    }
    if (!choices->wanted) {
      AssociateGlobal(linearised_, candidates, options_.gate_chi2, &scratch_, &match_, box, &cut_);
    } else {
      // The second best is wanted where this frame may branch: in the hypothesis that takes
      // every best assignment (branch_run < 0) or at its own branch.
      const int run = static_cast<int>(choices->run_gaps.size());
      choice_.find_alternative = choices->branch_run < 0 || choices->branch_run == run;
      AssociateGlobal(linearised_, candidates, options_.gate_chi2, &scratch_, &match_, box, &cut_, &choice_);
      // Each pair explains a detection that would otherwise be clutter (density per px²):
      // -2 ln (clutter density) less, and 2 ln 2pi more for the Gaussian's normalisation.
      const double per_pair = 2.0 * std::log(2.0 * std::numbers::pi) +
                              2.0 * std::log(choices->clutter_per_image /
                                             (cam.intrinsics().width_px * cam.intrinsics().height_px));
      const double best = choice_.cost + per_pair * choice_.pairs;
      const double other = choice_.alternative_cost + per_pair * choice_.alternative_pairs;
      choices->run_gaps.push_back(choice_.has_alternative ? other - best : std::numeric_limits<double>::infinity());
      if (run == choices->branch_run && choice_.has_alternative) {
        match_ = choice_.alternative;
        cut_ = choice_.alternative_cut;
        choices->cost += other;
      } else {
        choices->cost += best;
      }
    }
    for (size_t m = 0; m < members_.size(); ++m) {
      if (match_[m] < 0) continue;
      const size_t o = multi_view ? run_index_[match_[m]] : begin + match_[m];
      Track& t = alive[members_[m]];
      if (cut_[m]) {
        // A box cut at the bottom measures the track's top.
        PixelObservation top = obs[o];
        top.pixel = obs[o].top_px;
        updater->Update(cam, linearised_[m].top, top, false, &t);
        ++cut_boxes_used_;
      } else {
        updater->Update(cam, linearised_[m].pixel, obs[o], true, &t);
      }
      (*used)[o] = 1;
    }
  });
}

}  // namespace mvtrack
