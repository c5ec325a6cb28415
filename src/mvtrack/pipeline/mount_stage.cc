#include "mvtrack/pipeline/mount_stage.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>

#include <fmt/format.h>

#include "mvtrack/calibration/calibration_options.h"
#include "mvtrack/pipeline/moving_cameras.h"
#include "mvtrack/pipeline/trial_stages.h"
#include "mvtrack/plotting/mount_plot.h"
#include "mvtrack/tracking/tracker.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/logging.h"
#include "mvtrack/util/timer.h"

namespace mvtrack {

namespace fs = std::filesystem;

std::vector<MountLandmark> RestingLandmarks(const std::vector<Tracklet>& tracklets, const SceneConfig& scene,
                                            const RestingLandmarkRule& rule, std::vector<uint64_t>* unsettled) {
  std::vector<MountLandmark> out;
  const auto mark_unsettled = [&](int frame, int class_index) {
    if (!unsettled || frame < 0 || class_index >= 64) return;
    if (static_cast<size_t>(frame) >= unsettled->size()) unsettled->resize(static_cast<size_t>(frame) + 1, 0);
    (*unsettled)[static_cast<size_t>(frame)] |= uint64_t{1} << class_index;
  };
  const int half = std::max(1, static_cast<int>(std::lround(rule.settled_s * scene.fps)));
  for (const Tracklet& t : tracklets) {
    const int class_index = scene.TrackedClassIndex(t.class_name);
    if (class_index < 0) continue;
    const auto& p = t.points;
    for (size_t k = 0; k < p.size(); ++k) {
      // Settled: the window's ends are the frames `half` away (no holes) and it stayed put.
      bool settled = k >= static_cast<size_t>(half) && k + static_cast<size_t>(half) < p.size() &&
                     p[k + static_cast<size_t>(half)].frame - p[k - static_cast<size_t>(half)].frame == 2 * half;
      for (size_t j = k - std::min(k, static_cast<size_t>(half)); settled && j <= k + static_cast<size_t>(half); ++j)
        settled = (p[j].position_in_world - p[k].position_in_world).norm() <= rule.max_wander_m;
      if (!settled) {
        mark_unsettled(p[k].frame, class_index);
        continue;
      }
      if (p[k].num_cameras < 2) continue;
      if (std::sqrt(p[k].covariance_m2.trace()) > rule.max_sigma_m) continue;
      MountLandmark m;
      m.frame = p[k].frame;
      m.class_index = class_index;
      m.object_id = t.id;
      m.position_in_world = p[k].position_in_world;
      m.covariance_m2 = p[k].covariance_m2;
      out.push_back(m);
    }
  }
  return out;
}

MountTruthComparison CompareMount(const CameraMount& estimate, const CameraMount& truth, double duration_s) {
  MountTruthComparison c;
  double sum_t = 0.0, sum_r = 0.0;
  int n = 0;
  for (double t = 0.0; t <= duration_s + 1e-9; t += 0.5, ++n) {
    const Rigid3d e = estimate.BodyFromCamAt(t), g = truth.BodyFromCamAt(t);
    const double dt = (e.translation - g.translation).norm();
    const double dr = e.rotation.angularDistance(g.rotation);
    sum_t += dt * dt;
    sum_r += dr * dr;
    c.max_translation_m = std::max(c.max_translation_m, dt);
    c.max_rotation_deg = std::max(c.max_rotation_deg, dr * 180.0 / M_PI);
    const double st = estimate.TranslationSigmaAt(t), sr = estimate.RotationSigmaAt(t);
    if (st > 0.0) c.worst_translation_sigmas = std::max(c.worst_translation_sigmas, dt / st);
    if (sr > 0.0) c.worst_rotation_sigmas = std::max(c.worst_rotation_sigmas, dr / sr);
  }
  c.rms_translation_m = std::sqrt(sum_t / std::max(n, 1));
  c.rms_rotation_deg = std::sqrt(sum_r / std::max(n, 1)) * 180.0 / M_PI;
  c.time_offset_error_s = estimate.time_offset_s - truth.time_offset_s;
  if (estimate.time_offset_sigma_s > 0.0) c.time_offset_sigmas = std::abs(c.time_offset_error_s) / estimate.time_offset_sigma_s;
  return c;
}

std::vector<MountClick> ClickedLandmarks(const SceneConfig& scene, const ImageAnnotations& annotations,
                                         const std::string& camera, const CameraPoses& poses) {
  std::vector<MountClick> clicks;
  const CameraAnnotations* clicked = annotations.Find(camera);
  if (clicked == nullptr) return clicks;
  for (const PointAnnotation& p : clicked->points) {
    if (p.frame < 0 || !p.pixel) continue;
    const LandmarkGroup* group = scene.FindLandmarkGroup(p.group);
    const LandmarkPoint* point = group ? group->Find(p.point) : nullptr;
    if (point == nullptr)
      ThrowDataError(annotations.source, p.line,
                     fmt::format("annotations of camera '{}', frame {}: no landmark point '{}.{}' in the rig config",
                                 camera, p.frame, p.group, p.point));
    MountClick click;
    click.frame = p.frame;
    click.point_in_world = point->position_in_world;
    if (const GroupOffset* o = poses.FindOffset(p.group)) click.point_in_world += Eigen::Vector3d(o->dx_m, o->dy_m, 0.0);
    click.pixel = *p.pixel;
    click.name = p.group + "." + p.point;
    clicks.push_back(click);
  }
  return clicks;
}

std::vector<MountStageReport> CalibrateMountTrialFolder(const RigConfig& config, const TrialFiles& trial,
                                                        const std::string& camera, bool clicks_only) {
  CalibrationOptions calibration = config.Read<CalibrationOptions>();
  if (clicks_only) calibration.mount.use_detections = false;
  const TrackerOptions configured = config.Read<TrackerOptions>();
  bool any = false;
  for (const CameraConfig& c : config.scene.cameras)
    any = any || (c.moving && (camera.empty() || c.name == camera));
  if (!any)
    throw OptionError(camera.empty() ? fmt::format("{}: the rig config has no moving camera (cameras[].moving)", config.source)
                                     : fmt::format("{}: no moving camera '{}' in the rig config", config.source, camera));
  const TrackingInputs in = ReadTrackingInputs(config, trial);
  const ImageAnnotations annotations = trial.annotations ? ReadImageAnnotations(*trial.annotations) : ImageAnnotations{};
  const CameraPoses poses = trial.camera_poses ? ReadCameraPoses(*trial.camera_poses) : CameraPoses{};
  // The landmarks: the stationary cameras' tracks of resting objects.
  Timer tracking_timer;
  std::vector<Camera> stationary;
  std::vector<CameraDetections> stationary_detections;
  for (size_t c = 0; c < in.cameras.size(); ++c) {
    if (std::any_of(in.moving.begin(), in.moving.end(), [&](const CameraPath& p) { return p.camera == static_cast<int>(c); }))
      continue;
    stationary.push_back(in.cameras[c]);
    stationary_detections.push_back(in.detections[c]);
  }
  std::vector<uint64_t> unsettled;
  std::vector<MountLandmark> landmarks;
  if (calibration.mount.use_detections) {
    if (stationary.size() < 2)
      throw DataError(fmt::format("{}: {} stationary camera(s) with a pose and detections; the mount's landmarks need 2 "
                                  "(or calibrate from clicked PoV frames alone: --clicks-only)",
                                  trial.dir.string(), stationary.size()));
    TrackerOptions options = configured;
    AdaptToTrialRig(config, static_cast<int>(stationary.size()), 0, &options);
    // The landmarks' covariances without the cameras' persistent error: what a resting
    // object's frames share is the solve's cluster-robust covariance already (each object one
    // cluster); in the frames' weights and the max_sigma_m rule it would count twice (seed 1
    // of docs/results.md's PoV trials: 0.17 -> 0.24 cm with it).
    options.uncertainty.persistent_error = false;
    // Landmarks settle on what the cameras measured: a gap written through at one place
    // (linking.fill_gaps_at_rest) would make a window with a hole look settled.
    options.linking.fill_gaps_at_rest = false;
    const TrackerResult stationary_tracks = TrackObjects(stationary, stationary_detections, config.scene, options);
    landmarks = RestingLandmarks(stationary_tracks.tracklets, config.scene, {}, &unsettled);
    MVTRACK_LOG_INFO("calibrate-mount: {} tracklets of the {} stationary cameras, {} resting landmark-frames ({:.1f} s)",
                     stationary_tracks.tracklets.size(), stationary.size(), landmarks.size(),
                     tracking_timer.ElapsedSeconds());
  }
  const double seconds_tracking = tracking_timer.ElapsedSeconds();

  // Trial length: the detections' (a moving camera without detections has only its clicks).
  int num_frames = 0;
  for (const CameraDetections& d : in.detections) num_frames = std::max(num_frames, static_cast<int>(d.frames.size()));
  std::vector<MountStageReport> reports;
  for (const CameraConfig& cc : config.scene.cameras) {
    if (!cc.moving || (!camera.empty() && cc.name != camera)) continue;
    const std::string& name = cc.name;
    const auto path = std::find_if(in.moving.begin(), in.moving.end(), [&](const CameraPath& p) {
      return in.cameras[static_cast<size_t>(p.camera)].name() == name;
    });
    const bool detected = path != in.moving.end();
    MountProblem problem;
    problem.clicks = ClickedLandmarks(config.scene, annotations, name, poses);
    if (!detected && problem.clicks.empty()) {
      // ReadTrackingInputs warned about the missing detections file.
      if (!camera.empty())
        throw DataError(fmt::format("{}: moving camera '{}' has neither detections ({}) nor clicked frames ({})",
                                    trial.dir.string(), name, trial.DetectionsPath(name).filename().string(),
                                    trial.AnnotationsPath().filename().string()));
      continue;
    }
    // The body as ReadTrackingInputs read it, or (no detections) read here.
    std::optional<PoseSeries> body_read_here;
    if (!detected) body_read_here = ReadBodyPoseSeries(trial, cc);
    const PoseSeries& body =
        detected ? in.moving_bodies[static_cast<size_t>(path - in.moving.begin())] : *body_read_here;
    problem.intrinsics = cc.intrinsics;
    problem.fps = config.scene.fps;
    problem.world_from_head = &body;
    problem.nominal_head_from_cam = cc.moving->NominalBodyFromCam();
    problem.nominal_time_offset_s = cc.moving->time_offset_s;
    problem.num_frames = num_frames;
    if (detected && calibration.mount.use_detections) {
      const CameraDetections& dets = in.detections[static_cast<size_t>(path->camera)];
      problem.num_frames = static_cast<int>(dets.frames.size());
      std::vector<int> class_map;
      for (const std::string& cls : dets.class_names) class_map.push_back(config.scene.TrackedClassIndex(cls));
      for (size_t f = 0; f < dets.frames.size(); ++f)
        for (const Detection& d : dets.frames[f]) {
          const int k = d.class_id >= 0 && d.class_id < static_cast<int>(class_map.size())
                            ? class_map[static_cast<size_t>(d.class_id)]
                            : -1;
          if (k < 0 || !std::isfinite(d.x_centre_px) || !std::isfinite(d.y_centre_px)) continue;
          // A class with an object under way in this frame: its boxes may be the carried one.
          if (k < 64 && f < unsettled.size() && (unsettled[f] >> k & 1)) continue;
          problem.observations.push_back(
              {static_cast<int>(f), k, Eigen::Vector2d(d.x_centre_px, d.y_centre_px), d.confidence});
        }
    }
    problem.landmarks = landmarks;
    MountStageReport report;
    report.num_clicks = static_cast<int>(problem.clicks.size());
    report.camera = name;
    report.num_landmarks = static_cast<int>(landmarks.size());
    report.num_observations = static_cast<int>(problem.observations.size());
    report.seconds_tracking = seconds_tracking;
    report.calibration = CalibrateMount(problem, calibration.mount);
    report.mount = report.calibration;  // the mount without its report
    report.mount.camera = name;
    report.mount.body = cc.moving->body;
    const MountCalibration& r = report.calibration;
    report.written = trial.MountPath(name);
    WriteCameraMount(report.written, report.mount,
                     {{"observations", std::to_string(r.num_observations)},
                      {"inliers", std::to_string(r.num_inliers)},
                      {"frames_used", std::to_string(r.num_frames_used)},
                      {"rms_px", fmt::format("{:.3f}", r.rms_px)},
                      {"clicks", std::to_string(r.num_clicks)},
                      {"clicked_frames", std::to_string(r.num_clicked_frames)},
                      {"click_rms_px", fmt::format("{:.3f}", r.click_rms_px)},
                      {"landmark_frames", std::to_string(landmarks.size())},
                      {"seconds", fmt::format("{:.2f}", r.seconds)}});
    const double duration_s = std::max(0.0, (problem.num_frames - 1) / config.scene.fps);
    const fs::path truth_path = trial.ObjectTrackingPath(name + ".mount.groundtruth.yaml");
    std::optional<CameraMount> truth;
    if (fs::exists(truth_path)) {
      truth = ReadCameraMount(truth_path);
      report.truth = CompareMount(report.mount, *truth, duration_s);
    }
    report.plot = trial.ObjectTrackingPath(name + ".mount.png");
    PlotMountDrift(report.mount, duration_s, truth ? &*truth : nullptr, report.plot);
    MVTRACK_LOG_INFO("calibrate-mount: wrote {} and {}", report.written.string(), report.plot.string());
    reports.push_back(std::move(report));
  }
  return reports;
}

std::string FormatMountStageReport(const MountStageReport& r) {
  const MountCalibration& c = r.calibration;
  const CameraMount& m = r.mount;
  const Rigid3d start = m.BodyFromCamAt(0.0);
  const Eigen::AngleAxisd start_rotation(start.rotation);
  const Eigen::Vector3d rv_deg = start_rotation.angle() * start_rotation.axis() * 180.0 / M_PI;
  std::string out = fmt::format("camera '{}' on body '{}': {} of {} detections matched {} resting landmark-frames, "
                                "RMS {:.2f} px, {:.1f} s\n",
                                r.camera, m.body, c.num_inliers, r.num_observations, r.num_landmarks, c.rms_px, c.seconds);
  if (r.num_clicks > 0)
    out += fmt::format("  {} of {} clicked landmark points in {} frames used, RMS {:.2f} px\n", c.num_clicks,
                       r.num_clicks, c.num_clicked_frames, c.click_rms_px);
  out += fmt::format("  time offset (mocap - trial) {:.4f} s ± {:.4f}\n", m.time_offset_s, m.time_offset_sigma_s);
  out += fmt::format("  centre in body at t=0 [{:.4f}, {:.4f}, {:.4f}] m ± {:.2f} cm, rotation vector "
                     "[{:.2f}, {:.2f}, {:.2f}] deg ± {:.2f}\n",
                     start.translation.x(), start.translation.y(), start.translation.z(),
                     100.0 * m.TranslationSigmaAt(0.0), rv_deg.x(), rv_deg.y(), rv_deg.z(),
                     m.RotationSigmaAt(0.0) * 180 / M_PI);
  const double last = m.knots.back().t_s;
  const Rigid3d end = m.BodyFromCamAt(last);
  out += fmt::format("  drift over {:.0f} s ({} knots): {:.2f} cm, {:.2f} deg\n", last, m.knots.size(),
                     100.0 * (end.translation - start.translation).norm(),
                     end.rotation.angularDistance(start.rotation) * 180 / M_PI);
  for (const std::string& note : c.notes) out += "  " + note + "\n";
  if (r.truth) {
    const MountTruthComparison& t = *r.truth;
    out += fmt::format("  against the simulated truth: centre RMS {:.2f} cm (max {:.2f}), rotation RMS {:.3f} deg "
                       "(max {:.3f}), offset {:+.1f} ms; worst error / sigma: centre {:.1f}, rotation {:.1f}, "
                       "offset {:.1f}\n",
                       100 * t.rms_translation_m, 100 * t.max_translation_m, t.rms_rotation_deg, t.max_rotation_deg,
                       1000 * t.time_offset_error_s, t.worst_translation_sigmas, t.worst_rotation_sigmas,
                       t.time_offset_sigmas);
  }
  out += "wrote " + r.written.string() + "\n      " + r.plot.string() + "\n";
  return out;
}

std::vector<MountStageReport> CalibrateMountTrialFolder(const RigConfig& config, const fs::path& dir,
                                                        const std::string& camera, bool clicks_only) {
  return CalibrateMountTrialFolder(config, DiscoverTrial(dir), camera, clicks_only);
}

}  // namespace mvtrack
