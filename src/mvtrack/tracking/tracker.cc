#include "mvtrack/tracking/tracker.h"

#include <algorithm>

#include "mvtrack/tracking/association.h"
#include "mvtrack/tracking/ekf_update.h"
#include "mvtrack/tracking/initiation.h"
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
  int last_measurement_frame = 0;
  int num_measurements = 0;  // frames with at least one update
  ImmState state;
  ChunkedVector<FilterStep> steps;  // one per frame since birth
};

class Tracker {
 public:
  Tracker(const std::vector<Camera>& cameras, const SceneConfig& scene, const TrackerOptions& options)
      : cameras_(cameras), options_(options), classes_(scene.TrackedClasses()),
        models_(MakeMotionModels(options, 1.0 / scene.fps)) {}

  void ProcessFrame(int frame, const std::vector<FrameObservation>& observations);
  void FinishAll();
  TrackerResult TakeResult();

 private:
  void Predict(int frame);
  void Associate(const std::vector<FrameObservation>& obs, std::vector<char>* used);
  void Initiate(int frame, const std::vector<FrameObservation>& obs, const std::vector<char>& used);
  void DeleteYoungDuplicates(int frame);
  void EndLostTracks(int frame);
  void Finish(Track&& track);

  const std::vector<Camera>& cameras_;
  TrackerOptions options_;
  std::vector<ClassConfig> classes_;
  MotionModels models_;
  std::vector<Track> alive_;  // in order of birth
  std::vector<Track> finished_;
  int next_id_ = 0;
  TrackerReport report_;

  // Per-frame buffers, kept so the frame loop does not allocate once they have grown.
  std::vector<char> used_;
  std::vector<int> members_;
  std::vector<LinearisedTrack> linearised_;
  std::vector<PixelDetection> dets_;
  std::vector<int> match_;
  AssociationScratch association_scratch_;
  std::vector<Ray> rays_;
  std::vector<int> ray_obs_;
  std::vector<Eigen::Vector3d> positions_;
  std::vector<std::vector<int>> unused_by_class_;
  std::vector<InitiationRay> initiation_rays_;
  std::vector<char> remove_;
};

void Tracker::Predict(int frame) {
  for (Track& t : alive_) {
    FilterStep step;
    step.frame = frame;
    ImmPredict(models_, &t.state);
    t.steps.push_back(step);
  }
}

// Ranges [begin, end) of one (camera, class) in the sorted observations.
template <typename F>
void ForEachCameraClassRun(const std::vector<FrameObservation>& obs, F&& f) {
  size_t begin = 0;
  while (begin < obs.size()) {
    size_t end = begin + 1;
    while (end < obs.size() && obs[end].camera == obs[begin].camera && obs[end].class_index == obs[begin].class_index)
      ++end;
    f(begin, end);
    begin = end;
  }
}

void Tracker::Associate(const std::vector<FrameObservation>& obs, std::vector<char>* used) {
  std::vector<int>& members = members_;
  std::vector<LinearisedTrack>& linearised = linearised_;
  std::vector<PixelDetection>& dets = dets_;
  std::vector<Ray>& rays = rays_;
  std::vector<int>& ray_obs = ray_obs_;
  std::vector<Eigen::Vector3d>& positions = positions_;
  ForEachCameraClassRun(obs, [&](size_t begin, size_t end) {
    const int camera = obs[begin].camera;
    const int cls = obs[begin].class_index;
    members.clear();
    for (int i = 0; i < static_cast<int>(alive_.size()); ++i)
      if (alive_[i].class_index == cls) members.push_back(i);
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
    dets.clear();
    for (size_t o = begin; o < end; ++o) dets.push_back({obs[o].pixel, obs[o].sigma_px});
    AssociateGlobal(linearised, dets, options_.gate_chi2, &association_scratch_, &match_);
    for (size_t m = 0; m < members.size(); ++m) {
      if (match_[m] < 0) continue;
      const size_t o = begin + match_[m];
      Track& t = alive_[members[m]];
      ImmPixelUpdate(linearised[m].pixel, obs[o].pixel, obs[o].sigma_px, &t.state);
      (*used)[o] = 1;
      ++t.steps.back().num_cameras;
    }
  });
}

