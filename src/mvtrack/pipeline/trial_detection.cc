#include "mvtrack/pipeline/trial_detection.h"

#include "mvtrack/detection/detector.h"
#include "mvtrack/detection/detector_backend.h"
#include "mvtrack/detection/video_detection.h"
#include "mvtrack/pipeline/stage_stamp.h"
#include "mvtrack/util/error.h"
#include "mvtrack/util/logging.h"
#include "mvtrack/util/timer.h"

namespace mvtrack {

int DetectTrialFolder(const RigConfig& config, const TrialFiles& trial, const std::filesystem::path& model_path,
                      const std::filesystem::path& names_path) {
  RemoveStageSummary(trial.dir, "detect");
  const Timer timer;
  DetectionOptions options;
  config.ReadSection("detection", &options);
  const ModelDescription model = DescribeOnnxModel(model_path, names_path);
  VideoDetectionOptions video_options;
  video_options.checkpoint_interval_s = options.checkpoint_interval_s;
  video_options.output_class_names = MergedClassNames(model.class_names, config.scene);
  int total = 0;
  std::string broken;
  for (const auto& [camera, video] : trial.videos) {
    const std::filesystem::path out = trial.DetectionsPath(camera);
    if (std::filesystem::exists(out)) {  // complete: files appear only when a camera is done
      std::filesystem::remove(CheckpointPath(out));  // stale when a kill came right after the rename
      continue;
    }
    Detector detector(CreateOpenCvDnnBackend(model_path), model, options);
    video_options.progress_label = "detect " + camera;
    const VideoDetectionResult r = DetectVideo(video, out, detector, video_options);
    total += static_cast<int>(r.detections.NumDetections());
    if (r.broken_at_frame >= 0) broken += fmt::format("\n  {}: {}", camera, r.broken_reason);
  }
  if (!broken.empty()) throw DataError("broken videos (the frames before each break are written):" + broken);
  WriteStageSummary(trial.dir, "detect",
                    {{"detections", std::to_string(total)}, {"seconds", fmt::format("{:.3f}", timer.ElapsedSeconds())}});
  return total;
}

}  // namespace mvtrack
