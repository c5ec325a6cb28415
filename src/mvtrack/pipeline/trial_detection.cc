#include "mvtrack/pipeline/trial_detection.h"

#include <algorithm>

#include <opencv2/core.hpp>

#include "mvtrack/detection/detector.h"
#include "mvtrack/detection/detector_backend.h"
#include "mvtrack/io/mot.h"
#include "mvtrack/pipeline/stage_stamp.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/file_util.h"
#include "mvtrack/util/logging.h"
#include "mvtrack/util/timer.h"

namespace mvtrack {

namespace fs = std::filesystem;

void DetectTrialOptions::Check() const {
  MVTRACK_CHECK_OPTION(threads >= 0, "--threads: expected >= 0, got {}", threads);
  MVTRACK_CHECK_OPTION(frame_stride >= 1, "--stride: expected >= 1, got {}", frame_stride);
}

namespace {

DetectTrialReport DetectCameras(const RigConfig& config, const TrialFiles& trial, const DetectTrialOptions& o) {
  o.Check();
  DetectionOptions options = config.Read<DetectionOptions>();
  if (o.imgsz > 0) options.imgsz = o.imgsz;
  if (!o.layout.empty()) options.layout = o.layout;
  options.Check();
  if (o.threads > 0) cv::setNumThreads(o.threads);
  const ModelDescription model = DescribeOnnxModel(o.model_path, o.names_path);
  if (!model.static_input_size.empty() && o.imgsz > 0 && model.static_input_size != cv::Size(o.imgsz, o.imgsz))
    MVTRACK_LOG_WARN("{} has a static {}x{} input; --imgsz {} is ignored", o.model_path.string(),
                     model.static_input_size.width, model.static_input_size.height, o.imgsz);
  VideoDetectionOptions video_options;
  video_options.frame_stride = o.frame_stride;
  video_options.first_frame = o.first_frame;
  video_options.end_frame = o.end_frame;
  video_options.checkpoint_interval_s = options.checkpoint_interval_s;
  video_options.output_class_names = MergedClassNames(model.class_names, config.scene);
  if (o.should_stop) video_options.should_stop = [&o](int) { return o.should_stop(); };

  DetectTrialReport report;
  std::string unreadable_videos;
  for (const auto& [camera, video] : trial.videos) {
    if (!o.cameras.empty() && std::find(o.cameras.begin(), o.cameras.end(), camera) == o.cameras.end()) continue;
    CameraDetectionOutcome outcome;
    outcome.camera = camera;
    outcome.output = trial.DetectionsPath(camera);
    if (fs::exists(outcome.output) && !o.force) {  // complete: files appear only when a camera is done
      // Stale when a kill came right after the rename; a read-only folder keeps it (harmless).
      std::error_code ec;
      if (fs::remove(CheckpointPath(outcome.output), ec); ec)
        MVTRACK_LOG_WARN("{}: cannot remove the stale checkpoint: {}", CheckpointPath(outcome.output).string(),
                         ec.message());
      outcome.skipped_existing = true;
    } else {
      Detector detector(CreateOpenCvDnnBackend(o.model_path), model, options);
      video_options.progress_label = "detect " + camera;
      try {
        outcome.result = DetectVideo(video, outcome.output, detector, video_options);
      } catch (const UnreadableVideoError& e) {  // the other cameras go on
        MVTRACK_LOG_ERROR("{}", e.what());
        unreadable_videos += fmt::format("\n  {}: {}", camera, e.what());
        continue;
      }
      if (outcome.result.interrupted)
        throw InputError(fmt::format("interrupted during camera {}: progress is kept in {}; run the same command "
                                     "again to continue", camera, CheckpointPath(outcome.output).string()));
      report.total_detections += static_cast<int>(outcome.result.detections.NumDetections());
      if (o.write_mot) {
        const std::string out = outcome.output.string();
        outcome.mot_path = out.substr(0, out.size() - 5) + ".mot.txt";
        WriteFileAtomically(outcome.mot_path, [&](std::ostream& s) { WriteMotDetections(s, outcome.result.detections); });
      }
      report.skipped_frames += static_cast<int>(outcome.result.SkippedFrames().size());
    }
    if (o.on_camera) o.on_camera(outcome);
    report.cameras.push_back(std::move(outcome));
  }
  if (!unreadable_videos.empty())
    throw DataError("unreadable videos (the other cameras' detections are written):" + unreadable_videos);
  return report;
}

}  // namespace

DetectTrialReport DetectTrial(const RigConfig& config, const fs::path& trial_dir, const DetectTrialOptions& options) {
  const TrialFiles trial = DiscoverTrial(trial_dir);
  if (trial.videos.empty()) throw DataError(fmt::format("{}: no video.<camera>.data.mp4 files", trial_dir.string()));
  return DetectCameras(config, trial, options);
}

int DetectTrialFolder(const RigConfig& config, const TrialFiles& trial, const fs::path& model_path,
                      const fs::path& names_path) {
  RemoveStageSummary(trial.dir, "detect");
  const Timer timer;
  DetectTrialOptions options;
  options.model_path = model_path;
  options.names_path = names_path;
  const DetectTrialReport report = DetectCameras(config, trial, options);
  StageSummary summary = {{"detections", std::to_string(report.total_detections)},
                          {"skipped_frames", std::to_string(report.skipped_frames)},
                          {"seconds", fmt::format("{:.3f}", timer.ElapsedSeconds())}};
  for (const CameraDetectionOutcome& c : report.cameras)
    if (!c.result.SkippedFrames().empty()) summary["skipped_frames." + c.camera] = c.result.SkippedSummary();
  WriteStageSummary(trial.dir, "detect", summary);
  return report.total_detections;
}

}  // namespace mvtrack