void Tracker::Initiate(int frame, const std::vector<FrameObservation>& obs, const std::vector<char>& used) {
  const bool relaxed = frame % options_.relax_every_frames == 0;
  const double min_distance = relaxed ? options_.new_track_relaxed_distance_m : options_.new_track_min_distance_m;
  // Bucket the unused detections by class (the observations are sorted by camera, class).
  std::vector<std::vector<int>>& by_class = unused_by_class_;
  by_class.resize(classes_.size());
  for (std::vector<int>& c : by_class) c.clear();
  for (size_t o = 0; o < obs.size(); ++o)
    if (!used[o]) by_class[obs[o].class_index].push_back(static_cast<int>(o));
  std::vector<InitiationRay>& rays = initiation_rays_;
  std::vector<int>& ray_obs = ray_obs_;
  std::vector<Eigen::Vector3d>& existing = positions_;
  for (size_t cls = 0; cls < classes_.size(); ++cls) {
    if (by_class[cls].size() < 2) continue;
    rays.clear();
    ray_obs.clear();
    for (int o : by_class[cls]) {
      const auto ray = cameras_[obs[o].camera].RayFromPixel(obs[o].pixel);
      if (!ray) {
        ++report_.detections.invalid;
        continue;
      }
      rays.push_back({obs[o].camera, obs[o].pixel, obs[o].sigma_px, *ray});
      ray_obs.push_back(o);
    }
    existing.clear();
    for (const Track& t : alive_)
      if (t.class_index == static_cast<int>(cls)) existing.push_back(t.state.CombinedPosition().mean);
    const int min_cameras = classes_[cls].unique ? options_.unique_class_min_cameras : options_.multi_class_min_cameras;
    const std::vector<NewObject> found = FindNewObjects(cameras_, rays, min_cameras, existing, min_distance, options_);
    for (const NewObject& n : found) {
      Track t;
      t.id = next_id_++;
      t.class_index = static_cast<int>(cls);
      t.birth_frame = frame;
      t.last_measurement_frame = frame;
      t.num_measurements = 1;
      const double s = options_.initial_position_sigma_m;
      t.state = MakeInitialState(models_, options_, n.position_in_world, s * s * Eigen::Matrix3d::Identity());
      FilterStep step;
      step.frame = frame;
      step.num_cameras = static_cast<int>(n.rays.size());
      t.steps.push_back(step);
      report_.detections_used += static_cast<int64_t>(n.rays.size());
      alive_.push_back(std::move(t));
      ++report_.tracks_started;
    }
  }
}

void Tracker::DeleteYoungDuplicates(int frame) {
  std::vector<char>& remove = remove_;
  remove.assign(alive_.size(), 0);
  for (size_t i = 0; i < alive_.size(); ++i) {
    const Track& young = alive_[i];
    if (frame - young.birth_frame >= options_.young_track_frames) continue;
    const Eigen::Vector3d p = young.state.CombinedPosition().mean;
    for (size_t j = 0; j < i && !remove[i]; ++j) {
      // alive_ is in birth order: j < i is older (or born in the same frame, found earlier).
      if (remove[j] || alive_[j].class_index != young.class_index) continue;
      if ((alive_[j].state.CombinedPosition().mean - p).norm() < options_.merge_distance_m) remove[i] = 1;
    }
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
    if (frame - alive_[i].last_measurement_frame >= options_.max_missed_frames) {
      Finish(std::move(alive_[i]));
      continue;
    }
    if (keep != i) alive_[keep] = std::move(alive_[i]);
    ++keep;
  }
  alive_.resize(keep);
}

void Tracker::ProcessFrame(int frame, const std::vector<FrameObservation>& obs) {
  Predict(frame);
  std::vector<char>& used = used_;
  used.assign(obs.size(), 0);
  Associate(obs, &used);
  for (size_t o = 0; o < obs.size(); ++o) report_.detections_used += used[o];
  for (Track& t : alive_) {
    FilterStep& step = t.steps.back();
    step.filtered = PackedGaussian6::Pack(t.state.Combined());
    if (t.birth_frame < frame) {
      step.model = MostProbableModel(t.state);
      step.start = PackedGaussian6::Pack(t.state.last_start[step.model]);
    }
    if (step.num_cameras > 0) {
      t.last_measurement_frame = frame;
      ++t.num_measurements;
    }
  }
  Initiate(frame, obs, used);
  for (Track& t : alive_)
    if (t.birth_frame == frame) t.steps.back().filtered = PackedGaussian6::Pack(t.state.Combined());
  DeleteYoungDuplicates(frame);
  EndLostTracks(frame);
}

void Tracker::Finish(Track&& track) {
  if (track.num_measurements < options_.min_measurements) {
    ++report_.tracks_too_short;
    return;
  }
  // Frames after the last measurement are extrapolation only: not written.
  while (!track.steps.empty() && track.steps.back().frame > track.last_measurement_frame) track.steps.pop_back();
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
  Timer total;
  const std::vector<Camera> model_cameras = options.paper_mode ? WithoutDistortion(cameras) : cameras;
  const DetectionSource source(model_cameras, detections, scene, options);
  Tracker tracker(model_cameras, scene, options);
  DetectionCounts counts;
  std::vector<FrameObservation> obs;
  for (int f = 0; f < source.num_frames(); ++f) {
    source.Frame(f, &obs, &counts);
    tracker.ProcessFrame(f, obs);
    if (progress) progress->Update(f + 1);
  }
  if (progress) progress->Finish();
  tracker.FinishAll();
  TrackerResult result = tracker.TakeResult();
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
