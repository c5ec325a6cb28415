#pragma once
// Detection over one camera's video: a decode thread letterboxes frames ahead while the
// calling thread runs inference; progress is logged (frames/s, ETA); results are
// checkpointed to `<output>.partial` so an interrupted run resumes; the output file
// appears (atomically) only when the video is done.

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "mvtrack/detection/detector.h"
#include "mvtrack/io/detections.h"
#include "mvtrack/io/scene_config.h"

namespace mvtrack {

struct VideoDetectionOptions {
  int frame_stride = 1;  // detect every K-th frame (counted from first_frame)
  int first_frame = 0;
  int end_frame = -1;    // exclusive; -1: to the end of the video
  // Names written for each model class (after the rig config's merges), indexed by the
  // model's class id. Empty: the model's names, or "0", "1", … without names.
  std::vector<std::string> output_class_names;
  // Seconds between checkpoint flushes (0: after every frame).
  double checkpoint_interval_s = 2.0;
  // Called after each detected frame with the number detected in this call; returning
  // true stops the run as an interruption would (checkpoint flushed, no output file).
  std::function<bool(int)> should_stop;
  // Frames decoded ahead of inference.
  int queue_frames = 4;
  std::string progress_label = "detect";
};

struct VideoDetectionResult {
  CameraDetections detections;  // frames[f] for every frame f the run went through
  int frames_in_video = 0;      // frames decoded (the video's length when complete)
  int frames_detected = 0;      // in this call
  int frames_resumed = 0;       // taken from the checkpoint
  bool interrupted = false;     // should_stop asked to stop; no output written
  int broken_at_frame = -1;     // first frame that failed to decode before the expected end
  std::string broken_reason;
};

// The output name of each model class: SceneConfig::MergedClassName of its name.
std::vector<std::string> MergedClassNames(const std::vector<std::string>& model_names,
                                          const SceneConfig& scene);

// The checkpoint path of an output.
std::filesystem::path CheckpointPath(const std::filesystem::path& output_path);

// Runs `detector` over `video_path` and writes `output_path` (TSD detections) when the
// video is done or broke (frames before the break kept, the break reported). Throws
// FileError when the video cannot be opened.
VideoDetectionResult DetectVideo(const std::filesystem::path& video_path,
                                 const std::filesystem::path& output_path, Detector& detector,
                                 const VideoDetectionOptions& options);

}  // namespace mvtrack
