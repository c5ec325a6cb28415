#include "mvtrack/tracking/tracker.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <span>

#include "mvtrack/tracking/association.h"
#include "mvtrack/tracking/ekf_update.h"
#include "mvtrack/tracking/initiation.h"
#include "mvtrack/tracking/multi_view_association.h"
#include "mvtrack/tracking/rts_smoother.h"
#include "mvtrack/util/chunked_vector.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/logging.h"
#include "mvtrack/util/timer.h"

namespace mvtrack {
namespace {

struct Track {
  int id = 0;
  int class_index = 0;
  int birth_frame = 0;
  int last_measurement_frame = 0;    // last frame any camera updated it
  int last_multi_camera_frame = 0;   // last frame two or more cameras did
  int num_measurements = 0;          // frames with at least one update
  int num_multi_camera_frames = 0;   // frames with updates from two or more cameras
  // >= 0 once the track has ended: the last frame of its good part (what is written).
  int keep_until_frame = -1;
  // The track of its class it has stayed within the duplicate distance of, and since when.
  int close_to_id = -1;
  int close_since_frame = 0;
  // The models' means before this frame's first update, and that update's camera: a frame
  // with one camera moves the track only across that camera's ray (HoldDepth).
  std::array<Vector6d, kMaxModels> mean_before_update;
  int first_update_camera = -1;
  uint64_t cameras_this_frame = 0;  // bit c: camera c updated the track in this frame
  ImmState state;
  ChunkedVector<FilterStep> steps;  // one per frame since birth

  bool ended() const { return keep_until_frame >= 0; }
};

// Whole frames in a duration (at least one).
int FramesIn(double seconds, double fps) { return std::max(1, static_cast<int>(std::lround(seconds * fps))); }

class Tracker {
 public:
  Tracker(const std::vector<Camera>& cameras, const SceneConfig& scene, const TrackerOptions& options)
      : cameras_(cameras), options_(options), classes_(scene.TrackedClasses()),
        models_(MakeMotionModels(options, 1.0 / scene.fps)),
        volume_(options.paper_mode ? TrackingVolume() : TrackingVolume::FromOptions(options.volume, scene, cameras)),
        max_missed_frames_(FramesIn(options.max_missed_s, scene.fps)),
        max_single_camera_frames_(FramesIn(options.max_single_camera_s, scene.fps)),
        min_measured_frames_(FramesIn(options.min_measured_s, scene.fps)),
        relax_every_frames_(FramesIn(options.relax_every_s, scene.fps)),
        young_track_frames_(FramesIn(options.young_track_s, scene.fps)),
        merge_after_frames_(FramesIn(options.merge_after_s, scene.fps)) {
    for (const ClassConfig& c : classes_)
      prior_height_m_.push_back(options.measured_point == "bottom" ? 0.0 : 0.5 * c.size_m.z());
  }

  void ProcessFrame(int frame, const std::vector<PixelObservation>& observations);
  void FinishAll();
  TrackerResult TakeResult();

 private:
  void Predict(int frame);
  void Associate(const std::vector<PixelObservation>& obs, std::vector<char>* used);
  void AssociateMultiView(const std::vector<PixelObservation>& obs, std::vector<char>* used);
  void Update(const Camera& cam, const PixelInnovation& linearised, const PixelObservation& o, Track* t);
  void HoldDepth(Track* t) const;
  void EndInvalidTracks(int frame);
  void Initiate(int frame, const std::vector<PixelObservation>& obs, const std::vector<char>& used);
  void MergeDuplicates(int frame);
  void EndLostTracks(int frame);
  void Finish(Track&& track);

  const std::vector<Camera>& cameras_;
  TrackerOptions options_;
  std::vector<ClassConfig> classes_;
  MotionModels models_;
  TrackingVolume volume_;
  int max_missed_frames_, max_single_camera_frames_, min_measured_frames_, relax_every_frames_, young_track_frames_,
      merge_after_frames_;
  std::vector<double> prior_height_m_;  // per class: the tracked point's usual height
  std::vector<Track> alive_;  // in order of birth
  std::vector<Track> finished_;
  int next_id_ = 0;
  TrackerReport report_;

