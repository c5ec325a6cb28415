#include "mvtrack/pipeline/camera_gain.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <unordered_map>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "mvtrack/pipeline/trial_stages.h"
#include "mvtrack/tracking/tracker.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/logging.h"

namespace mvtrack {

CoverageShare TrackedWithin(const std::vector<GroundTruthRow>& truth, const std::vector<Tracklet>& tracklets,
                            const SceneConfig& scene, double within_m,
                            const std::function<bool(const GroundTruthRow&)>& select) {
  // Tracklet points by frame, with their tracked class.
  std::unordered_map<int, std::vector<std::pair<int, Eigen::Vector3d>>> by_frame;
  for (const Tracklet& t : tracklets) {
    const int c = scene.TrackedClassIndex(t.class_name);
    for (const TrajectoryPoint& p : t.points) by_frame[p.frame].emplace_back(c, p.position_in_world);
  }
  CoverageShare share;
  for (const GroundTruthRow& row : truth) {
    if (!select(row)) continue;
    ++share.object_frames;
    const int c = scene.TrackedClassIndex(row.class_name);
    const auto it = by_frame.find(row.frame);
    if (it == by_frame.end()) continue;
    for (const auto& [cls, position] : it->second)
      if (cls == c && (position - row.position_in_world).norm() <= within_m) {
        ++share.tracked_within;
        break;
      }
  }
  return share;
}

CameraGainReport EvaluateCameraGain(const RigConfig& config, const TrialFiles& trial, const std::string& camera,
                                    const EvaluationOptions& options) {
  if (!trial.trajectories)
    throw FileError(fmt::format("{}: no trajectories ({}); run `mvtrack track` first", trial.dir.string(),
                                trial.TrajectoriesPath().filename().string()));
  if (!trial.ground_truth)
    throw FileError(fmt::format("{}: no ground truth ({})", trial.dir.string(), trial.GroundTruthPath().filename().string()));
  TrackingInputs in = ReadTrackingInputs(config, trial);
  const auto it = std::find_if(in.cameras.begin(), in.cameras.end(), [&](const Camera& c) { return c.name() == camera; });
  if (it == in.cameras.end()) {
    std::string names;
    for (const Camera& c : in.cameras) names += (names.empty() ? "" : ", ") + c.name();
    throw DataError(fmt::format("{}: camera '{}' is not one of the trial's tracked cameras ({})", trial.dir.string(),
                                camera, names));
  }
  const int index = static_cast<int>(it - in.cameras.begin());
  CameraGainReport report;
  report.camera = camera;
  std::set<std::string> moving_names;
  for (const CameraPath& p : in.moving) moving_names.insert(in.cameras[static_cast<size_t>(p.camera)].name());
  for (const Camera& c : in.cameras)
    if (c.name() != camera && !moving_names.count(c.name())) report.stationary_cameras.push_back(c.name());
  // The trial without the camera: its detections and, if it moves, its path out; the others'
  // path indices shift down past it.
  TrackingInputs without = in;
  without.cameras.erase(without.cameras.begin() + index);
  without.detections.erase(without.detections.begin() + index);
  without.moving.clear();
  without.moving_bodies.clear();
  for (size_t k = 0; k < in.moving.size(); ++k) {
    CameraPath p = in.moving[k];
    if (p.camera == index) continue;
    if (p.camera > index) --p.camera;
    without.moving.push_back(std::move(p));
    without.moving_bodies.push_back(in.moving_bodies[k]);
  }
  TrackerOptions tracker = config.Read<TrackerOptions>();
  AdaptToTrialRig(config, static_cast<int>(without.cameras.size() - without.moving.size()),
                  static_cast<int>(without.moving.size()), &tracker);
  MVTRACK_LOG_INFO("evaluate: tracking the trial again without camera '{}'", camera);
  const TrackerResult result =
      TrackObjects(without.cameras, without.detections, config.scene, tracker, nullptr, without.moving);
  const std::vector<GroundTruthRow> truth = ReadGroundTruth(*trial.ground_truth);
  const std::vector<Tracklet> with_tracks = ReadTrajectories(*trial.trajectories);
  report.with = EvaluateTrajectories(truth, with_tracks, config.scene, options);
  report.without = EvaluateTrajectories(truth, result.tracklets, config.scene, options);
  report.has_visibility = std::any_of(truth.begin(), truth.end(), [](const GroundTruthRow& r) { return !r.seen_by.empty(); });
  if (report.has_visibility) {
    const std::set<std::string> stationary(report.stationary_cameras.begin(), report.stationary_cameras.end());
    const auto poorly = [&](const GroundTruthRow& r) {
      int n = 0;
      for (const std::string& c : SeenByCameras(r.seen_by)) n += stationary.count(c) ? 1 : 0;
      return n < 2;
    };
    const auto poorly_seen = [&](const GroundTruthRow& r) {
      if (!poorly(r)) return false;
      const std::vector<std::string> seen = SeenByCameras(r.seen_by);
      return std::find(seen.begin(), seen.end(), camera) != seen.end();
    };
    // The camera's boxes by frame, as tracked classes.
    const CameraDetections& dets = in.detections[static_cast<size_t>(index)];
    const auto path = std::find_if(in.moving.begin(), in.moving.end(), [&](const CameraPath& p) { return p.camera == index; });
    Camera posed = in.cameras[static_cast<size_t>(index)];
    const auto detected = [&](const GroundTruthRow& r) {
      if (!poorly_seen(r) || r.frame < 0 || r.frame >= static_cast<int>(dets.frames.size())) return false;
      if (path != in.moving.end()) {
        if (r.frame >= static_cast<int>(path->world_from_cam.size()) || !path->world_from_cam[r.frame]) return false;
        posed.SetPose(*path->world_from_cam[r.frame]);
      }
      const auto px = posed.ProjectWorld(r.position_in_world);
      if (!px) return false;
      const int c = config.scene.TrackedClassIndex(r.class_name);
      for (const Detection& d : dets.frames[r.frame]) {
        if (config.scene.TrackedClassIndex(dets.class_names[d.class_id]) != c) continue;
        if (std::abs(px->x() - d.x_centre_px) <= 0.5 * d.width_px && std::abs(px->y() - d.y_centre_px) <= 0.5 * d.height_px)
          return true;
      }
      return false;
    };
    report.poorly_covered_detected_with = TrackedWithin(truth, with_tracks, config.scene, report.within_m, detected);
    report.poorly_covered_detected_without =
        TrackedWithin(truth, result.tracklets, config.scene, report.within_m, detected);
    report.poorly_covered_seen_with = TrackedWithin(truth, with_tracks, config.scene, report.within_m, poorly_seen);
    report.poorly_covered_seen_without = TrackedWithin(truth, result.tracklets, config.scene, report.within_m, poorly_seen);
    report.poorly_covered_with = TrackedWithin(truth, with_tracks, config.scene, report.within_m, poorly);
    report.poorly_covered_without = TrackedWithin(truth, result.tracklets, config.scene, report.within_m, poorly);
  }
  return report;
}

CameraGainReport EvaluateCameraGain(const RigConfig& config, const std::filesystem::path& trial_dir,
                                    const std::string& camera, const EvaluationOptions& options) {
  return EvaluateCameraGain(config, DiscoverTrial(trial_dir), camera, options);
}

std::string CameraGainReport::ToText() const {
  const MetricSet& a = with.overall;
  const MetricSet& b = without.overall;
  std::string s = fmt::format("Gain of camera '{}' (stationary cameras besides it: {}), match threshold {:g} m\n", camera,
                              fmt::join(stationary_cameras, ", "), with.options.match_threshold_m);
  s += fmt::format("{:<16} {:>7} {:>7} {:>7} {:>12} {:>12}\n", "", "MOTA", "IDF1", "HOTA", "RMSrest[cm]", "RMSmove[cm]");
  const auto row = [&](const char* name, const MetricSet& m) {
    s += fmt::format("{:<16} {:>7.3f} {:>7.3f} {:>7.3f} {:>12.2f} {:>12.2f}\n", name, m.clear.mota, m.identity.idf1,
                     m.hota.hota, m.positions.rms_resting_cm, m.positions.rms_moving_cm);
  };
  row("with it", a);
  row("without it", b);
  s += fmt::format("{:<16} {:>+7.3f} {:>+7.3f} {:>+7.3f} {:>+12.2f} {:>+12.2f}\n", "gain", a.clear.mota - b.clear.mota,
                   a.identity.idf1 - b.identity.idf1, a.hota.hota - b.hota.hota,
                   a.positions.rms_resting_cm - b.positions.rms_resting_cm,
                   a.positions.rms_moving_cm - b.positions.rms_moving_cm);
  if (!has_visibility) {
    s += "(the truth has no seen_by column: no coverage shares)\n";
    return s;
  }
  const auto share = [&](const char* what, const CoverageShare& w, const CoverageShare& wo) {
    s += fmt::format("{}: {} object-frames; tracked within {:g} cm: {:.1f}% with it, {:.1f}% without\n", what,
                     w.object_frames, 100.0 * within_m, 100.0 * w.Share(), 100.0 * wo.Share());
  };
  share(fmt::format("seen by fewer than two stationary cameras and by '{}'", camera).c_str(), poorly_covered_seen_with,
        poorly_covered_seen_without);
  share(fmt::format("... of them with a box of '{}' around them (its detector found them)", camera).c_str(),
        poorly_covered_detected_with, poorly_covered_detected_without);
  share("seen by fewer than two stationary cameras", poorly_covered_with, poorly_covered_without);
  return s;
}

}  // namespace mvtrack
