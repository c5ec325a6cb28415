#pragma once
// YOLO over every camera video of a trial (resumable per camera; see
// detection/video_detection.h): `mvtrack detect` calls DetectTrial with its flags, the detect
// stage of `mvtrack run` calls DetectTrialFolder, both through the same per-camera loop.

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "mvtrack/detection/detection_options.h"
#include "mvtrack/detection/video_detection.h"
#include "mvtrack/io/scene_config.h"
#include "mvtrack/io/trial.h"

namespace mvtrack {

// One camera's part of a run.
struct CameraDetectionOutcome {
  std::string camera;
  std::filesystem::path output;  // `*.<camera>.yolodetections.yaml`
  bool skipped_existing = false;  // the output existed and `force` was off: nothing ran
  VideoDetectionResult result;    // when it ran
  std::filesystem::path mot_path;  // with write_mot
};

struct DetectTrialOptions {
  std::filesystem::path model_path;  // YOLO ONNX model
  std::filesystem::path names_path;  // class names when the model's metadata has none
  int imgsz = 0;                     // > 0: overrides detection.imgsz
  std::string layout;                // non-empty: overrides detection.layout (v8, v8-dfl, v5, end2end)
  std::string letterbox;             // non-empty: overrides detection.letterbox (rect, square)
  int threads = 0;                   // > 0: inference threads (OpenCV) of each worker; 0: cores / workers
  int camera_workers = 0;            // > 0: cameras detected at once; 0: one per core
  int frame_stride = 1;              // detect every K-th frame
  int first_frame = 0;
  int end_frame = -1;                // exclusive; -1: to the end
  std::vector<std::string> cameras;  // only these (empty: every camera with a video)
  bool force = false;                // rerun cameras whose detections file exists
  bool write_mot = false;            // also `<output stem>.mot.txt` (MOTChallenge)
  // Polled after each frame; true stops with the checkpoint kept (InputError thrown).
  std::function<bool()> should_stop;
  // Told after each camera (to print progress as it goes).
  std::function<void(const CameraDetectionOutcome&)> on_camera;
  // Throws OptionError for a negative thread or worker count or a stride below 1.
  void Check() const;
};

struct DetectTrialReport {
  std::vector<CameraDetectionOutcome> cameras;
  int total_detections = 0;   // over the cameras detected in this run
  int skipped_frames = 0;     // unreadable or predicted from an unreadable one, all cameras
};

// Frames that cannot be decoded (and those predicted from them) are skipped and reported
// per camera (the run succeeds).
// Throws DataError for a folder without videos or, after the other cameras, naming the
// cameras whose video cannot be read at all (nothing written for them); InputError when
// should_stop interrupted a camera.
DetectTrialReport DetectTrial(const RigConfig& config, const std::filesystem::path& trial_dir,
                              const DetectTrialOptions& options);

// The detect stage: every camera without a complete detections file, and the stage summary
// (`detections`, `skipped_frames`, and `skipped_frames.<camera>`: which and why).
// Returns the number of detections written.
int DetectTrialFolder(const RigConfig& config, const TrialFiles& trial, const std::filesystem::path& model_path,
                      const std::filesystem::path& names_path);

}  // namespace mvtrack
