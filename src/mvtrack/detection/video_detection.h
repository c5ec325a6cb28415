#pragma once
// Detection over one camera's video: a decode thread letterboxes frames ahead while the
// calling thread runs inference; progress is logged (frames/s, ETA); results are
// checkpointed to `<output>.partial` so an interrupted run resumes; the output file
// appears (atomically) only when the video is done. Corrupt frames and a video that ends
// before its stated length are skipped over and reported, not fatal.

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "mvtrack/detection/detector.h"
#include "mvtrack/io/detections.h"
#include "mvtrack/io/scene_config.h"
#include "mvtrack/util/error.h"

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
  // Start over when the checkpoint was made with another model or detection settings
  // (`--force`); else that is refused, so that one output never mixes two models' boxes.
  bool restart = false;
  std::string progress_label = "detect";
};

struct VideoDetectionResult {
  CameraDetections detections;  // frames[f] for every frame f of frames_in_video
  // Frames the output covers: the video's stated length (container frame count, or the
  // --frames end) even when it ends early, else the frames decoded.
  int frames_in_video = 0;
  int frames_detected = 0;      // in this call
  int frames_resumed = 0;       // taken from the checkpoint
  bool interrupted = false;     // should_stop asked to stop; no output written
  // Frames that could not be decoded (corrupt, or missing at the end), sorted.
  std::vector<int> unreadable_frames;
  // Frames that decoded but are predicted from an unreadable one (after it, before the next
  // key frame): the decoder fills the lost picture in from an older one, so objects show
  // where they were; and the last frame of a video that ends early (cut through). Their
  // detections are dropped.
  std::vector<int> damaged_frames;
  int ends_early_at_frame = -1;  // the video's pictures end here, before its stated length
  // Detector::Record() and the network input ("... input=640x384"), written at the top of the
  // output.
  std::string record;

  // Both kinds, sorted: written as frames without detections ([]) and named in a comment at
  // the top of the output.
  std::vector<int> SkippedFrames() const;
  // "5 of 60 frames skipped: 3 could not be decoded (30-32), 2 decoded from damaged data
  // (33-34)[; the video ends at frame N]", or "" when none was skipped.
  std::string SkippedSummary() const;
};

// A video that cannot be opened or holds no decodable frame (a FileError naming it).
class UnreadableVideoError : public FileError {
 public:
  using FileError::FileError;
};

// Sorted frame numbers as ranges: "3, 30-32, 59"; after `max_ranges`, ", … (N more frames)".
std::string FormatFrameRanges(const std::vector<int>& frames, size_t max_ranges = 20);

// The output name of each model class: SceneConfig::MergedClassName of its name.
std::vector<std::string> MergedClassNames(const std::vector<std::string>& model_names,
                                          const SceneConfig& scene);

// The detector record (DetectionRecord) a detections file names at its top, without the
// input size; empty for a file mvtrack detect did not write (or an older release did).
std::string RecordedDetectionSettings(const std::filesystem::path& detections_path);

// The checkpoint path of an output.
std::filesystem::path CheckpointPath(const std::filesystem::path& output_path);

// Runs `detector` over `video_path` and writes `output_path` (TSD detections) when the
// video is done. Frames that cannot be decoded, and those decoded from damaged data, are skipped,
// logged and reported; the frames after them are detected as usual. Throws
// UnreadableVideoError when the video cannot be opened or no frame decodes (nothing written),
// FileError when the output or its checkpoint cannot be written.
VideoDetectionResult DetectVideo(const std::filesystem::path& video_path,
                                 const std::filesystem::path& output_path, Detector& detector,
                                 const VideoDetectionOptions& options);

}  // namespace mvtrack