  // Per-frame buffers, kept so the frame loop does not allocate once they have grown.
  std::vector<char> used_;
  std::vector<int> members_;
  std::vector<LinearisedTrack> linearised_;
  std::vector<int> match_;
  AssociationScratch association_scratch_;
  std::vector<Ray> rays_;
  std::vector<int> ray_obs_;
  std::vector<Eigen::Vector3d> positions_;
  std::vector<std::vector<int>> unused_by_class_;
  std::vector<InitiationRay> initiation_rays_;
  std::vector<PixelObservation> run_obs_;  // multi-view: a camera's detections the clusters left
  std::vector<int> run_index_;
  std::vector<char> remove_;
};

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
  std::vector<std::vector<int>>& by_class = unused_by_class_;
  by_class.resize(classes_.size());
  for (std::vector<int>& c : by_class) c.clear();
  for (size_t o = 0; o < obs.size(); ++o) by_class[obs[o].class_index].push_back(static_cast<int>(o));
  std::vector<Gaussian3> positions;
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
        Update(cam, linearised, obs[o], &t);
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
  ForEachCameraClassRun(obs, [&](size_t begin, size_t end) {
    const int camera = obs[begin].camera;
    const int cls = obs[begin].class_index;
    members.clear();
    const uint64_t camera_bit = uint64_t{1} << camera;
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
    for (size_t m = 0; m < members.size(); ++m)
      linearised[m].visible = LinearisePixel(cam, alive_[members[m]].state.CombinedPosition(), &linearised[m].pixel);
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
    AssociateGlobal(linearised, candidates, options_.gate_chi2, &association_scratch_, &match_);
    for (size_t m = 0; m < members.size(); ++m) {
      if (match_[m] < 0) continue;
      const size_t o = multi_view ? run_index_[match_[m]] : begin + match_[m];
      Update(cam, linearised[m].pixel, obs[o], &alive_[members[m]]);
      (*used)[o] = 1;
    }
  });
}

void Tracker::Update(const Camera& cam, const PixelInnovation& linearised, const PixelObservation& o, Track* t) {
  if (t->steps.back().num_cameras == 0) {
    for (int j = 0; j < t->state.num_models; ++j) t->mean_before_update[j] = t->state.models[j].mean;
    t->first_update_camera = o.camera;
  }
  double d2 = 0.0, log_det = 0.0;
  PixelMahalanobis(linearised, o.pixel, o.sigma_px, &d2, &log_det);
  ImmPixelUpdate(linearised, o.pixel, RobustSigmaPx(o.sigma_px, d2, options_.robust_dof), &t->state);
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

// Tracks that left the volume, whose position is no longer determined, or that a camera
// measured behind itself, end; their good part runs to the frame before.
void Tracker::EndInvalidTracks(int frame) {
  const double max_var = options_.max_position_sigma_m * options_.max_position_sigma_m;
  for (Track& t : alive_) {
    if (t.ended()) continue;
    const Gaussian3 g = t.state.CombinedPosition();
    const bool outside = volume_.DistanceOutside(g.mean) > options_.volume.end_margin_m;
    const bool uncertain = !(g.cov.trace() <= max_var);
    if (!outside && !uncertain) continue;
    t.keep_until_frame = std::max(0, frame - 1);
    ++(outside ? report_.tracks_ended_outside_volume : report_.tracks_ended_uncertain);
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
    }
  }
}

// Two tracks of one class closer than the class's duplicate distance: a young one (born
// within young_track_s) is deleted at once; tracks of any age that stay that close for
// merge_after_s are one object, and the one measured by two cameras in fewer frames ends,
// keeping its part before they met.
void Tracker::MergeDuplicates(int frame) {
  std::vector<Eigen::Vector3d>& positions = positions_;
  positions.clear();
  for (const Track& t : alive_) positions.push_back(t.state.CombinedPosition().mean);
  std::vector<char>& remove = remove_;
  remove.assign(alive_.size(), 0);
  for (size_t i = 0; i < alive_.size(); ++i) {
    Track& a = alive_[i];
    if (a.ended()) continue;
    const double limit = classes_[a.class_index].unique ? options_.unique_merge_distance_m : options_.merge_distance_m;
    int nearest = -1;
    double nearest_m = limit;
    // alive_ is in birth order: j < i is older (or born in the same frame, found earlier).
    for (size_t j = 0; j < alive_.size(); ++j) {
      if (j == i || remove[j] || alive_[j].ended() || alive_[j].class_index != a.class_index) continue;
      const double d = (positions[j] - positions[i]).norm();
      if (d < nearest_m) nearest_m = d, nearest = static_cast<int>(j);
    }
    if (nearest < 0) {
      a.close_to_id = -1;
      continue;
    }
    Track& b = alive_[nearest];
    if (nearest < static_cast<int>(i) && frame - a.birth_frame < young_track_frames_) {
      remove[i] = 1;
      continue;
    }
    if (a.close_to_id != b.id) {
      a.close_to_id = b.id;
      a.close_since_frame = frame;
      continue;
    }
    if (frame - a.close_since_frame < merge_after_frames_) continue;
    Track& loser = (a.num_multi_camera_frames < b.num_multi_camera_frames ||
                    (a.num_multi_camera_frames == b.num_multi_camera_frames && a.id > b.id)) ? a : b;
    loser.keep_until_frame = std::max(loser.birth_frame, a.close_since_frame - 1);
    ++report_.tracks_merged;
  }
  size_t keep = 0;
  for (size_t i = 0; i < alive_.size(); ++i) {
    if (remove[i]) {
      ++report_.tracks_deleted_as_duplicates;
      continue;
    }
    if (keep != i) alive_[keep] = std::move(alive_[i]);
    ++keep;
  }
  alive_.resize(keep);
}

void Tracker::EndLostTracks(int frame) {
  size_t keep = 0;
  for (size_t i = 0; i < alive_.size(); ++i) {
    Track& t = alive_[i];
    if (!t.ended() && frame - t.last_measurement_frame >= max_missed_frames_) {
      t.keep_until_frame = t.last_measurement_frame;
      ++report_.tracks_ended_missed;
    }
    // Depth is observed only by two cameras: a track one camera has kept alive this long
    // has no position along that camera's ray any more.
    if (!t.ended() && !options_.paper_mode && frame - t.last_multi_camera_frame >= max_single_camera_frames_) {
      t.keep_until_frame = t.last_measurement_frame;
      ++report_.tracks_ended_single_camera;
    }
    if (t.ended()) {
      Finish(std::move(t));
      continue;
    }
    if (keep != i) alive_[keep] = std::move(alive_[i]);
    ++keep;
  }
  alive_.resize(keep);
}

void Tracker::ProcessFrame(int frame, const std::vector<PixelObservation>& obs) {
  Predict(frame);
  std::vector<char>& used = used_;
  used.assign(obs.size(), 0);
  Associate(obs, &used);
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

void Tracker::Finish(Track&& track) {
  // Paper mode counts every measured frame, as the paper did; otherwise only the frames in
  // which two or more cameras fixed the track's depth.
  const int measured = options_.paper_mode ? track.num_measurements : track.num_multi_camera_frames;
  if (measured < min_measured_frames_) {
    ++report_.tracks_too_short;
    return;
  }
  // Frames after the last measurement are extrapolation only, frames after an ended track's
  // good part are not trusted: neither is written.
  const int last = track.ended() ? std::min(track.keep_until_frame, track.last_measurement_frame)
                                 : track.last_measurement_frame;
  while (!track.steps.empty() && track.steps.back().frame > last) track.steps.pop_back();
  if (track.steps.empty()) return;
  finished_.push_back(std::move(track));
}


void Tracker::FinishAll() {
  for (Track& t : alive_) Finish(std::move(t));
  alive_.clear();
}

TrackerResult Tracker::TakeResult() {
  std::sort(finished_.begin(), finished_.end(), [](const Track& a, const Track& b) { return a.id < b.id; });
  TrackerResult result;
  Timer smoothing;
  for (Track& t : finished_) {
    Tracklet out;
    out.id = static_cast<int>(result.tracklets.size());
    out.class_name = classes_[t.class_index].name;
    out.points.resize(t.steps.size());
    const auto emit = [&](size_t k, const Gaussian6& g) {
      TrajectoryPoint& p = out.points[k];
      p.frame = t.steps[k].frame;
      p.position_in_world = g.mean.head<3>();
      p.covariance_m2 = g.cov.topLeftCorner<3, 3>();
      p.num_cameras = t.steps[k].num_cameras;
    };
    if (options_.smooth && !options_.paper_mode) {
      RtsSmooth(models_, t.steps, emit);
    } else {
      for (size_t k = 0; k < t.steps.size(); ++k) emit(k, t.steps[k].filtered.Unpack());
    }
    t.steps.clear();
    ++report_.tracklets_per_class[out.class_name];
    result.tracklets.push_back(std::move(out));
  }
  report_.seconds_smoothing = smoothing.ElapsedSeconds();
  finished_.clear();
  result.report = report_;
  return result;
}

}  // namespace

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
  Tracker tracker(model_cameras, scene, options);
  DetectionCounts counts;
  std::vector<PixelObservation> obs;
  for (int f = 0; f < source.num_frames(); ++f) {
    source.Frame(f, &obs, &counts);
    tracker.ProcessFrame(f, obs);
    if (progress) progress->Update(f + 1);
  }
  if (progress) progress->Finish();
  tracker.FinishAll();
  TrackerResult result = tracker.TakeResult();
  if (!options.paper_mode) {
    result.report.tracklets_linked = LinkTracklets(options.link, scene.fps, &result.tracklets).links;
    result.report.tracklets_per_class.clear();
    for (const Tracklet& t : result.tracklets) ++result.report.tracklets_per_class[t.class_name];
  }
  // Rays that could not be formed were counted by the tracker; the rest by the source.
  result.report.detections.total = counts.total;
  result.report.detections.low_confidence = counts.low_confidence;
  result.report.detections.invalid += counts.invalid;
  result.report.detections.unknown_class = counts.unknown_class;
  result.report.unknown_classes = source.unknown_classes();
  result.report.num_frames = source.num_frames();
  result.report.num_cameras = static_cast<int>(cameras.size());
  result.report.seconds_total = total.ElapsedSeconds();
  return result;
}

}  // namespace mvtrack
