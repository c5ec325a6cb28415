#include "mvtrack/pipeline/trial_stages.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <thread>

#include "mvtrack/calibration/calibration_image.h"
#include "mvtrack/calibration/report.h"
#include "mvtrack/image/image.h"
#include "mvtrack/io/annotations.h"
#include "mvtrack/io/detections.h"
#include "mvtrack/io/ground_truth.h"
#include "mvtrack/io/rig_cameras.h"
#include "mvtrack/io/trajectories.h"
#include "mvtrack/pipeline/moving_cameras.h"
#include "mvtrack/pipeline/stage_stamp.h"
#include "mvtrack/plotting/trajectory_plot.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/file_util.h"
#include "mvtrack/util/logging.h"
#include "mvtrack/util/timer.h"

namespace mvtrack {

namespace fs = std::filesystem;

fs::path TrialOutputPath(const TrialFiles& trial, const std::string& suffix) {
  return trial.dir / (trial.prefix + "." + suffix);
}

namespace {

void WriteCalibrationPictures(const TrialFiles& trial, const SceneConfig& scene, const CalibrationResult& result,
                              const ImageAnnotations& annotations, const CalibrationOptions& options) {
  for (const CameraConfig& camera : scene.cameras) {
    std::optional<ImageBgr8> background;
    const auto video = trial.videos.find(camera.name);
    if (video != trial.videos.end()) {
      try {
        background = MedianBackground(video->second, options.background_frames);
      } catch (const FileError& e) {
        MVTRACK_LOG_WARN("{}; picture drawn on a blank canvas", e.what());
      }
    }
    const fs::path path = TrialOutputPath(trial, "calibration." + camera.name + ".png");
    WritePng(path, DrawCalibrationImage(scene, result, camera.name, annotations.Find(camera.name),
                                        background ? &*background : nullptr));
    MVTRACK_LOG_DEBUG("wrote {}", path.string());
  }
}

// A camera centre inside a landmark group's footprint and below its top (e.g. inside the
// table) means the poses are wrong; the tracker still runs, but the user must know.
void WarnAboutCamerasInsideLandmarks(const SceneConfig& scene, const std::vector<Camera>& cameras) {
  for (const LandmarkGroup& group : scene.landmarks) {
    if (group.points.size() < 3) continue;
    Eigen::Vector3d lo = group.points[0].position_in_world, hi = lo;
    for (const LandmarkPoint& p : group.points) {
      lo = lo.cwiseMin(p.position_in_world);
      hi = hi.cwiseMax(p.position_in_world);
    }
    for (const Camera& cam : cameras) {
      const Eigen::Vector3d c = cam.centre_in_world();
      if (c.x() >= lo.x() && c.x() <= hi.x() && c.y() >= lo.y() && c.y() <= hi.y() && c.z() <= hi.z())
        MVTRACK_LOG_WARN("camera '{}' at ({:.2f}, {:.2f}, {:.2f}) m is inside/under the '{}' landmarks: check the poses",
                         cam.name(), c.x(), c.y(), c.z(), group.name);
    }
  }
}

// Parsing the detection YAML is CPU-bound (~40 MB/s per core): the files are read on up to
// one thread per core, each file on one thread. Results come back in input order; when
// files fail, the first failing one (in input order) is rethrown.
std::vector<CameraDetections> ReadDetectionFilesInParallel(const std::vector<fs::path>& files) {
  std::vector<CameraDetections> out(files.size());
  std::vector<std::exception_ptr> errors(files.size());
  std::atomic<size_t> next{0};
  const auto work = [&] {
    for (size_t i = next++; i < files.size(); i = next++) {
      try {
        out[i] = ReadTsdDetections(files[i]);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  const size_t num_threads = std::min<size_t>(files.size(), std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::thread> threads;
  for (size_t t = 1; t < num_threads; ++t) threads.emplace_back(work);
  work();
  for (std::thread& t : threads) t.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
  return out;
}

}  // namespace

CalibrationResult CalibrateTrialFolder(const RigConfig& config, const TrialFiles& trial,
                                       const CalibrationOptions& options, bool write_images) {
  RemoveStageSummary(trial.dir, "calibrate");
  const Timer timer;
  if (!trial.annotations)
    throw FileError(fmt::format("{}: no image annotations ({})", trial.dir.string(), trial.AnnotationsPath().string()));
  const ImageAnnotations annotations = ReadImageAnnotations(*trial.annotations);
  const CalibrationResult result = CalibrateTrial(config.scene, annotations, options);
  const std::string text = FormatCalibrationReport(result, trial.prefix);
  WriteFileAtomically(TrialOutputPath(trial, "calibration.report.txt"), [&](std::ostream& out) { out << text; });
  WriteCalibrationReportYaml(TrialOutputPath(trial, "calibration.report.yaml"), result);
  if (write_images) WriteCalibrationPictures(trial, config.scene, result, annotations, options);
  if (!result.accepted)
    throw CalibrationRejectedError(
        fmt::format("calibration of {} rejected: {}; no camera poses written (report: {})", trial.prefix,
                    result.rejection, TrialOutputPath(trial, "calibration.report.txt").string()),
        text);
  WriteCameraPoses(trial.CameraPosesPath(), result.ToCameraPoses());
  MVTRACK_LOG_INFO("calibrate: {} of {} cameras, RMS {:.2f} px; wrote {}", result.NumSolved(), result.cameras.size(),
                   result.rms_px, trial.CameraPosesPath().string());
  WriteStageSummary(trial.dir, "calibrate",
                    {{"cameras", std::to_string(result.NumSolved())},
                     {"rms_px", fmt::format("{:.3f}", result.rms_px)},
                     {"seconds", fmt::format("{:.3f}", timer.ElapsedSeconds())}});
  return result;
}

TrackingInputs ReadTrackingInputs(const RigConfig& config, const TrialFiles& trial) {
  if (!trial.camera_poses)
    throw FileError(fmt::format("{}: no camera poses ({}); run `mvtrack calibrate` first", trial.dir.string(),
                                trial.CameraPosesPath().string()));
  const CameraPoses poses = ReadCameraPoses(*trial.camera_poses);
  TrackingInputs in;
  Timer timer;
  std::vector<fs::path> files;
  for (const Camera& cam : MakeCameras(config.scene, poses)) {
    const CameraConfig* cc = config.scene.FindCamera(cam.name());
    if (cc && cc->moving) continue;  // posed per frame below
    const auto it = trial.detections.find(cam.name());
    if (it == trial.detections.end()) {
      MVTRACK_LOG_WARN("camera '{}': no detections file ({}); skipped", cam.name(),
                       trial.DetectionsPath(cam.name()).string());
      continue;
    }
    in.cameras.push_back(cam);
    files.push_back(it->second);
  }
  std::vector<const CameraConfig*> moving;
  for (const CameraConfig& cc : config.scene.cameras) {
    if (!cc.moving) continue;
    const auto it = trial.detections.find(cc.name);
    if (it == trial.detections.end()) {
      MVTRACK_LOG_WARN("moving camera '{}': no detections file ({}); skipped", cc.name,
                       trial.DetectionsPath(cc.name).string());
      continue;
    }
    moving.push_back(&cc);
    in.cameras.emplace_back(cc.name, cc.intrinsics, Rigid3d());  // posed per frame
    files.push_back(it->second);
  }
  in.detections = ReadDetectionFilesInParallel(files);
  for (size_t c = 0; c < in.cameras.size(); ++c)
    MVTRACK_LOG_DEBUG("camera '{}': {} detections in {} frames", in.cameras[c].name(), in.detections[c].NumDetections(),
                      in.detections[c].frames.size());
  for (const auto& [name, path] : trial.detections)
    if (!poses.Find(name) && !(config.scene.FindCamera(name) && config.scene.FindCamera(name)->moving))
      MVTRACK_LOG_WARN("camera '{}': detections but no pose in {}; skipped", name, trial.camera_poses->string());
  in.seconds_reading = timer.ElapsedSeconds();
  MVTRACK_LOG_INFO("track: read detections of {} cameras in {:.2f} s", in.cameras.size(), in.seconds_reading);
  if (in.cameras.size() < 2)
    throw DataError(fmt::format("{}: {} camera(s) with both a pose and detections; tracking needs at least 2",
                                trial.dir.string(), in.cameras.size()));
  size_t lo = in.detections[0].frames.size(), hi = lo;
  for (const CameraDetections& d : in.detections) {
    lo = std::min(lo, d.frames.size());
    hi = std::max(hi, d.frames.size());
  }
  if (lo != hi) {
    std::string counts;
    for (size_t c = 0; c < in.cameras.size(); ++c)
      counts += fmt::format("{}{}={}", c ? ", " : "", in.cameras[c].name(), in.detections[c].frames.size());
    MVTRACK_LOG_WARN("frame counts disagree ({}); tracking the common range 0..{}", counts, lo);
    for (CameraDetections& d : in.detections) d.frames.resize(lo);
  }
  const size_t first_moving = in.cameras.size() - moving.size();
  for (size_t k = 0; k < moving.size(); ++k) {
    const int index = static_cast<int>(first_moving + k);
    std::string note;
    in.moving_bodies.push_back(ReadBodyPoseSeries(trial, *moving[k]));
    in.moving.push_back(MovingCameraPath(trial, config.scene, *moving[k], in.moving_bodies.back(), index,
                                         static_cast<int>(in.detections[static_cast<size_t>(index)].frames.size()), &note));
    MVTRACK_LOG_INFO("track: {}", note);
    in.moving_notes.push_back(note);
    for (const auto& pose : in.moving.back().world_from_cam)
      if (pose) {
        in.cameras[static_cast<size_t>(index)].SetPose(*pose);
        break;
      }
  }
  WarnAboutCamerasInsideLandmarks(config.scene,
                                  std::vector<Camera>(in.cameras.begin(), in.cameras.begin() + first_moving));
  return in;
}

std::vector<std::string> AdaptToTrialRig(const RigConfig& config, int num_stationary, int num_moving,
                                         TrackerOptions* options) {
  return AdaptToRig(
      num_stationary, [&config](const std::string& key) { return config.WhereSet(TrackerOptions::kSection, key); },
      options, num_moving);
}

TrackerResult TrackTrialFolder(const RigConfig& config, const TrialFiles& trial, const TrackerOptions& options) {
  return TrackTrialFolder(config, trial, ReadTrackingInputs(config, trial), options);
}

TrackerResult TrackTrialFolder(const RigConfig& config, const TrialFiles& trial, const TrackingInputs& in,
                               const TrackerOptions& configured) {
  const Timer timer;
  int num_frames = 0;
  for (const CameraDetections& d : in.detections) num_frames = std::max(num_frames, static_cast<int>(d.frames.size()));
  TrackerOptions options = configured;
  const std::vector<std::string> adapted =
      AdaptToTrialRig(config, static_cast<int>(in.cameras.size() - in.moving.size()),
                      static_cast<int>(in.moving.size()), &options);
  for (const std::string& line : adapted) MVTRACK_LOG_INFO("track: adapted to this rig: {}", line);
  ProgressReporter progress("track", num_frames);
  TrackerResult result = TrackObjects(in.cameras, in.detections, config.scene, options, &progress, in.moving);
  result.report.adapted_to_rig = adapted;
  result.report.moving_cameras = in.moving_notes;
  progress.Finish();
  for (const CameraPath& path : in.moving) {
    const std::string& name = in.cameras[static_cast<size_t>(path.camera)].name();
    WriteCameraPathCsv(trial.CameraPathCsvPath(name), path, config.scene.fps);
  }
  // The CSV is written on a second thread meanwhile; both replace the old pair only when both
  // were written (a full disk keeps the old YAML and CSV together, and their summary).
  StagedFile yaml_file(trial.TrajectoriesPath());
  StagedFile csv_file(trial.TrajectoriesCsvPath());
  std::exception_ptr csv_error;
  std::thread csv([&] {
    try {
      csv_file.Write([&](std::ostream& out) { WriteTrajectoriesCsv(out, result.tracklets, config.scene.fps); });
    } catch (...) {
      csv_error = std::current_exception();
    }
  });
  try {
    yaml_file.Write([&](std::ostream& out) { WriteTsdTrajectories(out, result.tracklets); });
  } catch (...) {
    csv.join();
    throw;
  }
  csv.join();
  if (csv_error) std::rethrow_exception(csv_error);
  RemoveStageSummary(trial.dir, "track");
  yaml_file.Commit();
  csv_file.Commit();
  MVTRACK_LOG_INFO("track: {} tracklets; wrote {}", result.tracklets.size(), trial.TrajectoriesPath().string());
  StageSummary summary = {{"tracklets", std::to_string(result.tracklets.size())},
                          {"frames", std::to_string(result.report.num_frames)},
                          {"cameras", std::to_string(result.report.num_cameras)},
                          {"seconds", fmt::format("{:.3f}", in.seconds_reading + timer.ElapsedSeconds())}};
  for (const auto& [cls, n] : result.report.tracklets_per_class) summary["class:" + cls] = std::to_string(n);
  // What the sequence showed (sequence_statistics.h, acceleration_noise_estimator.h), for a
  // batch's summary: a camera far below the others, a sequence unlike the rest.
  const TrackerReport& r = result.report;
  for (const CameraEstimates& c : r.estimates.cameras) {
    if (c.track_frames_in_view == 0) continue;
    summary["detected:" + c.camera] = fmt::format("{:.4f}", c.detection_probability);
    summary["unexplained_per_frame:" + c.camera] = fmt::format("{:.3f}", c.unexplained_per_frame);
  }
  if (r.estimates.box_heights > 0)
    summary["box_height_log_sigma"] = fmt::format("{:.4f}", r.estimates.box_height_log_sigma);
  if (r.estimates.moving_track_frames > 0) {
    summary["speed_median_m_per_s"] = fmt::format("{:.3f}", r.estimates.speed_median_m_per_s);
    summary["speed_p95_m_per_s"] = fmt::format("{:.3f}", r.estimates.speed_p95_m_per_s);
  }
  if (r.acceleration_measured) {
    summary["accelerations_m_per_s2"] = fmt::format("{:.4f}", r.acceleration.sigma_m_per_s2);
    summary["accelerations_low_m_per_s2"] = fmt::format("{:.4f}", r.acceleration.sigma_low_m_per_s2);
    summary["accelerations_high_m_per_s2"] = fmt::format("{:.4f}", r.acceleration.sigma_high_m_per_s2);
  }
  // The cameras' persistent pixel error: a trial far above the others had a camera moved or
  // badly calibrated.
  if (r.persistent_error.estimated) summary["persistent_error_px"] = fmt::format("{:.3f}", r.persistent_error.bias_px);
  WriteStageSummary(trial.dir, "track", summary);
  return result;
}

std::vector<fs::path> PlotTrialFolder(const RigConfig& config, const TrialFiles& trial, PlotOptions options,
                                      bool svg) {
  if (!trial.trajectories)
    throw FileError(fmt::format("{}: no trajectories ({}); run `mvtrack track` first", trial.dir.string(),
                                trial.TrajectoriesPath().filename().string()));
  return PlotTrialFolder(config, trial, ReadTrajectories(*trial.trajectories), std::move(options), svg);
}

std::vector<fs::path> PlotTrialFolder(const RigConfig& config, const TrialFiles& trial,
                                      const std::vector<Tracklet>& tracklets, PlotOptions options, bool svg) {
  RemoveStageSummary(trial.dir, "plot");
  const Timer timer;
  std::optional<CameraPoses> poses;
  std::vector<Camera> cameras;
  if (trial.camera_poses) {
    poses = ReadCameraPoses(*trial.camera_poses);
    cameras = MakeCameras(config.scene, *poses);
  } else {
    MVTRACK_LOG_WARN("{}: no camera poses file; drawing the config's initial camera poses", trial.dir.string());
    for (const auto& c : config.scene.cameras)
      if (c.initial_pose) cameras.emplace_back(c.name, c.intrinsics, WorldFromCamFromTsd(*c.initial_pose));
  }
  std::optional<std::vector<GroundTruthRow>> truth;
  if (trial.ground_truth && options.show_truth) truth = ReadGroundTruth(*trial.ground_truth);
  if (options.trial_name.empty()) options.trial_name = trial.prefix;
  const CameraPoses* offsets = poses ? &*poses : nullptr;
  const std::vector<GroundTruthRow>* truth_rows = truth ? &*truth : nullptr;
  std::vector<fs::path> outputs = {trial.TrajectoriesPlotPath(), trial.FinalPositionsPlotPath()};
  if (svg) {
    outputs.push_back(fs::path(trial.TrajectoriesPlotPath()).replace_extension(".svg"));
    outputs.push_back(fs::path(trial.FinalPositionsPlotPath()).replace_extension(".svg"));
  }
  for (size_t i = 0; i < outputs.size(); ++i) {
    if (i % 2 == 0)
      PlotTrajectories(config.scene, cameras, offsets, tracklets, truth_rows, options, outputs[i]);
    else
      PlotFinalPositions(config.scene, cameras, offsets, tracklets, truth_rows, options, outputs[i]);
  }
  WriteStageSummary(trial.dir, "plot", {{"seconds", fmt::format("{:.3f}", timer.ElapsedSeconds())}});
  return outputs;
}

EvaluationReport EvaluateTrialFolder(const RigConfig& config, const TrialFiles& trial,
                                     const EvaluationOptions& options) {
  RemoveStageSummary(trial.dir, "evaluate");
  const Timer timer;
  if (!trial.ground_truth)
    throw FileError(fmt::format("{}: no ground truth ({})", trial.dir.string(), trial.GroundTruthPath().string()));
  if (!trial.trajectories)
    throw FileError(fmt::format("{}: no trajectories ({}); run `mvtrack track` first", trial.dir.string(),
                                trial.TrajectoriesPath().filename().string()));
  const std::vector<GroundTruthRow> truth = ReadGroundTruth(*trial.ground_truth);
  const std::vector<Tracklet> tracks = ReadTrajectories(*trial.trajectories);
  EvaluationReport report = EvaluateTrajectories(truth, tracks, config.scene, options);
  WriteFileAtomically(TrialOutputPath(trial, "evaluation.json"), [&](std::ostream& out) { out << report.ToJson(); });
  WriteStageSummary(trial.dir, "evaluate",
                    {{"mota", fmt::format("{:.4f}", report.overall.clear.mota)},
                     {"idf1", fmt::format("{:.4f}", report.overall.identity.idf1)},
                     {"hota", fmt::format("{:.4f}", report.overall.hota.hota)},
                     {"within_95_share", fmt::format("{:.4f}", report.overall.positions.within_95_share)},
                     {"seconds", fmt::format("{:.3f}", timer.ElapsedSeconds())}});
  return report;
}

}  // namespace mvtrack
