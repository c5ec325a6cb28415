#pragma once
// The picture a web app shows for one camera of a trial: the temporal median background of
// its video (image/image.h) when `video.<camera>.data.mp4` exists, else a neutral
// canvas of the camera's image size. On the canvas the landmark groups are drawn faintly
// from the best pose the folder offers (simulated true poses, then solved poses, then the
// config's initial guess), so a simulated trial without videos can still be annotated.

#include <optional>
#include <string>

#include "mvtrack/image/image.h"
#include "mvtrack/io/camera_poses.h"
#include "mvtrack/io/scene_config.h"
#include "mvtrack/io/trial.h"

namespace mvtrack {

struct TrialImage {
  ImageBgr8 image;
  std::string source;  // "video background (N frames)" or "canvas (no video): landmarks from …"
};

// Where the canvas takes its landmark pose from, if anywhere.
struct CanvasPoses {
  std::optional<CameraPoses> poses;
  std::string source;  // file name, "config initial_pose", or "" for none
};
// The simulated truth (`*.cameraposes.groundtruth.yaml`), else `*.cameraposes.yaml`, else
// none (the canvas then uses each camera's initial_pose). Unreadable files are skipped.
CanvasPoses FindCanvasPoses(const TrialFiles& trial);

// Throws FileError when the video exists but cannot be read. `frame` >= 0: that one video
// frame instead of the background (a moving camera's picture changes every frame); NotFoundError
// when the camera has no video or the video has no such frame.
TrialImage LoadTrialImage(const TrialFiles& trial, const SceneConfig& scene, const CameraConfig& camera,
                          const CanvasPoses& canvas_poses, int background_frames, int frame = -1);

// PNG bytes of an image (for an HTTP response).
std::string EncodePngString(const ImageBgr8& image);

}  // namespace mvtrack
