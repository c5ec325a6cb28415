#pragma once
// The detect stage of `mvtrack run`: YOLO over every camera video of a trial that has no
// complete detections file yet (resumable per camera; see detection/video_detection.h).

#include <filesystem>
#include <string>

#include "mvtrack/detection/detection_options.h"
#include "mvtrack/io/scene_config.h"
#include "mvtrack/io/trial.h"

namespace mvtrack {

// Returns the number of detections written. Throws DataError naming the cameras whose video
// broke (the frames before each break are written).
int DetectTrialFolder(const RigConfig& config, const TrialFiles& trial, const std::filesystem::path& model_path,
                      const std::filesystem::path& names_path);

}  // namespace mvtrack
