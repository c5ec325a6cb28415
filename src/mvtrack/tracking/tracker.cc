#include "mvtrack/tracking/tracker.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <span>

#include "mvtrack/tracking/multi_view_association.h"
#include "mvtrack/tracking/tracker_internal.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/logging.h"
#include "mvtrack/util/timer.h"

namespace mvtrack {
namespace tracker_internal {
namespace {
// Steps per chunk of a track's history with hypotheses: a copy's first write copies this many
// at most (the default 1024 fills faster but would copy a whole history per hypothesis).
constexpr size_t kHypothesisStepChunk = 32;
}  // namespace

void Tracker::Predict(int frame) {
  for (Track& t : alive_) {
    FilterStep step;
    step.frame = frame;
    ImmPredict(models_, &t.state);
    t.cameras_this_frame = 0;
    t.steps.push_back(step);
  }
}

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

// Multi-view association (multi_view_association.h): per class, the frame's detections are
// clustered across cameras and the clusters matched to the tracks in 3D; every member of a
// matched cluster updates its track.
void Tracker::AssociateMultiView(const std::vector<PixelObservation>& obs, std::vector<char>* used) {
  // Every detection of the class here (the buffer Initiate later fills with the unused ones).
  std::vector<std::vector<int>>& by_class = unused_by_class_;
  by_class.resize(classes_.size());
  for (std::vector<int>& c : by_class) c.clear();
  for (size_t o = 0; o < obs.size(); ++o) by_class[obs[o].class_index].push_back(static_cast<int>(o));
  std::vector<Gaussian3>& positions = track_positions_;
  for (size_t cls = 0; cls < classes_.size(); ++cls) {
    if (by_class[cls].size() < 2) continue;
    members_.clear();
    positions.clear();
    for (int i = 0; i < static_cast<int>(alive_.size()); ++i) {
      if (alive_[i].class_index != static_cast<int>(cls)) continue;
      members_.push_back(i);
      positions.push_back(alive_[i].state.CombinedPosition());
    }
    if (members_.empty()) continue;
    const std::vector<ViewCluster> clusters = ClusterViews(cameras_, obs, by_class[cls], volume_, options_);
    const std::vector<int> match = AssociateClusters(positions, clusters, options_.multi_view_gate_chi2);
    for (size_t m = 0; m < members_.size(); ++m) {
      if (match[m] < 0) continue;
      Track& t = alive_[members_[m]];
      for (int o : clusters[match[m]].observations) {
        const Camera& cam = cameras_[obs[o].camera];
        PixelInnovation linearised;
        if (!LinearisePixel(cam, t.state.CombinedPosition(), &linearised)) continue;
        Update(cam, linearised, obs[o], true, &t);
        (*used)[o] = 1;
      }
    }
  }
}

void Tracker::Associate(const std::vector<PixelObservation>& obs, std::vector<char>* used) {
  const bool multi_view = options_.association == "multi_view" && !options_.paper_mode;
  if (multi_view) AssociateMultiView(obs, used);
  std::vector<int>& members = members_;
  std::vector<LinearisedTrack>& linearised = linearised_;
  std::vector<Ray>& rays = rays_;
  std::vector<int>& ray_obs = ray_obs_;
  std::vector<Eigen::Vector3d>& positions = positions_;
  const BoxTerms box{options_.box_height_log_sigma, CutBoxCost(options_.cut_box_probability)};
  ForEachCameraClassRun(obs, [&](size_t begin, size_t end) {
    const int camera = obs[begin].camera;
    const int cls = obs[begin].class_index;
    members.clear();
    // Cameras beyond 64 have no bit (multi_view refuses such rigs; per_camera needs none).
    const uint64_t camera_bit = camera < 64 ? uint64_t{1} << camera : 0;
    for (int i = 0; i < static_cast<int>(alive_.size()); ++i)
      if (alive_[i].class_index == cls && !(alive_[i].cameras_this_frame & camera_bit)) members.push_back(i);
    if (members.empty()) return;
    const Camera& cam = cameras_[camera];
    if (options_.paper_mode) {
      const auto update = [&](int track_index, size_t o) {
        Track& t = alive_[track_index];
        if (!ImmPixelUpdate(cam, obs[o].pixel, obs[o].sigma_px, &t.state)) return;
        (*used)[o] = 1;
        ++t.steps.back().num_cameras;
      };
      rays.clear();
      ray_obs.clear();
      for (size_t o = begin; o < end; ++o) {
        const auto ray = cam.RayFromPixel(obs[o].pixel);
        if (!ray) continue;
        rays.push_back(*ray);
        ray_obs.push_back(static_cast<int>(o));
      }
      positions.clear();
      for (int m : members) positions.push_back(alive_[m].state.CombinedPosition().mean);
      const std::vector<int> match = AssociateNearestRay(rays, positions, options_.paper_association_distance_m);
      for (size_t d = 0; d < match.size(); ++d)
        if (match[d] >= 0) update(members[match[d]], ray_obs[d]);
      return;
    }
    // One linearisation per track and camera, at the IMM mixture's position, serves the
    // association and the update of both models.
    linearised.resize(members.size());
    const bool box_heights = options_.box_height_log_sigma > 0.0;
    const double class_height_m = classes_[cls].size_m.z();
    const bool cut_boxes = box.cut_box_cost >= 0.0 && box_heights && !point_is_bottom_ && class_height_m > 0.0;
    depth_m_.clear();
    for (size_t m = 0; m < members.size(); ++m) {
      const Gaussian3 position = alive_[members[m]].state.CombinedPosition();
      const double height_m = BoxHeightM(cls, position.mean);
      LinearisedTrack& lin = linearised[m];
      lin.visible = LinearisePixel(cam, position, &lin.pixel);
      lin.predicted_height_px = box_heights && lin.visible ? PredictedHeightPx(cam, cls, position.mean) : 0.0;
      lin.top_visible = false;
      if (cut_boxes && lin.visible) {
        Gaussian3 top = position;
        top.mean.z() += 0.5 * height_m;
        lin.top_visible = LinearisePixel(cam, top, &lin.top);
        // The top moves with the tracked point: the update's first-order term is taken there.
        lin.top.linearised_at = position.mean;
        if (box_from_floor_) {
          // ... twice as fast in height, the top being at twice the centre's.
          lin.top.jacobian.col(2) *= 2.0;
          lin.top.hph = lin.top.jacobian * position.cov * lin.top.jacobian.transpose();
        }
      }
      if (cut_boxes) depth_m_.push_back(cam.Depth(position.mean));
    }
    if (cut_boxes)
      KeepCutReadingsWhereOccluded(cam, classes_[cls].size_m.x() / class_height_m, depth_m_, &linearised);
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
    if (!hypotheses_) {
      AssociateGlobal(linearised, candidates, options_.gate_chi2, &association_scratch_, &match_, box, &cut_);
    } else {
      // The second best is wanted where this frame may branch: in the hypothesis that takes
      // every best assignment (branch_run_ < 0) or at its own branch.
      choice_.find_alternative = branch_run_ < 0 || branch_run_ == static_cast<int>(run_gaps_.size());
      AssociateGlobal(linearised, candidates, options_.gate_chi2, &association_scratch_, &match_, box, &cut_,
                      &choice_);
      // Each pair explains a detection that would otherwise be clutter (density per px²):
      // -2 ln (clutter density) less, and 2 ln 2pi more for the Gaussian's normalisation.
      const double per_pair = 2.0 * std::log(2.0 * std::numbers::pi) +
                              2.0 * std::log(options_.clutter_per_image /
                                             (cam.intrinsics().width_px * cam.intrinsics().height_px));
      const double best = choice_.cost + per_pair * choice_.pairs;
      const double other = choice_.alternative_cost + per_pair * choice_.alternative_pairs;
      const int run = static_cast<int>(run_gaps_.size());
      run_gaps_.push_back(choice_.has_alternative ? other - best : std::numeric_limits<double>::infinity());
      if (run == branch_run_ && choice_.has_alternative) {
        match_ = choice_.alternative;
        cut_ = choice_.alternative_cut;
        frame_cost_ += other;
      } else {
        frame_cost_ += best;
      }
    }
    for (size_t m = 0; m < members.size(); ++m) {
      if (match_[m] < 0) continue;
      const size_t o = multi_view ? run_index_[match_[m]] : begin + match_[m];
      if (cut_[m]) {
        // A box cut at the bottom measures the track's top.
        PixelObservation top = obs[o];
        top.pixel = obs[o].top_px;
        Update(cam, linearised[m].top, top, false, &alive_[members[m]]);
        ++report_.cut_boxes_used;
      } else {
        Update(cam, linearised[m].pixel, obs[o], true, &alive_[members[m]]);
      }
      (*used)[o] = 1;
    }
  });
}

double Tracker::PredictedHeightPx(const Camera& cam, int class_index, const Eigen::Vector3d& position) const {
  if (!box_from_floor_) return PredictedBoxHeightPx(cam, position, classes_[class_index].size_m.z(), point_is_bottom_);
  const auto floor_box = PredictFloorBoxHeight(cam, position);
  return floor_box ? std::exp(floor_box->log_height_px) : 0.0;
}

void Tracker::Update(const Camera& cam, const PixelInnovation& linearised, const PixelObservation& o, bool whole_box,
                     Track* t) {
  if (t->steps.back().num_cameras == 0) {
    for (int j = 0; j < t->state.num_models; ++j) t->mean_before_update[j] = t->state.models[j].mean;
    t->first_update_camera = o.camera;
  }
  double d2 = 0.0, log_det = 0.0;
  PixelMahalanobis(linearised, o.pixel, o.sigma_px, &d2, &log_det);
  // Established tracks only: a young track's own error is not the detector's noise.
  if (estimate_noise_ && t->num_multi_camera_frames >= min_measured_frames_) {
    const double noise_var = o.sigma_px * o.sigma_px;
    noise_.Add(o.noise_level, d2, noise_var / (noise_var + 0.5 * linearised.hph.trace()));
  }
  ImmPixelUpdate(linearised, o.pixel, RobustSigmaPx(o.sigma_px, d2, options_.robust_dof), &t->state);
  // A box whose top or bottom the image's edge clips has lost its height.
  if (box_from_floor_ && whole_box && o.top_known &&
      o.pixel.y() + 0.5 * o.box_height_px < cam.intrinsics().height_px - kImageBorderPx &&
      ImmFloorBoxHeightUpdate(cam, o.box_height_px, options_.box_height_log_sigma, kBoxHeightTruncationD2, &t->state))
    ++report_.box_heights_used;
  ++t->steps.back().num_cameras;
  if (o.camera < 64) t->cameras_this_frame |= uint64_t{1} << o.camera;
  // A camera measuring a point behind itself: the update pulled the track through the
  // camera's centre (a depth the pixel cannot tell). Its good part ends before this frame.
  const Eigen::Vector3d p = t->state.probability(0) * t->state.models[0].mean.head<3>() +
                            t->state.probability(1) * t->state.models[1].mean.head<3>();
  if (t->state.num_models == 2 && cam.Depth(p) <= 0.0 && !t->ended()) {
    t->keep_until_frame = std::max(0, t->steps.back().frame - 1);
    ++report_.tracks_ended_behind_camera;
  }
}

// One camera cannot observe depth along its ray: the update's change of each model's
// position and velocity along the ray through the track (from that camera's centre) is
// undone, so a track seen by one camera holds its depth instead of sliding along the ray.
void Tracker::HoldDepth(Track* t) const {
  const Eigen::Vector3d centre = cameras_[t->first_update_camera].centre_in_world();
  const Eigen::Vector3d p = t->state.CombinedPosition().mean;
  const Eigen::Vector3d ray = (p - centre).normalized();
  if (!ray.allFinite()) return;
  for (int j = 0; j < t->state.num_models; ++j) {
    Vector6d& mean = t->state.models[j].mean;
    const Vector6d delta = mean - t->mean_before_update[j];
    mean.head<3>() -= ray * ray.dot(delta.head<3>());
    mean.tail<3>() -= ray * ray.dot(delta.tail<3>());
  }
}

void Tracker::Initiate(int frame, const std::vector<PixelObservation>& obs, const std::vector<char>& used) {
  const bool relaxed = frame % relax_every_frames_ == 0;
  const double min_distance = relaxed ? options_.new_track_relaxed_distance_m : options_.new_track_min_distance_m;
  // Bucket the unused detections by class (the observations are sorted by camera, class).
  std::vector<std::vector<int>>& by_class = unused_by_class_;
  by_class.resize(classes_.size());
  for (std::vector<int>& c : by_class) c.clear();
  for (size_t o = 0; o < obs.size(); ++o)
    if (!used[o]) by_class[obs[o].class_index].push_back(static_cast<int>(o));
  std::vector<InitiationRay>& rays = initiation_rays_;
  std::vector<Eigen::Vector3d>& existing = positions_;
  for (size_t cls = 0; cls < classes_.size(); ++cls) {
    if (by_class[cls].size() < 2) continue;
    rays.clear();
    for (int o : by_class[cls]) {
      const auto ray = cameras_[obs[o].camera].RayFromPixel(obs[o].pixel);
      if (!ray) {
        ++report_.detections.invalid;
        continue;
      }
      // A ray that never enters the volume cannot see an object.
      if (!volume_.RayMeets(*ray)) {
        ++report_.detections_outside_volume;
        continue;
      }
      rays.push_back({obs[o], *ray});
    }
    existing.clear();
    for (const Track& t : alive_)
      if (t.class_index == static_cast<int>(cls) && !t.ended()) existing.push_back(t.state.CombinedPosition().mean);
    const int min_cameras = classes_[cls].unique ? options_.unique_class_min_cameras : options_.multi_class_min_cameras;
    const std::vector<NewObject> found = FindNewObjects(cameras_, rays, min_cameras, existing, min_distance, options_);
    for (const NewObject& n : found) {
      if (!volume_.Contains(n.position_in_world)) continue;
      Track t;
      if (hypotheses_) t.steps.SetChunkSize(kHypothesisStepChunk);
      t.id = next_id_++;
      t.class_index = static_cast<int>(cls);
      t.birth_frame = frame;
      t.last_measurement_frame = t.last_multi_camera_frame = frame;
      t.num_measurements = t.num_multi_camera_frames = 1;
      const double s = options_.initial_position_sigma_m;
      t.state = MakeInitialState(models_, options_, n.position_in_world, s * s * Eigen::Matrix3d::Identity());
      FilterStep step;
      step.frame = frame;
      step.num_cameras = static_cast<int>(n.rays.size());
      step.filtered = PackedGaussian6::Pack(t.state.Combined());
      t.steps.push_back(step);
      report_.detections_used += static_cast<int64_t>(n.rays.size());
      alive_.push_back(std::move(t));
      ++report_.tracks_started;
      frame_cost_ += options_.new_track_cost;
    }
  }
}

void Tracker::ScaleNoise(std::vector<PixelObservation>* observations) const {
  for (PixelObservation& o : *observations) {
    o.noise_level = PixelNoiseEstimator::Level(o.sigma_px);
    if (o.gate_sigma_px > 0.0) o.gate_sigma_px *= noise_.Scale(PixelNoiseEstimator::Level(o.gate_sigma_px));
    o.sigma_px *= noise_.Scale(o.noise_level);
  }
}

void Tracker::ProcessFrame(int frame, std::vector<PixelObservation>* observations, int branch_run) {
  branch_run_ = branch_run;
  frame_cost_ = 0.0;
  run_gaps_.clear();
  if (estimate_noise_) ScaleNoise(observations);
  const std::vector<PixelObservation>& obs = *observations;
  Predict(frame);
  std::vector<char>& used = used_;
  used.assign(obs.size(), 0);
  Associate(obs, &used);
  if (hypotheses_) {
    AddDetectionCosts();
    AddExclusionCosts();
  }
  for (size_t o = 0; o < obs.size(); ++o) report_.detections_used += used[o];
  for (Track& t : alive_) {
    FilterStep& step = t.steps.back();
    if (step.num_cameras == 1 && options_.hold_depth_with_one_camera && !options_.paper_mode &&
        options_.height_prior_sigma_m == 0.0)
      HoldDepth(&t);
    if (options_.height_prior_sigma_m > 0.0 && !options_.paper_mode)
      ImmHeightUpdate(prior_height_m_[t.class_index], options_.height_prior_sigma_m, &t.state);
    step.filtered = PackedGaussian6::Pack(t.state.Combined());
    step.model = MostProbableModel(t.state);
    step.start = PackedGaussian6::Pack(t.state.last_start[step.model]);
    if (step.num_cameras > 0) {
      t.last_measurement_frame = frame;
      ++t.num_measurements;
    }
    if (step.num_cameras > 1) {
      t.last_multi_camera_frame = frame;
      ++t.num_multi_camera_frames;
    }
  }
  if (!options_.paper_mode) EndInvalidTracks(frame);
  Initiate(frame, obs, used);
  if (!options_.paper_mode) MergeDuplicates(frame);
  EndLostTracks(frame);
}

}  // namespace tracker_internal

std::vector<Camera> WithoutDistortion(const std::vector<Camera>& cameras) {
  std::vector<Camera> out;
  out.reserve(cameras.size());
  for (const Camera& c : cameras) {
    Intrinsics intr = c.intrinsics();
    intr.k1 = intr.k2 = intr.k3 = intr.p1 = intr.p2 = 0.0;
    out.emplace_back(c.name(), intr, c.world_from_cam());
  }
  return out;
}

TrackerResult TrackObjects(const std::vector<Camera>& cameras, const std::vector<CameraDetections>& detections,
                           const SceneConfig& scene, const TrackerOptions& options, ProgressReporter* progress) {
  options.Check();
  MVTRACK_CHECK_OPTION(scene.fps > 0.0, "scene fps must be > 0, got {}", scene.fps);
  MVTRACK_CHECK_OPTION(options.association != "multi_view" || cameras.size() <= 64,
                       "tracking.association: multi_view supports up to 64 cameras, the rig has {}", cameras.size());
  Timer total;
  const std::vector<Camera> model_cameras = options.paper_mode ? WithoutDistortion(cameras) : cameras;
  const DetectionSource source(model_cameras, detections, scene, options);
  DetectionCounts counts;
  tracker_internal::HypothesesResult hypotheses;
  std::unique_ptr<tracker_internal::Tracker> chosen;
  if (options.hypotheses > 1 && !options.paper_mode) {
    hypotheses = tracker_internal::TrackWithHypotheses(model_cameras, source, scene, options, &counts, progress);
    chosen = std::move(hypotheses.tracker);
  } else {
    chosen = std::make_unique<tracker_internal::Tracker>(model_cameras, scene, options);
    std::vector<PixelObservation> obs;
    for (int f = 0; f < source.num_frames(); ++f) {
      source.Frame(f, &obs, &counts);
      chosen->ProcessFrame(f, &obs);
      if (progress) progress->Update(f + 1);
    }
  }
  tracker_internal::Tracker& tracker = *chosen;
  if (progress) progress->Finish();
  tracker.FinishAll();
  TrackerResult result = tracker.TakeResult();
  if (!options.paper_mode) {
    result.report.tracklets_linked = LinkTracklets(options.link, scene.fps, &result.tracklets).links;
    result.report.tracklets_per_class.clear();
    for (const Tracklet& t : result.tracklets) ++result.report.tracklets_per_class[t.class_name];
  }
  result.report.hypothesis_branches = hypotheses.branches;
  result.report.hypotheses_merged = hypotheses.merged;
  result.report.hypothesis_cost = hypotheses.cost;
  result.report.greedy_cost = hypotheses.greedy_cost;
  // Rays that could not be formed were counted by the tracker; the rest by the source.
  result.report.detections.total = counts.total;
  result.report.detections.low_confidence = counts.low_confidence;
  result.report.detections.invalid += counts.invalid;
  result.report.detections.unknown_class = counts.unknown_class;
  result.report.detections.duplicate = counts.duplicate;
  result.report.unknown_classes = source.unknown_classes();
  result.report.num_frames = source.num_frames();
  result.report.num_cameras = static_cast<int>(cameras.size());
  result.report.seconds_total = total.ElapsedSeconds();
  return result;
}

}  // namespace mvtrack
